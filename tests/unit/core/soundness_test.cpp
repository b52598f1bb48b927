// Theorem IV-1 as a property: on thousands of random scenarios built to stress acceptance
// (tests/support/soundness_scenario.hpp), the decentralized run never throws, its trace passes
// check_trace(), and whenever every request was accepted every mission holds, judged by the
// Monitor on the recorded run. The requests are computed here with decompose() from each
// robot's own mission, so a request that was never delivered breaks the premise.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <utility>

#include "support/in_process_run.hpp"
#include "support/replan_invariant.hpp"
#include "support/soundness_scenario.hpp"
#include "mitl/exchange/decompose.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/world/lockstep.hpp"
#include "mitl/trace/trace.hpp"

namespace mitl {
namespace {

int runs_from_env(int fallback) {
  const char* v = std::getenv("MITL_SOUNDNESS_RUNS");
  return v ? std::max(1, std::atoi(v)) : fallback;
}

/// First seed of the family (MITL_SOUNDNESS_SEED, default 1): other seeds, same property.
std::uint64_t first_seed() {
  const char* v = std::getenv("MITL_SOUNDNESS_SEED");
  return v ? std::strtoull(v, nullptr, 10) : 1;
}

struct Tally {
  int runs = 0;
  int premise = 0;        ///< every request accepted (and every robot had a plan)
  int with_requests = 0;  ///< ... among runs that had at least one request
  int rejected = 0;       ///< runs with some request refused
  int many_f = 0;         ///< runs with a robot beyond the exact planner's F limit
  std::map<std::string, int> reasons;
};

TEST(Soundness, EveryRequestAcceptedImpliesEveryMissionHolds) {
  const int runs = runs_from_env(5000);
  Tally tally;
  for (std::uint64_t seed = first_seed(); seed < first_seed() + static_cast<std::uint64_t>(runs); ++seed) {
    const std::string yaml = testing::soundness_scenario_yaml(seed);
    auto loaded = load_scenario(yaml, "soundness.yaml");
    ASSERT_TRUE(loaded.ok()) << "seed " << seed << ": " << loaded.error().format() << "\n" << yaml;
    const Scenario& sc = loaded.value();
    for (const RobotSpec& r : sc.robots) {
      if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
      auto m = analyze_mission(sc, r.name, r.mission);
      ASSERT_TRUE(m.ok()) << "seed " << seed << ": " << m.error().format();
      int fs = 0;
      for (const MissionTerm& t : m->terms) fs += t.kind == TermKind::Eventually && t.cls == TermClass::Own;
      if (fs > 20) ++tally.many_f;
    }
    // The requests each robot issues, from its own mission alone.
    bool every_plan = true;
    const std::set<std::pair<std::string, std::string>> expected = testing::mission_requests(sc, every_plan);
    testing::InProcessRun run;
    try {
      run = testing::run_in_process(sc);
    } catch (const std::exception& e) {
      FAIL() << "seed " << seed << " threw: " << e.what() << "\n" << yaml;
    }
    const Recording& rec = run.rec;
    const TraceProblems problems = check_trace(run.trace);
    ASSERT_TRUE(problems.problems.empty()) << "seed " << seed << ": " << problems.problems.front() << "\n" << yaml;
    ++tally.runs;

    std::set<std::pair<std::string, std::string>> accepted;
    bool refused = false;
    for (const TraceEvent& e : rec.events) {
      if (e.type == mitl::EventKind::NoSolution) every_plan = false;
      if (e.type != mitl::EventKind::Replan) continue;
      ASSERT_EQ(e.outcomes.size(), e.requests.size()) << "seed " << seed;
      for (std::size_t i = 0; i < e.requests.size(); ++i) {
        ++tally.reasons[to_string(e.outcomes[i].reason)];
        if (e.outcomes[i].accepted) accepted.insert({e.robot, e.requests[i]});
        else refused = true;
      }
    }
    if (refused) ++tally.rejected;
    const bool premise = every_plan && std::includes(accepted.begin(), accepted.end(), expected.begin(), expected.end());
    if (!premise) continue;
    ++tally.premise;
    if (!expected.empty()) ++tally.with_requests;
    for (const auto& [robot, v] : rec.verdict) {
      std::string violated;
      for (const auto& t : v.terms)
        if (!t.satisfied) violated += " [" + t.term + "]";
      EXPECT_TRUE(v.satisfied) << "seed " << seed << ": every request was accepted but " << robot << " violates"
                               << violated << "\n"
                               << yaml;
    }
  }
  std::cout << "[ soundness ] " << tally.runs << " runs; every request accepted in " << tally.premise << " ("
            << tally.with_requests << " of them with requests), some refused in " << tally.rejected << ", "
            << tally.many_f << " robots beyond 20 F terms; outcomes:";
  for (const auto& [r, n] : tally.reasons) std::cout << " " << r << "=" << n;
  std::cout << "\n";
  EXPECT_GT(tally.with_requests, runs / 10);
  EXPECT_GT(tally.reasons["past"], 0);
}

// The replanning invariant on the same family: at every third tick after each robot's last
// replan, replanning what it follows (no new request) never fails and never settles later.
TEST(Soundness, ReplanningWithNoNewRequestNeverFailsNorSettlesLater) {
  const int runs = std::max(1, runs_from_env(5000) / 10);
  int checked = 0;
  for (std::uint64_t seed = first_seed(); seed < first_seed() + static_cast<std::uint64_t>(runs); ++seed) {
    auto loaded = load_scenario(testing::soundness_scenario_yaml(seed), "soundness.yaml");
    ASSERT_TRUE(loaded.ok());
    World world(loaded.value());
    InMemoryBus bus = in_memory_bus_for(loaded.value());
    run_world(world, bus);
    checked += testing::check_replan_never_later(loaded.value(), world.recording(), 3);
    if (::testing::Test::HasFailure()) FAIL() << "seed " << seed;
  }
  std::cout << "[ soundness ] " << checked << " replans with no new request over " << runs << " scenarios\n";
  EXPECT_GT(checked, runs);
}

}  // namespace
}  // namespace mitl
