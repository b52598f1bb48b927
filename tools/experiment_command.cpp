// `mitl experiment`: a fault-injection campaign as one job. Loads the campaign (exit 2 naming
// file, line and key when it is bad), expands the matrix, runs it (experiment_runner), and
// writes results.csv, results.json, summary.md and SVG plots (docs/experiment.md).
#include <algorithm>
#include <functional>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <thread>

#include "command.hpp"
#include "experiment_runner.hpp"
#include "planning_study.hpp"
#include "mitl/experiment/campaign.hpp"
#include "mitl/experiment/experiment_summary.hpp"
#include "mitl/experiment/results_table.hpp"
#include "mitl/experiment/run_matrix.hpp"
#include "svg_writer.hpp"

namespace mitl::cli {
namespace {

namespace fs = std::filesystem;

struct ExperimentCliOptions {
  std::string campaign;
  std::string out;
  int jobs = 0;  // 0: the campaign's, else the default for its mode
  bool resume = false;
  double timeout_s = 0;  // 0: the campaign's
  int domain_base = 1;
};

// ---- plots ----------------------------------------------------------------------------------

// One point of a series: x position (index or value), y, and an optional whisker.
struct PlotPoint {
  double x = 0;
  double y = 0;
  std::optional<double> lo, hi;  // nullopt: unbounded on that side (a short dashed stub)
  bool hollow = false;
};

struct PlotSeries {
  std::string name;
  std::vector<PlotPoint> points;
  std::string dash;  // "" solid
  std::size_t colour = 0;
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<std::string> x_ticks;    // categorical: one label per index; numeric: empty
  std::vector<double> x_tick_values;   // numeric axis: the swept values
  double y_min = 0, y_max = 1;
  bool y_percent = false;
  std::vector<PlotSeries> series;
  std::string note;  // shown in the plot area when there is nothing to draw
};

std::string tick_label(double v, bool percent) {
  char buf[32];
  if (percent) std::snprintf(buf, sizeof buf, "%.0f%%", 100 * v);
  else std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

// A round step for about `parts` grid lines over `range`: 1, 2 or 5 times a power of ten.
double nice_step(double range, int parts) {
  const double raw = range / parts;
  const double mag = std::pow(10, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (raw <= m * mag) return m * mag;
  return 10 * mag;
}

std::string render_plot(const Plot& p) {
  // The legend's column is as wide as its longest name (about 6.5 px a character at 11 px).
  std::size_t longest = 0;
  for (const PlotSeries& ser : p.series) longest = std::max(longest, ser.name.size());
  const double right = std::max(190.0, 44 + 6.5 * static_cast<double>(longest));
  const double left = 70, top = 56, bottom = 60, width = 450 + right, height = 416;
  const double pw = width - left - right, ph = height - top - bottom;
  SvgWriter w(width, height, p.title);
  w.text({left, 22}, p.title, {14, "#000", "start", true});
  // x scale: categorical (index 0..n-1) or numeric over the swept values.
  double x_lo = 0, x_hi = 1;
  const bool numeric = !p.x_tick_values.empty();
  if (numeric) {
    x_lo = *std::min_element(p.x_tick_values.begin(), p.x_tick_values.end());
    x_hi = *std::max_element(p.x_tick_values.begin(), p.x_tick_values.end());
  } else {
    x_lo = -0.5;
    x_hi = static_cast<double>(p.x_ticks.size()) - 0.5;
  }
  if (x_hi <= x_lo) x_hi = x_lo + 1;
  const double pad = numeric ? (x_hi - x_lo) * 0.05 : 0;
  auto X = [&](double x) { return left + (x - (x_lo - pad)) / ((x_hi + pad) - (x_lo - pad)) * pw; };
  const double y_min = p.y_min;
  double y_max = p.y_max > p.y_min ? p.y_max : p.y_min + 1;
  const double y_step = p.y_percent ? 0.2 : nice_step(y_max - y_min, 5);
  y_max = y_min + std::ceil((y_max - y_min) / y_step - 1e-9) * y_step;
  auto Y = [&](double y) { return top + ph - (std::clamp(y, y_min, y_max) - y_min) / (y_max - y_min) * ph; };
  // Frame, grid lines and tick labels.
  w.rect(left, top, pw, ph, Style{"none", "#444", 1, "", 1});
  for (double v = y_min; v <= y_max + y_step / 2; v += y_step) {
    w.line({left, Y(v)}, {left + pw, Y(v)}, Style{"none", "#ddd", 1, "", 1});
    w.text({left - 6, Y(v) + 4}, tick_label(v, p.y_percent), {10, "#000", "end", false});
  }
  if (numeric) {
    for (double v : p.x_tick_values) w.text({X(v), top + ph + 16}, tick_label(v, false), {10, "#000", "middle", false});
  } else {
    for (std::size_t i = 0; i < p.x_ticks.size(); ++i)
      w.text({X(static_cast<double>(i)), top + ph + 16}, p.x_ticks[i], {10, "#000", "middle", false});
  }
  w.text({left + pw / 2, height - 18}, p.x_label, {12, "#000", "middle", false});
  w.text({16, top - 12}, p.y_label, {12, "#000", "start", false});
  if (p.series.empty() && !p.note.empty())
    w.text({left + pw / 2, top + ph / 2}, p.note, {12, "#666", "middle", false});
  // Series: whiskers, connecting line, markers.
  std::vector<LegendEntry> legend;
  const std::size_t n = p.series.size();
  for (std::size_t s = 0; s < n; ++s) {
    const PlotSeries& ser = p.series[s];
    const std::string& colour = robot_colour(ser.colour);
    // Series at one x are spread a few pixels apart so that their whiskers stay apart.
    const double spread = n > 1 ? (static_cast<double>(s) - (static_cast<double>(n) - 1) / 2.0) * 6 : 0;
    std::vector<Point> line;
    for (const PlotPoint& pt : ser.points) {
      const double x = X(pt.x) + spread;
      if (pt.lo || pt.hi) {
        // An unbounded side is a short dashed stub beyond the point.
        const double ylo = pt.lo ? Y(*pt.lo) : std::min(Y(pt.y) + 18, Y(y_min));
        const double yhi = pt.hi ? Y(*pt.hi) : std::max(Y(pt.y) - 18, Y(y_max));
        w.line({x, ylo}, {x, Y(pt.y)}, Style{"none", colour, 1.2, pt.lo ? "" : "2 2", 1});
        w.line({x, Y(pt.y)}, {x, yhi}, Style{"none", colour, 1.2, pt.hi ? "" : "2 2", 1});
        if (pt.lo) w.line({x - 4, ylo}, {x + 4, ylo}, Style{"none", colour, 1.2, "", 1});
        if (pt.hi) w.line({x - 4, yhi}, {x + 4, yhi}, Style{"none", colour, 1.2, "", 1});
      }
      line.push_back({x, Y(pt.y)});
    }
    if (line.size() > 1) w.polyline(line, Style{"none", colour, 1.5, ser.dash, 0.8});
    for (const Point& q : line)
      w.circle(q, 3.5, Style{ser.points.front().hollow ? "#fff" : colour, colour, 1.2, "", 1});
    legend.push_back({LegendEntry::Symbol::Line, Style{"none", colour, 2, ser.dash, 1}, ser.name});
  }
  if (!legend.empty()) draw_legend(w, left + pw + 14, top + 6, "", legend);
  return w.finish();
}

// The x axis of the plots is the first swept axis (fault axes come first); the other swept axes
// make one series per combination of their values.
struct Layout {
  std::optional<SweptAxis> x;
  std::vector<std::string> x_ticks;
  std::vector<double> x_values;  // numeric x only
};

Layout layout_of(const std::vector<SweptAxis>& axes) {
  Layout l;
  if (axes.empty()) {
    l.x_ticks = {"all runs"};
    return l;
  }
  l.x = axes.front();
  l.x_ticks = l.x->values;
  if (l.x->numeric)
    for (const std::string& v : l.x->values) l.x_values.push_back(std::stod(v));
  return l;
}

double x_of(const Layout& l, const CellSummary& cell) {
  if (!l.x) return 0;
  const auto it = std::find(l.x_ticks.begin(), l.x_ticks.end(), cell.values.front());
  const auto i = static_cast<std::size_t>(it - l.x_ticks.begin());
  return l.x->numeric ? l.x_values[i] : static_cast<double>(i);
}

std::string series_of(const std::vector<SweptAxis>& axes, const CellSummary& cell) {
  std::string out;
  for (std::size_t a = 1; a < axes.size(); ++a) out += (out.empty() ? "" : ", ") + axes[a].name + "=" + cell.values[a];
  return out.empty() ? "all" : out;
}

void write_plots(const Campaign& c, const std::vector<CellSummary>& cells, const std::string& dir,
                 std::vector<std::string>& names) {
  const std::vector<SweptAxis> axes = swept_axes(c);
  const Layout l = layout_of(axes);
  const std::string x_label =
      l.x ? l.x->name + (l.x->name == "loss" ? " (probability)" : l.x->name == "arrivals" ? " (tasks per time unit)" : "") : "";
  auto base = [&](std::string title, std::string y_label) {
    Plot p;
    p.title = std::move(title);
    p.x_label = x_label;
    p.y_label = std::move(y_label);
    if (l.x_values.empty()) p.x_ticks = l.x_ticks;
    p.x_tick_values = l.x_values;
    return p;
  };
  // Series in order of first appearance.
  std::vector<std::string> series_names;
  for (const CellSummary& cell : cells) {
    const std::string s = series_of(axes, cell);
    if (std::find(series_names.begin(), series_names.end(), s) == series_names.end()) series_names.push_back(s);
  }
  auto series_index = [&](const CellSummary& cell) {
    return static_cast<std::size_t>(std::find(series_names.begin(), series_names.end(), series_of(axes, cell)) -
                                    series_names.begin());
  };

  Plot success = base("Runs in which every mission held (95% Wilson interval)", "share of runs");
  success.y_percent = true;
  for (std::size_t s = 0; s < series_names.size(); ++s) success.series.push_back({series_names[s], {}, "", s});
  for (const CellSummary& cell : cells) {
    if (cell.finished == 0) continue;
    success.series[series_index(cell)].points.push_back(
        {x_of(l, cell), static_cast<double>(cell.held) / static_cast<double>(cell.finished), cell.held_ci.lo,
         cell.held_ci.hi, false});
  }

  // A plot of a median and a 90th percentile per cell (each with its interval), one pair of
  // series per series name; `of` gives a cell's two estimates.
  using Quantiles = std::pair<const std::optional<QuantileEstimate>*, const std::optional<QuantileEstimate>*>;
  auto quantile_plot = [&](std::string title, const std::function<Quantiles(const CellSummary&)>& of,
                           std::string empty_note) {
    Plot p = base(std::move(title), "time units");
    double top = 0;
    for (std::size_t s = 0; s < series_names.size(); ++s) {
      const std::string prefix = series_names[s] == "all" ? "" : series_names[s] + " ";
      p.series.push_back({prefix + "median", {}, "", s});
      p.series.push_back({prefix + "90th percentile", {}, "4 3", s});
    }
    for (const CellSummary& cell : cells) {
      const std::size_t s = series_index(cell);
      const auto [median, p90] = of(cell);
      for (const auto& [q, k] : {std::pair{median, 0}, std::pair{p90, 1}}) {
        if (!*q) continue;
        const QuantileEstimate& e = **q;
        top = std::max({top, e.value, e.hi.value_or(e.value)});
        p.series[2 * s + static_cast<std::size_t>(k)].points.push_back({x_of(l, cell), e.value, e.lo, e.hi, k == 1});
      }
    }
    p.y_max = top > 0 ? top * 1.1 : 1;
    std::erase_if(p.series, [](const PlotSeries& x) { return x.points.empty(); });
    if (p.series.empty()) p.note = std::move(empty_note);
    return p;
  };
  Plot exchange = quantile_plot(
      "Exchange time: median and 90th percentile (95% order-statistic CI)",
      [](const CellSummary& cell) { return Quantiles{&cell.exchange_median, &cell.exchange_p90}; },
      "no run exchanged requests");

  Plot latency = base("Drop detection latency after kill/stall faults (median, 95% CI)", "time units");
  double lat_top = 0;
  for (std::size_t s = 0; s < series_names.size(); ++s) latency.series.push_back({series_names[s], {}, "", s});
  for (const CellSummary& cell : cells) {
    if (!cell.latency_median) continue;
    const QuantileEstimate& e = *cell.latency_median;
    for (double v : cell.latencies) lat_top = std::max(lat_top, v);
    latency.series[series_index(cell)].points.push_back({x_of(l, cell), e.value, e.lo, e.hi, false});
  }
  latency.y_max = lat_top > 0 ? lat_top * 1.2 : 1;
  std::erase_if(latency.series, [](const PlotSeries& s) { return s.points.empty(); });
  if (latency.series.empty()) latency.note = "no kill/stall fault was detected in this campaign";

  for (const auto& [name, plot] : {std::pair{"success.svg", &success}, std::pair{"exchange_time.svg", &exchange},
                                   std::pair{"detection_latency.svg", &latency}}) {
    write_file_atomically((fs::path(dir) / name).string(), render_plot(*plot));
    names.emplace_back(name);
  }
  if (std::none_of(cells.begin(), cells.end(), [](const CellSummary& cell) { return cell.tasks > 0; })) return;

  // Online tasks: the share that held (Wilson interval over the cell's tasks, which are not
  // independent within a run: an indication), and their requests' delivery latency.
  Plot held = base("Online tasks that held (95% Wilson interval over tasks)", "share of tasks");
  held.y_percent = true;
  for (std::size_t s = 0; s < series_names.size(); ++s) held.series.push_back({series_names[s], {}, "", s});
  for (const CellSummary& cell : cells) {
    if (cell.tasks == 0) continue;
    const ConfidenceInterval ci = wilson_interval(cell.tasks_held, cell.tasks);
    held.series[series_index(cell)].points.push_back(
        {x_of(l, cell), static_cast<double>(cell.tasks_held) / static_cast<double>(cell.tasks), ci.lo, ci.hi, false});
  }
  std::erase_if(held.series, [](const PlotSeries& s) { return s.points.empty(); });
  Plot task_latency = quantile_plot(
      "Task requests: delivery latency, median and 90th percentile (95% CI)",
      [](const CellSummary& cell) { return Quantiles{&cell.task_latency_median, &cell.task_latency_p90}; },
      "no task request was delivered");
  for (const auto& [name, plot] : {std::pair{"tasks_held.svg", &held}, std::pair{"task_latency.svg", &task_latency}}) {
    write_file_atomically((fs::path(dir) / name).string(), render_plot(*plot));
    names.emplace_back(name);
  }
}

// ---- the command ----------------------------------------------------------------------------

std::string self_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Exit{70, "mitl experiment: cannot find its own executable (/proc/self/exe)"};
  return self.string();
}

int run_experiment_command(const ExperimentCliOptions& o) {
  auto loaded = load_campaign_file(o.campaign);
  if (!loaded) fail(loaded.error());
  const Campaign c = std::move(loaded).value();
  const std::vector<RunConfig> runs = expand(c);

  ExperimentOptions eo;
  eo.out = o.out;
  eo.mitl = self_executable();
  eo.resume = o.resume;
  eo.timeout_s = o.timeout_s > 0 ? o.timeout_s : c.timeout_s;
  eo.domain_base = o.domain_base;
  // Default parallelism: every core for sim runs; launch runs are several processes each that
  // must answer within the world's deadline, so half the cores.
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  eo.jobs = o.jobs > 0 ? o.jobs : c.jobs.value_or(c.mode == RunMode::Sim ? cores : std::max(1, cores / 2));
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) fail("--out: cannot create directory " + o.out + ": " + ec.message());
  // mode planning: generated instances, timed planners, its own rows (planning_study.hpp).
  if (c.planning) return run_planning_experiment(c, eo);

  std::cerr << "experiment " << c.name << ": " << runs.size() << " runs (" << to_string(c.mode) << "), " << eo.jobs
            << " at a time, into " << o.out << "\n";
  const ExperimentOutcome outcome = run_experiment(c, runs, eo);

  // The results files are made from the result.json files alone (the same whether the runs
  // finished now, earlier, or across interruptions).
  const std::vector<CellSummary> cells = summarize(c, runs, outcome.results);
  std::vector<std::string> plots;
  write_plots(c, cells, o.out, plots);
  write_file_atomically((fs::path(o.out) / "results.csv").string(), results_csv(c, runs, outcome.results));
  write_file_atomically((fs::path(o.out) / "results.json").string(), results_json(c, runs, outcome.results));
  write_file_atomically((fs::path(o.out) / "summary.md").string(), summary_markdown(c, runs, outcome.results, plots));

  std::size_t finished = 0, bad = 0;
  for (const auto& r : outcome.results) {
    if (!r) continue;
    ++finished;
    if (r->status == RunStatus::Failed || r->status == RunStatus::Timeout) ++bad;
  }
  std::cout << "experiment " << c.name << ": " << finished << "/" << runs.size() << " runs finished ("
            << outcome.resumed << " from an earlier invocation), " << bad << " failed or timed out\n"
            << "results: " << (fs::path(o.out) / "results.csv").string() << ", "
            << (fs::path(o.out) / "results.json").string() << "; summary: " << (fs::path(o.out) / "summary.md").string()
            << "\n";
  if (outcome.interrupted) {
    std::cerr << "mitl experiment: interrupted; " << finished << " finished runs are kept, continue with --resume\n";
    return 130;
  }
  return bad > 0 ? 1 : 0;
}

}  // namespace

Runner add_experiment(CLI::App& app) {
  auto o = std::make_shared<ExperimentCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "experiment", "Run a campaign: a matrix of sim or launch runs with faults, or a planning-time study (mode planning)");
  sub->add_option("campaign", o->campaign, "Campaign YAML file (docs/experiment.md)")->required();
  sub->add_option("--out", o->out, "Output directory: runs/<run-id>/, results.csv, results.json, summary.md, *.svg")
      ->required();
  sub->add_option("--jobs", o->jobs, "Parallel runs (default: the campaign's jobs, else all cores for sim, half for launch)")
      ->check(CLI::Range(1, 256));
  sub->add_flag("--resume", o->resume, "Skip runs whose result.json is already in --out");
  sub->add_option("--timeout", o->timeout_s, "Per-run wall limit in seconds (default: the campaign's timeout_s, 300)")
      ->check(CLI::Range(0.001, 1e6));
  sub->add_option("--domain-base", o->domain_base,
                  "launch: the first DDS domain; parallel runs use one domain each from here on")
      ->check(CLI::Range(0, 232));
  return [o] { return run_experiment_command(*o); };
}

}  // namespace mitl::cli
