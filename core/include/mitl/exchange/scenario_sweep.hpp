#pragma once
/// \file scenario_sweep.hpp
/// What `mitl check` and the run summary report about one scenario's exchange: the sweep
/// bounds (sweep.hpp), the bounds of the agile robots as implemented (agile_plan.hpp), and
/// whether every agile robot finds the heavy robots of the regions it sweeps, by the paper's
/// Eq. 8 and by the exact evasion check.
#include <optional>
#include <string>
#include <vector>

#include "mitl/exchange/sweep.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// Whether one agile robot finds, in every region it sweeps, the worst-case heavy robot (the
/// fastest heavy step, the weakest heavy sensor). With one agile robot it sweeps every region;
/// with several, those of its share in agile_plan() (its chain and where it delivers).
struct AgileDetection {
  std::string robot;
  std::vector<int> regions;  ///< indices into Scenario::regions, ascending
  /// eq8_paper_ratio() of the widest of `regions` for this robot's r0 and h_a (1 with none;
  /// +infinity when h_a >= 2 r0).
  double eq8_required_ratio = 1;
  bool eq8_possible = true;      ///< h_a < 2 r0, or no region to sweep
  double eq8_actual_ratio = 0;   ///< the fastest heavy step / this robot's step
  bool eq8_holds = false;        ///< eq8_paper_holds() over `regions` at eq8_actual_ratio
  /// Per entry of `regions`, find_evasion() at the scenario's steps (empty when not asked for).
  std::vector<EvasionResult> at_actual;
  bool exact_holds = false;      ///< every entry of at_actual is Detected (false when not run)
};

/// Everything `mitl check` and the run summary report about the exchange of one scenario.
struct ScenarioSweep {
  SweepParams params;
  int agile_step = 1;
  /// The fastest heavy robot's step, min over heavy robots of effective_step_ticks() (the one
  /// that can escape a sweep); ticks_per_unit without heavy robots.
  int heavy_step = 1;
  /// The smallest heavy sensing radius (the weakest heavy sensor; 0 without heavy robots): the
  /// exact check assumes this worst-case heavy robot in every region.
  double heavy_radius = 0;
  SweepBounds bounds;  ///< sweep_bounds() with heavy_step
  /// Per region, exact_min_ratio() for the worst-case heavy robot (empty when not asked for).
  std::vector<ExactRatio> exact;
  /// Per region, find_evasion() at the scenario's steps (empty when not asked for).
  std::vector<EvasionResult> at_actual;
  /// Every entry of at_actual is Detected (the first agile robot, every region).
  bool exact_holds = false;
  /// The bound the agile robots as implemented keep (exchange_bounds(), agile_plan.hpp): for
  /// one agile robot exchange_worst_case() for the regions that have a heavy robot, with
  /// AgileAgent's kMaxSweeps and kExchangeTimeout; for several, its generalisation under the
  /// scenario's strategy.
  Tick t_worst = 0;
  /// Lemma IV-5 generalised to the scenario's agile robots and strategy (ExchangeBounds::
  /// t_total); bounds.t_total for one agile robot.
  Tick t_total = 0;
  /// Continual exchange (a scenario with a horizon, docs/design.md "Online tasks"): a request
  /// a task produces at tick t is delivered by t + latency_bound when every agile robot
  /// finds the heavy robots it sweeps (the speed condition) and t + t_worst is before the
  /// horizon: a round pair (collect, deliver) lasts at most t_worst from anywhere, the one
  /// under way at t may have passed the robot already, and the next one collects and delivers
  /// it; so 2 t_worst. nullopt without a horizon, or with a partition meeting (its relays
  /// happen once: no continual exchange).
  std::optional<Tick> latency_bound;
  /// Number of agile robots; params, agile_step, bounds, exact and at_actual are the first one's.
  int agile_count = 1;
  /// Eq. 8 and the exact check for every agile robot, in scenario order (the first one's
  /// entry repeats bounds and at_actual over its regions).
  std::vector<AgileDetection> detection;
  /// Every entry of detection meets Eq. 8.
  bool eq8_all_hold = false;
  /// Every entry of detection has detection proven (false when the exact checks were not run).
  bool exact_all_hold = false;
};

/// ScenarioSweep for a loaded scenario; std::nullopt without an agile robot. `exact` runs the
/// exact checks too (up to twice kEvasionBudget work units per region, and one find_evasion()
/// per region for each further agile robot whose sweep differs from those already checked).
std::optional<ScenarioSweep> scenario_sweep(const Scenario& scenario, bool exact = true);

}  // namespace mitl
