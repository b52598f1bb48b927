#pragma once
/// \file simulation.hpp
/// Running a scenario: the lockstep loop shared by `mitl sim` (InMemoryBus, one process) and
/// `mitl-world` (FastDdsBus, one process per robot). Because the loop and the agents are the
/// same, both produce the same recording.
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "mitl/agent.hpp"
#include "mitl/bus.hpp"
#include "mitl/world.hpp"

namespace mitl {

/// Single-process AgentBus: calls each agent's step() directly, in roster order.
class InMemoryBus : public AgentBus {
 public:
  explicit InMemoryBus(std::map<std::string, std::unique_ptr<Agent>> agents);
  /// One agent per robot of the scenario (make_agent).
  static InMemoryBus for_scenario(const Scenario& scenario);
  std::map<std::string, Decision> round(Tick tick, const std::map<std::string, Observation>& observations) override;
  void finish(Tick final_tick) override;

 private:
  std::map<std::string, std::unique_ptr<Agent>> agents_;
};

/// Called after every tick (e.g. live progress); may be empty. It runs on whichever thread the
/// bus advances the world on (AgentBus::drive), one call at a time.
using TickCallback = std::function<void(const World&)>;

/// Runs the lockstep loop until world.finished(), then tells the bus and evaluates the verdict.
void run_world(World& world, AgentBus& bus, const TickCallback& on_tick = {});

/// The scenario with its exchange mode replaced.
Scenario with_exchange(Scenario scenario, ExchangeMode mode);

}  // namespace mitl
