#include "mitl/exchange/scenario_sweep.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <tuple>

#include "mitl/exchange/agile_plan.hpp"

namespace mitl {

std::optional<ScenarioSweep> scenario_sweep(const Scenario& sc, bool exact) {
  const RobotSpec* agile = sc.agile();
  if (agile == nullptr) return std::nullopt;
  ScenarioSweep out;
  out.params = SweepParams{agile->sensing_radius, agile->hatch, agile->flies, sc.metric};
  out.agile_step = effective_step_ticks(sc, *agile);
  // The fastest heavy robot is the one that can slip through a sweep; the weakest heavy sensor
  // links the least. Together they are the worst-case heavy robot for every region.
  int fastest = 0;
  double weakest = std::numeric_limits<double>::infinity();
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy) continue;
    const int step = effective_step_ticks(sc, r);
    fastest = fastest == 0 ? step : std::min(fastest, step);
    weakest = std::min(weakest, r.sensing_radius);
  }
  out.heavy_step = fastest > 0 ? fastest : std::max(1, sc.ticks_per_unit);
  out.heavy_radius = std::isinf(weakest) ? 0 : weakest;
  out.bounds = sweep_bounds(sc.grid, sc.regions, out.params, out.agile_step, out.heavy_step, agile->start);
  const AgilePlan plan = agile_plan(sc);
  const ExchangeBounds eb = exchange_bounds(sc, plan, out.heavy_step);
  out.t_worst = eb.t_worst;
  out.t_total = eb.t_total;
  if (sc.horizon && !plan.meets()) out.latency_bound = 2 * eb.t_worst;
  const std::vector<const RobotSpec*> agiles = sc.agiles();
  out.agile_count = static_cast<int>(agiles.size());

  RobotSpec worst;
  worst.name = "heavy";
  worst.kind = RobotKind::Heavy;
  worst.sensing_radius = out.heavy_radius;
  if (exact) {
    out.exact_holds = true;
    for (const Region& reg : sc.regions) {
      out.exact.push_back(exact_min_ratio(sc.grid, reg, out.params, worst, agile->start));
      out.at_actual.push_back(
          find_evasion(sc.grid, reg, out.params, worst, out.agile_step, out.heavy_step, agile->start));
      out.exact_holds = out.exact_holds && out.at_actual.back().verdict == Evasion::Detected;
    }
  }

  // Agile robots alike (the generator's, and most hand-written fleets) sweep alike: one
  // find_evasion() per region and kind of sweep. The start only matters on the ground, where
  // it decides which lane cells are reachable.
  using SweepKey = std::tuple<int, double, int, bool, int, int, int>;
  std::map<SweepKey, EvasionResult> checked;
  out.eq8_all_hold = true;
  out.exact_all_hold = exact;
  for (std::size_t k = 0; k < agiles.size(); ++k) {
    const RobotSpec& a = *agiles[k];
    const SweepParams p{a.sensing_radius, a.hatch, a.flies, sc.metric};
    const int step = effective_step_ticks(sc, a);
    AgileDetection d;
    d.robot = a.name;
    d.regions = plan.swept(k, sc.regions.size());
    std::vector<Region> regions;
    for (int i : d.regions) {
      regions.push_back(sc.regions[static_cast<std::size_t>(i)]);
      d.eq8_required_ratio =
          std::max(d.eq8_required_ratio, eq8_paper_ratio(regions.back(), a.sensing_radius, a.hatch));
    }
    d.eq8_possible = eq8_paper_min_ratio(regions, a.sensing_radius, a.hatch).has_value();  // 1 with no region
    d.eq8_actual_ratio = static_cast<double>(out.heavy_step) / step;
    d.eq8_holds = eq8_paper_holds(regions, a.sensing_radius, a.hatch, d.eq8_actual_ratio);
    out.eq8_all_hold = out.eq8_all_hold && d.eq8_holds;
    if (exact) {
      d.exact_holds = true;
      for (int i : d.regions) {
        const SweepKey key{i, a.sensing_radius, a.hatch, a.flies, step, a.flies ? 0 : a.start.row,
                           a.flies ? 0 : a.start.col};
        auto it = checked.find(key);
        if (it == checked.end()) {
          const EvasionResult r = k == 0 ? out.at_actual[static_cast<std::size_t>(i)]
                                         : find_evasion(sc.grid, sc.regions[static_cast<std::size_t>(i)], p, worst,
                                                        step, out.heavy_step, a.start);
          it = checked.emplace(key, r).first;
        }
        d.at_actual.push_back(it->second);
        d.exact_holds = d.exact_holds && it->second.verdict == Evasion::Detected;
      }
      out.exact_all_hold = out.exact_all_hold && d.exact_holds;
    }
    out.detection.push_back(std::move(d));
  }
  return out;
}

}  // namespace mitl
