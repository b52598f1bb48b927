#pragma once
// Running a shell command from a test and collecting what it printed.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace mitl::testing {

struct CommandResult {
  int code = -1;       ///< exit code; -1 when it did not exit normally or could not start
  std::string output;  ///< stdout and stderr together
};

/// Runs `cmd` with /bin/sh and waits for it.
inline CommandResult run_shell(const std::string& cmd) {
  CommandResult r;
  FILE* p = ::popen((cmd + " 2>&1").c_str(), "r");
  if (!p) return r;
  char buf[4096];
  while (std::fgets(buf, sizeof buf, p)) r.output += buf;
  const int st = ::pclose(p);
  r.code = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace mitl::testing
