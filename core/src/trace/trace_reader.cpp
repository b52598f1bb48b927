// read_trace(): the mitl-trace/1 reader (docs/trace.md). The header, the robots with their
// paths, the verdict and "run" are read here; the events in trace_event_reader.cpp.
#include "mitl/trace/trace_reader.hpp"

#include <limits>
#include <utility>

#include "trace_parse.hpp"

namespace mitl {
namespace trace_detail {
namespace {

/// A trace nests six levels deep (top, events, event, outcomes, outcome, value); "run" is free
/// metadata but has no business being deeper than this. Rejecting deeper texts up front keeps
/// everything after the parse (dump() of "run" included) clear of deep recursion.
constexpr int kMaxDepth = 64;

/// The deepest nesting of arrays and objects in `text`, brackets inside strings not counted.
/// Stops counting past kMaxDepth + 1.
int nesting(std::string_view text) {
  int depth = 0, deepest = 0;
  bool in_string = false, escaped = false;
  for (char ch : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (ch == '\\') escaped = true;
      else if (ch == '"') in_string = false;
    } else if (ch == '"') {
      in_string = true;
    } else if (ch == '[' || ch == '{') {
      deepest = std::max(deepest, ++depth);
      if (deepest > kMaxDepth) return deepest;
    } else if (ch == ']' || ch == '}') {
      --depth;
    }
  }
  return deepest;
}

const std::vector<std::string> kTopLevel = {"format",  "scenario", "ticks_per_unit", "map",
                                            "regions", "cells",    "sensing",        "exchange", "agile_strategy", "truncated",
                                            "robots",  "events",   "verdict",        "run",      "horizon",        "tasks"};

class Reader {
 public:
  explicit Reader(ParsedTrace& out) : out_(out), f_(out.diagnostics) {}

  void run(std::string_view text) {
    if (nesting(text) > kMaxDepth) {
      f_.problem("", "nested deeper than " + std::to_string(kMaxDepth) + " levels, which no trace is");
      return;
    }
    Json j;
    try {
      j = Json::parse(text.begin(), text.end());
    } catch (const Json::exception& e) {
      f_.problem("", std::string("not valid JSON: ") + e.what());
      return;
    }
    if (!j.is_object()) {
      f_.problem("", "the trace is not a JSON object but " + describe(j));
      return;
    }
    out_.json_ok = true;
    f_.unknown_keys(j, "", kTopLevel, "the trace");
    header(j);
    robots(Fields::member(j, "robots"));
    if (const Json* events = f_.array(Fields::member(j, "events"), "events")) read_events(*events, f_, out_);
    truncated_ = out_.file.recording.truncated;
    verdict(Fields::member(j, "verdict"));
    if (const Json* h = Fields::member(j, "horizon")) {
      if (auto v = f_.integer(h, "horizon", 1, std::numeric_limits<std::int64_t>::max())) sc().horizon = *v;
    }
    if (const Json* ts = Fields::member(j, "tasks")) tasks(*ts);
    if (const Json* run = f_.object(Fields::member(j, "run"), "run")) out_.file.run.json = run->dump();
  }

 private:
  Scenario& sc() { return out_.file.scenario; }

  /// "tasks": each entry's at, robot and mission become the scenario's tasks; the entry is kept
  /// for check_trace() to compare with what the events say.
  void tasks(const Json& v) {
    const Json* list = f_.array(&v, "tasks");
    if (!list) return;
    bool all = true;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string key = index("tasks", i);
      const Json* e = f_.object(&(*list)[i], key);
      if (!e) {
        all = false;
        continue;
      }
      f_.unknown_keys(*e, key, {"at", "robot", "mission", "taken_at", "accepted", "requests", "holds"}, "a task");
      const auto at = f_.integer(Fields::member(*e, "at"), key + ".at", 0, std::numeric_limits<std::int64_t>::max());
      const auto robot = f_.string(Fields::member(*e, "robot"), key + ".robot");
      const auto mission = f_.string(Fields::member(*e, "mission"), key + ".mission");
      if (!at || !robot || !mission) {
        all = false;
        continue;
      }
      TaskSpec t;
      t.at = *at;
      t.robot = *robot;
      t.mission = *mission;
      t.index = sc().tasks.size();
      sc().tasks.push_back(std::move(t));
      out_.tasks.push_back(*e);
    }
    out_.tasks_ok = all;
  }

  void header(const Json& j) {
    const Json* fmt = Fields::member(j, "format");
    if (!fmt) {
      f_.problem("format", "missing, expected \"mitl-trace/1\"");
    } else if (!fmt->is_string()) {
      f_.problem("format", "expected the string \"mitl-trace/1\", not " + describe(*fmt));
    } else if (fmt->get<std::string>() != "mitl-trace/1") {
      f_.problem("format", "'" + fmt->get<std::string>() + "' is not \"mitl-trace/1\"");
    }
    if (auto name = f_.string(Fields::member(j, "scenario"), "scenario")) sc().name = *name;
    const auto k = f_.integer(Fields::member(j, "ticks_per_unit"), "ticks_per_unit", 1, std::numeric_limits<int>::max());
    if (k) {
      sc().ticks_per_unit = static_cast<int>(*k);
      sc().ticks_per_unit_given = true;
    }
    map(Fields::member(j, "map"));
    const bool regions_ok = regions(Fields::member(j, "regions"));
    const bool cells_ok = cells(Fields::member(j, "cells"));
    model_ok_ = k && out_.grid_ok && regions_ok && cells_ok;
    if (const Json* sensing = f_.object(Fields::member(j, "sensing"), "sensing")) {
      f_.unknown_keys(*sensing, "sensing", {"metric"}, "sensing");
      const auto metric = f_.string(Fields::member(*sensing, "metric"), "sensing.metric");
      if (metric == "euclidean" || metric == "chebyshev") {
        sc().metric = *metric == "euclidean" ? SensingMetric::Euclidean : SensingMetric::Chebyshev;
        out_.metric_ok = true;
      } else if (metric) {
        f_.problem("sensing.metric", "'" + *metric + "' is not \"euclidean\" or \"chebyshev\"");
      }
    }
    const auto exchange = f_.string(Fields::member(j, "exchange"), "exchange");
    if (const auto mode = exchange ? exchange_mode_from(*exchange) : std::nullopt) {
      sc().exchange = *mode;
    } else if (exchange) {
      f_.problem("exchange", "'" + *exchange + "' is not \"paper\", \"eager\" or \"direct\"");
    }
    if (const Json* tr = Fields::member(j, "truncated")) {
      if (auto b = f_.boolean(tr, "truncated")) out_.file.recording.truncated = *b;
    }
    if (const Json* st = Fields::member(j, "agile_strategy")) {
      const auto text = f_.string(st, "agile_strategy");
      if (const auto strategy = text ? agile_strategy_from(*text) : std::nullopt) {
        sc().agile_strategy = *strategy;
      } else if (text) {
        f_.problem("agile_strategy", "'" + *text + "' is not \"partition\" or \"staggered\"");
      }
    }
  }

  void map(const Json* v) {
    const Json* rows = f_.array(v, "map");
    if (!rows) return;
    if (rows->empty()) {
      f_.problem("map", "expected at least one row");
      return;
    }
    std::string ascii;
    for (std::size_t i = 0; i < rows->size(); ++i) {
      auto line = f_.string(&(*rows)[i], index("map", i));
      if (!line) return;
      ascii += *line + "\n";
    }
    auto g = Grid::from_ascii(ascii);
    if (!g) {
      f_.problem("map", g.error().message);
      return;
    }
    sc().grid = g.value();
    out_.grid_ok = true;
  }

  /// [lo, hi] with 0 <= lo <= hi < limit (the grid's rows or columns, when it read).
  std::optional<std::pair<int, int>> range(const Json* v, const std::string& key, int limit) {
    if (v && (!v->is_array() || v->size() != 2)) {
      f_.problem(key, "expected [lo, hi], not " + describe(*v));
      return std::nullopt;
    }
    if (!v) {
      f_.problem(key, "missing");
      return std::nullopt;
    }
    const auto lo = f_.integer(&(*v)[0], index(key, 0), 0, kMaxCoord);
    const auto hi = f_.integer(&(*v)[1], index(key, 1), 0, kMaxCoord);
    if (!lo || !hi) return std::nullopt;
    if (*lo > *hi || (out_.grid_ok && *hi >= limit)) {
      f_.problem(key, "[" + std::to_string(*lo) + ", " + std::to_string(*hi) + "] is not a range inside 0.." +
                          std::to_string(limit - 1) + " (the map's extent)");
      return std::nullopt;
    }
    return std::pair{static_cast<int>(*lo), static_cast<int>(*hi)};
  }

  bool regions(const Json* v) {
    const Json* regions = f_.object(v, "regions");
    if (!regions) return false;
    bool ok = true;
    for (const auto& item : regions->items()) {
      const std::string key = "regions." + item.key();
      if (!f_.object(&item.value(), key)) {
        ok = false;
        continue;
      }
      f_.unknown_keys(item.value(), key, {"rows", "cols"}, "a region");
      const auto rows = range(Fields::member(item.value(), "rows"), key + ".rows", sc().grid.rows());
      const auto cols = range(Fields::member(item.value(), "cols"), key + ".cols", sc().grid.cols());
      if (!rows || !cols) {
        ok = false;
        continue;
      }
      sc().regions.push_back(Region{item.key(), rows->first, rows->second, cols->first, cols->second});
    }
    return ok;
  }

  bool cells(const Json* v) {
    const Json* cells = f_.object(v, "cells");
    if (!cells) return false;
    bool ok = true;
    for (const auto& item : cells->items()) {
      auto c = f_.cell(&item.value(), "cells." + item.key());
      if (c) sc().cells[item.key()] = *c;
      ok = ok && c;
    }
    return ok;
  }

  void robots(const Json* v) {
    const Json* robots = f_.object(v, "robots");
    if (robots && robots->empty()) f_.problem("robots", "no robots");
    if (!robots || robots->empty()) {
      out_.model_ok = false;
      return;
    }
    bool all = true;
    std::string first;  // the robot whose path length the others must have
    for (const auto& item : robots->items()) {
      RobotSpec spec;
      spec.name = item.key();
      TimedPath path;
      const bool ok = robot(item.value(), spec, path);
      if (ok) {
        if (first.empty()) {
          first = spec.name;
        } else if (const TimedPath& want = out_.file.recording.paths.at(first); path.size() != want.size()) {
          f_.problem("robots." + spec.name + ".path", "covers " + std::to_string(path.size()) + " ticks, robots." + first +
                                                          ".path " + std::to_string(want.size()) +
                                                          " (every path covers the whole run)");
        }
      }
      all = all && ok;
      out_.robot_ok.push_back(ok);
      out_.file.recording.paths[spec.name] = std::move(path);
      sc().robots.push_back(std::move(spec));
    }
    out_.model_ok = model_ok_ && all;
  }

  /// One robot's fields for its kind (docs/trace.md, "Robots"); false when any did not read.
  bool robot(const Json& v, RobotSpec& r, TimedPath& path) {
    const std::string key = "robots." + r.name;
    if (!f_.object(&v, key)) return false;
    const std::size_t before = f_.count();
    const auto kind = f_.string(Fields::member(v, "kind"), key + ".kind");
    const bool heavy = kind == "heavy", agile = kind == "agile";
    if (kind && !heavy && !agile) f_.problem(key + ".kind", "'" + *kind + "' is not \"heavy\" or \"agile\"");
    r.kind = agile ? RobotKind::Agile : RobotKind::Heavy;
    if (heavy)
      f_.unknown_keys(v, key, {"kind", "sensing_radius", "step_ticks", "start", "region", "mission", "path"},
                      "a heavy robot");
    if (agile)
      f_.unknown_keys(v, key, {"kind", "sensing_radius", "step_ticks", "start", "hatch", "flies", "regions", "path"},
                      "an agile robot");
    if (auto radius = f_.non_negative(Fields::member(v, "sensing_radius"), key + ".sensing_radius"))
      r.sensing_radius = *radius;
    if (auto step = f_.integer(Fields::member(v, "step_ticks"), key + ".step_ticks", 1, std::numeric_limits<int>::max()))
      r.step_ticks = static_cast<int>(*step);
    if (auto start = f_.cell(Fields::member(v, "start"), key + ".start")) r.start = *start;
    if (heavy) {
      if (auto region = f_.string(Fields::member(v, "region"), key + ".region")) r.region = *region;
      if (auto mission = f_.string(Fields::member(v, "mission"), key + ".mission")) r.mission = *mission;
    } else if (agile) {
      if (auto hatch = f_.integer(Fields::member(v, "hatch"), key + ".hatch", 0, std::numeric_limits<int>::max()))
        r.hatch = static_cast<int>(*hatch);
      if (auto flies = f_.boolean(Fields::member(v, "flies"), key + ".flies")) r.flies = *flies;
      if (const Json* regs = Fields::member(v, "regions")) {
        if (const Json* list = f_.array(regs, key + ".regions")) {
          for (std::size_t i = 0; i < list->size(); ++i)
            if (auto name = f_.string(&(*list)[i], key + ".regions[" + std::to_string(i) + "]")) r.regions.push_back(*name);
        }
      }
    }
    auto p = read_path(Fields::member(v, "path"), key + ".path");
    if (p) path = std::move(*p);
    return f_.count() == before && p;
  }

  /// Either form of docs/trace.md: the dense [[row, col], ...] (one entry per tick) or the
  /// compact {"ticks": N, "changes": [[tick, row, col], ...]}.
  std::optional<TimedPath> read_path(const Json* v, const std::string& key) {
    if (v && v->is_array()) return dense_path(*v, key);
    const Json* obj = f_.object(v, key);
    if (!obj) return std::nullopt;
    f_.unknown_keys(*obj, key, {"ticks", "changes"}, "a path");
    const auto ticks = f_.integer(Fields::member(*obj, "ticks"), key + ".ticks", 1, kMaxTraceTicks);
    const std::string ckey = key + ".changes";
    const Json* changes = f_.array(Fields::member(*obj, "changes"), ckey);
    if (!ticks || !changes) return std::nullopt;
    if (changes->empty()) {
      f_.problem(ckey, "expected at least the change at tick 0");
      return std::nullopt;
    }
    TimedPath path;
    for (std::size_t i = 0; i < changes->size(); ++i) {
      const Json& ch = (*changes)[i];
      const std::string at = index(ckey, i);
      if (!ch.is_array() || ch.size() != 3) {
        f_.problem(at, "expected [tick, row, col], not " + describe(ch) + (ch.is_array() ? " of " + std::to_string(ch.size()) : ""));
        return std::nullopt;
      }
      const auto t = f_.integer(&ch[0], index(at, 0), 0, *ticks - 1);
      const auto r = f_.integer(&ch[1], index(at, 1), -kMaxCoord, kMaxCoord);
      const auto c = f_.integer(&ch[2], index(at, 2), -kMaxCoord, kMaxCoord);
      if (!t || !r || !c) return std::nullopt;
      if (i == 0 && *t != 0) {
        f_.problem(at, "the first change is at tick " + std::to_string(*t) + ", not at tick 0");
        return std::nullopt;
      }
      if (i > 0 && *t < path.ticks()) {
        f_.problem(at, "tick " + std::to_string(*t) + " is not after the tick of the change before it (" +
                           std::to_string(path.ticks() - 1) + ")");
        return std::nullopt;
      }
      // A change to the cell already held adds nothing; append() keeps the path canonical.
      path.append(*t, Cell{static_cast<int>(*r), static_cast<int>(*c)});
    }
    path.extend(*ticks);
    return path;
  }

  std::optional<TimedPath> dense_path(const Json& v, const std::string& key) {
    if (v.empty()) {
      f_.problem(key, "expected at least one cell (tick 0)");
      return std::nullopt;
    }
    if (static_cast<Tick>(v.size()) > kMaxTraceTicks) {
      f_.problem(key, "has " + std::to_string(v.size()) + " ticks, more than the " + std::to_string(kMaxTraceTicks) +
                          " a trace may have");
      return std::nullopt;
    }
    TimedPath path;
    for (std::size_t k = 0; k < v.size(); ++k) {
      auto c = f_.cell(&v[k], index(key, k));
      if (!c) return std::nullopt;  // one problem per path: the rest is usually as damaged
      path.push_back(*c);
    }
    return path;
  }

  void verdict(const Json* v) {
    const Json* verdict = f_.object(v, "verdict");
    if (!verdict) return;
    out_.verdict_ok = true;
    for (const auto& item : verdict->items()) {
      const std::string key = "verdict." + item.key();
      const std::size_t before = f_.count();
      RobotVerdict rv;
      if (f_.object(&item.value(), key)) {
        f_.unknown_keys(item.value(), key, {"satisfied", "terms"}, "a verdict");
        const Json* rsat = Fields::member(item.value(), "satisfied");
        if (rsat != nullptr && rsat->is_null() && truncated_) rv.undecided = true;
        else if (auto sat = f_.boolean(rsat, key + ".satisfied")) rv.satisfied = *sat;
        if (const Json* terms = f_.array(Fields::member(item.value(), "terms"), key + ".terms")) {
          for (std::size_t i = 0; i < terms->size(); ++i) {
            const std::string tkey = index(key + ".terms", i);
            const Json& t = (*terms)[i];
            if (!f_.object(&t, tkey)) continue;
            f_.unknown_keys(t, tkey, {"term", "satisfied"}, "a term verdict");
            TermVerdict tv;
            if (auto text = f_.string(Fields::member(t, "term"), tkey + ".term")) tv.term = *text;
            // null: undecided, which only a truncated trace may say (docs/trace.md).
            const Json* tsat = Fields::member(t, "satisfied");
            if (tsat != nullptr && tsat->is_null() && truncated_) tv.undecided = true;
            else if (auto sat = f_.boolean(tsat, tkey + ".satisfied")) tv.satisfied = *sat;
            rv.terms.push_back(std::move(tv));
          }
        }
      }
      if (f_.count() != before) out_.verdict_unreadable.insert(item.key());
      out_.file.recording.verdict[item.key()] = std::move(rv);
    }
  }

  ParsedTrace& out_;
  Fields f_;
  bool model_ok_ = false;  ///< the header's share of ParsedTrace::model_ok
  bool truncated_ = false;  ///< "truncated": true was read (undecided verdicts allowed)
};

}  // namespace

ParsedTrace parse_trace(std::string_view text) {
  ParsedTrace out;
  Reader(out).run(text);
  return out;
}

}  // namespace trace_detail

Result<TraceFile, TraceReadError> read_trace(std::string_view json_text) {
  trace_detail::ParsedTrace parsed = trace_detail::parse_trace(json_text);
  if (!parsed.diagnostics.empty()) return Result<TraceFile, TraceReadError>::failure({std::move(parsed.diagnostics)});
  return std::move(parsed.file);
}

}  // namespace mitl
