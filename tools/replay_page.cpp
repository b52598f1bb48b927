// The data and the page of `mitl replay` (replay_page.hpp). The page's sources live in
// tools/replay/ and reach this file through the header CMake generates from them
// (tools/replay/embed_assets.cmake), so they stay ordinary HTML, CSS and JS files.
#include "replay_page.hpp"

#include "mitl/trace/task_outcomes.hpp"

#include <algorithm>
#include <array>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>
#include <vector>

#include "mitl/formula/formula_parser.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/formula/term_timeline.hpp"
#include "mitl/world/link_index.hpp"
#include "replay_assets.hpp"
#include "svg_writer.hpp"

namespace mitl::cli {
namespace {

using Json = nlohmann::ordered_json;

Diagnostic problem(std::string key, std::string message) {
  Diagnostic d;
  d.key = std::move(key);
  d.message = std::move(message);
  return d;
}

/// An analyzer's diagnostic as one about the trace: the dotted key of the part, no file or
/// position (the formula is a string of the trace, not a line of a file).
Diagnostic at_key(Diagnostic d, std::string key) {
  d.file.clear();
  d.key = std::move(key);
  d.line = d.column = 0;
  return d;
}

std::string off_map(const Grid& g, Cell c) {
  return to_string(c) + " is outside the " + std::to_string(g.rows()) + "x" + std::to_string(g.cols()) + " map";
}

/// The missions by roster position (none for an agile robot or a heavy one without), and the
/// online tasks in the trace's order.
struct Analyzed {
  std::vector<std::optional<Mission>> missions;
  std::vector<Mission> tasks;
};

/// What the reader leaves to consumers and the page relies on: every cell on the map (the link
/// index and the canvas index cells), every mission and task in the fragment (the monitor needs
/// it resolved). The first problem, or the analyzed missions and tasks.
Result<Analyzed> check(const TraceFile& t) {
  const Scenario& sc = t.scenario;
  const Grid& g = sc.grid;
  for (const auto& [name, c] : sc.cells)
    if (!g.in_bounds(c)) return Result<Analyzed>::failure(problem("cells." + name, off_map(g, c)));
  Analyzed out;
  std::vector<std::optional<Mission>>& missions = out.missions;
  for (const RobotSpec& r : sc.robots) {
    const std::string key = "robots." + r.name;
    if (!g.in_bounds(r.start)) return Result<Analyzed>::failure(problem(key + ".start", off_map(g, r.start)));
    for (const TimedPath::Change& ch : t.recording.paths.at(r.name).changes())
      if (!g.in_bounds(ch.cell))
        return Result<Analyzed>::failure(
            problem(key + ".path", "at tick " + std::to_string(ch.tick) + ": " + off_map(g, ch.cell)));
    missions.emplace_back();
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    auto m = analyze_mission(sc, r.name, r.mission, /*from_scenario=*/false);
    if (!m) return Result<Analyzed>::failure(at_key(m.error(), key + ".mission"));
    missions.back() = std::move(m.value());
  }
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    auto m = analyze_task(sc, i);
    if (!m) return Result<Analyzed>::failure(at_key(m.error(), "tasks[" + std::to_string(i) + "].mission"));
    out.tasks.push_back(std::move(m.value()));
  }
  return out;
}

/// Every maximal stretch of ticks over which two robots are linked, as flat [a, b, first,
/// last, ...] with a < b roster positions, sorted by first tick then pair. Links change only
/// where a robot moves or is dropped, so the index is updated at those ticks alone, and only
/// the pairs of the robots that changed are compared.
std::vector<Tick> link_intervals(const Scenario& sc, const std::vector<const TimedPath*>& paths,
                                 const std::vector<Tick>& drop_tick, Tick ticks) {
  const std::size_t n = sc.robots.size();
  // tick -> (robot, its new cell, or none: it leaves the link graph)
  std::map<Tick, std::vector<std::pair<std::size_t, std::optional<Cell>>>> moments;
  for (std::size_t i = 0; i < n; ++i) {
    for (const TimedPath::Change& ch : paths[i]->changes()) moments[ch.tick].emplace_back(i, ch.cell);
    // A robot dropped at tick t still took part in the links of t (the messages of t went
    // out before the drop); from t + 1 on it has none.
    if (drop_tick[i] >= 0 && drop_tick[i] + 1 < ticks) moments[drop_tick[i] + 1].emplace_back(i, std::nullopt);
  }
  LinkIndex index(sc.grid, sc.metric, sc.robots);
  std::vector<char> gone(n, 0);
  std::map<std::pair<std::size_t, std::size_t>, Tick> open;
  std::vector<std::array<Tick, 4>> done;
  for (const auto& [t, updates] : moments) {
    // Every changed robot's partners before the change, read before the index is touched
    // (it answers only when no change is pending).
    std::vector<std::pair<std::size_t, std::vector<std::size_t>>> before;
    for (const auto& [i, cell] : updates)
      if (!gone[i]) before.emplace_back(i, index.linked(i));
    for (const auto& [i, cell] : updates) {
      if (gone[i]) continue;  // a dropped robot's path never changes again (docs/trace.md)
      if (cell) {
        index.place(i, *cell);
      } else {
        index.remove(i);
        gone[i] = 1;
      }
    }
    index.refresh();
    for (const auto& [i, was] : before) {
      const std::vector<std::size_t>& now = index.linked(i);  // both ascending
      std::vector<std::size_t> ended, started;
      std::set_difference(was.begin(), was.end(), now.begin(), now.end(), std::back_inserter(ended));
      std::set_difference(now.begin(), now.end(), was.begin(), was.end(), std::back_inserter(started));
      // A pair of two robots that both changed is seen twice; the first sighting acts.
      for (const std::size_t j : ended) {
        const auto key = std::minmax(i, j);
        if (auto it = open.find(key); it != open.end()) {
          done.push_back({static_cast<Tick>(key.first), static_cast<Tick>(key.second), it->second, t - 1});
          open.erase(it);
        }
      }
      for (const std::size_t j : started) open.emplace(std::minmax(i, j), t);
    }
  }
  for (const auto& [key, first] : open)
    done.push_back({static_cast<Tick>(key.first), static_cast<Tick>(key.second), first, ticks - 1});
  std::sort(done.begin(), done.end(), [](const auto& x, const auto& y) {
    return std::tie(x[2], x[0], x[1]) < std::tie(y[2], y[0], y[1]);
  });
  std::vector<Tick> flat;
  flat.reserve(done.size() * 4);
  for (const auto& d : done) flat.insert(flat.end(), d.begin(), d.end());
  return flat;
}

Json cell_json(Cell c) { return Json::array({c.row, c.col}); }

/// The roster position of `name`, -1 for a name the trace does not have.
int robot_index(const std::map<std::string, int>& index_of, const std::string& name) {
  const auto it = index_of.find(name);
  return it == index_of.end() ? -1 : it->second;
}

/// A term's atoms as [robot, row, col] each (robots as roster positions).
Json atoms_json(const MissionTerm& term, const std::map<std::string, int>& index_of) {
  Json atoms = Json::array();
  for (const MissionAtom& a : term.atoms) atoms.push_back({robot_index(index_of, a.robot), a.cell.row, a.cell.col});
  return atoms;
}

/// The robot a request is for: the robot of its first atom (a request is a conjunction of its
/// recipient's own terms), "" when the text does not parse.
std::string request_robot(const std::string& text) {
  const auto f = parse_formula(text);
  if (!f) return {};
  std::vector<Formula> todo{f.value()};
  while (!todo.empty()) {
    const Formula n = todo.back();
    todo.pop_back();
    if (n->op == Op::Atom) return n->robot;
    for (auto k = n->kids.rbegin(); k != n->kids.rend(); ++k) todo.push_back(*k);
  }
  return {};
}

/// One request a task produced, `text`, handed on at tick `from`. `collected` and `delivered`
/// are the ticks of the first collect and deliver events carrying it at or after `from`, as
/// the trace's "tasks" section defines them (docs/trace.md); `carriers` the agile robots that
/// had it, [tick, robot] from the collect and each relay that handed it on, up to the
/// delivery; `answer` the outcome of the recipient's first replan at or after the delivery
/// that considered it (null while it has none).
Json request_json(const std::vector<TraceEvent>& events, Tick from, const std::string& text,
                  const std::map<std::string, int>& index_of) {
  const auto carries = [&](const TraceEvent& e) {
    return std::find(e.requests.begin(), e.requests.end(), text) != e.requests.end();
  };
  const TraceEvent* collect = nullptr;
  const TraceEvent* deliver = nullptr;
  for (const TraceEvent& e : events) {
    if (e.tick < from) continue;
    if (!collect && e.type == EventKind::Collect && carries(e)) collect = &e;
    if (!deliver && e.type == EventKind::Deliver && carries(e)) deliver = &e;
  }
  Json carriers = Json::array();
  if (collect) {
    int holder = -2;
    for (const TraceEvent& e : events) {
      if (e.tick < collect->tick) continue;
      if (deliver && e.tick >= deliver->tick) break;
      if ((e.type == EventKind::Collect || e.type == EventKind::Relay) && carries(e) && robot_index(index_of, e.to) != holder) {
        holder = robot_index(index_of, e.to);
        carriers.push_back({e.tick, holder});
      }
    }
  }
  Json answer;  // null
  for (const TraceEvent& e : events) {
    if (!deliver || e.tick < deliver->tick || e.type != EventKind::Replan || e.robot != deliver->to) continue;
    const auto at = std::find(e.requests.begin(), e.requests.end(), text);
    const auto k = static_cast<std::size_t>(at - e.requests.begin());
    if (at == e.requests.end() || k >= e.outcomes.size()) continue;
    const RequestOutcome& o = e.outcomes[k];
    answer = {{"tick", e.tick}, {"accepted", o.accepted}, {"reason", o.accepted ? "" : to_string(o.reason)}, {"detail", o.detail}};
    break;
  }
  return {{"request", text},
          {"for", robot_index(index_of, request_robot(text))},
          {"collected", collect ? Json(collect->tick) : Json()},
          {"delivered", deliver ? Json(deliver->tick) : Json()},
          {"carriers", std::move(carriers)},
          {"answer", std::move(answer)}};
}

/// The online tasks in the trace's order (docs/trace.md "Tasks"): arrival, robot, formula as
/// written; its `task` event matched as the trace writer matches it (the first one of its
/// robot at or after the arrival whose first request is the formula), giving `taken_at`
/// (null: the run ended first), `accepted` and the own part's `reason` and `detail`; every
/// term with its cells and the tick the monitor decides it, the formula's verdict `holds` and
/// `decided_at` (the first violated term's decision, else the last decision); and per request
/// it produced request_json().
Json tasks_json(const TraceFile& t, const std::vector<Mission>& analyzed, const std::map<std::string, int>& index_of) {
  const Scenario& sc = t.scenario;
  const std::vector<TraceEvent>& events = t.recording.events;
  const Monitor monitor(t.recording.paths, sc.ticks_per_unit);
  const std::vector<TaskOutcome> outcomes = task_outcomes(sc, t.recording);  // the trace writer's matching
  Json out = Json::array();
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    const TaskSpec& task = sc.tasks[i];
    Json j;
    j["at"] = task.at;
    j["robot"] = robot_index(index_of, task.robot);
    j["mission"] = task.mission;
    const TraceEvent* ev = outcomes[i].event ? &events[*outcomes[i].event] : nullptr;
    const RequestOutcome* own = ev && !ev->outcomes.empty() ? &ev->outcomes.front() : nullptr;
    j["taken_at"] = ev ? Json(ev->tick) : Json();
    j["accepted"] = ev != nullptr && ev->ok;
    j["reason"] = own && !own->accepted ? to_string(own->reason) : "";
    j["detail"] = own ? own->detail : "";

    // Terms named as written (REGION.INDEX, named cells), judged resolved, as mission terms are.
    const Mission& m = analyzed[i];
    const std::vector<Formula> resolved = conjuncts(m.formula);
    const auto written = parse_formula(task.mission);
    const std::vector<Formula> texts = written ? conjuncts(written.value()) : resolved;
    Json terms = Json::array();
    Tick last = 0;
    std::optional<Tick> failed;
    for (std::size_t k = 0; k < resolved.size() && k < m.terms.size(); ++k) {
      const TermTimeline tl = term_timeline(monitor, resolved[k], sc.ticks_per_unit);
      if (tl.satisfied) last = std::max(last, tl.decided_at);
      else failed = std::min(failed.value_or(tl.decided_at), tl.decided_at);
      terms.push_back({{"term", to_string(k < texts.size() ? texts[k] : resolved[k])},
                       {"kind", m.terms[k].kind == TermKind::Eventually ? "F" : "G"},
                       {"atoms", atoms_json(m.terms[k], index_of)},
                       {"status", tl.satisfied ? "satisfied" : "violated"},
                       {"decided_at", tl.decided_at}});
    }
    j["terms"] = std::move(terms);
    j["holds"] = !failed.has_value();
    j["decided_at"] = failed.value_or(last);
    Json requests = Json::array();
    if (ev)
      for (std::size_t q = 1; q < ev->requests.size(); ++q) requests.push_back(request_json(events, ev->tick, ev->requests[q], index_of));
    j["requests"] = std::move(requests);
    out.push_back(std::move(j));
  }
  return out;
}

/// The events, one array each: [tick, type, ...] with type the EventKind's position in
/// "event_types" and robots as roster positions (-1: a name the trace does not have):
///   collect / deliver: [tick, type, from, to, seq, first, requests]
///   ack:               [tick, type, from, to, seq, first, ack_seq, accepted flags true]
///   lost / invalid_message: [tick, type, from, to, seq, reason]
///   plan / replan / no_solution: [tick, type, robot, accepted, mission, requests accepted, requests]
///   drop / invalid_move: [tick, type, robot, reason]
/// `first` is 1 for the first copy of a message (sender, seq) and 0 for a retry.
Json events_json(const TraceFile& t, const std::map<std::string, int>& index_of) {
  const auto robot = [&](const std::string& name) { return robot_index(index_of, name); };
  std::set<std::tuple<int, std::string, std::uint32_t>> seen;  // (type, sender, seq)
  Json out = Json::array();
  for (const TraceEvent& e : t.recording.events) {
    Json row = Json::array({e.tick, static_cast<int>(e.type)});
    switch (e.type) {
      case EventKind::Collect:
      case EventKind::Deliver:
      case EventKind::Relay:
      case EventKind::Ack: {
        const bool first = seen.emplace(static_cast<int>(e.type), e.from, e.seq).second;
        row.insert(row.end(), {robot(e.from), robot(e.to), e.seq, first ? 1 : 0});
        if (e.type == EventKind::Ack) {
          row.push_back(e.ack_seq);
          row.push_back(std::count(e.accepted.begin(), e.accepted.end(), true));
        } else {
          row.push_back(e.requests.size());
        }
        break;
      }
      case EventKind::Lost:
      case EventKind::InvalidMessage: row.insert(row.end(), {robot(e.from), robot(e.to), e.seq, e.reason}); break;
      case EventKind::Plan:
      case EventKind::Replan:
      case EventKind::Task:
      case EventKind::NoSolution: {
        const auto taken = std::count_if(e.outcomes.begin(), e.outcomes.end(), [](const RequestOutcome& o) { return o.accepted; });
        row.insert(row.end(), {Json(robot(e.robot)), Json(e.ok ? 1 : 0), Json(e.mission), Json(taken), Json(e.requests.size())});
        break;
      }
      case EventKind::Drop:
      case EventKind::InvalidMove: row.insert(row.end(), {Json(robot(e.robot)), Json(e.reason)}); break;
    }
    out.push_back(std::move(row));
  }
  return out;
}

/// The page's template with its placeholders, in the order they appear, filled in.
std::string fill(std::string_view tmpl, const std::vector<std::pair<std::string_view, std::string_view>>& parts) {
  std::string out;
  std::size_t at = 0;
  for (const auto& [token, value] : parts) {
    const std::size_t found = tmpl.find(token, at);
    // The template is compiled in: a missing placeholder is a bug in tools/replay/, not input.
    if (found == std::string_view::npos) throw std::logic_error("replay.html has no placeholder " + std::string(token));
    out.append(tmpl.substr(at, found - at)).append(value);
    at = found + token.size();
  }
  out.append(tmpl.substr(at));
  return out;
}

std::string html_escape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

Result<std::string> replay_data(const TraceFile& t) {
  auto checked = check(t);
  if (!checked) return Result<std::string>::failure(checked.error());
  const std::vector<std::optional<Mission>>& missions = checked.value().missions;
  const Scenario& sc = t.scenario;
  const std::size_t n = sc.robots.size();
  std::map<std::string, int> index_of;
  std::vector<const TimedPath*> paths;
  for (std::size_t i = 0; i < n; ++i) {
    index_of[sc.robots[i].name] = static_cast<int>(i);
    paths.push_back(&t.recording.paths.at(sc.robots[i].name));
  }
  const Tick ticks = paths.front()->ticks();
  std::vector<Tick> drop_tick(n, -1);
  std::vector<std::string> drop_reason(n);
  for (const TraceEvent& e : t.recording.events)
    if (e.type == EventKind::Drop)
      if (const auto it = index_of.find(e.robot); it != index_of.end() && drop_tick[static_cast<std::size_t>(it->second)] < 0) {
        drop_tick[static_cast<std::size_t>(it->second)] = e.tick;
        drop_reason[static_cast<std::size_t>(it->second)] = e.reason;
      }

  Json j;
  j["format"] = "mitl-replay/1";
  j["scenario"] = sc.name;
  j["ticks"] = ticks;
  j["ticks_per_unit"] = sc.ticks_per_unit;
  j["metric"] = sc.metric == SensingMetric::Euclidean ? "euclidean" : "chebyshev";
  j["exchange"] = std::string(to_string(sc.exchange));
  j["map"] = sc.grid.to_ascii();
  Json regions = Json::array();
  for (const Region& r : sc.regions)
    regions.push_back({{"name", r.name}, {"rows", {r.row_lo, r.row_hi}}, {"cols", {r.col_lo, r.col_hi}}});
  j["regions"] = std::move(regions);
  Json cells = Json::array();
  for (const auto& [name, c] : sc.cells) cells.push_back({{"name", name}, {"cell", cell_json(c)}});
  j["cells"] = std::move(cells);

  Json robots = Json::array();
  for (std::size_t i = 0; i < n; ++i) {
    const RobotSpec& r = sc.robots[i];
    Json o;
    o["name"] = r.name;
    o["kind"] = r.kind == RobotKind::Heavy ? "heavy" : "agile";
    o["sensing_radius"] = r.sensing_radius;
    o["step_ticks"] = r.step_ticks;
    o["colour"] = robot_colour(i, n);  // as `mitl render` draws robot i
    o["region"] = r.region;
    o["mission"] = r.mission;
    std::vector<Tick> flat;
    for (const TimedPath::Change& ch : paths[i]->changes()) flat.insert(flat.end(), {ch.tick, ch.cell.row, ch.cell.col});
    o["path"] = std::move(flat);
    o["drop"] = drop_tick[i];
    o["drop_reason"] = drop_reason[i];
    robots.push_back(std::move(o));
  }
  j["robots"] = std::move(robots);

  // The verdicts and their timing come from the monitor, judged on the original missions as
  // the trace's verdict is.
  const auto timelines = mission_timelines(sc, t.recording.paths);
  Json terms = Json::array();
  for (std::size_t i = 0; i < n; ++i) {
    if (!missions[i]) continue;
    const std::vector<TermTimeline>& tl = timelines.at(sc.robots[i].name);
    const std::vector<MissionTerm>& mt = missions[i]->terms;
    for (std::size_t k = 0; k < mt.size() && k < tl.size(); ++k) {
      terms.push_back({{"robot", i},
                       {"term", tl[k].term},
                       {"kind", mt[k].kind == TermKind::Eventually ? "F" : "G"},
                       {"window", {mt[k].lo, mt[k].interval.unbounded() ? Json() : Json(mt[k].hi)}},
                       {"atoms", atoms_json(mt[k], index_of)},
                       {"status", tl[k].satisfied ? "satisfied" : "violated"},
                       {"decided_at", tl[k].decided_at}});
    }
  }
  j["terms"] = std::move(terms);
  j["links"] = link_intervals(sc, paths, drop_tick, ticks);
  Json types = Json::array();
  for (int k = 0; k <= static_cast<int>(EventKind::Task); ++k) types.push_back(to_string(static_cast<EventKind>(k)));
  j["event_types"] = std::move(types);
  j["events"] = events_json(t, index_of);
  // Only a trace with online tasks has the key, so the data of one without is as it was.
  if (!sc.tasks.empty()) j["tasks"] = tasks_json(t, checked.value().tasks, index_of);
  Json verdict = Json::object();
  for (const auto& [robot, v] : t.recording.verdict) verdict[robot] = v.satisfied;
  j["trace_verdict"] = std::move(verdict);
  return j.dump();
}

Result<std::string> replay_page(const TraceFile& t) {
  auto data = replay_data(t);
  if (!data) return data;
  // '<' only occurs inside JSON strings, where \u003c means the same; no "</script" or "<!--"
  // can then appear in the script element.
  std::string safe;
  safe.reserve(data->size());
  for (const char c : data.value()) {
    if (c == '<') safe += "\\u003c";
    else safe += c;
  }
  const std::string title = html_escape("mitl replay: " + t.scenario.name);
  return fill(replay_assets::html(), {{"{{TITLE}}", title},
                                      {"/*{{CSS}}*/", replay_assets::css()},
                                      {"{{DATA}}", safe},
                                      {"/*{{JS}}*/", replay_assets::js()}});
}

}  // namespace mitl::cli
