#include "mitl/experiment/results_table.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "mitl/base/error.hpp"
#include "table_value.hpp"

namespace mitl {
namespace {

using Json = nlohmann::ordered_json;

using Value = detail::TableValue;
using detail::boolean;
using detail::csv_field;
using detail::csv_text;
using detail::integer;
using detail::json_value;
using detail::list;
using detail::none;
using detail::opt;
using detail::real;
using detail::text;

std::vector<std::string> mission_robots(const Campaign& c) {
  std::vector<std::string> out;
  for (const CampaignScenario& s : c.scenarios)
    for (const std::string& r : s.mission_robots)
      if (std::find(out.begin(), out.end(), r) == out.end()) out.push_back(r);
  return out;
}

/// The agile_strategy column exists only for campaigns with the key (older tables keep their shape).
bool strategy_column(const Campaign& c) {
  return !c.agile_strategies.empty() && c.agile_strategies != std::vector<std::string>{""};
}

/// The arrivals column exists only for campaigns with the key.
bool arrivals_column(const Campaign& c) { return !c.arrivals.empty(); }

/// The task columns exist for campaigns that draw tasks or run scenarios with tasks of their own.
bool task_columns(const Campaign& c) {
  return std::any_of(c.arrivals.begin(), c.arrivals.end(), [](const std::string& a) { return a != "0"; }) ||
         std::any_of(c.scenarios.begin(), c.scenarios.end(), [](const CampaignScenario& s) { return s.has_tasks; });
}

/// The q-quantile (nearest rank) of `v`; nullopt when empty.
std::optional<double> quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * static_cast<double>(v.size())))];
}

std::vector<Value> row(const Campaign& c, const RunConfig& run, const RunResult& r,
                       const std::vector<std::string>& robots) {
  std::vector<Value> v;
  v.push_back(text(run.id));
  v.push_back(text(c.scenarios.at(run.scenario).label));
  v.push_back(text(to_string(c.mode)));
  v.push_back(text(run.transport));
  v.push_back(text(run.exchange));
  if (strategy_column(c)) v.push_back(text(run.agile_strategy));
  v.push_back(text(run.lookahead));
  if (arrivals_column(c)) v.push_back(text(run.arrivals));
  for (const FaultValue& f : run.faults) v.push_back(text(f.text()));
  v.push_back(integer(static_cast<long long>(run.seed)));
  v.push_back(text(to_string(r.status)));
  v.push_back(integer(r.exit_code));
  const std::optional<RunMetrics>& m = r.metrics;
  v.push_back(m ? boolean(m->all_held) : none());
  for (const std::string& robot : robots) v.push_back(m && m->verdict.count(robot) ? boolean(m->verdict.at(robot)) : none());
  auto count = [&](int RunMetrics::*field) { return m ? integer((*m).*field) : none(); };
  v.push_back(count(&RunMetrics::collected));
  v.push_back(count(&RunMetrics::delivered));
  v.push_back(count(&RunMetrics::accepted));
  v.push_back(count(&RunMetrics::rejected));
  v.push_back(m ? opt(m->exchange_end) : none());
  v.push_back(m ? opt(m->exchange_time) : none());
  v.push_back(m ? integer(static_cast<long long>(m->dropped.size())) : none());
  v.push_back(m ? list(m->dropped) : none());
  v.push_back(count(&RunMetrics::process_faults));
  v.push_back(count(&RunMetrics::faults_detected));
  v.push_back(m ? opt(m->detection_latency) : none());
  v.push_back(count(&RunMetrics::lost));
  v.push_back(count(&RunMetrics::lost_to_fault));
  v.push_back(m ? opt(m->rounds) : none());
  v.push_back(m ? opt(m->agent_steps) : none());
  if (task_columns(c)) {
    v.push_back(count(&RunMetrics::tasks));
    v.push_back(count(&RunMetrics::tasks_taken));
    v.push_back(count(&RunMetrics::tasks_held));
    v.push_back(count(&RunMetrics::task_requests));
    v.push_back(count(&RunMetrics::task_delivered));
    v.push_back(m ? opt(quantile(m->task_latencies, 0.5)) : none());
    v.push_back(m ? opt(quantile(m->task_latencies, 0.9)) : none());
  }
  v.push_back(count(&RunMetrics::ticks));
  v.push_back(real(r.wall_s, 3));
  v.push_back(r.trace.empty() ? none() : text(r.trace));
  return v;
}

void check_sizes(const std::vector<RunConfig>& runs, const std::vector<std::optional<RunResult>>& results) {
  if (runs.size() != results.size()) throw InvalidArgument("results: one result slot per run is required");
}

}  // namespace

std::vector<std::string> result_columns(const Campaign& c) {
  std::vector<std::string> cols = {"run", "scenario", "mode", "transport", "exchange"};
  if (strategy_column(c)) cols.emplace_back("agile_strategy");
  cols.emplace_back("lookahead");
  if (arrivals_column(c)) cols.emplace_back("arrivals");
  for (const FaultAxis& a : c.faults) cols.emplace_back(fault_kind_info(a.kind).name);
  cols.insert(cols.end(), {"seed", "status", "exit_code", "all_held"});
  for (const std::string& r : mission_robots(c)) cols.push_back("verdict_" + r);
  cols.insert(cols.end(), {"collected", "delivered", "accepted", "rejected", "exchange_end_tick", "exchange_time",
                           "drops", "dropped", "process_faults", "faults_detected", "detection_latency", "lost",
                           "lost_to_fault", "rounds", "agent_steps"});
  if (task_columns(c))
    cols.insert(cols.end(), {"tasks", "tasks_taken", "tasks_held", "task_requests", "task_delivered",
                             "task_latency_median", "task_latency_p90"});
  cols.insert(cols.end(), {"ticks", "wall_s", "trace"});
  return cols;
}

std::string results_csv(const Campaign& c, const std::vector<RunConfig>& runs,
                        const std::vector<std::optional<RunResult>>& results) {
  check_sizes(runs, results);
  const std::vector<std::string> robots = mission_robots(c);
  std::string out;
  const std::vector<std::string> cols = result_columns(c);
  for (std::size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + csv_field(cols[i]);
  out += "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!results[i]) continue;
    const std::vector<Value> v = row(c, runs[i], *results[i], robots);
    for (std::size_t k = 0; k < v.size(); ++k) out += (k ? "," : "") + csv_text(v[k]);
    out += "\n";
  }
  return out;
}

std::string results_json(const Campaign& c, const std::vector<RunConfig>& runs,
                         const std::vector<std::optional<RunResult>>& results) {
  check_sizes(runs, results);
  const std::vector<std::string> robots = mission_robots(c);
  const std::vector<std::string> cols = result_columns(c);
  Json rows = Json::array();
  std::size_t finished = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!results[i]) continue;
    ++finished;
    const std::vector<Value> v = row(c, runs[i], *results[i], robots);
    Json r = Json::object();
    for (std::size_t k = 0; k < v.size(); ++k) r[cols[k]] = json_value(v[k]);
    rows.push_back(std::move(r));
  }
  const Json j = {{"format", "mitl-experiment/1"}, {"campaign", c.name},          {"mode", to_string(c.mode)},
                  {"runs_total", runs.size()},     {"runs_finished", finished},   {"complete", finished == runs.size()},
                  {"columns", cols},               {"runs", rows}};
  return j.dump(2) + "\n";
}

}  // namespace mitl
