// `mitl render`: SVG pictures of a trace (docs/design.md §4): the map, an overview of all paths, one
// trajectory per robot (the paper's "Trajectory of heavy-duty robot Ri" figures) and, with
// --tick, a snapshot of positions, sensing ranges and links. The trace is self-contained, so the
// scenario file is not needed: read_trace() rebuilds the scenario from the trace.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "command.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/trace/trace_reader.hpp"
#include "mitl/world/world.hpp"
#include "svg_writer.hpp"

namespace mitl::cli {
namespace {

/// What a picture needs from a trace. `sc.robots[i]` moves along `paths[i]`, one cell per tick
/// (the drawing helpers walk ticks).
struct TraceModel {
  std::string file;
  Scenario sc;
  std::vector<std::vector<Cell>> paths;
  std::vector<TraceEvent> events;
};

[[noreturn]] void bad(const std::string& file, const std::string& key, const std::string& message) {
  fail(Diagnostic{file, 0, 0, key, message, "", 0, 0});
}

/// "(r,c) is outside the RxC map".
std::string off_map(const Grid& g, Cell c) {
  return to_string(c) + " is outside the " + std::to_string(g.rows()) + "x" + std::to_string(g.cols()) + " map";
}

/// Reads the trace with read_trace() and ends with exit 2, naming the file and the key, at its
/// first problem; then checks what drawing relies on beyond the format: robot names usable in
/// file names, every cell on the map, radii a picture can hold. The rules of `check_trace()`
/// (moves, links, verdict) are not needed to draw and are not checked.
TraceModel read_model(const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    fail(file + ": cannot read the trace: " + (std::filesystem::exists(file, ec) ? "not a regular file" : "no such file"));
  std::ifstream in(file, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in) fail(file + ": cannot read the trace");
  auto read = read_trace(text.str());
  if (!read) {
    Diagnostic d = read.error().diagnostics.front();
    d.file = file;
    fail(d);
  }
  TraceFile& t = read.value();
  TraceModel m{file, std::move(t.scenario), {}, std::move(t.recording.events)};
  const Grid& g = m.sc.grid;
  for (const auto& [name, c] : m.sc.cells)
    if (!g.in_bounds(c)) bad(file, "cells." + name, off_map(g, c));
  for (const RobotSpec& r : m.sc.robots) {
    const std::string key = "robots." + r.name;
    // The name becomes part of a file name (robot_<NAME>.svg): no separators, no "..".
    const bool safe = !r.name.empty() && r.name.front() != '.' && std::all_of(r.name.begin(), r.name.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
    });
    if (!safe) bad(file, key, "robot name '" + r.name + "' cannot be used in a file name (letters, digits, _ - . only)");
    if (r.sensing_radius > 1e6) bad(file, key + ".sensing_radius", "expected a number in 0..1e6");
    if (!g.in_bounds(r.start)) bad(file, key + ".start", off_map(g, r.start));
    const TimedPath& path = t.recording.paths.at(r.name);
    for (const TimedPath::Change& ch : path.changes())
      if (!g.in_bounds(ch.cell)) bad(file, key + ".path", "at tick " + std::to_string(ch.tick) + ": " + off_map(g, ch.cell));
    m.paths.push_back(path.to_dense());
  }
  return m;
}

/// A cell some robot must visit by a mission term, e.g. R1 at (1,3) for "G[7,10]".
struct Mark {
  std::string robot;
  Cell cell;
  std::string window;  ///< "G[7,10]", in time units as written
};

/// The atoms of `text` analyzed as `owner`'s mission; a mission that does not analyze is bad
/// input (exit 2) naming `key`, with the caret under the offending part.
std::vector<Mark> mission_marks(const TraceModel& m, const std::string& owner, const std::string& text,
                                const std::string& key) {
  if (text.empty()) return {};
  auto mission = analyze_mission(m.sc, owner, text, /*from_scenario=*/false);
  if (!mission) {
    Diagnostic d = mission.error();
    d.file = m.file;
    d.key = key;
    d.line = d.column = 0;
    fail(d);
  }
  std::vector<Mark> out;
  for (const MissionTerm& t : mission->terms)
    for (const MissionAtom& a : t.atoms)
      out.push_back({a.robot, a.cell, std::string(t.kind == TermKind::Eventually ? "F" : "G") + to_string(t.interval)});
  return out;
}

/// The map layer, plus the robot starts when `starts`.
void draw_map(SvgWriter& w, const TraceModel& m, const std::string& title, bool starts) {
  draw_grid_map(w, m.sc.grid, m.sc.regions, m.sc.cells, title);
  if (starts)
    for (std::size_t i = 0; i < m.sc.robots.size(); ++i) draw_robot_disc(w, m.sc.robots[i].start, m.sc.robots[i].name, robot_colour(i, m.sc.robots.size()));
}

Style path_style(const RobotSpec& r, std::size_t i, std::size_t n) {
  return r.kind == RobotKind::Heavy ? Style{"none", robot_colour(i, n), 2.5, "", 0.85} : Style{"none", robot_colour(i, n), 2, "6 4", 0.85};
}

/// The marks in their robots' colours; several in one cell nest and stack their labels.
void draw_marks(SvgWriter& w, const TraceModel& m, const std::vector<Mark>& marks, bool with_robot) {
  std::map<Cell, int> depth;
  for (const Mark& mk : marks) {
    std::size_t i = 0;
    while (i < m.sc.robots.size() && m.sc.robots[i].name != mk.robot) ++i;
    draw_cell_marker(w, mk.cell, std::min(depth[mk.cell]++, 3), robot_colour(i, m.sc.robots.size()),  // deeper insets would vanish
                     (with_robot ? mk.robot + " " : std::string()) + mk.window);
  }
}

/// One panel per round of robot i: the agile robot's round 1 ends at the last collect sent to
/// it (it has then heard every heavy robot), round 2 is the delivery tour after it.
std::string robot_picture(const TraceModel& m, std::size_t i) {
  const RobotSpec& r = m.sc.robots[i];
  const Tick end = static_cast<Tick>(m.paths[i].size()) - 1;
  std::vector<std::pair<Tick, Tick>> rounds{{0, end}};
  std::vector<Mark> marks;
  if (r.kind == RobotKind::Agile) {
    Tick last_collect = -1;
    for (const TraceEvent& e : m.events)
      if (e.type == EventKind::Collect && e.to == r.name) last_collect = std::max(last_collect, e.tick);
    const auto moved = static_cast<Tick>(arrivals(m.paths[i], 0, end).back());
    if (last_collect > 0 && last_collect < moved) rounds = {{0, last_collect}, {last_collect, moved}};
  } else {
    // The goals it actually planned for: its last accepted plan, else the mission as written.
    std::string text = r.mission, key = "robots." + r.name + ".mission";
    for (std::size_t k = 0; k < m.events.size(); ++k) {
      const TraceEvent& e = m.events[k];
      if ((e.type == EventKind::Plan || e.type == EventKind::Replan) && e.robot == r.name && e.ok) {
        text = e.mission;
        key = "events[" + std::to_string(k) + "].mission";
      }
    }
    for (const Mark& mk : mission_marks(m, r.name, text, key))
      if (mk.robot == r.name) marks.push_back(mk);
  }
  const double panel = map_width(m.sc.grid);
  SvgWriter w(panel * static_cast<double>(rounds.size()), map_height(m.sc.grid), "Trajectory of robot " + r.name);
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    const auto [t0, t1] = rounds[k];
    std::string title = r.kind == RobotKind::Heavy ? "Trajectory of heavy-duty robot " + r.name : "Trajectory of agile robot " + r.name;
    if (rounds.size() > 1) title += ", round " + std::to_string(k + 1);
    w.begin_group(panel * static_cast<double>(k), 0);
    draw_map(w, m, title, false);
    draw_marks(w, m, marks, false);
    w.polyline(path_points(m.paths[i], t0, t1), path_style(r, i, m.sc.robots.size()), r.name);
    draw_arrival_labels(w, m.paths[i], t0, t1, robot_colour(i, m.sc.robots.size()));
    w.text({kLeft, map_height(m.sc.grid) - 10},
           "labels: arrival ticks " + std::to_string(t0) + ".." + std::to_string(t1) + " (" +
               std::to_string(m.sc.ticks_per_unit) + " ticks per time unit)",
           {9, "#444", "start", false});
    w.end_group();
  }
  return w.finish();
}

std::string overview_picture(const TraceModel& m) {
  const Grid& g = m.sc.grid;
  SvgWriter w(map_width(g) + kLegend, map_height(g), "Overview of " + m.sc.name);
  draw_map(w, m, "Paths of all robots, " + m.sc.name, true);
  for (std::size_t i = 0; i < m.sc.robots.size(); ++i) {
    const RobotSpec& r = m.sc.robots[i];
    if (r.kind == RobotKind::Heavy) draw_marks(w, m, mission_marks(m, r.name, r.mission, "robots." + r.name + ".mission"), true);
  }
  for (std::size_t i = 0; i < m.sc.robots.size(); ++i)
    w.polyline(path_points(m.paths[i], 0, static_cast<Tick>(m.paths[i].size()) - 1), path_style(m.sc.robots[i], i, m.sc.robots.size()),
               m.sc.robots[i].name);
  std::vector<LegendEntry> rows;
  for (std::size_t i = 0; i < m.sc.robots.size(); ++i) {
    const RobotSpec& r = m.sc.robots[i];
    rows.push_back({LegendEntry::Symbol::Line, path_style(r, i, m.sc.robots.size()),
                    r.name + (r.kind == RobotKind::Heavy ? "  heavy, " + r.region : std::string("  agile"))});
  }
  rows.push_back({LegendEntry::Symbol::Square, {"none", "#000", 2, "", 1}, "mission cell, window in time units"});
  rows.push_back({LegendEntry::Symbol::Disc, {"#888", "#000", 1, "", 1}, "start"});
  draw_legend(w, map_width(g), kTop + 10, "Robots", rows);
  return w.finish();
}

/// Positions at tick t, sensing ranges (circles, or squares under the Chebyshev metric) and a
/// line between every linked pair, computed with the world's own link predicate.
std::string snapshot_picture(const TraceModel& m, Tick t) {
  const Grid& g = m.sc.grid;
  const std::size_t n = m.sc.robots.size();
  const auto at = [&](std::size_t i) { return m.paths[i][static_cast<std::size_t>(t)]; };
  SvgWriter w(map_width(g) + kLegend, map_height(g), "Snapshot at tick " + std::to_string(t));
  draw_map(w, m, "Tick " + std::to_string(t) + " (t = " + svg_num(static_cast<double>(t) / m.sc.ticks_per_unit) + ")", false);
  for (std::size_t i = 0; i < n; ++i) {
    const Point p = cell_centre(at(i));
    const double rad = m.sc.robots[i].sensing_radius * kCell;
    const Style range{robot_colour(i, m.sc.robots.size()), robot_colour(i, m.sc.robots.size()), 1, "3 2", 0.25};
    if (m.sc.metric == SensingMetric::Euclidean) w.circle(p, rad, range);
    else w.rect(p.x - rad, p.y - rad, 2 * rad, 2 * rad, range);
  }
  std::vector<std::string> links(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      if (linked(g, m.sc.robots[i], at(i), m.sc.robots[j], at(j), m.sc.metric)) {
        w.line(cell_centre(at(i)), cell_centre(at(j)), {"none", "#119911", 3, "", 1});
        links[i] += " " + m.sc.robots[j].name;
        links[j] += " " + m.sc.robots[i].name;
      }
  std::vector<LegendEntry> rows;
  for (std::size_t i = 0; i < n; ++i) {
    draw_robot_disc(w, at(i), m.sc.robots[i].name, robot_colour(i, m.sc.robots.size()));
    rows.push_back({LegendEntry::Symbol::Disc, {robot_colour(i, m.sc.robots.size()), "#000", 1, "", 1},
                    m.sc.robots[i].name + " " + to_string(at(i)) + "  r=" + svg_num(m.sc.robots[i].sensing_radius) +
                        (links[i].empty() ? "" : "  linked:" + links[i])});
  }
  draw_legend(w, map_width(g), kTop, "Robots at tick " + std::to_string(t), rows);
  return w.finish();
}

struct RenderOptions {
  std::string trace;
  std::string out;
  long long tick = 0;
  CLI::Option* tick_option = nullptr;
};

int run_render(const RenderOptions& o) {
  const TraceModel m = read_model(o.trace);
  const Tick ticks = static_cast<Tick>(m.paths.front().size());
  if (o.tick_option->count() > 0 && (o.tick < 0 || o.tick >= ticks))
    fail("--tick: " + std::to_string(o.tick) + " is outside the run of " + o.trace + " (ticks 0.." +
         std::to_string(ticks - 1) + ")");
  // All pictures are built before anything is written, so bad input leaves no partial output.
  std::vector<std::pair<std::string, std::string>> files;
  SvgWriter map(map_width(m.sc.grid), map_height(m.sc.grid), "Map of " + m.sc.name);
  draw_map(map, m, "Map of " + m.sc.name, true);
  files.emplace_back("map.svg", map.finish());
  files.emplace_back("overview.svg", overview_picture(m));
  for (std::size_t i = 0; i < m.sc.robots.size(); ++i)
    files.emplace_back("robot_" + m.sc.robots[i].name + ".svg", robot_picture(m, i));
  if (o.tick_option->count() > 0) files.emplace_back("snapshot_" + std::to_string(o.tick) + ".svg", snapshot_picture(m, o.tick));
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(o.out, ec);
  if (ec || !fs::is_directory(o.out)) fail("--out: cannot create directory " + o.out + (ec ? ": " + ec.message() : ""));
  for (const auto& [name, text] : files) {
    const fs::path path = fs::path(o.out) / name;
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) fail("--out: cannot write " + path.string());
    std::cout << path.string() << "\n";
  }
  return 0;
}

}  // namespace

Runner add_render(CLI::App& app) {
  auto o = std::make_shared<RenderOptions>();
  CLI::App* sub = app.add_subcommand("render", "Draw a trace as SVG pictures (map, paths, trajectories, snapshot)");
  sub->add_option("trace", o->trace, "Trace JSON written by `mitl sim` or mitl-world")->required();
  sub->add_option("--out", o->out, "Directory for the SVG files (created when missing)")->required();
  o->tick_option = sub->add_option("--tick", o->tick, "Also draw snapshot_<T>.svg: positions, sensing ranges, links");
  return [o] { return run_render(*o); };
}

}  // namespace mitl::cli
