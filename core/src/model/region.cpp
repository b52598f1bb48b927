#include "mitl/model/region.hpp"

namespace mitl {

std::vector<Cell> Region::free_cells(const Grid& grid) const {
  std::vector<Cell> out;
  for (int r = row_lo; r <= row_hi; ++r)
    for (int c = col_lo; c <= col_hi; ++c)
      if (grid.is_free({r, c})) out.push_back({r, c});
  return out;
}

std::optional<Cell> Region::free_cell(const Grid& grid, long long k) const {
  if (k < 0) return std::nullopt;
  for (int r = row_lo; r <= row_hi; ++r)
    for (int c = col_lo; c <= col_hi; ++c)
      if (grid.is_free({r, c}) && k-- == 0) return Cell{r, c};
  return std::nullopt;
}

std::vector<bool> Region::mask(const Grid& grid) const {
  std::vector<bool> m(static_cast<std::size_t>(grid.size()), false);
  for (const Cell& c : free_cells(grid)) m[static_cast<std::size_t>(grid.index(c))] = true;
  return m;
}

}  // namespace mitl
