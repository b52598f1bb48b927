#pragma once
/// \file experiment_runner.hpp
/// Runs the matrix of a campaign for `mitl experiment`: each run a subprocess of this same
/// `mitl` binary in a process group of its own, at most `jobs` at a time, with a per-run
/// timeout, a progress line on stderr, and each finished run written at once (atomically) as
/// DIR/runs/<run-id>/result.json. SIGINT/SIGTERM stop it cleanly: no run is started any more,
/// the running ones are killed (their whole process groups) and the finished ones are kept.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "mitl/experiment/campaign.hpp"
#include "mitl/experiment/run_matrix.hpp"
#include "mitl/experiment/run_result.hpp"

namespace mitl::cli {

struct ExperimentOptions {
  std::string out;          ///< the experiment directory (runs/ goes inside)
  std::string mitl;         ///< the `mitl` executable the runs start
  int jobs = 1;             ///< parallel runs, >= 1
  bool resume = false;      ///< skip runs whose result.json is there and is for their configuration
  double timeout_s = 300;   ///< per-run wall limit; then the run's group is killed (status timeout)
  int domain_base = 1;      ///< launch: runs use DDS domains from here on, one per parallel slot
  /// Runs that are not `mitl sim`/`mitl launch` (mode planning, planning_study.hpp): when set,
  /// the arguments of a run's `mitl` subprocess (instead of run_arguments()) ...
  std::function<std::vector<std::string>(const RunConfig& run, const std::string& dir)> arguments;
  /// ... and how a run that ended (not timed out) is measured from its directory instead of
  /// its trace: it sets the result's status, trace (the file it read, relative to `out`) and
  /// error. `exit_code` is the subprocess's.
  std::function<void(const RunConfig& run, const std::string& dir, int exit_code, RunResult& result)> measure;
};

struct ExperimentOutcome {
  /// One slot per run, matrix order; nullopt: not finished (interrupted before or during it).
  std::vector<std::optional<RunResult>> results;
  bool interrupted = false;   ///< SIGINT or SIGTERM arrived
  std::size_t resumed = 0;    ///< runs taken from an earlier invocation (--resume)
  std::size_t ran = 0;        ///< runs finished by this invocation
};

/// Runs every run of `runs` that is not already finished (with --resume), as described above.
/// The DDS domains of launch runs are chosen once, one per slot, skipping domains whose
/// shared-memory port range (Fast DDS: 7400 + 250 * domain ...) is in use, so parallel runs never
/// share one; after a launch run was killed its domain's stale port segments are removed.
/// Throws Exit{kBadInput} when DIR cannot be written or no free domains are left.
ExperimentOutcome run_experiment(const Campaign& c, const std::vector<RunConfig>& runs, const ExperimentOptions& o);

/// Writes `text` to `path` atomically: a temporary file next to it, then rename(2). Throws
/// Exit{kBadInput} when it cannot.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace mitl::cli
