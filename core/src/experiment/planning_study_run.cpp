// `mode: planning` (planning_study.hpp): the decentralized planning of one instance, timed, and
// the Monitor checks of its plans. Apart from planning_study.cpp because formula.hpp and
// experiment_stats.hpp both define mitl::Interval.
#include <algorithm>
#include <chrono>
#include <optional>

#include "mitl/base/error.hpp"
#include "mitl/exchange/decompose.hpp"
#include "mitl/experiment/planning_study.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/planning/replan.hpp"

namespace mitl {

// ---- one run -------------------------------------------------------------------------------

std::vector<RobotPlanning> plan_decentralized(const Scenario& sc, bool warm_up, int repeats) {
  if (repeats < 1) throw InvalidArgument("plan_decentralized: repeats must be at least 1");
  std::vector<std::pair<const RobotSpec*, Mission>> missions;
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    auto m = analyze_mission(sc, r.name, r.mission, true);
    if (!m) throw InvalidArgument("plan_decentralized: " + m.error().format());
    missions.emplace_back(&r, std::move(m).value());
  }
  if (warm_up)
    for (const auto& [r, m] : missions) (void)decompose(sc, m, ScanMethod::Binary);
  std::vector<RobotPlanning> out;
  for (const auto& [rp, m] : missions) {
    const RobotSpec& r = *rp;
    RobotPlanning p;
    p.robot = r.name;
    // `repeats` timed calls; the figures of the one with the median time.
    std::vector<std::pair<double, std::vector<double>>> timings;
    std::optional<Result<Decomposition, NoSolution>> result;
    for (int k = 0; k < repeats; ++k) {
      DecomposeStats stats;
      const auto t0 = std::chrono::steady_clock::now();
      auto d = decompose(sc, m, ScanMethod::Binary, &stats);
      timings.emplace_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(),
                           std::move(stats.synthesis_s));
      if (!result) result.emplace(std::move(d));
    }
    std::sort(timings.begin(), timings.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    p.decompose_s = timings[timings.size() / 2].first;
    p.synthesis_s = std::move(timings[timings.size() / 2].second);
    const Result<Decomposition, NoSolution>& d = *result;
    if (d) {
      p.status = DecentralStatus::Solved;
      p.independent_task = to_string(independent_formula(d.value()));
      for (std::size_t k = 0; k < d->path.size(); ++k)
        if (k == 0 || d->path[k] != d->path[k - 1]) p.path.emplace_back(static_cast<Tick>(k), d->path[k]);
      // The independent validator, on the terms the plan was made for.
      p.validated = !d->path.empty() && run_satisfies(sc, r.name, d->path, d->independent);
    } else {
      p.status = d.error().out_of_budget ? DecentralStatus::OutOfBudget : DecentralStatus::NoSolution;
    }
    out.push_back(std::move(p));
  }
  return out;
}

bool joint_plan_satisfies(const Scenario& sc, const std::map<std::string, std::vector<Cell>>& paths) {
  JointRun run;
  for (const auto& [robot, cells] : paths) {
    if (cells.empty()) return false;
    run.paths[robot] = cells;
  }
  const Monitor monitor(run, sc.ticks_per_unit);
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    auto m = analyze_mission(sc, r.name, r.mission, true);
    if (!m) return false;
    for (const MissionTerm& t : m->terms)
      for (const MissionAtom& a : t.atoms)
        if (!paths.count(a.robot)) return false;
    if (!monitor.holds(m->formula)) return false;
  }
  return true;
}

}  // namespace mitl
