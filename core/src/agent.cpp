#include "mitl/agent.hpp"

#include "mitl/agile_agent.hpp"
#include "mitl/heavy_agent.hpp"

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

}  // namespace mitl
