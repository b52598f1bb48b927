#pragma once
/// \file experiment_summary.hpp
/// Per-cell statistics of a campaign (a cell is a configuration without its seed) and
/// DIR/summary.md: runs, the share of runs in which every mission held with its 95% Wilson
/// interval, the median and 90th percentile of the exchange time with order-statistic
/// confidence intervals, and, for kill/stall faults, how many were detected and how fast.
#include <optional>
#include <string>
#include <vector>

#include "mitl/experiment/campaign.hpp"
#include "mitl/experiment/experiment_stats.hpp"
#include "mitl/experiment/run_matrix.hpp"
#include "mitl/experiment/run_result.hpp"

namespace mitl {

/// A configuration axis with more than one value (the seeds are not one).
struct SweptAxis {
  std::string name;                 ///< "scenario", "transport", "exchange", "lookahead", or a fault kind
  std::vector<std::string> values;  ///< in campaign order
  bool numeric = false;             ///< loss: the values are numbers (a plot's x axis can scale)
};

/// The swept axes: arrivals (numeric) first, then fault axes in file order, then exchange,
/// agile strategy, lookahead, transport and scenario.
[[nodiscard]] std::vector<SweptAxis> swept_axes(const Campaign& c);

/// The value of axis `name` for `run`.
[[nodiscard]] std::string axis_value(const Campaign& c, const RunConfig& run, const std::string& name);

/// One cell.
struct CellSummary {
  std::string cell_key;
  /// The value of every swept axis, in swept_axes() order.
  std::vector<std::string> values;
  std::size_t runs = 0;      ///< runs of the cell in the matrix
  std::size_t finished = 0;  ///< of these, finished (with a result)
  std::size_t held = 0;      ///< finished runs in which every mission held (status held)
  std::size_t failed = 0;    ///< finished runs that failed or timed out
  ConfidenceInterval held_ci;          ///< wilson_interval(held, finished)
  std::size_t exchange_n = 0;  ///< finished runs with an exchange time
  std::optional<QuantileEstimate> exchange_median;  ///< of the exchange time (time units)
  std::optional<QuantileEstimate> exchange_p90;
  std::size_t process_faults = 0;   ///< kill/stall faults over the finished runs
  std::size_t faults_detected = 0;  ///< of these, the robot was dropped
  std::vector<double> latencies;    ///< each finished run's detection latency (time units), matrix order
  std::optional<QuantileEstimate> latency_median;
  /// Online tasks over the finished runs (RunMetrics): how many, whose own part was taken,
  /// that held, the requests they produced and how many were delivered, and the delivery
  /// latencies of all of them pooled (time units) with the median and 90th percentile.
  std::size_t tasks = 0;
  std::size_t tasks_taken = 0;
  std::size_t tasks_held = 0;
  std::size_t task_requests = 0;
  std::size_t task_delivered = 0;
  std::vector<double> task_latencies;
  std::optional<QuantileEstimate> task_latency_median;
  std::optional<QuantileEstimate> task_latency_p90;
};

/// The cells in order of their first run in the matrix. Precondition: results.size() ==
/// runs.size() (nullopt: not finished).
[[nodiscard]] std::vector<CellSummary> summarize(const Campaign& c, const std::vector<RunConfig>& runs,
                                                 const std::vector<std::optional<RunResult>>& results);

/// summary.md: a heading, what was run, and one table row per cell. `plots` (file names
/// relative to the summary) are linked below the table. Deterministic: no wall times.
[[nodiscard]] std::string summary_markdown(const Campaign& c, const std::vector<RunConfig>& runs,
                                           const std::vector<std::optional<RunResult>>& results,
                                           const std::vector<std::string>& plots);

}  // namespace mitl
