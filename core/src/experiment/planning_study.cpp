// `mode: planning` (planning_study.hpp): the runs of the timing study, what one run measures,
// its file, the rows, the per-cell statistics and summary.md.
#include "mitl/experiment/planning_study.hpp"

#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numeric>
#include <sstream>

#include "mitl/base/error.hpp"
#include "mitl/experiment/experiment_stats.hpp"
#include "table_value.hpp"

namespace mitl {
namespace {

using Json = nlohmann::ordered_json;

std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string hex8(std::uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%08x", static_cast<unsigned>(h & 0xffffffffu));
  return buf;
}

Json opt_json(const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); }

}  // namespace

// ---- the runs ------------------------------------------------------------------------------

std::vector<PlanningRun> expand_planning(const Campaign& c) {
  if (!c.planning) throw InvalidArgument("expand_planning: not a planning campaign");
  const PlanningCampaign& p = *c.planning;
  std::vector<PlanningRun> out;
  for (int robots : p.robots)
    for (const RegionSize& size : p.region_sizes)
      for (int i = 1; i <= p.instances; ++i) {
        PlanningRun r;
        r.robots = robots;
        r.size = size;
        r.instance = i;
        r.run.index = out.size();
        r.run.seed = p.seed + static_cast<std::uint64_t>(i - 1);
        r.run.cell_key = "mode=planning;style=paper;robots=" + std::to_string(robots) + ";region=" + size.text() +
                         ";central_deadline_s=" + number_text(p.central_deadline_s);
        r.run.config_key = r.run.cell_key + ";seed=" + std::to_string(r.run.seed);
        r.run.id = "paper-r" + std::to_string(robots) + "-" + size.text() + "-s" + std::to_string(r.run.seed) + "-" +
                   hex8(fnv1a64(r.run.config_key));
        out.push_back(std::move(r));
      }
  return out;
}

GeneratorOptions planning_generator_options(int robots, RegionSize size, std::uint64_t seed) {
  GeneratorOptions g;
  g.style = GeneratorStyle::Paper;
  g.robots = robots;
  g.region_rows = size.rows;
  g.region_cols = size.cols;
  g.obstacles = 0;
  g.seed = seed;
  return g;
}

std::vector<std::string> planning_run_arguments(const Campaign& c, const PlanningRun& r, const std::string& out_dir) {
  if (!c.planning) throw InvalidArgument("planning_run_arguments: not a planning campaign");
  return {"planning-run",
          "--robots",
          std::to_string(r.robots),
          "--region-size",
          r.size.text(),
          "--seed",
          std::to_string(r.run.seed),
          "--central-deadline-s",
          number_text(c.planning->central_deadline_s),
          "--out",
          out_dir};
}

const char* to_string(DecentralStatus s) {
  switch (s) {
    case DecentralStatus::Solved: return "solved";
    case DecentralStatus::NoSolution: return "no_solution";
    case DecentralStatus::OutOfBudget: return "out_of_budget";
  }
  return "no_solution";
}

const char* to_string(CentralOutcome s) {
  switch (s) {
    case CentralOutcome::Found: return "found";
    case CentralOutcome::Infeasible: return "infeasible";
    case CentralOutcome::TimedOut: return "timeout";
    case CentralOutcome::OutOfMemory: return "out_of_memory";
    case CentralOutcome::Crashed: return "crashed";
    case CentralOutcome::NotRun: return "not_run";
  }
  return "crashed";
}

// ---- planning.json -------------------------------------------------------------------------

std::string write_planning_measurement(const PlanningMeasurement& m) {
  Json robots = Json::array();
  for (const RobotPlanning& r : m.decentralized) {
    Json path = Json::array();
    for (const auto& [tick, cell] : r.path) path.push_back({tick, cell.row, cell.col});
    robots.push_back({{"robot", r.robot},
                      {"status", to_string(r.status)},
                      {"decompose_s", r.decompose_s},
                      {"synthesis_s", r.synthesis_s},
                      {"independent_task", r.independent_task},
                      {"path", path},
                      {"validated", r.validated}});
  }
  const Json central = {{"status", to_string(m.central.status)},
                        {"time_s", opt_json(m.central.time_s)},
                        {"states", m.central.states},
                        {"exit_code", m.central.exit_code},
                        {"peak_rss_kb", m.central.peak_rss_kb},
                        {"validated", m.central.validated}};
  const Json j = {{"format", "mitl-planning-run/1"},
                  {"robots", m.robots},
                  {"region_size", m.size.text()},
                  {"seed", m.seed},
                  {"central_deadline_s", m.central_deadline_s},
                  {"grid", {m.grid_rows, m.grid_cols}},
                  {"ticks_per_unit", m.ticks_per_unit},
                  {"decentralized", robots},
                  {"central", central}};
  return j.dump(2) + "\n";
}

Result<PlanningMeasurement, std::string> read_planning_measurement(std::string_view json_text) {
  using R = Result<PlanningMeasurement, std::string>;
  const Json j = Json::parse(json_text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return R::failure("not JSON");
  try {
    if (j.at("format") != "mitl-planning-run/1") return R::failure("not a mitl-planning-run/1 file");
    PlanningMeasurement m;
    m.robots = j.at("robots").get<int>();
    const std::string size = j.at("region_size").get<std::string>();
    const auto x = size.find('x');
    if (x == std::string::npos) return R::failure("region_size '" + size + "' is not ROWSxCOLS");
    m.size = {std::stoi(size.substr(0, x)), std::stoi(size.substr(x + 1))};
    m.seed = j.at("seed").get<std::uint64_t>();
    m.central_deadline_s = j.at("central_deadline_s").get<double>();
    m.grid_rows = j.at("grid").at(0).get<int>();
    m.grid_cols = j.at("grid").at(1).get<int>();
    m.ticks_per_unit = j.at("ticks_per_unit").get<int>();
    for (const Json& r : j.at("decentralized")) {
      RobotPlanning p;
      p.robot = r.at("robot").get<std::string>();
      const std::string status = r.at("status").get<std::string>();
      bool known = false;
      for (DecentralStatus s : {DecentralStatus::Solved, DecentralStatus::NoSolution, DecentralStatus::OutOfBudget})
        if (status == to_string(s)) {
          p.status = s;
          known = true;
        }
      if (!known) return R::failure("unknown decentralized status '" + status + "'");
      p.decompose_s = r.at("decompose_s").get<double>();
      p.synthesis_s = r.at("synthesis_s").get<std::vector<double>>();
      p.independent_task = r.at("independent_task").get<std::string>();
      for (const Json& c : r.at("path")) p.path.emplace_back(c.at(0).get<Tick>(), Cell{c.at(1).get<int>(), c.at(2).get<int>()});
      p.validated = r.at("validated").get<bool>();
      m.decentralized.push_back(std::move(p));
    }
    const Json& c = j.at("central");
    const std::string status = c.at("status").get<std::string>();
    bool known = false;
    for (CentralOutcome s : {CentralOutcome::Found, CentralOutcome::Infeasible, CentralOutcome::TimedOut,
                             CentralOutcome::OutOfMemory, CentralOutcome::Crashed, CentralOutcome::NotRun})
      if (status == to_string(s)) {
        m.central.status = s;
        known = true;
      }
    if (!known) return R::failure("unknown central status '" + status + "'");
    if (!c.at("time_s").is_null()) m.central.time_s = c.at("time_s").get<double>();
    m.central.states = c.at("states").get<std::uint64_t>();
    m.central.exit_code = c.at("exit_code").get<int>();
    m.central.peak_rss_kb = c.at("peak_rss_kb").get<long>();
    m.central.validated = c.at("validated").get<bool>();
    return m;
  } catch (const std::exception& e) {
    return R::failure(std::string("malformed planning.json: ") + e.what());
  }
}

// ---- rows ----------------------------------------------------------------------------------

PlanningRow planning_row(const PlanningMeasurement& m) {
  PlanningRow row;
  bool all_solved = !m.decentralized.empty(), any_proved = false, all_valid = !m.decentralized.empty();
  double sum_ms = 0, synth_ms = 0;
  for (const RobotPlanning& r : m.decentralized) {
    all_solved = all_solved && r.status == DecentralStatus::Solved;
    any_proved = any_proved || r.status == DecentralStatus::NoSolution;
    all_valid = all_valid && r.status == DecentralStatus::Solved && r.validated;
    row.decompose_ms[r.robot] = 1e3 * r.decompose_s;
    sum_ms += 1e3 * r.decompose_s;
    for (double s : r.synthesis_s) synth_ms += 1e3 * s;
    row.syntheses += static_cast<int>(r.synthesis_s.size());
  }
  row.decentral = all_solved ? "solved" : any_proved ? "no_solution" : "unknown";
  row.decentral_complete = all_solved || any_proved;
  row.decentral_validated = all_valid;
  if (!m.decentralized.empty()) row.decompose_mean_ms = sum_ms / static_cast<double>(m.decentralized.size());
  if (row.syntheses > 0) row.synthesis_mean_ms = synth_ms / row.syntheses;
  row.central = to_string(m.central.status);
  row.central_complete = m.central.status == CentralOutcome::Found || m.central.status == CentralOutcome::Infeasible;
  if (m.central.time_s) row.central_ms = 1e3 * *m.central.time_s;
  return row;
}

namespace {

using Value = detail::TableValue;
using detail::boolean;
using detail::csv_field;
using detail::csv_text;
using detail::integer;
using detail::json_value;
using detail::none;
using detail::real;
using detail::text;
Value opt_real(const std::optional<double>& x) { return x ? real(*x) : none(); }

int max_robots(const Campaign& c) { return *std::max_element(c.planning->robots.begin(), c.planning->robots.end()); }

std::vector<Value> row_values(const Campaign& c, const PlanningRun& run, const RunResult& r,
                              const std::optional<PlanningMeasurement>& m) {
  std::vector<Value> v;
  v.push_back(text(run.run.id));
  v.push_back(integer(run.instance));
  v.push_back(integer(run.robots));
  v.push_back(text(run.size.text()));
  v.push_back(integer(static_cast<long long>(run.run.seed)));
  v.push_back(text(m ? "done" : r.status == RunStatus::Timeout ? "timeout" : "failed"));
  const std::optional<PlanningRow> row = m ? std::optional<PlanningRow>(planning_row(*m)) : std::nullopt;
  v.push_back(row ? text(row->decentral) : none());
  v.push_back(row ? boolean(row->decentral_complete) : none());
  for (int k = 1; k <= max_robots(c); ++k) {
    const std::string robot = "R" + std::to_string(k);
    v.push_back(row && row->decompose_ms.count(robot) ? real(row->decompose_ms.at(robot)) : none());
  }
  v.push_back(row ? real(row->decompose_mean_ms) : none());
  v.push_back(row ? opt_real(row->synthesis_mean_ms) : none());
  v.push_back(row ? integer(row->syntheses) : none());
  v.push_back(row ? boolean(row->decentral_validated) : none());
  v.push_back(row ? text(row->central) : none());
  v.push_back(row ? boolean(row->central_complete) : none());
  v.push_back(row ? opt_real(row->central_ms) : none());
  v.push_back(m && m->central.status != CentralOutcome::NotRun ? integer(static_cast<long long>(m->central.states))
                                                               : none());
  v.push_back(m && m->central.status != CentralOutcome::NotRun ? real(static_cast<double>(m->central.peak_rss_kb) / 1024.0, 1)
                                                               : none());
  v.push_back(m && m->central.status != CentralOutcome::NotRun ? boolean(m->central.validated) : none());
  v.push_back(real(r.wall_s, 3));
  return v;
}

void check_sizes(const Campaign& c, const std::vector<PlanningRun>& runs, const std::vector<std::optional<RunResult>>& results,
                 const std::vector<std::optional<PlanningMeasurement>>& measurements) {
  if (!c.planning) throw InvalidArgument("planning results: not a planning campaign");
  if (runs.size() != results.size() || runs.size() != measurements.size())
    throw InvalidArgument("planning results: one result and one measurement slot per run are required");
}

}  // namespace

std::vector<std::string> planning_columns(const Campaign& c) {
  std::vector<std::string> cols = {"run",      "instance",  "robots", "region_size", "seed",
                                   "status",   "decentral", "decentral_complete"};
  for (int k = 1; k <= max_robots(c); ++k) cols.push_back("decompose_ms_R" + std::to_string(k));
  cols.insert(cols.end(), {"decompose_mean_ms", "synthesis_mean_ms", "syntheses", "decentral_validated", "central",
                           "central_complete", "central_ms", "central_states", "central_peak_mb", "central_validated",
                           "wall_s"});
  return cols;
}

std::string planning_results_csv(const Campaign& c, const std::vector<PlanningRun>& runs,
                                 const std::vector<std::optional<RunResult>>& results,
                                 const std::vector<std::optional<PlanningMeasurement>>& measurements) {
  check_sizes(c, runs, results, measurements);
  const std::vector<std::string> cols = planning_columns(c);
  std::string out;
  for (std::size_t i = 0; i < cols.size(); ++i) out += (i ? "," : "") + csv_field(cols[i]);
  out += "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!results[i]) continue;
    const std::vector<Value> v = row_values(c, runs[i], *results[i], measurements[i]);
    for (std::size_t k = 0; k < v.size(); ++k) out += (k ? "," : "") + csv_text(v[k]);
    out += "\n";
  }
  return out;
}

std::string planning_results_json(const Campaign& c, const std::vector<PlanningRun>& runs,
                                  const std::vector<std::optional<RunResult>>& results,
                                  const std::vector<std::optional<PlanningMeasurement>>& measurements) {
  check_sizes(c, runs, results, measurements);
  const std::vector<std::string> cols = planning_columns(c);
  Json rows = Json::array();
  std::size_t finished = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!results[i]) continue;
    ++finished;
    const std::vector<Value> v = row_values(c, runs[i], *results[i], measurements[i]);
    Json r = Json::object();
    for (std::size_t k = 0; k < v.size(); ++k) r[cols[k]] = json_value(v[k]);
    rows.push_back(std::move(r));
  }
  const Json j = {{"format", "mitl-experiment/1"}, {"campaign", c.name},        {"mode", "planning"},
                  {"runs_total", runs.size()},     {"runs_finished", finished}, {"complete", finished == runs.size()},
                  {"central_deadline_s", c.planning->central_deadline_s},       {"columns", cols},
                  {"runs", rows}};
  return j.dump(2) + "\n";
}

// ---- the paper's figures and the summary ---------------------------------------------------

PaperFigures paper_figures(int robots, RegionSize size) {
  PaperFigures p;
  if (robots == 2) {
    p.per_solution_s = std::pair{12.0, 12.8};
    const std::pair<RegionSize, double> central[] = {{{3, 2}, 7.4}, {{3, 3}, 26.9}, {{4, 3}, 114.3}, {{4, 4}, 612.3}};
    for (const auto& [s, t] : central)
      if (s == size) p.central_s = t;
    p.central_unfinished = size == RegionSize{5, 5} || size == RegionSize{10, 10};
  } else if (robots == 4) {
    p.per_solution_s = std::pair{24.5, 30.1};
  }
  return p;
}

std::optional<double> mean_of(const std::vector<double>& v) {
  if (v.empty()) return std::nullopt;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

std::vector<PlanningCellSummary> summarize_planning(const Campaign& c, const std::vector<PlanningRun>& runs,
                                                    const std::vector<std::optional<RunResult>>& results,
                                                    const std::vector<std::optional<PlanningMeasurement>>& measurements) {
  check_sizes(c, runs, results, measurements);
  std::vector<PlanningCellSummary> cells;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PlanningRun& run = runs[i];
    if (cells.empty() || cells.back().robots != run.robots || !(cells.back().size == run.size)) {
      PlanningCellSummary s;
      s.robots = run.robots;
      s.size = run.size;
      s.paper = paper_figures(run.robots, run.size);
      cells.push_back(std::move(s));
    }
    PlanningCellSummary& s = cells.back();
    ++s.runs;
    if (!results[i]) continue;
    ++s.finished;
    if (!measurements[i]) {
      ++s.failed;
      continue;
    }
    const PlanningMeasurement& m = *measurements[i];
    const PlanningRow row = planning_row(m);
    if (row.decentral == "solved") ++s.decentral_solved;
    if (row.decentral_complete) ++s.decentral_complete;
    if (row.decentral_validated) ++s.validated;
    for (const RobotPlanning& r : m.decentralized) {
      s.decompose_ms.push_back(1e3 * r.decompose_s);
      for (double x : r.synthesis_s) s.synthesis_ms.push_back(1e3 * x);
    }
    if (m.central.status == CentralOutcome::NotRun) continue;
    ++s.central_run;
    switch (m.central.status) {
      case CentralOutcome::Found: ++s.central_found; break;
      case CentralOutcome::Infeasible: ++s.central_infeasible; break;
      case CentralOutcome::TimedOut: ++s.central_timeout; break;
      case CentralOutcome::OutOfMemory: ++s.central_memory; break;
      default: ++s.central_crashed; break;
    }
    if (m.central.validated) ++s.central_validated;
    if (row.central_complete && row.central_ms) s.central_ms.push_back(*row.central_ms);
  }
  for (PlanningCellSummary& s : cells) {
    const std::size_t measured = s.finished - s.failed;
    const ConfidenceInterval d = wilson_interval(s.decentral_complete, measured);
    const ConfidenceInterval k = wilson_interval(s.central_found + s.central_infeasible, s.central_run);
    s.decentral_ci = {d.lo, d.hi};
    s.central_ci = {k.lo, k.hi};
  }
  return cells;
}

namespace {

std::string fixed(double x, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, x);
  return buf;
}

// A time in ms with three significant digits at least (0.0123, 1.23, 123).
std::string ms_text(double ms) {
  if (ms >= 100) return fixed(ms, 0);
  if (ms >= 10) return fixed(ms, 1);
  if (ms >= 1) return fixed(ms, 2);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", ms);
  return buf;
}

// Seconds with three significant digits (0.000275, 0.351, 12.3, 612).
std::string seconds_text(double s) {
  char buf[64];
  std::snprintf(buf, sizeof buf, s >= 100 ? "%.0f" : "%.3g", s);
  return buf;
}

std::string share(std::size_t k, std::size_t n, const ShareInterval& ci) {
  if (n == 0) return "–";
  return std::to_string(k) + "/" + std::to_string(n) + " = " + fixed(100.0 * static_cast<double>(k) / static_cast<double>(n), 1) +
         "% [" + fixed(100 * ci.lo, 1) + "%, " + fixed(100 * ci.hi, 1) + "%]";
}

std::string mean_median_ms(const std::vector<double>& v) {
  if (v.empty()) return "–";
  return ms_text(*mean_of(v)) + " / " + ms_text(quantile(v, 0.5));
}

}  // namespace

std::string planning_summary_markdown(const Campaign& c, const std::vector<PlanningCellSummary>& cells,
                                      const std::vector<std::string>& plots) {
  if (!c.planning) throw InvalidArgument("planning_summary_markdown: not a planning campaign");
  const PlanningCampaign& p = *c.planning;
  std::ostringstream o;
  std::size_t runs = 0, finished = 0;
  for (const PlanningCellSummary& s : cells) {
    runs += s.runs;
    finished += s.finished;
  }
  o << "# " << c.name << "\n\n";
  o << "Planning-time study (the paper's Fig. 6): `mitl generate --style paper` instances, " << p.instances
    << " per cell (generator seeds " << p.seed << ".." << p.seed + static_cast<std::uint64_t>(p.instances) - 1
    << "), no obstacles; decentralized = Alg. 1 per robot (decompose() with every synthesis), centralized = "
       "the joint baseline with a deadline of "
    << number_text(p.central_deadline_s) << " s"
    << (p.central_deadline_s == 0 ? " (not run)" : "") << ". " << finished << " of " << runs << " runs finished.\n\n";
  o << "Times are wall-clock on this machine. *per solution*: one robot's whole decomposition, mean / median over "
       "every robot of every instance; *per synthesis*: one synthesize() call; *centralized*: mean / median over "
       "the instances it decided (found or proved infeasible) within the deadline. *complete*: the method decided "
       "(a plan for every robot, or a proof that some robot has none; for the baseline: found or infeasible), "
       "with the 95% Wilson interval. *monitor*: instances whose every decentralized plan the Monitor validated / "
       "instances whose joint plan it validated. Paper: Python + UPPAAL, means.\n\n";
  o << "| robots | region | runs | decentralized complete | per solution (ms) | per synthesis (ms) | syntheses | "
       "centralized found / infeasible / timeout | centralized complete | centralized (s) | monitor | paper per "
       "solution (s) | paper per synthesis (ms) | paper centralized (s) |\n";
  o << "|---:|---|---:|---|---|---|---:|---|---|---|---|---|---|---|\n";
  for (const PlanningCellSummary& s : cells) {
    const std::size_t measured = s.finished - s.failed;
    std::string central_s = "–";
    if (!s.central_ms.empty())
      central_s = seconds_text(*mean_of(s.central_ms) / 1e3) + " / " + seconds_text(quantile(s.central_ms, 0.5) / 1e3);
    o << "| " << s.robots << " | " << s.size.text() << " | " << s.runs << (s.failed ? " (" + std::to_string(s.failed) + " failed)" : "")
      << " | " << share(s.decentral_complete, measured, s.decentral_ci) << " | " << mean_median_ms(s.decompose_ms)
      << " | " << mean_median_ms(s.synthesis_ms) << " | " << s.synthesis_ms.size() << " | ";
    if (s.central_run == 0) o << "not run | – | – | ";
    else
      o << s.central_found << " / " << s.central_infeasible << " / "
        << s.central_timeout + s.central_memory + s.central_crashed
        << (s.central_memory + s.central_crashed
                ? " (" + std::to_string(s.central_memory) + " out of memory, " + std::to_string(s.central_crashed) +
                      " crashed)"
                : "")
        << " | " << share(s.central_found + s.central_infeasible, s.central_run, s.central_ci) << " | " << central_s
        << " | ";
    o << s.validated << "/" << measured << ", " << s.central_validated << "/" << s.central_found << " | ";
    o << (s.paper.per_solution_s ? fixed(s.paper.per_solution_s->first, 1) + "–" + fixed(s.paper.per_solution_s->second, 1)
                                 : std::string("–"))
      << " | " << fixed(s.paper.synthesis_ms.first, 1) << "–" << fixed(s.paper.synthesis_ms.second, 1) << " | "
      << (s.paper.central_s ? fixed(*s.paper.central_s, 1) : s.paper.central_unfinished ? "not finished" : "–") << " |\n";
  }
  if (!plots.empty()) {
    o << "\n";
    for (const std::string& pl : plots) o << "![" << pl << "](" << pl << ")\n";
  }
  return o.str();
}

}  // namespace mitl
