#pragma once
/// \file timed_path.hpp
/// A robot's cell at every tick of a run, stored as the ticks where it changes. A run is mostly
/// waiting (a heavy robot moves once per step_ticks, every robot parks once its work is done),
/// so memory is proportional to the moves, not to robots x ticks. The API is close to that of
/// the dense std::vector<Cell> it replaces: push_back() appends the next tick, size() counts
/// ticks, [] and at() read the cell at a tick.
#include <cstddef>
#include <initializer_list>
#include <vector>

#include "mitl/model/cell.hpp"

namespace mitl {

/// Cells over ticks 0 .. size()-1, held as changes: from `changes()[i].tick` on the robot is at
/// `changes()[i].cell`, until the next change. Invariants: no changes iff empty; the first change
/// is at tick 0; ticks strictly increase and are < size(); consecutive changes have different
/// cells. The representation is therefore canonical: two paths are equal iff they hold the same
/// cell at every tick.
class TimedPath {
 public:
  /// "From `tick` on, the robot is at `cell`."
  struct Change {
    Tick tick = 0;
    Cell cell;
    friend bool operator==(const Change&, const Change&) = default;
  };

  /// The empty path (no ticks).
  TimedPath() = default;
  /// `dense[k]` is the cell at tick k.
  explicit TimedPath(const std::vector<Cell>& dense);
  /// As from a dense vector: {a, a, b} is a at ticks 0 and 1, b at tick 2.
  TimedPath(std::initializer_list<Cell> dense);

  /// Appends tick size() at `c`; O(1) amortized, stores a change only when c differs from back().
  void push_back(Cell c);
  /// Appends ticks size() .. tick: the last cell held until tick - 1, `c` at `tick`. Throws
  /// InvalidArgument when tick < size(), when the path is empty and tick is not 0, or when
  /// tick + 1 overflows.
  void append(Tick tick, Cell c);
  /// Holds the last cell until the path has `ticks` ticks. Throws InvalidArgument when the path
  /// is empty or ticks < size().
  void extend(Tick ticks);

  /// Number of ticks (one more than the last tick).
  [[nodiscard]] std::size_t size() const { return static_cast<std::size_t>(ticks_); }
  /// size() as a Tick.
  [[nodiscard]] Tick ticks() const { return ticks_; }
  [[nodiscard]] bool empty() const { return ticks_ == 0; }

  /// The cell at tick k; O(log changes). Precondition k < size() (asserted).
  [[nodiscard]] Cell operator[](std::size_t k) const;
  /// The cell at tick t; O(log changes). Throws InvalidArgument when t is not in [0, size()).
  [[nodiscard]] Cell at(Tick t) const;
  /// The cell at tick 0; throws InvalidState when empty.
  [[nodiscard]] Cell front() const;
  /// The cell at the last tick; throws InvalidState when empty.
  [[nodiscard]] Cell back() const;

  /// The changes in tick order (see the class comment); iterate them to visit a run in time
  /// proportional to its moves.
  [[nodiscard]] const std::vector<Change>& changes() const { return changes_; }
  /// The last tick of the stretch that starts at changes()[i] (the tick before the next change,
  /// or size() - 1). Precondition i < changes().size() (asserted).
  [[nodiscard]] Tick last_tick_of(std::size_t i) const;

  /// One cell per tick, as the dense vector this path stands for.
  [[nodiscard]] std::vector<Cell> to_dense() const;

  friend bool operator==(const TimedPath&, const TimedPath&) = default;

 private:
  std::vector<Change> changes_;
  Tick ticks_ = 0;
};

}  // namespace mitl
