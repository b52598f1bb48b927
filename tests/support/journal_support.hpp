#pragma once
// Shared by the journal and restart tests: a temporary directory that removes itself, and the
// JournalHeader a test run records.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mitl/formula/verdict.hpp"
#include "mitl/journal/journal_writer.hpp"
#include "mitl/world/world.hpp"

namespace mitl::testing {

/// A fresh directory under the system's temporary one, named after `tag` and the pid.
struct TempDir {
  explicit TempDir(const std::string& tag)
      : path(std::filesystem::temp_directory_path() / (tag + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path);
  }
  ~TempDir() { std::filesystem::remove_all(path); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  std::filesystem::path path;
};

/// A file's bytes.
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// What a run of `sc` (loaded from `yaml`) with `faults` records in its journal's /mitl/run.
inline JournalHeader journal_header(const Scenario& sc, const std::string& yaml, const WorldFaults& faults,
                                    const std::string& writer, bool lookahead = true) {
  JournalHeader h;
  h.writer = writer;
  h.scenario_file = writer + ".yaml";
  h.scenario_yaml = yaml;
  h.exchange = sc.exchange;
  h.agile_strategy = sc.agile_strategy;
  h.loss = faults.loss;
  h.seed = faults.seed;
  h.delay = faults.delay;
  h.lookahead = lookahead;
  h.end_tick = default_end_tick(sc);
  return h;
}

}  // namespace mitl::testing
