// Several hosts on one machine, made by `mitl launch --hosts deploy/hosts/three_hosts.yaml`: the
// world arbiter, R0+R1, and R2..R4 each in a network namespace of their own, joined by veth
// pairs through a Linux bridge, every process on the UDPv4-only profile (the namespaces are
// tools/netns_hosts.cpp's; this test builds none itself). Without faults the trace must equal the
// single-process one, every process must exit 0 and the traffic must really have crossed the
// (virtual) network; with a partition the cut-off robots must be dropped and exit by
// themselves; with packet loss the run must still complete with a consistent trace. Nothing may
// be left behind: namespaces, links, processes, /dev/shm segments. Needs root, iproute2 and (for
// the faults) nftables; skipped otherwise.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mitl/trace/trace.hpp"
#include "support/shell.hpp"
#include "support/shm_segments.hpp"
#include "support/trace_compare.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kCli = MITL_CLI;
const std::string kScenario = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml";
const std::string kHostsFile = std::string(MITL_SOURCE_DIR) + "/deploy/hosts/three_hosts.yaml";

/// deploy/hosts/three_hosts.yaml: the world alone, the agile robot with one heavy robot, the
/// other heavy robots together. Processes that share a host still talk over UDP (the profile
/// has no shared memory), across hosts only through the bridge.
const std::map<std::string, std::string> kHostOf = {{"world", "a"}, {"R0", "b"}, {"R1", "b"},
                                                    {"R2", "c"},    {"R3", "c"}, {"R4", "c"}};
const std::vector<std::string> kHosts = {"a", "b", "c"};
const std::string kSubnet = "10.77.0.0/24";

using Result = mitl::testing::CommandResult;
/// Runs `cmd` with /bin/sh; stdout and stderr together.
Result sh(const std::string& cmd) { return mitl::testing::run_shell(cmd); }

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) out.push_back(l);
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return {std::istreambuf_iterator<char>(f), {}};
}

nlohmann::json load(const fs::path& p) { return nlohmann::json::parse(slurp(p)); }

std::string tail(const fs::path& p, std::size_t n = 3000) {
  const std::string text = slurp(p);
  return text.size() > n ? "..." + text.substr(text.size() - n) : text;
}

/// Inode of a network namespace file (/proc/<pid>/ns/net, /run/netns/<name>); 0 when unreadable.
ino_t netns_inode(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 ? st.st_ino : 0;
}

using mitl::testing::new_port_segments;
using mitl::testing::shm_segments;

/// The namespace names of `ip netns list` ("name (id: 3)" -> "name").
std::set<std::string> netns_names() {
  std::set<std::string> out;
  for (const auto& l : lines(sh("ip netns list").output)) out.insert(l.substr(0, l.find(' ')));
  return out;
}

/// The link names of namespace `ns` (this one when empty): "5: eth0@if3: <...>" -> "eth0".
std::vector<std::string> link_names(const std::string& ns = "") {
  std::vector<std::string> out;
  for (const auto& l : lines(sh("ip " + (ns.empty() ? "" : "-n " + ns + " ") + "-o link show").output)) {
    const auto b = l.find(": ");
    if (b == std::string::npos) continue;
    const auto e = l.find_first_of("@:", b + 2);
    out.push_back(l.substr(b + 2, e - b - 2));
  }
  return out;
}

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

/// One `mitl launch --hosts` running in the background, its output to a file, watched while it
/// runs: which of the run's processes were seen in which namespace (`ip netns pids`), and the
/// world's host's links and routes. Stopped with the test: PR_SET_PDEATHSIG sends it SIGTERM,
/// on which it kills its processes and deletes its namespaces.
class Launch {
 public:
  Launch() = default;
  Launch(const Launch&) = delete;
  Launch& operator=(const Launch&) = delete;
  ~Launch() { stop(); }

  /// Starts `mitl launch` with `args` (/bin/sh words). Returns "" or why it could not.
  std::string start(const std::string& args, const fs::path& output) {
    output_ = output;
    const int fd = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return "cannot create " + output.string();
    const std::string cmd = "exec " + kCli + " launch " + args;
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      // SIGTERM, not SIGKILL: a launch told so kills its processes and deletes its namespaces.
      ::prctl(PR_SET_PDEATHSIG, SIGTERM);
      if (::getppid() != parent) ::_exit(127);
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    ::close(fd);
    return pid_ > 0 ? "" : "fork failed";
  }

  /// Waits for the launch to end (true) or the deadline / a signal (false), watching the
  /// namespaces it announces ("host a (10.77.0.1/24, netns mitlh123-a): world").
  bool wait(Clock::time_point deadline) {
    while (!code_) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        break;
      }
      if (Clock::now() >= deadline || g_signal != 0) return false;
      watch();
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    output_text_ = slurp(output_);
    return true;
  }

  void stop() {
    if (pid_ <= 0 || code_) return;
    ::kill(pid_, SIGTERM);  // the launch kills its processes and deletes its network
    for (int i = 0; i < 200 && !code_; ++i) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) code_ = 128;
      else std::this_thread::sleep_for(std::chrono::milliseconds(25));
    }
    if (!code_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
      code_ = 137;
    }
  }

  /// SIGKILL for the launcher alone, as the OOM killer or `kill -9` would: it cleans up nothing.
  void kill_hard() {
    if (pid_ <= 0 || code_) return;
    ::kill(pid_, SIGKILL);
    ::waitpid(pid_, nullptr, 0);
    code_ = 137;
    output_text_ = slurp(output_);
  }

  [[nodiscard]] int code() const { return code_.value_or(-1); }
  [[nodiscard]] const std::string& output() const { return output_text_; }
  /// host -> its namespace, as the launch announced them.
  [[nodiscard]] const std::map<std::string, std::string>& netns() const { return netns_; }
  /// pid -> inode of the namespace it was seen in.
  [[nodiscard]] const std::map<long, ino_t>& seen() const { return seen_; }
  [[nodiscard]] const std::map<std::string, ino_t>& netns_inodes() const { return inodes_; }
  [[nodiscard]] const std::vector<std::string>& world_links() const { return world_links_; }
  [[nodiscard]] const std::vector<std::string>& world_routes() const { return world_routes_; }

 private:
  void watch() {
    if (netns_.size() < kHosts.size()) {
      for (const auto& l : lines(slurp(output_))) {
        const auto p = l.find(", netns ");
        if (l.rfind("host ", 0) != 0 || p == std::string::npos) continue;
        const std::string host = l.substr(5, l.find(' ', 5) - 5);
        const std::string ns = l.substr(p + 8, l.find(')', p) - p - 8);
        netns_[host] = ns;
        inodes_[host] = netns_inode("/run/netns/" + ns);
      }
    }
    for (const auto& [host, ns] : netns_) {
      const Result r = sh("ip netns pids " + ns);
      if (r.code != 0) continue;
      for (const auto& l : lines(r.output)) seen_.emplace(std::stol(l), inodes_[host]);
      if (host == kHostOf.at("world") && world_links_.empty()) {
        world_links_ = link_names(ns);
        world_routes_ = lines(sh("ip -n " + ns + " -4 -o route show").output);
      }
    }
  }

  pid_t pid_ = -1;
  std::optional<int> code_;
  fs::path output_;
  std::string output_text_;
  std::map<std::string, std::string> netns_;
  std::map<std::string, ino_t> inodes_;
  std::map<long, ino_t> seen_;
  std::vector<std::string> world_links_, world_routes_;
};

/// "exit codes: R0 0 R1 0 ..." of the launch's output -> {process: code}.
std::map<std::string, int> exit_codes(const std::string& output) {
  std::map<std::string, int> out;
  for (const auto& l : lines(output)) {
    if (l.rfind("exit codes:", 0) != 0) continue;
    std::istringstream in(l.substr(11));
    for (std::string name; in >> name;) in >> out[name];
  }
  return out;
}

/// The number after `prefix` in the first line of `output` that starts with it; -1 when none.
long number_after(const std::string& output, const std::string& prefix) {
  for (const auto& l : lines(output))
    if (l.rfind(prefix, 0) == 0) return std::atol(l.c_str() + prefix.size());
  return -1;
}

class Netns : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root: creates network namespaces, veth pairs and a bridge";
    if (sh("ip -V").code != 0) GTEST_SKIP() << "needs the `ip` command (Debian package iproute2)";
    // Ctrl-C or ctest's SIGTERM must not skip the cleanup: the handler only records the signal,
    // the run stops waiting, TearDown stops the launch (which deletes its network) and re-raises.
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    ::sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
    handlers_ = true;
    char tmpl[] = "/tmp/mitl-netns-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    shm_before_ = shm_segments();
    const auto l = link_names();
    links_before_ = {l.begin(), l.end()};
  }

  void TearDown() override {
    if (!handlers_) return;
    launch_.stop();
    // No namespace of the run, no link in this namespace that was not here before (the launch
    // makes its veth pairs inside its own namespaces: none should ever appear here).
    const auto names = netns_names();
    for (const auto& [host, ns] : launch_.netns()) EXPECT_EQ(names.count(ns), 0u) << "namespace " << ns << " left behind";
    if (const auto s = launch_.netns().find("a"); s != launch_.netns().end()) {
      const std::string sw = s->second.substr(0, s->second.rfind('-')) + "sw";  // mitlh<pid>sw
      EXPECT_EQ(names.count(sw), 0u) << "switch namespace " << sw << " left behind";
    }
    for (const auto& l : link_names())
      if (!links_before_.count(l) && l.rfind("mitl", 0) != 0)  // mitl<pid>...: by-hand veths of other tools
        ADD_FAILURE() << "link " << l << " appeared in this namespace";
    // No process of the run may outlive it.
    for (const auto& [pid, inode] : launch_.seen())
      EXPECT_NE(::kill(static_cast<pid_t>(pid), 0), 0) << "pid " << pid << " outlived the run";
    // UDP only: the run must not have left shared-memory ports of its domain (7400 + 250 d ...).
    for (const auto& name : new_port_segments(shm_before_, domain_)) ADD_FAILURE() << name << " left in /dev/shm";
    if (HasFailure()) std::cerr << "netns_test: logs kept in " << dir_ << "\n";
    else fs::remove_all(dir_);
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
    if (g_signal != 0) ::raise(g_signal);
  }

  /// `mitl sim` of the case study (with `extra`), its trace.
  nlohmann::json simulate(const std::string& extra = "") {
    const Result sim = sh(kCli + " sim " + kScenario + " --out " + (dir_ / "sim").string() + " " + extra);
    EXPECT_EQ(sim.code, 0) << sim.output;
    return load(dir_ / "sim" / "trace.json");
  }

  /// Runs `mitl launch --hosts three_hosts.yaml` with `extra` into DIR/dds and waits at most
  /// `limit`. Returns false when it did not finish, or (with skip_ set) when the machine cannot
  /// make namespaces.
  bool run(const std::string& extra, std::chrono::seconds limit) {
    const auto start = Clock::now();
    out_ = dir_ / "dds";
    const std::string err = launch_.start(kScenario + " --out " + out_.string() + " --hosts " + kHostsFile +
                                              " --domain " + std::to_string(domain_) + " " + extra,
                                          dir_ / "launch.out");
    EXPECT_EQ(err, "");
    const bool finished = launch_.wait(start + limit);
    EXPECT_EQ(g_signal, 0) << "interrupted";
    EXPECT_TRUE(finished) << "the launch did not finish within " << limit.count() << " s\n"
                          << slurp(dir_ / "launch.out") << logs();
    if (finished && launch_.code() == 2 && launch_.output().find("Operation not permitted") != std::string::npos) {
      skip_ = "root here lacks CAP_SYS_ADMIN/CAP_NET_ADMIN (an unprivileged container?): " + launch_.output();
      return false;
    }
    std::cout << "launch " << extra << ": exit " << launch_.code() << ", "
              << std::chrono::duration<double>(Clock::now() - start).count() << " s\n";
    return finished;
  }

  std::string logs() const {
    std::string out;
    for (const auto& [p, host] : kHostOf) out += "--- " + p + " (host " + host + ")\n" + tail(out_ / "logs" / (p + ".log"));
    return out;
  }

  /// Each process of the run was seen in its host's namespace, and the three hosts (and this
  /// test's own namespace) are distinct network stacks.
  void expect_processes_on_their_hosts(const nlohmann::json& trace) {
    std::set<ino_t> stacks{netns_inode("/proc/self/ns/net")};
    for (const auto& h : kHosts) {
      ASSERT_TRUE(launch_.netns_inodes().count(h)) << "the launch did not announce host " << h << "\n"
                                                   << launch_.output();
      EXPECT_TRUE(stacks.insert(launch_.netns_inodes().at(h)).second) << h;
    }
    const auto& procs = trace["run"]["processes"];
    ASSERT_EQ(procs.size(), kHostOf.size()) << trace["run"].dump();
    for (const auto& [name, host] : kHostOf) {
      const long pid = procs.value(name, -1L);
      const auto seen = launch_.seen().find(pid);
      ASSERT_NE(seen, launch_.seen().end()) << name << " (pid " << pid << ") was never seen in a namespace of the run";
      EXPECT_EQ(seen->second, launch_.netns_inodes().at(host)) << name << " is not in host " << host << "'s namespace";
    }
  }

  /// Every rule of check_trace() holds.
  static void expect_consistent(const fs::path& trace) {
    const mitl::TraceProblems t = mitl::check_trace(slurp(trace));
    EXPECT_TRUE(t.problems.empty()) << t.problems.size() << " problems, first: " << t.problems.front();
  }

  /// The robots the trace's drop events name, each of which must have a reason.
  static std::set<std::string> dropped(const nlohmann::json& trace) {
    std::set<std::string> out;
    for (const auto& e : trace["events"])
      if (e["type"] == "drop") {
        EXPECT_FALSE(e.value("reason", "").empty()) << e.dump();
        out.insert(e["robot"].get<std::string>());
      }
    return out;
  }

  /// Domains 70-79 are this test's; inside private namespaces no other run can hear it anyway.
  const int domain_ = 70 + ::getpid() % 10;
  std::string skip_;
  Launch launch_;
  fs::path dir_, out_;
  std::set<std::string> shm_before_, links_before_;
  bool handlers_ = false;
  struct sigaction old_int_ {}, old_term_ {};
};

/// Runs the launch (Netns::run); returns from the test when it did not finish or cannot run here.
#define RUN_OR_SKIP(args, limit_s)                   \
  if (!run(args, std::chrono::seconds(limit_s))) {   \
    if (!skip_.empty()) GTEST_SKIP() << skip_;       \
    return;                                          \
  }

TEST_F(Netns, WorldAndRobotsOnThreeHostsGiveTheSingleProcessTrace) {
  const auto expected = simulate();
  // Mixed vendors: the world and R1, R3 on Fast DDS (udp_only.xml), R0, R2, R4 on Cyclone DDS
  // (cyclone_hosts.xml), both from the hosts file. Well inside ctest's 60 s: the world gives up
  // on absent agents after 30 s, agents after 20 s.
  RUN_OR_SKIP("--transport mixed", 45);
  ASSERT_EQ(launch_.code(), 0) << launch_.output() << logs();
  for (const auto& [name, code] : exit_codes(launch_.output())) EXPECT_EQ(code, 0) << name << "\n" << logs();
  EXPECT_EQ(exit_codes(launch_.output()).size(), kHostOf.size()) << launch_.output();

  ASSERT_TRUE(fs::exists(out_ / "trace.json")) << logs();
  const auto trace = load(out_ / "trace.json");
  expect_processes_on_their_hosts(trace);
  EXPECT_EQ(trace["run"]["transport"], "fastdds");
  EXPECT_TRUE(trace["run"]["dropped"].empty()) << trace["run"].dump();
  for (const auto& [p, host] : kHostOf) {
    const std::string vendor = p == "world" || std::stoi(p.substr(1)) % 2 == 1 ? "fastdds" : "cyclone";
    EXPECT_EQ(trace["run"]["vendors"].value(p, ""), vendor) << p;
  }
  mitl::testing::expect_trace_equal_apart_from_run(expected, trace);
  EXPECT_FALSE(trace["verdict"].empty());
  for (const auto& [robot, v] : trace["verdict"].items()) EXPECT_TRUE(v["satisfied"].get<bool>()) << robot;

  // The traffic crossed the bridge. The world's host has only lo and eth0 and a route to the
  // bridge subnet only; per round each robot asked receives an observation and sends a
  // decision (run.asked counts them per robot; lookahead skips the quiet ones), so each host's
  // eth0 carried at least that many packets each way for the robots on it (the launch prints
  // the counters before it deletes the namespaces).
  EXPECT_EQ(launch_.world_links(), (std::vector<std::string>{"lo", "eth0"}));
  ASSERT_EQ(launch_.world_routes().size(), 1u);
  EXPECT_EQ(launch_.world_routes()[0].rfind(kSubnet + " dev eth0 ", 0), 0u) << launch_.world_routes()[0];
  const auto& asked = trace["run"]["asked"];
  ASSERT_EQ(asked.size(), kHostOf.size() - 1) << trace["run"].dump();
  for (const auto& h : kHosts) {
    long needed = 0;
    for (const auto& [name, host] : kHostOf) {
      if (name == "world" || !asked.contains(name)) continue;
      if (h == kHostOf.at("world") || host == h) needed += asked[name].get<long>();
    }
    ASSERT_GT(needed, 0) << "host " << h;
    const std::string prefix = "host " + h + " eth0: rx ";
    const long rx = number_after(launch_.output(), prefix);
    const auto at = launch_.output().find(prefix);
    ASSERT_NE(at, std::string::npos) << launch_.output();
    const long tx = std::atol(launch_.output().c_str() + launch_.output().find(" tx ", at) + 4);
    EXPECT_GE(rx, needed) << "host " << h << " eth0 received";
    EXPECT_GE(tx, needed) << "host " << h << " eth0 sent";
    std::cout << "host " << h << ": eth0 rx " << rx << " tx " << tx << " packets (>= " << needed << " needed)\n";
  }
  std::cout << "run: discovery " << trace["run"]["discovery_s"] << " s, wall " << trace["run"]["wall_s"]
            << " s, round median " << trace["run"]["round_us_median"] << " us\n";
}

// Host c (R2, R3, R4) is cut off from the others at time 5 (tick 55 of 781) for 4 s. Rounds are
// rare with lookahead (39 for the whole case study), so a partition could fall between two
// rounds and go unnoticed; `mitl launch` therefore asks the robots a partition cuts off every
// tick from the fault's tick on (--lockstep-from, as for kill and stall), which makes their drop
// certain whatever the timing: from tick 55 every tick is a round that waits for them, the first
// one after the nftables rules are in misses its 2 s deadline. (`--lookahead off` would give the
// same, at 781 rounds for the whole run.) 4 s is twice the deadline and the participant lease.
// A launcher killed with SIGKILL cannot clean up. Its reaper (netns_hosts.hpp) deletes the run's
// namespaces as soon as it is gone, and the run's processes die with it (their parent-death
// signal, process_group.cpp): without the switch's namespace they could not reach each other,
// and would wait out their start-up timeouts (30 s world, 60 s agents) in the dark.
TEST_F(Netns, LauncherKilledWithSigkillLeavesNoNamespaceBehind) {
  out_ = dir_ / "dds";
  ASSERT_EQ(launch_.start(kScenario + " --out " + out_.string() + " --hosts " + kHostsFile + " --domain " +
                              std::to_string(domain_) + " --lookahead off",
                          dir_ / "launch.out"),
            "");
  // Until a process of the run is seen inside its host's namespace (every 50 ms).
  const auto until = Clock::now() + std::chrono::seconds(30);
  while (launch_.seen().empty() && Clock::now() < until && !launch_.wait(Clock::now() + std::chrono::milliseconds(60))) {
  }
  if (launch_.code() == 2 && launch_.output().find("Operation not permitted") != std::string::npos)
    GTEST_SKIP() << "root here lacks CAP_SYS_ADMIN/CAP_NET_ADMIN: " << launch_.output();
  ASSERT_EQ(launch_.code(), -1) << "the launch ended before it could be killed:\n" << launch_.output();
  ASSERT_FALSE(launch_.seen().empty()) << "no process of the run was seen in a host's namespace";
  ASSERT_EQ(launch_.netns().size(), kHosts.size());
  std::set<std::string> ours;
  for (const auto& [host, ns] : launch_.netns()) ours.insert(ns);
  ours.insert(launch_.netns().at("a").substr(0, launch_.netns().at("a").rfind('-')) + "sw");
  launch_.kill_hard();
  const auto killed = Clock::now();
  auto left = [&] {
    std::set<std::string> out;
    for (const auto& n : netns_names())
      if (ours.count(n)) out.insert(n);
    return out;
  };
  while (!left().empty() && Clock::now() - killed < std::chrono::seconds(5))
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_TRUE(left().empty()) << left().size() << " namespaces of the killed launcher left, e.g. " << *left().begin();
  std::cout << "namespaces gone "
            << std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - killed).count()
            << " ms after the SIGKILL\n";
  // Its processes are gone at once (TearDown checks each; init reaps them asynchronously).
  for (const auto& [pid, inode] : launch_.seen()) {
    for (int i = 0; i < 250 && ::kill(static_cast<pid_t>(pid), 0) == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    EXPECT_NE(::kill(static_cast<pid_t>(pid), 0), 0) << "pid " << pid << " outlived its launcher by 5 s";
  }
}

/// The network faults over each vendor: every process on Fast DDS, or every one on Cyclone.
class NetnsOver : public Netns, public ::testing::WithParamInterface<std::string> {
 protected:
  /// Every process of the run was on the vendor under test.
  void expect_vendor(const nlohmann::json& trace) const {
    for (const auto& [p, host] : kHostOf) EXPECT_EQ(trace["run"]["vendors"].value(p, ""), GetParam()) << p;
  }
};

TEST_P(NetnsOver, PartitionedHostIsDroppedAndItsRobotsExitByThemselves) {
  if (sh("nft --version").code != 0) GTEST_SKIP() << "needs nftables (Debian package nftables)";
  const auto start = Clock::now();
  RUN_OR_SKIP("--transport " + GetParam() + " --fault partition:c@5:4", 45);
  EXPECT_EQ(launch_.code(), 1) << launch_.output();  // R2..R4 are gone: their missions cannot hold
  ASSERT_TRUE(fs::exists(out_ / "trace.json")) << launch_.output() << logs();
  const auto trace = load(out_ / "trace.json");
  expect_processes_on_their_hosts(trace);
  expect_vendor(trace);
  expect_consistent(out_ / "trace.json");
  // Exactly the robots on host c, each for a missed deadline, at or after the fault's tick.
  EXPECT_EQ(dropped(trace), (std::set<std::string>{"R2", "R3", "R4"})) << launch_.output();
  for (const auto& e : trace["events"])
    if (e["type"] == "drop") {
      EXPECT_EQ(e["reason"], "missed deadline") << e.dump();
      EXPECT_GE(e["tick"].get<long>(), 55) << e.dump();
    }
  for (const char* r : {"R2", "R3", "R4"}) EXPECT_FALSE(trace["verdict"][r]["satisfied"].get<bool>()) << r;
  EXPECT_NE(launch_.output().find("fault: cut host c off"), std::string::npos) << launch_.output();
  EXPECT_NE(launch_.output().find("fault: reconnected host c"), std::string::npos) << launch_.output();
  EXPECT_GT(number_after(launch_.output(), "fault: reconnected host c ("), 0) << "the partition dropped no packet";
  // The others ran to the end; the cut-off ones learnt that they were out (dropped, or the
  // world gone) and exited by themselves, none killed.
  const auto codes = exit_codes(launch_.output());
  for (const char* ok : {"world", "R0", "R1"}) EXPECT_EQ(codes.count(ok) ? codes.at(ok) : -1, ok == std::string("world") ? 1 : 0) << ok;
  for (const char* r : {"R2", "R3", "R4"}) {
    const int code = codes.count(r) ? codes.at(r) : -1;
    EXPECT_TRUE(code == 4 || code == 5) << r << " exited with " << code << " (4 dropped, 5 world gone)";
    const std::string text = slurp(out_ / "logs" / (std::string(r) + ".log"));
    const bool told = text.find("dropped this robot") != std::string::npos ||
                      text.find("the run ended") != std::string::npos ||
                      text.find("the world disappeared") != std::string::npos;
    EXPECT_TRUE(told) << r << " must notice it is out of the run: " << text;
    EXPECT_NE(text.find("exiting"), std::string::npos) << r << " must exit by itself: " << text;
  }
  // The launch waited for the partition to end (4 s after it began), and no longer than needed.
  EXPECT_GE(std::chrono::duration<double>(Clock::now() - start).count(), 4.0);
}

// 5% of the packets in and out of hosts b and c (R0..R4: every robot) dropped for the whole run.
// Reliable QoS repairs the losses (Fast DDS: heartbeats every 100 ms against a 2 s deadline), so
// the run completes; whether some robot still misses a deadline depends on the draws and the
// machine's load, so what is asserted is what is exact either way: the run ends within bounds,
// its trace obeys every rule, a drop (if any) has its reason, without one the trace is `mitl sim`'s.
TEST_P(NetnsOver, PacketLossIsRepairedAndTheRunCompletes) {
  if (sh("nft --version").code != 0) GTEST_SKIP() << "needs nftables (Debian package nftables)";
  const auto expected = simulate();
  RUN_OR_SKIP("--transport " + GetParam() + " --fault netloss:b:0.05 --fault netloss:c:0.05", 45);
  ASSERT_TRUE(launch_.code() == 0 || launch_.code() == 1) << launch_.output() << logs();
  ASSERT_TRUE(fs::exists(out_ / "trace.json")) << launch_.output() << logs();
  const auto trace = load(out_ / "trace.json");
  expect_processes_on_their_hosts(trace);
  expect_vendor(trace);
  expect_consistent(out_ / "trace.json");
  const auto gone = dropped(trace);
  if (gone.empty()) {
    EXPECT_EQ(launch_.code(), 0) << launch_.output();
    mitl::testing::expect_trace_equal_apart_from_run(expected, trace);
  } else {
    std::cout << "dropped despite the repairs:";
    for (const auto& r : gone) std::cout << " " << r;
    std::cout << "\n";
  }
  // The loss was real.
  const long lost_b = number_after(launch_.output(), "fault: host b lost ");
  const long lost_c = number_after(launch_.output(), "fault: host c lost ");
  EXPECT_GT(lost_b + lost_c, 0) << launch_.output();
  std::cout << "netloss dropped " << lost_b << " packets at host b, " << lost_c << " at host c\n";
  for (const auto& [name, code] : exit_codes(launch_.output()))
    if (name != "world" && !gone.count(name)) {
      EXPECT_EQ(code, 0) << name << "\n" << logs();
    }
}

INSTANTIATE_TEST_SUITE_P(Vendors, NetnsOver, ::testing::Values("fastdds", "cyclone"),
                         [](const auto& info) { return info.param; });

// Network faults need hosts, and a bad hosts file is bad input naming file, line and key. Both are
// found before anything is made, so these need no root.
TEST(NetnsCli, NetworkFaultsNeedHostsAndBadHostsFilesAreBadInput) {
  char tmpl[] = "/tmp/mitl-netns-cli-XXXXXX";
  const fs::path dir = ::mkdtemp(tmpl);
  Result r = sh(kCli + " launch " + kScenario + " --out " + (dir / "o").string() + " --fault partition:c@5:4");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("needs --hosts"), std::string::npos) << r.output;
  r = sh(kCli + " launch " + kScenario + " --out " + (dir / "o").string() + " --hosts " + kHostsFile +
         " --fault partition:z@5:4");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no host named 'z'"), std::string::npos) << r.output;
  r = sh(kCli + " launch " + kScenario + " --out " + (dir / "o").string() + " --hosts " + kHostsFile +
         " --fault flap:c@5:1");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("expected flap HOST@TIME:SECONDS:COUNT"), std::string::npos) << r.output;
  std::ofstream(dir / "bad.yaml") << "subnet: 10.77.0.0/24\nhosts:\n  a: {processes: [world, R0, R1, R2, R3]}\n";
  r = sh(kCli + " launch " + kScenario + " --out " + (dir / "o").string() + " --hosts " + (dir / "bad.yaml").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find((dir / "bad.yaml").string() + ":2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("robot R4"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hosts"), std::string::npos) << r.output;
  fs::remove_all(dir);
}

}  // namespace
