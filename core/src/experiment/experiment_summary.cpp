#include "mitl/experiment/experiment_summary.hpp"

#include <cstdio>
#include <map>

#include "mitl/base/error.hpp"

namespace mitl {
namespace {

std::string num(double v, int significant = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  return buf;
}

std::string percent(double share) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f%%", 100 * share);
  return buf;
}

std::string estimate(const std::optional<QuantileEstimate>& q) {
  if (!q) return "–";
  return num(q->value) + " [" + (q->lo ? num(*q->lo) : "-∞") + ", " + (q->hi ? num(*q->hi) : "∞") + "]";
}

}  // namespace

std::vector<SweptAxis> swept_axes(const Campaign& c) {
  std::vector<SweptAxis> out;
  if (c.arrivals.size() > 1) out.push_back({"arrivals", c.arrivals, true});
  for (const FaultAxis& a : c.faults) {
    if (a.values.size() < 2) continue;
    SweptAxis s{std::string(fault_kind_info(a.kind).name), {}, a.kind == FaultKind::Loss};
    for (const FaultValue& v : a.values) s.values.push_back(v.text());
    out.push_back(std::move(s));
  }
  if (c.exchanges.size() > 1) out.push_back({"exchange", c.exchanges, false});
  if (c.agile_strategies.size() > 1) out.push_back({"agile_strategy", c.agile_strategies, false});
  if (c.lookaheads.size() > 1) out.push_back({"lookahead", c.lookaheads, false});
  if (c.transports.size() > 1) out.push_back({"transport", c.transports, false});
  if (c.scenarios.size() > 1) {
    SweptAxis s{"scenario", {}, false};
    for (const CampaignScenario& sc : c.scenarios) s.values.push_back(sc.label);
    out.push_back(std::move(s));
  }
  return out;
}

std::string axis_value(const Campaign& c, const RunConfig& run, const std::string& name) {
  if (name == "scenario") return c.scenarios.at(run.scenario).label;
  if (name == "transport") return run.transport;
  if (name == "exchange") return run.exchange;
  if (name == "agile_strategy") return run.agile_strategy;
  if (name == "lookahead") return run.lookahead;
  if (name == "arrivals") return run.arrivals;
  for (std::size_t a = 0; a < c.faults.size(); ++a)
    if (fault_kind_info(c.faults[a].kind).name == name) return run.faults.at(a).text();
  throw InvalidArgument("axis_value: no axis named " + name);
}

std::vector<CellSummary> summarize(const Campaign& c, const std::vector<RunConfig>& runs,
                                   const std::vector<std::optional<RunResult>>& results) {
  if (runs.size() != results.size()) throw InvalidArgument("summarize: one result slot per run is required");
  const std::vector<SweptAxis> axes = swept_axes(c);
  std::vector<CellSummary> cells;
  std::map<std::string, std::size_t> index;
  std::vector<std::vector<double>> exchange(0);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunConfig& run = runs[i];
    auto [it, fresh] = index.emplace(run.cell_key, cells.size());
    if (fresh) {
      CellSummary cell;
      cell.cell_key = run.cell_key;
      for (const SweptAxis& a : axes) cell.values.push_back(axis_value(c, run, a.name));
      cells.push_back(std::move(cell));
      exchange.emplace_back();
    }
    CellSummary& cell = cells[it->second];
    ++cell.runs;
    if (!results[i]) continue;
    const RunResult& r = *results[i];
    ++cell.finished;
    if (r.status == RunStatus::Held) ++cell.held;
    if (r.status == RunStatus::Failed || r.status == RunStatus::Timeout) ++cell.failed;
    if (!r.metrics) continue;
    if (r.metrics->exchange_time) exchange[it->second].push_back(*r.metrics->exchange_time);
    cell.process_faults += static_cast<std::size_t>(r.metrics->process_faults);
    cell.faults_detected += static_cast<std::size_t>(r.metrics->faults_detected);
    if (r.metrics->detection_latency) cell.latencies.push_back(*r.metrics->detection_latency);
    const RunMetrics& m = *r.metrics;
    cell.tasks += static_cast<std::size_t>(m.tasks);
    cell.tasks_taken += static_cast<std::size_t>(m.tasks_taken);
    cell.tasks_held += static_cast<std::size_t>(m.tasks_held);
    cell.task_requests += static_cast<std::size_t>(m.task_requests);
    cell.task_delivered += static_cast<std::size_t>(m.task_delivered);
    cell.task_latencies.insert(cell.task_latencies.end(), m.task_latencies.begin(), m.task_latencies.end());
  }
  for (std::size_t k = 0; k < cells.size(); ++k) {
    CellSummary& cell = cells[k];
    cell.held_ci = wilson_interval(cell.held, cell.finished);
    cell.exchange_n = exchange[k].size();
    if (!exchange[k].empty()) {
      cell.exchange_median = quantile_with_ci(exchange[k], 0.5);
      cell.exchange_p90 = quantile_with_ci(exchange[k], 0.9);
    }
    if (!cell.latencies.empty()) cell.latency_median = quantile_with_ci(cell.latencies, 0.5);
    if (!cell.task_latencies.empty()) {
      cell.task_latency_median = quantile_with_ci(cell.task_latencies, 0.5);
      cell.task_latency_p90 = quantile_with_ci(cell.task_latencies, 0.9);
    }
  }
  return cells;
}

std::string summary_markdown(const Campaign& c, const std::vector<RunConfig>& runs,
                             const std::vector<std::optional<RunResult>>& results, const std::vector<std::string>& plots) {
  const std::vector<SweptAxis> axes = swept_axes(c);
  const std::vector<CellSummary> cells = summarize(c, runs, results);
  std::size_t finished = 0;
  for (const auto& r : results) finished += r ? 1 : 0;
  bool process_faults = false;
  for (const CellSummary& cell : cells) process_faults = process_faults || cell.process_faults > 0;
  bool tasks = false;
  for (const CellSummary& cell : cells) tasks = tasks || cell.tasks > 0;
  auto share = [](std::size_t part, std::size_t whole) {
    return whole == 0 ? std::string("–") : percent(static_cast<double>(part) / static_cast<double>(whole));
  };

  std::string out = "# Experiment " + c.name + "\n\n";
  out += "Campaign `" + c.file + "`, mode " + to_string(c.mode) + ": " + std::to_string(runs.size()) + " runs in " +
         std::to_string(cells.size()) + " cells of " + std::to_string(c.seeds.size()) + " seeds; " +
         std::to_string(finished) + " finished" + (finished == runs.size() ? "" : " (incomplete: run again with --resume)") +
         ".\n\n";
  out += "Held: runs in which every mission held, with the 95% Wilson interval. Exchange time: when the request "
         "exchange ended (time units), over the runs that exchanged; median and 90th percentile with 95% "
         "order-statistic (binomial) confidence intervals, ∞ where too few runs bound it.";
  if (process_faults)
    out += " Detected: kill/stall faults whose robot the world dropped; latency: drop tick minus fault tick "
           "(time units), median with its interval.";
  if (tasks)
    out += " Tasks: online tasks over the cell's runs; taken: their own part was accepted; held: the task's "
           "formula holds on the run (Monitor); delivered: the requests they produced that reached their robot; "
           "latency: delivery tick minus the task's tick (time units), pooled over the cell's requests.";
  out += "\n\n|";
  for (const SweptAxis& a : axes) out += " " + a.name + " |";
  out += " runs | held | held share [95% CI] | exchanged | exchange time median [95% CI] | p90 [95% CI] |";
  if (process_faults) out += " detected | detection latency median [95% CI] |";
  if (tasks) out += " tasks | taken | held | delivered | latency median [95% CI] | p90 [95% CI] |";
  out += "\n|";
  for (std::size_t i = 0; i < axes.size(); ++i) out += "---|";
  out += "---:|---:|---|---:|---|---|";
  if (process_faults) out += "---:|---|";
  if (tasks) out += "---:|---:|---:|---:|---|---|";
  out += "\n";
  for (const CellSummary& cell : cells) {
    out += "|";
    for (const std::string& v : cell.values) out += " " + v + " |";
    out += " " + std::to_string(cell.finished) + (cell.finished == cell.runs ? "" : "/" + std::to_string(cell.runs)) +
           " | " + std::to_string(cell.held) + " | ";
    out += cell.finished == 0 ? "–"
                              : percent(static_cast<double>(cell.held) / static_cast<double>(cell.finished)) + " [" +
                                    percent(cell.held_ci.lo) + ", " + percent(cell.held_ci.hi) + "]";
    out += " | " + std::to_string(cell.exchange_n) + " | " + estimate(cell.exchange_median) + " | " +
           estimate(cell.exchange_p90) + " |";
    if (process_faults)
      out += " " + std::to_string(cell.faults_detected) + "/" + std::to_string(cell.process_faults) + " | " +
             estimate(cell.latency_median) + " |";
    if (tasks)
      out += " " + std::to_string(cell.tasks) + " | " + share(cell.tasks_taken, cell.tasks) + " | " +
             share(cell.tasks_held, cell.tasks) + " | " + std::to_string(cell.task_delivered) + "/" +
             std::to_string(cell.task_requests) + " | " + estimate(cell.task_latency_median) + " | " +
             estimate(cell.task_latency_p90) + " |";
    out += "\n";
  }
  std::size_t failed = 0;
  for (const CellSummary& cell : cells) failed += cell.failed;
  if (failed > 0)
    out += "\n" + std::to_string(failed) + " run(s) failed or timed out (status in results.csv); they count as runs "
           "in which not every mission held.\n";
  if (!plots.empty()) {
    out += "\n";
    for (const std::string& p : plots) out += "![" + p + "](" + p + ")\n";
  }
  return out;
}

}  // namespace mitl
