#include "mitl/formula/term_timeline.hpp"

#include <algorithm>

#include "mitl/base/error.hpp"
#include "mitl/formula/formula_parser.hpp"
#include "mitl/formula/mission.hpp"

namespace mitl {

namespace {

bool has_temporal(const Formula& f) {
  if (!f) return false;
  if (f->op == Op::Eventually || f->op == Op::Always || f->op == Op::Until) return true;
  return std::any_of(f->kids.begin(), f->kids.end(), has_temporal);
}

Tick bound_ticks(const TimeValue& v, int ticks_per_unit, const Formula& term) {
  const std::optional<Tick> t = v.to_ticks(ticks_per_unit);
  if (!t)
    throw InvalidArgument("term_timeline: bound " + v.to_string() + " does not land on a tick (ticks_per_unit = " +
                          std::to_string(ticks_per_unit) + ") or overflows, in " + to_string(term));
  return *t;
}

}  // namespace

const char* to_string(TermStatus s) {
  switch (s) {
    case TermStatus::Pending: return "pending";
    case TermStatus::Satisfied: return "satisfied";
    case TermStatus::Violated: return "violated";
  }
  return "pending";
}

TermTimeline term_timeline(const Monitor& monitor, const Formula& term, int ticks_per_unit) {
  if (!term || (term->op != Op::Eventually && term->op != Op::Always) || term->kids.size() != 1 || !term->kids[0] ||
      has_temporal(term->kids[0]))
    throw InvalidArgument("term_timeline: expected F[a,b] or G[a,b] over a formula without temporal operators, got " +
                          (term ? to_string(term) : std::string("null")));
  const bool eventually = term->op == Op::Eventually;
  // The body's truth per tick, from the monitor: the decision is read off it, never recomputed.
  const std::vector<bool> body = monitor.signal(term->kids[0]);
  const Tick h = monitor.horizon();
  const Tick a = bound_ticks(term->interval.lo, ticks_per_unit, term);
  const Tick b = term->interval.unbounded() ? kTickInfinity : bound_ticks(term->interval.hi, ticks_per_unit, term);

  TermTimeline out{to_string(term), false, 0};
  if (!term->interval.unbounded() && a > b) {
    out.satisfied = !eventually;  // empty window: nothing to wait for
  } else {
    // The first tick of the window, inside the run, at which the body settles the term: it
    // holds (F is met) or it fails (G is broken).
    const Tick top = std::min(b, h);
    Tick settled = -1;
    for (Tick t = a; t <= top; ++t)
      if (body[static_cast<std::size_t>(t)] == eventually) {
        settled = t;
        break;
      }
    if (settled >= 0) {
      out.satisfied = eventually;
      out.decided_at = settled;
    } else if (b <= h) {
      out.satisfied = !eventually;  // the window closed at b without settling it
      out.decided_at = b;
    } else {
      // The window reaches past the run; the run is constant from H on, so H decides. Opening
      // after H it is judged on the last position alone; opening before H, the body never
      // settled the term on [a, H], and H is part of that.
      out.satisfied = a > h ? static_cast<bool>(body[static_cast<std::size_t>(h)]) : !eventually;
      out.decided_at = h;
    }
  }
  if (monitor.holds(term, 0) != out.satisfied)
    throw InvalidState("term_timeline: the decision on " + out.term + " disagrees with the monitor");
  return out;
}

std::map<std::string, std::vector<TermTimeline>> mission_timelines(const Scenario& scenario,
                                                                   const std::map<std::string, TimedPath>& paths) {
  for (const RobotSpec& r : scenario.robots)
    if (!paths.count(r.name)) throw InvalidArgument("mission_timelines: no path for robot " + r.name);
  const Monitor monitor(paths, scenario.ticks_per_unit);
  std::map<std::string, std::vector<TermTimeline>> out;
  for (const RobotSpec& r : scenario.robots) {
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    auto m = analyze_mission(scenario, r.name, r.mission, /*from_scenario=*/false);
    if (!m) throw InvalidArgument("mission of " + r.name + ": " + m.error().format());
    // As evaluate_missions(): judged resolved, named as written (REGION.INDEX, named cells).
    auto written = parse_formula(r.mission);
    if (!written) throw InvalidArgument("mission of " + r.name + ": " + written.error().format());
    const std::vector<Formula> texts = conjuncts(written.value());
    const std::vector<Formula> terms = conjuncts(m->formula);
    if (texts.size() != terms.size()) throw InvalidState("mission_timelines: resolving changed the terms of " + r.name);
    std::vector<TermTimeline> timelines;
    for (std::size_t i = 0; i < terms.size(); ++i) {
      TermTimeline t = term_timeline(monitor, terms[i], scenario.ticks_per_unit);
      t.term = to_string(texts[i]);
      timelines.push_back(std::move(t));
    }
    out.emplace(r.name, std::move(timelines));
  }
  return out;
}

}  // namespace mitl
