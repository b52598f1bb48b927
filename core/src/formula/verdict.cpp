#include "mitl/formula/verdict.hpp"

#include <algorithm>

#include "mitl/base/error.hpp"
#include "mitl/formula/formula_parser.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"

namespace mitl {

Tick default_end_tick(const Scenario& scenario) {
  Tick last = 0;
  int step = 0;
  for (const RobotSpec& r : scenario.robots) {
    if (r.kind != RobotKind::Heavy) continue;
    step = std::max(step, effective_step_ticks(scenario, r));
    if (r.mission.empty()) continue;
    auto m = analyze_mission(scenario, r.name, r.mission);
    if (!m) throw InvalidArgument("mission of " + r.name + ": " + m.error().format());
    // An unbounded window has no end to wait for: once it has opened, the monitor judges the
    // rest on the last position, which persists (docs/design.md §2).
    for (const MissionTerm& t : m->terms) last = std::max(last, t.interval.unbounded() ? t.lo : t.hi);
  }
  // Online tasks: their windows as the missions' (a task that arrives after its window is
  // refused, but the run still reaches its arrival), and the horizon.
  for (std::size_t i = 0; i < scenario.tasks.size(); ++i) {
    auto m = analyze_task(scenario, i);
    if (!m) throw InvalidArgument("task " + std::to_string(scenario.tasks[i].index) + ": " + m.error().format());
    last = std::max(last, scenario.tasks[i].at);
    for (const MissionTerm& t : m->terms) last = std::max(last, t.interval.unbounded() ? t.lo : t.hi);
  }
  if (scenario.horizon) last = std::max(last, *scenario.horizon);
  return last + step;
}

namespace {

/// Both evaluations; `so_far` judges as evaluate_missions_so_far() does.
std::map<std::string, RobotVerdict> evaluate(const Scenario& scenario, const std::map<std::string, TimedPath>& paths,
                                             bool so_far) {
  std::map<std::string, RobotVerdict> out;
  for (const RobotSpec& r : scenario.robots)
    if (!paths.count(r.name)) throw InvalidArgument("evaluate_missions: no path for robot " + r.name);
  const Monitor monitor(paths, scenario.ticks_per_unit);
  for (const RobotSpec& r : scenario.robots) {
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    auto m = analyze_mission(scenario, r.name, r.mission);
    if (!m) throw InvalidArgument("mission of " + r.name + ": " + m.error().format());
    // The analysed formula has its cells resolved; the texts come from the formula as written
    // so that REGION.INDEX and named cells read as in the scenario.
    auto written = parse_formula(r.mission);
    if (!written) throw InvalidArgument("mission of " + r.name + ": " + written.error().format());
    const std::vector<Formula> texts = conjuncts(written.value());
    const std::vector<Formula> terms = conjuncts(m->formula);
    if (texts.size() != terms.size()) throw InvalidState("evaluate_missions: resolving changed the terms of " + r.name);
    if (terms.size() != m->terms.size()) throw InvalidState("evaluate_missions: the terms of " + r.name + " do not classify one by one");
    RobotVerdict v;
    v.satisfied = true;
    bool violated = false;
    const Tick h = monitor.horizon();
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const bool ok = monitor.holds(terms[i], 0);
      TermVerdict tv{to_string(texts[i]), ok, false};
      if (so_far) {
        // Decided iff no continuation after H can change it (verdict.hpp): the window is
        // empty or over by H, or it opened by H and was met (F) or failed (G) inside [a, H]
        // (with a <= H the Monitor's tail value s[H] is itself a tick of [a, H]).
        const MissionTerm& t = m->terms[i];
        const bool bounded = !t.interval.unbounded();
        const bool over = bounded && (t.hi < t.lo || t.hi <= h);
        const bool settled = t.lo <= h && (t.kind == TermKind::Eventually ? ok : !ok);
        tv.undecided = !over && !settled;
        if (tv.undecided) tv.satisfied = false;
      }
      violated = violated || (!tv.undecided && !tv.satisfied);
      v.satisfied = v.satisfied && tv.satisfied;
      v.undecided = v.undecided || tv.undecided;
      v.terms.push_back(std::move(tv));
    }
    if (violated) v.undecided = false;
    out.emplace(r.name, std::move(v));
  }
  return out;
}

}  // namespace

std::map<std::string, RobotVerdict> evaluate_missions(const Scenario& scenario,
                                                      const std::map<std::string, TimedPath>& paths) {
  return evaluate(scenario, paths, false);
}

std::map<std::string, RobotVerdict> evaluate_missions_so_far(const Scenario& scenario,
                                                             const std::map<std::string, TimedPath>& paths) {
  return evaluate(scenario, paths, true);
}

}  // namespace mitl
