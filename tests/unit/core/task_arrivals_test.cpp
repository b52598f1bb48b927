// Online tasks drawn for any scenario (core/include/mitl/exchange/task_arrivals.hpp) and the
// campaign axis `arrivals` that sweeps their rate (docs/experiment.md): the draw, its checks,
// the axis's ids, command lines and columns, and the task metrics of a run (run_metrics.hpp).
#include "mitl/exchange/task_arrivals.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "mitl/agents/make_agent.hpp"
#include "mitl/exchange/scenario_sweep.hpp"
#include "mitl/experiment/campaign.hpp"
#include "mitl/experiment/experiment_summary.hpp"
#include "mitl/experiment/results_table.hpp"
#include "mitl/experiment/run_matrix.hpp"
#include "mitl/experiment/run_metrics.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/trace/trace.hpp"
#include "mitl/trace/trace_reader.hpp"
#include "mitl/world/lockstep.hpp"
#include "support/campaign_text.hpp"

namespace {

const std::string kSource = MITL_SOURCE_DIR;

mitl::Scenario load(const std::string& name) {
  auto sc = mitl::load_scenario_file(kSource + "/deploy/scenarios/" + name);
  EXPECT_TRUE(sc.ok()) << name;
  return std::move(sc).value();
}

/// The case study's file with the tasks drawn for it at `rate` from `seed`, loaded.
mitl::Scenario with_arrivals(double rate, std::uint64_t seed, std::string* text_out = nullptr) {
  const mitl::Scenario base = load("paper_case_study.yaml");
  const auto extra = mitl::arrival_tasks_yaml(base, rate, seed);
  EXPECT_TRUE(extra.ok()) << extra.error();
  std::ifstream in(kSource + "/deploy/scenarios/paper_case_study.yaml");
  std::string text{std::istreambuf_iterator<char>(in), {}};
  text += extra.value();
  if (text_out) *text_out = text;
  auto sc = mitl::load_scenario(text, "drawn.yaml");
  EXPECT_TRUE(sc.ok()) << (sc.ok() ? "" : sc.error().format());
  return std::move(sc).value();
}

TEST(TaskArrivals, RatesArePoissonWithAPlainDecimal) {
  EXPECT_DOUBLE_EQ(mitl::parse_arrivals("poisson:0.05").value(), 0.05);
  EXPECT_DOUBLE_EQ(mitl::parse_arrivals("poisson:100").value(), 100);
  for (const char* bad : {"", "poisson:", "poisson:0", "poisson:-1", "poisson:1e-3", "poisson:.5", "poisson:5.",
                          "poisson:101", "poisson:nan", "poisson:inf", "uniform:0.1", "poisson:0.1x", "Poisson:0.1"})
    EXPECT_FALSE(mitl::parse_arrivals(bad).ok()) << bad;
}

// Same seed, same tasks; another seed, others. Every task analyzes as its robot's, arrives
// within the missions' span, has an own term in its robot's region and (every second one) a
// collab term opening after the delivery-latency bound; the horizon covers every window.
TEST(TaskArrivals, DrawnTasksAreValidAndSeeded) {
  std::string a, b, c;
  const mitl::Scenario sc = with_arrivals(0.2, 7, &a);
  (void)with_arrivals(0.2, 7, &b);
  (void)with_arrivals(0.2, 8, &c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  ASSERT_GT(sc.tasks.size(), 3u);
  ASSERT_TRUE(sc.horizon.has_value());
  EXPECT_FALSE(mitl::first_invalid_formula(sc).has_value());
  const auto sweep = mitl::scenario_sweep(sc, false);
  ASSERT_TRUE(sweep.has_value());
  const mitl::Tick latency = 2 * sweep->t_worst;
  bool collab = false;
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    const auto m = mitl::analyze_task(sc, i);
    ASSERT_TRUE(m.ok()) << sc.tasks[i].mission;
    EXPECT_LE(sc.tasks[i].at, 70 * sc.ticks_per_unit);  // the case study's last window ends at 70
    const mitl::RobotSpec* owner = sc.robot(sc.tasks[i].robot);
    ASSERT_NE(owner, nullptr);
    EXPECT_EQ(owner->kind, mitl::RobotKind::Heavy);
    for (const mitl::MissionTerm& t : m.value().terms) {
      EXPECT_LE(t.hi, *sc.horizon);
      const mitl::RobotSpec* who = sc.robot(t.atoms.front().robot);
      EXPECT_TRUE(sc.region(who->region)->contains(t.atoms.front().cell)) << sc.tasks[i].mission;
      if (t.cls == mitl::TermClass::Collab) {
        collab = true;
        EXPECT_GT(t.lo, sc.tasks[i].at + latency) << sc.tasks[i].mission;
      }
    }
  }
  EXPECT_TRUE(collab);
}

TEST(TaskArrivals, RefusesWhatCannotTakeThem) {
  const auto online = mitl::arrival_tasks_yaml(load("case_study_online.yaml"), 0.1, 1);
  ASSERT_FALSE(online.ok());
  EXPECT_NE(online.error().find("tasks or a horizon"), std::string::npos) << online.error();
  mitl::Scenario no_agile = load("paper_case_study.yaml");
  std::erase_if(no_agile.robots, [](const mitl::RobotSpec& r) { return r.kind == mitl::RobotKind::Agile; });
  const auto alone = mitl::arrival_tasks_yaml(no_agile, 0.1, 1);
  ASSERT_FALSE(alone.ok());
  EXPECT_NE(alone.error().find("no agile robot"), std::string::npos) << alone.error();
  EXPECT_FALSE(mitl::arrival_tasks_yaml(load("paper_case_study.yaml"), 0, 1).ok());
  EXPECT_FALSE(mitl::arrival_tasks_yaml(load("paper_case_study.yaml"), 101, 1).ok());
}

// ---- the campaign axis -----------------------------------------------------------------------

TEST(ArrivalsAxis, SweptWithIdsCommandLinesAndColumns) {
  mitl::Campaign c = mitl::testing::parse_ok("scenarios: s.yaml\nmode: sim\narrivals: [0, 0.05, 0.1]\nseeds: 2\n");
  c.scenarios[0].exchange = "paper";
  EXPECT_EQ(c.arrivals, (std::vector<std::string>{"0", "0.05", "0.1"}));
  const std::vector<mitl::RunConfig> runs = mitl::expand(c);
  ASSERT_EQ(runs.size(), 6u);
  EXPECT_EQ(runs[0].arrivals, "0");
  EXPECT_EQ(runs[2].arrivals, "0.05");  // seeds innermost
  EXPECT_NE(runs[2].cell_key, runs[0].cell_key);
  EXPECT_NE(runs[2].id.find("-arrivals0.05-"), std::string::npos) << runs[2].id;
  EXPECT_EQ(runs[0].id.find("arrivals"), std::string::npos) << runs[0].id;
  const auto args = mitl::run_arguments(c, runs[2], "OUT");
  const auto at = std::find(args.begin(), args.end(), "--arrivals");
  ASSERT_NE(at, args.end());
  EXPECT_EQ(*(at + 1), "poisson:0.05");
  const auto none = mitl::run_arguments(c, runs[0], "OUT");
  EXPECT_EQ(std::find(none.begin(), none.end(), "--arrivals"), none.end());
  const auto cols = mitl::result_columns(c);
  for (const char* col : {"arrivals", "tasks", "tasks_taken", "tasks_held", "task_requests", "task_delivered",
                          "task_latency_median", "task_latency_p90"})
    EXPECT_NE(std::find(cols.begin(), cols.end(), col), cols.end()) << col;
  const auto axes = mitl::swept_axes(c);
  ASSERT_FALSE(axes.empty());
  EXPECT_EQ(axes.front().name, "arrivals");
  EXPECT_TRUE(axes.front().numeric);

  // Without the key: no column, and the ids of before.
  mitl::Campaign plain = mitl::testing::parse_ok("scenarios: s.yaml\nmode: sim\nseeds: 1\n");
  plain.scenarios[0].exchange = "paper";
  const auto p = mitl::expand(plain);
  EXPECT_EQ(p[0].config_key.find("arrivals"), std::string::npos) << p[0].config_key;
  const auto plain_cols = mitl::result_columns(plain);
  EXPECT_EQ(std::find(plain_cols.begin(), plain_cols.end(), "arrivals"), plain_cols.end());
  EXPECT_EQ(std::find(plain_cols.begin(), plain_cols.end(), "tasks"), plain_cols.end());
}

TEST(ArrivalsAxis, BadValuesNameLineAndKey) {
  for (const char* text : {"scenarios: s.yaml\nmode: sim\narrivals: [0.1, 0.1]\nseeds: 1\n",
                           "scenarios: s.yaml\nmode: sim\narrivals: -1\nseeds: 1\n",
                           "scenarios: s.yaml\nmode: sim\narrivals: 101\nseeds: 1\n",
                           "scenarios: s.yaml\nmode: sim\narrivals: fast\nseeds: 1\n"}) {
    const auto c = mitl::parse_campaign(text, "c.yaml");
    ASSERT_FALSE(c.ok()) << text;
    EXPECT_EQ(c.error().line, 3) << text << c.error().format();
    EXPECT_NE(c.error().key.find("arrivals"), std::string::npos) << c.error().format();
  }
}

// A scenario that has tasks of its own cannot take drawn ones: refused at load, at the key.
TEST(ArrivalsAxis, LoadRefusesAScenarioWithTasksOfItsOwn) {
  const std::string dir = ::testing::TempDir();
  const std::string path = dir + "/arrivals_campaign.yaml";
  std::ofstream(path) << "scenarios: " << kSource << "/deploy/scenarios/case_study_online.yaml\nmode: sim\n"
                      << "arrivals: [0.05]\nseeds: 1\n";
  const auto c = mitl::load_campaign_file(path);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().key, "arrivals") << c.error().format();
  EXPECT_NE(c.error().message.find("cannot take arrivals"), std::string::npos) << c.error().format();
}

// A run with drawn tasks, measured on its trace as `mitl experiment` measures it: the task
// counts and latencies agree with the trace's own "tasks" section.
TEST(ArrivalsAxis, RunMetricsCountTasksAndLatencies) {
  const mitl::Scenario sc = with_arrivals(0.2, 3);
  mitl::World world(sc, {});
  mitl::InMemoryBus bus = mitl::in_memory_bus_for(sc);
  (void)mitl::run_world(world, bus, {});
  const std::string text = mitl::write_trace(sc, world.recording(), mitl::RunInfo{"{}"});
  auto t = mitl::read_trace(text);
  ASSERT_TRUE(t.ok());
  const mitl::RunMetrics m = mitl::measure_run(t.value(), {});
  const auto j = nlohmann::json::parse(text);
  ASSERT_EQ(m.tasks, static_cast<int>(j["tasks"].size()));
  int taken = 0, held = 0, requests = 0, delivered = 0;
  for (const auto& x : j["tasks"]) {
    taken += x["accepted"].get<bool>();
    held += x.value("holds", false);
    for (const auto& q : x["requests"]) {
      ++requests;
      delivered += !q["delivered"].is_null();
    }
  }
  EXPECT_EQ(m.tasks_taken, taken);
  EXPECT_EQ(m.tasks_held, held);
  EXPECT_EQ(m.task_requests, requests);
  EXPECT_EQ(m.task_delivered, delivered);
  EXPECT_EQ(m.task_latencies.size(), static_cast<std::size_t>(delivered));
  EXPECT_GT(requests, 0);
  for (double v : m.task_latencies) EXPECT_GE(v, 0);
}

}  // namespace
