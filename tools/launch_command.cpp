// `mitl launch`: the world and one OS process per robot over DDS, live progress, fault
// injection (kill, stall, loss, delay), cleanup, and the same summary and exit codes as `mitl sim`.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <thread>

#include "cli_support.hpp"
#include "command.hpp"
#include "mitl/protocol/run_secret.hpp"
#include "process_group.hpp"
#include "run_summary.hpp"
#include "trace_reader.hpp"

namespace mitl::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct LaunchOptions {
  std::string scenario, out, transport = "fastdds", exchange, profile, cyclone_config, security, bin_dir;
  std::string lookahead = "on";
  std::string discovery = "simple", discovery_address;
  std::vector<std::string> faults;
  int domain = 0;
  std::uint64_t seed = 1;
  int deadline_ms = 2000;
};

// A parsed --fault.
struct Fault {
  enum Kind { Kill, Stall, Loss, Delay } kind;
  std::string robot;
  double at = 0;       ///< time units (kill, stall)
  double seconds = 0;  ///< stall duration (wall)
  double loss = 0;
  int ticks = 0;       ///< delay
  bool fired = false;
  Clock::time_point fired_at{};
  bool resumed = false;
};

double number(const std::string& spec, const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !(v >= 0) || v > 1e9) throw std::invalid_argument(text);
    return v;
  } catch (const std::exception&) {
    fail("--fault " + spec + ": '" + text + "' is not a non-negative number");
  }
}

Fault parse_fault(const std::string& spec, const Scenario& sc) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos) fail("--fault " + spec + ": expected kill:R@T, stall:R@T:S, loss:P or delay:R:K");
  const std::string kind = spec.substr(0, colon), rest = spec.substr(colon + 1);
  auto robot = [&](const std::string& r) {
    if (!sc.robot(r)) fail("--fault " + spec + ": no robot named '" + r + "' in " + sc.file);
    return r;
  };
  Fault f{};
  if (kind == "kill" || kind == "stall") {
    const auto at = rest.find('@');
    if (at == std::string::npos) fail("--fault " + spec + ": expected " + kind + ":ROBOT@TIME" + (kind == "stall" ? ":SECONDS" : ""));
    f.robot = robot(rest.substr(0, at));
    std::string when = rest.substr(at + 1);
    if (kind == "stall") {
      const auto c = when.find(':');
      if (c == std::string::npos) fail("--fault " + spec + ": expected stall:ROBOT@TIME:SECONDS");
      f.seconds = number(spec, when.substr(c + 1));
      when = when.substr(0, c);
    }
    f.at = number(spec, when);
    f.kind = kind == "kill" ? Fault::Kill : Fault::Stall;
  } else if (kind == "loss") {
    f.kind = Fault::Loss;
    f.loss = number(spec, rest);
    if (f.loss > 1) fail("--fault " + spec + ": the loss probability must be in [0,1]");
  } else if (kind == "delay") {
    const auto c = rest.rfind(':');
    if (c == std::string::npos) fail("--fault " + spec + ": expected delay:ROBOT:TICKS");
    f.kind = Fault::Delay;
    f.robot = robot(rest.substr(0, c));
    const double t = number(spec, rest.substr(c + 1));
    if (t != static_cast<int>(t)) fail("--fault " + spec + ": the delay is a whole number of ticks");
    f.ticks = static_cast<int>(t);
  } else {
    fail("--fault " + spec + ": unknown fault '" + kind + "' (kill, stall, loss, delay)");
  }
  return f;
}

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

// key=value of a progress line ("progress tick=12 end=781 ...").
std::string field(const std::string& line, const std::string& key) {
  const auto p = line.find(" " + key + "=");
  if (p == std::string::npos) return {};
  const auto b = p + key.size() + 2;
  return line.substr(b, line.find(' ', b) - b);
}

// A SIGKILLed Fast DDS participant leaves its shared-memory port files in /dev/shm, and
// `fastdds shm clean` does not always reclaim them. Once every process of the run has exited,
// the port files of this run's domain (ports 7400 + 250 * domain ...+249, RTPS port mapping)
// belong to nobody and are removed.
void remove_stale_shm(int domain) {
  (void)std::system("fastdds shm clean >/dev/null 2>&1");
  const int lo = 7400 + 250 * domain, hi = lo + 249;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/dev/shm", ec)) {
    const std::string n = e.path().filename().string();
    for (const std::string prefix : {"fastrtps_port", "sem.fastrtps_port"}) {
      if (n.rfind(prefix, 0) != 0) continue;
      const int port = std::atoi(n.c_str() + prefix.size());
      if (port >= lo && port <= hi) fs::remove(e.path(), ec);
    }
  }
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
std::string discovery_address(const LaunchOptions& o) {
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
    return o.discovery_address.empty() ? "127.0.0.1" : o.discovery_address;
  }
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
  const Scenario sc = load_or_fail(o.scenario);
  for (const RobotSpec& r : sc.robots)
    if (!r.mission.empty()) (void)mission_or_fail(sc, r.name, r.mission, true);
#ifndef MITL_HAVE_CYCLONE
  if (o.transport != "fastdds")
    fail("--transport " + o.transport + ": this build has no Cyclone DDS transport (configure with -DMITL_WITH_CYCLONE=ON)");
#endif
  std::vector<Fault> faults;
  for (const auto& spec : o.faults) faults.push_back(parse_fault(spec, sc));
  const std::string discovery_at = discovery_address(o);
  std::error_code ec;
  fs::create_directories(fs::path(o.out) / "logs", ec);
  if (ec) fail("--out: cannot create " + o.out + ": " + ec.message());
  const std::string logs = (fs::path(o.out) / "logs").string();

  // One run secret for every process, fixed before any starts: an agent then follows only a world
  // that proves it knows it, and the world only agents that do (mitl/protocol/run_proof.hpp).
  // It goes to the children in their environment, which only this user can read; a command line
  // any local user can (/proc/PID/cmdline). 128 bits from the kernel's CSPRNG; without one no
  // run starts (the world and agents would refuse to run without a secret anyway).
  try {
    if (::setenv("MITL_RUN_ID", protocol::RunSecret::generate().hex().c_str(), 1) != 0) fail("cannot set MITL_RUN_ID");
  } catch (const protocol::EntropyError& e) {
    throw Exit{70, std::string("mitl launch: ") + e.what()};
  }
  std::vector<std::string> world = {executable(o, "mitl-world"), "--scenario", o.scenario, "--out", o.out,
                                    "--domain", std::to_string(o.domain), "--deadline-ms", std::to_string(o.deadline_ms),
                                    "--seed", std::to_string(o.seed), "--progress"};
  if (!o.exchange.empty()) world.insert(world.end(), {"--exchange", o.exchange});
  world.insert(world.end(), {"--lookahead", o.lookahead});
  // mixed: the world and every second robot (R1, R3, ...) on Fast DDS, the others (R0, R2, ...)
  // on Cyclone, so that half of the world's links cross vendors and both vendors' agents run.
  auto vendor_of = [&](std::size_t robot_index) -> std::string {
    if (o.transport != "mixed") return o.transport;
    return robot_index % 2 == 0 ? "cyclone" : "fastdds";
  };
  const std::string world_vendor = o.transport == "mixed" ? "fastdds" : o.transport;
  auto add_dds = [&](std::vector<std::string>& argv, const std::string& vendor) {
    argv.insert(argv.end(), {"--transport", vendor});
    if (!o.profile.empty()) argv.insert(argv.end(), {"--profile", o.profile});
    if (!o.cyclone_config.empty()) argv.insert(argv.end(), {"--cyclone-config", o.cyclone_config});
    if (!o.security.empty()) argv.insert(argv.end(), {"--security", o.security});
    argv.insert(argv.end(), {"--discovery", o.discovery});
    if (!discovery_at.empty()) argv.insert(argv.end(), {"--discovery-address", discovery_at});
  };
  add_dds(world, world_vendor);
  for (const Fault& f : faults) {
    // The world throttles its progress lines; the tick a kill or stall fires at must have one.
    if (f.kind == Fault::Kill || f.kind == Fault::Stall) {
      const std::string tick = std::to_string(static_cast<long>(std::ceil(f.at * sc.ticks_per_unit - 1e-9)));
      world.insert(world.end(), {"--progress-at-tick", tick});
      // From the fault on, the robot is asked every tick, as in the plain lockstep: a dead
      // process's promises must not keep its robot moving until the death is noticed.
      world.insert(world.end(), {"--lockstep-from", f.robot + "@" + tick});
    }
    if (f.kind == Fault::Loss) world.insert(world.end(), {"--loss", std::to_string(f.loss)});
    if (f.kind == Fault::Delay) world.insert(world.end(), {"--delay", f.robot + ":" + std::to_string(f.ticks)});
  }
  ProcessGroup group;
  const auto t0 = Clock::now();
  Child& w = group.spawn("world", world, logs + "/world.log", true);
  for (std::size_t i = 0; i < sc.robots.size(); ++i) {
    const RobotSpec& r = sc.robots[i];
    std::vector<std::string> argv = {executable(o, r.kind == RobotKind::Heavy ? "mitl-heavy" : "mitl-agile"),
                                     "--scenario", o.scenario, "--robot", r.name, "--domain", std::to_string(o.domain)};
    add_dds(argv, vendor_of(i));
    group.spawn(r.name, argv, logs + "/" + r.name + ".log", false);
  }
  std::cout << "launched world (pid " << w.pid << ") and " << sc.robots.size() << " robot processes; logs in " << logs
            << "\n";
  if (o.discovery == "server") std::cout << "discovery: server on " << discovery_at << " (the world's participant)\n";
  if (o.discovery == "peers") std::cout << "discovery: peers, the world on " << discovery_at << " (participant index 0)\n";

  const bool tty = ::isatty(STDOUT_FILENO) != 0;
  std::string buffer, last_line;
  Tick tick = 0;
  long last_shown = -1;
  for (bool open = true; open;) {
    pollfd p{w.stdout_fd, POLLIN, 0};
    if (::poll(&p, 1, 50) > 0) {
      char chunk[4096];
      const ssize_t n = ::read(w.stdout_fd, chunk, sizeof chunk);
      if (n <= 0) open = false;
      else buffer.append(chunk, static_cast<std::size_t>(n));
    }
    for (std::size_t nl; (nl = buffer.find('\n')) != std::string::npos; buffer.erase(0, nl + 1)) {
      const std::string line = buffer.substr(0, nl);
      if (line.rfind("drop ", 0) == 0) {
        // How long after the fault the world noticed: the drop-detection latency.
        const std::string robot = field(line, "robot");
        std::cout << (tty ? "\n" : "") << robot << " dropped by the world at tick " << field(line, "tick");
        for (const Fault& f : faults)
          if (f.robot == robot && f.fired)
            std::cout << ", " << std::chrono::duration<double>(Clock::now() - f.fired_at).count()
                      << " s after the fault";
        std::cout << "\n";
        continue;
      }
      if (line.rfind("progress ", 0) != 0) {
        if (!line.empty()) std::cout << (tty ? "\n" : "") << line << "\n";
        continue;
      }
      tick = std::stoll(field(line, "tick"));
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
    const double now_units = static_cast<double>(tick) / sc.ticks_per_unit;
    for (Fault& f : faults) {
      if ((f.kind == Fault::Kill || f.kind == Fault::Stall) && !f.fired && now_units >= f.at) {
        f.fired = true;
        f.fired_at = Clock::now();
        group.signal(f.robot, f.kind == Fault::Kill ? SIGKILL : SIGSTOP);
        std::cout << (tty ? "\n" : "") << "fault: " << (f.kind == Fault::Kill ? "killed " : "stopped ") << f.robot
                  << " at tick " << tick << "\n";
      }
      if (f.kind == Fault::Stall && f.fired && !f.resumed &&
          Clock::now() - f.fired_at >= std::chrono::duration<double>(f.seconds)) {
        f.resumed = true;
        group.signal(f.robot, SIGCONT);
        std::cout << (tty ? "\n" : "") << "fault: resumed " << f.robot << "\n";
      }
    }
    if (group.reap("world") && buffer.empty() && p.revents == 0) open = false;
  }
  if (tty) std::cout << "\n";
  // A stalled robot wakes up when its stall is over, even after the run: it must learn that it
  // was dropped and exit by itself.
  for (Fault& f : faults)
    if (f.kind == Fault::Stall && f.fired && !f.resumed) {
      std::this_thread::sleep_until(f.fired_at + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(f.seconds)));
      f.resumed = true;
      group.signal(f.robot, SIGCONT);
      std::cout << "fault: resumed " << f.robot << "\n";
    }
  group.wait_all(std::chrono::seconds(10));
  const int world_code = *group.child("world").exit_code;
  std::cout << "peak RSS (MB):";
  for (const auto& [name, c] : group.children()) std::cout << " " << name << " " << c.peak_rss_kb / 1024.0;
  std::cout << "\n";
  bool killed = false;
  for (const Fault& f : faults) killed = killed || (f.kind == Fault::Kill && f.fired);
  if (killed) remove_stale_shm(o.domain);
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  if (world_code != 0 && world_code != 1) {
    std::cerr << "launch: mitl-world exited with code " << world_code << "; see " << logs << "/world.log\n";
    return world_code == 2 ? kBadInput : 70;
  }
  const std::string trace = (fs::path(o.out) / "trace.json").string();
  return print_run_summary(std::cout, sc, read_recording(trace), trace, wall);
}

}  // namespace

Runner add_launch(CLI::App& app) {
  auto o = std::make_shared<LaunchOptions>();
  CLI::App* sub = app.add_subcommand("launch", "Run the world and one OS process per robot over DDS");
  sub->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  sub->add_option("--out", o->out, "Output directory (trace.json, logs/)")->required();
  sub->add_option("--transport", o->transport,
                  "DDS implementation of every process: fastdds, cyclone, or mixed (the world and R1, R3, ... on "
                  "Fast DDS, R0, R2, ... on Cyclone)")
      ->check(CLI::IsMember({"fastdds", "cyclone", "mixed"}));
  sub->add_option("--exchange", o->exchange, "paper | eager")->check(CLI::IsMember({"paper", "eager"}));
  sub->add_option("--lookahead", o->lookahead,
                  "on: rounds only where some robot leaves its promise (default); off: every robot every tick")
      ->check(CLI::IsMember({"on", "off"}));
  sub->add_option("--fault", o->faults, "kill:R3@20 | stall:R1@10:5 | loss:0.3 | delay:R2:3 (repeatable)");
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
  return [o] { return run_launch(*o); };
}

}  // namespace mitl::cli
