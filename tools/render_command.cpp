// `mitl render`: SVG pictures of a trace (docs/design.md §4): the map, an overview of all paths, one
// trajectory per robot (the paper's "Trajectory of heavy-duty robot Ri" figures) and, with
// --tick, a snapshot of positions, sensing ranges and links. The trace is self-contained, so the
// scenario file is not needed; the reader rebuilds the parts of a Scenario the pictures use.
#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/world/world.hpp"
#include "svg_writer.hpp"

namespace mitl::cli {
namespace {

using Json = nlohmann::ordered_json;  // keeps the robots in file order

/// The events the pictures use: collect/deliver for the agile rounds, plan/replan for goals.
struct TraceEventView {
  Tick tick = 0;
  EventKind type = EventKind::Drop;
  std::string to, robot, mission;
  bool accepted = false;
};

/// What a picture needs from a trace. `sc.robots[i]` moves along `paths[i]`.
struct TraceModel {
  std::string file;
  Scenario sc;
  std::vector<std::vector<Cell>> paths;
  std::vector<TraceEventView> events;
};

/// Reads a trace and ends with exit 2, naming the file and the key, at the first thing it cannot
/// use. Checks only what rendering relies on; `mitl check`-style rules are check_trace()'s job.
class TraceReader {
 public:
  explicit TraceReader(std::string file) { m_.file = std::move(file); }

  TraceModel read() {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(m_.file, ec))
      fail(m_.file + ": cannot read the trace: " + (std::filesystem::exists(m_.file, ec) ? "not a regular file" : "no such file"));
    std::ifstream in(m_.file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) fail(m_.file + ": cannot read the trace");
    Json j;
    try {
      j = Json::parse(text.str());
    } catch (const Json::exception& e) {
      fail(m_.file + ": not valid JSON: " + e.what());
    }
    if (!j.is_object()) bad("", "the trace is not a JSON object");
    if (const std::string f = str_at(j, "", "format"); f != "mitl-trace/1") bad("format", "'" + f + "' is not \"mitl-trace/1\"");
    m_.sc.name = str_at(j, "", "scenario");
    m_.sc.ticks_per_unit = static_cast<int>(int_at(j, "", "ticks_per_unit", 1));
    m_.sc.ticks_per_unit_given = true;
    read_map(at(j, "", "map"));
    for (const auto& [name, v] : obj_at(j, "", "regions").items()) {
      const std::string key = "regions." + name;
      const Cell rows = range(at(object(v, key), key, "rows"), key + ".rows", m_.sc.grid.rows());
      const Cell cols = range(at(v, key, "cols"), key + ".cols", m_.sc.grid.cols());
      m_.sc.regions.push_back(Region{name, rows.row, rows.col, cols.row, cols.col});
    }
    for (const auto& [name, v] : obj_at(j, "", "cells").items()) m_.sc.cells[name] = cell(v, "cells." + name);
    const std::string metric = str_at(obj_at(j, "", "sensing"), "sensing", "metric");
    if (metric != "euclidean" && metric != "chebyshev") bad("sensing.metric", "expected \"euclidean\" or \"chebyshev\"");
    m_.sc.metric = metric == "euclidean" ? SensingMetric::Euclidean : SensingMetric::Chebyshev;
    const Json& robots = obj_at(j, "", "robots");
    if (robots.empty()) bad("robots", "no robots");
    for (const auto& [name, v] : robots.items()) read_robot(name, object(v, "robots." + name));
    const Json& events = at(j, "", "events");
    if (!events.is_array()) bad("events", "expected an array");
    for (std::size_t i = 0; i < events.size(); ++i) read_event(object(events[i], "events[" + std::to_string(i) + "]"), i);
    return std::move(m_);
  }

 private:
  [[noreturn]] void bad(const std::string& key, const std::string& message) const {
    fail(Diagnostic{m_.file, 0, 0, key, message, "", 0, 0});
  }
  // Accessors take the key of the enclosing object and a member name; errors name "prefix.name".
  static std::string join(const std::string& prefix, const char* name) { return prefix.empty() ? name : prefix + "." + name; }
  const Json& at(const Json& obj, const std::string& prefix, const char* name) const {
    auto it = obj.find(name);
    if (it == obj.end()) bad(join(prefix, name), "missing");
    return *it;
  }
  const Json& object(const Json& v, const std::string& key) const {
    if (!v.is_object()) bad(key, "expected an object");
    return v;
  }
  const Json& obj_at(const Json& obj, const std::string& prefix, const char* name) const {
    return object(at(obj, prefix, name), join(prefix, name));
  }
  std::string str_at(const Json& obj, const std::string& prefix, const char* name) const {
    const Json& v = at(obj, prefix, name);
    if (!v.is_string()) bad(join(prefix, name), "expected a string");
    return v.get<std::string>();
  }
  long long integer(const Json& v, const std::string& key, long long lo, long long hi = 1 << 30) const {
    if (!v.is_number_integer() || (v.is_number_unsigned() && v.get<unsigned long long>() > 1ULL << 62))
      bad(key, "expected an integer");
    const auto x = v.get<long long>();
    if (x < lo || x > hi) bad(key, std::to_string(x) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return x;
  }
  long long int_at(const Json& obj, const std::string& prefix, const char* name, long long lo, long long hi = 1 << 30) const {
    return integer(at(obj, prefix, name), join(prefix, name), lo, hi);
  }
  Cell cell(const Json& v, const std::string& key) const {
    if (!v.is_array() || v.size() != 2) bad(key, "expected [row, col]");
    const Cell c{static_cast<int>(integer(v[0], key + "[0]", 0)), static_cast<int>(integer(v[1], key + "[1]", 0))};
    if (!m_.sc.grid.in_bounds(c))
      bad(key, to_string(c) + " is outside the " + std::to_string(m_.sc.grid.rows()) + "x" +
                   std::to_string(m_.sc.grid.cols()) + " map");
    return c;
  }
  /// [lo, hi] with 0 <= lo <= hi < limit, returned as {lo, hi}.
  Cell range(const Json& v, const std::string& key, int limit) const {
    if (!v.is_array() || v.size() != 2) bad(key, "expected [lo, hi]");
    const auto lo = integer(v[0], key + "[0]", 0, limit - 1);
    return Cell{static_cast<int>(lo), static_cast<int>(integer(v[1], key + "[1]", lo, limit - 1))};
  }

  void read_map(const Json& v) {
    if (!v.is_array() || v.empty()) bad("map", "expected a non-empty array of strings");
    std::string ascii;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_string()) bad("map[" + std::to_string(i) + "]", "expected a string");
      ascii += v[i].get<std::string>() + "\n";
    }
    auto g = Grid::from_ascii(ascii);
    if (!g) bad("map", g.error().message);
    m_.sc.grid = g.value();
  }

  void read_robot(const std::string& name, const Json& v) {
    const std::string key = "robots." + name;
    // The name becomes part of a file name (robot_<NAME>.svg): no separators, no "..".
    const bool safe = !name.empty() && name.front() != '.' && std::all_of(name.begin(), name.end(), [](char ch) {
      return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
    });
    if (!safe) bad(key, "robot name '" + name + "' cannot be used in a file name (letters, digits, _ - . only)");
    RobotSpec r;
    r.name = name;
    const std::string kind = str_at(v, key, "kind");
    if (kind != "heavy" && kind != "agile") bad(key + ".kind", "expected \"heavy\" or \"agile\"");
    r.kind = kind == "heavy" ? RobotKind::Heavy : RobotKind::Agile;
    const Json& radius = at(v, key, "sensing_radius");
    if (!radius.is_number() || !(radius.get<double>() >= 0 && radius.get<double>() <= 1e6))
      bad(key + ".sensing_radius", "expected a number in 0..1e6");
    r.sensing_radius = radius.get<double>();
    r.step_ticks = static_cast<int>(int_at(v, key, "step_ticks", 1));
    if (r.kind == RobotKind::Heavy) {
      r.region = str_at(v, key, "region");
      r.mission = str_at(v, key, "mission");
    }
    const Json& path = at(v, key, "path");
    if (!path.is_array() || path.empty()) bad(key + ".path", "expected a non-empty array of [row, col]");
    std::vector<Cell> cells;
    cells.reserve(path.size());
    for (std::size_t k = 0; k < path.size(); ++k) cells.push_back(cell(path[k], key + ".path[" + std::to_string(k) + "]"));
    if (!m_.paths.empty() && cells.size() != m_.paths.front().size())
      bad(key + ".path", "has " + std::to_string(cells.size()) + " entries, robots." + m_.sc.robots.front().name +
                             ".path has " + std::to_string(m_.paths.front().size()) + " (paths are dense, one per tick)");
    r.start = cells.front();
    m_.sc.robots.push_back(std::move(r));
    m_.paths.push_back(std::move(cells));
  }

  void read_event(const Json& e, std::size_t i) {
    const std::string key = "events[" + std::to_string(i) + "]";
    TraceEventView ev;
    ev.tick = int_at(e, key, "tick", 0, 1LL << 40);
    const std::string type = str_at(e, key, "type");
    const auto kind = parse_event_kind(type);
    if (!kind) bad(key + ".type", "unknown event type '" + type + "'");
    ev.type = *kind;
    if (ev.type == EventKind::Collect) ev.to = str_at(e, key, "to");
    if (ev.type == EventKind::Plan || ev.type == EventKind::Replan) {
      ev.robot = str_at(e, key, "robot");
      ev.mission = str_at(e, key, "mission");
      const Json& acc = at(e, key, "accepted");
      if (!acc.is_boolean()) bad(key + ".accepted", "expected a boolean");
      ev.accepted = acc.get<bool>();
    }
    m_.events.push_back(std::move(ev));
  }

  TraceModel m_;
};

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
    for (std::size_t i = 0; i < m.sc.robots.size(); ++i) draw_robot_disc(w, m.sc.robots[i].start, m.sc.robots[i].name, robot_colour(i));
}

Style path_style(const RobotSpec& r, std::size_t i) {
  return r.kind == RobotKind::Heavy ? Style{"none", robot_colour(i), 2.5, "", 0.85} : Style{"none", robot_colour(i), 2, "6 4", 0.85};
}

/// The marks in their robots' colours; several in one cell nest and stack their labels.
void draw_marks(SvgWriter& w, const TraceModel& m, const std::vector<Mark>& marks, bool with_robot) {
  std::map<Cell, int> depth;
  for (const Mark& mk : marks) {
    std::size_t i = 0;
    while (i < m.sc.robots.size() && m.sc.robots[i].name != mk.robot) ++i;
    draw_cell_marker(w, mk.cell, std::min(depth[mk.cell]++, 3), robot_colour(i),  // deeper insets would vanish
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
    for (const TraceEventView& e : m.events)
      if (e.type == EventKind::Collect && e.to == r.name) last_collect = std::max(last_collect, e.tick);
    const auto moved = static_cast<Tick>(arrivals(m.paths[i], 0, end).back());
    if (last_collect > 0 && last_collect < moved) rounds = {{0, last_collect}, {last_collect, moved}};
  } else {
    // The goals it actually planned for: its last accepted plan, else the mission as written.
    std::string text = r.mission, key = "robots." + r.name + ".mission";
    for (std::size_t k = 0; k < m.events.size(); ++k) {
      const TraceEventView& e = m.events[k];
      if ((e.type == EventKind::Plan || e.type == EventKind::Replan) && e.robot == r.name && e.accepted) {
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
    w.polyline(path_points(m.paths[i], t0, t1), path_style(r, i), r.name);
    draw_arrival_labels(w, m.paths[i], t0, t1, robot_colour(i));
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
    w.polyline(path_points(m.paths[i], 0, static_cast<Tick>(m.paths[i].size()) - 1), path_style(m.sc.robots[i], i),
               m.sc.robots[i].name);
  std::vector<LegendEntry> rows;
  for (std::size_t i = 0; i < m.sc.robots.size(); ++i) {
    const RobotSpec& r = m.sc.robots[i];
    rows.push_back({LegendEntry::Symbol::Line, path_style(r, i),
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
    const Style range{robot_colour(i), robot_colour(i), 1, "3 2", 0.25};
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
    draw_robot_disc(w, at(i), m.sc.robots[i].name, robot_colour(i));
    rows.push_back({LegendEntry::Symbol::Disc, {robot_colour(i), "#000", 1, "", 1},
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
  const TraceModel m = TraceReader(o.trace).read();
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
