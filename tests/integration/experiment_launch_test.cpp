// `mitl experiment` in launch mode: kill and stall faults over Fast DDS, two runs at a time on
// domains of their own; afterwards no process of the experiment may be left and no Fast DDS
// port segment of its domains in /dev/shm, also after an interrupt.
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/process_watch.hpp"
#include "support/shell.hpp"
#include "support/shm_segments.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
const std::string kCli = MITL_CLI;
const std::string kPaper = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml";
// Above the domains launch_test hashes into (100..219), so that a leftover of one is not counted
// against the other.
constexpr int kDomainBase = 221;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}

// Processes that carry this experiment's MITL_EXPERIMENT_DIR in their environment: every run
// and everything it started (mitl launch, mitl-world, mitl-heavy, mitl-agile) inherits it.
std::vector<int> processes_of(const fs::path& dir) {
  const std::string needle = "MITL_EXPERIMENT_DIR=" + fs::absolute(dir).lexically_normal().string();
  std::vector<int> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::stringstream s(mitl::testing::slurp(e.path() / "environ"));
    for (std::string var; std::getline(s, var, '\0');)
      if (var == needle) out.push_back(std::stoi(name));
  }
  return out;
}

// How many of processes_of(dir) run mitl-world, mitl-heavy or mitl-agile.
std::size_t world_and_robots_of(const fs::path& dir) {
  std::size_t n = 0;
  for (int pid : processes_of(dir)) {
    std::string comm = mitl::testing::slurp(fs::path("/proc") / std::to_string(pid) / "comm");
    if (!comm.empty() && comm.back() == '\n') comm.pop_back();
    if (comm == "mitl-world" || comm == "mitl-heavy" || comm == "mitl-agile") ++n;
  }
  return n;
}

// Waits a little for killed processes to be gone (init reaps orphans asynchronously).
std::vector<int> lingering(const fs::path& dir) {
  std::vector<int> left = processes_of(dir);
  for (int i = 0; i < 150 && !left.empty(); ++i) {
    std::this_thread::sleep_for(20ms);
    left = processes_of(dir);
  }
  return left;
}

std::size_t finished_runs(const fs::path& dir) {
  std::size_t n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir / "runs", ec))
    if (fs::exists(e.path() / "result.json")) ++n;
  return n;
}

class ExperimentLaunch : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/mitl-experiment-launch-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    shm_before_ = mitl::testing::shm_segments();
  }
  void TearDown() override {
    std::set<std::string> leftover;
    for (int d = kDomainBase; d <= 232; ++d) leftover.merge(mitl::testing::new_port_segments(shm_before_, d));
    EXPECT_TRUE(leftover.empty()) << leftover.size() << " shared-memory port segments left in /dev/shm, e.g. "
                                  << (leftover.empty() ? "" : *leftover.begin());
    // A failure keeps the runs' logs and traces for a look.
    if (HasFailure()) std::cerr << "experiment_launch_test: kept " << dir_ << "\n";
    else fs::remove_all(dir_);
  }
  std::string campaign(const std::string& text) const {
    const fs::path p = dir_ / "campaign.yaml";
    std::ofstream(p) << text;
    return p.string();
  }
  fs::path dir_;
  std::set<std::string> shm_before_;
};

TEST_F(ExperimentLaunch, KillAndStallTwoAtATimeLeaveNothingBehind) {
  const std::string c = campaign("scenarios: " + kPaper +
                                 "\nmode: launch\ntransport: fastdds\nfaults:\n  kill: [none, R3@20]\n"
                                 "  stall: [none, R1@10:3]\nseeds: 1\njobs: 2\ntimeout_s: 120\n");
  const fs::path out = dir_ / "out";
  const auto r = mitl::testing::run_shell(kCli + " experiment " + c + " --out " + out.string() + " --domain-base " +
                                          std::to_string(kDomainBase));
  ASSERT_EQ(r.code, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "results.json"));
  ASSERT_EQ(j["runs"].size(), 4u) << j.dump(2);
  std::set<int> domains;
  for (const auto& row : j["runs"]) {
    const std::string kill = row["kill"], stall = row["stall"];
    SCOPED_TRACE(kill + " / " + stall);
    EXPECT_EQ(row["mode"], "launch");
    EXPECT_EQ(row["transport"], "fastdds");
    std::set<std::string> dropped;
    for (const auto& d : row["dropped"]) dropped.insert(d.get<std::string>());
    std::set<std::string> faulty;
    if (kill != "none") faulty.insert("R3");
    if (stall != "none") faulty.insert("R1");
    // Exactly the faulty robots are dropped, each detected at or after its fault's tick.
    EXPECT_EQ(dropped, faulty);
    EXPECT_EQ(row["process_faults"], faulty.size());
    EXPECT_EQ(row["faults_detected"], faulty.size());
    EXPECT_EQ(row["detection_latency"].is_null(), faulty.empty());
    EXPECT_EQ(row["status"], faulty.empty() ? "held" : "violated");
    EXPECT_EQ(row["exit_code"], faulty.empty() ? 0 : 1);
    EXPECT_EQ(row["all_held"], faulty.empty());
    // The run's trace: every process it names is gone; its domain is recorded.
    const nlohmann::json trace = nlohmann::json::parse(slurp(out / row["trace"].get<std::string>()));
    for (const auto& [name, pid] : trace["run"]["processes"].items())
      EXPECT_NE(::kill(pid.get<int>(), 0), 0) << name << " (pid " << pid << ") outlived its run";
    domains.insert(trace["run"]["domain"].get<int>());
  }
  // Two slots, two domains, both from the base on.
  EXPECT_EQ(domains.size(), 2u);
  for (int d : domains) EXPECT_GE(d, kDomainBase);
  EXPECT_TRUE(lingering(out).empty()) << "processes of the experiment are still running";
  EXPECT_NE(slurp(out / "summary.md").find("detection latency"), std::string::npos);
}

TEST_F(ExperimentLaunch, InterruptKillsTheRunningLaunchesAndTheirProcesses) {
  // Long enough that two runs are in flight when the interrupt comes: each stall keeps its
  // launch alive for 4 s.
  const std::string c = campaign("scenarios: " + kPaper +
                                 "\nmode: launch\nfaults:\n  stall: [R1@5:4]\nseeds: 6\njobs: 2\n");
  const fs::path out = dir_ / "out";
  mitl::testing::Child child({kCli, "experiment", c, "--out", out.string(), "--domain-base", std::to_string(kDomainBase)},
                             dir_ / "experiment.log");
  // Wait until both slots run a launch with its world and five robots up. Only executed world and
  // robot programs count: a child between fork and exec carries the environment too, and is
  // gone (or renamed) a moment later.
  const auto deadline = std::chrono::steady_clock::now() + 60s;
  std::size_t up = 0;
  while ((up = world_and_robots_of(out)) < 2 * 6 && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(20ms);
  ASSERT_GE(up, 2u * 6u) << slurp(dir_ / "experiment.log");
  child.signal(SIGINT);
  const auto code = child.wait(30s);
  ASSERT_TRUE(code.has_value()) << "mitl experiment did not stop on SIGINT";
  EXPECT_EQ(*code, 130) << slurp(dir_ / "experiment.log");
  EXPECT_LT(finished_runs(out), 6u);
  EXPECT_TRUE(lingering(out).empty()) << "processes of the interrupted experiment are still running";
  const nlohmann::json j = nlohmann::json::parse(slurp(out / "results.json"));
  EXPECT_EQ(j["complete"], false);
  EXPECT_EQ(j["runs_finished"].get<std::size_t>(), finished_runs(out));
}

}  // namespace
