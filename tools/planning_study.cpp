// `mitl experiment` in mode planning and `mitl planning-run` (planning_study.hpp).
#include "planning_study.hpp"

#include "cli_support.hpp"

#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "mitl/model/scenario_generator.hpp"
#include "process_group.hpp"
#include "svg_writer.hpp"

namespace mitl::cli {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;


std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string self_executable() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Exit{70, "mitl: cannot find its own executable (/proc/self/exe)"};
  return self.string();
}

// ---- one run: `mitl planning-run` ------------------------------------------------------------

struct PlanningRunOptions {
  int robots = 2;
  std::string region_size = "3x2";
  std::uint64_t seed = 1;
  double central_deadline_s = 60;
  std::string out;
};

RegionSize parse_size(const std::string& text) {
  static const std::regex form(R"(([0-9]{1,4})(?:x([0-9]{1,4}))?)");
  std::smatch m;
  if (!std::regex_match(text, m, form)) fail("--region-size: '" + text + "' is not ROWSxCOLS or SIDE (e.g. 3x2 or 5)");
  RegionSize s{std::stoi(m[1].str()), m[2].matched ? std::stoi(m[2].str()) : std::stoi(m[1].str())};
  if (s.rows < 2 || s.cols < 2 || s.rows > 1024 || s.cols > 1024)
    fail("--region-size: each side must be in 2..1024, got " + text);
  return s;
}

// The centralized baseline as a subprocess: its JSON answer on a pipe (drained while it runs),
// killed with its process group when it overruns its deadline.
CentralPlanning run_central(const Scenario& sc, const std::string& scenario_path, double deadline_s,
                            const fs::path& dir) {
  CentralPlanning out;
  ProcessGroup group;
  const std::vector<std::string> argv = {self_executable(), "plan",      scenario_path, "--central",
                                         "--deadline-s",    number_text(deadline_s), "--json"};
  const auto t0 = Clock::now();
  Child& child = group.spawn("central", argv, (dir / "central.log").string(), true, true);
  const int fd = child.stdout_fd;
  std::string answer;
  bool eof = false, killed = false;
  const double limit = deadline_s + central_kill_after_s(deadline_s);
  for (;;) {
    if (!eof) {
      pollfd p{fd, POLLIN, 0};
      if (::poll(&p, 1, 50) > 0) {
        char buf[1 << 16];
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n > 0) answer.append(buf, static_cast<std::size_t>(n));
        else if (n == 0 || (errno != EINTR && errno != EAGAIN)) eof = true;
      }
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (group.reap("central") && eof) break;
    if (!killed && std::chrono::duration<double>(Clock::now() - t0).count() > limit) {
      group.signal_group("central", SIGKILL);
      killed = true;
    }
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  group.signal_group("central", SIGKILL);  // nothing it started outlives it
  out.exit_code = *group.child("central").exit_code;
  out.peak_rss_kb = group.child("central").peak_rss_kb;
  {
    std::ofstream f(dir / "central.json", std::ios::binary);
    f << answer;
  }
  out.time_s = wall;
  if (killed) {
    out.status = CentralOutcome::TimedOut;
    return out;
  }
  const nlohmann::json j = nlohmann::json::parse(answer, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("feasible")) {
    out.status = CentralOutcome::Crashed;
    return out;
  }
  try {
    out.time_s = j.at("synthesis_us").get<double>() / 1e6;
    out.states = j.at("states_explored").get<std::uint64_t>();
    if (out.exit_code == 0 && j.at("feasible").get<bool>()) {
      out.status = CentralOutcome::Found;
      std::map<std::string, std::vector<Cell>> paths;
      for (const auto& [robot, cells] : j.at("paths").items())
        for (const auto& c : cells) paths[robot].push_back({c.at(0).get<int>(), c.at(1).get<int>()});
      out.validated = joint_plan_satisfies(sc, paths);
    } else if (out.exit_code == 1) {
      out.status = CentralOutcome::Infeasible;
    } else if (out.exit_code == 3) {
      out.status = j.at("out_of_memory").get<bool>() ? CentralOutcome::OutOfMemory : CentralOutcome::TimedOut;
    } else {
      out.status = CentralOutcome::Crashed;
    }
  } catch (const nlohmann::json::exception&) {
    out.status = CentralOutcome::Crashed;
    out.time_s = wall;
  }
  return out;
}

int run_planning_run(const PlanningRunOptions& o) {
  const RegionSize size = parse_size(o.region_size);
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec) fail("--out: cannot create directory " + o.out + ": " + ec.message());
  const Result<GeneratedScenario> g = generate_scenario(planning_generator_options(o.robots, size, o.seed));
  if (!g) fail("--" + g.error().key + ": " + g.error().message);
  const fs::path dir = fs::absolute(o.out);
  const std::string scenario_path = (dir / "scenario.yaml").string();
  write_file_atomically(scenario_path, g->yaml);
  auto sc = load_scenario(g->yaml, scenario_path);
  if (!sc) fail(sc.error());

  PlanningMeasurement m;
  m.robots = o.robots;
  m.size = size;
  m.seed = o.seed;
  m.central_deadline_s = o.central_deadline_s;
  m.grid_rows = g->grid_rows;
  m.grid_cols = g->grid_cols;
  m.ticks_per_unit = g->ticks_per_unit;
  m.decentralized = plan_decentralized(sc.value());
  if (o.central_deadline_s > 0) m.central = run_central(sc.value(), scenario_path, o.central_deadline_s, dir);
  write_file_atomically((dir / "planning.json").string(), write_planning_measurement(m));

  const PlanningRow row = planning_row(m);
  std::cout << "planning-run " << o.robots << " robots, " << size.text() << ", seed " << o.seed
            << ": decentralized " << row.decentral << " (mean " << row.decompose_mean_ms << " ms per solution, "
            << row.syntheses << " syntheses), centralized " << row.central;
  if (row.central_ms) std::cout << " (" << *row.central_ms << " ms)";
  std::cout << "\n";
  return 0;
}

// ---- the plot -------------------------------------------------------------------------------

// "1 µs", "10 ms", "1 s", "1000 s".
std::string time_label(double s) {
  const double e = std::round(std::log10(s));
  if (e < -3) return number_text(std::round(s * 1e6)) + " µs";
  if (e < 0) return number_text(std::round(s * 1e3)) + " ms";
  return number_text(std::round(s)) + " s";
}

std::vector<Point> diamond(Point c, double r) { return {{c.x, c.y - r}, {c.x + r, c.y}, {c.x, c.y + r}, {c.x - r, c.y}}; }
std::vector<Point> triangle(Point c, double r) { return {{c.x, c.y - r}, {c.x + r, c.y + r * 0.8}, {c.x - r, c.y + r * 0.8}}; }

std::string fixed1(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", x);
  return buf;
}

// A legend row of the plot: a band, or a line with a marker, or a marker alone.
struct PlotKey {
  enum class Marker { None, Disc, Square, Triangle, Diamond } marker = Marker::None;
  bool band = false;
  std::string colour;
  std::string dash;  // the line's; "-" no line
  bool hollow = false;
  std::string text;
};

void draw_marker(SvgWriter& w, PlotKey::Marker m, Point c, const std::string& colour, bool hollow) {
  const Style st{hollow ? "#fff" : colour, colour, hollow ? 1.6 : 1.0, "", 1};
  switch (m) {
    case PlotKey::Marker::None: break;
    case PlotKey::Marker::Disc: w.circle(c, 4, st); break;
    case PlotKey::Marker::Square: w.rect(c.x - 3.5, c.y - 3.5, 7, 7, st); break;
    case PlotKey::Marker::Triangle: w.polygon(triangle(c, 5), st); break;
    case PlotKey::Marker::Diamond: w.polygon(diamond(c, 6), st); break;
  }
}

double draw_keys(SvgWriter& w, double x, double y, const std::vector<PlotKey>& keys) {
  for (const PlotKey& k : keys) {
    y += 18;
    if (k.band) w.rect(x, y - 9, 30, 12, Style{k.colour, k.colour, 0.8, "3 3", 0.3});
    else if (k.dash != "-") w.line({x, y - 3}, {x + 30, y - 3}, Style{"none", k.colour, 1.8, k.dash, 1});
    draw_marker(w, k.marker, {x + 15, y - 3}, k.colour, k.hollow);
    w.text({x + 36, y}, k.text, {10, "#000", "start", false});
  }
  return y + 18;
}

}  // namespace

double central_kill_after_s(double deadline_s) { return 5 + 0.1 * deadline_s; }

std::string planning_plot(const Campaign& c, const std::vector<PlanningCellSummary>& cells) {
  const PlanningCampaign& p = *c.planning;
  const double width = 960, height = 520, left = 78, right = 360, top = 60, bottom = 64;
  const double pw = width - left - right, ph = height - top - bottom;
  SvgWriter w(width, height, "Planning time against the work-region size");
  w.text({left, 24}, "Planning time against the work-region size (log scale): ours and the paper's Fig. 6",
         {14, "#000", "start", true});
  const std::size_t n = p.region_sizes.size();
  auto X = [&](std::size_t i) { return left + (static_cast<double>(i) + 0.5) * pw / static_cast<double>(n); };
  auto size_index = [&](const RegionSize& s) {
    return static_cast<std::size_t>(std::find(p.region_sizes.begin(), p.region_sizes.end(), s) - p.region_sizes.begin());
  };
  auto colour_of = [&](int robots) {
    return robot_colour(static_cast<std::size_t>(std::find(p.robots.begin(), p.robots.end(), robots) - p.robots.begin()));
  };
  // Every value shown decides the decades of the axis.
  std::vector<double> values;
  bool any_timeout = false;
  for (const PlanningCellSummary& s : cells) {
    for (const auto* v : {&s.decompose_ms, &s.synthesis_ms, &s.central_ms})
      if (auto m = mean_of(*v)) values.push_back(*m / 1e3);
    if (s.paper.per_solution_s) values.insert(values.end(), {s.paper.per_solution_s->first, s.paper.per_solution_s->second});
    values.insert(values.end(), {s.paper.synthesis_ms.first / 1e3, s.paper.synthesis_ms.second / 1e3});
    if (s.paper.central_s) values.push_back(*s.paper.central_s);
    if (s.central_timeout + s.central_memory + s.central_crashed > 0) any_timeout = true;
  }
  if (any_timeout) values.push_back(p.central_deadline_s);
  const LogAxis y = LogAxis::covering(values, top + ph, top);
  // Frame, decades, sizes.
  w.rect(left, top, pw, ph, Style{"none", "#444", 1, "", 1});
  for (double v : y.decades()) {
    w.line({left, y.at(v)}, {left + pw, y.at(v)}, Style{"none", "#ddd", 1, "", 1});
    w.text({left - 6, y.at(v) + 4}, time_label(v), {10, "#000", "end", false});
    for (int k = 2; k <= 9 && v < y.hi; ++k)
      w.line({left, y.at(v * k)}, {left + 4, y.at(v * k)}, Style{"none", "#888", 1, "", 1});
  }
  for (std::size_t i = 0; i < n; ++i) w.text({X(i), top + ph + 16}, p.region_sizes[i].text(), {10, "#000", "middle", false});
  w.text({left + pw / 2, height - 22}, "work region of each robot (rows x columns), no obstacles", {12, "#000", "middle", false});
  w.text({12, top - 14}, "planning time", {12, "#000", "start", false});

  std::vector<PlotKey> legend;
  // The paper's figures first, underneath ours: bands for the ranges, hollow diamonds for means.
  w.rect(left, y.at(46.5e-3), pw, y.at(5.2e-3) - y.at(46.5e-3), Style{"#999", "", 0, "", 0.18});
  legend.push_back({PlotKey::Marker::None, true, "#999", "", false, "paper: one synthesis, 5.2-46.5 ms"});
  for (int robots : p.robots) {
    const PaperFigures f = paper_figures(robots, p.region_sizes.front());
    if (!f.per_solution_s) continue;
    const std::string& colour = colour_of(robots);
    const double y1 = y.at(f.per_solution_s->second), y0 = y.at(f.per_solution_s->first);
    w.rect(left, y1, pw, std::max(2.0, y0 - y1), Style{colour, colour, 0.8, "3 3", 0.22});
    legend.push_back({PlotKey::Marker::None, true, colour, "", false,
                      "paper: per solution, " + std::to_string(robots) + " robots, " + fixed1(f.per_solution_s->first) +
                          "-" + fixed1(f.per_solution_s->second) + " s"});
  }
  bool paper_central = false, paper_unfinished = false;
  for (const PlanningCellSummary& s : cells) {
    const std::string& colour = colour_of(s.robots);
    const double x = X(size_index(s.size)) + 8;
    if (s.paper.central_s) {
      w.polygon(diamond({x, y.at(*s.paper.central_s)}, 6), Style{"#fff", colour, 1.6, "", 1});
      paper_central = true;
    } else if (s.paper.central_unfinished) {
      w.polygon(diamond({x, top + 8}, 6), Style{"#fff", colour, 1.6, "", 1});
      w.text({x, top + 26}, "n.f.", {9, colour, "middle", false});
      paper_unfinished = true;
    }
  }
  if (paper_central || paper_unfinished)
    legend.push_back({PlotKey::Marker::Diamond, false, colour_of(2), "-", true,
                      std::string("paper: centralized, 2 robots (mean)") + (paper_unfinished ? "; n.f.: not finished" : "")});
  // The baseline's deadline.
  if (any_timeout) {
    w.line({left, y.at(p.central_deadline_s)}, {left + pw, y.at(p.central_deadline_s)}, Style{"none", "#c00", 1, "6 3", 0.8});
    w.text({left + pw - 4, y.at(p.central_deadline_s) - 4}, "centralized deadline " + number_text(p.central_deadline_s) + " s",
           {9, "#c00", "end", false});
  }
  // Ours: one colour per robot count; solid per solution, dashed per synthesis, dotted centralized.
  for (int robots : p.robots) {
    const std::string& colour = colour_of(robots);
    std::vector<Point> dec, syn, cen;
    for (const PlanningCellSummary& s : cells) {
      if (s.robots != robots) continue;
      const double x = X(size_index(s.size));
      if (auto m = mean_of(s.decompose_ms)) dec.push_back({x - 8, y.at(*m / 1e3)});
      if (auto m = mean_of(s.synthesis_ms)) syn.push_back({x - 8, y.at(*m / 1e3)});
      const std::size_t decided = s.central_found + s.central_infeasible;
      if (auto m = mean_of(s.central_ms)) {
        cen.push_back({x, y.at(*m / 1e3)});
        if (decided < s.central_run)
          w.text({x + 9, y.at(*m / 1e3) + 4}, std::to_string(decided) + "/" + std::to_string(s.central_run),
                 {9, colour, "start", false, true});
      } else if (s.central_run > 0) {
        // Nothing decided within the deadline: a cross on the deadline line.
        const double yy = y.at(p.central_deadline_s);
        w.line({x - 5, yy - 5}, {x + 5, yy + 5}, Style{"none", colour, 2, "", 1});
        w.line({x - 5, yy + 5}, {x + 5, yy - 5}, Style{"none", colour, 2, "", 1});
        w.text({x + 8, yy + 14}, "0/" + std::to_string(s.central_run), {9, colour, "start", false, true});
      }
    }
    if (dec.size() > 1) w.polyline(dec, Style{"none", colour, 1.8, "", 0.9});
    for (const Point& q : dec) w.circle(q, 4, Style{colour, colour, 1, "", 1});
    if (syn.size() > 1) w.polyline(syn, Style{"none", colour, 1.5, "6 3", 0.9});
    for (const Point& q : syn) w.rect(q.x - 3.5, q.y - 3.5, 7, 7, Style{colour, colour, 1, "", 1});
    if (cen.size() > 1) w.polyline(cen, Style{"none", colour, 1.5, "1.5 3", 0.9});
    for (const Point& q : cen) w.polygon(triangle(q, 5), Style{colour, colour, 1, "", 1});
    const std::string r = std::to_string(robots) + " robots";
    legend.push_back({PlotKey::Marker::Disc, false, colour, "", false, "ours, " + r + ": per solution (mean)"});
    legend.push_back({PlotKey::Marker::Square, false, colour, "6 3", false, "ours, " + r + ": per synthesis (mean)"});
    legend.push_back({PlotKey::Marker::Triangle, false, colour, "1.5 3", false, "ours, " + r + ": centralized (mean, decided)"});
  }
  const double below = draw_keys(w, left + pw + 16, top - 6, legend);
  w.text({left + pw + 16, below + 4}, "k/n: instances the centralized baseline", {9, "#444", "start", false});
  w.text({left + pw + 16, below + 16}, "decided within its deadline", {9, "#444", "start", false});
  w.text({left + pw + 16, below + 34}, "ours: C++ on this machine (wall clock);", {9, "#444", "start", false});
  w.text({left + pw + 16, below + 46}, "paper: Python + UPPAAL", {9, "#444", "start", false});
  return w.finish();
}

int run_planning_experiment(const Campaign& c, ExperimentOptions o) {
  const std::vector<PlanningRun> planned = expand_planning(c);
  std::vector<RunConfig> runs;
  for (const PlanningRun& r : planned) runs.push_back(r.run);
  o.arguments = [&](const RunConfig& run, const std::string& dir) {
    return planning_run_arguments(c, planned.at(run.index), dir);
  };
  o.measure = [&](const RunConfig& run, const std::string& dir, int exit_code, RunResult& res) {
    const fs::path file = fs::path(dir) / "planning.json";
    if (exit_code != 0) {
      res.status = RunStatus::Failed;
      res.error = "exit code " + std::to_string(exit_code) + " (see output.log)";
      return;
    }
    auto m = fs::exists(file) ? read_planning_measurement(read_text_file(file))
                              : Result<PlanningMeasurement, std::string>::failure("no planning.json (see output.log)");
    if (!m) {
      res.status = RunStatus::Failed;
      res.error = "planning.json: " + m.error();
      return;
    }
    // "held" in result.json: the run measured everything (its row is in planning.json).
    res.status = RunStatus::Held;
    res.trace = (fs::path("runs") / run.id / "planning.json").string();
  };
  std::cerr << "experiment " << c.name << ": " << runs.size() << " runs (planning), " << o.jobs << " at a time, into "
            << o.out << "\n";
  const ExperimentOutcome outcome = run_experiment(c, runs, o);

  // The results come from the runs' planning.json files alone.
  std::vector<std::optional<PlanningMeasurement>> measured(runs.size());
  std::size_t finished = 0, bad = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const auto& r = outcome.results[i];
    if (!r) continue;
    ++finished;
    if (r->status != RunStatus::Held) {
      ++bad;
      continue;
    }
    auto m = read_planning_measurement(read_text_file(fs::path(o.out) / r->trace));
    if (m) measured[i] = std::move(m).value();
    else ++bad;
  }
  const std::vector<PlanningCellSummary> cells = summarize_planning(c, planned, outcome.results, measured);
  write_file_atomically((fs::path(o.out) / "planning_time.svg").string(), planning_plot(c, cells));
  write_file_atomically((fs::path(o.out) / "results.csv").string(),
                        planning_results_csv(c, planned, outcome.results, measured));
  write_file_atomically((fs::path(o.out) / "results.json").string(),
                        planning_results_json(c, planned, outcome.results, measured));
  write_file_atomically((fs::path(o.out) / "summary.md").string(),
                        planning_summary_markdown(c, cells, {"planning_time.svg"}));
  std::cout << "experiment " << c.name << ": " << finished << "/" << runs.size() << " runs finished ("
            << outcome.resumed << " from an earlier invocation), " << bad << " failed or timed out\n"
            << "results: " << (fs::path(o.out) / "results.csv").string() << ", "
            << (fs::path(o.out) / "results.json").string() << "; summary: " << (fs::path(o.out) / "summary.md").string()
            << "; plot: " << (fs::path(o.out) / "planning_time.svg").string() << "\n";
  if (outcome.interrupted) {
    std::cerr << "mitl experiment: interrupted; " << finished << " finished runs are kept, continue with --resume\n";
    return 130;
  }
  return bad > 0 ? 1 : 0;
}

Runner add_planning_run(CLI::App& app) {
  auto o = std::make_shared<PlanningRunOptions>();
  // Hidden (no description): `mitl experiment` starts it for each run of a planning campaign.
  CLI::App* sub = app.add_subcommand("planning-run", "");
  sub->group("");
  sub->add_option("--robots", o->robots, "Heavy robots")->check(CLI::Range(1, 64))->required();
  sub->add_option("--region-size", o->region_size, "Cells per region, ROWSxCOLS or SIDE")->required();
  sub->add_option("--seed", o->seed, "Generator seed")->required();
  sub->add_option("--central-deadline-s", o->central_deadline_s, "Deadline of the centralized baseline; 0: not run")
      ->check(CLI::Range(0.0, 86400.0))
      ->required();
  sub->add_option("--out", o->out, "Run directory")->required();
  return [o] { return run_planning_run(*o); };
}

}  // namespace mitl::cli
