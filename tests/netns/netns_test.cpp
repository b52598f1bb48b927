// Several hosts on one machine: the world arbiter, R0+R1, and R2..R4 each in a network namespace
// of their own, joined by veth pairs through a Linux bridge, every process on the UDPv4-only
// profile. The trace must equal the single-process one, every process must exit 0, the traffic
// must really have crossed the (virtual) network, and nothing may be left behind.
// Needs root and iproute2 (`ip`); skipped otherwise.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "support/shell.hpp"
#include "support/shm_segments.hpp"
#include "support/trace_compare.hpp"
#include "mitl/protocol/run_secret.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kCli = MITL_CLI;
const std::string kWorld = MITL_WORLD_EXE;
const std::string kHeavy = MITL_HEAVY_EXE;
const std::string kAgile = MITL_AGILE_EXE;
const std::string kScenario = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml";
const std::string kProfile = std::string(MITL_SOURCE_DIR) + "/deploy/dds/udp_only.xml";
const std::string kCycloneConfig = std::string(MITL_SOURCE_DIR) + "/deploy/dds/cyclone_hosts.xml";

/// A mixed-vendor deployment: the world and R1, R3 on Fast DDS (udp_only.xml), R0, R2, R4 on
/// Cyclone DDS (cyclone_hosts.xml), as `mitl launch --transport mixed` splits them.
std::string vendor_of(const std::string& process) {
  if (process == "world") return "fastdds";
  return std::stoi(process.substr(1)) % 2 == 0 ? "cyclone" : "fastdds";
}

/// The DDS flags of `process` in the mixed deployment.
std::vector<std::string> dds_flags(const std::string& process) {
  if (vendor_of(process) == "cyclone") return {"--transport", "cyclone", "--cyclone-config", kCycloneConfig};
  return {"--transport", "fastdds", "--profile", kProfile};
}

/// Which namespace ("host") each process runs in: the world alone, the agile robot with one
/// heavy robot, the other heavy robots together. Processes that share a host still talk over
/// UDP (the profile has no shared memory), across hosts only through the bridge.
const std::map<std::string, std::string> kHostOf = {{"world", "a"}, {"R0", "b"}, {"R1", "b"},
                                                    {"R2", "c"},    {"R3", "c"}, {"R4", "c"}};
const std::vector<std::string> kHosts = {"a", "b", "c"};
/// The namespace holding the bridge: a switch of its own, so that the machine's own network
/// namespace (its firewall, e.g. br_netfilter with a FORWARD DROP policy, and its routes) is
/// neither touched nor in the path.
const std::string kSwitch = "sw";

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

nlohmann::json load(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

std::string tail(const fs::path& p, std::size_t n = 3000) {
  std::ifstream f(p);
  const std::string text((std::istreambuf_iterator<char>(f)), {});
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
std::vector<std::string> netns_names() {
  std::vector<std::string> out;
  for (const auto& l : lines(sh("ip netns list").output)) out.push_back(l.substr(0, l.find(' ')));
  return out;
}

/// The link names of this namespace ("5: mitl12a0@mitl12a1: <...>" -> "mitl12a0").
std::vector<std::string> link_names() {
  std::vector<std::string> out;
  for (const auto& l : lines(sh("ip -o link show").output)) {
    const auto b = l.find(": ");
    if (b == std::string::npos) continue;
    const auto e = l.find_first_of("@:", b + 2);
    out.push_back(l.substr(b + 2, e - b - 2));
  }
  return out;
}

/// Namespaces <p>a, <p>b, <p>c (the hosts) and <p>sw (the switch: bridge <p>br with one veth end
/// per host, multicast snooping off so SPDP multicast reaches every port). Host i gets
/// 10.211.X.(i+1)/24 on its end, renamed eth0, and no other route: the bridge is its only way out.
/// The veth pairs are created here as <p>a0/<p>a1 ... and then moved, so a failure half-way can
/// leave links with the prefix in this namespace; destroy() removes those too.
class VirtualHosts {
 public:
  VirtualHosts(std::string prefix, int subnet) : prefix_(std::move(prefix)), subnet_(subnet) {}
  VirtualHosts(const VirtualHosts&) = delete;
  VirtualHosts& operator=(const VirtualHosts&) = delete;
  ~VirtualHosts() { destroy(); }

  [[nodiscard]] std::string ns(const std::string& host) const { return prefix_ + host; }
  [[nodiscard]] std::string subnet() const { return "10.211." + std::to_string(subnet_) + ".0/24"; }

  /// Builds the network. Returns "" or the first failing command with its output.
  std::string create() {
    created_ = true;
    const std::string sw = ns(kSwitch), br = prefix_ + "br";
    std::vector<std::string> cmds = {"ip netns add " + sw, "ip -n " + sw + " link add " + br + " type bridge mcast_snooping 0",
                                     "ip -n " + sw + " link set " + br + " up"};
    for (std::size_t i = 0; i < kHosts.size(); ++i) {
      const std::string h = ns(kHosts[i]), end = prefix_ + kHosts[i] + "0", port = prefix_ + kHosts[i] + "1";
      const std::string addr = "10.211." + std::to_string(subnet_) + "." + std::to_string(i + 1) + "/24";
      for (const std::string& c :
           {"ip netns add " + h, "ip link add " + end + " type veth peer name " + port, "ip link set " + end + " netns " + h,
            "ip link set " + port + " netns " + sw, "ip -n " + h + " link set " + end + " name eth0",
            "ip -n " + h + " addr add " + addr + " dev eth0", "ip -n " + h + " link set lo up",
            "ip -n " + h + " link set eth0 up", "ip -n " + sw + " link set " + port + " master " + br + " up"})
        cmds.push_back(c);
    }
    for (const auto& c : cmds)
      if (Result r = sh(c); r.code != 0) return c + ": " + r.output;
    return "";
  }

  /// Deletes the namespaces (with them the bridge and the veths: deleting one end of a pair
  /// deletes the other) and any veth of ours still in this namespace. Idempotent; call it only
  /// once no process runs in the namespaces, or they outlive their names.
  void destroy() {
    if (!created_) return;
    created_ = false;
    for (const auto& n : netns_names())
      if (owned_netns(n)) (void)sh("ip netns delete " + n);
    for (const auto& l : link_names())
      if (owned_link(l)) (void)sh("ip link delete " + l);
  }

  [[nodiscard]] bool owned_netns(const std::string& name) const { return netns_of(prefix_, name); }
  [[nodiscard]] bool owned_link(const std::string& name) const { return link_of(prefix_, name); }
  /// Whether `name` is one of the namespaces / links a run with `prefix` creates.
  static bool netns_of(const std::string& prefix, const std::string& name) {
    for (const auto& h : kHosts)
      if (name == prefix + h) return true;
    return name == prefix + kSwitch;
  }
  static bool link_of(const std::string& prefix, const std::string& name) {
    if (name == prefix + "br") return true;
    for (const auto& h : kHosts)
      if (name == prefix + h + "0" || name == prefix + h + "1") return true;
    return false;
  }

 private:
  std::string prefix_;
  int subnet_;
  bool created_ = false;
};

/// Removes what an earlier run killed by SIGKILL (e.g. ctest's timeout) could not: namespaces
/// and links named mitl<pid>... whose pid no longer exists. Live runs' names are left alone.
void remove_stale_networks() {
  auto stale = [](const std::string& name) {
    if (name.rfind("mitl", 0) != 0) return false;
    std::size_t i = 4;
    while (i < name.size() && std::isdigit(static_cast<unsigned char>(name[i]))) ++i;
    if (i == 4 || i > 11) return false;
    const pid_t pid = static_cast<pid_t>(std::stol(name.substr(4, i - 4)));
    if (pid <= 0 || pid == ::getpid() || ::kill(pid, 0) == 0 || errno != ESRCH) return false;
    return VirtualHosts::netns_of(name.substr(0, i), name) || VirtualHosts::link_of(name.substr(0, i), name);
  };
  for (const auto& n : netns_names())
    if (stale(n)) (void)sh("ip netns delete " + n);
  for (const auto& l : link_names())
    if (stale(l)) (void)sh("ip link delete " + l);
}

volatile std::sig_atomic_t g_signal = 0;
extern "C" void on_signal(int sig) { g_signal = sig; }

/// One process of the run.
struct Proc {
  std::string name, exe, netns;
  pid_t pid = -1;
  std::optional<int> code;  ///< exit status, or 128 + signal
  ino_t netns_inode = 0;    ///< of /proc/<pid>/ns/net once it runs its program
  fs::path log;
};

/// The run's processes. Each one is started in a named network namespace and dies with the
/// test process (PR_SET_PDEATHSIG), so even a test killed by SIGKILL leaves none; the destructor
/// kills and reaps whatever still runs.
class Processes {
 public:
  Processes() = default;
  Processes(const Processes&) = delete;
  Processes& operator=(const Processes&) = delete;
  ~Processes() { kill_all(); }

  /// Starts argv (argv[0] an absolute path) inside /run/netns/<netns>, stdout and stderr to
  /// `log`. Returns "" or why it could not.
  std::string spawn(const std::string& name, const std::string& netns, const std::vector<std::string>& argv,
                    const fs::path& log) {
    const int nsfd = ::open(("/run/netns/" + netns).c_str(), O_RDONLY | O_CLOEXEC);
    if (nsfd < 0) return "cannot open /run/netns/" + netns;
    const int logfd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (logfd < 0) {
      ::close(nsfd);
      return "cannot create " + log.string();
    }
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid == 0) {
      // Only async-signal-safe calls between fork and exec.
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);  // the test died before prctl
      ::dup2(logfd, STDOUT_FILENO);
      ::dup2(logfd, STDERR_FILENO);
      if (::setns(nsfd, CLONE_NEWNET) != 0) {
        static const char msg[] = "netns_test: setns failed\n";
        (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
        ::_exit(127);
      }
      ::execv(args[0], args.data());
      static const char msg[] = "netns_test: exec failed\n";
      (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
      ::_exit(127);
    }
    ::close(nsfd);
    ::close(logfd);
    if (pid < 0) return "fork failed";
    procs_.push_back(Proc{name, argv[0], netns, pid, std::nullopt, 0, log});
    return "";
  }

  /// Once a child runs its own program it has entered its namespace: records that namespace
  /// (every process waits seconds for its peers, so each is still there to be looked at).
  void record_namespaces(Clock::time_point deadline) {
    for (auto& p : procs_) {
      const std::string exe = fs::weakly_canonical(p.exe).string();
      while (!p.code && Clock::now() < deadline) {
        std::error_code ec;
        const auto running = fs::read_symlink("/proc/" + std::to_string(p.pid) + "/exe", ec);
        if (!ec && running == exe) {
          p.netns_inode = netns_inode("/proc/" + std::to_string(p.pid) + "/ns/net");
          break;
        }
        reap();
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    }
  }

  /// Reaps children until all have exited (true), the deadline passes or a signal came (false).
  bool wait_all(Clock::time_point deadline) {
    for (;;) {
      reap();
      bool all = true;
      for (const auto& p : procs_) all = all && p.code.has_value();
      if (all) return true;
      if (Clock::now() >= deadline || g_signal != 0) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  /// SIGKILLs and reaps every child still running. Idempotent.
  void kill_all() {
    for (auto& p : procs_)
      if (!p.code) ::kill(p.pid, SIGKILL);
    for (auto& p : procs_)
      if (!p.code) {
        int st = 0;
        if (::waitpid(p.pid, &st, 0) == p.pid) p.code = code_of(st);
        else p.code = -1;
      }
  }

  [[nodiscard]] const std::vector<Proc>& all() const { return procs_; }
  [[nodiscard]] const Proc& operator[](const std::string& name) const {
    for (const auto& p : procs_)
      if (p.name == name) return p;
    throw std::out_of_range(name);
  }

 private:
  static int code_of(int st) { return WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st); }
  void reap() {
    for (auto& p : procs_) {
      int st = 0;
      if (!p.code && ::waitpid(p.pid, &st, WNOHANG) == p.pid) p.code = code_of(st);
    }
  }
  std::vector<Proc> procs_;
};

/// `ip -n NS -s -j link show dev eth0` -> (rx packets, tx packets).
std::pair<long, long> eth0_packets(const std::string& netns) {
  const Result r = sh("ip -n " + netns + " -s -j link show dev eth0");
  if (r.code != 0) return {-1, -1};
  const auto j = nlohmann::json::parse(r.output, nullptr, false);
  if (j.is_discarded() || !j.is_array() || j.empty() || !j[0].contains("stats64")) return {-1, -1};
  return {j[0]["stats64"]["rx"]["packets"].get<long>(), j[0]["stats64"]["tx"]["packets"].get<long>()};
}

class Netns : public ::testing::Test {
 protected:
  void SetUp() override {
    if (::geteuid() != 0) GTEST_SKIP() << "needs root: creates network namespaces, veth pairs and a bridge";
    if (sh("ip -V").code != 0) GTEST_SKIP() << "needs the `ip` command (Debian package iproute2)";
    // Ctrl-C or ctest's SIGTERM must not skip the cleanup: the handler only records the signal,
    // the run stops waiting, TearDown cleans up and re-raises it.
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    ::sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
    handlers_ = true;
    remove_stale_networks();
    char tmpl[] = "/tmp/mitl-netns-XXXXXX";
    dir_ = ::mkdtemp(tmpl);
    shm_before_ = shm_segments();
  }

  void TearDown() override {
    if (!handlers_) return;
    procs_.kill_all();
    // No process of the run (nor anything it started) may be left in the namespaces.
    for (const auto& h : kHosts) {
      const Result r = sh("ip netns pids " + net_.ns(h));
      if (r.code != 0) continue;  // never created
      const auto left = lines(r.output);
      EXPECT_TRUE(left.empty()) << left.size() << " processes left in namespace " << net_.ns(h) << ", e.g. pid "
                                << (left.empty() ? "" : left.front());
    }
    for (const auto& p : procs_.all()) EXPECT_NE(::kill(p.pid, 0), 0) << p.name << " (pid " << p.pid << ") outlived the run";
    net_.destroy();
    for (const auto& n : netns_names()) EXPECT_FALSE(net_.owned_netns(n)) << "namespace " << n << " left behind";
    for (const auto& l : link_names()) EXPECT_FALSE(net_.owned_link(l)) << "link " << l << " left behind";
    // UDP only: the run must not have left shared-memory ports of its domain (7400 + 250 d ...).
    for (const auto& name : new_port_segments(shm_before_, domain_)) ADD_FAILURE() << name << " left in /dev/shm";
    if (HasFailure()) std::cerr << "netns_test: logs kept in " << dir_ << "\n";
    else fs::remove_all(dir_);
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
    if (g_signal != 0) ::raise(g_signal);
  }

  std::string all_logs() const {
    std::string out;
    for (const auto& p : procs_.all())
      out += "--- " + p.name + " (netns " + p.netns + ", exit " + (p.code ? std::to_string(*p.code) : "?") + ")\n" +
             tail(p.log);
    return out;
  }

  const std::string prefix_ = "mitl" + std::to_string(::getpid());
  /// Domains 70-79 are this test's; inside private namespaces no other run can hear it anyway.
  const int domain_ = 70 + ::getpid() % 10;
  // Declared before procs_: destroyed after it, so the processes are gone when the
  // namespaces are deleted.
  VirtualHosts net_{prefix_, 1 + ::getpid() % 254};
  Processes procs_;
  fs::path dir_;
  std::set<std::string> shm_before_;
  bool handlers_ = false;
  struct sigaction old_int_ {}, old_term_ {};
};

TEST_F(Netns, WorldAndRobotsOnThreeHostsGiveTheSingleProcessTrace) {
  const auto start = Clock::now();
  const Result sim = sh(kCli + " sim " + kScenario + " --out " + (dir_ / "sim").string());
  ASSERT_EQ(sim.code, 0) << sim.output;
  auto expected = load(dir_ / "sim" / "trace.json");
  std::set<std::string> robots;
  for (const auto& [name, r] : expected["robots"].items()) robots.insert(name);
  ASSERT_EQ(robots, (std::set<std::string>{"R0", "R1", "R2", "R3", "R4"})) << "kHostOf places the paper's robots";

  const std::string err = net_.create();
  if (err.find("Operation not permitted") != std::string::npos)
    GTEST_SKIP() << "root here lacks CAP_SYS_ADMIN/CAP_NET_ADMIN (an unprivileged container?): " << err;
  ASSERT_EQ(err, "");

  // Exactly the commands of deploy/dds/README.md ("Several hosts"), one namespace per host, with
  // the run's secret exported on every host: the world and the agents prove themselves to each
  // other across the hosts.
  // Drawn as `mitl launch` draws it (`export MITL_RUN_ID=$(openssl rand -hex 16)` in the README).
  struct SecretInEnvironment {
    explicit SecretInEnvironment(const mitl::protocol::RunSecret& secret) {
      ::setenv("MITL_RUN_ID", secret.hex().c_str(), 1);
    }
    ~SecretInEnvironment() { ::unsetenv("MITL_RUN_ID"); }
  } secret(mitl::protocol::RunSecret::generate());
  const fs::path out = dir_ / "dds";
  const std::string domain = std::to_string(domain_);
  fs::create_directories(out / "logs");
  std::vector<std::string> world_argv = {kWorld, "--scenario", kScenario, "--out", out.string(), "--domain", domain};
  for (const auto& f : dds_flags("world")) world_argv.push_back(f);
  ASSERT_EQ(procs_.spawn("world", net_.ns(kHostOf.at("world")), world_argv, out / "logs" / "world.log"), "");
  for (const auto& r : robots) {
    const std::string exe = expected["robots"][r]["kind"] == "agile" ? kAgile : kHeavy;
    std::vector<std::string> argv = {exe, "--scenario", kScenario, "--robot", r, "--domain", domain};
    for (const auto& f : dds_flags(r)) argv.push_back(f);
    ASSERT_EQ(procs_.spawn(r, net_.ns(kHostOf.at(r)), argv, out / "logs" / (r + ".log")), "");
  }
  // Well inside ctest's 60 s: the world gives up on absent agents after 30 s, agents after 20 s.
  const auto deadline = start + std::chrono::seconds(45);
  procs_.record_namespaces(deadline);
  const bool finished = procs_.wait_all(deadline);
  ASSERT_EQ(g_signal, 0) << "interrupted";
  ASSERT_TRUE(finished) << "the run did not finish within 45 s\n" << all_logs();

  EXPECT_EQ(procs_["world"].code, 0) << all_logs();
  for (const auto& r : robots) EXPECT_EQ(procs_[r].code, 0) << r << "\n" << all_logs();

  // Each process ran in its host's namespace, and the three hosts (and this test's own
  // namespace) are distinct network stacks.
  std::set<ino_t> hosts_seen{netns_inode("/proc/self/ns/net")};
  for (const auto& h : kHosts) EXPECT_TRUE(hosts_seen.insert(netns_inode("/run/netns/" + net_.ns(h))).second) << h;
  for (const auto& p : procs_.all()) {
    EXPECT_NE(p.netns_inode, 0u) << p.name << " was not seen running its program";
    EXPECT_EQ(p.netns_inode, netns_inode("/run/netns/" + p.netns)) << p.name << " is not in namespace " << p.netns;
  }

  ASSERT_TRUE(fs::exists(out / "trace.json")) << all_logs();
  auto trace = load(out / "trace.json");
  EXPECT_EQ(trace["run"]["transport"], "fastdds");
  EXPECT_TRUE(trace["run"]["dropped"].empty()) << trace["run"].dump();
  // The world served exactly these processes (agents report their pid; the pid namespace is shared).
  for (const auto& p : procs_.all())
    EXPECT_EQ(trace["run"]["processes"].value(p.name, -1), p.pid) << p.name << ": " << trace["run"].dump();
  for (const auto& p : procs_.all()) EXPECT_EQ(trace["run"]["vendors"].value(p.name, ""), vendor_of(p.name)) << p.name;
  mitl::testing::expect_trace_equal_apart_from_run(expected, trace);
  EXPECT_FALSE(trace["verdict"].empty());
  for (const auto& [robot, v] : trace["verdict"].items()) EXPECT_TRUE(v["satisfied"].get<bool>()) << robot;

  // The traffic crossed the bridge. The world's host has only lo and eth0 and a route to the
  // bridge subnet only; per round each robot asked receives an observation and sends a
  // decision (run.asked counts them per robot; lookahead skips the quiet ones), so each host's
  // eth0 carried at least that many packets each way for the robots on it.
  const std::string world_ns = net_.ns(kHostOf.at("world"));
  std::vector<std::string> links;
  for (const auto& l : lines(sh("ip -n " + world_ns + " -o link show").output)) {
    const auto b = l.find(": ");
    links.push_back(l.substr(b + 2, l.find_first_of("@:", b + 2) - b - 2));
  }
  EXPECT_EQ(links, (std::vector<std::string>{"lo", "eth0"}));
  const auto routes = lines(sh("ip -n " + world_ns + " -4 -o route show").output);
  ASSERT_EQ(routes.size(), 1u) << sh("ip -n " + world_ns + " route show").output;
  EXPECT_EQ(routes[0].rfind(net_.subnet() + " dev eth0 ", 0), 0u) << routes[0];
  const auto& asked = trace["run"]["asked"];
  ASSERT_EQ(asked.size(), robots.size()) << trace["run"].dump();
  for (const auto& h : kHosts) {
    long needed = 0;
    for (const auto& [name, host] : kHostOf) {
      if (name == "world" || !asked.contains(name)) continue;
      if (h == kHostOf.at("world") || host == h) needed += asked[name].get<long>();
    }
    ASSERT_GT(needed, 0) << "host " << h;
    const auto [rx, tx] = eth0_packets(net_.ns(h));
    EXPECT_GE(rx, needed) << "host " << h << " eth0 received";
    EXPECT_GE(tx, needed) << "host " << h << " eth0 sent";
    std::cout << "host " << h << ": eth0 rx " << rx << " tx " << tx << " packets (>= " << needed << " needed)\n";
  }
  std::cout << "run: discovery " << trace["run"]["discovery_s"] << " s, wall " << trace["run"]["wall_s"]
            << " s, round median " << trace["run"]["round_us_median"] << " us\n";
}

}  // namespace
