// `mode: planning` campaigns (planning_study.hpp): the paper's Fig. 6 timing study, parsed,
// expanded, measured and summarised; every plan validated by the monitor.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mitl/experiment/campaign.hpp"
#include "mitl/experiment/experiment_stats.hpp"
#include "support/campaign_text.hpp"

namespace {

using mitl::Campaign;
using mitl::testing::kGood;
using mitl::testing::parse_ok;

const std::string kSource = MITL_SOURCE_DIR;

}  // namespace

#include "mitl/experiment/planning_study.hpp"
#include "mitl/planning/central_scenario.hpp"

namespace {

// ---- mode planning (the timing study, planning_study.hpp) --------------------------------------

const char* kPlanning = R"(name: fig
mode: planning
robots: [2, 4]
region_sizes: [3x2, 4, 10x10]
instances: 5
seed: 11
central_deadline_s: 7.5
jobs: 2
timeout_s: 40
)";

TEST(PlanningCampaign, ParsesEveryKey) {
  const Campaign c = parse_ok(kPlanning);
  ASSERT_TRUE(c.planning.has_value());
  const mitl::PlanningCampaign& p = *c.planning;
  EXPECT_EQ(c.name, "fig");
  EXPECT_EQ(p.robots, (std::vector<int>{2, 4}));
  ASSERT_EQ(p.region_sizes.size(), 3u);
  EXPECT_EQ(p.region_sizes[0], (mitl::RegionSize{3, 2}));
  EXPECT_EQ(p.region_sizes[1], (mitl::RegionSize{4, 4}));  // SIDE: square
  EXPECT_EQ(p.region_sizes[2].text(), "10x10");
  EXPECT_EQ(p.instances, 5);
  EXPECT_EQ(p.seed, 11u);
  EXPECT_EQ(p.central_deadline_s, 7.5);
  EXPECT_EQ(p.line, 2);
  EXPECT_EQ(c.jobs, 2);
  EXPECT_EQ(c.timeout_s, 40);
  // No sim/launch matrix: expand() gives nothing, expand_planning() the instances.
  EXPECT_TRUE(c.scenarios.empty());
  EXPECT_TRUE(c.seeds.empty());
  EXPECT_TRUE(mitl::expand(c).empty());
}

TEST(PlanningCampaign, Defaults) {
  const Campaign c = parse_ok("mode: planning\nrobots: 2\nregion_sizes: 3x2\ninstances: 1\n");
  ASSERT_TRUE(c.planning.has_value());
  EXPECT_EQ(c.planning->seed, 1u);
  EXPECT_EQ(c.planning->central_deadline_s, 60);
  EXPECT_EQ(c.timeout_s, 300);  // max(300, 2 * 60 + 60)
  EXPECT_FALSE(c.jobs.has_value());
  const Campaign slow = parse_ok("mode: planning\nrobots: 2\nregion_sizes: 3x2\ninstances: 1\ncentral_deadline_s: 600\n");
  EXPECT_EQ(slow.timeout_s, 1260);
  const Campaign off = parse_ok("mode: planning\nrobots: 2\nregion_sizes: 3x2\ninstances: 1\ncentral_deadline_s: 0\n");
  EXPECT_EQ(off.planning->central_deadline_s, 0);  // the baseline is not run
  // Sim and launch campaigns have no planning part.
  EXPECT_FALSE(parse_ok(kGood).planning.has_value());
}


// Mode planning's own mistakes.
using mitl::testing::BadCase;

class BadPlanningCampaign : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadPlanningCampaign, NamesLineAndKey) { mitl::testing::expect_names_line_and_key(GetParam()); }

const std::string kHead = "scenarios: s.yaml\n";                                  // line 1
const std::string kPlan = "mode: planning\nrobots: [2, 4]\nregion_sizes: [3x2]\n";  // lines 1-3

INSTANTIATE_TEST_SUITE_P(
    Planning, BadPlanningCampaign,
    ::testing::Values(
        BadCase{"bad_mode_lists_planning", kHead + "mode: plan\nseeds: 1\n", 2, "mode", "must be one of sim, launch, planning"},
        BadCase{"missing_robots", "mode: planning\nregion_sizes: 3x2\ninstances: 2\n", 1, "robots",
                "missing required key 'robots'"},
        BadCase{"missing_sizes", "mode: planning\nrobots: 2\ninstances: 2\n", 1, "region_sizes",
                "missing required key 'region_sizes'"},
        BadCase{"missing_instances", kPlan, 1, "instances", "missing required key 'instances'"},
        BadCase{"planning_has_no_scenarios", kPlan + "instances: 2\nscenarios: s.yaml\n", 5, "scenarios",
                "for modes sim and launch"},
        BadCase{"planning_has_no_seeds", kPlan + "instances: 2\nseeds: 3\n", 5, "seeds", "mode planning generates"},
        BadCase{"planning_has_no_faults", kPlan + "instances: 2\nfaults: {loss: 0.1}\n", 5, "faults",
                "for modes sim and launch"},
        BadCase{"sim_has_no_robots", kHead + "mode: sim\nseeds: 1\nrobots: 2\n", 4, "robots", "for mode planning"},
        BadCase{"launch_has_no_central_deadline", kHead + "mode: launch\nseeds: 1\ncentral_deadline_s: 5\n", 4,
                "central_deadline_s", "for mode planning"},
        BadCase{"zero_robots", "mode: planning\nrobots: [2, 0]\nregion_sizes: 3x2\ninstances: 2\n", 2, "robots[1]",
                "between 1 and 64"},
        BadCase{"robots_not_a_number", "mode: planning\nrobots: two\nregion_sizes: 3x2\ninstances: 2\n", 2, "robots",
                "must be an integer"},
        BadCase{"duplicate_robots", "mode: planning\nrobots: [4, 4]\nregion_sizes: 3x2\ninstances: 2\n", 2, "robots[1]",
                "duplicate value 4"},
        BadCase{"bad_size", "mode: planning\nrobots: 2\nregion_sizes: [3x2, 3by2]\ninstances: 2\n", 3, "region_sizes[1]",
                "must be a region size ROWSxCOLS"},
        BadCase{"size_too_small", "mode: planning\nrobots: 2\nregion_sizes: [1x3]\ninstances: 2\n", 3, "region_sizes[0]",
                "sides 2..256"},
        BadCase{"size_a_map", "mode: planning\nrobots: 2\nregion_sizes: {rows: 3}\ninstances: 2\n", 3, "region_sizes",
                "got nothing"},
        BadCase{"duplicate_size", "mode: planning\nrobots: 2\nregion_sizes: [3x2, 4x4, 3x2]\ninstances: 2\n", 3,
                "region_sizes[2]", "duplicate value 3x2"},
        BadCase{"zero_instances", kPlan + "instances: 0\n", 4, "instances", "between 1 and 100000"},
        BadCase{"negative_seed_planning", kPlan + "instances: 2\nseed: -1\n", 5, "seed", "between 0 and"},
        BadCase{"negative_deadline", kPlan + "instances: 2\ncentral_deadline_s: -1\n", 5, "central_deadline_s",
                "between 0 and 86400"},
        BadCase{"deadline_not_a_number", kPlan + "instances: 2\ncentral_deadline_s: soon\n", 5, "central_deadline_s",
                "must be a number"},
        BadCase{"timeout_below_deadline", kPlan + "instances: 2\ncentral_deadline_s: 60\ntimeout_s: 65\n", 6, "timeout_s",
                "at least central_deadline_s + 10 = 70"},
        BadCase{"planning_bad_jobs", kPlan + "instances: 2\njobs: 0\n", 5, "jobs", "between 1 and 256"},
        BadCase{"planning_too_many_runs", "mode: planning\nrobots: [2, 4]\nregion_sizes: [3x2, 3x3]\ninstances: 30000\n", 4,
                "instances", "expands to 120000 runs"}),
    [](const auto& info) { return std::string(info.param.name); });


TEST(PlanningCampaign, ExpandsInMatrixOrderWithStableIds) {
  const Campaign c = parse_ok(kPlanning);
  const std::vector<mitl::PlanningRun> runs = mitl::expand_planning(c);
  ASSERT_EQ(runs.size(), 2u * 3u * 5u);
  // Robots outermost, then sizes, instances innermost; instance i has seed 11 + i - 1.
  EXPECT_EQ(runs[0].robots, 2);
  EXPECT_EQ(runs[0].size.text(), "3x2");
  EXPECT_EQ(runs[0].instance, 1);
  EXPECT_EQ(runs[0].run.seed, 11u);
  EXPECT_EQ(runs[4].run.seed, 15u);
  EXPECT_EQ(runs[5].size.text(), "4x4");
  EXPECT_EQ(runs[15].robots, 4);
  std::set<std::string> ids;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    EXPECT_EQ(runs[i].run.index, i);
    EXPECT_TRUE(ids.insert(runs[i].run.id).second) << runs[i].run.id;
  }
  EXPECT_EQ(runs[0].run.id.rfind("paper-r2-3x2-s11-", 0), 0u) << runs[0].run.id;
  EXPECT_EQ(runs[0].run.cell_key, runs[1].run.cell_key);
  EXPECT_NE(runs[0].run.config_key, runs[1].run.config_key);
  // The same instance in a campaign with other sizes keeps its id (--resume reuses it); another
  // central deadline changes it (its measurement would differ).
  std::string other = kPlanning;
  other.replace(other.find("[3x2, 4, 10x10]"), 15, "[10x10, 3x2]");
  const std::vector<mitl::PlanningRun> reordered = mitl::expand_planning(parse_ok(other));
  EXPECT_EQ(reordered[5].run.id, runs[0].run.id);
  std::string later = kPlanning;
  later.replace(later.find("7.5"), 3, "9");
  EXPECT_NE(mitl::expand_planning(parse_ok(later))[0].run.id, runs[0].run.id);
  EXPECT_EQ(mitl::planning_run_arguments(c, runs[16], "/tmp/x"),
            (std::vector<std::string>{"planning-run", "--robots", "4", "--region-size", "3x2", "--seed", "12",
                                      "--central-deadline-s", "7.5", "--out", "/tmp/x"}));
  const mitl::GeneratorOptions g = mitl::planning_generator_options(4, {3, 2}, 12);
  EXPECT_EQ(g.style, mitl::GeneratorStyle::Paper);
  EXPECT_EQ(g.obstacles, 0);
}

TEST(PlanningCampaign, ShippedFig6CampaignLoads) {
  auto c = mitl::load_campaign_file(kSource + "/deploy/experiments/fig6.yaml");
  ASSERT_TRUE(c.ok()) << c.error().format();
  ASSERT_TRUE(c->planning.has_value());
  EXPECT_EQ(c->planning->robots, (std::vector<int>{2, 4}));
  EXPECT_EQ(c->planning->region_sizes.size(), 6u);
  EXPECT_EQ(mitl::expand_planning(c.value()).size(), 600u);
}

// A measurement by hand: the file round-trips, the row and the cell summary say what it holds.
mitl::PlanningMeasurement fake_measurement(mitl::CentralOutcome central, bool solved) {
  mitl::PlanningMeasurement m;
  m.robots = 2;
  m.size = {3, 2};
  m.seed = 4;
  m.central_deadline_s = 10;
  m.grid_rows = 3;
  m.grid_cols = 4;
  m.ticks_per_unit = 3;
  for (const char* name : {"R1", "R2"}) {
    mitl::RobotPlanning r;
    r.robot = name;
    r.status = solved ? mitl::DecentralStatus::Solved : mitl::DecentralStatus::NoSolution;
    r.decompose_s = 0.001 + 0.1 * 0.2;  // not exactly representable
    r.synthesis_s = {0.004, 0.006};
    if (solved) {
      r.independent_task = "G[1,2] " + std::string(name) + "@(0,0)";
      r.path = {{0, {0, 0}}, {6, {1, 0}}};
      r.validated = true;
    }
    m.decentralized.push_back(r);
  }
  m.central.status = central;
  m.central.time_s = 0.25;
  m.central.states = 1234;
  m.central.exit_code = central == mitl::CentralOutcome::Found ? 0 : 3;
  m.central.peak_rss_kb = 2048;
  m.central.validated = central == mitl::CentralOutcome::Found;
  return m;
}

TEST(PlanningCampaign, MeasurementRowsAndSummary) {
  const mitl::PlanningMeasurement m = fake_measurement(mitl::CentralOutcome::Found, true);
  const std::string text = mitl::write_planning_measurement(m);
  auto back = mitl::read_planning_measurement(text);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(mitl::write_planning_measurement(back.value()), text);
  EXPECT_EQ(back->decentralized[0].decompose_s, m.decentralized[0].decompose_s);
  EXPECT_EQ(back->decentralized[1].path, m.decentralized[1].path);
  EXPECT_FALSE(mitl::read_planning_measurement("{").ok());
  EXPECT_FALSE(mitl::read_planning_measurement(R"({"format": "mitl-planning-run/1"})").ok());

  const mitl::PlanningRow row = mitl::planning_row(m);
  EXPECT_EQ(row.decentral, "solved");
  EXPECT_TRUE(row.decentral_complete);
  EXPECT_TRUE(row.decentral_validated);
  EXPECT_DOUBLE_EQ(row.decompose_mean_ms, 21);
  ASSERT_TRUE(row.synthesis_mean_ms.has_value());
  EXPECT_DOUBLE_EQ(*row.synthesis_mean_ms, 5);
  EXPECT_EQ(row.syntheses, 4);
  EXPECT_EQ(row.central, "found");
  EXPECT_TRUE(row.central_complete);
  EXPECT_DOUBLE_EQ(*row.central_ms, 250);
  const mitl::PlanningRow none = mitl::planning_row(fake_measurement(mitl::CentralOutcome::TimedOut, false));
  EXPECT_EQ(none.decentral, "no_solution");
  EXPECT_TRUE(none.decentral_complete);  // proved
  EXPECT_FALSE(none.decentral_validated);
  EXPECT_EQ(none.central, "timeout");
  EXPECT_FALSE(none.central_complete);

  // Three instances of one cell: found, timed out, and one run that failed (no measurement);
  // a fourth not finished.
  const Campaign c = parse_ok("mode: planning\nrobots: 2\nregion_sizes: 3x2\ninstances: 4\ncentral_deadline_s: 10\n");
  const std::vector<mitl::PlanningRun> runs = mitl::expand_planning(c);
  std::vector<std::optional<mitl::RunResult>> results(runs.size());
  std::vector<std::optional<mitl::PlanningMeasurement>> measured(runs.size());
  for (std::size_t i = 0; i < 3; ++i) {
    mitl::RunResult r;
    r.id = runs[i].run.id;
    r.config_key = runs[i].run.config_key;
    r.status = i == 2 ? mitl::RunStatus::Timeout : mitl::RunStatus::Held;
    r.wall_s = 1.5;
    results[i] = r;
  }
  measured[0] = fake_measurement(mitl::CentralOutcome::Found, true);
  measured[1] = fake_measurement(mitl::CentralOutcome::TimedOut, true);
  const std::vector<mitl::PlanningCellSummary> cells = mitl::summarize_planning(c, runs, results, measured);
  ASSERT_EQ(cells.size(), 1u);
  const mitl::PlanningCellSummary& s = cells[0];
  EXPECT_EQ(s.runs, 4u);
  EXPECT_EQ(s.finished, 3u);
  EXPECT_EQ(s.failed, 1u);
  EXPECT_EQ(s.decentral_solved, 2u);
  EXPECT_EQ(s.validated, 2u);
  EXPECT_EQ(s.decompose_ms.size(), 4u);
  EXPECT_EQ(s.synthesis_ms.size(), 8u);
  EXPECT_EQ(s.central_run, 2u);
  EXPECT_EQ(s.central_found, 1u);
  EXPECT_EQ(s.central_timeout, 1u);
  EXPECT_EQ(s.central_ms, std::vector<double>{250});
  const mitl::ConfidenceInterval half = mitl::wilson_interval(1, 2);
  EXPECT_DOUBLE_EQ(s.central_ci.lo, half.lo);
  EXPECT_DOUBLE_EQ(s.central_ci.hi, half.hi);
  ASSERT_TRUE(s.paper.central_s.has_value());
  EXPECT_EQ(*s.paper.central_s, 7.4);
  EXPECT_EQ(s.paper.per_solution_s->first, 12.0);

  const std::string csv = mitl::planning_results_csv(c, runs, results, measured);
  std::istringstream lines(csv);
  std::string header, first, second, third, extra;
  std::getline(lines, header);
  std::getline(lines, first);
  std::getline(lines, second);
  std::getline(lines, third);
  EXPECT_FALSE(std::getline(lines, extra));  // the unfinished run has no row
  std::string expected;
  for (const std::string& col : mitl::planning_columns(c)) expected += (expected.empty() ? "" : ",") + col;
  EXPECT_EQ(header, expected);
  EXPECT_NE(header.find("decompose_ms_R2,decompose_mean_ms"), std::string::npos);
  EXPECT_NE(first.find(",done,solved,true,21,21,21,5,4,true,found,true,250,1234,2.0,true,1.500"), std::string::npos)
      << first;
  EXPECT_NE(second.find(",timeout,false,250,1234"), std::string::npos) << second;
  EXPECT_NE(third.find(",timeout,,"), std::string::npos) << third;
  const nlohmann::json j = nlohmann::json::parse(mitl::planning_results_json(c, runs, results, measured));
  EXPECT_EQ(j["mode"], "planning");
  EXPECT_EQ(j["runs_finished"], 3);
  EXPECT_EQ(j["complete"], false);
  EXPECT_EQ(j["runs"][0]["central_ms"], 250.0);
  EXPECT_TRUE(j["runs"][2]["decentral"].is_null());

  const std::string md = mitl::planning_summary_markdown(c, cells, {"planning_time.svg"});
  EXPECT_NE(md.find("| 2 | 3x2 | 4 (1 failed) | 2/2 = 100.0%"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 / 0 / 1 | 1/2 = 50.0%"), std::string::npos) << md;
  EXPECT_NE(md.find("| 12.0–12.8 | 5.2–46.5 | 7.4 |"), std::string::npos) << md;
  EXPECT_NE(md.find("![planning_time.svg](planning_time.svg)"), std::string::npos);
}

TEST(PlanningCampaign, PaperFigures) {
  EXPECT_EQ(*mitl::paper_figures(2, {4, 4}).central_s, 612.3);
  EXPECT_TRUE(mitl::paper_figures(2, {10, 10}).central_unfinished);
  EXPECT_FALSE(mitl::paper_figures(2, {10, 10}).central_s.has_value());
  EXPECT_EQ(mitl::paper_figures(4, {3, 2}).per_solution_s->second, 30.1);
  EXPECT_FALSE(mitl::paper_figures(4, {3, 2}).central_s.has_value());
  EXPECT_FALSE(mitl::paper_figures(3, {3, 2}).per_solution_s.has_value());
}

TEST(PlanningCampaign, PlansEveryRobotAndTheMonitorValidatesThePlans) {
  auto sc = mitl::load_scenario_file(kSource + "/deploy/scenarios/paper_case_study.yaml");
  ASSERT_TRUE(sc.ok()) << sc.error().format();
  const std::vector<mitl::RobotPlanning> planned = mitl::plan_decentralized(sc.value());
  ASSERT_EQ(planned.size(), 4u);
  for (const mitl::RobotPlanning& r : planned) {
    EXPECT_EQ(r.status, mitl::DecentralStatus::Solved) << r.robot;
    EXPECT_TRUE(r.validated) << r.robot;
    EXPECT_FALSE(r.synthesis_s.empty());
    EXPECT_GT(r.decompose_s, 0);
    ASSERT_FALSE(r.path.empty());
    EXPECT_EQ(r.path.front().first, 0);
    EXPECT_EQ(r.path.front().second, sc->robot(r.robot)->start);
  }
  EXPECT_EQ(planned[0].independent_task, "G[7,10] R1@(1,3) & G[50,55] R1@(1,5)");  // Table I
  EXPECT_EQ(mitl::plan_decentralized(sc.value(), false)[0].path, planned[0].path);

  // The joint plan of the baseline on a small instance satisfies every mission; parking every
  // robot on its start does not.
  const mitl::GeneratedScenario g = mitl::generate_scenario(mitl::planning_generator_options(2, {3, 2}, 1)).value();
  const mitl::Scenario small = mitl::load_scenario(g.yaml).value();
  auto setup = mitl::central_setup(small);
  ASSERT_TRUE(setup.ok());
  const mitl::CentralResult res = mitl::synthesize_central(setup->problem, mitl::CentralOptions{});
  ASSERT_EQ(res.status, mitl::CentralStatus::Found);
  std::map<std::string, std::vector<mitl::Cell>> paths, parked;
  for (std::size_t i = 0; i < res.paths.size(); ++i) {
    const mitl::CentralRobot& r = setup->problem.robots[i];
    for (mitl::StateId s : res.paths[i]) paths[r.name].push_back(r.wts->label(s));
    parked[r.name] = {small.robot(r.name)->start};
  }
  EXPECT_TRUE(mitl::joint_plan_satisfies(small, paths));
  EXPECT_FALSE(mitl::joint_plan_satisfies(small, parked));
  paths.erase("R2");
  EXPECT_FALSE(mitl::joint_plan_satisfies(small, paths));  // a robot of a mission without a plan
}

}  // namespace
