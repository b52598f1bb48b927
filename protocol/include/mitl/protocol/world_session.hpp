#pragma once
/// \file world_session.hpp
/// The world's side of the run protocol (docs/design.md §3), with no middleware: which
/// participant is followed as each robot's agent (claims, proofs, pinning), which decisions
/// count (run tag, tick, validation, duplicates), the lockstep rounds with their deadline, the
/// drops, the Start/End control and the end of the run. A DDS adapter (transport/fastdds,
/// transport/cyclone) creates the entities, turns every listener callback into one call of an
/// on_*() method below, and publishes what the session hands to its WorldWire.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "mitl/protocol/participant_id.hpp"
#include "mitl/protocol/roster.hpp"
#include "mitl/protocol/run_secret.hpp"
#include "mitl/protocol/wire.hpp"
#include "mitl/protocol/wire_limits.hpp"
#include "mitl/runtime/bus.hpp"

namespace mitl::protocol {

/// What the world's session publishes through its adapter. Called from the session's callers'
/// threads (the driver or a listener), never with the session's lock held, never concurrently
/// for one robot's topic.
class WorldWire {
 public:
  virtual ~WorldWire() = default;
  /// Publishes `sample` on "mitl/obs/<roster[robot]>". False when the middleware refused.
  virtual bool write_observation(std::uint16_t robot, const wire::Observation& sample) = 0;
  /// Publishes `sample` on "mitl/control". False when the middleware refused.
  virtual bool write_control(const wire::Control& sample) = 0;
};

struct WorldSessionOptions {
  /// Every robot of the run, in scenario order; its index is the robot's wire id.
  std::vector<std::string> roster;
  /// Cells in decisions must lie on this grid.
  GridSize grid;
  /// The run's secret (run_proof.hpp). nullopt: a fresh one (RunSecret::generate()), which no
  /// agent can know; only meaningful with require_agent_proof off.
  std::optional<RunSecret> secret;
  /// How long a round waits for decisions, from the moment it is published.
  std::chrono::milliseconds tick_deadline{2000};
  /// Follow only agents whose status proves they were started with `secret`. Off: agents that
  /// carry no proof are accepted too; a wrong proof never is.
  bool require_agent_proof = false;
  /// The world's own participant: its observations carry a proof over this id.
  ParticipantId self;
  /// Rejoin (0: off, a robot that misses a round is dropped). Otherwise a robot whose agent is
  /// lost, or that has no decision when the round's deadline passes, is waited for this much
  /// longer: a new participant that claims the robot (with the run's proof) once the old one is
  /// gone is pinned in its place and caught up, by sending it every observation its
  /// predecessor answered and checking each answer against the recorded one (agents are
  /// deterministic: agent_history.hpp), then the open round's observation. A replacement that
  /// answers otherwise is dropped; a robot not back within the window is dropped as without it.
  std::chrono::milliseconds rejoin_window{0};
  /// The world's nonce, which every agent's claim must answer (run_proof.hpp). Empty: a fresh
  /// one (fresh_nonce()), which is what every real world uses; tests fix it to write claims
  /// without a hello round trip. A fixed nonce makes recorded claims replayable.
  std::vector<std::uint8_t> nonce;
};

/// A robot whose agent was replaced by a new process during the run (rejoin).
struct Rejoin {
  std::string robot;
  Tick tick = 0;              ///< the open round's tick when the new agent was caught up
  std::size_t steps = 0;      ///< observations replayed to it
  double catch_up_ms = 0;     ///< from its pinning to the end of its catch-up
  int pid = 0;                ///< the pid its status gave
};

/// See file comment. Thread safe: the on_*() methods may be called from any thread (listener
/// threads), the AgentBus methods and wait_for_agents() from one driver thread.
///
/// A robot is ready once one participant has claimed it (status Ready or Running, with a proof
/// when one is required) AND the world has matched that participant's decision writer and its
/// observation reader: from then on it is pinned as the robot's agent and nobody else is heard
/// on the robot's topics. A robot that misses a round (no valid decision by the deadline, or its
/// pinned decision writer unmatched or not alive) is dropped: told so (observation status
/// Dropped), never waited for again, and whatever it still sends is ignored.
class WorldSession final : public AgentBus {
 public:
  /// Throws mitl::InvalidArgument for a bad roster, grid or deadline, or require_agent_proof
  /// without a secret; EntropyError when no secret was given and none can be drawn.
  WorldSession(WorldSessionOptions options, WorldWire& wire);
  ~WorldSession() override;
  WorldSession(const WorldSession&) = delete;
  WorldSession& operator=(const WorldSession&) = delete;

  // ---- events from the adapter (any thread) ----

  /// Whether a decision on "mitl/dec/<roster[robot]>" from participant `writer` can count at
  /// all: false (and the rejection logged, rate-limited, as on_decision() logs it) when `writer`
  /// is not the robot's pinned agent, false without a log when the robot was dropped. Adapters
  /// ask from the sample's info before they decode or convert it, so a flood from anyone else
  /// costs neither; on_decision() checks again (the pin may move in between).
  [[nodiscard]] bool hears_decision(std::uint16_t robot, const ParticipantId& writer) const;
  /// A sample on "mitl/dec/<roster[robot]>", written by a writer of participant `writer`.
  void on_decision(std::uint16_t robot, const ParticipantId& writer, const wire::Decision& sample);
  /// A sample on "mitl/status/<roster[robot]>".
  void on_status(std::uint16_t robot, const ParticipantId& writer, const wire::Status& sample);
  /// The world's reader of "mitl/dec/<robot>" matched (change > 0) or unmatched (< 0) `remote`.
  void on_decision_writer(std::uint16_t robot, const EndpointId& remote, int change);
  /// Liveliness of a matched writer of "mitl/dec/<robot>" changed (the counts' changes).
  void on_decision_writer_liveliness(std::uint16_t robot, const EndpointId& remote, int alive_change,
                                     int not_alive_change);
  /// The world's writer of "mitl/obs/<robot>" matched or unmatched the reader `remote`.
  void on_observation_reader(std::uint16_t robot, const EndpointId& remote, int change);

  // ---- the driver ----

  /// Marks `robot` dropped before the run (a resumed world: its robot was dropped before the
  /// journal ends): it is not waited for, asked or heard. Throws InvalidArgument for a name not
  /// in the roster.
  void drop_before_start(const std::string& robot);
  /// Blocks until every robot is ready (but those dropped before the start) or `timeout`
  /// passes, then (all ready) publishes Control{Start}. Returns the robots not ready, in roster
  /// order.
  std::vector<std::string> wait_for_agents(std::chrono::milliseconds timeout);
  /// See AgentBus. Throws InvalidArgument for a robot not in the roster or an observation of
  /// another tick, InvalidState after finish().
  std::map<std::string, Decision> round(Tick tick, const std::map<std::string, Observation>& observations) override;
  /// See AgentBus::replayed: with rejoin, the replayed observations and decisions join each
  /// robot's history, so that a robot whose process dies after a world was resumed is caught
  /// up from tick 0 all the same.
  void replayed(Tick tick, const std::map<std::string, Observation>& observations,
                const std::map<std::string, Decision>& decisions) override;
  /// See AgentBus: the thread whose on_decision() completes a round calls `advance` and
  /// publishes the next round; the driver wakes only at a deadline, a lost agent or the end.
  void drive(Round first, const Advance& advance) override;
  /// Status Ended to every robot still in the run and Control{End}; then waits up to one second
  /// until each has said it is exiting (or left).
  void finish(Tick final_tick) override;

  [[nodiscard]] std::vector<std::string> dropped() const;
  /// Live robots to ask at the next round although their promises cover it (AgentBus::due):
  /// those whose agent is lost, so that it is dropped without delay, and those not sent an
  /// observation for `quiet`, so that an agent never waits long enough to think the world gone.
  [[nodiscard]] std::vector<std::string> due(std::chrono::milliseconds quiet) const;
  /// The run's tag (what samples carry): derived from the secret, never the secret.
  [[nodiscard]] std::uint64_t run_tag() const;
  /// The pid `robot`'s agent reported; nullopt before a claim was pinned.
  [[nodiscard]] std::optional<int> agent_pid(const std::string& robot) const;
  /// The DDS implementation `robot`'s pinned agent reported (Unknown before one was pinned).
  [[nodiscard]] VendorCode agent_vendor(const std::string& robot) const;
  /// The participant followed as `robot`'s agent; nullopt before one was pinned.
  [[nodiscard]] std::optional<ParticipantId> agent_of(const std::string& robot) const;
  /// Every agent that rejoined and was caught up, in order.
  [[nodiscard]] std::vector<Rejoin> rejoins() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace mitl::protocol
