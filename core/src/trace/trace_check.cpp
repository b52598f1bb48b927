// check_trace(): a trace checked on its own rules (docs/trace.md, docs/design.md §4), rebuilding
// the scenario from the trace alone. The structure comes from the reader (trace_reader.cpp):
// its diagnostics are the first problems, and the rules below run on what it read, part by
// part, so that a damaged trace yields every problem rather than the first. The rules of
// replans (their outcomes and acks) are in replan_checker.cpp.
#include <algorithm>
#include <cctype>
#include <string>
#include <utility>
#include <vector>

#include "mitl/formula/mission.hpp"
#include "mitl/model/link.hpp"
#include "replan_checker.hpp"
#include "trace_json.hpp"
#include "trace_parse.hpp"

namespace mitl {
namespace trace_detail {
namespace {

/// A reader diagnostic as a problem line: "key: message", and for an event whose tick and robot
/// read, "tick T: robot R: " in front, like the problems of the rules.
std::string problem_text(const Diagnostic& d, const ParsedTrace& p) {
  std::string line = d.key.empty() ? d.message : d.key + ": " + d.message;
  const std::string prefix = "events[";
  if (d.key.compare(0, prefix.size(), prefix) != 0) return line;
  std::size_t i = 0, k = prefix.size();
  for (; k < d.key.size() && std::isdigit(static_cast<unsigned char>(d.key[k])) && i < p.event_ok.size(); ++k)
    i = i * 10 + static_cast<std::size_t>(d.key[k] - '0');
  if (k == prefix.size() || i >= p.event_ok.size() || !p.event_tick_ok[i]) return line;
  const TraceEvent& e = p.file.recording.events[i];
  const std::string& who = e.robot.empty() ? e.from : e.robot;
  if (who.empty()) return line;
  return "tick " + std::to_string(e.tick) + ": robot " + who + ": " + line;
}

class Checker {
 public:
  Checker(const ParsedTrace& p, Problems& out) : p_(p), sc_(p.file.scenario), rec_(p.file.recording), out_(out) {}

  void run() {
    if (!p_.json_ok) return;
    for (std::size_t i = 0; i < sc_.robots.size(); ++i) index_[sc_.robots[i].name] = i;
    check_paths();
    ReplanChecker replans(out_);
    check_events(replans);
    replans.check_against_acks();
    check_verdict();
    check_tasks();
  }

 private:
  [[nodiscard]] bool robot_ok(std::size_t i) const { return p_.robot_ok[i]; }
  [[nodiscard]] const TimedPath& path(std::size_t i) const { return rec_.paths.at(sc_.robots[i].name); }

  /// Starts on its start, stays on the grid (off obstacles unless it flies), moves to a
  /// 4-adjacent cell at its step boundaries only. Visits the changes, not the ticks: a robot
  /// parked off the grid for a thousand ticks is one problem.
  void check_paths() {
    for (std::size_t i = 0; i < sc_.robots.size(); ++i) {
      if (!robot_ok(i)) continue;
      const RobotSpec& r = sc_.robots[i];
      const TimedPath& path = this->path(i);
      if (len_ < 0) len_ = path.ticks();
      if (path.front() != r.start)
        out_.at(0, r.name, "path starts on " + to_string(path.front()) + ", not on start " + to_string(r.start));
      if (!p_.grid_ok) continue;
      const bool grounded = r.kind == RobotKind::Heavy || !r.flies;
      const auto& changes = path.changes();
      for (std::size_t k = 0; k < changes.size(); ++k) {
        const auto [t, c] = changes[k];
        if (!sc_.grid.in_bounds(c)) {
          out_.at(t, r.name, "on " + to_string(c) + ", outside the grid");
        } else if (grounded && !sc_.grid.is_free(c)) {
          out_.at(t, r.name, "on " + to_string(c) + ", an obstacle");
        }
        if (k == 0) continue;
        const Cell from = changes[k - 1].cell;
        const std::string move = "moves " + to_string(from) + " -> " + to_string(c);
        if (manhattan(from, c) != 1) {
          out_.at(t, r.name, move + ", not to a 4-adjacent cell");
        } else if (t % r.step_ticks != 0) {
          out_.at(t, r.name, move + " off its step boundary (step_ticks " + std::to_string(r.step_ticks) + ")");
        }
      }
    }
  }

  /// The robot named `name` by an event's field `field`, reported when unknown.
  const RobotSpec* event_robot(const std::string& name, const char* field, Tick t, EventKind kind, std::size_t& i) {
    auto it = index_.find(name);
    if (it == index_.end()) {
      out_.add("tick " + std::to_string(t) + ": " + to_string(kind) + " event names unknown robot '" + name + "' (" +
               field + ")");
      return nullptr;
    }
    i = it->second;
    return &sc_.robots[i];
  }

  [[nodiscard]] bool positions_known(std::size_t i, Tick t) const {
    return robot_ok(i) && p_.grid_ok && t >= 0 && t < path(i).ticks();
  }

  void check_message(const TraceEvent& e) {
    const Tick t = e.tick;
    const std::string type = to_string(e.type);
    std::size_t fi = 0, ti = 0;
    const RobotSpec* from = event_robot(e.from, "from", t, e.type, fi);
    const RobotSpec* to = event_robot(e.to, "to", t, e.type, ti);
    if (!from || !to) return;
    if (from == to) out_.at(t, from->name, type + " event to itself");
    if (e.type == EventKind::Collect && (to->kind != RobotKind::Agile || from->kind != RobotKind::Heavy))
      out_.at(t, from->name, "collect event " + from->name + " -> " + to->name + ", which is not heavy -> agile");
    if (e.type == EventKind::Relay && (to->kind != RobotKind::Agile || from->kind != RobotKind::Agile))
      out_.at(t, from->name, "relay event " + from->name + " -> " + to->name + ", which is not agile -> agile");
    if (e.type == EventKind::Deliver && to->kind != RobotKind::Heavy)
      out_.at(t, from->name, "deliver event to " + to->name + ", which is not a heavy robot");
    for (const RobotSpec* r : {from, to}) {
      auto d = dropped_.find(r->name);
      if (d != dropped_.end() && t > d->second)
        out_.at(t, r->name, type + " event after it was dropped at tick " + std::to_string(d->second));
    }
    if (!p_.metric_ok || !positions_known(fi, t) || !positions_known(ti, t)) return;
    const Cell pf = path(fi).at(t), pt = path(ti).at(t);
    if (!linked(sc_.grid, *from, pf, *to, pt, sc_.metric))
      out_.at(t, from->name, type + " event " + from->name + " -> " + to->name + " without a link (" + to_string(pf) +
                                 " and " + to_string(pt) + ")");
  }

  void check_robot_event(const TraceEvent& e, std::size_t index, ReplanChecker& replans) {
    std::size_t i = 0;
    const RobotSpec* r = event_robot(e.robot, "robot", e.tick, e.type, i);
    if (!r) return;
    const Tick t = e.tick;
    if (e.type == EventKind::Drop) {
      if (dropped_.count(r->name)) {
        out_.at(t, r->name, "dropped twice");
        return;
      }
      dropped_[r->name] = t;
      if (!positions_known(i, t)) return;
      // The first change after the drop tick, if any, is a move after the drop.
      const auto& changes = path(i).changes();
      auto next = std::upper_bound(changes.begin(), changes.end(), t,
                                   [](Tick x, const TimedPath::Change& ch) { return x < ch.tick; });
      if (next != changes.end()) out_.at(next->tick, r->name, "moves after it was dropped at tick " + std::to_string(t));
    } else if (e.type == EventKind::InvalidMove) {
      if (positions_known(i, t + 1) && path(i).at(t + 1) != path(i).at(t))
        out_.at(t + 1, r->name, "moves although its move at tick " + std::to_string(t) + " was refused");
    } else if (e.type == EventKind::Replan && !p_.replans_without_outcomes.count(index)) {
      replans.check_outcomes(e, index);
    } else if (e.type == EventKind::Task) {
      check_task(e, index);
    }
  }

  /// A task event (AgentReport::Kind::Task): the task first, its own part's outcome deciding
  /// `accepted`, and every request it produced handed on.
  void check_task(const TraceEvent& e, std::size_t index) {
    const std::string label = "task (events[" + std::to_string(index) + "])";
    if (e.requests.empty() || e.outcomes.size() != e.requests.size()) {
      out_.at(e.tick, e.robot, label + " has " + std::to_string(e.outcomes.size()) + " outcome(s) for " +
                                   std::to_string(e.requests.size()) + " entries (the task, then what it produced)");
      return;
    }
    const RequestOutcome& own = e.outcomes[0];
    if (own.accepted != (own.reason == RejectReason::None))
      out_.at(e.tick, e.robot, label + " outcomes[0]: accepted " + (own.accepted ? "true" : "false") + " with reason '" +
                                   to_string(own.reason) + "'");
    if (e.ok != own.accepted) out_.at(e.tick, e.robot, label + " says accepted " + (e.ok ? "true" : "false") +
                                                           ", its own part's outcome the opposite");
    for (std::size_t q = 1; q < e.outcomes.size(); ++q)
      if (!e.outcomes[q].accepted)
        out_.at(e.tick, e.robot, label + " outcomes[" + std::to_string(q) + "]: a produced request is refused");
  }

  /// The "tasks" section against the events and paths it is derived from (trace_detail::
  /// tasks_json), and each task against the scenario: a heavy robot, a formula that analyzes.
  void check_tasks() {
    if (p_.tasks.empty() || !p_.model_ok) return;
    for (std::size_t i = 0; i < sc_.tasks.size(); ++i) {
      const TaskSpec& t = sc_.tasks[i];
      const RobotSpec* r = sc_.robot(t.robot);
      if (!r || r->kind != RobotKind::Heavy) {
        out_.add("tasks[" + std::to_string(i) + "]: " + t.robot + " is not a heavy robot of the trace");
        return;
      }
      if (auto m = analyze_mission(sc_, t.robot, t.mission, false); !m) {
        out_.add("tasks[" + std::to_string(i) + "]: the task does not analyze: " + m.error().message);
        return;
      }
    }
    const Json want = tasks_json(sc_, rec_);
    for (std::size_t i = 0; i < p_.tasks.size() && i < want.size(); ++i)
      for (const char* key : {"taken_at", "accepted", "requests", "holds"}) {
        const Json* got = Fields::member(p_.tasks[i], key);
        const bool has = want[i].contains(key);
        if (!has && !got) continue;
        if (!has || !got || *got != want[i][key])
          out_.add("tasks[" + std::to_string(i) + "]." + key + ": the trace says " + (got ? got->dump() : "nothing") +
                   ", its events and paths say " + (has ? want[i][key].dump() : "nothing"));
      }
  }

  void check_events(ReplanChecker& replans) {
    Tick last = 0;
    for (std::size_t i = 0; i < rec_.events.size(); ++i) {
      if (!p_.event_ok[i]) continue;  // the reader said why
      const TraceEvent& e = rec_.events[i];
      const std::string where = "events[" + std::to_string(i) + "]";
      const Tick t = e.tick;
      if (len_ >= 0 && t >= len_) out_.add(where + ": tick " + std::to_string(t) + " is outside the run");
      if (t < last) out_.add(where + ": tick " + std::to_string(t) + " comes after tick " + std::to_string(last));
      last = std::max(last, t);
      switch (e.type) {
        case EventKind::Collect:
        case EventKind::Deliver:
        case EventKind::Relay:
        case EventKind::Ack:
          check_message(e);
          replans.remember_message(e, i);
          break;
        case EventKind::Lost:
        case EventKind::InvalidMessage: {
          std::size_t unused = 0;
          (void)event_robot(e.from, "from", t, e.type, unused);
          break;
        }
        default:
          check_robot_event(e, i, replans);
      }
    }
  }

  void check_verdict() {
    if (!p_.verdict_ok) return;  // the reader said why
    if (!p_.model_ok) {
      out_.add("verdict: not re-evaluated, the trace's map, regions, cells or robots could not be read");
      return;
    }
    // Missions that do not analyze are reported and left out of the re-evaluation.
    Scenario sc = sc_;
    for (RobotSpec& r : sc.robots) {
      if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
      auto m = analyze_mission(sc_, r.name, r.mission, /*from_scenario=*/false);
      if (!m) {
        out_.add("robot " + r.name + ": mission does not analyze: " + m.error().message);
        r.mission.clear();
      }
    }
    std::map<std::string, RobotVerdict> expected;
    try {
      expected = rec_.truncated ? evaluate_missions_so_far(sc, rec_.paths) : evaluate_missions(sc, rec_.paths);
    } catch (const Error& e) {
      out_.add(std::string("verdict: cannot be re-evaluated: ") + e.what());
      return;
    }
    const auto word_of = [](bool b, bool undecided) {
      return undecided ? std::string("undecided") : b ? std::string("satisfied") : std::string("violated");
    };
    for (const auto& [name, v] : rec_.verdict)
      if (!expected.count(name)) out_.add("robot " + name + ": verdict recorded, but it has no mission");
    for (const auto& [name, want] : expected) {
      if (p_.verdict_unreadable.count(name)) continue;  // the reader said why
      auto got = rec_.verdict.find(name);
      if (got == rec_.verdict.end()) {
        out_.add("robot " + name + ": verdict missing or malformed (the monitor says " + word_of(want.satisfied, want.undecided) + ")");
        continue;
      }
      const RobotVerdict& v = got->second;
      if (v.satisfied != want.satisfied || v.undecided != want.undecided)
        out_.add("robot " + name + ": verdict says " + word_of(v.satisfied, v.undecided) + ", the monitor says " +
                 word_of(want.satisfied, want.undecided));
      if (v.terms.size() != want.terms.size()) {
        out_.add("robot " + name + ": verdict has " + std::to_string(v.terms.size()) + " terms, the mission has " +
                 std::to_string(want.terms.size()));
        continue;
      }
      for (std::size_t i = 0; i < want.terms.size(); ++i) {
        const std::string label = "robot " + name + ": term " + std::to_string(i) + " '" + want.terms[i].term + "'";
        if (v.terms[i].term != want.terms[i].term) out_.add(label + ": recorded with another text");
        if (v.terms[i].satisfied != want.terms[i].satisfied || v.terms[i].undecided != want.terms[i].undecided)
          out_.add(label + ": verdict says " + word_of(v.terms[i].satisfied, v.terms[i].undecided) + ", the monitor says " +
                   word_of(want.terms[i].satisfied, want.terms[i].undecided));
      }
    }
  }

  const ParsedTrace& p_;
  const Scenario& sc_;
  const Recording& rec_;
  Problems& out_;
  std::map<std::string, std::size_t> index_;  ///< robot name -> index in sc_.robots
  std::map<std::string, Tick> dropped_;
  Tick len_ = -1;  ///< the run's length: that of the first readable path (the reader checked the others)
};

}  // namespace
}  // namespace trace_detail

TraceProblems check_trace(const std::string& trace_json) {
  TraceProblems out;
  const trace_detail::ParsedTrace parsed = trace_detail::parse_trace(trace_json);
  trace_detail::Problems problems(out.problems);
  for (const Diagnostic& d : parsed.diagnostics) problems.add(trace_detail::problem_text(d, parsed));
  trace_detail::Checker(parsed, problems).run();
  return out;
}

}  // namespace mitl
