// Tests of the mitl-trace/1 writer and checker (core/src/trace/trace.cpp, trace_check.cpp): a
// valid run checks clean, in the compact path form and in the old dense one, each kind of
// tampering is reported, and the output is deterministic.
#include "mitl/trace/trace.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mitl/agents/make_agent.hpp"
#include "mitl/trace/trace_reader.hpp"
#include "mitl/world/lockstep.hpp"

namespace {

using mitl::Cell;
using mitl::Decision;
using mitl::MessageKind;
using mitl::RadioMessage;
using mitl::RobotKind;
using mitl::RobotSpec;
using mitl::Scenario;
using mitl::World;
using Json = nlohmann::ordered_json;

RobotSpec robot(const std::string& name, RobotKind kind, Cell start, int step, std::string mission = "") {
  RobotSpec r;
  r.name = name;
  r.kind = kind;
  r.start = start;
  r.sensing_radius = kind == RobotKind::Heavy ? 1 : 1.5;
  r.step_ticks = step;
  r.region = kind == RobotKind::Heavy ? "W" : "";
  r.hatch = kind == RobotKind::Heavy ? 0 : 1;
  r.mission = std::move(mission);
  return r;
}

// R1 (step 2) walks (0,0) -> (0,1) -> (0,2) to DOCK; R0 follows it; R2 is dropped.
Scenario make_scenario() {
  Scenario s;
  s.name = "trace-test";
  s.ticks_per_unit = 2;
  s.grid = mitl::Grid::from_ascii("....\n.#..\n....\n").value();
  s.regions.push_back({"W", 0, 2, 0, 3});
  s.cells["DOCK"] = {0, 2};
  s.robots = {robot("R0", RobotKind::Agile, {1, 0}, 1), robot("R1", RobotKind::Heavy, {0, 0}, 2, "F[1,3] R1@DOCK & G[0,0.5] R1@W.0"),
              robot("R2", RobotKind::Heavy, {2, 3}, 2, "F[0,1] R2@(2,2)")};
  return s;
}

/// The two requests R0 delivers to R1 at tick 3: R1 takes the first and rejects the second.
const std::vector<std::string> kDelivered = {"F[4,5] R1@(0,1)", "G[0,1] R1@(2,3)"};

/// R1's replan of that delivery: mixed outcomes, so "accepted" (switched to a new run) is true.
mitl::AgentReport mixed_replan() {
  mitl::AgentReport rep{mitl::AgentReport::Kind::Replan, true, "F[1,3] R1@(0,2) & F[4,5] R1@(0,1)", kDelivered, {}};
  rep.outcomes = {{true, mitl::RejectReason::None, ""},
                  {false, mitl::RejectReason::Conflict, "G[0,1] R1@(2,3) & F[1,3] R1@(0,2)"}};
  return rep;
}

/// A scripted run with moves, a collect, a deliver, a replan with mixed outcomes and its ack, a
/// lost message, reports and a drop.
World scripted_run(const Scenario& s) {
  World w(s);
  const std::vector<Cell> r1 = {{0, 0}, {0, 0}, {0, 1}, {0, 1}, {0, 2}};
  while (!w.finished()) {
    std::map<std::string, Decision> d;
    const auto obs = w.observations();
    for (const auto& [name, o] : obs) {
      Decision stay;  // by field: Decision grows members (lookahead) this test leaves at their defaults
      stay.tick = w.tick();
      stay.next = o.cell;
      d[name] = stay;
    }
    const auto t = static_cast<std::size_t>(w.tick());
    if (t + 1 < r1.size()) d["R1"].next = r1[t + 1];
    if (t == 0) {
      d["R1"].reports.push_back({mitl::AgentReport::Kind::Plan, true, "F[1,3] R1@(0,2)", {}, {}});
      RadioMessage m{"R1", "R0", 1, MessageKind::Requests, {{"R1", "R2", "F[3,4] R2@(2,2)"}}, 0, {}};
      d["R1"].outbox.push_back(m);
    }
    if (t == 2) {
      d["R0"].outbox.push_back(RadioMessage{
          "R0", "R1", 5, MessageKind::Requests, {{"R2", "R1", kDelivered[0]}, {"R2", "R1", kDelivered[1]}}, 0, {}});
      d["R0"].outbox.push_back(RadioMessage{"R0", "R2", 6, MessageKind::Requests, {}, 0, {}});  // too far: lost
    }
    if (t == 3) d["R0"].next = {1, 1};  // flies over the obstacle to stay in range of R1
    if (t == 3) {
      // Delivered now; the report is recorded at tick 3, the ack (sent at tick + 1) at tick 4.
      d["R1"].reports.push_back(mixed_replan());
      d["R1"].outbox.push_back(RadioMessage{"R1", "R0", 2, MessageKind::Ack, {}, 5, {true, false}});
    }
    if (t == 4) d.erase("R2");
    w.advance(d);
  }
  w.evaluate();
  return w;
}

std::string valid_trace() {
  const Scenario s = make_scenario();
  const World w = scripted_run(s);
  return mitl::write_trace(s, w.recording(), mitl::RunInfo{R"({"transport": "inmemory", "wall_s": 0.5})"});
}

std::string tampered(const std::function<void(Json&)>& edit) {
  Json j = Json::parse(valid_trace());
  edit(j);
  return j.dump(2);
}

/// The trace with every path in the old dense form ([[row, col], ...], one per tick), decoded
/// with read_trace().
Json dense_form(const std::string& text) {
  auto read = mitl::read_trace(text);
  EXPECT_TRUE(read.ok());
  Json j = Json::parse(text);
  if (!read.ok()) return j;
  for (auto& [name, robot] : j["robots"].items()) {
    Json path = Json::array();
    for (Cell c : read->recording.paths.at(name).to_dense()) path.push_back(Json::array({c.row, c.col}));
    robot["path"] = std::move(path);
  }
  return j;
}

/// As tampered(), on the dense form: edits of single ticks of a path.
std::string tampered_dense(const std::function<void(Json&)>& edit) {
  Json j = dense_form(valid_trace());
  edit(j);
  return j.dump(2);
}

bool mentions(const mitl::TraceProblems& p, const std::vector<std::string>& words) {
  for (const auto& line : p.problems) {
    bool all = true;
    for (const auto& w : words) all = all && line.find(w) != std::string::npos;
    if (all) return true;
  }
  return false;
}

std::string dump(const mitl::TraceProblems& p) {
  std::string out;
  for (const auto& line : p.problems) out += line + "\n";
  return out;
}

TEST(Trace, ScriptedRunChecksClean) {
  const std::string text = valid_trace();
  const auto p = mitl::check_trace(text);
  EXPECT_TRUE(p.problems.empty()) << dump(p);
  const Json j = Json::parse(text);
  std::vector<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.push_back(k);
  EXPECT_EQ(keys, (std::vector<std::string>{"format", "scenario", "ticks_per_unit", "map", "regions", "cells", "sensing",
                                            "exchange", "robots", "events", "verdict", "run"}));
  EXPECT_EQ(j["format"], "mitl-trace/1");
  EXPECT_EQ(j["map"][1], ".#..");
  EXPECT_EQ(j["sensing"]["metric"], "euclidean");
  EXPECT_EQ(j["robots"]["R0"]["sensing_radius"], 1.5);
  EXPECT_EQ(j["robots"]["R1"]["sensing_radius"].dump(), "1");
  EXPECT_FALSE(j["robots"]["R0"].contains("mission"));
  EXPECT_TRUE(j["robots"]["R0"]["flies"].get<bool>());
  EXPECT_EQ(j["robots"]["R1"]["region"], "W");
  EXPECT_EQ(j["robots"]["R1"]["mission"], "F[1,3] R1@DOCK & G[0,0.5] R1@W.0");
  // Default end: F[1,3] ends at tick 6, plus the 2-tick step. The path is written as its
  // changes: (0,0) from tick 0, (0,1) from tick 2, (0,2) from tick 4 to the end.
  EXPECT_EQ(j["robots"]["R1"]["path"]["ticks"], 9);
  EXPECT_EQ(j["robots"]["R1"]["path"]["changes"], Json::parse("[[0, 0, 0], [2, 0, 1], [4, 0, 2]]"));
  EXPECT_NE(text.find("\n          [2, 0, 1],\n"), std::string::npos);  // one change per line
  EXPECT_EQ(j["verdict"]["R1"]["satisfied"], true);
  EXPECT_EQ(j["verdict"]["R1"]["terms"][0]["term"], "F[1,3] R1@DOCK");
  EXPECT_EQ(j["verdict"]["R2"]["satisfied"], false);
  EXPECT_EQ(j["run"]["transport"], "inmemory");
  std::vector<std::string> types;
  for (const auto& e : j["events"]) types.push_back(e["type"]);
  EXPECT_EQ(types, (std::vector<std::string>{"plan", "collect", "deliver", "lost", "replan", "ack", "drop"}));
  // Only the fields of each type.
  EXPECT_EQ(j["events"][0].dump(), R"j({"tick":0,"type":"plan","robot":"R1","accepted":true,"mission":"F[1,3] R1@(0,2)","requests":[]})j");
  EXPECT_EQ(j["events"][1].dump(), R"j({"tick":1,"type":"collect","from":"R1","to":"R0","seq":1,"requests":["F[3,4] R2@(2,2)"]})j");
  // Outcomes parallel "requests"; an accepted one has neither "reason" nor (empty) "detail".
  EXPECT_EQ(j["events"][4].dump(),
            R"j({"tick":3,"type":"replan","robot":"R1","accepted":true,"mission":"F[1,3] R1@(0,2) & F[4,5] R1@(0,1)",)j"
            R"j("requests":["F[4,5] R1@(0,1)","G[0,1] R1@(2,3)"],"outcomes":[{"request":"F[4,5] R1@(0,1)","accepted":true},)j"
            R"j({"request":"G[0,1] R1@(2,3)","accepted":false,"reason":"conflict","detail":"G[0,1] R1@(2,3) & F[1,3] R1@(0,2)"}]})j");
  EXPECT_EQ(j["events"][5].dump(), R"j({"tick":4,"type":"ack","from":"R1","to":"R0","seq":2,"ack_seq":5,"accepted":[true,false]})j");
  EXPECT_EQ(j["events"][6].dump(), R"j({"tick":4,"type":"drop","robot":"R2","reason":"missed deadline"})j");
}

TEST(Trace, OutputIsByteIdentical) {
  const std::string a = valid_trace();
  const std::string b = valid_trace();
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.back(), '\n');
  EXPECT_NE(a.find("\n  \"format\": \"mitl-trace/1\",\n"), std::string::npos);  // 2-space indent
}

TEST(Trace, RunMetadataThatIsNotAnObjectIsKeptRaw) {
  const Scenario s = make_scenario();
  const World w = scripted_run(s);
  const Json j = Json::parse(mitl::write_trace(s, w.recording(), mitl::RunInfo{"not json ["}));
  EXPECT_EQ(j["run"]["raw"], "not json [");
  const Json k = Json::parse(mitl::write_trace(s, w.recording(), mitl::RunInfo{"[1, 2]"}));
  EXPECT_EQ(k["run"]["raw"], "[1, 2]");
}

TEST(Trace, DenseFormChecksClean) {
  // Traces written before paths were stored as changes: the same trace, one cell per tick.
  const Json j = dense_form(valid_trace());
  ASSERT_TRUE(j["robots"]["R1"]["path"].is_array());
  EXPECT_EQ(j["robots"]["R1"]["path"].size(), 9U);
  EXPECT_EQ(j["robots"]["R1"]["path"][4], Json::array({0, 2}));
  const auto p = mitl::check_trace(j.dump(2));
  EXPECT_TRUE(p.problems.empty()) << dump(p);
  // And it reads back to the same recording.
  auto dense = mitl::read_trace(j.dump());
  auto compact = mitl::read_trace(valid_trace());
  ASSERT_TRUE(dense.ok() && compact.ok());
  EXPECT_TRUE(dense->recording == compact->recording);
}

TEST(Trace, TeleportIsReported) {
  const auto p = mitl::check_trace(tampered_dense([](Json& j) { j["robots"]["R1"]["path"][6] = Json::array({2, 0}); }));
  EXPECT_TRUE(mentions(p, {"tick 6", "R1", "4-adjacent"})) << dump(p);
}

TEST(Trace, MoveOffTheStepBoundaryIsReported) {
  // R1 (step 2) changes cell at tick 1 instead of 2.
  const auto p = mitl::check_trace(tampered_dense([](Json& j) { j["robots"]["R1"]["path"][1] = Json::array({0, 1}); }));
  EXPECT_TRUE(mentions(p, {"tick 1", "R1", "step boundary"})) << dump(p);
  // The same in the compact form: R1's change to (0,1) moved from tick 2 to tick 1.
  const auto q = mitl::check_trace(tampered([](Json& j) { j["robots"]["R1"]["path"]["changes"][1][0] = 1; }));
  EXPECT_TRUE(mentions(q, {"tick 1", "R1", "moves (0,0) -> (0,1) off its step boundary"})) << dump(q);
}

TEST(Trace, ObstacleAndOffGridCellsAreReported) {
  const auto p = mitl::check_trace(tampered_dense([](Json& j) {
    j["robots"]["R2"]["path"][0] = Json::array({1, 1});
    j["robots"]["R2"]["start"] = Json::array({1, 1});
    j["robots"]["R0"]["path"][8] = Json::array({3, 0});
  }));
  EXPECT_TRUE(mentions(p, {"tick 0", "R2", "obstacle"})) << dump(p);
  EXPECT_TRUE(mentions(p, {"tick 8", "R0", "outside the grid"})) << dump(p);
}

TEST(Trace, MessageWithoutLinkIsReported) {
  // At tick 0 R2 at (2,3) is far from R0 at (1,0).
  const auto p = mitl::check_trace(tampered([](Json& j) {
    Json e = {{"tick", 0}, {"type", "deliver"}, {"from", "R0"}, {"to", "R2"}, {"seq", 9}, {"requests", Json::array()}};
    j["events"].insert(j["events"].begin(), e);
  }));
  EXPECT_TRUE(mentions(p, {"tick 0", "R0", "without a link"})) << dump(p);
  // A message to a robot after its drop.
  const auto q = mitl::check_trace(tampered([](Json& j) {
    j["events"].push_back({{"tick", 7}, {"type", "deliver"}, {"from", "R0"}, {"to", "R2"}, {"seq", 9}, {"requests", Json::array()}});
  }));
  EXPECT_TRUE(mentions(q, {"tick 7", "R2", "dropped"})) << dump(q);
}

TEST(Trace, FlippedVerdictIsReported) {
  const auto p = mitl::check_trace(tampered([](Json& j) { j["verdict"]["R1"]["satisfied"] = false; }));
  EXPECT_TRUE(mentions(p, {"R1", "verdict says violated", "monitor says satisfied"})) << dump(p);
  const auto q = mitl::check_trace(tampered([](Json& j) { j["verdict"]["R2"]["terms"][0]["satisfied"] = true; }));
  EXPECT_TRUE(mentions(q, {"R2", "term 0"})) << dump(q);
  const auto r = mitl::check_trace(tampered([](Json& j) { j["verdict"].erase("R2"); }));
  EXPECT_TRUE(mentions(r, {"R2", "verdict missing"})) << dump(r);
}

TEST(Trace, WrongFormatTagIsReported) {
  const auto p = mitl::check_trace(tampered([](Json& j) { j["format"] = "mitl-trace/2"; }));
  EXPECT_TRUE(mentions(p, {"format", "mitl-trace/2"})) << dump(p);
  const auto q = mitl::check_trace(tampered([](Json& j) { j.erase("format"); }));
  EXPECT_TRUE(mentions(q, {"format", "missing"})) << dump(q);
}

TEST(Trace, GarbageIsReported) {
  for (const std::string text : {"", "garbage {", "[1, 2, 3]", "{}", R"({"format": "mitl-trace/1", "robots": 3})"}) {
    const auto p = mitl::check_trace(text);
    EXPECT_FALSE(p.problems.empty()) << text;
  }
  const auto p = mitl::check_trace(tampered_dense([](Json& j) {
    j["robots"]["R1"]["path"][2] = "here";
    j["events"][0]["type"] = "teleport";
    j["robots"]["R2"]["path"].erase(0);
  }));
  EXPECT_TRUE(mentions(p, {"robots.R1.path[2]: expected [row, col]"})) << dump(p);
  EXPECT_TRUE(mentions(p, {"events[0].type: unknown event type 'teleport'"})) << dump(p);
  EXPECT_TRUE(mentions(p, {"robots.R2.path: covers 8 ticks, robots.R0.path 9"})) << dump(p);
  // The semantic rules still run on the parts that read: R0's path is checked.
  const auto q = mitl::check_trace(tampered_dense([](Json& j) {
    j["robots"]["R1"]["path"][2] = "here";
    j["robots"]["R0"]["path"][8] = Json::array({3, 0});
  }));
  EXPECT_TRUE(mentions(q, {"tick 8", "R0", "outside the grid"})) << dump(q);
  EXPECT_TRUE(mentions(q, {"verdict: not re-evaluated"})) << dump(q);
}

/// Index of the scripted run's replan and ack events.
constexpr std::size_t kReplan = 4, kAck = 5;

/// check_trace() of the scripted trace after `edit` of its replan event.
mitl::TraceProblems check_replan(const std::function<void(Json&)>& edit) {
  return mitl::check_trace(tampered([&](Json& j) { edit(j["events"][kReplan]); }));
}

TEST(TraceOutcomes, EveryReasonIsWrittenByName) {
  const Scenario s = make_scenario();
  mitl::Recording rec = scripted_run(s).recording();
  mitl::TraceEvent e;
  e.tick = 3;
  e.type = mitl::EventKind::Replan;
  e.robot = "R1";
  using mitl::RejectReason;
  for (RejectReason r : {RejectReason::None, RejectReason::Past, RejectReason::Conflict, RejectReason::Budget,
                         RejectReason::NotForMe, RejectReason::OutsideFragment}) {
    e.requests.push_back(std::string("F[4,5] R1@(0,") + std::to_string(e.requests.size()) + ")");
    e.outcomes.push_back({r == RejectReason::None, r, r == RejectReason::Budget ? "" : "why"});
  }
  e.ok = true;
  rec.events.insert(rec.events.begin() + kReplan + 1, e);
  const Json j = Json::parse(mitl::write_trace(s, rec, {}));
  const Json& out = j["events"][kReplan + 1]["outcomes"];
  ASSERT_EQ(out.size(), 6U);
  EXPECT_EQ(out[0].dump(), R"j({"request":"F[4,5] R1@(0,0)","accepted":true,"detail":"why"})j");
  std::vector<std::string> names;
  for (std::size_t i = 1; i < out.size(); ++i) names.push_back(out[i]["reason"]);
  EXPECT_EQ(names, (std::vector<std::string>{"past", "conflict", "budget", "not-for-me", "outside-fragment"}));
  EXPECT_FALSE(out[3].contains("detail"));  // an empty detail is left out
  EXPECT_EQ(out[2]["request"], "F[4,5] R1@(0,2)");
}

TEST(TraceOutcomes, InconsistentReportIsWrittenAsIs) {
  // The writer does not repair what an agent reported: check_trace() has to see it.
  const Scenario s = make_scenario();
  mitl::Recording rec = scripted_run(s).recording();
  rec.events[kReplan].outcomes[1].reason = mitl::RejectReason::None;  // rejected, "accepted" reason
  rec.events[kReplan].outcomes.push_back({true, mitl::RejectReason::None, ""});  // one too many
  const std::string text = mitl::write_trace(s, rec, {});
  const Json j = Json::parse(text);
  EXPECT_EQ(j["events"][kReplan]["outcomes"][1]["reason"], "accepted");
  EXPECT_FALSE(j["events"][kReplan]["outcomes"][2].contains("request"));
  const auto p = mitl::check_trace(text);
  EXPECT_TRUE(mentions(p, {"tick 3", "R1", "3 outcome(s) for 2 request(s)"})) << dump(p);
}

TEST(TraceOutcomes, AlternativeSpellingsAndOldTracesCheckClean) {
  // reason "accepted" on an accepted outcome is the same as no reason.
  auto p = check_replan([](Json& e) { e["outcomes"][0]["reason"] = "accepted"; });
  EXPECT_TRUE(p.problems.empty()) << dump(p);
  // A rejected outcome without a detail.
  p = check_replan([](Json& e) { e["outcomes"][1].erase("detail"); });
  EXPECT_TRUE(p.problems.empty()) << dump(p);
  // A trace written before outcomes were recorded.
  p = check_replan([](Json& e) { e.erase("outcomes"); });
  EXPECT_TRUE(p.problems.empty()) << dump(p);
  // Every reason name is known.
  for (const char* r : {"past", "conflict", "budget", "not-for-me", "outside-fragment"}) {
    p = check_replan([&](Json& e) { e["outcomes"][1]["reason"] = r; });
    EXPECT_TRUE(p.problems.empty()) << r << "\n" << dump(p);
  }
}

TEST(TraceOutcomes, ShapeProblemsAreReported) {
  auto p = check_replan([](Json& e) { e["outcomes"].erase(1); });
  EXPECT_TRUE(mentions(p, {"tick 3", "robot R1", "replan (events[4]) has 1 outcome(s) for 2 request(s)"})) << dump(p);
  // The reader's problems name the key, after the event's tick and robot.
  p = check_replan([](Json& e) { e["outcomes"] = "all good"; });
  EXPECT_TRUE(mentions(p, {"tick 3: robot R1: events[4].outcomes: expected an array, not a string"})) << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][0] = true; });
  EXPECT_TRUE(mentions(p, {"tick 3: robot R1: events[4].outcomes[0]: expected an object"})) << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][0]["why"] = "x"; });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[0]: unknown key 'why'"})) << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][1]["detail"] = 7; });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[1].detail: expected a string, not the number 7"})) << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][1].erase("accepted"); });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[1].accepted: missing"})) << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][0].erase("request"); });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[0].request: missing"})) << dump(p);
  p = check_replan([](Json& e) { e["requests"] = Json::array({1, 2}); });
  EXPECT_TRUE(mentions(p, {"R1", "events[4].requests[0]: expected a string"})) << dump(p);
  // Only a replan has outcomes.
  const auto q = mitl::check_trace(tampered([](Json& j) { j["events"][0]["outcomes"] = Json::array(); }));
  EXPECT_TRUE(mentions(q, {"tick 0", "R1", "events[0]: unknown key 'outcomes' in a plan event"})) << dump(q);
}

TEST(TraceOutcomes, ContentProblemsAreReported) {
  auto p = check_replan([](Json& e) { e["outcomes"][1]["request"] = "G[0,1] R1@(2,2)"; });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[1].request: 'G[0,1] R1@(2,2)' is not requests[1] 'G[0,1] R1@(2,3)'"}))
      << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][1]["reason"] = "tired"; });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[1].reason: 'tired' is not one of accepted, past, conflict"})) << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][1]["reason"] = 2; });  // the wire byte is not a name
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[1].reason: the number 2 is not one of"})) << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][0]["reason"] = "budget"; });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[0]: accepted, but with reason 'budget'"})) << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][1].erase("reason"); });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[1].reason: missing: a rejected outcome says why"})) << dump(p);
  p = check_replan([](Json& e) { e["outcomes"][1]["reason"] = "accepted"; });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[1]: rejected, but with reason 'accepted'"})) << dump(p);
}

TEST(TraceOutcomes, EventAcceptedMustMatchTheOutcomes) {
  // "accepted" says the robot switched to a new run: true exactly when some outcome is accepted.
  auto p = check_replan([](Json& e) { e["accepted"] = false; });
  EXPECT_TRUE(mentions(p, {"tick 3", "R1", "says not accepted, but some outcome is accepted"})) << dump(p);
  p = check_replan([](Json& e) {
    e["outcomes"][0]["accepted"] = false;
    e["outcomes"][0]["reason"] = "past";
  });
  EXPECT_TRUE(mentions(p, {"tick 3", "R1", "says accepted (switched to a new run), but no outcome is accepted"})) << dump(p);
}

TEST(TraceOutcomes, AckMustAgreeWithTheOutcomes) {
  // The ack of the delivery (tick 4, one after the replan) carries the same flags.
  auto p = mitl::check_trace(tampered([](Json& j) { j["events"][kAck]["accepted"] = Json::array({true, true}); }));
  EXPECT_TRUE(mentions(p, {"tick 3", "R1", "outcomes[1] 'G[0,1] R1@(2,3)' is rejected",
                           "its ack (events[5], R1 -> R0 at tick 4, ack_seq 5) says accepted"}))
      << dump(p);
  p = mitl::check_trace(tampered([](Json& j) { j["events"][kAck]["accepted"] = Json::array({true}); }));
  EXPECT_TRUE(mentions(p, {"tick 3", "R1", "has 2 outcome(s), its ack (events[5]", "1 accepted flag(s)"})) << dump(p);
  p = check_replan([](Json& e) {
    e["outcomes"][1]["accepted"] = true;
    e["outcomes"][1].erase("reason");
  });
  EXPECT_TRUE(mentions(p, {"R1", "outcomes[1] 'G[0,1] R1@(2,3)' is accepted", "says rejected"})) << dump(p);
  // An ack of another delivery (other ack_seq) is not this replan's: nothing to compare.
  p = mitl::check_trace(tampered([](Json& j) {
    j["events"][kAck]["ack_seq"] = 6;
    j["events"][kAck]["accepted"] = Json::array({false});
  }));
  EXPECT_TRUE(p.problems.empty()) << dump(p);
  // Nor is an ack at another tick (the replan's ack is stamped one tick later).
  p = mitl::check_trace(tampered([](Json& j) {
    j["events"][kReplan]["tick"] = 4;
    j["events"][kAck]["accepted"] = Json::array({false, false});
  }));
  EXPECT_FALSE(mentions(p, {"its ack"})) << dump(p);
}

// The "tasks" section (docs/trace.md "Tasks") is derived again from the events and paths: a
// trace of the online case study checks clean, and a section that disagrees with them (a
// delivery tick, a task's verdict, a task for a robot the trace does not have) is a problem.
TEST(Trace, TasksSectionIsCheckedAgainstTheEventsAndPaths) {
  auto s = mitl::load_scenario_file(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/case_study_online.yaml");
  ASSERT_TRUE(s) << s.error().format();
  World w(s.value());
  auto bus = mitl::in_memory_bus_for(s.value());
  mitl::run_world(w, bus);
  const std::string text = mitl::write_trace(s.value(), w.recording(), {});
  const auto clean = mitl::check_trace(text);
  EXPECT_TRUE(clean.problems.empty()) << dump(clean);
  Json j = Json::parse(text);
  ASSERT_EQ(j["tasks"].size(), 4u);
  EXPECT_EQ(j["horizon"], 2750);
  Json late = j;
  late["tasks"][0]["requests"][0]["delivered"] = 999;
  EXPECT_TRUE(mentions(mitl::check_trace(late.dump()), {"tasks[0].requests"}));
  Json wrong = j;
  wrong["tasks"][1]["holds"] = false;
  EXPECT_TRUE(mentions(mitl::check_trace(wrong.dump()), {"tasks[1].holds"}));
  Json stranger = j;
  stranger["tasks"][2]["robot"] = "R0";
  EXPECT_TRUE(mentions(mitl::check_trace(stranger.dump()), {"tasks[2]: R0 is not a heavy robot"}));
}

TEST(Trace, WorldRunOfAScenarioFileChecksClean) {
  auto s = mitl::load_scenario_file(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/two_robots_small.yaml");
  ASSERT_TRUE(s) << s.error().format();
  World w(s.value());
  auto bus = mitl::in_memory_bus_for(s.value());
  mitl::run_world(w, bus);
  const std::string text = mitl::write_trace(s.value(), w.recording(), {});
  const auto p = mitl::check_trace(text);
  EXPECT_TRUE(p.problems.empty()) << dump(p);
  World again(s.value());
  auto bus2 = mitl::in_memory_bus_for(s.value());
  mitl::run_world(again, bus2);
  EXPECT_EQ(mitl::write_trace(s.value(), again.recording(), {}), text);

  // The real agents' acks pair with their replans: flipping the heavy robots' ack flags is
  // caught once per outcome (a re-sent ack of a duplicate delivery is not paired again).
  Json j = Json::parse(text);
  std::size_t outcomes = 0;
  for (Json& e : j["events"]) {
    if (e["type"] == "replan") outcomes += e["outcomes"].size();
    if (e["type"] == "ack" && e["to"] == "R0")
      for (auto& a : e["accepted"]) a = !a.get<bool>();
  }
  ASSERT_GT(outcomes, 0U);
  const auto flipped = mitl::check_trace(j.dump());
  std::size_t caught = 0;
  for (const auto& line : flipped.problems) caught += line.find("its ack") != std::string::npos ? 1 : 0;
  EXPECT_EQ(caught, outcomes) << dump(flipped);
  EXPECT_EQ(flipped.problems.size(), outcomes) << dump(flipped);
}

}  // namespace
