#pragma once
/// \file dds_bus.hpp
/// mitl::AgentBus over DDS (Fast DDS or Cyclone), for the world arbiter process. No DDS header
/// here: world/ links mitl::transport without seeing the middleware. The rules are
/// mitl::protocol::WorldSession's; this class only pairs it with a vendor's adapter.
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mitl/runtime/bus.hpp"
#include "mitl/transport/dds_config.hpp"
#include "mitl/protocol/run_secret.hpp"
#include "mitl/protocol/task_desk.hpp"
#include "mitl/protocol/wire_limits.hpp"
#include "mitl/protocol/world_session.hpp"
#include "mitl/transport/transport_error.hpp"
#include "mitl/transport/vendor.hpp"

namespace mitl::transport {

using protocol::GridSize;
using protocol::RunSecret;

struct BusOptions {
  /// The DDS implementation of this process.
  Vendor vendor = Vendor::FastDds;
  DdsConfig dds;
  /// Every robot of the run, in scenario order; its index is the robot's wire id.
  std::vector<std::string> roster;
  /// Cells in decisions must lie on this grid.
  GridSize grid;
  /// The run's secret. It is on no wire: samples carry a tag derived from it (samples with
  /// another tag are rejected), and every observation carries the world's proof that it knows
  /// it, so that agents told the secret follow no other participant (mitl/protocol/run_proof.hpp).
  /// nullopt: a fresh one from RunSecret::generate(), which no agent can know, so that only
  /// makes sense with require_agent_run_id off.
  std::optional<RunSecret> secret;
  /// How long round() waits for the decisions of one tick, from the moment it publishes.
  std::chrono::milliseconds tick_deadline{2000};
  /// Accept an agent only if its status proves it was started with `secret`, so that a
  /// participant we did not start cannot pass for a robot's agent. Off: agents that were not
  /// told the run (no proof) are accepted too; a wrong proof never is.
  bool require_agent_run_id = false;
  /// Rejoin window (0: off): see protocol::WorldSessionOptions::rejoin_window.
  std::chrono::milliseconds rejoin_window{0};
  /// Live tasks (`mitl task`): create the task topics' endpoints and a TaskDesk. Only for a
  /// scenario with a horizon, the only kind that takes tasks: a world without them has no
  /// endpoints an operator (or anyone else) could talk to.
  bool live_tasks = false;
};

/// World side of the relay pattern. Per robot R it writes "mitl/obs/R", reads "mitl/dec/R"
/// and "mitl/status/R", and it writes "mitl/control" for everyone.
///
/// A robot that misses a tick (no valid decision by the deadline, its decision writer's
/// liveliness lost, or its writer gone) is dropped for the rest of the run: it is told so
/// (status "dropped"), round() no longer publishes to it or waits for it, and later samples
/// from it are ignored. Decisions of another tick (stale or duplicate), of another run or that
/// fail validation are ignored with a log line; they are never applied.
///
/// Not thread safe: one thread calls round()/drive()/finish(). Under drive() the world advances
/// on the DDS listener thread that takes the last decision of a round, or on the calling thread
/// when a round times out or loses an agent; never on two at once.
class DdsBus final : public AgentBus {
 public:
  /// Creates the participant and every endpoint. Throws mitl::InvalidArgument for a bad roster,
  /// grid or deadline, for require_agent_run_id without a secret or for a vendor this build
  /// lacks, TransportError when the middleware refuses, EntropyError when no secret was given
  /// and none can be drawn.
  explicit DdsBus(BusOptions options);
  /// Deletes every DDS entity (releases /dev/shm segments and ports).
  ~DdsBus() override;
  DdsBus(const DdsBus&) = delete;
  DdsBus& operator=(const DdsBus&) = delete;

  /// Blocks until every robot of the roster is ready (its status says Ready, i.e. it has
  /// matched all its topics both ways, and the world has matched its decision writer and its
  /// observation reader) or
  /// `timeout` passes. Then publishes Control{Start}. Returns the robots not ready (empty: all
  /// are). Call it before the first round(): a volatile topic does not replay a tick an agent
  /// was not yet matched for.
  std::vector<std::string> wait_for_agents(std::chrono::milliseconds timeout);
  /// See protocol::WorldSession::drop_before_start (a resumed world's robots dropped before).
  void drop_before_start(const std::string& robot);

  /// See AgentBus::round. Throws mitl::InvalidArgument for a robot not in the roster or an
  /// observation whose tick is not `tick`, mitl::InvalidState after finish().
  std::map<std::string, Decision> round(Tick tick, const std::map<std::string, Observation>& observations) override;

  /// See AgentBus::drive. The listener thread that completes a round calls `advance` and
  /// publishes the next round, so no thread is woken between two rounds. Throws like round(),
  /// and rethrows what `advance` threw (after the round it was called for is closed).
  void drive(Round first, const Advance& advance) override;

  /// Sends status "ended" to every robot still in the run and Control{End}, then waits up to
  /// one second for them to be acknowledged, so that they arrive before this process exits.
  void finish(Tick final_tick) override;
  /// See AgentBus::replayed (rejoin after a resumed world).
  void replayed(Tick tick, const std::map<std::string, Observation>& observations,
                const std::map<std::string, Decision>& decisions) override;
  /// Robots whose agent is lost, or that were sent no observation for a second: asked at the
  /// next round although quiet (lookahead), so a lost agent is dropped at once and a quiet one
  /// never reaches its idle timeout.
  [[nodiscard]] std::vector<std::string> due(Tick tick) override;

  /// Robots dropped so far, in roster order.
  [[nodiscard]] std::vector<std::string> dropped() const;
  /// The run's tag as samples carry it on the wire: derived from the secret, never the secret
  /// (mitl/protocol/run_proof.hpp), so it may be written where others can read it.
  [[nodiscard]] std::uint64_t run_tag() const;
  /// The pid `robot` reported in its status; nullopt before its first status.
  [[nodiscard]] std::optional<int> agent_pid(const std::string& robot) const;

  /// The DDS implementation `robot`'s agent said it runs on: "fastdds", "cyclone", or "unknown"
  /// (not pinned, or an agent that did not say).
  [[nodiscard]] std::string agent_vendor(const std::string& robot) const;
  /// The vendor this bus speaks through.
  [[nodiscard]] Vendor vendor() const;
  /// Robots whose agent was replaced by a new process and caught up (rejoin), in order.
  [[nodiscard]] std::vector<protocol::Rejoin> rejoins() const;

  /// Live tasks (`mitl task`, protocol/task_desk.hpp): the orders operators proved since the
  /// last call, in arrival order. Thread-safe; the world's loop calls it once per tick.
  [[nodiscard]] std::vector<protocol::TaskDesk::Order> take_task_orders();
  /// Tells the operator of `order` what became of it (World::give_task's result).
  void answer_task_order(const protocol::TaskDesk::Order& order, const Result<Tick, std::string>& outcome);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace mitl::transport
