#pragma once
/// \file monitor.hpp
/// The formula semantics of docs/design.md §2 evaluated over a recorded joint run. This is the
/// independent validator every test uses; it shares no code with the planner.
#include <map>
#include <string>
#include <vector>

#include "mitl/formula/formula.hpp"
#include "mitl/model/cell.hpp"
#include "mitl/model/timed_path.hpp"

namespace mitl {

/// Dense per-tick positions: paths.at(R)[k] is R's cell at tick k; a robot's last position
/// persists forever after its path ends. Every path must be non-empty.
struct JointRun {
  std::map<std::string, std::vector<Cell>> paths;
};

/// Evaluates formulas over one run. Bounds are converted with ticks_per_unit.
class Monitor {
 public:
  /// Throws InvalidArgument when ticks_per_unit < 1 or a path is empty.
  Monitor(const JointRun& run, int ticks_per_unit);
  /// The same run given as changes (a recording's paths): paths.at(R).at(k) is R's cell at tick
  /// k, the last one persisting after the path ends. Throws as above.
  Monitor(std::map<std::string, TimedPath> paths, int ticks_per_unit);

  /// Whether f holds at tick t. Preconditions (InvalidArgument otherwise): every atom's cell
  /// is a Coord (resolved), every atom's robot is in the run, every finite bound lands on a
  /// tick. An unbounded window `[a,inf)` covers every tick from t+a on, the constant tail
  /// after the horizon included (so `G[a,inf) φ` needs φ at the last position too).
  [[nodiscard]] bool holds(const Formula& f, Tick t = 0) const;

  /// The truth of f at every tick 0..horizon() (beyond that it is constant).
  [[nodiscard]] std::vector<bool> signal(const Formula& f) const;

  /// Last tick at which any position changes (max path length - 1).
  [[nodiscard]] Tick horizon() const { return horizon_; }

 private:
  /// Held as changes: an atom's signal is then filled stretch by stretch, in time linear in the
  /// ticks, and the monitor keeps no dense copy of the run.
  std::map<std::string, TimedPath> paths_;
  int ticks_per_unit_;
  Tick horizon_ = 0;
};

}  // namespace mitl
