// Writing the mitl-trace/1 JSON format (docs/design.md §4). The reader is trace_reader.cpp, the
// checker trace_check.cpp.
#include "mitl/trace/trace.hpp"

#include "mitl/trace/task_outcomes.hpp"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"
#include "trace_json.hpp"

namespace mitl {

namespace {
constexpr std::pair<EventKind, const char*> kEventNames[] = {
    {EventKind::Collect, "collect"},     {EventKind::Deliver, "deliver"},
    {EventKind::Ack, "ack"},             {EventKind::Lost, "lost"},
    {EventKind::InvalidMessage, "invalid_message"},
    {EventKind::Plan, "plan"},           {EventKind::Replan, "replan"},
    {EventKind::NoSolution, "no_solution"},
    {EventKind::Drop, "drop"},           {EventKind::InvalidMove, "invalid_move"},
    {EventKind::Relay, "relay"},         {EventKind::Task, "task"},
};
}  // namespace

const char* to_string(EventKind kind) {
  for (const auto& [k, name] : kEventNames)
    if (k == kind) return name;
  return "unknown";
}

std::optional<EventKind> parse_event_kind(std::string_view name) {
  for (const auto& [k, n] : kEventNames)
    if (name == n) return k;
  return std::nullopt;
}
namespace {

using Json = nlohmann::ordered_json;

Json cell_json(Cell c) { return Json::array({c.row, c.col}); }

/// Integral radii are written as integers ("2", not "2.0") so traces read like scenarios.
Json number_json(double x) {
  if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 9.0e15) return static_cast<std::int64_t>(x);
  return x;
}

/// A replan's "outcomes": one object per reported outcome, parallel to "requests". Fields at
/// their default are left out (an accepted outcome has no "reason", an empty detail no
/// "detail"), so the common case reads {"request": "...", "accepted": true}.
Json outcomes_json(const TraceEvent& e) {
  Json out = Json::array();
  for (std::size_t i = 0; i < e.outcomes.size(); ++i) {
    const RequestOutcome& o = e.outcomes[i];
    Json j;
    // An agent that reported more outcomes than requests wrote an inconsistent report; the
    // extra ones are kept without a request text and check_trace() reports the count.
    if (i < e.requests.size()) j["request"] = e.requests[i];
    j["accepted"] = o.accepted;
    if (o.reason != RejectReason::None || !o.accepted) j["reason"] = to_string(o.reason);
    if (!o.detail.empty()) j["detail"] = o.detail;
    out.push_back(std::move(j));
  }
  return out;
}

/// The compact path form {"ticks": N, "changes": [[tick, row, col], ...]}: one entry per change
/// of cell, so the trace grows with what the robots do, not with robots x ticks.
Json path_json(const TimedPath& p) {
  Json changes = Json::array();
  for (const TimedPath::Change& ch : p.changes()) changes.push_back(Json::array({ch.tick, ch.cell.row, ch.cell.col}));
  Json j;
  j["ticks"] = p.ticks();
  j["changes"] = std::move(changes);
  return j;
}

Json event_json(const TraceEvent& e) {
  Json j;
  j["tick"] = e.tick;
  j["type"] = to_string(e.type);
  const EventKind t = e.type;
  if (t == EventKind::Collect || t == EventKind::Deliver || t == EventKind::Relay) {
    j["from"] = e.from;
    j["to"] = e.to;
    j["seq"] = e.seq;
    j["requests"] = e.requests;
  } else if (t == EventKind::Ack) {
    j["from"] = e.from;
    j["to"] = e.to;
    j["seq"] = e.seq;
    j["ack_seq"] = e.ack_seq;
    j["accepted"] = e.accepted;
  } else if (t == EventKind::Lost || t == EventKind::InvalidMessage) {
    j["from"] = e.from;
    j["to"] = e.to;
    j["seq"] = e.seq;
    j["reason"] = e.reason;
  } else if (t == EventKind::Plan || t == EventKind::Replan || t == EventKind::NoSolution || t == EventKind::Task) {
    j["robot"] = e.robot;
    j["accepted"] = e.ok;
    j["mission"] = e.mission;
    j["requests"] = e.requests;
    if (t == EventKind::Replan || t == EventKind::Task) j["outcomes"] = outcomes_json(e);
  } else if (t == EventKind::Drop || t == EventKind::InvalidMove) {
    j["robot"] = e.robot;
    j["reason"] = e.reason;
  }
  return j;
}

Json robot_json(const Scenario& sc, const RobotSpec& r, const Recording& rec) {
  Json j;
  const bool heavy = r.kind == RobotKind::Heavy;
  j["kind"] = heavy ? "heavy" : "agile";
  j["sensing_radius"] = number_json(r.sensing_radius);
  j["step_ticks"] = effective_step_ticks(sc, r);
  j["start"] = cell_json(r.start);
  if (heavy) {
    j["region"] = r.region;
  } else {
    j["hatch"] = r.hatch;
    j["flies"] = r.flies;
    if (!r.regions.empty()) j["regions"] = r.regions;
  }
  if (heavy) j["mission"] = r.mission;
  const auto it = rec.paths.find(r.name);
  j["path"] = path_json(it != rec.paths.end() ? it->second : TimedPath{});
  return j;
}

Json run_json(const RunInfo& run) {
  Json j = Json::parse(run.json, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded() || !j.is_object()) {
    Json raw;
    raw["raw"] = run.json;
    return raw;
  }
  return j;
}

/// Pretty printer with a 2-space indent that keeps arrays of numbers and booleans on one line:
/// a path then reads one change per line ("[12, 3, 4]") instead of five lines per change.
void pretty(const Json& j, int indent, std::string& out) {
  const auto scalar = [](const Json& v) { return v.is_number() || v.is_boolean() || v.is_null(); };
  const auto atom = [](const Json& v) { return v.dump(-1, ' ', false, Json::error_handler_t::replace); };
  const std::string pad(static_cast<std::size_t>(indent + 2), ' ');
  const std::string close(static_cast<std::size_t>(indent), ' ');
  if (j.is_object()) {
    if (j.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (const auto& [key, value] : j.items()) {
      if (!first) out += ",\n";
      first = false;
      out += pad + atom(Json(key)) + ": ";
      pretty(value, indent + 2, out);
    }
    out += "\n" + close + "}";
  } else if (j.is_array()) {
    if (j.empty()) {
      out += "[]";
    } else if (std::all_of(j.begin(), j.end(), scalar)) {
      out += "[";
      for (std::size_t i = 0; i < j.size(); ++i) out += (i ? ", " : "") + atom(j[i]);
      out += "]";
    } else {
      out += "[\n";
      for (std::size_t i = 0; i < j.size(); ++i) {
        out += (i ? ",\n" : "") + pad;
        pretty(j[i], indent + 2, out);
      }
      out += "\n" + close + "]";
    }
  } else {
    out += atom(j);
  }
}

}  // namespace

namespace trace_detail {

Json event_to_json(const TraceEvent& e) { return event_json(e); }

Json verdict_json(const std::map<std::string, RobotVerdict>& verdict) {
  // An undecided verdict (a truncated trace) is written as null.
  const auto word = [](bool satisfied, bool undecided) { return undecided ? Json(nullptr) : Json(satisfied); };
  Json out = Json::object();
  for (const auto& [name, v] : verdict) {
    Json terms = Json::array();
    for (const TermVerdict& t : v.terms) terms.push_back(Json{{"term", t.term}, {"satisfied", word(t.satisfied, t.undecided)}});
    out[name] = Json{{"satisfied", word(v.satisfied, v.undecided)}, {"terms", std::move(terms)}};
  }
  return out;
}

}  // namespace trace_detail

namespace trace_detail {

/// The scenario's online tasks with what became of them (docs/trace.md "Tasks"): per task its
/// arrival, its own part's outcome and, per request it produced, the ticks it was collected and
/// delivered (the first collect / deliver event carrying it at or after the task; null when
/// none); `holds`: the task's formula on the recorded run, by the Monitor.
Json tasks_json(const Scenario& sc, const Recording& rec) {
  Json out = Json::array();
  const std::vector<TaskOutcome> outcomes = task_outcomes(sc, rec);
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    const TaskSpec& t = sc.tasks[i];
    const TaskOutcome& o = outcomes[i];
    auto tick = [](const std::optional<Tick>& x) { return x ? Json(*x) : Json(nullptr); };
    Json j;
    j["at"] = t.at;
    j["robot"] = t.robot;
    j["mission"] = t.mission;
    j["taken_at"] = tick(o.taken_at);
    j["accepted"] = o.accepted;
    Json requests = Json::array();
    for (const TaskRequestOutcome& q : o.requests)
      requests.push_back(Json{{"request", q.request}, {"collected", tick(q.collected)}, {"delivered", tick(q.delivered)}});
    j["requests"] = std::move(requests);
    if (o.holds) j["holds"] = *o.holds;
    out.push_back(std::move(j));
  }
  return out;
}

}  // namespace trace_detail

std::vector<TaskOutcome> task_outcomes(const Scenario& sc, const Recording& rec) {
  std::vector<TaskOutcome> out;
  std::vector<bool> used(rec.events.size(), false);  // task events already matched
  std::optional<Monitor> monitor;
  if (!rec.paths.empty() && !rec.truncated) monitor.emplace(rec.paths, sc.ticks_per_unit);
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    const TaskSpec& t = sc.tasks[i];
    TaskOutcome o;
    const TraceEvent* ev = nullptr;
    for (std::size_t k = 0; k < rec.events.size() && !ev; ++k) {
      const TraceEvent& e = rec.events[k];
      if (!used[k] && e.type == EventKind::Task && e.robot == t.robot && e.tick >= t.at && !e.requests.empty() &&
          e.requests[0] == t.mission) {
        used[k] = true;
        ev = &e;
        o.event = k;
      }
    }
    if (ev) {
      o.taken_at = ev->tick;
      o.accepted = ev->ok;
      for (std::size_t q = 1; q < ev->requests.size(); ++q) {
        auto first = [&](EventKind kind) -> std::optional<Tick> {
          for (const TraceEvent& e : rec.events)
            if (e.type == kind && e.tick >= ev->tick &&
                std::find(e.requests.begin(), e.requests.end(), ev->requests[q]) != e.requests.end())
              return e.tick;
          return std::nullopt;
        };
        o.requests.push_back({ev->requests[q], first(EventKind::Collect), first(EventKind::Deliver)});
      }
    }
    if (monitor) {
      const auto m = analyze_task(sc, i);
      if (m) o.holds = monitor->holds(m->formula, 0);
    }
    out.push_back(std::move(o));
  }
  return out;
}

std::string write_trace(const Scenario& sc, const Recording& rec, const RunInfo& run) {
  Json j;
  j["format"] = "mitl-trace/1";
  j["scenario"] = sc.name;
  j["ticks_per_unit"] = sc.ticks_per_unit;
  j["map"] = sc.grid.to_ascii();
  Json regions = Json::object();
  for (const Region& r : sc.regions) {
    Json g;
    g["rows"] = Json::array({r.row_lo, r.row_hi});
    g["cols"] = Json::array({r.col_lo, r.col_hi});
    regions[r.name] = std::move(g);
  }
  j["regions"] = std::move(regions);
  Json cells = Json::object();
  for (const auto& [name, c] : sc.cells) cells[name] = cell_json(c);
  j["cells"] = std::move(cells);
  j["sensing"] = Json{{"metric", sc.metric == SensingMetric::Euclidean ? "euclidean" : "chebyshev"}};
  j["exchange"] = std::string(to_string(sc.exchange));
  if (sc.agiles().size() > 1 || sc.agile_strategy != AgileStrategy::Partition)
    j["agile_strategy"] = std::string(to_string(sc.agile_strategy));
  if (rec.truncated) j["truncated"] = true;
  Json robots = Json::object();
  for (const RobotSpec& r : sc.robots) robots[r.name] = robot_json(sc, r, rec);
  j["robots"] = std::move(robots);
  Json events = Json::array();
  for (const TraceEvent& e : rec.events) events.push_back(event_json(e));
  j["events"] = std::move(events);
  j["verdict"] = trace_detail::verdict_json(rec.verdict);
  if (sc.horizon) j["horizon"] = *sc.horizon;
  if (!sc.tasks.empty()) j["tasks"] = trace_detail::tasks_json(sc, rec);
  j["run"] = run_json(run);
  // Invalid UTF-8 (e.g. a reason string off the wire) is replaced, which keeps the writer total.
  std::string out;
  pretty(j, 0, out);
  return out + "\n";
}

}  // namespace mitl
