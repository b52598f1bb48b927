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
  return last + step;
}

std::map<std::string, RobotVerdict> evaluate_missions(const Scenario& scenario,
                                                      const std::map<std::string, TimedPath>& paths) {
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
    RobotVerdict v;
    v.satisfied = true;
    for (std::size_t i = 0; i < terms.size(); ++i) {
      const bool ok = monitor.holds(terms[i], 0);
      v.terms.push_back({to_string(texts[i]), ok});
      v.satisfied = v.satisfied && ok;
    }
    out.emplace(r.name, std::move(v));
  }
  return out;
}

}  // namespace mitl
