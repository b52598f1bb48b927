#pragma once
/// \file scenario.hpp
/// The scenario model (DESIGN.md §4) and its YAML loader.
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/cell.hpp"
#include "mitl/grid.hpp"
#include "mitl/region.hpp"
#include "mitl/result.hpp"

namespace mitl {

enum class RobotKind { Heavy, Agile };
enum class SensingMetric { Euclidean, Chebyshev };
enum class ExchangeMode { Paper, Eager };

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
  SourceLocation mission_location;  ///< where the mission string starts in the file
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
  std::vector<RobotSpec> robots;

  [[nodiscard]] const RobotSpec* robot(std::string_view name) const;
  [[nodiscard]] const Region* region(std::string_view name) const;
  /// The single agile robot, if any.
  [[nodiscard]] const RobotSpec* agile() const;
};

/// Loads and validates a scenario from YAML text. `file` names the input in diagnostics.
/// Checks: known keys only, map well-formed, regions inside the grid and partitioning the free
/// cells... (see docs/scenario.md). Missions are kept as text; they are parsed and checked by
/// check_missions() (mission.hpp) because that needs the formula layer.
Result<Scenario> load_scenario(std::string_view yaml_text, std::string_view file = "");
/// Reads the file and calls load_scenario(); a missing/unreadable file is a Diagnostic.
Result<Scenario> load_scenario_file(const std::string& path);

/// The agile speed condition of Eq. (8) as we read it: during one heavy step the agile robot
/// must be able to finish one sweep lane and move on to the next, i.e.
/// heavy_step_ticks / agile_step_ticks >= max over regions of (width - 1 + h_a).
/// Returns that minimum ratio (11 for the paper's 10x10 regions with h_a = 2).
int eq8_min_ratio(const std::vector<Region>& regions, int hatch);

}  // namespace mitl
