#pragma once
// Child processes of the tests that run real processes: one in a process group of its own, and
// a watch that records, from /proc, which pid each process of a `mitl launch` has.
#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace mitl::testing {

/// The whole file at `p`; empty when it cannot be read. Never throws: files under /proc vanish
/// between open and read when their process exits (the read then fails with ESRCH, which a
/// streambuf iterator reports by throwing), and ProcessWatch reads them on a thread of its own.
inline std::string slurp(const std::filesystem::path& p) {
  try {
    std::ifstream f(p);
    return {std::istreambuf_iterator<char>(f), {}};
  } catch (const std::exception&) {
    return {};
  }
}

/// Every thread's stack of the running process `pid`, from gdb in batch mode ("" when gdb is
/// missing or cannot attach). For the message of a test that found a process hung: a hang seen
/// once in CI is then diagnosed from the log instead of waiting for it to come back.
inline std::string thread_backtraces(int pid) {
  if (!std::filesystem::exists("/usr/bin/gdb")) return {};
  char tmpl[] = "/tmp/mitl-gdb-XXXXXX";
  const int fd = ::mkstemp(tmpl);
  if (fd < 0) return {};
  ::close(fd);
  const std::string cmd = "timeout 60 /usr/bin/gdb -batch -nx -p " + std::to_string(pid) +
                          " -ex 'thread apply all bt 30' >" + tmpl + " 2>&1 </dev/null";
  (void)std::system(cmd.c_str());
  std::string out = slurp(tmpl);
  std::filesystem::remove(tmpl);
  return out;
}

/// A child process in a process group of its own, stdout and stderr to `output` (none: the
/// test's own). It dies with the test (PR_SET_PDEATHSIG); its whole group is killed if it still
/// runs at destruction.
class Child {
 public:
  explicit Child(std::vector<std::string> argv, const std::optional<std::filesystem::path>& output = std::nullopt) {
    std::vector<char*> args;
    for (std::string& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    const int out = output ? ::open(output->c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644) : -1;
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ == 0) {
      // Only async-signal-safe calls until exec: the parent may have threads.
      ::setpgid(0, 0);
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent || (output && out < 0)) ::_exit(127);
      if (output && (::dup2(out, STDOUT_FILENO) < 0 || ::dup2(out, STDERR_FILENO) < 0)) ::_exit(127);
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    if (out >= 0) ::close(out);
    if (pid_ > 0) ::setpgid(pid_, pid_);  // also here: no race with the child's own call
  }
  ~Child() {
    if (pid_ > 0 && !code_) {
      ::kill(-pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  [[nodiscard]] pid_t pid() const { return pid_; }

  /// Exit code (128 + signal when killed) once it has exited; nullopt if it runs past `timeout`.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!code_) {
      int st = 0;
      if (::waitpid(pid_, &st, WNOHANG) == pid_) {
        code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
      } else if (std::chrono::steady_clock::now() >= deadline) {
        break;
      } else {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    return code_;
  }

  void signal(int sig) const { ::kill(pid_, sig); }
  void kill_group() const { ::kill(-pid_, SIGKILL); }

 private:
  pid_t pid_ = -1;
  std::optional<int> code_;
};

/// Records which pid each process of a launch has ("world", "R0", ...), from /proc: the
/// processes of the launch's process group, named by executable and --robot. The trace's own
/// record of pids comes over the wire, so it is what is being checked, not a source of truth.
class ProcessWatch {
 public:
  explicit ProcessWatch(pid_t group) : group_(group), thread_([this] { loop(); }) {}
  ~ProcessWatch() { stop(); }
  ProcessWatch(const ProcessWatch&) = delete;
  ProcessWatch& operator=(const ProcessWatch&) = delete;

  /// Ends the watch; seen() is complete and stable afterwards.
  void stop() {
    done_ = true;
    if (thread_.joinable()) thread_.join();
  }
  /// name -> every pid seen under that name (one, unless something is very wrong).
  [[nodiscard]] const std::map<std::string, std::set<int>>& seen() const { return seen_; }

 private:
  void loop() {
    while (!done_) {
      scan();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  void scan() {
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
      const std::string name = e.path().filename().string();
      if (name.find_first_not_of("0123456789") != std::string::npos) continue;
      const int pid = std::stoi(name);
      if (pid == group_) continue;
      // /proc/<pid>/stat: "pid (comm) state ppid pgrp ..."; comm may hold spaces.
      const std::string stat = slurp(e.path() / "stat");
      const auto close = stat.rfind(')');
      if (close == std::string::npos) continue;
      std::istringstream fields(stat.substr(close + 1));
      std::string state;
      int ppid = 0, pgrp = 0;
      if (!(fields >> state >> ppid >> pgrp) || pgrp != group_) continue;
      std::vector<std::string> argv;
      std::istringstream cmd(slurp(e.path() / "cmdline"));
      for (std::string a; std::getline(cmd, a, '\0');) argv.push_back(a);
      if (argv.empty()) continue;
      const std::string exe = std::filesystem::path(argv[0]).filename().string();
      if (exe == "mitl-world") seen_["world"].insert(pid);
      for (std::size_t i = 0; i + 1 < argv.size(); ++i) {
        if ((exe == "mitl-heavy" || exe == "mitl-agile") && argv[i] == "--robot") seen_[argv[i + 1]].insert(pid);
      }
    }
  }

  pid_t group_;
  std::atomic<bool> done_{false};
  std::map<std::string, std::set<int>> seen_;  // written by the thread until stop()
  std::thread thread_;
};

}  // namespace mitl::testing
