#pragma once
/// \file run_secret.hpp
/// How the world and the agents of one run recognise each other (private to transport/).
///
/// `mitl launch` gives the world and every agent one random 128-bit secret (RunSecret,
/// mitl/transport/run_secret.hpp) in their environment (MITL_RUN_ID; not on a command line,
/// which any local user can read). The secret itself is on no wire, ever:
/// - samples carry the run's tag, run_tag(secret), so that samples of other runs are told apart;
///   anyone on the domain can read the tag, but it does not give the secret away;
/// - an agent's status carries run_proof(secret, Agent, its participant, its robot), and the
///   world's observations carry run_proof(secret, World, the world's participant, the robot).
///   A proof holds only for the participant that sent it and making one needs the secret, so a
///   rogue participant can pass neither for a robot's agent nor for the world, not even after
///   reading every sample of the run (without DDS Security, this is the one thing that ties a
///   participant to a process we started).
/// All three are HMAC-SHA256 keyed with the secret's 16 bytes; the role byte keeps a proof of
/// one side from passing for the other's.
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <array>
#include <cstdint>
#include <vector>

#include "matched_peers.hpp"
#include "mitl/transport/run_secret.hpp"

namespace mitl::transport::detail {

/// Which side a proof speaks for.
enum class ProofRole : std::uint8_t { Agent = 1, World = 2, Tag = 3 };  ///< Tag: run_tag() only

/// The proof that the participant `peer` speaks as `role` for `robot` in the run of `secret`:
/// HMAC-SHA256 keyed with the secret over role, participant and robot (32 bytes). Empty if
/// OpenSSL fails; then no proof holds, which is the safe side.
inline std::vector<std::uint8_t> run_proof(const RunSecret& secret, ProofRole role, const GuidPrefix_t& peer,
                                           std::uint16_t robot) {
  const RunSecret::Bytes& key = secret.bytes();
  std::array<unsigned char, 1 + GuidPrefix_t::size + 2> message{};
  message[0] = static_cast<unsigned char>(role);
  for (std::size_t i = 0; i < GuidPrefix_t::size; ++i) message[1 + i] = peer.value[i];
  message[1 + GuidPrefix_t::size] = static_cast<unsigned char>(robot & 0xff);
  message[2 + GuidPrefix_t::size] = static_cast<unsigned char>(robot >> 8);
  std::vector<std::uint8_t> mac(EVP_MAX_MD_SIZE);
  unsigned int length = 0;
  if (!HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), message.data(), message.size(), mac.data(),
            &length)) {
    return {};
  }
  mac.resize(length);
  return mac;
}

/// Whether `proof` is the one run_proof() makes for these (constant time in its content).
inline bool run_proof_holds(const std::vector<std::uint8_t>& proof, const RunSecret& secret, ProofRole role,
                            const GuidPrefix_t& peer, std::uint16_t robot) {
  const std::vector<std::uint8_t> expected = run_proof(secret, role, peer, robot);
  return !expected.empty() && proof.size() == expected.size() &&
         CRYPTO_memcmp(proof.data(), expected.data(), expected.size()) == 0;
}

/// The tag samples of the run of `secret` carry in their run_id field: 64 bits of an HMAC keyed
/// with the whole secret, so the tag tells runs apart without giving away any of its 128 bits.
/// Never 0 (0 means "no run" to some readers).
inline std::uint64_t run_tag(const RunSecret& secret) {
  const std::vector<std::uint8_t> mac = run_proof(secret, ProofRole::Tag, GuidPrefix_t{}, 0);
  std::uint64_t tag = 0;
  for (std::size_t i = 0; i < 8 && i < mac.size(); ++i) tag |= static_cast<std::uint64_t>(mac[i]) << (8 * i);
  return tag == 0 ? 1 : tag;
}

}  // namespace mitl::transport::detail
