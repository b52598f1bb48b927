// Tests of the lockstep world arbiter (core/src/world.cpp): move validation, radio gating over
// the links of the send tick, faults, drops, the default end tick and the final verdict.
#include "mitl/world/world.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "mitl/base/error.hpp"

namespace {

using mitl::Cell;
using mitl::Decision;
using mitl::MessageKind;
using mitl::Observation;
using mitl::RadioMessage;
using mitl::Request;
using mitl::RobotKind;
using mitl::RobotSpec;
using mitl::Scenario;
using mitl::Tick;
using mitl::TraceEvent;
using mitl::World;
using mitl::WorldFaults;

RobotSpec heavy(const std::string& name, Cell start, double radius = 1, int step = 1, std::string mission = "") {
  RobotSpec r;
  r.name = name;
  r.kind = RobotKind::Heavy;
  r.start = start;
  r.sensing_radius = radius;
  r.step_ticks = step;
  r.region = "W";
  r.mission = std::move(mission);
  return r;
}

RobotSpec agile(Cell start, double radius = 1, bool flies = true) {
  RobotSpec r;
  r.name = "R0";
  r.kind = RobotKind::Agile;
  r.start = start;
  r.sensing_radius = radius;
  r.step_ticks = 1;
  r.hatch = 1;
  r.flies = flies;
  return r;
}

Scenario scenario(const std::string& map, std::vector<RobotSpec> robots, int tpu = 1) {
  Scenario s;
  s.name = "hand-built";
  s.ticks_per_unit = tpu;
  s.grid = mitl::Grid::from_ascii(map).value();
  s.regions.push_back({"W", 0, s.grid.rows() - 1, 0, s.grid.cols() - 1});
  s.cells["DOCK"] = {0, 2};
  s.robots = std::move(robots);
  return s;
}

Decision stay(const World& w, const std::string& robot) {
  Decision d;
  d.tick = w.tick();
  d.next = w.observations().at(robot).cell;
  return d;
}

/// Decisions in which every live robot idles.
std::map<std::string, Decision> idle(const World& w) {
  std::map<std::string, Decision> out;
  for (const auto& name : w.alive()) out[name] = stay(w, name);
  return out;
}

RadioMessage requests(const std::string& from, const std::string& to, std::uint32_t seq) {
  RadioMessage m;
  m.sender = from;
  m.recipient = to;
  m.seq = seq;
  m.kind = MessageKind::Requests;
  m.requests.push_back(Request{from, "R2", "F[5,9] R2@(1,1)"});
  return m;
}

std::vector<TraceEvent> events_of(const World& w, const std::string& type) {
  std::vector<TraceEvent> out;
  for (const auto& e : w.recording().events)
    if (mitl::to_string(e.type) == type) out.push_back(e);
  return out;
}

const std::string kMap = "....\n.#..\n....\n";

TEST(World, IllegalMovesAreRefused) {
  const Scenario s = scenario(kMap, {heavy("R1", {0, 2}), heavy("R2", {0, 0}), heavy("R3", {0, 1}), heavy("R4", {2, 3})});
  World w(s, {}, 10);
  auto d = idle(w);
  d["R1"].next = {1, 3};   // diagonal
  d["R2"].next = {-1, 0};  // off the grid
  d["R3"].next = {1, 1};   // onto the obstacle
  d["R4"].next = {2, 1};   // two cells at once
  w.advance(d);
  const auto obs = w.observations();
  EXPECT_EQ(obs.at("R1").cell, (Cell{0, 2}));
  EXPECT_EQ(obs.at("R2").cell, (Cell{0, 0}));
  EXPECT_EQ(obs.at("R3").cell, (Cell{0, 1}));
  EXPECT_EQ(obs.at("R4").cell, (Cell{2, 3}));
  const auto bad = events_of(w, "invalid_move");
  ASSERT_EQ(bad.size(), 4U);
  EXPECT_EQ(bad[0].robot, "R1");
  EXPECT_EQ(bad[0].tick, 0);
  EXPECT_NE(bad[0].reason.find("4-adjacent"), std::string::npos);
  EXPECT_NE(bad[1].reason.find("grid"), std::string::npos);
  EXPECT_NE(bad[2].reason.find("obstacle"), std::string::npos);
  EXPECT_NE(bad[3].reason.find("4-adjacent"), std::string::npos);
  // A legal move goes through.
  d = idle(w);
  d["R1"].next = {0, 3};
  w.advance(d);
  EXPECT_EQ(w.observations().at("R1").cell, (Cell{0, 3}));
  EXPECT_EQ(w.recording().paths.at("R1").to_dense(), (std::vector<Cell>{{0, 2}, {0, 2}, {0, 3}}));
}

TEST(World, MovesOnlyAtStepBoundaries) {
  const Scenario s = scenario(kMap, {heavy("R1", {0, 0}, 1, 3)});
  World w(s, {}, 10);
  for (Tick t = 0; t < 3; ++t) {
    auto d = idle(w);
    d["R1"].next = {0, 1};
    w.advance(d);
  }
  // Ticks 0->1 and 1->2 are refused; 2->3 lands on the boundary 3.
  EXPECT_EQ(events_of(w, "invalid_move").size(), 2U);
  EXPECT_EQ(w.recording().paths.at("R1").to_dense(), (std::vector<Cell>{{0, 0}, {0, 0}, {0, 0}, {0, 1}}));
}

TEST(World, AgileFliesOverObstaclesButStaysOnTheGrid) {
  const Scenario s = scenario(kMap, {agile({0, 1})});
  World w(s, {}, 10);
  auto d = idle(w);
  d["R0"].next = {1, 1};
  w.advance(d);
  EXPECT_EQ(w.observations().at("R0").cell, (Cell{1, 1}));
  d = idle(w);
  d["R0"].next = {1, 0};
  w.advance(d);
  d = idle(w);
  d["R0"].next = {1, -1};
  w.advance(d);
  EXPECT_EQ(w.observations().at("R0").cell, (Cell{1, 0}));
  EXPECT_EQ(events_of(w, "invalid_move").size(), 1U);

  const Scenario grounded = scenario(kMap, {agile({0, 1}, 1, /*flies=*/false)});
  World g(grounded, {}, 10);
  d = idle(g);
  d["R0"].next = {1, 1};
  g.advance(d);
  EXPECT_EQ(g.observations().at("R0").cell, (Cell{0, 1}));
}

TEST(World, MessagesTravelOnlyOverTheLinksOfTheSendTick) {
  // R1 and R0 are 2 apart with radius 1: not linked at tick 0.
  const Scenario s = scenario(kMap, {agile({0, 2}), heavy("R1", {0, 0})});
  World w(s, {}, 10);
  EXPECT_TRUE(w.observations().at("R1").linked.empty());
  auto d = idle(w);
  d["R0"].next = {0, 1};  // linked at tick 1
  d["R1"].outbox.push_back(requests("R1", "R0", 1));
  w.advance(d);
  auto obs = w.observations();
  EXPECT_EQ(obs.at("R1").linked, (std::vector<std::string>{"R0"}));
  ASSERT_EQ(obs.at("R0").inbox.size(), 1U);
  EXPECT_EQ(obs.at("R0").inbox[0], requests("R1", "R0", 1));
  EXPECT_EQ(obs.at("R0").tick, 1);
  // Linked while deciding, but R0 leaves: at the send tick 2 there is no link.
  d = idle(w);
  d["R0"].next = {0, 2};
  d["R1"].outbox.push_back(requests("R1", "R0", 2));
  w.advance(d);
  EXPECT_TRUE(w.observations().at("R0").inbox.empty());
  const auto collect = events_of(w, "collect");
  ASSERT_EQ(collect.size(), 1U);
  EXPECT_EQ(collect[0].tick, 1);
  EXPECT_EQ(collect[0].from, "R1");
  EXPECT_EQ(collect[0].to, "R0");
  EXPECT_EQ(collect[0].requests, (std::vector<std::string>{"F[5,9] R2@(1,1)"}));
  const auto lost = events_of(w, "lost");
  ASSERT_EQ(lost.size(), 1U);
  EXPECT_EQ(lost[0].tick, 2);
  EXPECT_EQ(lost[0].seq, 2U);
  EXPECT_EQ(lost[0].reason, "not linked");
}

TEST(World, DeliverAckAndInboxOrder) {
  const Scenario s = scenario(kMap, {agile({0, 1}), heavy("R1", {0, 0}), heavy("R2", {0, 2})});
  World w(s, {}, 10);
  auto d = idle(w);
  d["R0"].outbox.push_back(requests("R0", "R1", 7));
  RadioMessage ack;
  ack.sender = "R2";
  ack.recipient = "R0";
  ack.seq = 3;
  ack.kind = MessageKind::Ack;
  ack.ack_seq = 9;
  ack.accepted = {true, false};
  d["R2"].outbox.push_back(ack);
  d["R1"].outbox.push_back(requests("R1", "R0", 4));
  w.advance(d);
  const auto obs = w.observations();
  // Sender roster order: R1 (second robot) before R2 (third).
  ASSERT_EQ(obs.at("R0").inbox.size(), 2U);
  EXPECT_EQ(obs.at("R0").inbox[0].sender, "R1");
  EXPECT_EQ(obs.at("R0").inbox[1], ack);
  ASSERT_EQ(obs.at("R1").inbox.size(), 1U);
  const auto& ev = w.recording().events;
  ASSERT_EQ(ev.size(), 3U);
  EXPECT_EQ(ev[0].type, mitl::EventKind::Deliver);
  EXPECT_EQ(ev[1].type, mitl::EventKind::Collect);
  EXPECT_EQ(ev[2].type, mitl::EventKind::Ack);
  EXPECT_EQ(ev[2].ack_seq, 9U);
  EXPECT_EQ(ev[2].accepted, (std::vector<bool>{true, false}));
}

TEST(World, ForgedAndMisaddressedMessagesAreRefused) {
  const Scenario s = scenario(kMap, {agile({0, 1}), heavy("R1", {0, 0})});
  World w(s, {}, 10);
  auto d = idle(w);
  d["R1"].outbox.push_back(requests("R0", "R1", 1));  // claims to be R0
  d["R1"].outbox.push_back(requests("R1", "R9", 2));  // nobody
  w.advance(d);
  const auto obs = w.observations();
  EXPECT_TRUE(obs.at("R0").inbox.empty());
  EXPECT_TRUE(obs.at("R1").inbox.empty());
  EXPECT_EQ(events_of(w, "invalid_message").size(), 2U);
}

TEST(World, ReportsAreRecordedAtTheDecisionTick) {
  const Scenario s = scenario(kMap, {heavy("R1", {0, 0})});
  World w(s, {}, 10);
  w.advance(idle(w));
  auto d = idle(w);
  const std::vector<mitl::RequestOutcome> outcomes = {{true, mitl::RejectReason::None, ""},
                                                       {false, mitl::RejectReason::Past, "G[0,0.5] R1@(2,2): window lost"}};
  d["R1"].reports.push_back(
      {mitl::AgentReport::Kind::Replan, true, "F[2,3] R1@(0,1)", {"F[2,3] R1@(0,1)", "G[0,0.5] R1@(2,2)"}, outcomes});
  w.advance(d);
  const auto rep = events_of(w, "replan");
  ASSERT_EQ(rep.size(), 1U);
  EXPECT_EQ(rep[0].tick, 1);
  EXPECT_TRUE(rep[0].ok);
  EXPECT_EQ(rep[0].mission, "F[2,3] R1@(0,1)");
  // Each request's outcome is kept, in the order of the requests.
  EXPECT_EQ(rep[0].requests, (std::vector<std::string>{"F[2,3] R1@(0,1)", "G[0,0.5] R1@(2,2)"}));
  EXPECT_EQ(rep[0].outcomes, outcomes);
  // A decision stamped with another tick is not acted upon.
  d = idle(w);
  d["R1"].tick = 0;
  d["R1"].next = {0, 1};
  w.advance(d);
  EXPECT_EQ(w.observations().at("R1").cell, (Cell{0, 0}));
  EXPECT_EQ(events_of(w, "invalid_move").size(), 1U);
}

TEST(World, DelayPostponesDelivery) {
  const Scenario s = scenario(kMap, {agile({0, 1}), heavy("R1", {0, 0})});
  WorldFaults f;
  f.delay["R0"] = 3;
  World w(s, f, 10);
  auto d = idle(w);
  d["R1"].outbox.push_back(requests("R1", "R0", 1));
  w.advance(d);
  for (Tick t = 1; t < 4; ++t) {
    EXPECT_TRUE(w.observations().at("R0").inbox.empty()) << "tick " << t;
    w.advance(idle(w));
  }
  EXPECT_EQ(w.tick(), 4);
  EXPECT_EQ(w.observations().at("R0").inbox.size(), 1U);
  w.advance(idle(w));
  EXPECT_TRUE(w.observations().at("R0").inbox.empty());
  // The event is recorded at the send tick.
  EXPECT_EQ(events_of(w, "collect").at(0).tick, 1);
}

/// Runs 200 ticks of R1 sending 10 messages per tick to R0 next to it; returns the recording.
mitl::Recording lossy_run(double loss, std::uint64_t seed, int* delivered) {
  const Scenario s = scenario(kMap, {agile({0, 1}), heavy("R1", {0, 0})});
  WorldFaults f;
  f.loss = loss;
  f.seed = seed;
  World w(s, f, 200);
  *delivered = 0;
  std::uint32_t seq = 0;
  while (!w.finished()) {
    *delivered += static_cast<int>(w.observations().at("R0").inbox.size());
    auto d = idle(w);
    for (int k = 0; k < 10; ++k) d["R1"].outbox.push_back(requests("R1", "R0", ++seq));
    w.advance(d);
  }
  *delivered += static_cast<int>(w.observations().at("R0").inbox.size());
  return w.recording();
}

TEST(World, SeededLossIsReproducibleAndLosesTheRequestedFraction) {
  int a = 0, b = 0, c = 0;
  const auto r1 = lossy_run(0.3, 42, &a);
  const auto r2 = lossy_run(0.3, 42, &b);
  const auto r3 = lossy_run(0.3, 43, &c);
  EXPECT_EQ(r1.events, r2.events);
  EXPECT_EQ(a, b);
  EXPECT_NE(r1.events, r3.events);
  const auto lost = std::count_if(r1.events.begin(), r1.events.end(), [](const TraceEvent& e) {
    return e.type == mitl::EventKind::Lost && e.reason == "loss fault";
  });
  EXPECT_EQ(lost + a, 2000);
  // 2000 draws at p = 0.3: the standard deviation is about 20.
  EXPECT_GT(lost, 520);
  EXPECT_LT(lost, 680);
  int none = 0;
  lossy_run(0, 42, &none);
  EXPECT_EQ(none, 2000);
}

TEST(World, DropFreezesPositionAndRemovesLinks) {
  const Scenario s = scenario(kMap, {agile({0, 1}), heavy("R1", {0, 0}), heavy("R2", {0, 2}, 1, 1)});
  World w(s, {}, 6);
  EXPECT_EQ(w.observations().at("R0").linked, (std::vector<std::string>{"R1", "R2"}));
  auto d = idle(w);
  d.erase("R2");  // R2 misses the deadline of tick 0
  d["R0"].outbox.push_back(requests("R0", "R2", 1));
  w.advance(d);
  EXPECT_FALSE(w.alive("R2"));
  const auto obs = w.observations();
  EXPECT_EQ(obs.count("R2"), 0U);
  EXPECT_EQ(obs.at("R0").linked, (std::vector<std::string>{"R1"}));
  const auto drops = events_of(w, "drop");
  ASSERT_EQ(drops.size(), 1U);
  EXPECT_EQ(drops[0].tick, 0);
  EXPECT_EQ(drops[0].robot, "R2");
  EXPECT_EQ(drops[0].reason, "missed deadline");
  EXPECT_EQ(events_of(w, "lost").at(0).reason, "recipient dropped");
  // Explicit drops are recorded once; a decision from a dropped robot is ignored.
  w.drop("R1", "process died");
  w.drop("R1", "process died");
  EXPECT_EQ(events_of(w, "drop").size(), 2U);
  d = idle(w);
  d["R1"] = Decision{w.tick(), {1, 0}, {}, {}, 0, {}};
  w.advance(d);
  while (!w.finished()) w.advance(idle(w));
  EXPECT_EQ(w.recording().paths.at("R2").to_dense(), std::vector<Cell>(7, Cell{0, 2}));
  EXPECT_EQ(w.recording().paths.at("R1").to_dense(), std::vector<Cell>(7, Cell{0, 0}));
  EXPECT_THROW(w.drop("R7", "no such robot"), mitl::InvalidArgument);
  EXPECT_THROW(w.advance(idle(w)), mitl::InvalidState);
}

TEST(World, DefaultEndTickIsTheLastWindowEndPlusTheSlowestStep) {
  // ticks_per_unit 2: G[1,5] ends at tick 10; the slowest heavy step is 3 ticks.
  const Scenario s = scenario(kMap,
                              {agile({0, 1}), heavy("R1", {0, 0}, 1, 2, "F[0,3] R1@(0,1) & G[1,5] R1@(0,0)"),
                               heavy("R2", {2, 0}, 1, 3, "F[1,2] R2@(2,1)"), heavy("R3", {2, 3}, 1, 1)},
                              2);
  World w(s);
  EXPECT_EQ(w.end_tick(), 13);
  EXPECT_EQ(mitl::default_end_tick(s), 13);
  EXPECT_EQ(w.recording().paths.at("R1").size(), 1U);
  while (!w.finished()) w.advance(idle(w));
  for (const auto& [name, path] : w.recording().paths) EXPECT_EQ(path.size(), 14U) << name;

  Scenario broken = s;
  broken.robots[1].mission = "F[0,3] R1@(1,1)";  // the obstacle
  EXPECT_THROW(World{broken}, mitl::InvalidArgument);
}

TEST(World, DefaultEndTickOfAScenarioFile) {
  auto s = mitl::load_scenario_file(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/two_robots_small.yaml");
  ASSERT_TRUE(s) << s.error().format();
  // The last window ends at 60 time units; heavy robots step once per time unit.
  const World w(s.value());
  EXPECT_EQ(w.end_tick(), (60 + 1) * static_cast<Tick>(s->ticks_per_unit));
}

/// Runs a world where R1 follows `script` (cell at tick k), everyone else idles.
World scripted(const Scenario& s, const std::vector<Cell>& script) {
  World w(s, {}, static_cast<Tick>(script.size()) - 1);
  while (!w.finished()) {
    auto d = idle(w);
    d["R1"].next = script.at(static_cast<std::size_t>(w.tick()) + 1);
    w.advance(d);
  }
  w.evaluate();
  return w;
}

TEST(World, EvaluateJudgesEveryTermAsWritten) {
  const std::string mission = "F[2,3] R1@DOCK & G[0,1] R1@(0,0)";
  const Scenario s = scenario(kMap, {agile({2, 0}), heavy("R1", {0, 0}, 1, 1, mission)});
  const World good = scripted(s, {{0, 0}, {0, 0}, {0, 1}, {0, 2}, {0, 2}});
  const auto& v = good.recording().verdict;
  ASSERT_EQ(v.size(), 1U);
  EXPECT_TRUE(v.at("R1").satisfied);
  ASSERT_EQ(v.at("R1").terms.size(), 2U);
  EXPECT_EQ(v.at("R1").terms[0].term, "F[2,3] R1@DOCK");
  EXPECT_TRUE(v.at("R1").terms[0].satisfied);
  EXPECT_EQ(v.at("R1").terms[1].term, "G[0,1] R1@(0,0)");

  // Leaving at tick 0 breaks G[0,1]; arriving at tick 4 misses F[2,3].
  const World bad = scripted(s, {{0, 0}, {0, 1}, {0, 1}, {0, 1}, {0, 2}});
  const auto& b = bad.recording().verdict.at("R1");
  EXPECT_FALSE(b.satisfied);
  EXPECT_FALSE(b.terms[0].satisfied);
  EXPECT_FALSE(b.terms[1].satisfied);
  const World half = scripted(s, {{0, 0}, {0, 0}, {0, 1}, {0, 1}, {0, 2}});
  EXPECT_FALSE(half.recording().verdict.at("R1").satisfied);
  EXPECT_FALSE(half.recording().verdict.at("R1").terms[0].satisfied);
  EXPECT_TRUE(half.recording().verdict.at("R1").terms[1].satisfied);
}

TEST(World, RejectsBadConstruction) {
  const Scenario s = scenario(kMap, {heavy("R1", {0, 0})});
  WorldFaults f;
  f.loss = 1.5;
  EXPECT_THROW({ World w(s, f); }, mitl::InvalidArgument);
  f = {};
  f.delay["R5"] = 1;
  EXPECT_THROW({ World w(s, f); }, mitl::InvalidArgument);
  const Scenario on_wall = scenario(kMap, {heavy("R1", {1, 1})});
  EXPECT_THROW(World{on_wall}, mitl::InvalidArgument);
}

}  // namespace
