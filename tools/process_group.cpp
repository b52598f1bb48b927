#include "process_group.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>
#include <thread>

namespace mitl::cli {

Child& ProcessGroup::spawn(const std::string& name, const std::vector<std::string>& argv, const std::string& log_file,
                           bool pipe_stdout, bool own_group) {
  int fds[2] = {-1, -1};
  if (pipe_stdout && ::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const int log = ::open(log_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) throw std::runtime_error("cannot open " + log_file + ": " + std::strerror(errno));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    // Child: only async-signal-safe calls until exec.
    // It dies with its supervisor: a launcher or an experiment killed by SIGKILL (the OOM killer,
    // a timeout's kill of its group) leaves no half-run behind that waits out its time-outs on
    // its own. SIGTERM: the default action for the world and the agents; a `mitl launch` run of
    // `mitl experiment` handles it by stopping its own processes and deleting its network. It
    // survives exec (neither `ip netns exec` nor our programs are set-user-ID). The spawning
    // thread is the main thread in every caller (the death signal follows the thread).
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // the parent died before prctl
    if (own_group) ::setpgid(0, 0);
    ::dup2(pipe_stdout ? fds[1] : log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    ::execv(args[0], args.data());
    const char msg[] = "exec failed\n";
    (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
    ::_exit(127);
  }
  if (own_group) ::setpgid(pid, pid);  // also here: the group exists before spawn() returns
  ::close(log);
  if (pipe_stdout) ::close(fds[1]);
  Child c{name, pid, pipe_stdout ? fds[0] : -1, std::nullopt};
  c.own_group = own_group;
  return children_[name] = c;
}

bool ProcessGroup::reap(const std::string& name) {
  Child& c = children_.at(name);
  if (c.exit_code) return true;
  int status = 0;
  rusage usage{};
  const pid_t r = ::wait4(c.pid, &status, WNOHANG, &usage);
  if (r == c.pid) {
    c.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    c.peak_rss_kb = usage.ru_maxrss;
    return true;
  }
  return false;
}

void ProcessGroup::signal(const std::string& name, int sig) {
  Child& c = children_.at(name);
  if (!reap(name)) ::kill(c.pid, sig);
}

void ProcessGroup::signal_group(const std::string& name, int sig) {
  Child& c = children_.at(name);
  if (c.own_group) ::kill(-c.pid, sig);
  else signal(name, sig);
}

void ProcessGroup::wait_all(std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    bool all = true;
    for (auto& [name, c] : children_) all = reap(name) && all;
    if (all) return;
    if (std::chrono::steady_clock::now() >= until) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (auto& [name, c] : children_)
    if (!reap(name)) {
      const pid_t target = c.own_group ? -c.pid : c.pid;
      ::kill(target, SIGCONT);  // a stopped child must be able to die
      ::kill(target, SIGKILL);
      int status = 0;
      ::waitpid(c.pid, &status, 0);
      c.exit_code = 128 + SIGKILL;
    }
}

ProcessGroup::~ProcessGroup() {
  for (auto& [name, c] : children_) {
    if (c.stdout_fd >= 0) ::close(c.stdout_fd);
    if (!c.exit_code) {
      const pid_t target = c.own_group ? -c.pid : c.pid;
      ::kill(target, SIGCONT);
      ::kill(target, SIGKILL);
      int status = 0;
      ::waitpid(c.pid, &status, 0);
    }
  }
}

}  // namespace mitl::cli
