#include "mitl/simulation.hpp"

namespace mitl {

InMemoryBus::InMemoryBus(std::map<std::string, std::unique_ptr<Agent>> agents) : agents_(std::move(agents)) {}

InMemoryBus InMemoryBus::for_scenario(const Scenario& scenario) {
  std::map<std::string, std::unique_ptr<Agent>> agents;
  for (const RobotSpec& r : scenario.robots) agents[r.name] = make_agent(scenario, r.name);
  return InMemoryBus(std::move(agents));
}

std::map<std::string, Decision> InMemoryBus::round(Tick, const std::map<std::string, Observation>& observations) {
  std::map<std::string, Decision> out;
  for (const auto& [name, obs] : observations) {
    auto it = agents_.find(name);
    if (it != agents_.end()) out[name] = it->second->step(obs);
  }
  return out;
}

void InMemoryBus::finish(Tick) {}

void run_world(World& world, AgentBus& bus, const TickCallback& on_tick) {
  if (!world.finished()) {
    bus.drive(AgentBus::Round{world.tick(), world.observations()},
              [&](const std::map<std::string, Decision>& decisions) -> std::optional<AgentBus::Round> {
                world.advance(decisions);
                if (on_tick) on_tick(world);
                if (world.finished()) return std::nullopt;
                return AgentBus::Round{world.tick(), world.observations()};
              });
  }
  bus.finish(world.tick());
  world.evaluate();
}

Scenario with_exchange(Scenario scenario, ExchangeMode mode) {
  scenario.exchange = mode;
  return scenario;
}

}  // namespace mitl
