// Tests of the scenario model and its YAML loader (core/src/scenario.cpp).
#include "mitl/model/scenario.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>

#include "mitl/exchange/sweep.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/verdict.hpp"

namespace {

using mitl::Cell;
using mitl::load_scenario;
using mitl::load_scenario_file;
using mitl::RobotKind;
using mitl::Scenario;

const std::string kSource = MITL_SOURCE_DIR;
const std::string kScenarios = kSource + "/deploy/scenarios/";
const std::string kBad = kSource + "/tests/data/bad_scenarios/";

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string squash_spaces(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == ' ' && (out.empty() || out.back() == ' ')) continue;
    out.push_back(c);
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

Scenario load_ok(const std::string& path) {
  auto r = load_scenario_file(path);
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().format());
  if (!r.ok()) return Scenario{};
  return std::move(r).value();
}

mitl::Diagnostic load_bad(std::string_view text) {
  auto r = load_scenario(text, "inline.yaml");
  EXPECT_FALSE(r.ok());
  return r.ok() ? mitl::Diagnostic{} : r.error();
}

// --- the paper's case study ------------------------------------------------------------------

class ScenarioPaper : public ::testing::Test {
 protected:
  void SetUp() override {
    s_ = load_ok(kScenarios + "paper_case_study.yaml");
    // The authors' encoding of the case study, kept in the repository (a copy of the team's
    // shared/reference/case_study_1.json) so that a clone checks itself against it.
    json_ = nlohmann::json::parse(read_text(kSource + "/tests/data/case_study_1.json"), nullptr, false);
  }
  Scenario s_;
  nlohmann::json json_;
};

TEST_F(ScenarioPaper, GridMatchesTheReference) {
  EXPECT_EQ(s_.name, "paper-case-study-1");
  ASSERT_EQ(s_.grid.rows(), 20);
  ASSERT_EQ(s_.grid.cols(), 20);
  int obstacles = 0;
  for (int i = 0; i < s_.grid.size(); ++i) obstacles += s_.grid.is_free(s_.grid.cell(i)) ? 0 : 1;
  EXPECT_EQ(obstacles, 44);
  if (json_.is_discarded()) GTEST_SKIP() << "reference JSON not found";
  std::set<Cell> expected;
  for (const auto& o : json_["obstacles"]) expected.insert(Cell{o[0].get<int>(), o[1].get<int>()});
  for (int i = 0; i < s_.grid.size(); ++i)
    EXPECT_EQ(!s_.grid.is_free(s_.grid.cell(i)), expected.count(s_.grid.cell(i)) == 1) << mitl::to_string(s_.grid.cell(i));
}

TEST_F(ScenarioPaper, RegionsStartsAndParameters) {
  ASSERT_EQ(s_.regions.size(), 4u);
  const int bounds[4][4] = {{0, 9, 0, 9}, {0, 9, 10, 19}, {10, 19, 10, 19}, {10, 19, 0, 9}};
  for (int i = 0; i < 4; ++i) {
    const mitl::Region& w = s_.regions[static_cast<std::size_t>(i)];
    EXPECT_EQ(w.name, "W" + std::to_string(i + 1));
    EXPECT_EQ(w.row_lo, bounds[i][0]);
    EXPECT_EQ(w.row_hi, bounds[i][1]);
    EXPECT_EQ(w.col_lo, bounds[i][2]);
    EXPECT_EQ(w.col_hi, bounds[i][3]);
  }
  EXPECT_EQ(s_.ticks_per_unit, 11);
  EXPECT_FALSE(s_.ticks_per_unit_given);
  // Eq. (8) as published: (2 N_x + h_a) / (2 r0 - h_a) = (2 * 10 + 2) / (2 * 2 - 2) = 11.
  EXPECT_EQ(mitl::eq8_paper_min_ratio(s_.regions, 2, 2), 11);
  EXPECT_EQ(s_.metric, mitl::SensingMetric::Euclidean);
  EXPECT_EQ(s_.exchange, mitl::ExchangeMode::Paper);
  EXPECT_TRUE(s_.cells.empty());

  ASSERT_EQ(s_.robots.size(), 5u);
  const char* order[] = {"R0", "R1", "R2", "R3", "R4"};
  const Cell starts[] = {{0, 4}, {0, 0}, {0, 19}, {19, 19}, {19, 0}};
  for (std::size_t i = 0; i < 5; ++i) {
    EXPECT_EQ(s_.robots[i].name, order[i]);
    EXPECT_EQ(s_.robots[i].start, starts[i]);
  }
  const mitl::RobotSpec* r0 = s_.agile();
  ASSERT_NE(r0, nullptr);
  EXPECT_EQ(r0->name, "R0");
  EXPECT_EQ(r0->hatch, 2);
  EXPECT_DOUBLE_EQ(r0->sensing_radius, 2);
  EXPECT_EQ(r0->step_ticks, 1);
  EXPECT_TRUE(r0->flies);
  for (std::size_t i = 1; i < 5; ++i) {
    const mitl::RobotSpec& r = s_.robots[i];
    EXPECT_EQ(r.kind, RobotKind::Heavy);
    EXPECT_EQ(r.region, "W" + std::to_string(i));
    EXPECT_DOUBLE_EQ(r.sensing_radius, 1);
    EXPECT_EQ(r.step_ticks, 11);
  }
  EXPECT_EQ(s_.robot("R3"), &s_.robots[3]);
  EXPECT_EQ(s_.robot("R9"), nullptr);
  EXPECT_EQ(s_.region("W2"), &s_.regions[1]);
  EXPECT_EQ(s_.region("W5"), nullptr);
}

TEST_F(ScenarioPaper, MissionsAreTableOneText) {
  EXPECT_EQ(s_.robot("R1")->mission, "G[7,10] R1@W1.13 & F[50,55] (R1@W1.15 & R4@W1.15)");
  EXPECT_TRUE(s_.robot("R0")->mission.empty());
  // mission_location is the first character of the mission text in the file.
  const std::string text = read_text(kScenarios + "paper_case_study.yaml");
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  for (const char* name : {"R1", "R2", "R3", "R4"}) {
    const mitl::RobotSpec* r = s_.robot(name);
    ASSERT_GT(r->mission_location.line, 0);
    const std::string& l = lines.at(static_cast<std::size_t>(r->mission_location.line - 1));
    EXPECT_EQ(l.substr(static_cast<std::size_t>(r->mission_location.column - 1), r->mission.size()), r->mission);
  }
  if (json_.is_discarded()) GTEST_SKIP() << "reference JSON not found";
  for (const auto& [robot, spec] : json_["specifications"].items())
    EXPECT_EQ(s_.robot(robot)->mission, squash_spaces(spec["paper"].get<std::string>())) << robot;
}

TEST_F(ScenarioPaper, RegionIndexCellsResolveLikeThePaper) {
  if (json_.is_discarded()) GTEST_SKIP() << "reference JSON not found";
  int checked = 0;
  for (const auto& [robot, spec] : json_["specifications"].items()) {
    for (const auto& [ref, cell] : spec["cells"].items()) {
      const std::size_t dot = ref.find('.');
      const mitl::Region* w = s_.region(ref.substr(0, dot));
      ASSERT_NE(w, nullptr) << ref;
      const auto got = w->free_cell(s_.grid, std::stoll(ref.substr(dot + 1)));
      ASSERT_TRUE(got.has_value()) << ref;
      EXPECT_EQ(*got, (Cell{cell[0].get<int>(), cell[1].get<int>()})) << ref;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 10);
  EXPECT_EQ(s_.region("W1")->free_cell(s_.grid, 13), (Cell{1, 3}));
}

// --- the small scenarios ---------------------------------------------------------------------

TEST(ScenarioSmall, TwoRobotsSmall) {
  const Scenario s = load_ok(kScenarios + "two_robots_small.yaml");
  EXPECT_EQ(s.grid.rows(), 8);
  EXPECT_EQ(s.grid.cols(), 8);
  ASSERT_EQ(s.regions.size(), 2u);
  EXPECT_EQ(s.ticks_per_unit, (2 * 4 + 2) / (2 * 2 - 2));  // Eq. (8), 4 columns
  EXPECT_EQ(s.cells.at("DOCK"), (Cell{6, 2}));
  EXPECT_EQ(s.region("A")->free_cell(s.grid, 10), (Cell{2, 3}));
  EXPECT_EQ(s.region("B")->free_cell(s.grid, 4), (Cell{1, 4}));
  EXPECT_EQ(s.region("B")->free_cell(s.grid, 12), (Cell{3, 6}));
  ASSERT_EQ(s.robots.size(), 3u);
  EXPECT_EQ(s.robot("R2")->step_ticks, 5);
  EXPECT_NE(s.robot("R2")->mission.find("F[50,60] (R2@B.12 & R1@B.12)"), std::string::npos);
}

TEST(ScenarioSmall, SingleRobot) {
  const Scenario s = load_ok(kScenarios + "single_robot.yaml");
  EXPECT_EQ(s.agile(), nullptr);
  EXPECT_EQ(s.ticks_per_unit, 1);
  ASSERT_EQ(s.robots.size(), 1u);
  EXPECT_DOUBLE_EQ(s.robots[0].sensing_radius, 1.5);
  EXPECT_EQ(s.robots[0].step_ticks, 1);
  EXPECT_EQ(s.region("W")->free_cell(s.grid, 7), (Cell{1, 3}));
}

TEST(ScenarioSmall, ChebyshevNoFly) {
  const Scenario s = load_ok(kScenarios + "chebyshev_no_fly.yaml");
  EXPECT_EQ(s.metric, mitl::SensingMetric::Chebyshev);
  EXPECT_EQ(s.exchange, mitl::ExchangeMode::Eager);
  EXPECT_TRUE(s.ticks_per_unit_given);
  EXPECT_EQ(s.ticks_per_unit, 6);
  ASSERT_NE(s.agile(), nullptr);
  EXPECT_FALSE(s.agile()->flies);
  EXPECT_EQ(s.robot("R1")->step_ticks, 6);
  EXPECT_EQ(s.robot("R2")->step_ticks, 12);
  EXPECT_EQ(s.robot("R1")->mission_location.line, 20);  // continuation line of the flow map
}

/// The map and roster of the online-task tests, up to the heavy robots.
constexpr const char* kOnlineHead = R"yaml(name: online
ticks_per_unit: 2
map: |
  ....
  ....
regions:
  A: {rows: [0, 1], cols: [0, 1]}
  B: {rows: [0, 1], cols: [2, 3]}
robots:
  R0: {kind: agile, start: [0, 0], sensing_radius: 2, hatch: 1}
)yaml";

// Online tasks (docs/scenario.md): arrivals in ticks on the tick grid, kept in arrival order
// (file order among equal arrivals) with their place in the file; the horizon in ticks; a
// task's formula analyzes as its robot's, located at tasks[i].mission; the run's default end
// covers the horizon and every task window.
TEST(ScenarioTasks, LoadInArrivalOrderWithTicksAndLocations) {
  const std::string text = std::string(kOnlineHead) + R"yaml(  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1, mission: "F[1,2] R1@(0,1)"}
  R2: {kind: heavy, start: [1, 3], region: B, sensing_radius: 1}
horizon: 40.5
tasks:
  - {at: 12, robot: R2, mission: "F[20,30] R2@(0,3)"}
  - {at: 3.5, robot: R1, mission: "G[10,11] R1@(1,1) & F[44,50] R2@(1,2)"}
  - {at: 12, robot: R1, mission: "F[13,14] R1@(0,0)"}
)yaml";
  auto loaded = mitl::load_scenario(text, "online.yaml");
  ASSERT_TRUE(loaded) << loaded.error().format();
  const mitl::Scenario& s = loaded.value();
  ASSERT_EQ(s.horizon, std::optional<mitl::Tick>(81));
  EXPECT_EQ(s.horizon_text, "40.5");
  ASSERT_EQ(s.tasks.size(), 3u);
  EXPECT_EQ(s.tasks[0].at, 7);
  EXPECT_EQ(s.tasks[0].at_text, "3.5");
  EXPECT_EQ(s.tasks[0].robot, "R1");
  EXPECT_EQ(s.tasks[0].index, 1u);
  EXPECT_EQ(s.tasks[1].index, 0u);
  EXPECT_EQ(s.tasks[2].index, 2u);
  EXPECT_EQ(s.tasks[1].at, 24);
  EXPECT_EQ(s.tasks[0].mission_location.line, 16);
  auto first = mitl::analyze_task(s, 0);
  ASSERT_TRUE(first) << first.error().format();
  ASSERT_EQ(first->terms.size(), 2u);
  EXPECT_EQ(first->terms[0].cls, mitl::TermClass::Own);
  EXPECT_EQ(first->terms[1].cls, mitl::TermClass::Collab);
  EXPECT_FALSE(mitl::first_invalid_formula(s).has_value());
  // The latest window end is tick 100 (F[44,50] at 2 ticks per unit), plus R1's step of 2.
  EXPECT_EQ(mitl::default_end_tick(s), 102);
}

// A task's formula is checked as a mission is, and the diagnostic names the task by its place
// in the file and points into its line.
TEST(ScenarioTasks, AnInvalidTaskFormulaNamesItsKeyAndLine) {
  const std::string text = std::string(kOnlineHead) + R"yaml(  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1}
  R2: {kind: heavy, start: [1, 3], region: B, sensing_radius: 1}
horizon: 40
tasks:
  - {at: 12, robot: R2, mission: "F[20,30] R2@(0,3)"}
  - {at: 3, robot: R1, mission: "F[10,11] R1@(1,1) | F[4,5] R1@(0,0)"}
)yaml";
  auto loaded = mitl::load_scenario(text, "online.yaml");
  ASSERT_TRUE(loaded) << loaded.error().format();
  const auto bad = mitl::first_invalid_formula(loaded.value());
  ASSERT_TRUE(bad.has_value());
  EXPECT_EQ(bad->key, "tasks[1].mission");
  EXPECT_EQ(bad->line, 16);
  EXPECT_EQ(bad->file, "online.yaml");
}

// --- bad input -------------------------------------------------------------------------------

struct BadCase {
  const char* key;  ///< expected Diagnostic::key (exact)
  int line;         ///< expected 1-based line
  int column;       ///< expected 1-based column, 0: not checked
  const char* says; ///< substring of the message
};

const std::map<std::string, BadCase>& bad_cases() {
  static const std::map<std::string, BadCase> cases = {
      {"malformed_yaml", {"", 9, 32, "YAML syntax error"}},
      {"ragged_map", {"map", 4, 7, "ragged"}},
      {"bad_map_char", {"map", 6, 5, "must be '#' or '.'"}},
      {"empty_map", {"map", 2, 6, "map is empty"}},
      {"overlapping_regions", {"regions.B", 9, 3, "overlaps region A at cell (0,1)"}},
      {"regions_not_covering", {"regions", 7, 1, "cell (3,2) is not in any region"}},
      {"reversed_region_range", {"regions.A.rows", 8, 13, "reversed"}},
      {"region_outside_grid", {"regions.B.cols", 9, 27, "leaves the 4x4 grid"}},
      {"start_on_obstacle", {"robots.R1.start", 12, 28, "obstacle"}},
      {"start_outside_grid", {"robots.R2.start", 13, 28, "outside the 4x4 grid"}},
      {"heavy_start_outside_region", {"robots.R2.start", 13, 28, "outside R2's region B"}},
      {"no_fly_on_obstacle", {"robots.R0.start", 11, 28, "does not fly"}},
      {"unknown_robot_key", {"robots.R1.speed", 12, 66, "unknown key 'speed'"}},
      {"unknown_top_level_key", {"obstacles", 7, 1, "unknown key 'obstacles'"}},
      {"hatch_on_heavy", {"robots.R1.hatch", 12, 66, "not allowed for a heavy robot"}},
      {"unknown_region", {"robots.R2.region", 13, 44, "unknown region 'C'"}},
      {"shared_region", {"robots.R2.region", 13, 44, "already the work region of heavy robot R1"}},
      {"missing_regions", {"regions", 9, 44, "required when there are heavy robots"}},
      {"duplicate_names", {"robots.A", 13, 3, "already used by the region 'A'"}},
      {"duplicate_robot_key", {"robots.R1", 13, 3, "duplicate key 'R1'"}},
      {"bad_identifier", {"robots.2R", 13, 3, "not a valid robot name"}},
      {"bad_metric", {"sensing.metric", 10, 19, "euclidean, chebyshev"}},
      {"negative_radius", {"robots.R1.sensing_radius", 12, 63, "between 0 and 1000"}},
      {"huge_radius", {"robots.R1.sensing_radius", 12, 63, "between 0 and 1000"}},
      {"missing_hatch", {"robots.R0.hatch", 11, 3, "missing required key 'hatch'"}},
      {"huge_number", {"ticks_per_unit", 2, 17, "too large"}},
      {"zero_ticks", {"ticks_per_unit", 2, 17, "between 1 and 1000000"}},
      {"string_for_int", {"robots.R0.hatch", 11, 62, "must be an integer"}},
      {"quoted_int", {"ticks_per_unit", 2, 17, "got the string \"11\""}},
      {"agile_regions_overlap", {"robots.R3.regions[1]", 14, 78, "already in agile robot R0's regions"}},
      {"task_unknown_robot", {"tasks[0].robot", 17, 20, "unknown robot 'R9'"}},
      {"task_for_agile_robot", {"tasks[0].robot", 17, 20, "tasks go to heavy robots"}},
      {"task_off_tick_grid", {"tasks[0].at", 17, 10, "not on the tick grid (2 ticks per time unit)"}},
      {"task_after_horizon", {"tasks[1].at", 18, 10, "after the horizon 20"}},
      {"tasks_without_horizon", {"horizon", 15, 1, "required with tasks"}},
      {"task_missing_mission", {"tasks[0].mission", 17, 5, "missing required key 'mission'"}},
      {"tasks_not_a_list", {"tasks", 16, 8, "must be a list of tasks"}},
      {"horizon_zero", {"horizon", 15, 10, "must be positive"}},
      {"task_negative_time", {"tasks[0].at", 17, 10, "non-negative number of time units"}},
      {"agile_regions_unknown", {"robots.R3.regions[1]", 14, 78, "unknown region 'C'"}},
      {"agile_regions_twice", {"robots.R3.regions[1]", 14, 78, "region B is listed twice"}},
      {"agile_regions_missing", {"robots.R3.regions", 15, 74, "region B has a heavy robot but is in no agile robot's regions"}},
      {"bad_agile_strategy", {"agile_strategy", 10, 17, "partition, staggered"}},
      {"cell_on_obstacle", {"cells.DOCK", 11, 9, "obstacle"}},
      {"bad_kind", {"robots.R2.kind", 13, 14, "heavy, agile"}},
      {"bad_bool", {"robots.R0.flies", 11, 72, "true or false"}},
      {"missing_name", {"name", 2, 1, "missing required key 'name'"}},
      {"no_robots", {"robots", 10, 9, "at least one robot"}},
      {"not_a_mapping", {"", 1, 1, "must be a mapping"}},
      {"deep_nesting", {"", 1, 71, "nesting deeper than 64"}},
      {"mission_not_string", {"robots.R1.mission", 12, 75, "must be a string"}},
  };
  return cases;
}

TEST(ScenarioBad, EveryFileFailsWithKeyAndLine) {
  for (const auto& [name, want] : bad_cases()) {
    SCOPED_TRACE(name);
    const std::string path = kBad + name + ".yaml";
    ASSERT_TRUE(std::filesystem::exists(path));
    auto r = load_scenario_file(path);
    ASSERT_FALSE(r.ok());
    const mitl::Diagnostic& d = r.error();
    EXPECT_EQ(d.file, path);
    EXPECT_EQ(d.key, want.key) << d.format();
    EXPECT_EQ(d.line, want.line) << d.format();
    EXPECT_GT(d.line, 0);
    if (want.column > 0) {
      EXPECT_EQ(d.column, want.column) << d.format();
    }
    EXPECT_NE(d.message.find(want.says), std::string::npos) << d.format();
    EXPECT_NE(d.format().find(path + ":" + std::to_string(want.line) + ":"), std::string::npos);
  }
}

TEST(ScenarioBad, EveryFileInTheDirectoryHasACase) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kBad)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    EXPECT_EQ(bad_cases().count(entry.path().stem().string()), 1u) << entry.path();
  }
  EXPECT_EQ(files, static_cast<int>(bad_cases().size()));
}

TEST(ScenarioBad, CaretMarksTheOffendingText) {
  auto r = load_scenario_file(kBad + "bad_map_char.yaml");
  ASSERT_FALSE(r.ok());
  const mitl::Diagnostic& d = r.error();
  EXPECT_EQ(d.source_line, "  ..x.");
  EXPECT_EQ(d.caret_begin, 4);
  EXPECT_EQ(d.caret_length, 1);
}

TEST(ScenarioBad, MissingFile) {
  auto r = load_scenario_file(kBad + "does_not_exist.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("cannot open"), std::string::npos);
  EXPECT_EQ(r.error().file, kBad + "does_not_exist.yaml");
}

// --- inline corner cases ---------------------------------------------------------------------

constexpr const char* kTiny = R"(name: tiny
map: |
  ...
  .#.
regions:
  A: {rows: [0, 1], cols: [0, 2]}
robots:
  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1}
)";

TEST(ScenarioInline, DefaultsWithoutAgile) {
  auto r = load_scenario(kTiny);
  ASSERT_TRUE(r.ok()) << r.error().format();
  EXPECT_EQ(r->file, "");
  EXPECT_EQ(r->ticks_per_unit, 1);
  EXPECT_EQ(r->robots[0].step_ticks, 1);
  EXPECT_TRUE(r->robots[0].mission.empty());
  EXPECT_EQ(r->robots[0].mission_location.line, 0);
}

TEST(ScenarioInline, MapAsSequenceOfRows) {
  auto r = load_scenario("name: s\nmap: ['...', '.#.']\nrobots:\n  R0: {kind: agile, start: [1, 1], sensing_radius: 1, hatch: 1}\n");
  ASSERT_TRUE(r.ok()) << r.error().format();
  EXPECT_FALSE(r->grid.is_free({1, 1}));
  EXPECT_EQ(r->ticks_per_unit, 1);  // no region to sweep
  const mitl::Diagnostic d = load_bad("name: s\nmap:\n  - '...'\n  - '.x.'\nrobots: {R0: {kind: agile, start: [0, 0], sensing_radius: 1, hatch: 1}}\n");
  EXPECT_EQ(d.key, "map");
  EXPECT_EQ(d.line, 4);
}

TEST(ScenarioInline, DerivedTicksScaleWithAgileStep) {
  std::string text = kTiny;
  // Eq. (8): (2 * 3 + 1) / (2 * 1.5 - 1) = 3.5, rounded up to 4, times the agile step.
  text += "  R0: {kind: agile, start: [1, 1], sensing_radius: 1.5, hatch: 1, step_ticks: 2}\n";
  auto r = load_scenario(text);
  ASSERT_TRUE(r.ok()) << r.error().format();
  EXPECT_FALSE(r->ticks_per_unit_given);
  EXPECT_EQ(r->ticks_per_unit, 4 * 2);
  EXPECT_EQ(r->robot("R1")->step_ticks, 8);
  EXPECT_EQ(r->robot("R0")->step_ticks, 2);
  // Derivation beyond the limit is an error, not an overflow: (6 + 1) / 1 * 1000000.
  std::string big = kTiny;
  big += "  R0: {kind: agile, start: [1, 1], sensing_radius: 1, hatch: 1, step_ticks: 1000000}\n";
  const mitl::Diagnostic d = load_bad(big);
  EXPECT_EQ(d.key, "ticks_per_unit");
  EXPECT_EQ(d.line, 9);
  EXPECT_NE(d.message.find("Eq. (8)"), std::string::npos) << d.message;
}

constexpr const char* kOpen = R"(name: open
map: |
  .......
  .......
  .......
  .......
  .......
  .......
  .......
regions:
  A: {rows: [0, 6], cols: [0, 6]}
robots:
  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1}
)";

TEST(ScenarioInline, DerivedTicksFollowThePapersEq8) {
  // r0 = 1, h_a = 1, width 7: (2 * 7 + 1) / (2 * 1 - 1) = 15 (the old reading gave 7).
  auto r = load_scenario(std::string(kOpen) + "  R0: {kind: agile, start: [0, 0], sensing_radius: 1, hatch: 1}\n");
  ASSERT_TRUE(r.ok()) << r.error().format();
  EXPECT_EQ(r->ticks_per_unit, 15);
  EXPECT_EQ(r->robot("R1")->step_ticks, 15);
  // Given explicitly, it is kept whatever Eq. (8) says.
  auto given = load_scenario(std::string("ticks_per_unit: 3\n") + kOpen +
                             "  R0: {kind: agile, start: [0, 0], sensing_radius: 1, hatch: 1}\n");
  ASSERT_TRUE(given.ok()) << given.error().format();
  EXPECT_EQ(given->ticks_per_unit, 3);
}

TEST(ScenarioInline, DerivedTicksWhenEq8IsImpossible) {
  // h_a = 2 r0: the paper has no value. On the grid the lanes (spacing min(h_a, 2 floor(r0) + 1))
  // still leave no row unsensed, and the exact evasion check proves a ratio: that is used.
  auto r = load_scenario(std::string(kOpen) + "  R0: {kind: agile, start: [0, 0], sensing_radius: 2, hatch: 4}\n");
  ASSERT_TRUE(r.ok()) << r.error().format();
  EXPECT_FALSE(mitl::eq8_paper_min_ratio(r->regions, 2, 4).has_value());
  const mitl::SweepParams p{2, 4, true, mitl::SensingMetric::Euclidean};
  mitl::RobotSpec heavy = *r->robot("R1");
  const mitl::ExactRatio e = mitl::exact_min_ratio(r->grid, r->regions[0], p, heavy, {0, 0});
  ASSERT_TRUE(e.min_ratio.has_value());
  EXPECT_TRUE(e.unbounded);
  EXPECT_EQ(r->ticks_per_unit, *e.min_ratio);
  EXPECT_GT(r->ticks_per_unit, 1);
  // r0 = 1, h_a = 3: lanes 3 rows apart leave bands that only touch; a heavy robot steps across
  // at any speed, nothing is proven, and ticks_per_unit stays 1 (`mitl check` reports it).
  auto none = load_scenario(std::string(kOpen) + "  R0: {kind: agile, start: [0, 0], sensing_radius: 1, hatch: 3}\n");
  ASSERT_TRUE(none.ok()) << none.error().format();
  EXPECT_EQ(none->ticks_per_unit, 1);
}

TEST(ScenarioInline, MapErrorLinesFollowTheBlock) {
  // Explicit indentation indicator, a comment on the header, CRLF line ends.
  const mitl::Diagnostic d = load_bad("name: t\r\n# comment\r\nmap: |2  # rows\r\n  ...\r\n  ..\r\nrobots: {}\r\n");
  EXPECT_EQ(d.key, "map");
  EXPECT_EQ(d.line, 5);
  EXPECT_EQ(d.column, 5);
  EXPECT_NE(d.message.find("ragged"), std::string::npos);
  const mitl::Diagnostic folded = load_bad("name: t\nmap: >\n  ...\n  .x.\nrobots: {}\n");
  EXPECT_EQ(folded.key, "map");
  EXPECT_EQ(folded.line, 2);
}

TEST(ScenarioInline, NullValuesPointAtTheirKey) {
  const mitl::Diagnostic d = load_bad("name: t\nmap: |\n  ..\nrobots:\n  R0:\n    kind: agile\n    start:\n    hatch: 1\n");
  EXPECT_EQ(d.key, "robots.R0.start");
  EXPECT_EQ(d.line, 7);
  const mitl::Diagnostic e = load_bad("name:\nmap: |\n  ..\n");
  EXPECT_EQ(e.key, "name");
  EXPECT_EQ(e.line, 1);
}

TEST(ScenarioInline, HostileInputIsADiagnostic) {
  const char* inputs[] = {
      "",
      "# only a comment\n",
      "&a [*a]\n",
      "name: &a [*a]\nmap: |\n  .\nrobots: {}\n",
      "name: x\n---\nname: y\n",
      "name: x\nmap: |\n  .\nrobots: {R0: {kind: agile, start: [99999999999999999999, 0], sensing_radius: 1, hatch: 1}}\n",
      "name: x\nmap: |\n  .\nrobots: {R0: {kind: agile, start: [0, 0], sensing_radius: .nan, hatch: 1}}\n",
      "name: x\nmap: |\n  .\nrobots: {R0: {kind: agile, start: [0, 0], sensing_radius: 1e999, hatch: 1}}\n",
      "name: x\nmap: |\n  .\nrobots: {R0: {kind: agile, start: [0, 0, 0], sensing_radius: 1, hatch: +-1}}\n",
      "name: x\nmap: |\n  .\nrobots: {[1]: 2}\n",
      "name: x\nmap: |\n  .\nrobots: {F: {kind: agile, start: [0, 0], sensing_radius: 1, hatch: 1}}\n",
      "\"unterminated\n",
      "name: x\n\t- bad tab\n",
  };
  for (const char* in : inputs) {
    SCOPED_TRACE(in);
    const mitl::Diagnostic d = load_bad(in);
    EXPECT_GT(d.line, 0);
    EXPECT_FALSE(d.message.empty());
  }
  std::string deep_block;
  for (int i = 0; i < 3000; ++i) deep_block += "- ";
  deep_block += "x\n";
  EXPECT_GT(load_bad(deep_block).line, 0);
}

TEST(ScenarioEq8, PaperMinRatio) {
  std::vector<mitl::Region> regions = {{"A", 0, 9, 0, 9}, {"B", 0, 4, 10, 29}};
  EXPECT_EQ(mitl::eq8_paper_min_ratio(regions, 2, 2), (2 * 20 + 2) / (2 * 2 - 2));  // the widest region
  EXPECT_EQ(mitl::eq8_paper_min_ratio({}, 2, 2), 1);
  EXPECT_EQ(mitl::eq8_paper_min_ratio(regions, 2, 4), std::nullopt);
  EXPECT_THROW((void)mitl::eq8_paper_min_ratio(regions, 2, 0), mitl::InvalidArgument);
}

}  // namespace
