#include "mitl/agents/make_agent.hpp"

#include "mitl/agents/agile_agent.hpp"
#include "mitl/agents/heavy_agent.hpp"
#include "mitl/agents/shared_knowledge.hpp"

namespace mitl {

Scenario restrict_to_robot(const Scenario& scenario, const std::string& robot) {
  Scenario out = scenario;
  for (RobotSpec& r : out.robots)
    if (r.name != robot) r.mission.clear();
  out.tasks = tasks_of(scenario, robot);
  return out;
}

namespace {

std::unique_ptr<Agent> make_agent(const Scenario& scenario, const std::string& robot,
                                  const std::shared_ptr<const SharedKnowledge>& shared) {
  const RobotSpec* r = scenario.robot(robot);
  if (!r) throw InvalidArgument("make_agent: unknown robot " + robot);
  if (r->kind == RobotKind::Agile) return std::make_unique<AgileAgent>(restrict_to_robot(scenario, robot), robot);
  return std::make_unique<HeavyAgent>(shared, robot, r->mission, ScanMethod::Binary, tasks_of(scenario, robot));
}

}  // namespace

std::unique_ptr<Agent> make_agent(const Scenario& scenario, const std::string& robot) {
  return make_agent(scenario, robot, std::make_shared<const SharedKnowledge>(scenario));
}

InMemoryBus in_memory_bus_for(const Scenario& scenario) {
  // One copy of the map and of the whole-grid WTS for all the agents of the process.
  const auto shared = std::make_shared<const SharedKnowledge>(scenario);
  std::map<std::string, std::unique_ptr<Agent>> agents;
  for (const RobotSpec& r : scenario.robots) {
    agents[r.name] = make_agent(scenario, r.name, shared);
    agents[r.name]->prepare();
  }
  return InMemoryBus(std::move(agents));
}

}  // namespace mitl
