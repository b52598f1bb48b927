// Tests of read_trace() (core/include/mitl/trace/trace_reader.hpp): a written trace reads back
// to the scenario and the recording it was written from, in the compact and in the old dense
// path form; every malformed part is a diagnostic naming its key; no input makes it throw or
// crash (truncated texts, wrong types, huge numbers, deep nesting).
#include "mitl/trace/trace_reader.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mitl/agents/make_agent.hpp"
#include "mitl/world/lockstep.hpp"

namespace mitl {
namespace {

using Json = nlohmann::ordered_json;

const std::vector<std::string> kScenarios = {"two_robots_small", "chebyshev_no_fly", "single_robot",
                                             "paper_case_study", "three_agile"};

struct SimRun {
  Scenario scenario;
  Recording recording;
  std::string text;
};

SimRun simulate(const std::string& name) {
  auto s = load_scenario_file(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/" + name + ".yaml");
  EXPECT_TRUE(s.ok()) << (s.ok() ? "" : s.error().format());
  World w(s.value());
  auto bus = in_memory_bus_for(s.value());
  run_world(w, bus);
  const std::string text = write_trace(s.value(), w.recording(), RunInfo{R"({"transport": "in-memory", "wall_s": 0.25})"});
  return {s.value(), w.recording(), text};
}

/// Two robots, a few ticks, one event of every kind: small enough to mutate field by field.
std::string small_trace() {
  Scenario s;
  s.name = "small";
  s.ticks_per_unit = 2;
  s.grid = Grid::from_ascii("...\n.#.\n").value();
  s.regions.push_back({"W", 0, 1, 0, 2});
  s.cells["DOCK"] = {0, 2};
  RobotSpec a;
  a.name = "R0";
  a.kind = RobotKind::Agile;
  a.start = {1, 0};
  a.sensing_radius = 1.5;
  a.step_ticks = 1;
  a.hatch = 1;
  RobotSpec h;
  h.name = "R1";
  h.start = {0, 0};
  h.step_ticks = 2;
  h.region = "W";
  h.mission = "F[0,2] R1@DOCK";
  s.robots = {a, h};
  Recording rec;
  rec.events.reserve(16);  // event() hands out references into it
  rec.paths["R0"] = {{1, 0}, {0, 0}, {0, 1}, {0, 1}, {0, 1}};
  rec.paths["R1"] = {{0, 0}, {0, 0}, {0, 1}, {0, 1}, {0, 2}};
  const auto event = [&](Tick t, EventKind k) -> TraceEvent& {
    rec.events.push_back({});
    rec.events.back().tick = t;
    rec.events.back().type = k;
    return rec.events.back();
  };
  TraceEvent& plan = event(0, EventKind::Plan);
  plan.robot = "R1";
  plan.ok = true;
  plan.mission = "F[0,2] R1@(0,2)";
  TraceEvent& collect = event(1, EventKind::Collect);
  collect.from = "R1", collect.to = "R0", collect.seq = 1, collect.requests = {"F[1,2] R1@(0,1)"};
  TraceEvent& deliver = event(2, EventKind::Deliver);
  deliver.from = "R0", deliver.to = "R1", deliver.seq = 4, deliver.requests = {"F[1,2] R1@(0,1)", "G[0,1] R1@(1,2)"};
  TraceEvent& replan = event(2, EventKind::Replan);
  replan.robot = "R1", replan.ok = true, replan.mission = "F[0,2] R1@(0,2) & F[1,2] R1@(0,1)";
  replan.requests = deliver.requests;
  replan.outcomes = {{true, RejectReason::None, ""}, {false, RejectReason::Conflict, "G[0,1] R1@(1,2) & F[0,2] R1@(0,2)"}};
  TraceEvent& ack = event(3, EventKind::Ack);
  ack.from = "R1", ack.to = "R0", ack.seq = 2, ack.ack_seq = 4, ack.accepted = {true, false};
  TraceEvent& lost = event(3, EventKind::Lost);
  lost.from = "R0", lost.to = "R1", lost.seq = 5, lost.reason = "loss fault";
  TraceEvent& invalid = event(3, EventKind::InvalidMessage);
  invalid.from = "R0", invalid.to = "R9", invalid.seq = 6, invalid.reason = "unknown recipient";
  TraceEvent& refused = event(3, EventKind::InvalidMove);
  refused.robot = "R0", refused.reason = "not to a 4-adjacent cell";
  TraceEvent& none = event(3, EventKind::NoSolution);
  none.robot = "R1", none.mission = "unknown: budget";
  TraceEvent& drop = event(4, EventKind::Drop);
  drop.robot = "R0", drop.reason = "missed deadline";
  rec.verdict = evaluate_missions(s, rec.paths);
  return write_trace(s, rec, RunInfo{R"({"transport": "in-memory", "nested": {"a": [1, 2]}})"});
}

std::string dump(const TraceReadError& e) {
  std::string out;
  for (const Diagnostic& d : e.diagnostics) out += d.format() + "\n";
  return out;
}

bool has_key(const TraceReadError& e, const std::string& key) {
  for (const Diagnostic& d : e.diagnostics)
    if (d.key == key) return true;
  return false;
}

/// The trace with its paths in the old dense form, cells from read_trace().
std::string dense_form(const std::string& text) {
  auto t = read_trace(text);
  EXPECT_TRUE(t.ok());
  Json j = Json::parse(text);
  for (auto& [name, robot] : j["robots"].items()) {
    Json path = Json::array();
    for (Cell c : t->recording.paths.at(name).to_dense()) path.push_back(Json::array({c.row, c.col}));
    robot["path"] = std::move(path);
  }
  return j.dump(2);
}

/// The problems of read_trace() after `edit` of the small trace; fails the test when it reads.
TraceReadError failure(const std::function<void(Json&)>& edit) {
  Json j = Json::parse(small_trace());
  edit(j);
  auto t = read_trace(j.dump());
  EXPECT_FALSE(t.ok()) << j.dump();
  return t.ok() ? TraceReadError{} : t.error();
}

TEST(TraceReader, WriteThenReadIsTheRecordingAndTheScenario) {
  for (const std::string& name : kScenarios) {
    const SimRun run = simulate(name);
    auto t = read_trace(run.text);
    ASSERT_TRUE(t.ok()) << name << "\n" << dump(t.error());
    EXPECT_TRUE(t->recording == run.recording) << name;
    const Scenario& got = t->scenario;
    const Scenario& want = run.scenario;
    EXPECT_EQ(got.name, want.name);
    EXPECT_EQ(got.ticks_per_unit, want.ticks_per_unit);
    EXPECT_TRUE(got.ticks_per_unit_given);
    EXPECT_EQ(got.grid.to_ascii(), want.grid.to_ascii());
    ASSERT_EQ(got.regions.size(), want.regions.size());
    for (std::size_t i = 0; i < want.regions.size(); ++i) {
      EXPECT_EQ(got.regions[i].name, want.regions[i].name);
      EXPECT_EQ(got.regions[i].row_lo, want.regions[i].row_lo);
      EXPECT_EQ(got.regions[i].row_hi, want.regions[i].row_hi);
      EXPECT_EQ(got.regions[i].col_lo, want.regions[i].col_lo);
      EXPECT_EQ(got.regions[i].col_hi, want.regions[i].col_hi);
    }
    EXPECT_EQ(got.cells, want.cells);
    EXPECT_EQ(got.metric, want.metric);
    EXPECT_EQ(got.exchange, want.exchange);
    EXPECT_EQ(got.agile_strategy, want.agile_strategy);
    ASSERT_EQ(got.robots.size(), want.robots.size());
    for (std::size_t i = 0; i < want.robots.size(); ++i) {
      const RobotSpec& g = got.robots[i];
      const RobotSpec& w = want.robots[i];
      EXPECT_EQ(g.name, w.name);
      EXPECT_EQ(g.kind, w.kind);
      EXPECT_EQ(g.start, w.start);
      EXPECT_EQ(g.sensing_radius, w.sensing_radius);
      EXPECT_EQ(g.step_ticks, effective_step_ticks(want, w));
      if (w.kind == RobotKind::Heavy) {
        EXPECT_EQ(g.region, w.region);
        EXPECT_EQ(g.mission, w.mission);
      } else {
        EXPECT_EQ(g.hatch, w.hatch);
        EXPECT_EQ(g.flies, w.flies);
        EXPECT_EQ(g.regions, w.regions);
      }
    }
    EXPECT_EQ(Json::parse(t->run.json), Json::parse(R"({"transport": "in-memory", "wall_s": 0.25})"));
    // Reading loses nothing the writer writes: writing what was read gives the same bytes.
    EXPECT_EQ(write_trace(t->scenario, t->recording, t->run), run.text) << name;
  }
}

TEST(TraceReader, EveryEventKindRoundTrips) {
  const std::string text = small_trace();
  auto t = read_trace(text);
  ASSERT_TRUE(t.ok()) << dump(t.error());
  EXPECT_EQ(t->recording.events.size(), 10U);
  EXPECT_EQ(write_trace(t->scenario, t->recording, t->run), text);
  const TraceEvent& replan = t->recording.events[3];
  EXPECT_EQ(replan.type, EventKind::Replan);
  ASSERT_EQ(replan.outcomes.size(), 2U);
  EXPECT_EQ(replan.outcomes[1].reason, RejectReason::Conflict);
  EXPECT_EQ(replan.outcomes[0].detail, "");
  EXPECT_EQ(t->recording.events[4].ack_seq, 4U);
  EXPECT_EQ(t->recording.events[4].accepted, (std::vector<bool>{true, false}));
}

TEST(TraceReader, BothPathFormsReadTheSame) {
  for (const std::string& name : kScenarios) {
    const SimRun run = simulate(name);
    const std::string dense = dense_form(run.text);
    ASSERT_TRUE(Json::parse(dense)["robots"].front()["path"].is_array());
    auto t = read_trace(dense);
    ASSERT_TRUE(t.ok()) << name << "\n" << dump(t.error());
    EXPECT_TRUE(t->recording == run.recording) << name;
    // An old trace checks clean, and writing it again gives today's compact trace.
    const auto p = check_trace(dense);
    EXPECT_TRUE(p.problems.empty()) << name << ": " << (p.problems.empty() ? "" : p.problems.front());
    EXPECT_EQ(write_trace(t->scenario, t->recording, t->run), run.text) << name;
  }
}

TEST(TraceReader, CompactPathIsProportionalToTheMoves) {
  const SimRun run = simulate("paper_case_study");
  const Json j = Json::parse(run.text);
  for (const auto& [name, robot] : j["robots"].items()) {
    const TimedPath& p = run.recording.paths.at(name);
    EXPECT_EQ(robot["path"]["ticks"], p.ticks()) << name;
    EXPECT_EQ(robot["path"]["changes"].size(), p.changes().size()) << name;
    EXPECT_LT(p.changes().size(), p.size()) << name;  // robots wait: fewer changes than ticks
  }
  EXPECT_LT(run.text.size(), dense_form(run.text).size() / 2);
}

TEST(TraceReader, CompactPathRules) {
  auto e = failure([](Json& j) { j["robots"]["R1"]["path"]["changes"][0][0] = 1; });
  EXPECT_TRUE(has_key(e, "robots.R1.path.changes[0]")) << dump(e);  // the first change is at tick 0
  e = failure([](Json& j) { j["robots"]["R1"]["path"]["changes"][2][0] = 2; });
  EXPECT_TRUE(has_key(e, "robots.R1.path.changes[2]")) << dump(e);  // ticks increase
  e = failure([](Json& j) { j["robots"]["R1"]["path"]["changes"][2][0] = 5; });
  EXPECT_TRUE(has_key(e, "robots.R1.path.changes[2][0]")) << dump(e);  // inside the run
  e = failure([](Json& j) { j["robots"]["R1"]["path"]["changes"] = Json::array(); });
  EXPECT_TRUE(has_key(e, "robots.R1.path.changes")) << dump(e);
  e = failure([](Json& j) { j["robots"]["R1"]["path"]["changes"][1] = Json::array({2, 0}); });
  EXPECT_TRUE(has_key(e, "robots.R1.path.changes[1]")) << dump(e);
  e = failure([](Json& j) { j["robots"]["R1"]["path"]["moves"] = 3; });
  EXPECT_TRUE(has_key(e, "robots.R1.path")) << dump(e);
  e = failure([](Json& j) { j["robots"]["R1"]["path"]["ticks"] = kMaxTraceTicks + 1; });
  EXPECT_TRUE(has_key(e, "robots.R1.path.ticks")) << dump(e);
  e = failure([](Json& j) { j["robots"]["R1"]["path"]["ticks"] = 6; });
  EXPECT_TRUE(has_key(e, "robots.R1.path")) << dump(e);  // R0's covers 5 ticks
  EXPECT_NE(dump(e).find("covers 6 ticks, robots.R0.path 5"), std::string::npos) << dump(e);
  e = failure([](Json& j) { j["robots"]["R0"]["path"] = Json::array(); });
  EXPECT_TRUE(has_key(e, "robots.R0.path")) << dump(e);

  // A change to the cell already held is redundant, not wrong: it reads as if it were not there.
  Json j = Json::parse(small_trace());
  auto& changes = j["robots"]["R1"]["path"]["changes"];
  changes.insert(changes.begin() + 2, Json::array({3, 0, 1}));
  auto t = read_trace(j.dump());
  ASSERT_TRUE(t.ok()) << dump(t.error());
  EXPECT_EQ(t->recording.paths.at("R1"), (TimedPath{{0, 0}, {0, 0}, {0, 1}, {0, 1}, {0, 2}}));
}

/// Every value of the small trace (outside "run", which is free), with its dotted key.
void leaves(const Json& v, const std::string& key, std::vector<std::pair<std::string, const Json*>>& out) {
  out.emplace_back(key, &v);
  if (v.is_object()) {
    for (const auto& item : v.items())
      if (!(key.empty() && item.key() == "run")) leaves(item.value(), key.empty() ? item.key() : key + "." + item.key(), out);
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) leaves(v[i], key + "[" + std::to_string(i) + "]", out);
  }
}

/// Replaces the value at `key` (a path from leaves()) in j.
Json& at_key(Json& j, const std::string& key) {
  Json* v = &j;
  std::size_t k = 0;
  while (k < key.size()) {
    if (key[k] == '.') ++k;
    if (key[k] == '[') {
      const std::size_t close = key.find(']', k);
      v = &(*v)[std::stoul(key.substr(k + 1, close - k - 1))];
      k = close + 1;
    } else {
      const std::size_t end = key.find_first_of(".[", k);
      v = &(*v)[key.substr(k, end == std::string::npos ? std::string::npos : end - k)];
      k = end == std::string::npos ? key.size() : end;
    }
  }
  return *v;
}

TEST(TraceReader, EveryWrongTypeIsADiagnosticWithItsKey) {
  const Json good = Json::parse(small_trace());
  std::vector<std::pair<std::string, const Json*>> all;
  leaves(good, "", all);
  std::size_t tried = 0;
  for (const auto& [key, value] : all) {
    if (key.empty()) continue;  // the whole trace
    // A value of another type: a string where anything else is, else a number (an object for
    // an array, an array for an object).
    Json wrong = value->is_string()   ? Json(7)
                 : value->is_array()  ? Json::object()
                 : value->is_object() ? Json::array()
                                      : Json("x");
    Json j = good;
    at_key(j, key) = wrong;
    const std::string text = j.dump();
    auto t = read_trace(text);
    ASSERT_FALSE(t.ok()) << key;
    // An empty array where a path was reads as a dense path without ticks: also keyed there.
    EXPECT_TRUE(has_key(t.error(), key)) << key << ":\n" << dump(t.error());
    EXPECT_FALSE(check_trace(text).problems.empty()) << key;
    ++tried;
  }
  EXPECT_GT(tried, 150U);
}

TEST(TraceReader, HugeAndNegativeNumbersAreDiagnostics) {
  const Json good = Json::parse(small_trace());
  std::vector<std::pair<std::string, const Json*>> all;
  leaves(good, "", all);
  std::size_t tried = 0;
  for (const auto& [key, value] : all) {
    if (!value->is_number_integer()) continue;
    // 2^64 does not fit any integer type (it parses as a double), nor does a fraction.
    for (const char* wrong : {"18446744073709551616", "1e300", "-9223372036854775809", "2.5"}) {
      Json j = good;
      at_key(j, key) = Json::parse(wrong);
      auto t = read_trace(j.dump());
      if (key.find("sensing_radius") != std::string::npos) continue;  // any number >= 0 is a radius
      ASSERT_FALSE(t.ok()) << key << " = " << wrong;
      EXPECT_TRUE(has_key(t.error(), key)) << key << " = " << wrong << ":\n" << dump(t.error());
      ++tried;
    }
  }
  EXPECT_GT(tried, 100U);
  // Negative: counts, ticks, sequence numbers and region bounds (coordinates may be negative:
  // that a cell is off the grid is check_trace()'s business).
  for (const std::string key : {"ticks_per_unit", "robots.R0.step_ticks", "robots.R0.hatch", "robots.R0.sensing_radius",
                                "robots.R1.path.ticks", "events[1].seq", "events[4].ack_seq", "events[0].tick",
                                "regions.W.rows[0]"}) {
    Json j = good;
    at_key(j, key) = -1;
    auto t = read_trace(j.dump());
    ASSERT_FALSE(t.ok()) << key;
    EXPECT_TRUE(has_key(t.error(), key)) << key << ":\n" << dump(t.error());
  }
  // A sequence number is 32 bits on the wire.
  auto e = failure([](Json& j) { j["events"][1]["seq"] = 4294967296LL; });
  EXPECT_TRUE(has_key(e, "events[1].seq")) << dump(e);
}

TEST(TraceReader, MissingAndUnknownKeys) {
  auto e = failure([](Json& j) { j.erase("cells"); });
  EXPECT_TRUE(has_key(e, "cells")) << dump(e);
  e = failure([](Json& j) { j["extra"] = 1; });
  EXPECT_TRUE(has_key(e, "")) << dump(e);
  EXPECT_NE(dump(e).find("unknown key 'extra'"), std::string::npos);
  e = failure([](Json& j) { j["robots"]["R0"].erase("hatch"); });
  EXPECT_TRUE(has_key(e, "robots.R0.hatch")) << dump(e);
  e = failure([](Json& j) { j["robots"]["R0"]["region"] = "W"; });  // only heavy robots have one
  EXPECT_TRUE(has_key(e, "robots.R0")) << dump(e);
  e = failure([](Json& j) { j["events"][1].erase("seq"); });
  EXPECT_TRUE(has_key(e, "events[1].seq")) << dump(e);
  e = failure([](Json& j) { j["events"][6]["robot"] = "R0"; });  // invalid_message has from/to
  EXPECT_TRUE(has_key(e, "events[6]")) << dump(e);
  e = failure([](Json& j) { j["events"][3]["outcomes"][1].erase("reason"); });  // rejected: why?
  EXPECT_TRUE(has_key(e, "events[3].outcomes[1].reason")) << dump(e);
  e = failure([](Json& j) { j["events"][3]["outcomes"][0]["request"] = "F[1,2] R1@(1,1)"; });
  EXPECT_TRUE(has_key(e, "events[3].outcomes[0].request")) << dump(e);
  e = failure([](Json& j) { j["events"][2]["type"] = "teleport"; });
  EXPECT_TRUE(has_key(e, "events[2].type")) << dump(e);
  e = failure([](Json& j) { j["regions"]["W"]["rows"] = Json::array({0, 2}); });  // the map has 2 rows
  EXPECT_TRUE(has_key(e, "regions.W.rows")) << dump(e);
  e = failure([](Json& j) { j["map"] = Json::array({"..x", "..."}); });
  EXPECT_TRUE(has_key(e, "map")) << dump(e);
  e = failure([](Json& j) { j["format"] = "mitl-trace/2"; });
  EXPECT_TRUE(has_key(e, "format")) << dump(e);
  e = failure([](Json& j) { j["verdict"]["R1"]["terms"][0]["why"] = 1; });
  EXPECT_TRUE(has_key(e, "verdict.R1.terms[0]")) << dump(e);
  // An old replan without outcomes is not a problem; nor is an accepted outcome without reason.
  Json j = Json::parse(small_trace());
  j["events"][3].erase("outcomes");
  EXPECT_TRUE(read_trace(j.dump()).ok());
}

TEST(TraceReader, TruncatedTextsAreDiagnostics) {
  const std::string text = small_trace();
  for (std::size_t n = 0; n < text.size(); n += 7) {
    const std::string cut = text.substr(0, n);
    auto t = read_trace(cut);
    ASSERT_FALSE(t.ok()) << n;
    ASSERT_FALSE(t.error().diagnostics.empty());
    EXPECT_FALSE(check_trace(cut).problems.empty()) << n;
  }
}

TEST(TraceReader, HostileTextsAreDiagnostics) {
  const std::string deep(100000, '[');
  for (const std::string& text : {deep, deep + std::string(100000, ']'), std::string("{\"run\": ") + deep,
                                  std::string("null"), std::string("\"mitl-trace/1\""), std::string("{}"),
                                  std::string("{\"format\": \"mitl-trace/1\", \"robots\": 3}"),
                                  std::string("\xff\xfe{}"), std::string("{\"a\": \"\xc3\x28\"}"),
                                  std::string("{\"ticks_per_unit\": 1e400}")}) {
    auto t = read_trace(text);
    ASSERT_FALSE(t.ok()) << text.substr(0, 40);
    EXPECT_FALSE(t.error().diagnostics.empty());
    EXPECT_FALSE(check_trace(text).problems.empty()) << text.substr(0, 40);
  }
  // "run" may hold any object, just not one nested deeper than a trace can be.
  Json j = Json::parse(small_trace());
  Json deep_run = Json::object();
  for (int i = 0; i < 70; ++i) deep_run = Json{{"a", deep_run}};
  j["run"] = deep_run;
  auto t = read_trace(j.dump());
  ASSERT_FALSE(t.ok());
  EXPECT_TRUE(has_key(t.error(), "")) << dump(t.error());
}

TEST(TraceReader, ManyProblemsAreCapped) {
  Json j = Json::parse(small_trace());
  Json events = Json::array();
  for (int i = 0; i < 5000; ++i) events.push_back(Json{{"tick", "soon"}});
  j["events"] = events;
  auto t = read_trace(j.dump());
  ASSERT_FALSE(t.ok());
  EXPECT_LE(t.error().diagnostics.size(), 1001U);
  EXPECT_EQ(t.error().diagnostics.back().message, "too many problems; the rest are not listed");
  EXPECT_LE(check_trace(j.dump()).problems.size(), 1001U);
}

}  // namespace
}  // namespace mitl

namespace mitl {
namespace {

// Several agile robots: relays pass check_trace() only between agile robots, collects only
// from a heavy robot to an agile one.
TEST(TraceReader, RelaysAreCheckedByKind) {
  const SimRun run = simulate("three_agile");
  EXPECT_TRUE(check_trace(run.text).problems.empty());
  Json j = Json::parse(run.text);
  std::size_t relay = 0, collect = 0;
  for (std::size_t i = 0; i < j["events"].size(); ++i) {
    if (j["events"][i]["type"] == "relay" && relay == 0) relay = i;
    if (j["events"][i]["type"] == "collect" && collect == 0) collect = i;
  }
  ASSERT_GT(relay, 0u);
  ASSERT_GT(collect, 0u);
  Json bad_relay = j;
  bad_relay["events"][relay]["type"] = "deliver";  // agile -> agile is no delivery
  Json bad_collect = j;
  bad_collect["events"][collect]["type"] = "relay";  // heavy -> agile is no relay
  auto has = [](const TraceProblems& p, const std::string& what) {
    for (const std::string& s : p.problems)
      if (s.find(what) != std::string::npos) return true;
    return false;
  };
  EXPECT_TRUE(has(check_trace(bad_relay.dump()), "which is not a heavy robot"));
  EXPECT_TRUE(has(check_trace(bad_collect.dump()), "which is not agile -> agile"));
}

}  // namespace
}  // namespace mitl
