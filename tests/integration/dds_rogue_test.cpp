// A hostile participant (mitl-rogue) against the DDS processes.
//  - It writes garbage on every topic of a `mitl launch` run, from before the run starts until
//    after it ended: unknown and foreign robot ids, cells off the grid, absurd ticks, random and
//    (once sniffed) real run ids with invalid content, invalid enum values, over-long sequences,
//    10 MB formulas, impossible pids, replayed proofs, and malformed payloads under the real type
//    names. The run must not notice: same trace as `mitl sim`, every mission holds, nobody
//    crashes, hangs or balloons, every process records its real pid, the garbage is seen and
//    rejected (log lines), and nothing is left behind.
//  - A stream of 10 MB formulas must not pile up in the world's memory.
//  - A rogue that leaves before the world has spoken must not end an agent.
//  - With DDS Security (deploy/dds/security/make_pki.sh, `mitl launch --security`), the rogue,
//    which has no certificate of the run's CA, gets nothing in at all, and a process holding
//    one robot's identity cannot create another robot's endpoints.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "support/process_watch.hpp"
#include "support/shm_segments.hpp"
#include "support/trace_compare.hpp"
#include "mitl/protocol/run_secret.hpp"

namespace {

using mitl::testing::Child;
using mitl::testing::ProcessWatch;
using mitl::testing::new_port_segments;
using mitl::testing::shm_segments;
using mitl::testing::slurp;
using mitl::protocol::RunSecret;

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kCli = MITL_CLI;
const std::string kRogue = MITL_DDS_ROGUE;
const std::string kScenario = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml";
/// The run's processes under DDS Security (see SecureRunShutsTheRogueOut).
const std::string kSecureProfile = std::string(MITL_DDS_PROFILE_DIR) + "/security/secure_local.xml";
const std::vector<std::string> kRobots = {"R0", "R1", "R2", "R3", "R4"};

/// Longest a rogue-ridden launch may take (an undisturbed one takes 1-3 s on 2 cores).
constexpr auto kLaunchBudget = 20s;
/// Above this a process has been made to hoard garbage: an undisturbed one peaks near 20 MB, and
/// a 10 MB sample costs a reader about twice that while it is being reassembled and decoded.
constexpr double kMaxPeakRssMb = 128;

/// "peak RSS (MB): R0 18.0 R1 18.2 ... world 19.1" -> {name: MB}.
std::map<std::string, double> peak_rss(const std::string& output) {
  std::map<std::string, double> out;
  const auto at = output.find("peak RSS (MB):");
  if (at == std::string::npos) return out;
  std::istringstream line(output.substr(at + 14, output.find('\n', at) - at - 14));
  std::string name;
  double mb = 0;
  while (line >> name >> mb) out[name] = mb;
  return out;
}

/// The counts of the rogue's summary line ("... foreign-id=12 off-grid=3 ..."), plus "total"
/// and "real-run" (samples carrying the sniffed run id).
std::map<std::string, long> rogue_counts(const std::string& output) {
  std::map<std::string, long> out;
  std::smatch m;
  if (std::regex_search(output, m, std::regex(R"(wrote (\d+) samples)"))) out["total"] = std::stol(m[1]);
  if (std::regex_search(output, m, std::regex(R"((\d+) with the sniffed run id)"))) out["real-run"] = std::stol(m[1]);
  const std::regex kv(R"(([a-z-]+)=(\d+))");
  for (auto it = std::sregex_iterator(output.begin(), output.end(), kv); it != std::sregex_iterator(); ++it) {
    out[(*it)[1]] = std::stol((*it)[2]);
  }
  return out;
}

/// Up to `n` lines of `text` that contain `needle`, for failure messages.
std::string lines_with(const std::string& text, const std::string& needle, int n = 5) {
  std::istringstream in(text);
  std::string out;
  for (std::string line; n > 0 && std::getline(in, line);) {
    if (line.find(needle) != std::string::npos) {
      out += "\n    " + line.substr(0, 300);
      --n;
    }
  }
  return out;
}

class DdsRogue : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/mitl-rogue-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    // 220..230: above the domains of dds_bus_test (10..139) and launch_test (100..219), and no
    // higher than the domains deploy/dds/security/make_pki.sh grants (0..230, for Cyclone), which
    // SecureRunShutsTheRogueOut needs. Two rogue tests on one domain would wreck each other's
    // run: take the first from pid % 11 on that no process has shared-memory ports on yet.
    shm_before_ = shm_segments();
    const int first = static_cast<int>(::getpid() % 11);
    domain_ = 220 + first;
    for (int i = 0; i < 11; ++i) {
      const int d = 220 + (first + i) % 11;
      if (new_port_segments({}, d).empty()) {
        domain_ = d;
        break;
      }
    }
  }
  void TearDown() override {
    for (const auto& [name, pids] : pids_) {
      for (int pid : pids) EXPECT_NE(::kill(pid, 0), 0) << name << " (pid " << pid << ") outlived the launch";
    }
    const auto leftover = new_port_segments(shm_before_, domain_);
    EXPECT_TRUE(leftover.empty()) << leftover.size() << " shared-memory port segments of domain " << domain_
                                  << " left in /dev/shm, e.g. " << (leftover.empty() ? "" : *leftover.begin());
    // Every process of the domain is gone: what a crashed one left is nobody's any more.
    std::error_code ec;
    for (const auto& name : leftover) fs::remove(fs::path("/dev/shm") / name, ec);
    if (HasFailure()) {
      std::cerr << "logs kept in " << dir_ << "\n";
    } else {
      fs::remove_all(dir_);
    }
  }

  fs::path dir_;
  int domain_ = 0;
  std::set<std::string> shm_before_;
  std::map<std::string, std::set<int>> pids_;  // every process of the run, for the cleanup check

  /// mitl-rogue on this test's domain for at most 40 s (stopped with SIGTERM once the run is
  /// over), a sample every 5 ms, output in dir_/rogue.out; given 500 ms to be discovered and
  /// publishing before the run's first process starts.
  std::unique_ptr<Child> start_rogue(const std::string& seed, const std::string& huge_depth) {
    auto rogue = std::make_unique<Child>(
        std::vector<std::string>{kRogue, "--scenario", kScenario, "--domain", std::to_string(domain_), "--duration-ms",
                                 "40000", "--seed", seed, "--period-ms", "5", "--huge-depth", huge_depth},
        dir_ / "rogue.out");
    pids_["rogue"].insert(rogue->pid());
    std::this_thread::sleep_for(500ms);
    return rogue;
  }
  /// `mitl sim` of the scenario into dir_/sim (output in dir_/sim.out); true when it succeeded.
  bool simulate() const {
    const std::string cmd = kCli + " sim " + kScenario + " --out " + (dir_ / "sim").string() + " >" +
                            (dir_ / "sim.out").string() + " 2>&1";
    return std::system(cmd.c_str()) == 0;
  }
  /// deploy/dds/security/make_pki.sh into `pki` for `what` (a scenario, or names), output in
  /// dir_/pki.out; true when it succeeded.
  bool make_pki(const fs::path& pki, const std::string& what) const {
    const std::string cmd = std::string(MITL_SOURCE_DIR) + "/deploy/dds/security/make_pki.sh " + pki.string() + " " +
                            what + " >" + (dir_ / "pki.out").string() + " 2>&1";
    return std::system(cmd.c_str()) == 0;
  }
};

/// The rogue (a Fast DDS participant) against a run on each vendor: over Cyclone every one of its
/// samples also crosses vendors, and Cyclone's own deserializer meets the malformed payloads.
class DdsRogueOver : public DdsRogue, public ::testing::WithParamInterface<std::string> {};

TEST_P(DdsRogueOver, GarbageOnEveryTopicChangesNothingAndCrashesNothing) {
  ASSERT_TRUE(simulate()) << slurp(dir_ / "sim.out");

  const std::string domain = std::to_string(domain_);
  // 10 MB formulas at the default pace (one a second, on a decision and an observation topic):
  // whether they pile up is TenMegabyteFormulasDoNotPileUpInTheWorld's business. More of them
  // here would starve the run's processes on two cores (Fast DDS then aborts now and then in
  // PDP::check_remote_participant_liveliness, in whichever process loses a lease race).
  auto rogue_process = start_rogue("7", "4");
  Child& rogue = *rogue_process;
  ASSERT_FALSE(rogue.wait(0ms)) << "the rogue died before the run:\n" << slurp(dir_ / "rogue.out");

  fs::path out;
  std::optional<int> launch_code;
  std::map<std::string, std::set<int>> seen_last;  // the processes of the last attempt
  // The premise is that the garbage meets the run, which the run cannot arrange: an idle machine
  // runs the case study over Cyclone in 0.4-0.6 s, and now and then (1 in 6-8 here) that was
  // over before the endpoints of the run and of the rogue had matched across the vendors: the
  // world logged no rejection, or the rogue never heard the world. The same rogue then meets a
  // new launch of the run.
  for (int attempt = 1; attempt <= 3; ++attempt) {
    out = dir_ / ("run" + std::to_string(attempt));
    // Every robot every tick (--lookahead off): the run then lasts long enough (781 rounds)
    // for the rogue to go through every kind of garbage while it is on; with lookahead the
    // case study needs 39 rounds, over in milliseconds.
    Child launch({kCli, "launch", kScenario, "--out", out.string(), "--domain", domain, "--transport", GetParam(),
                  "--lookahead", "off"},
                 dir_ / "launch.out");
    ProcessWatch watch(launch.pid());
    launch_code = launch.wait(kLaunchBudget);
    if (!launch_code) launch.kill_group();
    watch.stop();
    seen_last = watch.seen();
    for (const auto& [name, pids] : seen_last) pids_[name + "#" + std::to_string(attempt)] = pids;
    // Both ways: the world rejected the rogue's samples, and the rogue heard the world (its
    // replies to real observations, 10 MB formulas and forged world need that).
    const bool met = slurp(out / "logs" / "world.log").find("rejected decision") != std::string::npos &&
                     slurp(dir_ / "rogue.out").find("mitl-rogue: heard the world") != std::string::npos;
    if (met || launch_code != std::optional<int>(0)) break;
    std::cout << "attempt " << attempt << ": the run was over before it met the rogue; launching it again\n";
  }
  const bool rogue_lasted = !rogue.wait(0ms);
  rogue.signal(SIGTERM);
  const std::optional<int> rogue_code = rogue.wait(10s);
  // A rogue that does not end is diagnosed from its stacks, before ~Child kills it.
  const std::string rogue_stacks = rogue_code ? std::string() : mitl::testing::thread_backtraces(rogue.pid());
  const std::string launch_out = slurp(dir_ / "launch.out");
  const std::string rogue_out = slurp(dir_ / "rogue.out");

  // Nobody crashed, hung or hoarded.
  ASSERT_TRUE(launch_code) << "mitl launch did not finish within " << kLaunchBudget.count() << " s:\n" << launch_out;
  EXPECT_TRUE(rogue_lasted) << "the rogue ended before the run did:\n" << rogue_out;
  EXPECT_EQ(rogue_code, std::optional<int>(0)) << rogue_out << rogue_stacks;
  std::map<std::string, std::string> logs;
  for (const std::string name : {"world", "R0", "R1", "R2", "R3", "R4"}) {
    logs[name] = slurp(out / "logs" / (name + ".log"));
    // An uncaught exception (std::terminate) or a failed assertion inside Fast DDS (its Debian
    // build keeps them): either aborts the process, which then leaves its /dev/shm segments.
    for (const std::string crash : {"terminate called", "Assertion `"}) {
      EXPECT_EQ(logs[name].find(crash), std::string::npos)
          << name << " aborted:" << lines_with(logs[name], crash) << lines_with(logs[name], "what()");
    }
  }
  const auto rss = peak_rss(launch_out);
  EXPECT_EQ(rss.size(), 6u) << launch_out;
  for (const auto& [name, mb] : rss) EXPECT_LT(mb, kMaxPeakRssMb) << name << " peaked at " << mb << " MB";
  EXPECT_EQ(*launch_code, 0) << launch_out;

  // The run is the undisturbed one: the trace of `mitl sim`, apart from "run".
  ASSERT_TRUE(fs::exists(out / "trace.json")) << launch_out;
  const auto sim = nlohmann::json::parse(slurp(dir_ / "sim" / "trace.json"));
  const auto dds = nlohmann::json::parse(slurp(out / "trace.json"));
  for (const auto& [robot, v] : dds["verdict"].items()) EXPECT_TRUE(v["satisfied"].get<bool>()) << robot;
  mitl::testing::expect_trace_equal_apart_from_run(sim, dds);

  // Each process's pid as the world recorded it (from its Status) is its real one, not a claim
  // of the rogue (pid 0, 0xffffffff, ...).
  const auto recorded = dds["run"]["processes"];
  ASSERT_EQ(recorded.size(), 6u) << recorded.dump();
  for (auto it = recorded.begin(); it != recorded.end(); ++it) {
    const auto& seen = seen_last[it.key()];
    EXPECT_EQ(seen.size(), 1u) << it.key() << ": pids seen in /proc";
    const int pid = static_cast<int>(it->get<double>());
    EXPECT_TRUE(seen.count(pid)) << it.key() << " recorded with pid " << pid << ", its process is "
                                 << (seen.empty() ? std::string("unknown") : std::to_string(*seen.begin()));
  }

  // The garbage did arrive, and was rejected.
  EXPECT_NE(logs["world"].find("rejected decision"), std::string::npos) << logs["world"].substr(0, 2000);
  EXPECT_NE(logs["world"].find("rejected status"), std::string::npos) << logs["world"].substr(0, 2000);
  for (const std::string& r : kRobots) {
    EXPECT_NE(logs[r].find("rejected"), std::string::npos) << r << ":\n" << logs[r].substr(0, 2000);
  }
  // ... and it was all of it: every category, with the real run id too (sniffed from the run).
  const auto counts = rogue_counts(rogue_out);
  EXPECT_GT(counts.count("total") ? counts.at("total") : 0, 1000) << rogue_out;
  EXPECT_GT(counts.count("real-run") ? counts.at("real-run") : 0, 0) << "the rogue never learnt the run id: "
                                                                     << rogue_out;
  for (const std::string category : {"foreign-id", "off-grid", "bad-tick", "bad-run", "bad-enum", "oversize",
                                     "bad-string", "bad-status", "huge-formula", "raw-random", "raw-truncated",
                                     "raw-huge-length", "raw-bad-bool", "raw-bad-header", "raw-empty", "forged-world"}) {
    EXPECT_GT(counts.count(category) ? counts.at(category) : 0, 0) << category << " never written: " << rogue_out;
  }
}

INSTANTIATE_TEST_SUITE_P(Vendors, DdsRogueOver, ::testing::Values("fastdds", "cyclone"),
                         [](const auto& info) { return info.param; });

// Issue 20's replay across runs: two launches with one reused secret ($MITL_RUN_ID, which
// `mitl launch` keeps when set). From run A, mitl-rogue records every agent's claim and the
// world's first observation to every robot, with their GUID prefixes; in run B it replays them
// from participants that took those prefixes. The world pins none of the replayed claims (they
// answer run A's world nonce) and no agent follows the replayed world (its proof is over run
// A's agent nonces): run B gives `mitl sim`'s trace. The proofs before issue 20 covered only
// role, prefix and robot, the same in both runs, and this replay took over R1 and R2.
class DdsReplayOver : public DdsRogue, public ::testing::WithParamInterface<std::string> {
 protected:
  void TearDown() override {
    ::unsetenv("MITL_RUN_ID");
    DdsRogue::TearDown();
  }
  /// `mitl launch` of the case study into dir_/name beside mitl-rogue `rogue_args`; the launch's
  /// exit code (nullopt: it hung) and the rogue's output.
  std::pair<std::optional<int>, std::string> run_beside(const std::string& name, std::vector<std::string> rogue_args,
                                                        const std::string& transport) {
    std::vector<std::string> argv = {kRogue, "--scenario", kScenario, "--domain", std::to_string(domain_)};
    argv.insert(argv.end(), rogue_args.begin(), rogue_args.end());
    Child rogue(argv, dir_ / (name + ".rogue.out"));
    pids_[name + ".rogue"].insert(rogue.pid());
    std::this_thread::sleep_for(1s);
    Child launch({kCli, "launch", kScenario, "--out", (dir_ / name).string(), "--domain", std::to_string(domain_),
                  "--transport", transport, "--lookahead", "off"},
                 dir_ / (name + ".launch.out"));
    ProcessWatch watch(launch.pid());
    std::optional<int> code = launch.wait(kLaunchBudget);
    if (!code) launch.kill_group();
    watch.stop();
    for (const auto& [who, pids] : watch.seen()) pids_[name + "." + who] = pids;
    rogue.signal(SIGTERM);
    EXPECT_EQ(rogue.wait(10s), std::optional<int>(0)) << slurp(dir_ / (name + ".rogue.out"));
    return {code, slurp(dir_ / (name + ".rogue.out"))};
  }
  [[nodiscard]] std::string logs(const std::string& name) const {
    std::string all;
    for (const std::string who : {"world", "R0", "R1", "R2", "R3", "R4"}) all += slurp(dir_ / name / "logs" / (who + ".log"));
    return all;
  }
};

TEST_P(DdsReplayOver, ClaimsAndObservationsRecordedInAnotherRunOfTheSecretTakeNothingOver) {
  ASSERT_TRUE(simulate()) << slurp(dir_ / "sim.out");
  ::setenv("MITL_RUN_ID", RunSecret::generate().hex().c_str(), 1);
  const std::string file = (dir_ / "recorded.txt").string();
  // Run A, recorded, over Fast DDS whatever run B's transport: the recorder is a Fast DDS
  // participant, and across the vendors a case study over Cyclone (0.4 s) was often over before
  // the recorder's match delivered a single observation. What is recorded (samples and their
  // writers' prefixes) is the same whichever vendor wrote it. Again if nothing was heard.
  const auto recorded = [](const std::string& out, int group) {
    std::smatch m;
    return std::regex_search(out, m, std::regex("recorded (\\d+) claims and (\\d+) observations")) ? std::stoi(m[group]) : 0;
  };
  std::string record_out;
  for (int attempt = 1; attempt <= 3 && (recorded(record_out, 1) == 0 || recorded(record_out, 2) == 0); ++attempt) {
    const std::string name = "a" + std::to_string(attempt);
    const auto [code_a, out] = run_beside(name, {"--record", file, "--duration-ms", "30000"}, "fastdds");
    ASSERT_EQ(code_a, std::optional<int>(0)) << slurp(dir_ / (name + ".launch.out"));
    record_out = out;
  }
  ASSERT_GT(recorded(record_out, 1), 0) << record_out;
  ASSERT_GT(recorded(record_out, 2), 0) << record_out;

  // The premise is that the replay meets run B, which lasts 0.4-0.8 s here; between the vendors
  // the first samples of a new match may need a heartbeat (about 1 s, shared/notes/dds.md), so
  // a run may be over before the world has heard a replayed claim. Then run B again (fresh
  // processes, a fresh world nonce), every run checked. Over Cyclone about every second run was
  // over before the world heard a replayed (Fast DDS, latched) claim: up to 8 runs.
  bool claims_met = false, observations_met = false;
  for (int attempt = 1; attempt <= 8 && !(claims_met && observations_met); ++attempt) {
    SCOPED_TRACE("run B, attempt " + std::to_string(attempt));
    const std::string name = "b" + std::to_string(attempt);
    const auto [code_b, replay_out] = run_beside(name, {"--replay", file, "--duration-ms", "30000"}, GetParam());
    ASSERT_EQ(code_b, std::optional<int>(0)) << slurp(dir_ / (name + ".launch.out")) << replay_out;
    EXPECT_EQ(replay_out.find("replayed 0 claims"), std::string::npos) << replay_out;
    mitl::testing::expect_trace_equal_apart_from_run(nlohmann::json::parse(slurp(dir_ / "sim" / "trace.json")),
                                                     nlohmann::json::parse(slurp(dir_ / name / "trace.json")));
    const std::string b = logs(name);
    claims_met = claims_met || b.find("it answers another world's nonce") != std::string::npos;
    observations_met = observations_met || b.find("it does not prove it is this run's world") != std::string::npos;
  }
  // Both directions were tried and refused, and said so.
  EXPECT_TRUE(claims_met) << "the world never heard a replayed claim";
  EXPECT_TRUE(observations_met) << "no agent ever heard the replayed world";
}

INSTANTIATE_TEST_SUITE_P(Vendors, DdsReplayOver, ::testing::Values("fastdds", "cyclone", "mixed"),
                         [](const auto& info) { return info.param; });

/// The largest VmHWM (peak resident set, MB) of `pid` seen while sampling it every 100 ms until
/// `done()` holds or the process is gone.
template <class Done>
double sample_peak_mb(pid_t pid, Done done) {
  double peak = 0;
  while (!done()) {
    std::istringstream status(slurp("/proc/" + std::to_string(pid) + "/status"));
    bool alive = false;
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("VmHWM:", 0) != 0) continue;
      peak = std::max(peak, std::stod(line.substr(6)) / 1024.0);
      alive = true;
    }
    if (!alive) break;
    std::this_thread::sleep_for(100ms);
  }
  return peak;
}

// A sustained stream of 10 MB formulas on the decision topics while the world waits for its
// agents (before any run starts anyone can do that). Each one is rejected, and a reader must
// not keep what it rejected: the world's memory must not grow with the garbage it was sent.
// The world runs alone, without `mitl launch`, so that nothing else shares its memory budget.
TEST_F(DdsRogue, TenMegabyteFormulasDoNotPileUpInTheWorld) {
  const std::string domain = std::to_string(domain_);
  // With a secret, as `mitl launch` starts it (on the command line: no other user shares this test).
  Child world({MITL_DDS_WORLD, "--scenario", kScenario, "--out", (dir_ / "world").string(), "--domain", domain,
               "--wait-agents-ms", "9000", "--run-id", RunSecret::generate().hex()},
              dir_ / "world.out");
  pids_["world"].insert(world.pid());
  std::this_thread::sleep_for(500ms);
  // One every 20 ms, from writers that keep 8 in flight (the run's own writers keep 32).
  Child rogue({kRogue, "--scenario", kScenario, "--domain", domain, "--duration-ms", "8000", "--only",
               "huge-formula", "--huge-on", "dec", "--huge-every-ms", "20", "--huge-depth", "8"},
              dir_ / "rogue.out");
  pids_["rogue"].insert(rogue.pid());
  const double peak = sample_peak_mb(world.pid(), [&] { return rogue.wait(0ms).has_value(); });
  const std::optional<int> rogue_code = rogue.wait(10s);
  const std::optional<int> world_code = world.wait(20s);  // it then gives up on its agents
  std::string world_out = slurp(dir_ / "world.out");
  if (!world_code) world_out += "\nits threads:\n" + mitl::testing::thread_backtraces(world.pid());
  const std::string rogue_out = slurp(dir_ / "rogue.out");

  EXPECT_EQ(rogue_code, std::optional<int>(0)) << rogue_out;
  const auto counts = rogue_counts(rogue_out);
  const long huge = counts.count("huge-formula") ? counts.at("huge-formula") : 0;
  // The world's peak is bounded by what is in flight at once (the rogue's writers keep 8
  // samples in flight, each reassembled and decoded before it is rejected) plus its ~25 MB
  // base, not by the volume sent: on a 2-core VM 130-160 MB while 0.3-1.3 GB arrive (the rogue
  // is paced by the world's reader, so a loaded machine sends less). A world that kept what it
  // rejected would peak above its base plus everything that arrived; so the volume must exceed
  // the peak's growth over the base by a margin, and be large enough to mean something.
  constexpr double kFloodPeakRssMb = 256;
  constexpr double kBaseRssMb = 25;
  EXPECT_GE(huge, 20) << rogue_out;
  EXPECT_GT(static_cast<double>(huge) * 10, (peak - kBaseRssMb) + 64)
      << "the world grew by " << peak - kBaseRssMb << " MB while " << huge * 10 << " MB arrived:\n" << rogue_out;
  ASSERT_TRUE(world_code) << "the world did not end:\n" << world_out;
  EXPECT_EQ(*world_code, 1) << "no agent ever joined, so every mission fails; anything else is a crash:\n"
                            << world_out;
  EXPECT_LT(peak, kFloodPeakRssMb) << "the world peaked at " << peak << " MB after " << huge
                                   << " rejected 10 MB decisions";
  EXPECT_NE(world_out.find("rejected"), std::string::npos) << world_out.substr(0, 2000);
}

// A participant that writes on an agent's observation topic and leaves before any world has
// spoken is not the world: the agent, started for a run, must keep waiting for its world (here
// until its startup timeout) rather than conclude "the world went away".
TEST_F(DdsRogue, RogueLeavingBeforeTheWorldDoesNotEndAnAgent) {
  const std::string domain = std::to_string(domain_);
  // Exit codes of mitl_dds_echo_agent: 4 world lost, 5 no observation in time.
  Child agent({MITL_DDS_ECHO_AGENT, "--robot", "R1", "--roster", "R0,R1,R2,R3,R4", "--domain", domain, "--rows",
               "20", "--cols", "20", "--run-id", RunSecret::generate().hex(), "--timeout-ms", "5000"},
              dir_ / "agent.out");
  pids_["agent"].insert(agent.pid());
  std::this_thread::sleep_for(300ms);
  Child rogue({kRogue, "--scenario", kScenario, "--domain", domain, "--duration-ms", "1500"}, dir_ / "rogue.out");
  pids_["rogue"].insert(rogue.pid());
  EXPECT_EQ(rogue.wait(10s), std::optional<int>(0)) << slurp(dir_ / "rogue.out");
  const std::optional<int> code = agent.wait(10s);
  const std::string out = slurp(dir_ / "agent.out");
  ASSERT_TRUE(code) << out;
  EXPECT_EQ(*code, 5) << "the agent should have waited for its world until its startup timeout:\n"
                      << lines_with(out, "world") << lines_with(out, "no observation");
  EXPECT_NE(out.find("rejected"), std::string::npos) << out.substr(0, 2000);
}

// A participant that reads a robot's observation topic and then stalls (SIGSTOP: it neither
// acknowledges nor leaves) is not that robot: the world must end the run on time and blame no
// robot for it. The world takes the end as seen when each agent it follows says it is exiting,
// not when every matched reader has acknowledged (the stalled one never does).
TEST_F(DdsRogue, AStalledUnrelatedReaderNeitherDelaysTheEndNorIsBlamedOnARobot) {
  ASSERT_TRUE(simulate()) << slurp(dir_ / "sim.out");
  const std::string domain = std::to_string(domain_);
  // An agent for R1 with a secret of its own: it reads R1's observations, rejects them (the
  // world cannot prove itself to it) and is never followed by the world.
  Child reader({MITL_DDS_ECHO_AGENT, "--robot", "R1", "--roster", "R0,R1,R2,R3,R4", "--domain", domain, "--rows",
                "20", "--cols", "20", "--run-id", RunSecret::generate().hex(), "--timeout-ms", "4000"},
               dir_ / "reader.out");
  pids_["reader"].insert(reader.pid());
  const fs::path out = dir_ / "run";
  std::optional<int> launch_code;
  bool stalled = false;
  {
    // --lookahead off: the run must go on while the reader is stalled (781 rounds, not 39).
    Child launch({kCli, "launch", kScenario, "--out", out.string(), "--domain", domain, "--lookahead", "off"},
                 dir_ / "launch.out");
    ProcessWatch watch(launch.pid());
    // Stall the reader as soon as it has heard the world (it then is a matched reader of R1's
    // observation topic), while the run goes on.
    for (int i = 0; i < 4000 && !stalled && !launch.wait(0ms); ++i) {
      if (slurp(dir_ / "reader.out").find("rejected") != std::string::npos) {
        reader.signal(SIGSTOP);
        stalled = true;
      }
      std::this_thread::sleep_for(1ms);
    }
    launch_code = launch.wait(kLaunchBudget);
    if (!launch_code) launch.kill_group();
    watch.stop();
    pids_.insert(watch.seen().begin(), watch.seen().end());
  }
  // Woken, it ends by itself (no world it can follow within its start-up time: exit 5) and
  // cleans up after itself.
  reader.signal(SIGCONT);
  EXPECT_EQ(reader.wait(10s), std::optional<int>(5)) << slurp(dir_ / "reader.out");
  ASSERT_TRUE(stalled) << "the reader never heard the world:\n" << slurp(dir_ / "reader.out");
  ASSERT_TRUE(launch_code) << slurp(dir_ / "launch.out");
  EXPECT_EQ(*launch_code, 0) << slurp(dir_ / "launch.out");
  const std::string world_log = slurp(out / "logs" / "world.log");
  EXPECT_EQ(world_log.find("not acknowledged"), std::string::npos) << lines_with(world_log, "not acknowledged");
  const auto sim = nlohmann::json::parse(slurp(dir_ / "sim" / "trace.json"));
  const auto dds = nlohmann::json::parse(slurp(out / "trace.json"));
  mitl::testing::expect_trace_equal_apart_from_run(sim, dds);
}

// The run's processes authenticate each other (PKI-DH), may use only their topics of the relay
// pattern (signed permissions) and encrypt their data: a participant without a certificate of
// the run's CA is not even matched, so nothing it writes reaches a reader, which is stronger
// than every sample being read and rejected.
//
// The run's processes use deploy/dds/security/secure_local.xml (UDP on 127.0.0.1, discovery by
// unicast only). With the built-in transports secure launches stall now and then: one robot's
// handshake with the world never completes and the world drops it after 30 s ("agents not
// ready"). The cause is a data race in Fast DDS 2.9.1, fixed in 2.9.2 (eProsima/Fast-DDS PR
// #3362): SecurityManager::match_builtin_endpoints fills one shared temporary proxy without a
// lock; SPDP arrives on several receive threads (UDP multicast, UDP unicast, shared memory), and
// when two discoveries overlap, one remote's stateless (handshake) reader or writer is never
// matched, so every message of that pair's handshake, resent each second, is dropped. The
// profile leaves one receive thread for all discovery and handshake traffic.
// Measured 2026-12-16 (2 cores, load 3-12), stalled launches: built-in transports 14 of 162
// back-to-back on one domain and 2 of 40 on fresh domains, this test 3 of 32 runs; udp_only.xml
// 1 of 30; with the profile 0 of 82 back-to-back, 0 of 40 on fresh domains, this test 0 of 60.
TEST_F(DdsRogue, SecureRunShutsTheRogueOut) {
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) GTEST_SKIP() << "openssl not installed";
  const fs::path pki = dir_ / "pki";
  ASSERT_TRUE(make_pki(pki, kScenario)) << slurp(dir_ / "pki.out");
  ASSERT_TRUE(simulate()) << slurp(dir_ / "sim.out");

  const std::string domain = std::to_string(domain_);
  auto rogue_process = start_rogue("11", "1");
  Child& rogue = *rogue_process;
  const fs::path out = dir_ / "run";
  std::optional<int> launch_code;
  {
    Child launch({kCli, "launch", kScenario, "--out", out.string(), "--domain", domain, "--security", pki.string(),
                  "--profile", kSecureProfile},
                 dir_ / "launch.out");
    ProcessWatch watch(launch.pid());
    // Past the world's 30 s wait for its agents: when a discovery stalls (see the test's
    // comment), the world's log names the robot it gave up on.
    launch_code = launch.wait(45s);
    if (!launch_code) launch.kill_group();
    watch.stop();
    pids_.insert(watch.seen().begin(), watch.seen().end());
  }
  rogue.signal(SIGTERM);
  EXPECT_EQ(rogue.wait(10s), std::optional<int>(0)) << slurp(dir_ / "rogue.out");
  const std::string launch_out = slurp(dir_ / "launch.out");
  ASSERT_EQ(launch_code, std::optional<int>(0)) << launch_out;
  const auto sim = nlohmann::json::parse(slurp(dir_ / "sim" / "trace.json"));
  const auto dds = nlohmann::json::parse(slurp(out / "trace.json"));
  mitl::testing::expect_trace_equal_apart_from_run(sim, dds);
  // The rogue wrote, and none of it arrived: no process had anything to reject.
  const auto counts = rogue_counts(slurp(dir_ / "rogue.out"));
  EXPECT_GT(counts.count("total") ? counts.at("total") : 0, 100) << slurp(dir_ / "rogue.out");
  for (const std::string name : {"world", "R0", "R1", "R2", "R3", "R4"}) {
    const std::string log = slurp(out / "logs" / (name + ".log"));
    EXPECT_EQ(log.find("rejected"), std::string::npos) << name << ":" << lines_with(log, "rejected");
  }
}

// The permissions are the relay pattern: a process that holds R2's certificate and permissions
// but runs as R1 may not create R1's endpoints (the access-control plugin refuses them), so it
// cannot take part as R1.
TEST_F(DdsRogue, AnIdentityMayUseOnlyItsOwnTopics) {
  if (std::system("command -v openssl >/dev/null 2>&1") != 0) GTEST_SKIP() << "openssl not installed";
  const fs::path pki = dir_ / "pki";
  ASSERT_TRUE(make_pki(pki, "world R1 R2")) << slurp(dir_ / "pki.out");
  for (const std::string leaf : {".cert.pem", ".key.pem", ".permissions.p7s"}) {
    fs::copy_file(pki / ("R2" + leaf), pki / ("R1" + leaf), fs::copy_options::overwrite_existing);
  }
  // With a run secret, as if it had stolen one: access control stops it before any proof counts.
  Child impostor({std::string(MITL_BINARY_DIR) + "/agents/mitl-heavy", "--scenario", kScenario, "--robot", "R1",
                  "--domain", std::to_string(domain_), "--security", pki.string(), "--startup-timeout-ms", "3000",
                  "--run-id", RunSecret::generate().hex()},
                 dir_ / "impostor.out");
  pids_["impostor"].insert(impostor.pid());
  const std::optional<int> code = impostor.wait(15s);
  const std::string out = slurp(dir_ / "impostor.out");
  ASSERT_TRUE(code) << out;
  EXPECT_EQ(*code, 70) << out;
  EXPECT_NE(out.find("cannot create the endpoints of robot R1"), std::string::npos) << out;
  EXPECT_NE(out.find("not found in allow rule"), std::string::npos) << out;
}

}  // namespace
