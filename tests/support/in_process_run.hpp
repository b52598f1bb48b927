#pragma once
// Shared by the property tests over random scenarios (soundness, online tasks): the requests
// the missions issue by decompose(), and one run in one process with its trace.
#include <set>
#include <string>
#include <utility>

#include "mitl/agents/make_agent.hpp"
#include "mitl/exchange/decompose.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/trace/trace.hpp"
#include "mitl/world/lockstep.hpp"

namespace mitl::testing {

/// The requests (target, formula) each heavy robot's mission issues, from its own mission
/// alone; `every_plan` is cleared when some robot's independent task has no solution.
inline std::set<std::pair<std::string, std::string>> mission_requests(const Scenario& sc, bool& every_plan) {
  std::set<std::pair<std::string, std::string>> expected;
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    auto d = decompose(sc, analyze_mission(sc, r.name, r.mission).value());
    if (!d) {
      every_plan = false;
      continue;
    }
    for (const auto& [target, terms] : d->requests) expected.insert({target, to_string(terms_formula(terms))});
  }
  return expected;
}

/// A run of `sc` over the in-memory bus.
struct InProcessRun {
  Recording rec;
  std::string trace;  ///< write_trace() of it
};

inline InProcessRun run_in_process(const Scenario& sc) {
  World world(sc);
  InMemoryBus bus = in_memory_bus_for(sc);
  run_world(world, bus);
  InProcessRun out;
  out.rec = world.recording();
  out.trace = write_trace(sc, out.rec, RunInfo{});
  return out;
}

}  // namespace mitl::testing
