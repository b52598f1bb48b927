#pragma once
/// \file process_group.hpp
/// Child processes of `mitl launch`: spawn with stdout to a pipe or a file, signal, reap, and
/// make sure none outlives the launcher.
#include <sys/types.h>

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mitl::cli {

/// One spawned child.
struct Child {
  std::string name;
  pid_t pid = -1;
  int stdout_fd = -1;            ///< read end of its stdout pipe, -1 when it goes to a file
  std::optional<int> exit_code;  ///< once reaped: exit status, or 128 + signal
  long peak_rss_kb = 0;          ///< once reaped: maximum resident set size (getrusage)
  bool own_group = false;        ///< leads a process group of its own (pgid == pid)
};

/// Owns the children: the destructor kills (SIGKILL) and reaps every one still running.
class ProcessGroup {
 public:
  ProcessGroup() = default;
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;
  ~ProcessGroup();

  /// Starts argv[0] with argv. stdout goes to a pipe when `pipe_stdout`, else to `log_file`;
  /// stderr always goes to `log_file`. With `own_group` the child leads a new process group
  /// (its descendants stay in it unless they move), which signal_group(), wait_all() and the
  /// destructor then kill as a whole. Throws std::runtime_error when fork/exec setup fails.
  Child& spawn(const std::string& name, const std::vector<std::string>& argv, const std::string& log_file,
               bool pipe_stdout, bool own_group = false);

  /// Reaps children that have exited (non-blocking). Returns true when `name` has exited.
  bool reap(const std::string& name);
  /// Sends `sig` to the child if it is still running.
  void signal(const std::string& name, int sig);
  /// Sends `sig` to the child's whole process group (its own, see spawn), even after the child
  /// itself has exited: descendants it left behind are still in the group.
  void signal_group(const std::string& name, int sig);
  /// Waits until every child has exited or `timeout` passes, then SIGKILLs the rest.
  void wait_all(std::chrono::milliseconds timeout);

  [[nodiscard]] Child& child(const std::string& name) { return children_.at(name); }
  [[nodiscard]] std::map<std::string, Child>& children() { return children_; }

 private:
  std::map<std::string, Child> children_;
};

}  // namespace mitl::cli
