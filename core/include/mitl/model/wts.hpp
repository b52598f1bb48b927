#pragma once
/// \file wts.hpp
/// Weighted transition system: the planner's view of the world (Def. III-A of the paper).
///
/// Semantics we commit to (docs/design.md §2): time is measured in ticks; a robot may start a
/// transition only at a *step boundary*, a tick that is a multiple of `step_ticks`. A transition
/// of weight w steps started at boundary t moves the robot to its target at tick t + w*step_ticks;
/// until then it is labelled with its origin. Idle (stay one step) is always available and is not
/// stored as a transition. The grid is one way to build a WTS; other cell decompositions
/// (Remark III-A.1) can add states and transitions directly.
#include <optional>
#include <span>
#include <unordered_map>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/model/grid.hpp"

namespace mitl {

/// Index of a WTS state.
using StateId = int;

/// One outgoing transition.
struct Transition {
  StateId to = 0;
  int steps = 1;  ///< duration in steps (>= 1)
};

/// States labelled with cells, weighted transitions between them.
class Wts {
 public:
  /// An empty WTS whose step lasts `step_ticks` ticks (>= 1, else InvalidArgument).
  explicit Wts(int step_ticks);

  /// Grid WTS: one state per free cell (restricted to `allowed[grid.index(c)]` when given),
  /// 4-connected moves of 1 step each. State ids follow row-major order.
  static Wts from_grid(const Grid& grid, int step_ticks, const std::vector<bool>* allowed = nullptr);

  /// Adds a state labelled `label`; labels must be unique (InvalidArgument otherwise).
  StateId add_state(Cell label);
  /// Adds a transition; throws InvalidArgument for unknown states or steps < 1.
  void add_transition(StateId from, StateId to, int steps = 1);

  [[nodiscard]] int size() const { return static_cast<int>(labels_.size()); }
  [[nodiscard]] int step_ticks() const { return step_ticks_; }
  [[nodiscard]] Cell label(StateId s) const { return labels_.at(static_cast<std::size_t>(s)); }
  /// The state labelled c, if any.
  [[nodiscard]] std::optional<StateId> find(Cell c) const;
  [[nodiscard]] std::span<const Transition> out(StateId s) const { return out_.at(static_cast<std::size_t>(s)); }

 private:
  int step_ticks_;
  std::vector<Cell> labels_;
  std::vector<std::vector<Transition>> out_;
  std::unordered_map<Cell, StateId> index_;
};

}  // namespace mitl
