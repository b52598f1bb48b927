// `mitl experiment` in sim mode, as users run it: the files it writes, interruption and
// --resume giving the same results as one uninterrupted run, and bad campaigns ending with
// exit 2 naming file, line and key.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/process_watch.hpp"
#include "support/shell.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
const std::string kCli = MITL_CLI;
const std::string kRoot = MITL_SOURCE_DIR;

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

// The CSV with its wall_s column removed (the one value that differs from run to run).
std::string csv_without_wall(const std::string& csv) {
  const std::vector<std::string> rows = lines_of(csv);
  if (rows.empty()) return {};
  const std::vector<std::string> header = split(rows[0]);
  const auto wall = static_cast<std::size_t>(std::find(header.begin(), header.end(), "wall_s") - header.begin());
  std::string out;
  for (const std::string& r : rows) {
    std::vector<std::string> f = split(r);
    if (wall < f.size()) f.erase(f.begin() + static_cast<std::ptrdiff_t>(wall));
    for (std::size_t i = 0; i < f.size(); ++i) out += (i ? "," : "") + f[i];
    out += "\n";
  }
  return out;
}

nlohmann::json json_without_wall(const fs::path& p) {
  nlohmann::json j = nlohmann::json::parse(slurp(p));
  for (auto& r : j["runs"]) r.erase("wall_s");
  return j;
}

std::size_t finished_runs(const fs::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "runs", ec))
    if (fs::exists(e.path() / "result.json")) ++n;
  return n;
}

// Processes that carry this experiment's MITL_EXPERIMENT_DIR in their environment (every run
// and everything a run started inherits it).
std::vector<int> processes_of(const fs::path& dir) {
  const std::string needle = "MITL_EXPERIMENT_DIR=" + fs::absolute(dir).lexically_normal().string();
  std::vector<int> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string env = mitl::testing::slurp(e.path() / "environ");
    std::stringstream s(env);
    for (std::string var; std::getline(s, var, '\0');)
      if (var == needle) out.push_back(std::stoi(name));
  }
  return out;
}

class Experiment : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/mitl-experiment-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string campaign(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  mitl::testing::CommandResult mitl(const std::string& args) const { return mitl::testing::run_shell(kCli + " " + args); }
  fs::path dir_;
};

const std::string kScenarios = kRoot + "/deploy/scenarios/";

TEST_F(Experiment, SmallSimCampaignWritesEveryFile) {
  const std::string c = campaign("small.yaml", "name: small\nscenarios: " + kScenarios +
                                                   "two_robots_small.yaml\nmode: sim\nexchange: [paper, eager]\n"
                                                   "faults:\n  loss: [0, 0.3]\nseeds: 3\n");
  const fs::path out = dir_ / "out";
  const auto r = mitl("experiment " + c + " --out " + out.string() + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* f : {"results.csv", "results.json", "summary.md", "success.svg", "exchange_time.svg",
                        "detection_latency.svg"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  // 2 exchange policies x 2 loss values x 3 seeds, one row each, in matrix order.
  const std::vector<std::string> rows = lines_of(slurp(out / "results.csv"));
  ASSERT_EQ(rows.size(), 1u + 12u);
  const std::vector<std::string> header = split(rows[0]);
  for (const char* col : {"run", "scenario", "mode", "exchange", "loss", "seed", "status", "exit_code", "all_held",
                          "verdict_R1", "verdict_R2", "collected", "delivered", "accepted", "rejected",
                          "exchange_time", "drops", "detection_latency", "rounds", "wall_s", "trace"})
    EXPECT_NE(std::find(header.begin(), header.end(), col), header.end()) << col;
  const auto col = [&](const char* name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const std::vector<std::string> expected_order = {"paper/0/1", "paper/0/2", "paper/0/3", "paper/0.3/1",
                                                   "paper/0.3/2", "paper/0.3/3", "eager/0/1", "eager/0/2",
                                                   "eager/0/3", "eager/0.3/1", "eager/0.3/2", "eager/0.3/3"};
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = split(rows[i]);
    ASSERT_EQ(f.size(), header.size()) << rows[i];
    EXPECT_EQ(f[col("exchange")] + "/" + f[col("loss")] + "/" + f[col("seed")], expected_order[i - 1]);
    // Without loss every mission holds; with it some may not (exit 1, status violated).
    if (f[col("loss")] == "0") {
      EXPECT_EQ(f[col("status")], "held") << rows[i];
    }
    EXPECT_EQ(f[col("exit_code")], f[col("status")] == "held" ? "0" : "1") << rows[i];
    EXPECT_EQ(f[col("all_held")], f[col("status")] == "held" ? "true" : "false") << rows[i];
    // The metrics are those of the run's own trace.
    ASSERT_TRUE(fs::exists(out / f[col("trace")])) << rows[i];
    const nlohmann::json trace = nlohmann::json::parse(slurp(out / f[col("trace")]));
    EXPECT_EQ(f[col("rounds")], std::to_string(trace["run"]["rounds"].get<long long>()));
    EXPECT_EQ(f[col("verdict_R1")], trace["verdict"]["R1"]["satisfied"].get<bool>() ? "true" : "false");
  }
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "results.json"));
  EXPECT_EQ(j["runs"].size(), 12u);
  EXPECT_EQ(j["complete"], true);
  EXPECT_EQ(j["columns"].size(), header.size());
  const std::string md = slurp(out / "summary.md");
  EXPECT_NE(md.find("| loss | exchange | runs |"), std::string::npos) << md;
  EXPECT_EQ(slurp(out / "success.svg").rfind("<?xml", 0), 0u);
  // Every run's result.json is there, and nothing is left running.
  EXPECT_EQ(finished_runs(out), 12u);
  EXPECT_TRUE(processes_of(out).empty());
}

TEST_F(Experiment, InterruptedAndResumedEqualsUninterrupted) {
  const std::string c = campaign("sweep.yaml", "scenarios: " + kScenarios +
                                                   "paper_case_study.yaml\nmode: sim\nfaults:\n  loss: [0.1, 0.4]\n"
                                                   "seeds: 20\n");
  const fs::path whole = dir_ / "whole", cut = dir_ / "cut";
  const auto r = mitl("experiment " + c + " --out " + whole.string() + " --jobs 2");
  ASSERT_EQ(r.code, 0) << r.output;

  // Interrupt a one-job run once a few runs have finished.
  mitl::testing::Child child({kCli, "experiment", c, "--out", cut.string(), "--jobs", "1"}, dir_ / "cut.log");
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  while (finished_runs(cut) < 6 && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(2ms);
  ASSERT_GE(finished_runs(cut), 6u);
  child.signal(SIGINT);
  const auto code = child.wait(30s);
  ASSERT_TRUE(code.has_value()) << "mitl experiment did not stop on SIGINT";
  EXPECT_EQ(*code, 130) << slurp(dir_ / "cut.log");
  const std::size_t done = finished_runs(cut);
  ASSERT_LT(done, 40u) << "the campaign finished before the interrupt; make it longer";
  // What finished is on disk, and the results files hold exactly those rows.
  const nlohmann::json partial = nlohmann::json::parse(slurp(cut / "results.json"));
  EXPECT_EQ(partial["complete"], false);
  EXPECT_EQ(partial["runs_finished"].get<std::size_t>(), done);
  EXPECT_EQ(lines_of(slurp(cut / "results.csv")).size(), 1 + done);
  EXPECT_NE(slurp(cut / "summary.md").find("incomplete"), std::string::npos);
  for (int i = 0; i < 100 && !processes_of(cut).empty(); ++i) std::this_thread::sleep_for(20ms);
  EXPECT_TRUE(processes_of(cut).empty()) << "a run outlived the interrupted experiment";

  const auto resumed = mitl("experiment " + c + " --out " + cut.string() + " --resume --jobs 2");
  ASSERT_EQ(resumed.code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("(" + std::to_string(done) + " from an earlier invocation)"), std::string::npos)
      << resumed.output;
  EXPECT_EQ(csv_without_wall(slurp(cut / "results.csv")), csv_without_wall(slurp(whole / "results.csv")));
  EXPECT_EQ(json_without_wall(cut / "results.json"), json_without_wall(whole / "results.json"));
  EXPECT_EQ(slurp(cut / "summary.md"), slurp(whole / "summary.md"));
  for (const char* svg : {"success.svg", "exchange_time.svg", "detection_latency.svg"})
    EXPECT_EQ(slurp(cut / svg), slurp(whole / svg)) << svg;

  // --resume on a complete directory runs nothing and changes nothing.
  const std::string before = slurp(cut / "results.csv");
  const auto again = mitl("experiment " + c + " --out " + cut.string() + " --resume");
  ASSERT_EQ(again.code, 0) << again.output;
  EXPECT_NE(again.output.find("(40 from an earlier invocation)"), std::string::npos) << again.output;
  EXPECT_EQ(slurp(cut / "results.csv"), before);
}

TEST_F(Experiment, BadCampaignsAreExitTwoNamingLineAndKey) {
  struct Case {
    std::string text;
    std::string where;  // "file:line"
    std::string key;
  };
  const std::string s = "scenarios: " + kScenarios + "two_robots_small.yaml\n";
  const std::vector<Case> cases = {
      {s + "mode: sim\nseeds: 2\nfault: {loss: 0.1}\n", ":4:", "key 'fault'"},
      {s + "mode: sim\nfaults:\n  kill: [R1@3]\nseeds: 2\n", ":4:", "key 'faults.kill'"},
      {s + "mode: sim\nfaults:\n  loss: [0, 2]\nseeds: 2\n", ":4:", "key 'faults.loss[1]'"},
      {s + "mode: launch\nfaults:\n  kill: [R7@3]\nseeds: 2\n", ":4:", "key 'faults.kill'"},
      {s + "mode: sim\nseeds: []\n", ":3:", "key 'seeds'"},
      {"scenarios: [nope.yaml]\nmode: sim\nseeds: 1\n", ":1:", "key 'scenarios'"},
  };
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string name = "bad" + std::to_string(i) + ".yaml";
    const std::string c = campaign(name, cases[i].text);
    const auto r = mitl("experiment " + c + " --out " + (dir_ / ("o" + std::to_string(i))).string());
    EXPECT_EQ(r.code, 2) << cases[i].text << r.output;
    EXPECT_NE(r.output.find(name + cases[i].where), std::string::npos) << cases[i].text << r.output;
    EXPECT_NE(r.output.find(cases[i].key), std::string::npos) << cases[i].text << r.output;
    EXPECT_FALSE(fs::exists(dir_ / ("o" + std::to_string(i)) / "runs")) << "nothing runs for a bad campaign";
  }
  const auto missing = mitl("experiment " + (dir_ / "absent.yaml").string() + " --out " + (dir_ / "x").string());
  EXPECT_EQ(missing.code, 2) << missing.output;
  EXPECT_NE(missing.output.find("cannot open campaign file"), std::string::npos) << missing.output;
}

}  // namespace
