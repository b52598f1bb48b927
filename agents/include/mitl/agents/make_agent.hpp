#pragma once
/// \file make_agent.hpp
/// The agent of a robot, as every process builds it: one per robot in `mitl sim` (over
/// InMemoryBus), one in each `mitl-heavy` / `mitl-agile` process (over DDS).
#include <memory>
#include <string>

#include "mitl/model/scenario.hpp"
#include "mitl/runtime/agent.hpp"
#include "mitl/runtime/in_memory_bus.hpp"

namespace mitl {

/// A scenario as one robot may know it: map, regions, named cells, roster, and only its own
/// mission (everyone else's mission text is erased).
Scenario restrict_to_robot(const Scenario& scenario, const std::string& robot);
/// HeavyAgent or AgileAgent for `robot`, built from restrict_to_robot(scenario, robot).
/// Throws InvalidArgument for an unknown robot.
std::unique_ptr<Agent> make_agent(const Scenario& scenario, const std::string& robot);
/// A single-process bus with one agent per robot of the scenario (make_agent), each prepared
/// (Agent::prepare).
InMemoryBus in_memory_bus_for(const Scenario& scenario);

}  // namespace mitl
