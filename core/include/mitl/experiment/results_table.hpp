#pragma once
/// \file results_table.hpp
/// DIR/results.csv and DIR/results.json: one row per run in matrix order (whatever order the
/// runs finished in), the configuration columns first, then the outcome and the metrics
/// (docs/experiment.md lists every column). Both are pure functions of the campaign and the
/// results, so an interrupted campaign finished with --resume gives the same files as an
/// uninterrupted one, apart from the wall_s column.
#include <optional>
#include <string>
#include <vector>

#include "mitl/experiment/campaign.hpp"
#include "mitl/experiment/run_matrix.hpp"
#include "mitl/experiment/run_result.hpp"

namespace mitl {

/// The column names, in order: run, scenario, mode, transport, exchange, lookahead, one per
/// fault axis (named by its kind, in file order), seed, status, exit_code, all_held, one
/// verdict_<R> per robot with a mission in any scenario (first appearance order), collected,
/// delivered, accepted, rejected, exchange_end_tick, exchange_time, drops, dropped,
/// process_faults, faults_detected, detection_latency, lost, lost_to_fault, rounds,
/// agent_steps, ticks, wall_s, trace.
[[nodiscard]] std::vector<std::string> result_columns(const Campaign& c);

/// `results[i]` is the result of `runs[i]`, nullopt when that run has not finished (its row is
/// left out). Precondition: results.size() == runs.size().
/// CSV (RFC 4180: comma-separated, a header line, fields with a comma, quote or line break
/// quoted, "\n" line ends): booleans true/false, empty fields for missing values, lists (dropped)
/// joined with ';', exchange_time and detection_latency with 6 significant digits, wall_s with 3
/// decimals.
[[nodiscard]] std::string results_csv(const Campaign& c, const std::vector<RunConfig>& runs,
                                      const std::vector<std::optional<RunResult>>& results);

/// JSON: {"format": "mitl-experiment/1", "campaign", "mode", "runs_total", "runs_finished",
/// "complete", "columns": [...], "runs": [{column: value, ...}, ...]} with typed values (null
/// for missing, dropped as an array), 2-space indent, trailing newline.
[[nodiscard]] std::string results_json(const Campaign& c, const std::vector<RunConfig>& runs,
                                       const std::vector<std::optional<RunResult>>& results);

}  // namespace mitl
