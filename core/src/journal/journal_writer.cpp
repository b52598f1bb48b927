// The run journal's writer (journal_writer.hpp). Channels and their payloads are described in
// docs/trace.md ("The journal"); the Foxglove ones follow Foxglove's published schemas.
#include "mitl/journal/journal_writer.hpp"

#include <algorithm>
#include <set>

#include "../trace/trace_json.hpp"
#include "journal_json.hpp"
#include "journal_schemas.hpp"
#include "mitl/base/error.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/journal/mcap_writer.hpp"

namespace mitl {
namespace {

using journal_detail::Json;

/// Simulated time of a tick in nanoseconds: a time unit is one second.
std::uint64_t tick_ns(Tick t, int ticks_per_unit) {
  const auto k = static_cast<std::uint64_t>(ticks_per_unit);
  const auto u = static_cast<std::uint64_t>(t);
  return (u / k) * 1000000000ULL + (u % k) * 1000000000ULL / k;
}

Json time_json(std::uint64_t ns) { return Json{{"sec", ns / 1000000000ULL}, {"nsec", ns % 1000000000ULL}}; }

Json vec3(double x, double y, double z) { return Json{{"x", x}, {"y", y}, {"z", z}}; }
Json pose(double x, double y, double z) {
  return Json{{"position", vec3(x, y, z)}, {"orientation", Json{{"x", 0}, {"y", 0}, {"z", 0}, {"w", 1}}}};
}
Json color(double r, double g, double b, double a) { return Json{{"r", r}, {"g", g}, {"b", b}, {"a", a}}; }
/// The centre of a cell in the scene: x along columns, y up the screen (row 0 at the top).
double cell_x(Cell c) { return c.col + 0.5; }
double cell_y(Cell c) { return -(c.row + 0.5); }

Json cube(Cell c, double z, double height, const Json& rgba, double size = 1.0) {
  return Json{{"pose", pose(cell_x(c), cell_y(c), z)}, {"size", vec3(size, size, height)}, {"color", rgba}};
}
Json text(Cell c, double z, const std::string& s) {
  return Json{{"pose", pose(cell_x(c), cell_y(c), z)}, {"billboard", true}, {"font_size", 14.0}, {"scale_invariant", true},
              {"color", color(1, 1, 1, 1)}, {"text", s}};
}
Json entity(std::uint64_t ns, const std::string& id) {
  return Json{{"timestamp", time_json(ns)}, {"frame_id", "map"}, {"id", id}, {"lifetime", time_json(0)},
              {"frame_locked", false}, {"metadata", Json::array()}, {"arrows", Json::array()}, {"cubes", Json::array()},
              {"spheres", Json::array()}, {"cylinders", Json::array()}, {"lines", Json::array()},
              {"triangles", Json::array()}, {"texts", Json::array()}, {"models", Json::array()}};
}

void append_time(std::string& out, std::uint64_t ns) {
  out += "{\"sec\":";
  journal_detail::append_int(out, static_cast<std::int64_t>(ns / 1000000000ULL));
  out += ",\"nsec\":";
  journal_detail::append_int(out, static_cast<std::int64_t>(ns % 1000000000ULL));
  out += '}';
}

/// A cell centre's coordinate: an integer plus one half, written exactly ("3.5", "-0.5").
void append_half(std::string& out, int twice) {
  if (twice < 0 && twice > -2) out += '-';  // -0.5
  journal_detail::append_int(out, twice / 2);
  out += (twice % 2 != 0) ? ".5" : "";
}

/// The entity of one robot at its cell, written directly: it is written for every robot in
/// every time unit in which it moved, which at a thousand robots is most of the journal's work.
void append_robot_entity(std::string& out, const std::string& name, bool heavy, Cell c, std::uint64_t ns) {
  auto position = [&](const char* z) {
    out += "{\"position\":{\"x\":";
    append_half(out, 2 * c.col + 1);
    out += ",\"y\":";
    append_half(out, -(2 * c.row + 1));
    out += ",\"z\":";
    out += z;
    out += "},\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}}";
  };
  out += "{\"timestamp\":";
  append_time(out, ns);
  out += ",\"frame_id\":\"map\",\"id\":";
  journal_detail::append_json_string(out, "robot/" + name);
  out += ",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":false,\"metadata\":[{\"key\":\"kind\",\"value\":";
  out += heavy ? "\"heavy\"" : "\"agile\"";
  out += "}],\"arrows\":[],\"cubes\":[{\"pose\":";
  position("0.4");
  out += ",\"size\":{\"x\":0.8,\"y\":0.8,\"z\":0.8},\"color\":";
  out += heavy ? "{\"r\":0.2,\"g\":0.45,\"b\":0.9,\"a\":1}" : "{\"r\":1,\"g\":0.55,\"b\":0.1,\"a\":1}";
  out += "}],\"spheres\":[],\"cylinders\":[],\"lines\":[],\"triangles\":[],\"texts\":[{\"pose\":";
  position("1.2");
  out += ",\"billboard\":true,\"font_size\":14,\"scale_invariant\":true,\"color\":{\"r\":1,\"g\":1,\"b\":1,\"a\":1},\"text\":";
  journal_detail::append_json_string(out, name);
  out += "}],\"models\":[]}";
}

/// One line for humans per event, for foxglove.Log.
std::string describe(const TraceEvent& e) {
  std::string s = std::string(to_string(e.type)) + ": ";
  switch (e.type) {
    case EventKind::Collect:
    case EventKind::Deliver:
    case EventKind::Relay: {
      s += e.from + " -> " + e.to + " #" + std::to_string(e.seq) + ",";
      for (std::size_t i = 0; i < e.requests.size(); ++i) s += (i ? "; " : " ") + e.requests[i];
      if (e.requests.empty()) s += " no requests";
      return s;
    }
    case EventKind::Ack: return s + e.from + " -> " + e.to + " acknowledges #" + std::to_string(e.ack_seq);
    case EventKind::Lost:
    case EventKind::InvalidMessage: return s + e.from + " -> " + e.to + " #" + std::to_string(e.seq) + " (" + e.reason + ")";
    case EventKind::Plan:
    case EventKind::Replan:
    case EventKind::NoSolution: return s + e.robot + (e.ok ? " follows " : " ") + e.mission;
    case EventKind::Task:
      return s + e.robot + " is given " + (e.requests.empty() ? std::string("?") : e.requests[0]) +
             (e.ok ? ": taken, follows " + e.mission : ": own part refused");
    case EventKind::Drop:
    case EventKind::InvalidMove: return s + e.robot + " (" + e.reason + ")";
  }
  return s;
}

int log_level(EventKind k) {
  switch (k) {
    case EventKind::Drop: return 4;  // ERROR
    case EventKind::Lost:
    case EventKind::InvalidMessage:
    case EventKind::InvalidMove:
    case EventKind::NoSolution: return 3;  // WARNING
    default: return 2;                     // INFO
  }
}

}  // namespace

struct JournalWriter::Impl {
  std::unique_ptr<mcap::McapWriter> out;
  Scenario sc;
  int k = 1;
  std::uint16_t run_ch = 0, ticks_ch = 0, round_ch = 0, end_ch = 0, scene_ch = 0, log_ch = 0;
  // The tick batch being gathered for the next flush.
  Tick batch_from = 1, last_tick = 0;
  std::string moves;   // "[tick,robot,row,col]" entries, comma-separated
  std::string events;  // trace event objects, comma-separated
  std::string given;   // "[tick,robot,mission]" live tasks, comma-separated
  bool batch_open = false;
  // The scene: robots that moved in the current time unit, and the links last written.
  Tick frame = 0;                       // the time unit of the ticks gathered in `moved`
  std::map<std::size_t, Cell> moved;    // roster position -> cell at the latest tick
  std::vector<std::pair<std::size_t, std::size_t>> links;
  bool links_changed = false;
  std::vector<Cell> cells;              // every robot's cell, for the links' end points

  void write_json(std::uint16_t ch, Tick t, const Json& j) {
    const std::uint64_t ns = tick_ns(t, k);
    out->write(ch, ns, ns, j.dump(-1, ' ', false, Json::error_handler_t::replace));
  }

  void robot_entity(std::string& out_text, std::size_t i, Tick t) {
    const RobotSpec& r = sc.robots[i];
    append_robot_entity(out_text, r.name, r.kind == RobotKind::Heavy, cells[i], tick_ns(t, k));
  }

  /// The scene of time unit `frame` (written at its last tick): the robots that moved in it,
  /// and the links when they changed.
  void close_frame() {
    if (moved.empty() && !links_changed) return;
    const Tick t = std::min<Tick>((frame + 1) * k - 1, last_tick);
    std::string text = "{\"deletions\":[],\"entities\":[";
    bool first = true;
    for (const auto& [i, c] : moved) {
      if (!first) text += ',';
      first = false;
      robot_entity(text, i, t);
    }
    if (links_changed) {
      Json e = entity(tick_ns(t, k), "links");
      Json points = Json::array();
      for (const auto& [a, b] : links) {
        points.push_back(vec3(cell_x(cells[a]), cell_y(cells[a]), 0.5));
        points.push_back(vec3(cell_x(cells[b]), cell_y(cells[b]), 0.5));
      }
      e["lines"].push_back(Json{{"type", 2}, {"pose", pose(0, 0, 0)}, {"thickness", 0.08}, {"scale_invariant", false},
                                {"points", std::move(points)}, {"color", color(0.3, 0.9, 0.3, 0.9)},
                                {"colors", Json::array()}, {"indices", Json::array()}});
      if (!first) text += ',';
      text += e.dump(-1, ' ', false, Json::error_handler_t::replace);
    }
    text += "]}";
    const std::uint64_t ns = tick_ns(t, k);
    out->write(scene_ch, ns, ns, text);
    moved.clear();
    links_changed = false;
  }

  void close_batch() {
    if (!batch_open) return;
    std::string text = "{\"from\":";
    journal_detail::append_int(text, batch_from);
    text += ",\"to\":";
    journal_detail::append_int(text, last_tick);
    text += ",\"moves\":[";
    text += moves;
    text += "],\"events\":[";
    text += events;
    text += ']';
    if (!given.empty()) {
      text += ",\"given\":[";
      text += given;
      text += ']';
    }
    text += '}';
    const std::uint64_t ns = tick_ns(last_tick, k);
    out->write(ticks_ch, ns, ns, text);
    moves.clear();
    events.clear();
    given.clear();
    batch_open = false;
    batch_from = last_tick + 1;
  }

  /// The map (obstacles), the regions' names and every mission term's cells, at time 0.
  void write_map() {
    Json update{{"deletions", Json::array()}, {"entities", Json::array()}};
    Json map = entity(0, "map");
    for (int r = 0; r < sc.grid.rows(); ++r)
      for (int c = 0; c < sc.grid.cols(); ++c)
        if (!sc.grid.is_free(Cell{r, c})) map["cubes"].push_back(cube(Cell{r, c}, 0.25, 0.5, color(0.35, 0.35, 0.38, 1)));
    for (const Region& g : sc.regions) {
      const double x0 = g.col_lo, x1 = g.col_hi + 1.0, y0 = -static_cast<double>(g.row_lo), y1 = -(g.row_hi + 1.0);
      Json pts = Json::array({vec3(x0, y0, 0.01), vec3(x1, y0, 0.01), vec3(x1, y1, 0.01), vec3(x0, y1, 0.01)});
      map["lines"].push_back(Json{{"type", 1}, {"pose", pose(0, 0, 0)}, {"thickness", 0.05}, {"scale_invariant", false},
                                  {"points", std::move(pts)}, {"color", color(0.8, 0.8, 0.8, 0.6)},
                                  {"colors", Json::array()}, {"indices", Json::array()}});
      Json label = text(Cell{g.row_lo, g.col_lo}, 0.1, g.name);
      map["texts"].push_back(std::move(label));
    }
    update["entities"].push_back(std::move(map));
    Json terms = entity(0, "terms");
    for (const RobotSpec& r : sc.robots) {
      if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
      auto m = analyze_mission(sc, r.name, r.mission);
      if (!m) continue;  // the caller checked the missions; nothing to draw otherwise
      std::set<Cell> seen;
      for (const MissionTerm& t : m->terms)
        for (const MissionAtom& a : t.atoms)
          if (seen.insert(a.cell).second) {
            terms["cubes"].push_back(cube(a.cell, 0.02, 0.04, color(0.95, 0.8, 0.2, 0.6), 0.9));
            terms["texts"].push_back(text(a.cell, 0.3, r.name + " task"));
          }
    }
    update["entities"].push_back(std::move(terms));
    std::string text = update.dump(-1, ' ', false, Json::error_handler_t::replace);
    text.pop_back();  // "]}": the robots join the entities
    text.pop_back();
    for (std::size_t i = 0; i < sc.robots.size(); ++i) {
      text += ',';
      robot_entity(text, i, 0);
    }
    text += "]}";
    out->write(scene_ch, 0, 0, text);
  }
};

JournalWriter::JournalWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
JournalWriter::~JournalWriter() = default;

Result<std::unique_ptr<JournalWriter>, Diagnostic> JournalWriter::create(const std::string& path, const Scenario& scenario,
                                                                        const JournalHeader& header) {
  auto file = mcap::McapWriter::create(path, "", "mitl-coord");
  if (!file) return Result<std::unique_ptr<JournalWriter>, Diagnostic>::failure(file.error());
  auto impl = std::make_unique<Impl>();
  impl->out = std::move(file.value());
  impl->sc = scenario;
  impl->k = std::max(1, scenario.ticks_per_unit);
  for (const RobotSpec& r : scenario.robots) impl->cells.push_back(r.start);
  mcap::McapWriter& w = *impl->out;
  using namespace journal_detail;
  impl->run_ch = w.add_channel("/mitl/run", "json", w.add_schema("mitl.JournalRun", "jsonschema", kRunSchema));
  impl->ticks_ch = w.add_channel("/mitl/ticks", "json", w.add_schema("mitl.TickBatch", "jsonschema", kTicksSchema));
  impl->round_ch = w.add_channel("/mitl/round", "json", w.add_schema("mitl.Round", "jsonschema", kRoundSchema));
  impl->end_ch = w.add_channel("/mitl/end", "json", w.add_schema("mitl.RunEnd", "jsonschema", kEndSchema));
  impl->scene_ch = w.add_channel("/scene", "json", w.add_schema("foxglove.SceneUpdate", "jsonschema", kSceneSchema));
  impl->log_ch = w.add_channel("/log", "json", w.add_schema("foxglove.Log", "jsonschema", kLogSchema));

  Json roster = Json::array();
  for (const RobotSpec& r : scenario.robots) roster.push_back(r.name);
  Json run = Json::parse(header.run_json, nullptr, false);
  if (run.is_discarded() || !run.is_object()) run = Json::object();
  Json head{{"format", kJournalFormat},
                        {"writer", header.writer},
                        {"scenario_file", header.scenario_file},
                        {"scenario_yaml", header.scenario_yaml},
                        {"exchange", std::string(to_string(header.exchange))},
                        {"agile_strategy", std::string(to_string(header.agile_strategy))},
                        {"faults", Json{{"loss", header.loss}, {"seed", header.seed}, {"delay", header.delay}}},
                        {"lookahead", header.lookahead},
                        {"ticks_per_unit", scenario.ticks_per_unit},
                        {"end_tick", header.end_tick},
                        {"lockstep_from", header.lockstep_from},
                        {"never_joined", header.never_joined},
                        {"roster", std::move(roster)},
                        {"run", std::move(run)}};
  if (header.tasks) {
    Json tasks = Json::array();
    for (const TaskSpec& t : *header.tasks) tasks.push_back(Json{{"at", t.at}, {"robot", t.robot}, {"mission", t.mission}});
    head["tasks"] = std::move(tasks);
  }
  impl->write_json(impl->run_ch, 0, head);
  impl->write_map();
  std::unique_ptr<JournalWriter> out(new JournalWriter(std::move(impl)));
  if (!out->flush()) {
    Diagnostic d;
    d.file = path;
    d.message = "cannot write the journal";
    return Result<std::unique_ptr<JournalWriter>, Diagnostic>::failure(d);
  }
  return out;
}

void JournalWriter::tick(const JournalTick& t) {
  Impl& s = *impl_;
  if (t.tick != s.last_tick + 1)
    throw InvalidArgument("JournalWriter::tick: tick " + std::to_string(t.tick) + " after " + std::to_string(s.last_tick));
  const Tick frame = t.tick / s.k;
  if (frame != s.frame) {
    s.close_frame();
    s.frame = frame;
  }
  s.last_tick = t.tick;
  s.batch_open = true;
  for (const auto& [i, c] : t.moves) {
    if (i >= s.cells.size()) throw InvalidArgument("JournalWriter::tick: roster position out of range");
    if (!s.moves.empty()) s.moves += ',';
    s.moves += '[';
    journal_detail::append_int(s.moves, t.tick);
    s.moves += ',';
    journal_detail::append_int(s.moves, static_cast<std::int64_t>(i));
    s.moves += ',';
    journal_detail::append_int(s.moves, c.row);
    s.moves += ',';
    journal_detail::append_int(s.moves, c.col);
    s.moves += ']';
    s.cells[i] = c;
    s.moved[i] = c;
  }
  if (t.links != nullptr && *t.links != s.links) {
    s.links = *t.links;
    s.links_changed = true;
  }
  for (const GivenTask& g : t.given) {
    if (g.robot >= s.cells.size()) throw InvalidArgument("JournalWriter::tick: roster position out of range");
    if (!s.given.empty()) s.given += ',';
    s.given += '[';
    journal_detail::append_int(s.given, g.at);
    s.given += ',';
    journal_detail::append_int(s.given, static_cast<std::int64_t>(g.robot));
    s.given += ',';
    journal_detail::append_json_string(s.given, g.mission);
    s.given += ']';
  }
  for (const TraceEvent& e : t.events) {
    if (!s.events.empty()) s.events += ',';
    s.events += trace_detail::event_to_json(e).dump(-1, ' ', false, Json::error_handler_t::replace);
    const std::uint64_t ns = tick_ns(e.tick, s.k);
    std::string log = "{\"timestamp\":";
    append_time(log, ns);
    log += ",\"level\":";
    journal_detail::append_int(log, log_level(e.type));
    log += ",\"message\":";
    journal_detail::append_json_string(log, describe(e));
    log += ",\"name\":";
    journal_detail::append_json_string(log, e.robot.empty() ? e.from : e.robot);
    log += ",\"file\":\"\",\"line\":0}";
    s.out->write(s.log_ch, ns, ns, log);
  }
}

void JournalWriter::round(Tick tick, const std::map<std::string, Observation>& observations,
                          const std::map<std::string, Decision>& decisions) {
  using journal_detail::append_json_string;
  std::string text = "{\"tick\":";
  journal_detail::append_int(text, tick);
  text += ",\"observations\":{";
  bool first = true;
  for (const auto& [r, o] : observations) {
    if (!first) text += ',';
    first = false;
    append_json_string(text, r);
    text += ':';
    journal_detail::append_observation_json(text, o);
  }
  text += "},\"decisions\":{";
  first = true;
  for (const auto& [r, d] : decisions) {
    if (!first) text += ',';
    first = false;
    append_json_string(text, r);
    text += ':';
    journal_detail::append_decision_json(text, d);
  }
  text += "}}";
  const std::uint64_t ns = tick_ns(tick, impl_->k);
  impl_->out->write(impl_->round_ch, ns, ns, text);
}

bool JournalWriter::pending() const { return impl_->batch_open || impl_->out->pending(); }

bool JournalWriter::flush(bool sync) {
  // The batch goes out whole with its chunk: a reader sees every tick up to `to` or none.
  impl_->close_batch();
  return impl_->out->flush(sync);
}

bool JournalWriter::finish(const Recording& recording, const RunInfo& run, bool sync) {
  Impl& s = *impl_;
  s.close_frame();
  s.close_batch();
  Json r = Json::parse(run.json, nullptr, false);
  if (r.is_discarded() || !r.is_object()) r = Json{{"raw", run.json}};
  Tick ticks = s.last_tick + 1;
  if (!recording.paths.empty()) ticks = recording.paths.begin()->second.ticks();
  s.write_json(s.end_ch, s.last_tick, Json{{"ticks", ticks}, {"verdict", trace_detail::verdict_json(recording.verdict)}, {"run", std::move(r)}});
  return s.out->close(sync);
}

const std::string& JournalWriter::path() const { return impl_->out->path(); }
std::uint64_t JournalWriter::size() const { return impl_->out->size(); }

}  // namespace mitl
