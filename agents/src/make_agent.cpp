#include "mitl/agents/make_agent.hpp"

#include "mitl/agents/agile_agent.hpp"
#include "mitl/agents/heavy_agent.hpp"

namespace mitl {

Scenario restrict_to_robot(const Scenario& scenario, const std::string& robot) {
  Scenario out = scenario;
  for (RobotSpec& r : out.robots)
    if (r.name != robot) r.mission.clear();
  return out;
}

std::unique_ptr<Agent> make_agent(const Scenario& scenario, const std::string& robot) {
  const RobotSpec* r = scenario.robot(robot);
  if (!r) throw InvalidArgument("make_agent: unknown robot " + robot);
  const Scenario mine = restrict_to_robot(scenario, robot);
  if (r->kind == RobotKind::Agile) return std::make_unique<AgileAgent>(mine, robot);
  return std::make_unique<HeavyAgent>(mine, robot);
}

InMemoryBus in_memory_bus_for(const Scenario& scenario) {
  std::map<std::string, std::unique_ptr<Agent>> agents;
  for (const RobotSpec& r : scenario.robots) agents[r.name] = make_agent(scenario, r.name);
  return InMemoryBus(std::move(agents));
}

}  // namespace mitl
