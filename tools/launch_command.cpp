// `mitl launch`: the world and one OS process per robot over DDS, live progress, fault
// injection (kill, stall, loss, delay; with --hosts also partition, netloss, flap), cleanup, and
// the same summary and exit codes as `mitl sim`. With --hosts every process runs in the network
// namespace of its host (tools/netns_hosts.hpp), made for the run and deleted afterwards.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "cli_support.hpp"
#include "command.hpp"
#include "shm_ports.hpp"
#include "mitl/experiment/fault_spec.hpp"
#include "mitl/formula/verdict.hpp"
#include "mitl/experiment/hosts_file.hpp"
#include "mitl/protocol/run_secret.hpp"
#include "netns_hosts.hpp"
#include "process_group.hpp"
#include "mitl/journal/journal_reader.hpp"
#include "run_summary.hpp"
#include "trace_reader.hpp"

namespace mitl::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct LaunchOptions {
  std::string scenario, out, transport = "fastdds", exchange, agile_strategy, profile, cyclone_config, security, bin_dir, hosts;
  std::string lookahead = "on";
  std::string discovery = "simple", discovery_address;
  std::vector<std::string> faults;
  int domain = 0;
  std::uint64_t seed = 1;
  int deadline_ms = 2000;
  bool no_journal = false;
  int progress_ms = 100;  ///< the world's --progress-ms
  int pace_ms = 0;        ///< the world's --pace-ms
  std::string arrivals;   ///< "poisson:RATE": online tasks drawn from --seed (task_arrivals.hpp)
  int rejoin_ms = -1;  ///< -1: 10 s when a restart fault is given, else 0 (no rejoin)
};

// A parsed --fault (the grammar of core's fault_spec.hpp) and what the launcher did with it.
struct Fault {
  FaultSpec spec;
  std::vector<std::string> robots;  ///< the robots it cuts off (kill, stall: its robot; network: see affected())
  bool fired = false;
  Clock::time_point fired_at{};
  bool resumed = false;                            ///< stall: SIGCONT sent
  std::vector<std::pair<double, double>> windows;  ///< partition, flap: wall seconds after firing
  std::size_t started = 0, healed = 0;             ///< windows begun / ended so far
  [[nodiscard]] bool process() const {
    return spec.kind == FaultKind::Kill || spec.kind == FaultKind::Stall || spec.kind == FaultKind::Restart;
  }
  [[nodiscard]] bool partitions() const { return !windows.empty(); }
};

// The robots a network fault on `host` cuts off from the world: those on it, or, when the world
// is on it, every robot elsewhere.
std::vector<std::string> affected(const HostsFile& hosts, const Scenario& sc, const std::string& host) {
  const HostSpec* world = hosts.host_of(kWorldProcess);
  std::vector<std::string> out;
  for (const RobotSpec& r : sc.robots) {
    const HostSpec* h = hosts.host_of(r.name);
    const bool on = h && h->name == host;
    if (world && world->name == host ? !on : on) out.push_back(r.name);
  }
  return out;
}

Fault parse_fault_arg(const std::string& arg, const Scenario& sc, const HostsFile* hosts) {
  const auto colon = arg.find(':');
  const FaultKindInfo* kind = colon == std::string::npos ? nullptr : find_fault_kind(arg.substr(0, colon));
  if (!kind) {
    std::string grammar;
    for (const FaultKindInfo& k : fault_kinds())
      grammar += (grammar.empty() ? "" : ", ") + std::string(k.name) + ":" + std::string(k.grammar);
    fail("--fault " + arg + ": unknown fault '" + arg.substr(0, colon) + "': expected one of " + grammar);
  }
  auto parsed = parse_fault(kind->kind, std::string_view(arg).substr(colon + 1));
  if (!parsed) fail("--fault " + arg + ": " + parsed.error());
  Fault f;
  f.spec = std::move(parsed).value();
  if ((f.spec.kind == FaultKind::Kill || f.spec.kind == FaultKind::Restart) && f.spec.robot == kWorldProcess) {
    // kill:world@T: the world dies; its journal keeps the run up to then (mitl trace).
    // restart:world@T:S: a new world resumes the run from that journal S seconds later.
    if (sc.robot(kWorldProcess)) fail("--fault " + arg + ": '" + std::string(kWorldProcess) + "' names both a robot and the world");
  } else if (!f.spec.robot.empty()) {
    if (!sc.robot(f.spec.robot)) fail("--fault " + arg + ": no robot named '" + f.spec.robot + "' in " + sc.file);
    f.robots = {f.spec.robot};
  }
  if (kind->network) {
    if (!hosts)
      fail("--fault " + arg + ": a " + std::string(kind->name) + " fault acts on a host's network: it needs --hosts FILE "
           "(e.g. deploy/hosts/three_hosts.yaml)");
    if (!hosts->host(f.spec.host)) fail("--fault " + arg + ": no host named '" + f.spec.host + "' in " + hosts->file);
    f.robots = affected(*hosts, sc, f.spec.host);
    f.windows = partition_windows(f.spec);
  }
  return f;
}

volatile std::sig_atomic_t g_launch_signal = 0;
extern "C" void on_launch_signal(int sig) { g_launch_signal = sig; }

// Where the per-process executables are: --bin-dir, $MITL_BIN_DIR, the build tree, or next to us.
std::string executable(const LaunchOptions& o, const std::string& name) {
  std::vector<fs::path> candidates;
  if (!o.bin_dir.empty()) candidates.push_back(fs::path(o.bin_dir) / name);
  if (const char* env = std::getenv("MITL_BIN_DIR")) candidates.push_back(fs::path(env) / name);
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec).parent_path();
  candidates.push_back(self / ".." / (name == "mitl-world" ? "world" : "agents") / name);
  candidates.push_back(self / name);
  for (const auto& c : candidates)
    if (::access(c.c_str(), X_OK) == 0) return fs::weakly_canonical(c).string();
  fail("launch: cannot find the executable " + name + " (give --bin-dir or set MITL_BIN_DIR)");
}

// What a killed world's journal holds against what the world had reported done: the last round
// reported 100 ms or more before the kill must be in it (docs/design.md §4, "The journal"), and
// the rounds it lacks are the last `lag` ms of the run. Exact with --progress-ms 0 (a line per
// round); with throttled lines both figures are bounds from the rounds that were reported.
void print_journal_lag(std::ostream& out, const std::vector<Fault>& faults,
                       const std::vector<std::pair<Tick, long long>>& done_at, Tick covered) {
  const auto kill = std::find_if(faults.begin(), faults.end(), [](const Fault& f) {
    return f.spec.kind == FaultKind::Kill && f.spec.robot == kWorldProcess && f.fired;
  });
  if (kill == faults.end() || done_at.empty()) return;
  const long long killed_us =
      std::chrono::duration_cast<std::chrono::microseconds>(kill->fired_at.time_since_epoch()).count();
  Tick due = -1;            // the last round done 100 ms before the kill
  long long first_lost = -1;  // when the first round the journal lacks was done
  for (const auto& [t, at] : done_at) {
    if (at <= killed_us - 100000) due = std::max(due, t);
    if (t >= covered && first_lost < 0) first_lost = at;
  }
  out << "journal at the kill: " << covered << " ticks; ";
  if (due >= 0) out << "tick " << due << " was done 100 ms before the kill, " << (due < covered ? "covered" : "NOT covered");
  else out << "no round was done 100 ms before the kill";
  if (first_lost >= 0) out << "; lacks the rounds of the last " << std::fixed << std::setprecision(1) << (killed_us - first_lost) / 1000.0 << " ms";
  else out << "; lacks no reported round";
  out << "\n";
}

// key=value of a progress line ("progress tick=12 end=781 ...").
std::string field(const std::string& line, const std::string& key) {
  const auto p = line.find(" " + key + "=");
  if (p == std::string::npos) return {};
  const auto b = p + key.size() + 2;
  return line.substr(b, line.find(' ', b) - b);
}

// A UDP port on 127.0.0.1 that nobody has bound right now, from the kernel: where the world's
// discovery server listens under --discovery server. A fixed port (11811, Fast DDS's default)
// would make two launches on one host collide even on different domains.
int free_loopback_udp_port() {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t len = sizeof a;
  const bool ok = fd >= 0 && ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) == 0 &&
                  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0;
  if (fd >= 0) ::close(fd);
  if (!ok) throw Exit{70, "mitl launch: cannot find a free UDP port for the discovery server"};
  return ntohs(a.sin_port);
}

// The discovery flags against --transport and --security; the address as every process gets it.
// The processes check the address again (mitl/transport/discovery.hpp), but a bad one is better
// reported here than as the world's exit code.
// With --hosts the world's host is `world_ip` (else empty): there, not 127.0.0.1, the agents find it.
std::string discovery_address(const LaunchOptions& o, const std::string& world_ip) {
  const std::string& d = o.discovery;
  if (d == "simple") {
    if (!o.discovery_address.empty()) fail("--discovery-address: simple discovery is multicast and takes no address");
    return {};
  }
  if (o.transport == "mixed") {
    fail("--discovery " + d + " with --transport mixed: " +
         (d == "server" ? std::string("the Fast DDS discovery server cannot serve Cyclone participants")
                        : std::string("Cyclone's static peers cannot reach Fast DDS participants")) +
         "; use --discovery simple for mixed runs");
  }
  if (d == "server" && o.transport != "fastdds")
    fail("--discovery server is the Fast DDS Discovery Server; for --transport cyclone use --discovery peers");
  if (d == "peers" && o.transport != "cyclone")
    fail("--discovery peers is Cyclone's static peer list; for --transport fastdds use --discovery server");
  if (d == "server" && !o.security.empty())
    fail("--discovery server with --security: DDS Security is not supported with the discovery server (tried: no "
         "agent ever joined the world); use simple discovery, or --transport cyclone --discovery peers");
  if (d == "peers") {
    if (o.discovery_address.find(':') != std::string::npos)
      fail("--discovery-address " + o.discovery_address + ": peers discovery takes the world's host alone (its port "
           "follows from the domain)");
    if (o.discovery_address.empty()) return world_ip.empty() ? "127.0.0.1" : world_ip;
    return o.discovery_address;
  }
  // In the world's fresh namespace every port is free: Fast DDS's default one.
  if (o.discovery_address.empty() && !world_ip.empty()) return world_ip + ":11811";
  if (o.discovery_address.empty()) return "127.0.0.1:" + std::to_string(free_loopback_udp_port());
  const auto colon = o.discovery_address.rfind(':');
  in_addr ip{};
  const std::string port = colon == std::string::npos ? "" : o.discovery_address.substr(colon + 1);
  if (colon == std::string::npos || ::inet_pton(AF_INET, o.discovery_address.substr(0, colon).c_str(), &ip) != 1 ||
      port.empty() || port.size() > 5 || port.find_first_not_of("0123456789") != std::string::npos ||
      std::stoi(port) < 1 || std::stoi(port) > 65535)
    fail("--discovery-address " + o.discovery_address + ": expected A.B.C.D:PORT for the discovery server");
  return o.discovery_address;
}

int run_launch(const LaunchOptions& o) {
  Scenario sc = load_or_fail(o.scenario);
  if (auto bad = first_invalid_formula(sc)) fail(*bad);
  // Every process gets the overrides as flags; the summary must judge the run by them too (the
  // bounds of the strategy and policy the robots followed, as `mitl sim` prints them).
  if (!o.exchange.empty()) sc.exchange = exchange_mode_from(o.exchange).value_or(sc.exchange);
  if (!o.agile_strategy.empty()) sc.agile_strategy = agile_strategy_from(o.agile_strategy).value_or(sc.agile_strategy);
#ifndef MITL_HAVE_CYCLONE
  if (o.transport != "fastdds")
    fail("--transport " + o.transport + ": this build has no Cyclone DDS transport (configure with -DMITL_WITH_CYCLONE=ON)");
#endif
  // --hosts: which process runs on which host, checked against the scenario's roster.
  std::optional<HostsFile> hosts;
  if (!o.hosts.empty()) {
    auto h = load_hosts_file(o.hosts, &sc);
    if (!h) fail(h.error());
    hosts = std::move(h).value();
  }
  std::vector<Fault> faults;
  for (const auto& spec : o.faults) faults.push_back(parse_fault_arg(spec, sc, hosts ? &*hosts : nullptr));
  bool network_faults = false;
  for (const Fault& f : faults) network_faults = network_faults || fault_kind_info(f.spec.kind).network;
  // Across hosts there is no shared memory: every process needs a UDP-only configuration of its
  // vendor (the command line's, else the hosts file's).
  std::string profile = o.profile, cyclone_config = o.cyclone_config;
  if (hosts) {
    if (profile.empty()) profile = hosts->fastdds_profile;
    if (cyclone_config.empty()) cyclone_config = hosts->cyclone_config;
    if (o.transport != "cyclone" && profile.empty())
      fail("--hosts " + o.hosts + ": the Fast DDS processes need a UDPv4-only profile across hosts: give --profile "
           "deploy/dds/udp_only.xml or fastdds_profile in the hosts file");
    if (o.transport != "fastdds" && cyclone_config.empty())
      fail("--hosts " + o.hosts + ": the Cyclone processes need a configuration for several hosts: give "
           "--cyclone-config deploy/dds/cyclone_hosts.xml or cyclone_config in the hosts file");
    for (const std::string& f : {profile, cyclone_config})
      if (!f.empty() && !fs::is_regular_file(f)) fail("--hosts " + o.hosts + ": no such file " + f);
    if (const std::string why = netns_unavailable(network_faults); !why.empty()) fail("mitl launch: " + why);
  }
  const std::string discovery_at =
      discovery_address(o, hosts ? format_ipv4(hosts->host_of(kWorldProcess)->address) : std::string());
  std::error_code ec;
  fs::create_directories(fs::path(o.out) / "logs", ec);
  if (ec) fail("--out: cannot create " + o.out + ": " + ec.message());
  const std::string logs = (fs::path(o.out) / "logs").string();

  // One run secret for every process, fixed before any starts: an agent then follows only a world
  // that proves it knows it, and the world only agents that do (mitl/protocol/run_proof.hpp).
  // It goes to the children in their environment, which only this user can read; a command line
  // any local user can (/proc/PID/cmdline). 128 bits from the kernel's CSPRNG; without one no
  // run starts (the world and agents would refuse to run without a secret anyway).
  // A $MITL_RUN_ID already set is kept: processes started by hand on other hosts with it (see
  // docs/security.md) join this run. Reusing a secret is safe for freshness (every process draws
  // its own nonce, run_proof.hpp), not for secrecy: anyone who learns it once can join later runs.
  const protocol::RunSecretInput given = protocol::read_run_secret(std::nullopt);
  if (!given.error.empty()) throw Exit{2, "mitl launch: " + given.error};
  try {
    if (!given.secret &&
        ::setenv("MITL_RUN_ID", protocol::RunSecret::generate().hex().c_str(), 1) != 0) {
      fail("cannot set MITL_RUN_ID");
    }
  } catch (const protocol::EntropyError& e) {
    throw Exit{70, std::string("mitl launch: ") + e.what()};
  }
  std::vector<std::string> world = {executable(o, "mitl-world"), "--scenario", o.scenario, "--out", o.out,
                                    "--domain", std::to_string(o.domain), "--deadline-ms", std::to_string(o.deadline_ms),
                                    "--seed", std::to_string(o.seed), "--progress",
                                    "--progress-ms", std::to_string(o.progress_ms)};
  if (!o.exchange.empty()) world.insert(world.end(), {"--exchange", o.exchange});
  if (!o.agile_strategy.empty()) world.insert(world.end(), {"--agile-strategy", o.agile_strategy});
  world.insert(world.end(), {"--lookahead", o.lookahead});
  if (o.no_journal) world.push_back("--no-journal");
  if (o.pace_ms > 0) world.insert(world.end(), {"--pace-ms", std::to_string(o.pace_ms)});
  // A restarted robot's new process rejoins: the world waits for it (docs/design.md §3a).
  const bool restarts = std::any_of(faults.begin(), faults.end(), [](const Fault& f) {
    return f.spec.kind == FaultKind::Restart && f.spec.robot != kWorldProcess;
  });
  const bool world_restarts = std::any_of(faults.begin(), faults.end(), [](const Fault& f) {
    return f.spec.kind == FaultKind::Restart && f.spec.robot == kWorldProcess;
  });
  const int rejoin_ms = o.rejoin_ms >= 0 ? o.rejoin_ms : restarts ? 10000 : 0;
  world.insert(world.end(), {"--rejoin-ms", std::to_string(rejoin_ms)});  // explicit: mitl-world's default is 10 s
  // mixed: the world and every second robot (R1, R3, ...) on Fast DDS, the others (R0, R2, ...)
  // on Cyclone, so that half of the world's links cross vendors and both vendors' agents run.
  auto vendor_of = [&](std::size_t robot_index) -> std::string {
    if (o.transport != "mixed") return o.transport;
    return robot_index % 2 == 0 ? "cyclone" : "fastdds";
  };
  const std::string world_vendor = o.transport == "mixed" ? "fastdds" : o.transport;
  auto add_dds = [&](std::vector<std::string>& argv, const std::string& vendor) {
    argv.insert(argv.end(), {"--transport", vendor});
    if (!profile.empty()) argv.insert(argv.end(), {"--profile", profile});
    if (!cyclone_config.empty()) argv.insert(argv.end(), {"--cyclone-config", cyclone_config});
    if (!o.security.empty()) argv.insert(argv.end(), {"--security", o.security});
    argv.insert(argv.end(), {"--discovery", o.discovery});
    if (!discovery_at.empty()) argv.insert(argv.end(), {"--discovery-address", discovery_at});
  };
  add_dds(world, world_vendor);
  for (const Fault& f : faults) {
    const FaultSpec& s = f.spec;
    // The world throttles its progress lines; the tick a kill, stall or partition fires at must
    // have one. From the fault on, the robots it cuts off are asked every tick, as in the plain
    // lockstep: a dead, stopped or unreachable process's promises must not keep its robot moving
    // until the world notices, and a partition must meet a round to miss (with lookahead, rounds
    // are rare: a partition between two rounds would go unnoticed).
    if (f.process() || f.partitions()) {
      const std::string tick = std::to_string(fault_tick(s.at, sc.ticks_per_unit));
      world.insert(world.end(), {"--progress-at-tick", tick});
      for (const std::string& r : f.robots) world.insert(world.end(), {"--lockstep-from", r + "@" + tick});
    }
    if (s.kind == FaultKind::Loss) world.insert(world.end(), {"--loss", std::to_string(s.loss)});
    if (s.kind == FaultKind::Delay) world.insert(world.end(), {"--delay", s.robot + ":" + std::to_string(s.ticks)});
  }

  // Ctrl-C or SIGTERM (`mitl experiment` stopping a run) must not leave the hosts' namespaces
  // behind: the handler only records the signal; the loop stops, the processes are killed and
  // the network deleted (the destructors, in that order), and the launch exits 128 + signal.
  struct SignalGuard {
    bool on = false;
    struct sigaction old_int {}, old_term {};
    void install() {
      struct sigaction sa {};
      sa.sa_handler = on_launch_signal;
      ::sigemptyset(&sa.sa_mask);
      sa.sa_flags = SA_RESTART;
      ::sigaction(SIGINT, &sa, &old_int);
      ::sigaction(SIGTERM, &sa, &old_term);
      on = true;
    }
    ~SignalGuard() {
      if (!on) return;
      ::sigaction(SIGINT, &old_int, nullptr);
      ::sigaction(SIGTERM, &old_term, nullptr);
    }
  } signals;
  std::optional<NetnsHosts> net;  // declared before the processes: deleted after they are gone
  if (hosts) {
    signals.install();
    remove_stale_netns();
    net.emplace(*hosts);
    for (const Fault& f : faults)
      if (f.spec.kind == FaultKind::NetLoss) net->set_loss(f.spec.host, f.spec.loss);
    for (const HostSpec& h : hosts->hosts) {
      std::cout << "host " << h.name << " (" << format_ipv4(h.address) << "/" << hosts->prefix << ", netns "
                << net->netns(h.name) << "):";
      for (const auto& p : h.processes) std::cout << " " << p;
      std::cout << "\n";
    }
    for (const Fault& f : faults)
      if (f.spec.kind == FaultKind::NetLoss)
        std::cout << "fault: host " << f.spec.host << " drops packets with probability " << f.spec.loss << "\n";
  }
  auto place = [&](const std::string& process, std::vector<std::string> argv) {
    return net ? net->inside(hosts->host_of(process)->name, argv) : argv;
  };
  ProcessGroup group;
  std::vector<std::string> world_argv;  // the world's command line, for a restart of it
  Child* wp = nullptr;                  // the world now running (a restarted world replaces it)
  std::string world_name = "world";
  std::map<std::string, std::vector<std::string>> argv_of;  // each robot's command line, for restarts
  int restarted = 0;
  // A restart fault's new process: the same command line, a log of its own.
  auto respawn = [&](Fault& f) {
    f.resumed = true;
    if (f.spec.robot == kWorldProcess) {
      // The new world resumes the run from the dead one's journal; the agents waited for it.
      std::vector<std::string> argv = world_argv;
      argv.insert(argv.end(), {"--resume", o.out});
      world_name = "world." + std::to_string(++restarted + 1);
      wp = &group.spawn(world_name, argv, logs + "/" + world_name + ".log", true);
      std::cout << "fault: restarted the world as a new process (pid " << wp->pid << ", --resume " << o.out << ")\n";
      return;
    }
    const std::string name = f.spec.robot + "." + std::to_string(++restarted + 1);
    const Child& c = group.spawn(name, argv_of.at(f.spec.robot), logs + "/" + name + ".log", false);
    std::cout << "fault: restarted " << f.spec.robot << " as a new process (pid " << c.pid << ", log " << name << ".log)\n";
  };
  const auto t0 = Clock::now();
  world_argv = place(std::string(kWorldProcess), world);
  wp = &group.spawn("world", world_argv, logs + "/world.log", true);
  const Child& w = *wp;
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const RobotSpec& r = sc.robots[i];
    std::vector<std::string> argv = {executable(o, r.kind == RobotKind::Heavy ? "mitl-heavy" : "mitl-agile"),
                                     "--scenario", o.scenario, "--robot", r.name, "--domain", std::to_string(o.domain)};
    if (!o.exchange.empty()) argv.insert(argv.end(), {"--exchange", o.exchange});  // as the world's
    if (!o.agile_strategy.empty()) argv.insert(argv.end(), {"--agile-strategy", o.agile_strategy});
    // Wait for a resumed world only when one is planned: a killed world is not coming back, and
    // the agents' default (10 s) would keep them 10 s after it.
    argv.insert(argv.end(), {"--world-timeout-ms", world_restarts ? "10000" : "0"});
    // While the world waits for a rejoining robot (or is restarted), the others hear nothing:
    // they must not give the world up before it gives up on that robot.
    // A paced run is as long as its ticks say, and a robot quiet on a promise hears nothing
    // until the promise ends: at most the whole run.
    const long long paced = static_cast<long long>(o.pace_ms) * static_cast<long long>(default_end_tick(sc));
    const long long idle = (rejoin_ms > 0 || world_restarts ? std::max(10000, rejoin_ms) + o.deadline_ms + 10000 : 10000) +
                           std::min(paced, 3600000LL);
    argv.insert(argv.end(), {"--idle-timeout-ms", std::to_string(idle)});
    add_dds(argv, vendor_of(i));
    argv_of[r.name] = place(r.name, argv);
    group.spawn(r.name, argv_of[r.name], logs + "/" + r.name + ".log", false);
  }
  std::cout << "launched world (pid " << w.pid << ") and " << sc.robots.size() << " robot processes; logs in " << logs
            << std::endl;  // at once, also into a file: whoever watches the run learns its hosts and pids
  if (o.discovery == "server") std::cout << "discovery: server on " << discovery_at << " (the world's participant)\n";
  if (o.discovery == "peers") std::cout << "discovery: peers, the world on " << discovery_at << " (participant index 0)\n";

  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  auto since = [](const Fault& f) { return std::chrono::duration<double>(Clock::now() - f.fired_at).count(); };
  // Begins and ends the partitions of fired network faults as their windows come; once the
  // world is gone (`world_done`) no new one begins, but those under way still end on time.
  auto step_partitions = [&](bool world_done) {
    for (Fault& f : faults) {
      if (!f.fired || !f.partitions()) continue;
      const double t = since(f);
      while (f.started < f.windows.size() && f.started == f.healed && t >= f.windows[f.started].first) {
        if (world_done) {
          f.started = f.healed = f.windows.size();
          break;
        }
        net->partition(f.spec.host);
        ++f.started;
        std::cout << (tty ? "\n" : "") << "fault: cut host " << f.spec.host << " off (partition " << f.started << " of "
                  << f.windows.size() << ")\n";
      }
      if (f.healed < f.started && t >= f.windows[f.healed].second) {
        const long n = net->heal(f.spec.host);
        ++f.healed;
        std::cout << (tty ? "\n" : "") << "fault: reconnected host " << f.spec.host << " (" << n
                  << " packets dropped while cut off)\n";
      }
    }
  };
  std::string buffer, last_line;
  Tick tick = 0;
  // The rounds the world reported done, with when (its monotonic clock, microseconds): what a
  // journal left by a killed world is measured against.
  std::vector<std::pair<Tick, long long>> done_at;
  long last_shown = -1;
  // A world that will be restarted: its stdout closing does not end the run.
  auto world_pending = [&] {
    return std::any_of(faults.begin(), faults.end(), [](const Fault& f) {
      return f.spec.kind == FaultKind::Restart && f.spec.robot == kWorldProcess && f.fired && !f.resumed;
    });
  };
  const Child* reading = wp;  // the world whose stdout is read; nullptr once it closed
  for (bool open = true; open && g_launch_signal == 0;) {
    if (reading != wp) {
      reading = wp;  // a new world: read its progress
      buffer.clear();
    }
    pollfd p{reading ? reading->stdout_fd : -1, POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      char chunk[4096];
      const ssize_t n = ::read(p.fd, chunk, sizeof chunk);
      if (n <= 0) {
        if (world_pending()) reading = nullptr, wp = nullptr;
        else open = false;
      } else {
        buffer.append(chunk, static_cast<std::size_t>(n));
      }
    }
    for (std::size_t nl; (nl = buffer.find('\n')) != std::string::npos; buffer.erase(0, nl + 1)) {
      const std::string line = buffer.substr(0, nl);
      if (line.rfind("drop ", 0) == 0) {
        // How long after the fault the world noticed: the drop-detection latency.
        const std::string robot = field(line, "robot");
        std::cout << (tty ? "\n" : "") << robot << " dropped by the world at tick " << field(line, "tick");
        for (const Fault& f : faults)
          if (f.fired && std::find(f.robots.begin(), f.robots.end(), robot) != f.robots.end())
            std::cout << ", " << since(f) << " s after the fault";
        std::cout << "\n";
        continue;
      }
      if (line.rfind("progress ", 0) != 0) {
        if (!line.empty()) std::cout << (tty ? "\n" : "") << line << "\n";
        continue;
      }
      tick = std::stoll(field(line, "tick"));
      if (const std::string c = field(line, "clock_us"); !c.empty()) done_at.emplace_back(tick, std::stoll(c));
      const long end = std::stol(field(line, "end"));
      std::ostringstream s;
      s << "tick " << tick << "/" << end << "  t=" << field(line, "time") << "  robots alive " << field(line, "alive")
        << "  requests collected " << field(line, "collected") << " delivered " << field(line, "delivered")
        << " accepted " << field(line, "accepted");
      last_line = s.str();
      const long decile = end > 0 ? tick * 10 / end : 0;
      if (tty) std::cout << "\r" << last_line << std::flush;
      else if (decile != last_shown) std::cout << last_line << "\n";
      last_shown = decile;
    }
    // Into a file or a pipe too, a line is out when it is printed (`| tee`, a test that waits
    // for the run to be going): at most one flush per poll.
    std::cout.flush();
    for (Fault& f : faults) {
      if ((f.process() || f.partitions()) && !f.fired && tick >= fault_tick(f.spec.at, sc.ticks_per_unit)) {
        f.fired = true;
        f.fired_at = Clock::now();
        if (f.process()) {
          const bool kill = f.spec.kind != FaultKind::Stall;
          // The world now running (after a restart of it, the latest one).
          group.signal(f.spec.robot == kWorldProcess ? world_name : f.spec.robot, kill ? SIGKILL : SIGSTOP);
          std::cout << (tty ? "\n" : "") << "fault: " << (kill ? "killed " : "stopped ") << f.spec.robot << " at tick "
                    << tick << "\n";
        } else {
          std::cout << (tty ? "\n" : "") << "fault: " << fault_kind_info(f.spec.kind).name << " of host " << f.spec.host
                    << " at tick " << tick << " (cuts off";
          for (const auto& r : f.robots) std::cout << " " << r;
          std::cout << ")\n";
        }
      }
      if (f.spec.kind == FaultKind::Stall && f.fired && !f.resumed && since(f) >= f.spec.seconds) {
        f.resumed = true;
        group.signal(f.spec.robot, SIGCONT);
        std::cout << (tty ? "\n" : "") << "fault: resumed " << f.spec.robot << "\n";
      }
      if (f.spec.kind == FaultKind::Restart && f.fired && !f.resumed && since(f) >= f.spec.seconds) respawn(f);
    }
    step_partitions(false);
    if (group.reap(world_name) && buffer.empty() && p.revents == 0 && !world_pending()) open = false;
  }
  if (tty) std::cout << "\n";
  if (g_launch_signal != 0) {
    std::cerr << "mitl launch: interrupted; stopping the run\n";
    return 128 + g_launch_signal;  // the destructors kill the processes, then delete the network
  }
  // A stalled robot wakes up when its stall is over, even after the run, and a partitioned host
  // is reconnected when its partition is over: its robots must learn that they were dropped
  // (or that the world is gone) and exit by themselves.
  for (;;) {
    bool waiting = false;
    for (Fault& f : faults) {
      if (f.spec.kind == FaultKind::Stall && f.fired && !f.resumed) {
        if (since(f) >= f.spec.seconds) {
          f.resumed = true;
          group.signal(f.spec.robot, SIGCONT);
          std::cout << "fault: resumed " << f.spec.robot << "\n";
        } else {
          waiting = true;
        }
      }
      if (f.fired && f.healed < f.started) waiting = true;
    }
    if (net) step_partitions(true);
    if (!waiting || g_launch_signal != 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (g_launch_signal != 0) return 128 + g_launch_signal;
  group.wait_all(std::chrono::seconds(10));
  const int world_code = *group.child(world_name).exit_code;
  std::cout << "peak RSS (MB):";
  {
    std::ostringstream rss;  // a tenth of a MB: what ru_maxrss's page granularity can say
    rss << std::fixed << std::setprecision(1);
    for (const auto& [name, c] : group.children()) rss << " " << name << " " << c.peak_rss_kb / 1024.0;
    std::cout << rss.str() << "\n";
  }
  if (net) {
    std::cout << "exit codes:";
    for (const auto& [name, c] : group.children()) std::cout << " " << name << " " << *c.exit_code;
    std::cout << "\n";
    // What crossed each host's eth0 (the bridge is its only way out) and what the loss dropped.
    for (const HostSpec& h : hosts->hosts) {
      const auto [rx, tx] = net->eth0_packets(h.name);
      std::cout << "host " << h.name << " eth0: rx " << rx << " tx " << tx << " packets\n";
    }
    for (const Fault& f : faults)
      if (f.spec.kind == FaultKind::NetLoss)
        std::cout << "fault: host " << f.spec.host << " lost " << net->dropped(f.spec.host, "mitl_netloss")
                  << " packets (netloss)\n";
    net->destroy();
  }
  // A SIGKILLed participant leaves its port files behind: a kill fault's, or one that wait_all()
  // had to kill (e.g. a robot that never joined and never gave up). A stall fault's SIGSTOPped
  // participant may too: once under ctest -j2, a campaign of kill and stall runs left a unicast
  // port and its mutex on the domain of one of its two slots (cause not pinned down; a port
  // that stops draining makes the others' sends to it fail, the likeliest way in).
  bool killed = false;
  for (const Fault& f : faults) killed = killed || (f.process() && f.fired);
  for (const auto& [name, c] : group.children()) killed = killed || (c.exit_code && *c.exit_code == 128 + SIGKILL);
  if (killed) remove_stale_port_files(o.domain);  // every process of the run has exited
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  const bool world_killed = std::any_of(faults.begin(), faults.end(), [](const Fault& f) {
    return f.spec.kind == FaultKind::Kill && f.spec.robot == kWorldProcess && f.fired;
  });
  if (world_killed) {
    // The world died with the run in its memory, but not only there: its journal holds every
    // tick it flushed (at most --journal-ms before the kill), from which the trace is rebuilt.
    const std::string journal = (fs::path(o.out) / "run.mcap").string();
    auto j = read_journal(journal);
    if (!j) {
      std::cerr << "launch: the world was killed and its journal does not read: " << j.error().format() << "\n";
      return 70;
    }
    const std::string trace = (fs::path(o.out) / "trace.json").string();
    std::ofstream(trace, std::ios::binary) << journal_trace(j.value());
    std::cout << "the world was killed: " << trace << " rebuilt from " << journal << " ("
              << (j.value().complete ? std::string("complete") : "ticks 0.." + std::to_string(j.value().ticks - 1)) << ")\n";
    print_journal_lag(std::cout, faults, done_at, j.value().ticks);
    const int code = print_run_summary(std::cout, with_trace_tasks(sc, trace, trace), read_recording(trace), trace, wall);
    return code;
  }
  if (world_code != 0 && world_code != 1) {
    std::cerr << "launch: mitl-world exited with code " << world_code << "; see " << logs << "/world.log\n";
    return world_code == 2 ? kBadInput : 70;
  }
  const std::string trace = (fs::path(o.out) / "trace.json").string();
  // With the tasks the world took live (`mitl task`) as well as the file's.
  return print_run_summary(std::cout, with_trace_tasks(sc, trace, trace), read_recording(trace), trace, wall);
}

}  // namespace

Runner add_launch(CLI::App& app) {
  auto o = std::make_shared<LaunchOptions>();
  CLI::App* sub = app.add_subcommand("launch", "Run the world and one OS process per robot over DDS");
  sub->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  sub->add_option("--out", o->out, "Output directory (trace.json, the journal run.mcap, logs/)")->required();
  sub->add_option("--progress-ms", o->progress_ms,
                  "The world reports its progress at most once per this many ms (0: every round; a world kill then "
                  "measures the journal's lag round by round)")
      ->check(CLI::Range(0, 60000))
      ->capture_default_str();
  sub->add_option("--rejoin-ms", o->rejoin_ms,
                  "How long the world waits for a robot whose process is gone to rejoin as a new process (default: "
                  "10000 with a restart fault, else 0: no rejoin, the robot is dropped)")
      ->check(CLI::Range(0, 600000));
  sub->add_option("--pace-ms", o->pace_ms,
                  "Every tick takes at least this many ms of wall time (the world's --pace-ms; lockstep and the "
                  "trace unchanged). 0: as fast as the agents answer")
      ->check(CLI::Range(0, 60000))
      ->capture_default_str();
  sub->add_flag("--no-journal", o->no_journal, "The world writes no journal (for measuring what it costs); kill:world then leaves no trace");
  sub->add_option("--transport", o->transport,
                  "DDS implementation of every process: fastdds, cyclone, or mixed (the world and R1, R3, ... on "
                  "Fast DDS, R0, R2, ... on Cyclone)")
      ->check(CLI::IsMember({"fastdds", "cyclone", "mixed"}));
  sub->add_option("--exchange", o->exchange, "paper | eager | direct")->check(CLI::IsMember({"paper", "eager", "direct"}));
  sub->add_option("--agile-strategy", o->agile_strategy, "partition | staggered: overrides the scenario's agile_strategy (its ticks_per_unit stays as loaded)")
      ->check(CLI::IsMember({"partition", "staggered"}));
  sub->add_option("--lookahead", o->lookahead,
                  "on: rounds only where some robot leaves its promise (default); off: every robot every tick")
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--fault", o->faults,
                  "kill:R3@20 | kill:world@30 | restart:R3@20:1 | stall:R1@10:5 | loss:0.3 | delay:R2:3, and with --hosts partition:HOST@T:S | "
                  "netloss:HOST:P | flap:HOST@T:S:N (repeatable)");
  sub->add_option("--hosts", o->hosts,
                  "Hosts file (deploy/hosts/): run every process in the network namespace of its host, made for "
                  "the run and deleted afterwards (needs root, iproute2; network faults need nftables)")
      ->check(CLI::ExistingFile);
  sub->add_option("--domain", o->domain, "DDS domain id")->check(CLI::Range(0, 232));
  sub->add_option("--seed", o->seed, "Seed of the loss fault");
  sub->add_option("--deadline-ms", o->deadline_ms, "Per-tick deadline before a robot is dropped")
      ->check(CLI::Range(10, 600000));
  sub->add_option("--profile", o->profile, "Fast DDS XML profile for every Fast DDS process (see deploy/dds/)");
  sub->add_option("--cyclone-config", o->cyclone_config, "Cyclone DDS XML configuration for every Cyclone process (see deploy/dds/)")
      ->check(CLI::ExistingFile);
  sub->add_option("--security", o->security, "DDS Security for every process: a directory made by deploy/dds/security/make_pki.sh")
      ->check(CLI::ExistingDirectory);
  sub->add_option("--discovery", o->discovery,
                  "How the processes find each other: simple (multicast, default), server (Fast DDS: the world's "
                  "participant is a Discovery Server on a free port of 127.0.0.1, the agents its clients) or peers "
                  "(Cyclone: no multicast, the agents announce themselves to the world's host)")
      ->check(CLI::IsMember({"simple", "server", "peers"}));
  sub->add_option("--discovery-address", o->discovery_address,
                  "server: A.B.C.D:PORT for the world's discovery server (default 127.0.0.1 and a free port); peers: "
                  "the world's host (default 127.0.0.1)");
  sub->add_option("--bin-dir", o->bin_dir, "Directory with mitl-world, mitl-heavy, mitl-agile");
  sub->add_option("--arrivals", o->arrivals,
                  "poisson:RATE: add online tasks arriving at RATE per time unit, drawn for this scenario from "
                  "--seed; every process runs OUT/scenario.yaml, the file with those tasks");
  return [o] {
    if (o->arrivals.empty()) return run_launch(*o);
    // Every process must run the same tasks: they get the file with them, as the scenario.
    LaunchOptions with = *o;
    std::error_code ec;
    fs::create_directories(o->out, ec);
    if (ec) fail("--out: cannot create directory " + o->out + ": " + ec.message());
    with.scenario = fs::absolute(fs::path(o->out) / "scenario.yaml").string();
    std::ofstream(with.scenario, std::ios::binary) << scenario_text_with_arrivals(o->scenario, o->arrivals, o->seed);
    return run_launch(with);
  };
}

}  // namespace mitl::cli
