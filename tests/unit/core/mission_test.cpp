// Missions with unbounded windows F[a,inf) / G[a,inf): analysis (ticks, classification, bounds
// that would collide with kTickInfinity), the world's default run length, and the verdict on a
// recorded run.
#include <gtest/gtest.h>

#include <string>

#include "mitl/formula/mission.hpp"
#include "mitl/world/world.hpp"

namespace mitl {
namespace {

// Two heavy robots, two ticks per time unit. W.0 is (0,0), V.0 is (0,3).
constexpr const char* kYaml = R"(name: unbounded
ticks_per_unit: 2
map: |
  ......
  .#....
  ......
regions:
  W: {rows: [0, 2], cols: [0, 2]}
  V: {rows: [0, 2], cols: [3, 5]}
robots:
  R1: {kind: heavy, start: [0, 0], region: W, sensing_radius: 1}
  R2: {kind: heavy, start: [0, 3], region: V, sensing_radius: 1}
)";

Scenario scenario() {
  auto sc = load_scenario(kYaml, "unbounded.yaml");
  EXPECT_TRUE(sc.ok()) << (sc.ok() ? "" : sc.error().format());
  return sc.value();
}

Mission analyze_ok(const Scenario& sc, const std::string& robot, const std::string& text) {
  auto m = analyze_mission(sc, robot, text, /*from_scenario=*/false);
  EXPECT_TRUE(m.ok()) << text << ": " << (m.ok() ? "" : m.error().format());
  return m.ok() ? m.value() : Mission{};
}

Diagnostic analyze_err(const Scenario& sc, const std::string& robot, const std::string& text) {
  auto m = analyze_mission(sc, robot, text, /*from_scenario=*/false);
  EXPECT_FALSE(m.ok()) << text << " unexpectedly analyzes";
  return m.ok() ? Diagnostic{} : m.error();
}

TEST(MissionUnbounded, AnalyzeGivesInfiniteHi) {
  const Scenario sc = scenario();
  const Mission m = analyze_ok(sc, "R1", "F[2,inf) R1@W.0 & G[1.5,inf] R1@(2,2) & G[0,3] R1@(0,0)");
  ASSERT_EQ(m.terms.size(), 3u);
  EXPECT_EQ(m.terms[0].kind, TermKind::Eventually);
  EXPECT_TRUE(m.terms[0].interval.unbounded());
  EXPECT_EQ(m.terms[0].interval, (Interval{{2, 0}, TimeValue::infinity()}));
  EXPECT_EQ(m.terms[0].lo, 4);
  EXPECT_EQ(m.terms[0].hi, kTickInfinity);
  EXPECT_EQ(m.terms[0].cls, TermClass::Own);
  // [a,inf] is read as [a,inf).
  EXPECT_EQ(m.terms[1].kind, TermKind::Always);
  EXPECT_TRUE(m.terms[1].interval.unbounded());
  EXPECT_EQ(m.terms[1].lo, 3);
  EXPECT_EQ(m.terms[1].hi, kTickInfinity);
  // Finite windows are unchanged.
  EXPECT_FALSE(m.terms[2].interval.unbounded());
  EXPECT_EQ(m.terms[2].lo, 0);
  EXPECT_EQ(m.terms[2].hi, 6);
}

TEST(MissionUnbounded, ClassifiesCollabAndMeetTerms) {
  const Scenario sc = scenario();
  const Mission m = analyze_ok(sc, "R1", "G[0,inf) R2@V.0 & F[1,\xE2\x88\x9E) (R2@(2,3) & R1@(2,2))");
  ASSERT_EQ(m.terms.size(), 2u);
  EXPECT_EQ(m.terms[0].cls, TermClass::Collab);
  EXPECT_EQ(m.terms[0].hi, kTickInfinity);
  EXPECT_EQ(m.terms[1].cls, TermClass::Meet);
  EXPECT_EQ(m.terms[1].own_atom().robot, "R1");
  EXPECT_EQ(m.terms[1].lo, 2);
  EXPECT_EQ(m.terms[1].hi, kTickInfinity);
}

TEST(MissionUnbounded, BoundsThatCollideWithTheSentinelAreTooLarge) {
  const Scenario sc = scenario();
  // 2^59 - 1 units = 2^60 - 2 ticks stays below kTickInfinity = 2^60 ticks.
  const Mission ok = analyze_ok(sc, "R1", "F[0,576460752303423487] R1@W.0");
  ASSERT_EQ(ok.terms.size(), 1u);
  EXPECT_EQ(ok.terms[0].hi, kTickInfinity - 2);
  // 2^59 units = kTickInfinity ticks: a finite end the planner would take for inf.
  Diagnostic d = analyze_err(sc, "R1", "G[1,2] R1@W.0 & F[0,576460752303423488] R1@W.0");
  EXPECT_NE(d.message.find("too large"), std::string::npos) << d.message;
  EXPECT_EQ(d.caret_begin, 16);
  // A lower bound at or past kTickInfinity ticks under an unbounded end: lo > hi in ticks.
  d = analyze_err(sc, "R1", "F[576460752303423488,inf) R1@W.0");
  EXPECT_NE(d.message.find("too large"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("[576460752303423488,inf)"), std::string::npos) << d.message;
  // A finite lower bound off the tick grid is still an error, printed canonically.
  d = analyze_err(sc, "R1", "F[0.25,inf] R1@W.0");
  EXPECT_NE(d.message.find("[0.25,inf)"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("tick grid"), std::string::npos) << d.message;
}

TEST(MissionUnbounded, DefaultEndTickUsesTheStartOfAnUnboundedWindow) {
  Scenario sc = scenario();
  // Heavy step = ticks_per_unit = 2. Window ends 6 (G[0,3]) and 10 (start of F[5,inf)).
  sc.robots[0].mission = "G[0,3] R1@W.0 & F[5,inf) R1@(2,2)";
  EXPECT_EQ(default_end_tick(sc), 12);
  sc.robots[0].mission = "G[1,inf) R1@W.0";
  EXPECT_EQ(default_end_tick(sc), 4);
  // The finite end wins when it is later than the unbounded window's start.
  sc.robots[1].mission = "F[0,20] R2@V.0";
  EXPECT_EQ(default_end_tick(sc), 42);
}

TEST(MissionUnbounded, VerdictJudgesTheParkedTail) {
  Scenario sc = scenario();
  sc.robots[0].mission = "G[1,inf) R1@W.0 & F[3,inf) R1@(0,0)";
  sc.robots[1].mission = "G[0,inf) R2@V.0";
  std::map<std::string, TimedPath> paths{{"R1", {{0, 0}, {0, 0}}}, {"R2", {{0, 3}}}};
  auto v = evaluate_missions(sc, paths);
  EXPECT_TRUE(v.at("R1").satisfied);
  EXPECT_TRUE(v.at("R2").satisfied);
  ASSERT_EQ(v.at("R1").terms.size(), 2u);
  EXPECT_EQ(v.at("R1").terms[0].term, "G[1,inf) R1@W.0");
  // R2 leaves V.0 at the end of its path: G[0,inf) breaks in the tail.
  paths["R2"] = {{0, 3}, {0, 3}, {0, 4}};
  v = evaluate_missions(sc, paths);
  EXPECT_TRUE(v.at("R1").satisfied);
  EXPECT_FALSE(v.at("R2").satisfied);
}

}  // namespace
}  // namespace mitl
