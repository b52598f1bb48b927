#pragma once
/// \file scenario.hpp
/// The scenario model (docs/design.md §4) and its YAML loader.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/model/grid.hpp"
#include "mitl/model/region.hpp"
#include "mitl/base/result.hpp"

namespace mitl {

enum class RobotKind { Heavy, Agile };
enum class SensingMetric { Euclidean, Chebyshev };
/// How agile robots exchange requests (docs/design.md §2, §3a). Paper: two full rounds, the
/// second delivering; Eager: round one also delivers what is already carried; Direct: round two
/// visits only the regions it carries requests for, earliest deadline first.
enum class ExchangeMode { Paper, Eager, Direct };
/// How several agile robots share the work regions (docs/design.md §3a); with one agile robot
/// both are the single robot's procedure. Partition: the route is cut into one contiguous chain
/// per agile robot; each collects and delivers in its chain, and the robots hand each other the
/// requests for the other chains at a rendezvous. Staggered: the same chains for collecting,
/// then each robot follows the whole route on, delivering what it carries wherever it is due.
enum class AgileStrategy { Partition, Staggered };

/// "paper", "eager", "direct" (the scenario key `exchange`).
std::string_view to_string(ExchangeMode mode);
/// The mode named `text` (as to_string writes it); nullopt for anything else.
std::optional<ExchangeMode> exchange_mode_from(std::string_view text);
/// "partition", "staggered" (the scenario key `agile_strategy`).
std::string_view to_string(AgileStrategy strategy);
/// The strategy named `text`; nullopt for anything else.
std::optional<AgileStrategy> agile_strategy_from(std::string_view text);

/// Where a value came from in the scenario file (for diagnostics raised after loading).
struct SourceLocation {
  int line = 0;    ///< 1-based, 0 unknown
  int column = 0;  ///< 1-based, 0 unknown
};

/// One robot of the roster.
struct RobotSpec {
  std::string name;           ///< e.g. "R1"
  RobotKind kind = RobotKind::Heavy;
  Cell start;
  double sensing_radius = 1;  ///< in cells, >= 0
  int step_ticks = 0;         ///< ticks per move; heavy default ticks_per_unit, agile default 1
  std::string region;         ///< heavy: its work region; agile: empty
  int hatch = 0;              ///< agile: hatch distance h_a (>= 1)
  bool flies = true;          ///< agile: may fly over obstacles
  std::string mission;        ///< heavy: mission formula text (may be empty: no mission)
  /// agile: the regions it collects from (its chain), in the order given; empty: assigned by
  /// the strategy (agile_plan.hpp).
  std::vector<std::string> regions;
  SourceLocation mission_location;  ///< where the mission string starts in the file
};

/// A task that arrives during the run (docs/scenario.md, "Online tasks"): at tick `at` heavy
/// robot `robot` is given the conjunct `mission`, as if by an operator standing by it. The
/// formula is kept as text, like a mission, and checked by analyze_task() (mission.hpp).
struct TaskSpec {
  Tick at = 0;                      ///< the arrival, in ticks (on the tick grid)
  std::string at_text;              ///< the arrival as written, in time units
  std::string robot;                ///< a heavy robot
  std::string mission;              ///< formula text in the language of docs/formula.md
  SourceLocation mission_location;  ///< where the formula string starts in the file
  std::size_t index = 0;            ///< its place in the file's `tasks:` list (tasks[index])
};

/// A loaded, validated scenario. Robots are kept in file order.
struct Scenario {
  std::string name;
  std::string file;            ///< path it was loaded from (for diagnostics), may be empty
  int ticks_per_unit = 1;
  bool ticks_per_unit_given = false;  ///< false: derived (Eq. 8) or default 1
  Grid grid{1, 1, {false}};
  std::vector<Region> regions;  ///< file order
  std::map<std::string, Cell> cells;  ///< named cells
  SensingMetric metric = SensingMetric::Euclidean;
  ExchangeMode exchange = ExchangeMode::Paper;
  AgileStrategy agile_strategy = AgileStrategy::Partition;
  std::vector<RobotSpec> robots;
  /// Online tasks in arrival order (stable: file order among equal arrivals).
  std::vector<TaskSpec> tasks;
  /// The run lasts at least until this tick (key `horizon`, time units; required with tasks):
  /// with it the agile robots keep exchanging until then. nullopt: no horizon given.
  std::optional<Tick> horizon;
  std::string horizon_text;  ///< `horizon` as written, in time units

  [[nodiscard]] const RobotSpec* robot(std::string_view name) const;
  [[nodiscard]] const Region* region(std::string_view name) const;
  /// The first agile robot in file order, if any.
  [[nodiscard]] const RobotSpec* agile() const;
  /// Every agile robot, in file order.
  [[nodiscard]] std::vector<const RobotSpec*> agiles() const;
};

/// Loads and validates a scenario from YAML text. `file` names the input in diagnostics.
/// Checks: known keys only, map well-formed, regions inside the grid and partitioning the free
/// cells... (see docs/scenario.md). Missions are kept as text; they are parsed and checked by
/// check_missions() (mission.hpp) because that needs the formula layer.
Result<Scenario> load_scenario(std::string_view yaml_text, std::string_view file = "");
/// Reads the file and calls load_scenario(); a missing/unreadable file is a Diagnostic.
Result<Scenario> load_scenario_file(const std::string& path);

/// `scenario` with its online tasks replaced by `tasks` (kept in arrival order, stably; each
/// `index` set to its place in `tasks`): the run `mitl sim --tasks-from` makes of a trace's
/// tasks (scenario's and live ones), and what a journal that recorded them reads back. The
/// error names `tasks[i]` and says what is wrong: an unknown or agile robot, an empty formula,
/// an arrival after the horizon, tasks without a horizon. Formulas are analyzed separately
/// (first_invalid_formula(), mission.hpp).
Result<Scenario, std::string> with_tasks(Scenario scenario, std::vector<TaskSpec> tasks);

/// A task given during the run (live, World::give_task): when, to whom, what.
struct GivenTask {
  Tick at = 0;
  std::size_t robot = 0;  ///< roster position
  std::string mission;
};

/// Inserts a task given during the run (live) into `tasks` (arrival order) after every task
/// arriving at or before it, and returns its place: where the world keeps it, the agent takes
/// it up, and a journal reader puts it back, so that all three agree.
std::size_t insert_task(std::vector<TaskSpec>& tasks, TaskSpec task);

/// A tick as time units for messages: "13.64" for tick 150 at 11 ticks per unit (at most
/// four decimals, trailing zeros dropped).
std::string ticks_as_time(Tick tick, int ticks_per_unit);

/// Eq. (8) of the paper (Lemma IV-4) as published: the agile robot's step t0 and a heavy robot's
/// step t_i must satisfy t0 <= (2 r0 - h_a) t_i / (2 N_x + h_a), i.e.
///     heavy_step / agile_step >= (2 N_x + h_a) / (2 r0 - h_a),
/// with r0 the agile sensing radius, h_a the hatch and N_x the region's extent along the sweep
/// lanes. Our lanes run along rows over the whole width (sweep.hpp), so N_x = region.width() in
/// columns: between two passes over one column on consecutive lanes R0 covers at most 2 N_x + h_a
/// cells, and in that time a heavy robot must not cross the 2 r0 - h_a wide overlap of the two
/// sensing bands. Returns that ratio for `region` (11 for 10x10, r0 = 2, h_a = 2; 15 for width 7,
/// r0 = 1, h_a = 1), or +infinity when h_a >= 2 r0: the bands do not overlap and no speed
/// suffices. Throws InvalidArgument when hatch < 1, r0 is negative or not finite, or the region
/// is empty.
double eq8_paper_ratio(const Region& region, double sensing_radius, int hatch);

/// The smallest integer heavy/agile step ratio meeting eq8_paper_ratio() in every region (the
/// widest region decides), 1 with no regions; std::nullopt when h_a >= 2 r0 and there is a
/// region. A ratio within a relative 1e-9 of an integer counts as that integer, so a radius
/// written as a rounded decimal gets the ratio it stands for. Throws as eq8_paper_ratio(), and
/// InvalidArgument when the ratio does not fit a long long (only for radii a scenario cannot hold).
std::optional<long long> eq8_paper_min_ratio(const std::vector<Region>& regions, double sensing_radius, int hatch);

/// Whether a heavy/agile step ratio `ratio` meets eq8_paper_ratio() in every region (with the
/// slack of eq8_paper_min_ratio()); false whenever h_a >= 2 r0 and there is a region. Throws as
/// eq8_paper_ratio().
bool eq8_paper_holds(const std::vector<Region>& regions, double sensing_radius, int hatch, double ratio);

/// Ticks per move of robot r: r.step_ticks, or when it is 0 (a hand-built scenario) the
/// default of docs/design.md §2 (heavy: ticks_per_unit, agile: 1).
int effective_step_ticks(const Scenario& scenario, const RobotSpec& r);

}  // namespace mitl
