#pragma once
/// \file scenario_generator.hpp
/// Seeded scenarios for scale studies (issue 11): a grid of equal work regions visited in snake
/// (serpentine) order, one heavy robot per region, one agile robot, and missions in the case
/// study's style whose collaborative windows lie after the exchange bound, so that the agile
/// robot has delivered every request before it is due. `mitl generate` writes them.
///
/// The family, for N heavy robots and regions of R x C cells:
///  - Layout: the regions form a block grid of br x bc blocks, br * bc = N with br <= bc <= 2 br
///    when N has such a factor pair (4 -> 2x2, 32 -> 4x8, 128 -> 8x16), else bc = ceil(sqrt N),
///    br = ceil(N / bc) and the last regions of the snake stay without a robot. W1 is the top-left
///    block; the snake runs left to right along block row 0, right to left along row 1, and so
///    on. Robot Ri owns Wi; R0 (agile: sensing radius 2, hatch 2, flies) starts on (0,0).
///  - Obstacles: in each region round(density * R * C) blocked cells, drawn at random among
///    the cells that keep the region's free cells 4-connected; the heavy start and the "doors"
///    (the two cells facing each other across the middle of the border between two consecutive
///    regions of the snake) are never blocked, so neighbouring regions are connected too.
///  - Missions, in time units (one heavy step each; ticks_per_unit is left to Eq. 8):
///    Ri has an own G on a random cell of Wi, then an own F on another, both early (they
///    overlap the exchange), and one collaborative F with R(i+1), the next robot of the snake
///    (the last robot has none):
///      meet (default): `F[e,f] (Ri@Wi.m & R(i+1)@Wi.m)`, Wi.m the door of Wi towards W(i+1).
///        Decomposition keeps the cell in Ri's region (Ri promises G[a',f] Ri@Wi.m) and asks
///        R(i+1) to come over (F[a',f] R(i+1)@Wi.m). Every robot but the ends thus hosts one
///        meeting and visits one; hosts with an odd index meet in slot A, even ones in slot B,
///        so a robot's own meeting and its visit never overlap, and the slots are separated by
///        the longest trip between a robot's two meeting cells.
///      task: `F[e,f] R(i+1)@W(i+1).m`, a collaborative term on a random cell of the next
///        robot's own region (no promise, no trip), all in slot A.
///    Slot A starts after the exchange bound (the paper's t_total of Lemma IV-5 or the
///    implementation's worst case, sweep.hpp) in time units, and after every own term plus one
///    trip.
///
/// Several agile robots (GeneratorOptions::agiles = K > 1): R0 and A1..A(K-1), all like R0, in
/// that file order, with `agile_strategy` written. agile_plan() (exchange/agile_plan.hpp) cuts
/// the route (the single robot's visiting order from R0's start; not always the snake order)
/// of the regions with a heavy robot into K contiguous chains, the earlier robots taking the
/// longer ones; agile robot k starts on the top-left cell of the first region of chain k (R0's
/// is (0,0), as with one agile robot), a cell never blocked. The exchange bound is the
/// multi-agile one (ScenarioSweep::t_total / t_worst for the scenario's strategy). With K = 1
/// and no strategy given the file is exactly the single agile robot's.
///
/// The paper style (GeneratorStyle::Paper, `mitl generate --style paper`): random missions in
/// the style of the case study's Table I, for the timing study of the paper's Fig. 6
/// (planning_study.hpp). The same layout (block grid, snake order, R0 on (0,0)), no obstacles,
/// each heavy robot on a random cell of its region, and per robot:
///  - 1 to 3 own terms, each G or F (even odds) on a random cell of its region, one after the
///    other with room for the walk between them: a G window [lo, lo + 3..5] with lo at least
///    the walk plus one after the previous term's end, an F window starting 1..6 after it and
///    lasting at least the walk plus 4..15;
///  - with probability 3/4 one collaborative term with a random other robot Rj on a random
///    cell c of its own region: collab `G[w] Rj@c` or `F[w] Rj@c`, or meet
///    `G[w] (Ri@c & Rj@c)` or `F[w] (Ri@c & Rj@c)` (even odds), as R2, R3 and R1 of Table I.
///    The collaborative windows (G: 3..5 units, F: 4..8) follow each other in robot order, the
///    first after the exchange bound (as above) and after every own term plus one trip across
///    the whole grid, each next one a trip after the previous.
/// Every robot can thus do its own terms alone inside its region and reach every
/// collaborative cell in time: each instance is feasible for the centralized baseline and its
/// independent tasks for Alg. 1. `collab` is not used; `bound`, `metric`, `exchange` and `name`
/// are.
#include <cstdint>
#include <optional>
#include <string>

#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// The collaborative term each robot has with the next one (see the file comment).
enum class GeneratedCollab {
  Meet,  ///< `F[e,f] (Ri@Wi.m & Rj@Wi.m)`: Rj comes to Ri's region
  Task,  ///< `F[e,f] Rj@Wj.m`: Rj visits a cell of its own region
};

/// Which missions generate_scenario() makes (see the file comment).
enum class GeneratorStyle {
  Family,  ///< the scale family: own G and F terms, one collaborative F with the next robot
  Paper,   ///< random missions in the style of the case study (Fig. 6 of the paper)
};

/// Which exchange bound the collaborative windows are placed after.
enum class GeneratedBound {
  PaperTotal,  ///< SweepBounds::t_total (Lemma IV-5: one sweep per region, instant exchanges)
  WorstCase,   ///< ScenarioSweep::t_worst (the agile robot as implemented, every wait and re-sweep)
};

/// What to generate. Every field has the value the issue measured by default.
struct GeneratorOptions {
  int robots = 4;           ///< heavy robots, 1..65535
  int region_rows = 8;      ///< cells per region, 2..1024 on each axis
  int region_cols = 8;
  double obstacles = 0;     ///< fraction of each region's cells blocked, in [0, 1)
  std::uint64_t seed = 1;   ///< the whole scenario is a function of the options and this seed
  SensingMetric metric = SensingMetric::Euclidean;
  ExchangeMode exchange = ExchangeMode::Paper;
  GeneratedCollab collab = GeneratedCollab::Meet;
  GeneratedBound bound = GeneratedBound::PaperTotal;
  std::string name;         ///< the scenario's `name`; empty: "generated-<robots>-s<seed>" (paper style:
                            ///< "paper-<robots>-<rows>x<cols>-s<seed>")
  GeneratorStyle style = GeneratorStyle::Family;  ///< the paper style has no obstacles (else a failure, key "obstacles")
  /// Agile robots, 1..64 (R0, A1, A2, ...); more than `robots` is a failure (key "agile").
  int agiles = 1;
  /// Written as `agile_strategy` when set or when agiles > 1 (then nullopt means partition).
  std::optional<AgileStrategy> strategy;
  /// Online tasks (family style): arrivals of a Poisson process of this rate (tasks per time
  /// unit, 0: none, at most 100) over the missions' span, each for a random heavy robot: an own
  /// F term in its region a region's crossing after the arrival and, for every other task, a
  /// collab F term for the next robot whose window opens after the delivery-latency bound
  /// (ScenarioSweep::latency_bound). Adds `horizon:` (the last window's end) and `tasks:`. Drawn
  /// from a stream of their own: the rest of the file is the same as without them.
  double task_rate = 0;
};

/// A generated scenario: its YAML text (load_scenario() accepts it) and figures about it.
struct GeneratedScenario {
  std::string yaml;
  int grid_rows = 0;
  int grid_cols = 0;
  int regions = 0;          ///< block rows x block columns, >= robots
  int ticks_per_unit = 0;   ///< derived from Eq. 8 by the loader
  Tick exchange_bound = 0;  ///< the bound of options.bound, in ticks
  Tick end_tick = 0;        ///< default_end_tick() of the scenario (verdict.hpp)
  int tasks = 0;            ///< online tasks generated (options.task_rate)
};

/// Generates the scenario of the file comment; the same options give the same bytes. Failures
/// are values: a grid above 4096 cells on a side, or an obstacle density that some region
/// cannot reach while staying connected, or more agile robots than heavy ones (the Diagnostic's
/// key names the option: "robots", "region-size", "obstacles", "agile"). Throws InvalidArgument
/// for values outside the documented ranges (robots, region size, agiles, a density outside
/// [0, 1) or NaN).
Result<GeneratedScenario> generate_scenario(const GeneratorOptions& options);

}  // namespace mitl
