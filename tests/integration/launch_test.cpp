// `mitl launch`: six real OS processes over Fast DDS. The trace must equal the single-process
// one; faults (kill, loss) must end as the protocol promises; nothing may be left behind.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>
#include <nlohmann/json.hpp>
#include <random>

#include "support/shell.hpp"
#include "support/soundness_scenario.hpp"
#include "support/shm_segments.hpp"
#include "support/trace_compare.hpp"
#include <set>
#include <string>

#include "mitl/agents/make_agent.hpp"
#include "mitl/trace/trace.hpp"
#include "mitl/world/lockstep.hpp"

namespace {

namespace fs = std::filesystem;
const std::string kCli = MITL_CLI;
const std::string kScenario = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml";

using Result = mitl::testing::CommandResult;
Result run(const std::string& cmd) { return mitl::testing::run_shell(cmd); }

nlohmann::json load(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

std::string slurp_file(const fs::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), {}};
}

using mitl::testing::new_port_segments;
using mitl::testing::shm_segments;

class Launch : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/mitl-launch-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    shm_before_ = shm_segments();
  }
  void TearDown() override {
    // Every process of the run must be gone.
    for (const auto& d : dirs_) {
      const fs::path t = d / "trace.json";
      if (!fs::exists(t)) continue;
      const auto procs = load(t)["run"]["processes"];
      for (auto it = procs.begin(); it != procs.end(); ++it) {
        const int pid = static_cast<int>(it->get<double>());
        EXPECT_NE(::kill(pid, 0), 0) << it.key() << " (pid " << pid << ") outlived the launch";
      }
    }
    // The port segments of the domains this test used must be gone (data segments are not
    // attributable to a run when other DDS processes exist on the machine).
    std::set<std::string> leftover;
    for (int d : domains_) leftover.merge(new_port_segments(shm_before_, d));
    EXPECT_TRUE(leftover.empty()) << leftover.size() << " shared-memory port segments of this run left in /dev/shm, e.g. "
                                  << (leftover.empty() ? "" : *leftover.begin());
    fs::remove_all(dir_);
  }
  // A fresh output dir and a DDS domain of its own (tests may run in parallel).
  std::string launch(const std::string& name, const std::string& extra, Result& r,
                     const std::string& scenario = kScenario) {
    const fs::path out = dir_ / name;
    dirs_.push_back(out);
    // Two launch_test processes run side by side under ctest -j2 and their pids are close, so
    // the hashed domain can be one the other is using: take the first from it on whose port
    // range holds no shared-memory segment yet (the other's leftovers would be counted as ours).
    const int first = static_cast<int>((::getpid() + dirs_.size() * 7) % 120);
    int domain = 100 + first;
    for (int i = 0; i < 120; ++i) {
      const int d = 100 + (first + i) % 120;
      if (new_port_segments({}, d).empty()) {
        domain = d;
        break;
      }
    }
    domains_.push_back(domain);
    r = run(kCli + " launch " + scenario + " --out " + out.string() + " --domain " + std::to_string(domain) + " " + extra);
    return out.string();
  }
  fs::path dir_;
  std::vector<fs::path> dirs_;
  std::set<std::string> shm_before_;
  std::vector<int> domains_;
};

/// The same launches over each DDS implementation: Fast DDS, Cyclone DDS, and mixed (the world and
/// R1, R3 on Fast DDS, R0, R2, R4 on Cyclone), which must all behave alike.
class LaunchOver : public Launch, public ::testing::WithParamInterface<std::string> {
 protected:
  std::string launch_over(const std::string& name, const std::string& extra, Result& r) {
    return launch(name, extra + " --transport " + GetParam(), r);
  }
  /// `mitl sim scenario flags` into DIR/sim-<name> and `mitl launch scenario flags` over this
  /// vendor into DIR/<name>, both succeeding; their traces. Use with ASSERT_NO_FATAL_FAILURE.
  void sim_then_launch(const std::string& name, const std::string& scenario, const std::string& flags,
                       nlohmann::json& sim, nlohmann::json& dds) {
    const Result s = run(kCli + " sim " + scenario + " " + flags + " --out " + (dir_ / ("sim-" + name)).string());
    ASSERT_EQ(s.code, 0) << s.output;
    Result r;
    const std::string out = launch(name, flags + " --transport " + GetParam(), r, scenario);
    ASSERT_EQ(r.code, 0) << r.output;
    sim = load(dir_ / ("sim-" + name) / "trace.json");
    dds = load(fs::path(out) / "trace.json");
  }
  /// The vendor each process must report in run.vendors.
  [[nodiscard]] std::string vendor_of(const std::string& process) const {
    if (GetParam() != "mixed") return GetParam();
    if (process == "world") return "fastdds";
    const int index = std::stoi(process.substr(1));
    return index % 2 == 0 ? "cyclone" : "fastdds";
  }
};

TEST_P(LaunchOver, SixProcessesGiveTheSingleProcessTrace) {
  Result sim = run(kCli + " sim " + kScenario + " --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.code, 0) << sim.output;
  Result r;
  const std::string out = launch_over("dds", "", r);
  ASSERT_EQ(r.code, 0) << r.output;
  auto a = load(dir_ / "sim" / "trace.json");
  auto b = load(fs::path(out) / "trace.json");
  const auto procs = b["run"]["processes"];
  EXPECT_EQ(b["run"]["transport"], vendor_of("world"));
  for (const char* p : {"world", "R0", "R1", "R2", "R3", "R4"}) EXPECT_EQ(b["run"]["vendors"][p], vendor_of(p)) << p;
  // The run's secret (the HMAC key of the proofs) is written nowhere, only its public tag.
  EXPECT_FALSE(b["run"].contains("run_id")) << b["run"].dump();
  EXPECT_TRUE(b["run"].contains("run_tag")) << b["run"].dump();
  // Round times are over the rounds held: each is at least one exchange over DDS (tens of µs),
  // not the nanoseconds of a tick that holds none (the median over every tick was 0.09 µs).
  EXPECT_GT(b["run"]["round_us_median"].get<double>(), 10.0) << b["run"].dump();
  ASSERT_EQ(procs.size(), 6u) << procs.dump();  // world, R0, R1..R4
  std::set<int> pids;
  for (auto it = procs.begin(); it != procs.end(); ++it) pids.insert(static_cast<int>(it->get<double>()));
  EXPECT_EQ(pids.size(), 6u) << "every robot must be its own OS process";
  mitl::testing::expect_trace_equal_apart_from_run(a, b);
  for (const auto& [robot, v] : b["verdict"].items()) EXPECT_TRUE(v["satisfied"].get<bool>()) << robot;
}

TEST_P(LaunchOver, KilledHeavyRobotIsDroppedAndTheOthersStillSucceed) {
  Result r;
  const std::string out = launch_over("kill", "--fault kill:R3@20", r);
  EXPECT_EQ(r.code, 1) << r.output;  // R3's mission cannot hold
  const auto t = load(fs::path(out) / "trace.json");
  EXPECT_FALSE(t["verdict"]["R3"]["satisfied"].get<bool>());
  for (const char* ok : {"R1", "R2", "R4"}) EXPECT_TRUE(t["verdict"][ok]["satisfied"].get<bool>()) << ok << "\n" << r.output;
  bool dropped = false;
  for (const auto& e : t["events"]) dropped = dropped || (e["type"] == "drop" && e["robot"] == "R3");
  EXPECT_TRUE(dropped);
  // "R3 dropped by the world at tick N, S s after the fault"
  const auto p = r.output.find("R3 dropped by the world");
  ASSERT_NE(p, std::string::npos) << r.output;
  const auto q = r.output.find(", ", p);
  const double seconds = std::stod(r.output.substr(q + 2));
  EXPECT_LE(seconds, 3.0) << r.output;
}

TEST_F(Launch, KilledAgileRobotLeavesEveryOwnTermSatisfied) {
  Result r;
  const std::string out = launch("kill0", "--fault kill:R0@5", r);
  EXPECT_EQ(r.code, 1) << r.output;  // the collab/meet terms need the exchange
  const auto t = load(fs::path(out) / "trace.json");
  for (const auto& [robot, v] : t["verdict"].items())
    for (const auto& term : v["terms"]) {
      const std::string text = term["term"];
      // Own terms mention only the robot itself.
      std::set<std::string> robots;
      for (std::size_t i = text.find('R'); i != std::string::npos; i = text.find('R', i + 1))
        if (i + 1 < text.size() && std::isdigit(static_cast<unsigned char>(text[i + 1]))) robots.insert(text.substr(i, 2));
      if (robots == std::set<std::string>{robot}) {
        EXPECT_TRUE(term["satisfied"].get<bool>()) << robot << ": " << text;
      }
    }
}

TEST_P(LaunchOver, LossyRadioGivesTheSingleProcessTraceAndNothingIsAppliedTwice) {
  Result sim = run(kCli + " sim " + kScenario + " --loss 0.3 --seed 3 --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.code, 0) << sim.output;
  Result r;
  const std::string out = launch_over("loss", "--fault loss:0.3 --seed 3", r);
  EXPECT_EQ(r.code, 0) << r.output;
  const auto t = load(fs::path(out) / "trace.json");
  // The world draws the losses from its seed, so the lossy run is as deterministic as any.
  mitl::testing::expect_trace_equal_apart_from_run(load(dir_ / "sim" / "trace.json"), t);
  std::map<std::string, int> replans;
  for (const auto& e : t["events"])
    if (e["type"] == "replan") ++replans[e["robot"].get<std::string>()];
  for (const auto& [robot, n] : replans) EXPECT_EQ(n, 1) << robot;
  EXPECT_EQ(replans.size(), 3u);
}

TEST_P(LaunchOver, StalledRobotIsDroppedAndExitsByItselfWhenItWakes) {
  Result r;
  const std::string out = launch_over("stall", "--fault stall:R1@10:3", r);
  EXPECT_EQ(r.code, 1) << r.output;  // R1 is gone, so its mission and R2's collab fail
  EXPECT_NE(r.output.find("R1 dropped by the world"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("fault: resumed R1"), std::string::npos) << r.output;
  const auto t = load(fs::path(out) / "trace.json");
  for (const char* ok : {"R3", "R4"}) EXPECT_TRUE(t["verdict"][ok]["satisfied"].get<bool>()) << ok;
  std::ifstream log(fs::path(out) / "logs" / "R1.log");
  const std::string text((std::istreambuf_iterator<char>(log)), {});
  // Woken, R1 learns that it is out and exits by itself, by whichever news reaches it first: the
  // Dropped status (sent again when its reader comes back), the world's End, or the world gone.
  const bool told = text.find("dropped this robot") != std::string::npos ||
                    text.find("the run ended") != std::string::npos ||
                    text.find("the world disappeared") != std::string::npos;
  EXPECT_TRUE(told) << "R1 must notice it is out of the run: " << text;
  EXPECT_NE(text.find("exiting"), std::string::npos) << "R1 must exit by itself: " << text;
}

const std::string kThreeAgile = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/three_agile.yaml";

// Three agile robots (partition: chains, a meeting with relays, deliveries in each chain) are
// three more processes like any other; the world gates their links like any other.
TEST_P(LaunchOver, ThreeAgileRobotsGiveTheSingleProcessTrace) {
  nlohmann::json a, b;
  ASSERT_NO_FATAL_FAILURE(sim_then_launch("dds", kThreeAgile, "", a, b));
  ASSERT_EQ(b["run"]["processes"].size(), 8u) << b["run"].dump();  // world, R0..R4, R5, R6
  mitl::testing::expect_trace_equal_apart_from_run(a, b);
  std::set<std::string> relayed;
  for (const auto& e : b["events"])
    if (e["type"] == "relay") relayed.insert(e["from"].get<std::string>() + ">" + e["to"].get<std::string>());
  EXPECT_EQ(relayed.size(), 6u) << "every agile robot hands every other one its relay";
}

// Online tasks (issue 21): every heavy process takes its tasks up at their arrival and the agile
// robot keeps making rounds until the horizon; over every vendor the trace is the single
// process's, with every task taken, every request it produced delivered, and everything held.
TEST_P(LaunchOver, OnlineTasksGiveTheSingleProcessTrace) {
  const std::string online = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/case_study_online.yaml";
  nlohmann::json a, b;
  ASSERT_NO_FATAL_FAILURE(sim_then_launch("online", online, "", a, b));
  mitl::testing::expect_trace_equal_apart_from_run(a, b);
  int tasks = 0;
  std::set<std::string> produced, delivered;
  for (const auto& e : b["events"]) {
    if (e["type"] == "task") {
      ++tasks;
      EXPECT_TRUE(e["accepted"].get<bool>()) << e.dump();
      for (std::size_t i = 1; i < e["requests"].size(); ++i) produced.insert(e["requests"][i].get<std::string>());
    }
    if (e["type"] == "deliver")
      for (const auto& q : e["requests"]) delivered.insert(q.get<std::string>());
  }
  EXPECT_EQ(tasks, 4);
  EXPECT_EQ(produced.size(), 3u);
  for (const std::string& q : produced) EXPECT_TRUE(delivered.count(q)) << q << " was never delivered";
  for (const auto& [robot, v] : b["verdict"].items()) EXPECT_TRUE(v["satisfied"].get<bool>()) << robot;
}

// Live tasks over DDS (issue 21): while a paced launch (--pace-ms 1: at least 6.6 s for the
// 6,611 ticks of a horizon of 600) of the online case study without its tasks runs, `mitl task`
// (mitl-operator, proving the run's secret) gives R4 and R2 a task each; the world takes them at
// its next tick and says which; an operator with another secret is not answered. `mitl sim
// --tasks-from` of the launch's trace then gives the launch's trace, and every mission and task
// holds (the tasks' windows are far enough after any tick they can arrive at).
TEST_P(LaunchOver, TasksGivenLiveWithMitlTaskAreReproducedBySimTasksFrom) {
  const std::string online = slurp_file(fs::path(MITL_SOURCE_DIR) / "deploy/scenarios/case_study_online.yaml");
  const fs::path bare = dir_ / "bare.yaml";
  std::string head = online.substr(0, online.find("\ntasks:"));
  head.replace(head.find("horizon: 250"), 12, "horizon: 600");
  std::ofstream(bare) << head << "\n";
  int domain = 100 + static_cast<int>((::getpid() * 3 + 11) % 120);
  for (int i = 0; i < 120 && !new_port_segments({}, domain).empty(); ++i) domain = 100 + (domain - 100 + 1) % 120;
  domains_.push_back(domain);
  const fs::path out = dir_ / "live";
  dirs_.push_back(out);
  const std::string secret = "0123456789abcdef0123456789abcdef";
  // What no world would take is refused before anything goes out (exit 2, no DDS needed).
  const Result bad = run("MITL_RUN_ID=" + secret + " " + kCli + " task " + bare.string() + " --robot R4 'F[300,320] R4@(99,99)'");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("mitl task: the formula:"), std::string::npos) << bad.output;
  const fs::path launch_out = dir_ / "live-launch.out";
  Result launched;
  std::thread t([&] {
    launched = run("MITL_RUN_ID=" + secret + " " + kCli + " launch " + bare.string() + " --out " + out.string() +
                   " --domain " + std::to_string(domain) + " --transport " + GetParam() + " --pace-ms 1 >" +
                   launch_out.string() + " 2>&1");
  });
  // The operators go as soon as the run does (the launcher prints its first progress line):
  // each asks until a world of the run answers.
  for (int i = 0; i < 600 && slurp_file(launch_out).find("\ntick ") == std::string::npos; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const std::string task = "MITL_RUN_ID=" + secret + " " + kCli + " task " + bare.string() + " --domain " +
                           std::to_string(domain) + " --timeout-ms 20000 --robot ";
  // Three operators at once, as independent users would be.
  Result a, b, rogue;
  std::thread ta([&] { a = run(task + "R4 'F[300,320] R4@W4.30 & F[400,415] R2@W2.12'"); });
  std::thread tb([&] { b = run(task + "R2 'G[350,352] R2@W2.40'"); });
  rogue = run("MITL_RUN_ID=ffffffffffffffffffffffffffffffff " + kCli + " task " + bare.string() + " --domain " +
              std::to_string(domain) + " --timeout-ms 1500 --robot R1 'G[150,152] R1@W1.5'");
  ta.join();
  tb.join();
  t.join();
  const std::string launch_text = slurp_file(launch_out);
  ASSERT_EQ(launched.code, 0) << launch_text;
  EXPECT_EQ(a.code, 0) << a.output;
  EXPECT_NE(a.output.find("taken: R4 gets it at tick"), std::string::npos) << a.output;
  EXPECT_EQ(b.code, 0) << b.output;
  EXPECT_EQ(rogue.code, 5) << "an operator with another secret was answered: " << rogue.output;
  const auto dds = load(out / "trace.json");
  ASSERT_EQ(dds["tasks"].size(), 2u) << dds["tasks"].dump();
  for (const auto& [robot, v] : dds["verdict"].items()) EXPECT_TRUE(v["satisfied"].get<bool>()) << robot << launch_text;
  EXPECT_NE(launch_text.find("verdict: all missions and tasks hold"), std::string::npos) << launch_text;
  // The pace held: 6,611 ticks of at least 1 ms each (a lower bound; sleeping can only add).
  const auto wall_at = launch_text.find(" s wall)");
  ASSERT_NE(wall_at, std::string::npos) << launch_text;
  const auto open_at = launch_text.rfind('(', wall_at);
  EXPECT_GE(std::stod(launch_text.substr(open_at + 1, wall_at - open_at - 1)), 6.6) << launch_text;
  const Result s = run(kCli + " sim " + bare.string() + " --tasks-from " + (out / "trace.json").string() + " --out " +
                       (dir_ / "sim-live").string());
  ASSERT_EQ(s.code, 0) << s.output;
  mitl::testing::expect_trace_equal_apart_from_run(load(dir_ / "sim-live" / "trace.json"), dds);
}

// `--exchange` overrides the scenario's policy in every process, not only in the world: each
// policy gives `mitl sim --exchange`'s trace, and eager's and direct's differ from paper's
// (eager delivers in round 1).
TEST_P(LaunchOver, ExchangeFlagReachesEveryProcess) {
  Result paper = run(kCli + " sim " + kScenario + " --out " + (dir_ / "paper").string());
  ASSERT_EQ(paper.code, 0) << paper.output;
  for (const std::string policy : {"eager", "direct"}) {
    SCOPED_TRACE(policy);
    nlohmann::json a, b;
    ASSERT_NO_FATAL_FAILURE(sim_then_launch(policy, kScenario, "--exchange " + policy, a, b));
    EXPECT_EQ(b["exchange"], policy);
    mitl::testing::expect_trace_equal_apart_from_run(a, b);
    if (policy == "eager") {
      EXPECT_NE(a["events"], load(dir_ / "paper" / "trace.json")["events"]);
    }
  }
}

// `--agile-strategy` too: every heavy and agile robot derives the agile plan on its own, so all
// of them must get it. Three agile robots made staggered give `mitl sim --agile-strategy`'s trace.
TEST_P(LaunchOver, AgileStrategyFlagReachesEveryProcess) {
  nlohmann::json a, b;
  ASSERT_NO_FATAL_FAILURE(sim_then_launch("dds", kThreeAgile, "--agile-strategy staggered", a, b));
  EXPECT_EQ(b["agile_strategy"], "staggered");
  mitl::testing::expect_trace_equal_apart_from_run(a, b);
  for (const auto& e : b["events"]) EXPECT_NE(e["type"], "relay") << "staggered robots hand nothing to each other";
}

// Staggered: no agile robot waits for another, so killing one loses exactly what it carried;
// the requests the others collected are delivered as in the run without the fault.
TEST_F(Launch, KilledAgileRobotOfThreeLosesOnlyWhatItCarried) {
  const fs::path staggered = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/three_agile_staggered.yaml";
  Result sim = run(kCli + " sim " + staggered.string() + " --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.code, 0) << sim.output;
  Result r;
  const std::string out = launch("kill", "--fault kill:R5@2", r, staggered.string());
  EXPECT_EQ(r.code, 1) << r.output;  // R3's request travelled with R5
  const auto t = load(fs::path(out) / "trace.json");
  const auto clean = load(dir_ / "sim" / "trace.json");
  std::set<std::string> carried_by_r5;
  for (const auto& e : clean["events"])
    if (e["type"] == "collect" && e["to"] == "R5") carried_by_r5.insert(e["from"].get<std::string>());
  ASSERT_EQ(carried_by_r5, std::set<std::string>{"R3"});
  auto deliveries = [](const nlohmann::json& trace) {
    std::set<std::string> d;
    for (const auto& e : trace["events"])
      if (e["type"] == "deliver") d.insert(e["from"].get<std::string>() + ">" + e["to"].get<std::string>());
    return d;
  };
  std::set<std::string> expected;
  for (const std::string& d : deliveries(clean))
    if (d.rfind("R5>", 0) != 0) expected.insert(d);
  EXPECT_EQ(deliveries(t), expected);
  for (const char* ok : {"R1", "R2", "R4"}) EXPECT_TRUE(t["verdict"][ok]["satisfied"].get<bool>()) << ok << "\n" << r.output;
  EXPECT_FALSE(t["verdict"]["R3"]["satisfied"].get<bool>());
}

// A robot's process that dies and comes back rejoins (issue 19): every process of the case study
// is killed at some moment of the run and restarted, and the run is the run without it.
TEST_P(LaunchOver, EveryRobotRestartedOnceGivesTheSingleProcessTrace) {
  const Result s = run(kCli + " sim " + kScenario + " --out " + (dir_ / "sim-restart").string());
  ASSERT_EQ(s.code, 0) << s.output;
  Result r;
  const std::string out = launch_over("restart",
                                      "--fault restart:R0@5:0.5 --fault restart:R1@20:0.5 --fault restart:R2@35:0.5 "
                                      "--fault restart:R3@50:0.5 --fault restart:R4@65:0.5",
                                      r);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto sim = load(dir_ / "sim-restart" / "trace.json");
  const auto dds = load(fs::path(out) / "trace.json");
  ASSERT_TRUE(dds["run"].contains("rejoins")) << dds["run"].dump();
  std::set<std::string> rejoined;
  for (const auto& r : dds["run"]["rejoins"]) {
    rejoined.insert(r["robot"].get<std::string>());
    EXPECT_EQ(r["steps"].get<int>() > 0, true) << r.dump();
  }
  EXPECT_EQ(rejoined, (std::set<std::string>{"R0", "R1", "R2", "R3", "R4"})) << dds["run"].dump();
  EXPECT_TRUE(dds["run"]["dropped"].empty()) << dds["run"].dump();
  mitl::testing::expect_trace_equal_apart_from_run(sim, dds);
}

// The world's process killed three times and started again with --resume: each new world
// rebuilds the run from its predecessor's journal (rounds replayed: lookahead off makes many),
// the agents follow it and answer the rounds it asks again, and the run is the run without it.
TEST_P(LaunchOver, WorldRestartedThreeTimesGivesTheSingleProcessTrace) {
  const Result s = run(kCli + " sim " + kScenario + " --out " + (dir_ / "sim-world").string());
  ASSERT_EQ(s.code, 0) << s.output;
  Result r;
  const std::string out = launch_over(
      "world", "--lookahead off --fault restart:world@10:0.5 --fault restart:world@30:0.5 --fault restart:world@50:0.5", r);
  ASSERT_EQ(r.code, 0) << r.output;
  std::size_t restarts = 0;
  for (std::size_t p = r.output.find("restarted the world"); p != std::string::npos; p = r.output.find("restarted the world", p + 1))
    ++restarts;
  EXPECT_EQ(restarts, 3u) << r.output;
  const auto sim = load(dir_ / "sim-world" / "trace.json");
  const auto dds = load(fs::path(out) / "trace.json");
  ASSERT_TRUE(dds["run"].contains("resumed")) << dds["run"].dump();
  EXPECT_GT(dds["run"]["resumed"]["rounds_replayed"].get<int>(), 0) << dds["run"].dump();
  EXPECT_TRUE(dds["run"]["dropped"].empty()) << dds["run"].dump();
  mitl::testing::expect_trace_equal_apart_from_run(sim, dds);
}

INSTANTIATE_TEST_SUITE_P(Vendors, LaunchOver, ::testing::Values("fastdds", "cyclone", "mixed"),
                         [](const auto& info) { return info.param; });

TEST_F(Launch, BadFaultSpecIsBadInput) {
  Result r;
  launch("bad", "--fault kill:R9@20", r);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.output.find("R9"), std::string::npos) << r.output;
  launch("bad2", "--fault explode:R1", r);
  EXPECT_EQ(r.code, 2);
}

// The world is the single point of failure of a run, but not of its record: killed at random
// moments of a 16-robot launch, it leaves a journal from which the launch rebuilds a trace that
// obeys every rule, covers a prefix of the run that holds every round done 100 ms before the
// kill, and whose decided verdicts are the full run's.
// MITL_WORLD_KILLS sets how many moments (default 5; the closing note of issue 19 used 20).
TEST_F(Launch, KilledWorldLeavesAJournalTheTraceIsRebuiltFrom) {
  const fs::path scenario = dir_ / "g16.yaml";
  ASSERT_EQ(run(kCli + " generate --robots 16 --seed 3 --out " + scenario.string()).code, 0);
  const Result full = run(kCli + " sim " + scenario.string() + " --out " + (dir_ / "full").string());
  ASSERT_EQ(full.code, 0) << full.output;
  const auto whole = load(dir_ / "full" / "trace.json");
  const int ticks = whole["robots"]["R1"]["path"]["ticks"].get<int>();
  const int k = whole["ticks_per_unit"].get<int>();
  const int kills = std::getenv("MITL_WORLD_KILLS") ? std::atoi(std::getenv("MITL_WORLD_KILLS")) : 5;
  std::mt19937 rng(19);
  for (int n = 0; n < kills; ++n) {
    const int at = 1 + static_cast<int>(rng() % static_cast<unsigned>(ticks / k - 1));  // time units
    Result r;
    const std::string out =
        launch("kill-world-" + std::to_string(n),
               "--lookahead off --progress-ms 0 --fault kill:world@" + std::to_string(at), r, scenario.string());
    ASSERT_TRUE(r.code == 0 || r.code == 1) << r.output;
    ASSERT_NE(r.output.find("fault: killed world at tick"), std::string::npos) << r.output;
    ASSERT_NE(r.output.find("rebuilt from"), std::string::npos) << r.output;
    // A round a line each (--progress-ms 0): the launcher measures the journal against them.
    // Every round done 100 ms before the kill is in the journal, so what it lacks is younger.
    const auto lag = r.output.find("journal at the kill: ");
    ASSERT_NE(lag, std::string::npos) << r.output;
    const std::string line = r.output.substr(lag, r.output.find('\n', lag) - lag);
    std::cout << "kill at t=" << at << ": " << line << "\n";
    EXPECT_EQ(line.find("NOT covered"), std::string::npos) << line;
    if (const auto last = line.find("lacks the rounds of the last "); last != std::string::npos) {
      EXPECT_LE(std::stod(line.substr(last + 29)), 100.0) << line;
    }
    const std::string text = slurp_file(fs::path(out) / "trace.json");
    const auto problems = mitl::check_trace(text);
    EXPECT_TRUE(problems.problems.empty()) << "kill at " << at << ": " << problems.problems.front();
    const auto t = nlohmann::json::parse(text);
    const int covered = t["robots"]["R1"]["path"]["ticks"].get<int>();
    EXPECT_LE(covered, ticks);
    if (covered < ticks) {
      EXPECT_TRUE(t.value("truncated", false)) << "kill at " << at;
    }
    // Every path is the full run's over the covered ticks; every decided verdict is its verdict.
    for (const auto& [robot, spec] : t["robots"].items()) {
      const auto& mine = spec["path"]["changes"];
      const auto& all = whole["robots"][robot]["path"]["changes"];
      std::size_t i = 0;
      for (; i < mine.size(); ++i) EXPECT_EQ(mine[i], all[i]) << robot << " kill at " << at;
      if (i < all.size()) {
        EXPECT_GE(all[i][0].get<int>(), covered) << robot << ": a change of a covered tick is missing";
      }
    }
    for (const auto& [robot, v] : t["verdict"].items()) {
      for (std::size_t i = 0; i < v["terms"].size(); ++i) {
        const auto& term = v["terms"][i];
        if (!term["satisfied"].is_null()) {
          EXPECT_EQ(term["satisfied"], whole["verdict"][robot]["terms"][i]["satisfied"]) << robot << " term " << i << " kill at " << at;
        }
      }
    }
    // No process of the run outlives the launch (the rebuilt trace names none: look by directory).
    const Result left = run("pgrep -f -- '--out " + out + "( |$)' || true");
    EXPECT_TRUE(left.output.find_first_not_of(" \n") == std::string::npos) << "left running: " << left.output;
  }
}

// Two random robots and the world of a 16-robot launch restarted at random moments: the
// uninterrupted trace.
TEST_F(Launch, SixteenRobotsWithTwoRestartedGiveTheSingleProcessTrace) {
  const fs::path scenario = dir_ / "g16r.yaml";
  ASSERT_EQ(run(kCli + " generate --robots 16 --seed 3 --out " + scenario.string()).code, 0);
  const Result s = run(kCli + " sim " + scenario.string() + " --out " + (dir_ / "sim16").string());
  ASSERT_EQ(s.code, 0) << s.output;
  const auto sim = load(dir_ / "sim16" / "trace.json");
  const int units = sim["robots"]["R1"]["path"]["ticks"].get<int>() / sim["ticks_per_unit"].get<int>();
  std::mt19937 rng(7);
  std::string faults = " --fault restart:world@" + std::to_string(1 + rng() % static_cast<unsigned>(units / 2)) + ":0.5";
  std::set<std::string> robots;
  while (robots.size() < 2) {
    const std::string r = "R" + std::to_string(rng() % 17);  // R0 (agile) .. R16
    if (!robots.insert(r).second) continue;
    faults += " --fault restart:" + r + "@" + std::to_string(1 + rng() % static_cast<unsigned>(units / 2)) + ":0.5";
  }
  Result r;
  const std::string out = launch("restart16", faults, r, scenario.string());
  ASSERT_EQ(r.code, 0) << faults << "\n" << r.output;
  const auto dds = load(fs::path(out) / "trace.json");
  // run.rejoins is the last world's: a rejoin before the world's restart is not in it.
  EXPECT_GE(dds["run"]["rejoins"].size(), 1u) << faults << " " << dds["run"].dump();
  EXPECT_TRUE(dds["run"]["dropped"].empty()) << faults << " " << dds["run"].dump();
  EXPECT_NE(r.output.find("restarted the world"), std::string::npos) << r.output;
  mitl::testing::expect_trace_equal_apart_from_run(sim, dds);
}

// A restarted process that comes back too late is a killed one: its robot is dropped.
TEST_F(Launch, ARestartAfterTheRejoinWindowIsAKill) {
  Result r;
  const std::string out = launch("late-restart", "--fault restart:R3@20:6 --rejoin-ms 1000", r);
  EXPECT_EQ(r.code, 1) << r.output;  // R3's mission cannot hold
  const auto t = load(fs::path(out) / "trace.json");
  EXPECT_FALSE(t["verdict"]["R3"]["satisfied"].get<bool>());
  for (const char* ok : {"R1", "R2", "R4"}) EXPECT_TRUE(t["verdict"][ok]["satisfied"].get<bool>()) << ok << "\n" << r.output;
  EXPECT_TRUE(t["run"]["rejoins"].empty()) << t["run"].dump();
  bool dropped = false;
  for (const auto& e : t["events"]) dropped = dropped || (e["type"] == "drop" && e["robot"] == "R3");
  EXPECT_TRUE(dropped);
  // A robot that never comes back while the world waits the whole default window for it costs
  // nobody else their place: the others wait too (their idle timeout outlasts the window).
  const std::string out2 = launch("no-return", "--fault kill:R3@20 --rejoin-ms 10000", r);
  EXPECT_EQ(r.code, 1) << r.output;
  const auto t2 = load(fs::path(out2) / "trace.json");
  EXPECT_EQ(t2["run"]["dropped"], nlohmann::json::array({"R3"})) << t2["run"].dump();
  for (const char* ok : {"R1", "R2", "R4"}) EXPECT_TRUE(t2["verdict"][ok]["satisfied"].get<bool>()) << ok << "\n" << r.output;
}

// Partial acceptance across processes: scenarios of the soundness family in which some
// delivered requests are accepted and others refused (as past and as conflict) give, over
// Fast DDS, exactly the single-process trace, per-request outcomes included.
TEST_F(Launch, MixedRequestOutcomesCrossTheWireUnchanged) {
  int launched = 0;
  for (std::uint64_t seed = 1; seed < 400 && launched < 2; ++seed) {
    const std::string yaml = mitl::testing::soundness_scenario_yaml(seed);
    auto sc = mitl::load_scenario(yaml, "mixed.yaml");
    ASSERT_TRUE(sc.ok());
    mitl::World world(sc.value());
    mitl::InMemoryBus bus = mitl::in_memory_bus_for(sc.value());
    mitl::run_world(world, bus);
    std::set<std::string> seen;
    for (const auto& e : world.recording().events)
      for (const auto& o : e.outcomes) seen.insert(mitl::to_string(o.reason));
    if (!seen.count("accepted") || !seen.count("past") || !seen.count("conflict")) continue;
    const fs::path file = dir_ / ("mixed" + std::to_string(seed) + ".yaml");
    std::ofstream(file) << yaml;
    const Result sim = run(kCli + " sim " + file.string() + " --out " + (dir_ / ("sim" + std::to_string(seed))).string());
    ASSERT_TRUE(sim.code == 0 || sim.code == 1) << sim.output;
    Result r;
    const std::string out = launch("mixed" + std::to_string(seed), "", r, file.string());
    EXPECT_EQ(r.code, sim.code) << r.output;
    const auto a = load(dir_ / ("sim" + std::to_string(seed)) / "trace.json");
    const auto b = load(fs::path(out) / "trace.json");
    mitl::testing::expect_trace_equal_apart_from_run(a, b);
    ++launched;
  }
  EXPECT_EQ(launched, 2) << "the family should hold scenarios with every kind of outcome";
}

// DDS Security over Cyclone, and mixed: the PKI of deploy/dds/security/make_pki.sh (the same files
// for both vendors) authenticates every process, its signed permissions grant the relay pattern,
// and the run is the undisturbed one. Mixed works because make_pki.sh gives the world the highest
// GUID prefix, so every agent starts its handshake with the world: Fast DDS 2.9.1's own handshake
// request (DH) is one Cyclone refuses (docs/limits.md).
/// Secure launches: the run's PKI (deploy/dds/security/make_pki.sh; python3 orders the world's
/// GUID prefix) in dir_/pki and the single-process trace in dir_/sim. Skips without the tools.
class SecureLaunch : public Launch {
 protected:
  void SetUp() override {
    Launch::SetUp();
    for (const char* tool : {"openssl", "python3"})
      if (std::system((std::string("command -v ") + tool + " >/dev/null 2>&1").c_str()) != 0)
        GTEST_SKIP() << tool << " not installed (make_pki.sh)";
    const std::string make = std::string(MITL_SOURCE_DIR) + "/deploy/dds/security/make_pki.sh " + pki().string() +
                             " " + kScenario + " >" + (dir_ / "pki.out").string() + " 2>&1";
    ASSERT_EQ(std::system(make.c_str()), 0) << slurp_file(dir_ / "pki.out");
    const Result sim = run(kCli + " sim " + kScenario + " --out " + (dir_ / "sim").string());
    ASSERT_EQ(sim.code, 0) << sim.output;
  }
  [[nodiscard]] fs::path pki() const { return dir_ / "pki"; }
};

TEST_F(SecureLaunch, CycloneRunGivesTheSingleProcessTrace) {
  Result r;
  const std::string out = launch("secure", "--transport cyclone --security " + pki().string(), r);
  ASSERT_EQ(r.code, 0) << r.output;
  const auto b = load(fs::path(out) / "trace.json");
  for (const char* p : {"world", "R0", "R1", "R2", "R3", "R4"}) EXPECT_EQ(b["run"]["vendors"][p], "cyclone") << p;
  mitl::testing::expect_trace_equal_apart_from_run(load(dir_ / "sim" / "trace.json"), b);
}

TEST_F(SecureLaunch, MixedRunGivesTheSingleProcessTrace) {
  // The Fast DDS processes run on the built-in transports (Cyclone finds them by multicast), where
  // Fast DDS 2.9.1's security-manager race (fixed in 2.9.2) leaves about one launch in twelve
  // with a robot that never joins (deploy/dds/security/secure_local.xml avoids it, but only
  // among Fast DDS processes). That upstream race, and only it, gets one more launch.
  Result r;
  std::string out;
  for (int attempt = 0; attempt < 2; ++attempt) {
    out = launch("secure-mixed" + std::to_string(attempt), "--transport mixed --security " + pki().string(), r);
    const std::string world_log = slurp_file(fs::path(out) / "logs" / "world.log");
    if (r.code == 0 || world_log.find("agents not ready") == std::string::npos) break;
    std::cout << "secure mixed launch " << attempt << ": a robot never joined (Fast DDS 2.9.1 race): " << world_log;
  }
  ASSERT_EQ(r.code, 0) << r.output;
  const auto b = load(fs::path(out) / "trace.json");
  const std::map<std::string, std::string> vendors = {{"world", "fastdds"}, {"R0", "cyclone"}, {"R1", "fastdds"},
                                                      {"R2", "cyclone"},    {"R3", "fastdds"}, {"R4", "cyclone"}};
  for (const auto& [p, v] : vendors) EXPECT_EQ(b["run"]["vendors"][p], v) << p;
  mitl::testing::expect_trace_equal_apart_from_run(load(dir_ / "sim" / "trace.json"), b);
}

}  // namespace
