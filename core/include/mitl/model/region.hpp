#pragma once
/// \file region.hpp
/// A work region: an axis-aligned rectangle of cells, inclusive bounds.
#include <optional>
#include <string>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/model/grid.hpp"

namespace mitl {

/// Rectangle [row_lo, row_hi] x [col_lo, col_hi] (inclusive) named like "W1".
struct Region {
  std::string name;
  int row_lo = 0;
  int row_hi = 0;
  int col_lo = 0;
  int col_hi = 0;

  [[nodiscard]] bool contains(Cell c) const {
    return c.row >= row_lo && c.row <= row_hi && c.col >= col_lo && c.col <= col_hi;
  }
  [[nodiscard]] int height() const { return row_hi - row_lo + 1; }
  [[nodiscard]] int width() const { return col_hi - col_lo + 1; }
  /// The free cells of the region in row-major order: element k is the paper's w_k, written
  /// `NAME.k` in formulas.
  [[nodiscard]] std::vector<Cell> free_cells(const Grid& grid) const;
  /// `NAME.k` resolved, or nullopt when the region has fewer than k+1 free cells.
  [[nodiscard]] std::optional<Cell> free_cell(const Grid& grid, long long k) const;
  /// Mask of size grid.size(): true for the free cells of this region.
  [[nodiscard]] std::vector<bool> mask(const Grid& grid) const;
};

}  // namespace mitl
