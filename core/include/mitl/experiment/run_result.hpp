#pragma once
/// \file run_result.hpp
/// The outcome of one run as DIR/runs/<run-id>/result.json holds it (written once the run has
/// finished, read back on --resume and for the results files).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/base/result.hpp"
#include "mitl/experiment/run_matrix.hpp"
#include "mitl/experiment/run_metrics.hpp"

namespace mitl {

/// How a run ended.
enum class RunStatus {
  Held,      ///< exit 0: every mission held
  Violated,  ///< exit 1: some mission did not hold
  Failed,    ///< any other exit code, or no readable trace
  Timeout,   ///< killed by the runner at the campaign's timeout_s
};

/// "held", "violated", "failed", "timeout".
[[nodiscard]] const char* to_string(RunStatus s);

/// One finished run.
struct RunResult {
  std::string id;          ///< RunConfig::id
  std::string config_key;  ///< RunConfig::config_key
  RunStatus status = RunStatus::Failed;
  int exit_code = 0;       ///< of the `mitl` subprocess; 128 + signal when killed
  std::optional<RunMetrics> metrics;  ///< measured on the trace; nullopt when there is none
  std::string error;       ///< why there are no metrics (for humans), else empty
  double wall_s = 0;       ///< wall time of the subprocess (the one non-deterministic value)
  std::string trace;       ///< the trace, relative to the experiment directory; empty when none
  std::vector<std::string> command;  ///< the subprocess's arguments (informational)
};

/// The status an exit code and a measurement give: Held for exit 0 with every mission held,
/// Violated for exit 1 with a trace, Failed otherwise (Timeout is the runner's to say).
[[nodiscard]] RunStatus status_of(int exit_code, const std::optional<RunMetrics>& metrics);

/// result.json: {"format": "mitl-experiment-run/1", "id", "config", "status", "exit_code",
/// "wall_s", "trace", "error", "command", "metrics": {...} | null}, 2-space indent, trailing
/// newline. Every double is written so that it reads back to the same value.
[[nodiscard]] std::string write_run_result(const RunResult& r);

/// Reads a result.json. Fails (a sentence) when it is not one, or when its id or config key
/// differ from `expected`'s (the campaign changed: the run must run again).
[[nodiscard]] Result<RunResult, std::string> read_run_result(std::string_view json_text, const RunConfig& expected);

}  // namespace mitl
