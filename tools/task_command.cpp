// `mitl task`: gives a running world a task for one of its heavy robots (live injection,
// docs/design.md §3c). The DDS participant is mitl-operator's: `mitl` itself links no DDS, so
// this only finds that executable and runs it with the same arguments.
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "cli_support.hpp"
#include "command.hpp"

namespace mitl::cli {

Runner add_task(CLI::App& app) {
  CLI::App* sub = app.add_subcommand(
      "task", "Give a running world a task: mitl task S --robot R \"FORMULA\" [--domain N] (proves $MITL_RUN_ID; "
              "runs mitl-operator, see its --help)");
  sub->prefix_command();  // every argument is mitl-operator's
  return [sub]() -> int {
    namespace fs = std::filesystem;
    std::vector<fs::path> candidates;
    if (const char* env = std::getenv("MITL_BIN_DIR")) candidates.push_back(fs::path(env) / "mitl-operator");
    std::error_code ec;
    const fs::path self = fs::read_symlink("/proc/self/exe", ec).parent_path();
    candidates.push_back(self / ".." / "operator" / "mitl-operator");
    candidates.push_back(self / "mitl-operator");
    for (const fs::path& c : candidates) {
      if (::access(c.c_str(), X_OK) != 0) continue;
      const std::string exe = fs::weakly_canonical(c).string();
      std::vector<std::string> args = {exe};
      for (const std::string& a : sub->remaining()) args.push_back(a);
      std::vector<char*> argv;
      for (std::string& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(exe.c_str(), argv.data());
      throw Exit{70, "mitl task: cannot run " + exe + ": " + std::strerror(errno)};
    }
    throw Exit{2, "mitl task: cannot find mitl-operator (set MITL_BIN_DIR; this build may have no DDS)"};
  };
}

}  // namespace mitl::cli
