// Decomposition (Alg. 1): Table I of the paper, linear vs binary scan of a', no-solution cases.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "mitl/exchange/decompose.hpp"
#include "mitl/formula/formula_parser.hpp"
#include "mitl/formula/monitor.hpp"

namespace mitl {
namespace {

const std::string kRoot = MITL_SOURCE_DIR;

Scenario paper() {
  auto sc = load_scenario_file(kRoot + "/deploy/scenarios/paper_case_study.yaml");
  EXPECT_TRUE(sc.ok()) << (sc.ok() ? "" : sc.error().format());
  return sc.value();
}

Formula parse(const std::string& s) {
  auto f = parse_formula(s);
  EXPECT_TRUE(f.ok()) << s;
  return f.value();
}

Decomposition run(const Scenario& sc, const std::string& robot, ScanMethod m) {
  auto mission = analyze_mission(sc, robot, sc.robot(robot)->mission);
  EXPECT_TRUE(mission.ok());
  auto d = decompose(sc, mission.value(), m);
  EXPECT_TRUE(d.ok()) << robot;
  return d.value();
}

// The independent task's run, checked by the monitor (not by the planner's bookkeeping).
void expect_plan_satisfies(const Scenario& sc, const Decomposition& d) {
  Monitor mon(JointRun{{{d.robot, d.path}}}, sc.ticks_per_unit);
  EXPECT_TRUE(mon.holds(independent_formula(d))) << d.robot;
  const Region* reg = sc.region(sc.robot(d.robot)->region);
  for (const Cell& c : d.path) EXPECT_TRUE(reg->contains(c)) << d.robot << " leaves its region at " << to_string(c);
}

TEST(Decompose, PaperTableI) {
  const Scenario sc = paper();
  std::ifstream f(kRoot + "/tests/data/case_study_1.json");
  const auto ref = nlohmann::json::parse(f)["paper_decomposition_table_I"];
  for (const auto& [robot, row] : ref.items()) {
    const Decomposition d = run(sc, robot, ScanMethod::Binary);
    EXPECT_TRUE(equal(independent_formula(d), parse(row["independent_task"].get<std::string>())))
        << robot << ": " << to_string(independent_formula(d));
    ASSERT_EQ(d.requests.size(), row["requests"].size()) << robot;
    for (const auto& [target, text] : row["requests"].items()) {
      ASSERT_TRUE(d.requests.count(target)) << robot << " -> " << target;
      EXPECT_TRUE(equal(terms_formula(d.requests.at(target)), parse(text.get<std::string>())))
          << robot << " -> " << target << ": " << to_string(terms_formula(d.requests.at(target)));
    }
    expect_plan_satisfies(sc, d);
  }
}

TEST(Decompose, LinearAndBinaryScanAgreeOnPaper) {
  const Scenario sc = paper();
  for (const char* r : {"R1", "R2", "R3", "R4"}) {
    const Decomposition a = run(sc, r, ScanMethod::Linear);
    const Decomposition b = run(sc, r, ScanMethod::Binary);
    EXPECT_TRUE(equal(independent_formula(a), independent_formula(b))) << r;
  }
}

// A scenario where the promise cannot start at a: R1 must first be at (0,0) during [0,4] and the
// meeting cell (0,7) is 7 moves away, so the earliest promise start is a' = 4 + 7 = 11.
Scenario late_meet(const std::string& window) {
  const std::string yaml = R"y(name: late-meet
ticks_per_unit: 1
map: |
  ........
  ........
regions:
  W1: {rows: [0, 0], cols: [0, 7]}
  W1b: {rows: [1, 1], cols: [0, 7]}
robots:
  R1: {kind: heavy, start: [0, 0], region: W1, sensing_radius: 1,
       mission: "G[0,4] R1@(0,0) & F)y" + window + R"y( (R1@(0,7) & R2@(0,7))"}
  R2: {kind: heavy, start: [1, 7], region: W1b, sensing_radius: 1}
)y";
  auto sc = load_scenario(yaml, "late_meet.yaml");
  EXPECT_TRUE(sc.ok()) << (sc.ok() ? "" : sc.error().format());
  return sc.value();
}

TEST(Decompose, FMeetPromiseStartsAtEarliestFeasibleTime) {
  const Scenario sc = late_meet("[5,20]");
  for (ScanMethod m : {ScanMethod::Linear, ScanMethod::Binary}) {
    const Decomposition d = run(sc, "R1", m);
    EXPECT_TRUE(equal(independent_formula(d), parse("G[0,4] R1@(0,0) & G[11,20] R1@(0,7)")))
        << to_string(independent_formula(d));
    EXPECT_TRUE(equal(terms_formula(d.requests.at("R2")), parse("F[11,20] R2@(0,7)")));
    expect_plan_satisfies(sc, d);
  }
  // The binary search needs fewer syntheses than the scan over 16 candidates.
  EXPECT_LT(run(sc, "R1", ScanMethod::Binary).syntheses, run(sc, "R1", ScanMethod::Linear).syntheses);
}

TEST(Decompose, RandomWindowsLinearEqualsBinary) {
  for (int a = 0; a <= 14; ++a)
    for (int len = 0; len <= 8; ++len) {
      const Scenario sc = late_meet("[" + std::to_string(a) + "," + std::to_string(a + len) + "]");
      auto mission = analyze_mission(sc, "R1", sc.robot("R1")->mission);
      ASSERT_TRUE(mission.ok());
      auto lin = decompose(sc, mission.value(), ScanMethod::Linear);
      auto bin = decompose(sc, mission.value(), ScanMethod::Binary);
      ASSERT_EQ(lin.ok(), bin.ok()) << a << "," << len;
      // Feasible exactly when the window ends no earlier than the earliest arrival at tick 11.
      EXPECT_EQ(lin.ok(), a + len >= 11) << a << "," << len;
      if (lin.ok()) {
        EXPECT_TRUE(equal(independent_formula(lin.value()), independent_formula(bin.value())));
      }
    }
}

TEST(Decompose, InfeasibleIndependentTaskNamesConflict) {
  const Scenario sc = late_meet("[5,8]");
  auto mission = analyze_mission(sc, "R1", sc.robot("R1")->mission);
  ASSERT_TRUE(mission.ok());
  auto d = decompose(sc, mission.value());
  ASSERT_FALSE(d.ok());
  ASSERT_EQ(d.error().conflict.size(), 2u);
  EXPECT_EQ(d.error().conflict[0], "G[0,4] R1@(0,0)");
  EXPECT_EQ(d.error().conflict[1], "G[8,8] R1@(0,7)");
}

}  // namespace
}  // namespace mitl
