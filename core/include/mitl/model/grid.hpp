#pragma once
/// \file grid.hpp
/// An occupancy grid read from an ASCII map ('#' obstacle, '.' free, first line is row 0).
#include <string>
#include <string_view>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/base/result.hpp"

namespace mitl {

/// Rectangular grid of free and blocked cells. Immutable once built.
class Grid {
 public:
  /// Builds a rows x cols grid; `blocked[r * cols + c]` marks obstacles.
  /// Throws InvalidArgument when sizes do not match or are not positive.
  Grid(int rows, int cols, std::vector<bool> blocked);

  /// Parses an ASCII map: one line per row, '#' obstacle, '.' free, all lines of equal
  /// length, a trailing newline allowed. Line numbers in the diagnostic are 1-based rows.
  static Result<Grid> from_ascii(std::string_view text);

  [[nodiscard]] int rows() const { return rows_; }
  [[nodiscard]] int cols() const { return cols_; }
  [[nodiscard]] int size() const { return rows_ * cols_; }
  /// True when c lies inside the grid.
  [[nodiscard]] bool in_bounds(Cell c) const { return c.row >= 0 && c.col >= 0 && c.row < rows_ && c.col < cols_; }
  /// True when c is inside the grid and not an obstacle.
  [[nodiscard]] bool is_free(Cell c) const { return in_bounds(c) && !blocked_[index(c)]; }
  /// Row-major index of an in-bounds cell (precondition: in_bounds(c)).
  [[nodiscard]] int index(Cell c) const { return c.row * cols_ + c.col; }
  /// Inverse of index().
  [[nodiscard]] Cell cell(int index) const { return Cell{index / cols_, index % cols_}; }
  /// Free 4-neighbours of c in the order N, S, W, E.
  [[nodiscard]] std::vector<Cell> free_neighbors(Cell c) const;
  /// The map as lines of '#' and '.'.
  [[nodiscard]] std::vector<std::string> to_ascii() const;

 private:
  int rows_;
  int cols_;
  std::vector<bool> blocked_;
};

/// Manhattan distance |dr| + |dc|.
inline int manhattan(Cell a, Cell b) {
  return (a.row > b.row ? a.row - b.row : b.row - a.row) + (a.col > b.col ? a.col - b.col : b.col - a.col);
}

}  // namespace mitl
