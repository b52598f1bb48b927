#pragma once
/// \file agent_session.hpp
/// One agent's side of the run protocol (docs/design.md §3), with no middleware: which
/// participant is followed as the world (proof, first valid observation), which observations
/// count (run tag, tick order, validation), the Ready handshake, and how the run ends for this
/// robot (ended, dropped, world lost, timeout). A DDS adapter turns every listener callback into
/// one call of an on_*() method and publishes what the session hands to its AgentWire.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mitl/protocol/participant_id.hpp"
#include "mitl/protocol/run_secret.hpp"
#include "mitl/protocol/wire.hpp"
#include "mitl/protocol/wire_limits.hpp"
#include "mitl/runtime/bus.hpp"

namespace mitl::protocol {

/// What an agent's session publishes through its adapter (never with the session's lock held).
class AgentWire {
 public:
  virtual ~AgentWire() = default;
  /// Publishes on "mitl/dec/<robot>". False when the middleware refused.
  virtual bool write_decision(const wire::Decision& sample) = 0;
  /// Publishes on "mitl/status/<robot>" (latched). False when the middleware refused.
  virtual bool write_status(const wire::Status& sample) = 0;
};

/// Why next()/serve() returned nullopt / returned.
enum class LinkEnd {
  None,       ///< it has not
  Ended,      ///< the world said the run is over
  Dropped,    ///< the world declared this robot dropped
  WorldLost,  ///< the world's writer went away or lost liveliness
  Timeout,    ///< nothing arrived within startup_timeout / idle_timeout
  Failed,     ///< serve(): the step threw (serve rethrows it)
};

struct AgentSessionOptions {
  /// Every robot of the run, in scenario order (the world's list).
  std::vector<std::string> roster;
  /// This agent's robot; must be in the roster.
  std::string robot;
  /// Cells in observations must lie on this grid.
  GridSize grid;
  /// The run's secret: follow only a world whose first observation proves it, and prove to
  /// the world that we know it. nullopt: follow the first world whose observation is valid.
  std::optional<RunSecret> secret;
  /// How long next() waits for the first observation, and for any later one.
  std::chrono::milliseconds startup_timeout{10000};
  std::chrono::milliseconds idle_timeout{10000};
  /// This agent's own participant (the proof is over it) and process id (in every status).
  ParticipantId self;
  int pid = 0;
  /// The DDS implementation this agent runs on, in every status.
  VendorCode vendor = VendorCode::Unknown;
  /// World restart (0: off, the link ends when the world is gone). Otherwise, once the world
  /// followed is gone, wait this long for another world participant that proves the run's
  /// secret, follow it, and answer the rounds it asks again (those this agent already answered,
  /// because the new world resumes from its predecessor's journal, which may end a little
  /// earlier) with the decisions it gave then, provided the observation is the same.
  std::chrono::milliseconds world_timeout{0};
  /// This agent's nonce, over which the world's observations prove the secret (run_proof.hpp).
  /// Empty: a fresh one (fresh_nonce()), as for every real agent; tests fix it. A fixed nonce
  /// makes recorded observations replayable.
  std::vector<std::uint8_t> nonce;
};

/// See file comment. Thread safe like WorldSession. The status goes out as: Starting from
/// start(); Ready once this agent's observation reader has matched a writer, its decision
/// writer a reader and its control reader a writer (so that neither direction of the world's
/// first round can be lost to discovery); Running after the first decision; Exiting from
/// close().
class AgentSession final : public WorldLink {
 public:
  /// Throws mitl::InvalidArgument for a robot not in the roster or a bad grid. Publishes
  /// nothing: the adapter's endpoints may not exist yet.
  AgentSession(AgentSessionOptions options, AgentWire& wire);
  /// Publishes status Starting. The adapter calls it once its endpoints exist.
  void start();
  ~AgentSession() override;
  AgentSession(const AgentSession&) = delete;
  AgentSession& operator=(const AgentSession&) = delete;

  // ---- events from the adapter (any thread) ----
  /// Whether an observation from participant `writer` can count at all, decided from the
  /// writer alone: false while this agent follows a live world that cannot be succeeded
  /// (no world timeout) and `writer` is another participant (the rejection logged as
  /// on_observation() logs it), for a world followed before, and once the run ended. Otherwise
  /// true: the sample itself (a hello, a successor's proof) decides. Adapters ask before they
  /// decode or convert a sample; on_observation() checks again.
  [[nodiscard]] bool hears_observation(const ParticipantId& writer) const;
  /// Whether a control sample from `writer` can count: only the world followed is heeded (the
  /// rejection logged as on_control() logs it).
  [[nodiscard]] bool hears_control(const ParticipantId& writer) const;
  /// A sample on "mitl/obs/<robot>" from a writer of participant `writer`.
  void on_observation(const ParticipantId& writer, const wire::Observation& sample);
  /// A sample on "mitl/control".
  void on_control(const ParticipantId& writer, const wire::Control& sample);
  /// Our reader of "mitl/obs/<robot>" matched (change > 0) or unmatched (< 0) writer `remote`.
  void on_observation_writer(const EndpointId& remote, int change);
  /// Liveliness of a matched observation writer changed.
  void on_observation_writer_liveliness(const EndpointId& remote, int alive_change, int not_alive_change);
  /// Our writer of "mitl/dec/<robot>" matched or unmatched reader `remote`.
  void on_decision_reader(const EndpointId& remote, int change);
  /// Our reader of "mitl/control" matched or unmatched writer `remote`.
  void on_control_writer(const EndpointId& remote, int change);

  // ---- the driver (WorldLink) ----
  std::optional<Observation> next() override;
  /// Throws InvalidState before the first observation, InvalidArgument for a decision of
  /// another tick or one that does not fit the wire.
  void reply(const Decision& decision) override;
  std::int64_t serve(const Step& step) override;

  /// Publishes status Exiting (once). The adapter calls it before it flushes and deletes its
  /// writers.
  void close();

  [[nodiscard]] LinkEnd end_reason() const;
  /// The tag of the run followed: from the secret, or adopted from the first observation.
  [[nodiscard]] std::optional<std::uint64_t> run_tag() const;
  /// The participant followed as the world; nullopt before its first valid observation.
  [[nodiscard]] std::optional<ParticipantId> world() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace mitl::protocol
