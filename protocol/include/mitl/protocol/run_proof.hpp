#pragma once
/// \file run_proof.hpp
/// How the world and the agents of one run recognise each other.
///
/// `mitl launch` gives the world and every agent one random 128-bit secret (RunSecret,
/// run_secret.hpp) in their environment (MITL_RUN_ID; not on a command line, which any local
/// user can read). The secret itself is on no wire, ever:
/// - samples carry the run's tag, run_tag(secret), so that samples of other runs are told apart;
///   anyone on the domain can read the tag, but it does not give the secret away;
/// - an agent's status carries run_proof(secret, Agent, its participant, its robot), and the
///   world's observations carry run_proof(secret, World, the world's participant, the robot).
///   A proof holds only for the participant that sent it and making one needs the secret, so a
///   rogue participant can pass neither for a robot's agent nor for the world, not even after
///   reading every sample of the run (without DDS Security, this is the one thing that ties a
///   participant to a process we started).
/// All three are HMAC-SHA256 keyed with the secret's 16 bytes; the role byte keeps a proof of
/// one side from passing for the other's. The participant is its RTPS GUID prefix, which every
/// DDS vendor puts on the wire the same way: a Fast DDS world and a Cyclone agent agree on it.
#include <cstdint>
#include <vector>

#include "mitl/protocol/participant_id.hpp"
#include "mitl/protocol/run_secret.hpp"

namespace mitl::protocol {

/// Which side a proof speaks for.
enum class ProofRole : std::uint8_t {
  Agent = 1,  ///< an agent's status; context: its nonce, then the world nonce it answers
  World = 2,  ///< the world's observations to one agent; context: that agent's nonce
  Tag = 3,    ///< run_tag() only
  Hello = 4,  ///< the world's hello to one robot's topic; context: the world's nonce
  /// An operator's task order (task_desk.hpp); context: the operator's nonce, the world's
  /// nonce it answers, the order's seq and formula.
  Operator = 5,
  /// The world's reply to an operator; context: the operator's nonce, the world's nonce, seq,
  /// outcome, tick and reason.
  Desk = 6,
};

/// Bytes of a nonce (Status::nonce, Status::answers, Observation::nonce).
inline constexpr std::size_t kNonceBytes = 16;

/// A nonce no other process will draw: 16 bytes from the kernel's random source (getrandom).
/// Throws EntropyError (run_secret.hpp) when there is none.
[[nodiscard]] std::vector<std::uint8_t> fresh_nonce();

/// The proof that participant `peer` speaks as `role` for `robot` in the run of `secret`,
/// bound to `context` (the nonces that make it fresh, see ProofRole): HMAC-SHA256 keyed with
/// the secret over role, participant, robot and context (32 bytes). Empty if OpenSSL fails;
/// then no proof holds, which is the safe side. With an empty context it is the proof of the
/// scheme before issue 20, the same in every run of a secret.
[[nodiscard]] std::vector<std::uint8_t> run_proof(const RunSecret& secret, ProofRole role, const ParticipantId& peer,
                                                  std::uint16_t robot, const std::vector<std::uint8_t>& context = {});

/// Whether `proof` is the one run_proof() makes for these (constant time in its content).
[[nodiscard]] bool run_proof_holds(const std::vector<std::uint8_t>& proof, const RunSecret& secret, ProofRole role,
                                   const ParticipantId& peer, std::uint16_t robot,
                                   const std::vector<std::uint8_t>& context = {});

/// `a` followed by `b` (a context of two nonces).
[[nodiscard]] std::vector<std::uint8_t> joined(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b);

/// The tag samples of the run of `secret` carry in their run_id field: 64 bits of an HMAC keyed
/// with the whole secret, so the tag tells runs apart without giving away any of its 128 bits.
/// Never 0 (0 means "no run" to some readers).
[[nodiscard]] std::uint64_t run_tag(const RunSecret& secret);

}  // namespace mitl::protocol
