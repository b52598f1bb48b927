#pragma once
/// \file monitor.hpp
/// The formula semantics of docs/design.md §2 evaluated over a recorded joint run. This is the
/// independent validator every test uses; it shares no code with the planner.
#include <map>
#include <string>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/formula/formula.hpp"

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
  Monitor(JointRun run, int ticks_per_unit);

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
  JointRun run_;
  int ticks_per_unit_;
  Tick horizon_ = 0;
};

}  // namespace mitl
