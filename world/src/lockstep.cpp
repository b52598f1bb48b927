#include "mitl/world/lockstep.hpp"

namespace mitl {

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
