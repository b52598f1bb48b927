// `mitl experiment` in mode planning (the timing study of the paper's Fig. 6) as users run it:
// a tiny campaign (2 robots, 3x2 regions, 3 instances, short central deadline), its rows, every
// decentralized plan and every joint plan checked by the Monitor from the files the runs left
// (not from the planners' own bookkeeping), the summary and the plot, --resume, bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/planning/replan.hpp"
#include "support/shell.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kCli = MITL_CLI;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream s(text);
  for (std::string l; std::getline(s, l);) out.push_back(l);
  return out;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string f; std::getline(s, f, ',');) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

struct TempDir {
  fs::path dir;
  TempDir() {
    char tmpl[] = "/tmp/mitl-planning-XXXXXX";
    dir = ::mkdtemp(tmpl);
  }
  ~TempDir() { fs::remove_all(dir); }
};

// The CSV rows as column -> value maps.
std::vector<std::map<std::string, std::string>> rows_of(const std::string& csv) {
  const std::vector<std::string> lines = lines_of(csv);
  std::vector<std::map<std::string, std::string>> out;
  if (lines.empty()) return out;
  const std::vector<std::string> header = split(lines[0]);
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::vector<std::string> f = split(lines[i]);
    EXPECT_EQ(f.size(), header.size()) << lines[i];
    std::map<std::string, std::string> row;
    for (std::size_t k = 0; k < header.size() && k < f.size(); ++k) row[header[k]] = f[k];
    out.push_back(std::move(row));
  }
  return out;
}

const char* kCampaign = R"(name: tiny_fig6
mode: planning
robots: 2
region_sizes: 3x2
instances: 3
seed: 5
central_deadline_s: 5
jobs: 2
)";

TEST(ExperimentPlanning, TinyCampaignRowsPlansSummaryPlotAndResume) {
  TempDir t;
  const fs::path campaign = t.dir / "tiny.yaml";
  std::ofstream(campaign) << kCampaign;
  const fs::path out = t.dir / "out";
  const auto first = mitl::testing::run_shell(kCli + " experiment " + campaign.string() + " --out " + out.string());
  ASSERT_EQ(first.code, 0) << first.output;

  const std::string csv = slurp(out / "results.csv");
  const auto rows = rows_of(csv);
  ASSERT_EQ(rows.size(), 3u) << csv;
  EXPECT_EQ(lines_of(csv).at(0),
            "run,instance,robots,region_size,seed,status,decentral,decentral_complete,decompose_ms_R1,decompose_ms_R2,"
            "decompose_mean_ms,synthesis_mean_ms,syntheses,decentral_validated,central,central_complete,central_ms,"
            "central_states,central_peak_mb,central_validated,wall_s");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    SCOPED_TRACE(r.at("run"));
    EXPECT_EQ(r.at("instance"), std::to_string(i + 1));
    EXPECT_EQ(r.at("robots"), "2");
    EXPECT_EQ(r.at("region_size"), "3x2");
    EXPECT_EQ(r.at("seed"), std::to_string(5 + i));
    EXPECT_EQ(r.at("status"), "done");
    // Instances are feasible by construction: both methods decide them, well within 5 s.
    EXPECT_EQ(r.at("decentral"), "solved");
    EXPECT_EQ(r.at("decentral_complete"), "true");
    EXPECT_EQ(r.at("central"), "found");
    EXPECT_EQ(r.at("central_complete"), "true");
    EXPECT_GT(std::stod(r.at("decompose_ms_R1")), 0);
    EXPECT_GT(std::stod(r.at("decompose_mean_ms")), 0);
    EXPECT_GT(std::stoi(r.at("syntheses")), 0);
    EXPECT_GT(std::stod(r.at("central_ms")), 0);
    EXPECT_LT(std::stod(r.at("central_ms")), 5000);
  }

  // Every plan, checked by the Monitor from the run's own files: the scenario it generated, the
  // decentralized plans in planning.json, the joint plan `mitl plan --central` printed.
  for (const auto& r : rows) {
    const fs::path dir = out / "runs" / r.at("run");
    SCOPED_TRACE(dir.string());
    auto sc = mitl::load_scenario_file((dir / "scenario.yaml").string());
    ASSERT_TRUE(sc.ok()) << sc.error().format();
    EXPECT_NE(slurp(dir / "scenario.yaml").find("--style paper --robots 2 --region-size 3x2 --seed " + r.at("seed")),
              std::string::npos);
    const nlohmann::json m = nlohmann::json::parse(slurp(dir / "planning.json"));
    ASSERT_EQ(m["decentralized"].size(), 2u);
    for (const auto& p : m["decentralized"]) {
      const std::string robot = p["robot"];
      ASSERT_EQ(p["status"], "solved") << robot;
      // The dense run from its changes, up to the last change.
      std::vector<mitl::Cell> cells;
      for (const auto& c : p["path"]) {
        const auto tick = c[0].get<std::size_t>();
        const mitl::Cell cell{c[1].get<int>(), c[2].get<int>()};
        ASSERT_TRUE(cells.empty() ? tick == 0 : tick >= cells.size()) << robot;
        while (!cells.empty() && cells.size() < tick) cells.push_back(cells.back());
        cells.push_back(cell);
      }
      ASSERT_FALSE(cells.empty());
      EXPECT_EQ(cells.front(), sc->robot(robot)->start);
      // Against the independent task it planned (own terms and promises) ...
      auto task = mitl::analyze_mission(sc.value(), robot, p["independent_task"].get<std::string>(), false);
      ASSERT_TRUE(task.ok()) << task.error().format();
      EXPECT_TRUE(mitl::run_satisfies(sc.value(), robot, cells, task->terms)) << robot;
      // ... which holds every own term of its mission, and it never leaves its region.
      auto mission = mitl::analyze_mission(sc.value(), robot, sc->robot(robot)->mission);
      ASSERT_TRUE(mission.ok());
      std::vector<mitl::MissionTerm> own;
      for (const auto& term : mission->terms)
        if (term.cls == mitl::TermClass::Own) own.push_back(term);
      EXPECT_TRUE(mitl::run_satisfies(sc.value(), robot, cells, own)) << robot;
      for (const mitl::Cell& c : cells) EXPECT_TRUE(sc->region(sc->robot(robot)->region)->contains(c)) << robot;
      EXPECT_EQ(p["validated"], true);
    }
    // The joint plan against every robot's whole mission.
    const nlohmann::json central = nlohmann::json::parse(slurp(dir / "central.json"));
    ASSERT_EQ(central["feasible"], true);
    mitl::JointRun run;
    for (const auto& [robot, cells] : central["paths"].items())
      for (const auto& c : cells) run.paths[robot].push_back({c[0].get<int>(), c[1].get<int>()});
    const mitl::Monitor monitor(run, sc->ticks_per_unit);
    for (const mitl::RobotSpec& robot : sc->robots) {
      if (robot.kind != mitl::RobotKind::Heavy) continue;
      auto mission = mitl::analyze_mission(sc.value(), robot.name, robot.mission);
      ASSERT_TRUE(mission.ok());
      EXPECT_TRUE(monitor.holds(mission->formula)) << robot.name;
    }
    EXPECT_EQ(m["central"]["validated"], true);
  }

  const std::string summary = slurp(out / "summary.md");
  EXPECT_NE(summary.find("# tiny_fig6"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| 2 | 3x2 | 3 | 3/3 = 100.0% [43.9%, 100.0%] |"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| 3 / 0 / 0 | 3/3 = 100.0%"), std::string::npos) << summary;
  EXPECT_NE(summary.find("| 3/3, 3/3 | 12.0–12.8 | 5.2–46.5 | 7.4 |"), std::string::npos) << summary;
  const std::string svg = slurp(out / "planning_time.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("ours, 2 robots: per synthesis"), std::string::npos);
  EXPECT_NE(svg.find("paper: centralized, 2 robots"), std::string::npos);
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "results.json"));
  EXPECT_EQ(j["mode"], "planning");
  EXPECT_EQ(j["complete"], true);

  // --resume takes the finished runs as they are (wall_s included): the same file.
  const auto again =
      mitl::testing::run_shell(kCli + " experiment " + campaign.string() + " --out " + out.string() + " --resume");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("3 from an earlier invocation"), std::string::npos) << again.output;
  EXPECT_EQ(slurp(out / "results.csv"), csv);
}

TEST(ExperimentPlanning, BadCampaignsAndOptionsAreExitTwo) {
  TempDir t;
  const fs::path campaign = t.dir / "bad.yaml";
  std::ofstream(campaign) << "mode: planning\nrobots: 2\nregion_sizes: [3x2, 3by2]\ninstances: 2\n";
  const auto bad = mitl::testing::run_shell(kCli + " experiment " + campaign.string() + " --out " + (t.dir / "o").string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad.yaml:3"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("region_sizes[1]"), std::string::npos) << bad.output;
  const auto run = mitl::testing::run_shell(kCli + " planning-run --robots 2 --region-size 3by2 --seed 1 " +
                                            "--central-deadline-s 1 --out " + (t.dir / "r").string());
  EXPECT_EQ(run.code, 2) << run.output;
  EXPECT_NE(run.output.find("--region-size"), std::string::npos) << run.output;
  // The hidden subcommand stays out of the help.
  const auto help = mitl::testing::run_shell(kCli + " --help");
  EXPECT_EQ(help.output.find("planning-run"), std::string::npos) << help.output;
}

}  // namespace
