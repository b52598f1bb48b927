// scenario_sweep() (core/include/mitl/exchange/scenario_sweep.hpp): Eq. 8 and the exact evasion
// check for every agile robot over the regions it sweeps, and the derived ticks_per_unit that
// the most demanding agile robot decides.
#include "mitl/exchange/scenario_sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

#include "mitl/exchange/agile_plan.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {
namespace {

std::string slurp(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// deploy/scenarios/three_agile.yaml with `from` replaced by `to` (each must occur).
Scenario three_agile(const std::vector<std::pair<std::string, std::string>>& edits) {
  std::string yaml = slurp(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/three_agile.yaml");
  for (const auto& [from, to] : edits) {
    const auto at = yaml.find(from);
    if (at == std::string::npos) {
      ADD_FAILURE() << "no '" << from << "' in three_agile.yaml";
      continue;
    }
    yaml.replace(at, from.size(), to);
  }
  auto sc = load_scenario(yaml, "three_agile.yaml");
  if (!sc.ok()) {
    ADD_FAILURE() << sc.error().format();
    return {};
  }
  return std::move(sc.value());
}

const std::string kR5 = "R5: {kind: agile, start: [19, 4], sensing_radius: 2, hatch: 2}";

TEST(ScenarioSweep, OneAgileRobotIsJudgedOverEveryRegionAsBefore) {
  auto sc = load_scenario_file(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml");
  ASSERT_TRUE(sc.ok());
  const ScenarioSweep sw = scenario_sweep(sc.value()).value();
  ASSERT_EQ(sw.detection.size(), 1u);
  const AgileDetection& d = sw.detection.front();
  EXPECT_EQ(d.robot, "R0");
  EXPECT_EQ(d.regions, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(d.eq8_holds, sw.bounds.eq8_holds);
  EXPECT_DOUBLE_EQ(d.eq8_required_ratio, sw.bounds.eq8_required_ratio);
  EXPECT_DOUBLE_EQ(d.eq8_actual_ratio, sw.bounds.eq8_actual_ratio);
  EXPECT_EQ(d.exact_holds, sw.exact_holds);
  ASSERT_EQ(d.at_actual.size(), sw.at_actual.size());
  for (std::size_t i = 0; i < d.at_actual.size(); ++i) EXPECT_EQ(d.at_actual[i].verdict, sw.at_actual[i].verdict);
  EXPECT_TRUE(sw.eq8_all_hold);
  EXPECT_TRUE(sw.exact_all_hold);
}

TEST(ScenarioSweep, EveryAgileRobotIsJudgedOverItsOwnRegions) {
  // R5 collects W4 and W3 (partition); with r0 = 1 and h_a = 1 it needs (2*10 + 1) / (2 - 1) = 21,
  // while ticks_per_unit 11 and a move every 2 ticks give it 5.5: it alone fails Eq. 8, and
  // the exact check finds an escape in both its regions.
  const Scenario sc =
      three_agile({{"exchange: paper", "exchange: paper\nticks_per_unit: 11"},
                   {kR5, "R5: {kind: agile, start: [19, 4], sensing_radius: 1, hatch: 1, step_ticks: 2}"}});
  const ScenarioSweep sw = scenario_sweep(sc).value();
  const AgilePlan plan = agile_plan(sc);
  ASSERT_EQ(sw.detection.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    const AgileDetection& d = sw.detection[k];
    SCOPED_TRACE(d.robot);
    EXPECT_EQ(d.robot, plan.shares[k].robot);
    std::vector<int> chain = plan.shares[k].chain;
    std::sort(chain.begin(), chain.end());
    EXPECT_EQ(d.regions, chain);  // partition delivers in the chain it collected
    EXPECT_EQ(d.at_actual.size(), d.regions.size());
    EXPECT_DOUBLE_EQ(d.eq8_actual_ratio, k == 1 ? 5.5 : 11.0);
  }
  EXPECT_TRUE(sw.detection[0].eq8_holds);
  EXPECT_FALSE(sw.detection[1].eq8_holds);
  EXPECT_DOUBLE_EQ(sw.detection[1].eq8_required_ratio, 21.0);
  EXPECT_FALSE(sw.detection[1].exact_holds);
  for (const EvasionResult& r : sw.detection[1].at_actual) EXPECT_EQ(r.verdict, Evasion::Escapes);
  EXPECT_TRUE(sw.detection[2].eq8_holds);
  EXPECT_TRUE(sw.detection[2].exact_holds);
  EXPECT_FALSE(sw.eq8_all_hold);
  EXPECT_FALSE(sw.exact_all_hold);
  // The first robot's own fields are unchanged by the others.
  EXPECT_TRUE(sw.bounds.eq8_holds);
  EXPECT_TRUE(sw.exact_holds);
}

TEST(ScenarioSweep, TheExactCheckMayProveWhatEq8CannotForOneRobot) {
  // R5 at ratio 11 needs 21 by Eq. 8 (sufficient only); the exact check proves detection.
  const Scenario sc = three_agile({{"exchange: paper", "exchange: paper\nticks_per_unit: 11"},
                                   {kR5, "R5: {kind: agile, start: [19, 4], sensing_radius: 1, hatch: 1}"}});
  const ScenarioSweep sw = scenario_sweep(sc).value();
  EXPECT_FALSE(sw.detection[1].eq8_holds);
  EXPECT_TRUE(sw.detection[1].exact_holds);
  EXPECT_FALSE(sw.eq8_all_hold);
  EXPECT_TRUE(sw.exact_all_hold);
}

TEST(ScenarioSweep, StaggeredRobotsSweepEveryRegionWithAHeavyRobot) {
  const Scenario sc = three_agile({{"agile_strategy: partition", "agile_strategy: staggered"}});
  const ScenarioSweep sw = scenario_sweep(sc, false).value();
  ASSERT_EQ(sw.detection.size(), 3u);
  for (const AgileDetection& d : sw.detection) {
    EXPECT_EQ(d.regions, (std::vector<int>{0, 1, 2, 3})) << d.robot;
    EXPECT_TRUE(d.eq8_holds) << d.robot;
    EXPECT_TRUE(d.at_actual.empty()) << d.robot << ": the exact checks were not asked for";
  }
  EXPECT_TRUE(sw.eq8_all_hold);
  EXPECT_FALSE(sw.exact_all_hold);  // not run
}

TEST(ScenarioSweep, TheMostDemandingAgileRobotDerivesTicksPerUnit) {
  // R5 needs ratio 21 and moves every 2 ticks: ticks_per_unit 42, so that every robot meets Eq. 8.
  const Scenario sc =
      three_agile({{kR5, "R5: {kind: agile, start: [19, 4], sensing_radius: 1, hatch: 1, step_ticks: 2}"}});
  EXPECT_EQ(sc.ticks_per_unit, 42);
  const ScenarioSweep sw = scenario_sweep(sc, false).value();
  EXPECT_TRUE(sw.eq8_all_hold);
  EXPECT_DOUBLE_EQ(sw.detection[1].eq8_actual_ratio, 21.0);
}

TEST(ScenarioSweep, AnAgileRobotWithoutRegionsHasNothingToMeet) {
  // Five agile robots and four regions with a heavy robot: the last one's chain is empty.
  const Scenario sc = three_agile(
      {{"  R6: {kind: agile, start: [10, 10], sensing_radius: 2, hatch: 2}\n",
        "  R6: {kind: agile, start: [10, 10], sensing_radius: 2, hatch: 2}\n"
        "  R7: {kind: agile, start: [5, 5], sensing_radius: 2, hatch: 2}\n"
        "  R8: {kind: agile, start: [15, 15], sensing_radius: 1, hatch: 2}\n"}});
  const ScenarioSweep sw = scenario_sweep(sc).value();
  ASSERT_EQ(sw.detection.size(), 5u);
  const AgileDetection& last = sw.detection.back();
  EXPECT_EQ(last.robot, "R8");
  EXPECT_TRUE(last.regions.empty());
  EXPECT_TRUE(last.eq8_possible);  // h_a >= 2 r0, but it sweeps nothing
  EXPECT_TRUE(last.eq8_holds);
  EXPECT_TRUE(last.exact_holds);
  EXPECT_TRUE(sw.eq8_all_hold);
  EXPECT_TRUE(sw.exact_all_hold);
}

TEST(ScenarioSweep, FastestHeavyRobotDecides) {
  // R1 is slow enough for Eq. 8 (11 ticks per move); R2, the fastest, decides.
  const std::string head = R"(name: fastest
ticks_per_unit: 11
map: |
  ....................
  ....................
  ....................
  ....................
  ....................
  ....................
  ....................
  ....................
  ....................
  ....................
regions:
  A: {rows: [0, 9], cols: [0, 9]}
  B: {rows: [0, 9], cols: [10, 19]}
robots:
  R0: {kind: agile, start: [0, 0], sensing_radius: 2, hatch: 2}
  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 3}
)";
  auto with_r2 = [&](int step) {
    auto sc = load_scenario(head + "  R2: {kind: heavy, start: [0, 10], region: B, sensing_radius: 1, step_ticks: " +
                            std::to_string(step) + "}\n");
    EXPECT_TRUE(sc.ok()) << sc.error().format();
    return scenario_sweep(sc.value()).value();
  };
  // 8 < 11: Eq. 8 fails, but the exact check proves every ratio from 7 up in open 10x10
  // regions, 8 included.
  const ScenarioSweep s8 = with_r2(8);
  EXPECT_EQ(s8.heavy_step, 8);
  EXPECT_DOUBLE_EQ(s8.heavy_radius, 1.0);
  EXPECT_DOUBLE_EQ(s8.bounds.eq8_actual_ratio, 8.0);
  EXPECT_FALSE(s8.bounds.eq8_holds);
  ASSERT_EQ(s8.exact.size(), 2u);
  for (const ExactRatio& e : s8.exact) EXPECT_EQ(e.min_ratio, 7);
  EXPECT_TRUE(s8.exact_holds);
  // 6: both fail, and the exact check names an escape.
  const ScenarioSweep s6 = with_r2(6);
  EXPECT_FALSE(s6.bounds.eq8_holds);
  EXPECT_FALSE(s6.exact_holds);
  EXPECT_EQ(s6.at_actual[0].verdict, Evasion::Escapes);
  // Without R2 the slowest and the fastest coincide and Eq. 8 holds.
  auto slow = load_scenario(head);
  ASSERT_TRUE(slow.ok()) << slow.error().format();
  const auto s11 = scenario_sweep(slow.value(), false);
  EXPECT_EQ(s11->heavy_step, 11);
  EXPECT_TRUE(s11->bounds.eq8_holds);
  EXPECT_TRUE(s11->exact.empty());
}

}  // namespace
}  // namespace mitl
