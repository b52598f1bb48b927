// The update rule of Sec. IV-4 judged on the whole window (replan.hpp): requests whose window
// is already lost are refused, F terms met in the past are credited, a replan inside a step
// continues the running run, and a replan with no new request never settles later. Every plan
// is checked here by the Monitor on the recorded past followed by the plan.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "support/replan_invariant.hpp"
#include "mitl/agents/heavy_agent.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/planning/replan.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/world/lockstep.hpp"
#include "mitl/model/wts.hpp"

namespace mitl {
namespace {

const std::string kRoot = MITL_SOURCE_DIR;

/// A 1x8 corridor in one region, one heavy robot, `k` ticks per unit and per step.
Scenario corridor(int k, const std::string& mission = "") {
  const std::string yaml = "name: corridor\nticks_per_unit: " + std::to_string(k) +
                           "\nmap: |\n  ........\n  ........\nregions:\n  A: {rows: [0, 1], cols: [0, 7]}\n"
                           "robots:\n  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1, mission: \"" +
                           mission + "\"}\n";
  auto sc = load_scenario(yaml, "corridor.yaml");
  EXPECT_TRUE(sc.ok()) << (sc.ok() ? "" : sc.error().format());
  return sc.value();
}

std::vector<MissionTerm> terms_of(const Scenario& sc, const std::string& text) {
  auto m = analyze_mission(sc, "R1", text, false);
  EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().format());
  return m.value().terms;
}

/// History: the robot stood on `cells[k]` at tick k.
std::vector<Cell> row0(std::initializer_list<int> cols) {
  std::vector<Cell> out;
  for (int c : cols) out.push_back({0, c});
  return out;
}

std::vector<Cell> repeat(Cell c, int n) { return std::vector<Cell>(static_cast<std::size_t>(n), c); }

UpdateResult offer(const Scenario& sc, const Wts& wts, const std::vector<Cell>& history, Tick now,
                   const std::vector<MissionTerm>& held, const std::vector<std::string>& requests) {
  UpdateInput in;
  in.scenario = &sc;
  in.robot = "R1";
  in.wts = &wts;
  in.now = now;
  const TimedPath past(history);
  in.history = &past;
  in.held = held;
  for (const auto& r : requests) in.offered.push_back(terms_of(sc, r));
  in.refused.resize(in.offered.size());
  return update_plan(in);
}

TEST(JudgePast, AlwaysNeedsEveryRecordedTickAndEventuallyOneVisit) {
  const Scenario sc = corridor(1);
  // At ticks 0..4 the robot was on (0,0),(0,1),(0,2),(0,2),(0,2).
  const std::vector<Cell> h = row0({0, 1, 2, 2, 2});
  EXPECT_EQ(judge_past(terms_of(sc, "G[2,9] R1@(0,2)")[0], TimedPath(h), 5), PastStatus::Open);
  EXPECT_EQ(judge_past(terms_of(sc, "G[1,9] R1@(0,2)")[0], TimedPath(h), 5), PastStatus::Lost);
  EXPECT_EQ(judge_past(terms_of(sc, "G[2,4] R1@(0,2)")[0], TimedPath(h), 5), PastStatus::Met);
  EXPECT_EQ(judge_past(terms_of(sc, "F[0,9] R1@(0,1)")[0], TimedPath(h), 5), PastStatus::Met);
  EXPECT_EQ(judge_past(terms_of(sc, "F[2,9] R1@(0,1)")[0], TimedPath(h), 5), PastStatus::Open);
  EXPECT_EQ(judge_past(terms_of(sc, "F[2,4] R1@(0,1)")[0], TimedPath(h), 5), PastStatus::Lost);
  // Tick `now` itself is not the past: the plan starts there.
  EXPECT_EQ(judge_past(terms_of(sc, "G[5,9] R1@(0,7)")[0], TimedPath(h), 5), PastStatus::Open);
}

TEST(Replan, AlwaysRequestWhoseWindowOpenedOffTheCellIsRefusedAsPast) {
  // G[10,40] R1@c delivered at t=14 while R1 stands on c, but it was elsewhere at t=10-11.
  const Scenario sc = corridor(1);
  const Wts wts = Wts::from_grid(sc.grid, 1);
  std::vector<Cell> h = repeat({0, 0}, 10);
  for (Cell c : row0({1, 2, 3, 3, 3})) h.push_back(c);  // ticks 10..14: reaches (0,3) at 12
  const UpdateResult r = offer(sc, wts, h, 14, {}, {"G[10,40] R1@(0,3)", "G[12,40] R1@(0,3)"});
  ASSERT_EQ(r.outcomes.size(), 2U);
  EXPECT_FALSE(r.outcomes[0].accepted);
  EXPECT_EQ(r.outcomes[0].reason, RejectReason::Past);
  EXPECT_NE(r.outcomes[0].detail.find("G[10,40] R1@(0,3)"), std::string::npos) << r.outcomes[0].detail;
  // The one whose window opened when it was already there is fine.
  EXPECT_TRUE(r.outcomes[1].accepted) << r.outcomes[1].detail;
  ASSERT_TRUE(r.plan);
  std::vector<Cell> run(h.begin(), h.begin() + 14);
  const std::vector<Cell> plan = r.plan->path.to_dense();
  run.insert(run.end(), plan.begin(), plan.end());
  EXPECT_TRUE(run_satisfies(sc, "R1", run, terms_of(sc, "G[12,40] R1@(0,3)")));
  EXPECT_FALSE(run_satisfies(sc, "R1", run, terms_of(sc, "G[10,40] R1@(0,3)")));
}

TEST(Replan, EventuallyRequestMetEarlierInItsWindowIsCreditedAndAddsNoObligation) {
  // R1 visited (0,6) at tick 6; at tick 12 it must be at (0,0) for G[12,20]. F[5,30] R1@(0,6)
  // is already met; planning it again would have to leave (0,0) after 20 and come back.
  const Scenario sc = corridor(1);
  const Wts wts = Wts::from_grid(sc.grid, 1);
  const std::vector<Cell> h = row0({0, 1, 2, 3, 4, 5, 6, 5, 4, 3, 2, 1, 0});
  const auto held = terms_of(sc, "G[12,30] R1@(0,0)");
  const UpdateResult r = offer(sc, wts, h, 12, held, {"F[5,30] R1@(0,6)", "F[13,30] R1@(0,6)"});
  EXPECT_TRUE(r.outcomes[0].accepted) << r.outcomes[0].detail;
  EXPECT_FALSE(r.outcomes[1].accepted);
  EXPECT_EQ(r.outcomes[1].reason, RejectReason::Conflict);
  EXPECT_NE(r.outcomes[1].detail.find("G[12,30] R1@(0,0)"), std::string::npos) << r.outcomes[1].detail;
  ASSERT_TRUE(r.plan);
  const std::vector<Cell> plan = r.plan->path.to_dense();
  EXPECT_TRUE(std::all_of(plan.begin(), plan.end(), [](Cell c) { return c == Cell{0, 0}; }));
}

TEST(Replan, MidStepDeliveryMayMoveAtTheNextBoundaryLikeTheRunningRun) {
  // K = 11. The running run leaves (0,0) at boundary 0 and stands on (0,1) from tick 11, where
  // G[1,2] (ticks 11..22) needs it. A request delivered at tick 5, inside the first step, is
  // met by the same first move; a planner that could only depart at tick 11 would refuse it.
  const Scenario sc = corridor(11);
  const Wts wts = Wts::from_grid(sc.grid, 11);
  const auto held = terms_of(sc, "G[1,2] R1@(0,1)");
  const std::vector<Cell> h = repeat({0, 0}, 6);  // ticks 0..5
  const UpdateResult r = offer(sc, wts, h, 5, held, {"F[2,3] R1@(0,2)"});
  ASSERT_TRUE(r.outcomes[0].accepted) << r.outcomes[0].detail;
  ASSERT_TRUE(r.plan);
  EXPECT_EQ(r.plan->path.at(6), (Cell{0, 1}));  // tick 11
  // And with no request the held term alone replans from the middle of the step.
  auto again = plan_from_history(sc, "R1", wts, TimedPath(h), 5, held);
  ASSERT_TRUE(again.ok()) << again.error().detail;
  EXPECT_EQ(again->path.at(6), (Cell{0, 1}));
}

TEST(Replan, EachRefusalNamesItsReason) {
  const Scenario sc = corridor(1);
  const Wts wts = Wts::from_grid(sc.grid, 1);
  const std::vector<Cell> h = repeat({0, 0}, 3);
  UpdateInput in;
  in.scenario = &sc;
  in.robot = "R1";
  in.wts = &wts;
  in.now = 2;
  const TimedPath past(h);
  in.history = &past;
  in.held = terms_of(sc, "G[3,9] R1@(0,0)");
  in.offered = {terms_of(sc, "F[3,12] R1@(0,7)"), {}, terms_of(sc, "F[3,60] R1@(1,7)")};
  in.refused = {std::nullopt, RequestOutcome{false, RejectReason::NotForMe, "addressed to R2"}, std::nullopt};
  const UpdateResult r = update_plan(in);
  EXPECT_EQ(r.outcomes[0].reason, RejectReason::Conflict);
  EXPECT_NE(r.outcomes[0].detail.find("G[3,9] R1@(0,0)"), std::string::npos) << r.outcomes[0].detail;
  EXPECT_EQ(r.outcomes[1].reason, RejectReason::NotForMe);
  EXPECT_TRUE(r.outcomes[2].accepted);
  // A planner out of budget refuses with Budget, never an exception.
  in.limits.max_exact_eventually = 2;  // three F terms are beyond this exact limit...
  in.limits.anytime_nodes = 0;         // ...and the anytime search gets no budget
  in.offered = {terms_of(sc, "F[10,300] R1@(1,1) & F[10,300] R1@(1,3) & F[10,300] R1@(1,5)")};
  in.refused.resize(1);
  const UpdateResult b = update_plan(in);
  EXPECT_EQ(b.outcomes[0].reason, RejectReason::Budget) << b.outcomes[0].detail;
  EXPECT_FALSE(b.plan);
}

TEST(Replan, HeavyAgentReportsAnOutcomePerDeliveredRequest) {
  const std::string yaml =
      "name: two\nticks_per_unit: 1\nmap: |\n  ........\n  ........\nregions:\n"
      "  A: {rows: [0, 1], cols: [0, 3]}\n  B: {rows: [0, 1], cols: [4, 7]}\nrobots:\n"
      "  R0: {kind: agile, start: [0, 1], sensing_radius: 2, hatch: 2}\n"
      "  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1, mission: \"G[3,9] R1@(0,0)\"}\n"
      "  R2: {kind: heavy, start: [0, 7], region: B, sensing_radius: 1, mission: \"\"}\n";
  auto sc = load_scenario(yaml, "two.yaml");
  ASSERT_TRUE(sc.ok()) << sc.error().format();
  HeavyAgent agent(restrict_to_robot(sc.value(), "R1"), "R1");
  Observation o;
  o.cell = {0, 0};
  (void)agent.step(o);
  o.tick = 1;
  RadioMessage m;
  m.sender = "R0";
  m.recipient = "R1";
  m.seq = 7;
  m.requests = {{"R2", "R1", "F[2,5] R1@(0,3)"},      // conflicts with G[3,9] R1@(0,0)
                {"R2", "R2", "F[2,5] R2@(0,5)"},      // not for R1
                {"R2", "R1", "F[2,5] R2@(0,5)"},      // constrains someone else
                {"R2", "R1", "F[2,5 R1@(0,3)"},       // does not parse
                {"R2", "R1", "F[10,20] R1@(1,3)"}};   // fine
  o.inbox = {m};
  const Decision d = agent.step(o);
  ASSERT_EQ(d.reports.size(), 1U);
  const AgentReport& rep = d.reports[0];
  ASSERT_EQ(rep.outcomes.size(), 5U);
  EXPECT_EQ(rep.outcomes[0].reason, RejectReason::Conflict);
  EXPECT_NE(rep.outcomes[0].detail.find("G[3,9] R1@(0,0)"), std::string::npos) << rep.outcomes[0].detail;
  EXPECT_EQ(rep.outcomes[1].reason, RejectReason::NotForMe);
  EXPECT_EQ(rep.outcomes[2].reason, RejectReason::OutsideFragment);
  EXPECT_EQ(rep.outcomes[3].reason, RejectReason::OutsideFragment);
  EXPECT_TRUE(rep.outcomes[4].accepted);
  EXPECT_TRUE(rep.accepted);
  // The acknowledgement says the same, request by request.
  ASSERT_EQ(d.outbox.size(), 1U);
  EXPECT_EQ(d.outbox[0].accepted, (std::vector<bool>{false, false, false, false, true}));
}

TEST(Replan, WithNoNewRequestNeverFailsAndNeverSettlesLaterAtAnyTickOfTheCaseStudy) {
  auto loaded = load_scenario_file(kRoot + "/deploy/scenarios/paper_case_study.yaml");
  ASSERT_TRUE(loaded.ok());
  const Scenario& sc = loaded.value();
  World world(sc);
  InMemoryBus bus = in_memory_bus_for(sc);
  run_world(world, bus);
  EXPECT_GT(testing::check_replan_never_later(sc, world.recording(), 1), 100);
}

}  // namespace
}  // namespace mitl
