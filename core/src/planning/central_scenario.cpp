#include "mitl/planning/central_scenario.hpp"

#include "mitl/formula/mission.hpp"

namespace mitl {

Result<CentralSetup> central_setup(const Scenario& sc) {
  CentralSetup out;
  std::vector<std::string> names;
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy) continue;
    out.wts.push_back(std::make_unique<Wts>(Wts::from_grid(sc.grid, r.step_ticks)));
    const Wts& w = *out.wts.back();
    out.problem.robots.push_back({r.name, &w, *w.find(r.start)});
    names.push_back(r.name);
  }
  auto index = [&](const std::string& n) {
    for (std::size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  };
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    auto m = analyze_mission(sc, r.name, r.mission, true);
    if (!m) return Result<CentralSetup>::failure(m.error());
    for (const MissionTerm& t : m->terms) {
      // An unbounded window ends at kTickInfinity: decided by `infinite`, not by the tick count
      // (formula.hpp); synthesize_central() plans such windows exactly.
      JointTerm jt{t.kind, t.lo, t.interval.unbounded() ? kTickInfinity : t.hi, {}};
      for (const MissionAtom& a : t.atoms) {
        const int i = index(a.robot);
        jt.atoms.push_back({i, *out.wts.at(static_cast<std::size_t>(i))->find(a.cell)});
      }
      out.problem.terms.push_back(std::move(jt));
    }
  }
  return out;
}

}  // namespace mitl
