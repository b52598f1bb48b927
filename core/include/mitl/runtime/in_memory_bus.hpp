#pragma once
/// \file in_memory_bus.hpp
/// The single-process AgentBus: `mitl sim` runs every agent in the world's process through it,
/// and the DDS buses (transport/) run the same world loop (world/lockstep.hpp) over separate
/// processes, which is why both give one trace.
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "mitl/runtime/agent.hpp"
#include "mitl/runtime/agent_history.hpp"
#include "mitl/runtime/bus.hpp"

namespace mitl {

/// Calls each agent's step() directly, in roster order.
class InMemoryBus : public AgentBus {
 public:
  /// Builds a fresh agent for a robot (make_agent() for the scenario): what a restarted
  /// process starts from.
  using AgentFactory = std::function<std::unique_ptr<Agent>(const std::string& robot)>;

  explicit InMemoryBus(std::map<std::string, std::unique_ptr<Agent>> agents);
  std::map<std::string, Decision> round(Tick tick, const std::map<std::string, Observation>& observations) override;
  void finish(Tick final_tick) override;

  /// Keeps every agent's history from now on, so that restart() can replace an agent; `make`
  /// builds the replacement.
  void enable_restarts(AgentFactory make);
  /// Replaces `robot`'s agent by a fresh one from the factory, caught up with the history of
  /// the one it replaces (agent_history.hpp), as a process restarted mid-run is. Returns "" on
  /// success, else why the fresh agent could not take over (the old one then stays). Throws
  /// InvalidState without enable_restarts(), InvalidArgument for an unknown robot.
  std::string restart(const std::string& robot);
  /// The steps of `robot`'s agent so far (empty without enable_restarts()).
  [[nodiscard]] const AgentHistory& history(const std::string& robot) const;

 private:
  std::map<std::string, std::unique_ptr<Agent>> agents_;
  AgentFactory make_;
  std::map<std::string, AgentHistory> history_;
};

}  // namespace mitl
