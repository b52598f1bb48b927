#include "netns_hosts.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include <nlohmann/json.hpp>

#include "command.hpp"

namespace mitl::cli {
namespace {

// `name` found on $PATH or in the sbin directories (root's PATH may lack them); "" when absent.
std::string find_program(const std::string& name) {
  std::vector<std::string> dirs;
  if (const char* path = std::getenv("PATH")) {
    std::string p = path;
    for (std::size_t b = 0; b <= p.size();) {
      const auto e = p.find(':', b);
      dirs.push_back(p.substr(b, e == std::string::npos ? std::string::npos : e - b));
      if (e == std::string::npos) break;
      b = e + 1;
    }
  }
  for (const char* d : {"/usr/sbin", "/sbin", "/usr/bin", "/bin"}) dirs.emplace_back(d);
  for (const auto& d : dirs) {
    if (d.empty()) continue;
    const std::string f = d + "/" + name;
    if (::access(f.c_str(), X_OK) == 0) return f;
  }
  return {};
}

const std::string& ip_program() {
  static const std::string p = find_program("ip");
  return p;
}
const std::string& nft_program() {
  static const std::string p = find_program("nft");
  return p;
}

struct Ran {
  int code = -1;       ///< exit code, -1 when it could not run or was killed
  std::string output;  ///< stdout and stderr together
};

// Runs argv (argv[0] absolute) without a shell, `input` on its stdin; waits at most 10 s.
Ran run(const std::vector<std::string>& argv, const std::string& input = "") {
  Ran r;
  int out[2], in[2];
  if (::pipe2(out, O_CLOEXEC) != 0) return r;
  if (::pipe2(in, O_CLOEXEC) != 0) {
    ::close(out[0]);
    ::close(out[1]);
    return r;
  }
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(in[0], STDIN_FILENO);
    ::dup2(out[1], STDOUT_FILENO);
    ::dup2(out[1], STDERR_FILENO);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(in[0]);
  ::close(out[1]);
  if (pid < 0) {
    ::close(in[1]);
    ::close(out[0]);
    return r;
  }
  // The inputs are a few hundred bytes: well within a pipe's buffer.
  if (!input.empty()) (void)!::write(in[1], input.data(), input.size());
  ::close(in[1]);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  for (;;) {
    pollfd p{out[0], POLLIN, 0};
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      ::kill(pid, SIGKILL);
      break;
    }
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) continue;
    char buf[1024];
    const ssize_t n = ::read(out[0], buf, sizeof buf);
    if (n <= 0) break;
    r.output.append(buf, static_cast<std::size_t>(n));
  }
  ::close(out[0]);
  int st = 0;
  while (::waitpid(pid, &st, 0) < 0 && errno == EINTR) {
  }
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  while (!r.output.empty() && r.output.back() == '\n') r.output.pop_back();
  return r;
}

Ran ip(std::vector<std::string> args) {
  args.insert(args.begin(), ip_program());
  return run(args);
}

// nft with `script` on stdin, inside namespace `ns`.
Ran nft_in(const std::string& ns, const std::string& script) {
  return run({ip_program(), "netns", "exec", ns, nft_program(), "-f", "-"}, script);
}

std::string describe(const std::vector<std::string>& argv, const Ran& r) {
  std::string cmd;
  for (const auto& a : argv) cmd += (cmd.empty() ? "" : " ") + a;
  return "`" + cmd + "` failed" + (r.output.empty() ? "" : ": " + r.output);
}

// 1..9999 parts in 10000: the granularity of a loss probability in nftables' numgen.
long loss_parts(double p) { return std::lround(std::clamp(p, 0.0, 1.0) * 10000.0); }

}  // namespace

std::string netns_unavailable(bool faults) {
  if (::geteuid() != 0)
    return "--hosts makes a network namespace per host, veth pairs and a bridge, which needs root (run it as root or "
           "with sudo)";
  if (ip_program().empty()) return "--hosts needs the `ip` command (Debian package iproute2)";
  if (faults && nft_program().empty())
    return "network faults are nftables rules inside the hosts' namespaces and need the `nft` command (Debian package "
           "nftables)";
  return {};
}

std::string netns_name(pid_t pid, const std::string& host) { return "mitlh" + std::to_string(pid) + "-" + host; }
std::string switch_netns_name(pid_t pid) { return "mitlh" + std::to_string(pid) + "sw"; }

pid_t netns_owner(const std::string& name) {
  if (name.rfind("mitlh", 0) != 0) return 0;
  std::size_t i = 5;
  while (i < name.size() && i < 15 && name[i] >= '0' && name[i] <= '9') ++i;
  if (i == 5 || i == name.size()) return 0;
  const std::string rest = name.substr(i);
  const pid_t pid = static_cast<pid_t>(std::stol(name.substr(5, i - 5)));
  if (pid <= 0) return 0;
  if (rest == "sw" || (rest.size() > 1 && rest[0] == '-' && is_host_name(rest.substr(1)))) return pid;
  return 0;
}

std::vector<std::string> list_netns() {
  std::vector<std::string> out;
  if (ip_program().empty()) return out;
  const Ran r = ip({"netns", "list"});
  for (std::size_t b = 0; b < r.output.size();) {
    auto e = r.output.find('\n', b);
    if (e == std::string::npos) e = r.output.size();
    const std::string line = r.output.substr(b, e - b);
    if (!line.empty()) out.push_back(line.substr(0, line.find(' ')));
    b = e + 1;
  }
  return out;
}

void remove_stale_netns() {
  for (const auto& n : list_netns()) {
    const pid_t owner = netns_owner(n);
    if (owner == 0 || owner == ::getpid()) continue;
    if (::kill(owner, 0) == 0 || errno != ESRCH) continue;  // its launcher still runs
    (void)ip({"netns", "delete", n});
  }
}

void NetnsHosts::start_reaper(const std::vector<std::string>& names) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return;  // without one, remove_stale_netns() is the fallback
  // `read` returns at end of file only: nobody ever writes to the pipe. The names are ours
  // (mitlh<pid>-<host>, host names of [A-Za-z0-9_-]) and go as arguments, not as script text.
  std::vector<std::string> argv = {"/bin/sh", "-c",
                                   "ip=\"$1\"; shift; while read -r _; do :; done; "
                                   "for n in \"$@\"; do \"$ip\" netns delete \"$n\" 2>/dev/null; done",
                                   "mitl-netns-reaper", ip_program()};
  argv.insert(argv.end(), names.begin(), names.end());
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  const int null = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  const pid_t pid = ::fork();
  if (pid == 0) {
    // Only async-signal-safe calls until exec.
    ::setsid();
    ::dup2(fds[0], STDIN_FILENO);
    if (null >= 0) {
      ::dup2(null, STDOUT_FILENO);
      ::dup2(null, STDERR_FILENO);
    }
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  if (null >= 0) ::close(null);
  ::close(fds[0]);
  if (pid < 0) {
    ::close(fds[1]);
    return;
  }
  reaper_ = pid;
  reaper_fd_ = fds[1];
}

NetnsHosts::NetnsHosts(const HostsFile& hosts) : hosts_(hosts), pid_(::getpid()) {
  const std::string sw = switch_netns_name(pid_);
  {
    std::vector<std::string> names;
    for (const HostSpec& h : hosts.hosts) names.push_back(netns_name(pid_, h.name));
    names.push_back(sw);
    start_reaper(names);
  }
  const std::string prefix = "/" + std::to_string(hosts.prefix);
  std::vector<std::vector<std::string>> steps = {{"netns", "add", sw},
                                                 {"-n", sw, "link", "add", "br0", "type", "bridge", "mcast_snooping", "0"},
                                                 {"-n", sw, "link", "set", "br0", "up"}};
  for (std::size_t i = 0; i < hosts.hosts.size(); ++i) {
    const HostSpec& h = hosts.hosts[i];
    const std::string ns = netns_name(pid_, h.name), port = "p" + std::to_string(i);
    for (auto& s : std::vector<std::vector<std::string>>{
             {"netns", "add", ns},
             // Both ends are made inside the run's namespaces: none ever exists in this one.
             {"-n", ns, "link", "add", "eth0", "type", "veth", "peer", "name", port, "netns", sw},
             {"-n", ns, "addr", "add", format_ipv4(h.address) + prefix, "dev", "eth0"},
             {"-n", ns, "link", "set", "lo", "up"},
             {"-n", ns, "link", "set", "eth0", "up"},
             {"-n", sw, "link", "set", port, "master", "br0", "up"}})
      steps.push_back(std::move(s));
  }
  for (const auto& s : steps) {
    const Ran r = ip(s);
    if (r.code == 0) {
      if (s.size() == 3 && s[0] == "netns" && s[1] == "add") made_.push_back(s[2]);
      continue;
    }
    std::vector<std::string> argv = s;
    argv.insert(argv.begin(), "ip");
    const std::string why = describe(argv, r);
    destroy();
    if (r.output.find("Operation not permitted") != std::string::npos)
      throw Exit{kBadInput, "mitl launch: --hosts: " + why + " (needs CAP_SYS_ADMIN and CAP_NET_ADMIN)"};
    throw Exit{70, "mitl launch: --hosts: " + why};
  }
}

NetnsHosts::~NetnsHosts() { destroy(); }

std::string NetnsHosts::netns(const std::string& host) const { return netns_name(pid_, host); }

std::vector<std::string> NetnsHosts::inside(const std::string& host, const std::vector<std::string>& argv) const {
  std::vector<std::string> out = {ip_program(), "netns", "exec", netns(host)};
  out.insert(out.end(), argv.begin(), argv.end());
  return out;
}

void NetnsHosts::set_loss(const std::string& host, double p) {
  const std::string n = std::to_string(loss_parts(p));
  const std::string script =
      "table inet mitl_netloss {\n"
      "  chain in { type filter hook input priority 0; policy accept; iifname \"eth0\" numgen random mod 10000 < " +
      n + " counter drop; }\n" +
      "  chain out { type filter hook output priority 0; policy accept; oifname \"eth0\" numgen random mod 10000 < " +
      n + " counter drop; }\n}\n";
  const Ran r = nft_in(netns(host), script);
  if (r.code != 0) throw Exit{70, "mitl launch: netloss on host " + host + ": nft failed: " + r.output};
}

void NetnsHosts::partition(const std::string& host) {
  if (cut_[host]++ > 0) return;
  // Priority -10: before the loss table, so a partitioned host's packets are all dropped here.
  const std::string script =
      "table inet mitl_partition {\n"
      "  chain in { type filter hook input priority -10; policy accept; iifname \"eth0\" counter drop; }\n"
      "  chain out { type filter hook output priority -10; policy accept; oifname \"eth0\" counter drop; }\n}\n";
  const Ran r = nft_in(netns(host), script);
  if (r.code != 0) std::cerr << "mitl launch: partition of host " << host << ": nft failed: " << r.output << "\n";
}

long NetnsHosts::dropped(const std::string& host, const std::string& table) const {
  const Ran r = run({ip_program(), "netns", "exec", netns(host), nft_program(), "list", "table", "inet", table});
  if (r.code != 0) return -1;
  long sum = 0;
  for (std::size_t p = r.output.find("packets "); p != std::string::npos; p = r.output.find("packets ", p + 8))
    sum += std::atol(r.output.c_str() + p + 8);
  return sum;
}

std::pair<long, long> NetnsHosts::eth0_packets(const std::string& host) const {
  const Ran r = ip({"-n", netns(host), "-s", "-j", "link", "show", "dev", "eth0"});
  const auto j = nlohmann::json::parse(r.output, nullptr, false);
  if (r.code != 0 || j.is_discarded() || !j.is_array() || j.empty() || !j[0].contains("stats64")) return {-1, -1};
  return {j[0]["stats64"]["rx"]["packets"].get<long>(), j[0]["stats64"]["tx"]["packets"].get<long>()};
}

long NetnsHosts::heal(const std::string& host) {
  auto it = cut_.find(host);
  if (it == cut_.end() || it->second == 0 || --it->second > 0) return 0;
  const long n = dropped(host, "mitl_partition");
  const Ran r = nft_in(netns(host), "delete table inet mitl_partition\n");
  if (r.code != 0) std::cerr << "mitl launch: healing host " << host << ": nft failed: " << r.output << "\n";
  return n;
}

void NetnsHosts::destroy() {
  // Hosts first, then the switch; each deletion takes its veth ends (and their peers) along.
  for (auto it = made_.rbegin(); it != made_.rend(); ++it) {
    const Ran r = ip({"netns", "delete", *it});
    if (r.code != 0) std::cerr << "mitl launch: cannot delete network namespace " << *it << ": " << r.output << "\n";
  }
  made_.clear();
  cut_.clear();
  if (reaper_fd_ >= 0) {
    ::close(reaper_fd_);  // the reaper finds nothing left to delete, and exits
    reaper_fd_ = -1;
    while (::waitpid(reaper_, nullptr, 0) < 0 && errno == EINTR) {
    }
    reaper_ = -1;
  }
}

}  // namespace mitl::cli
