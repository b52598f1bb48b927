#pragma once
/// \file cell.hpp
/// A grid cell and the integer time base.
#include <compare>
#include <cstdint>
#include <functional>
#include <string>

namespace mitl {

/// Discrete time. One tick is the smallest time step; a scenario's `ticks_per_unit` says how
/// many ticks make one time unit of the formulas.
using Tick = std::int64_t;

/// An unbounded window end (`F[a,inf)`, `G[a,inf)`) in ticks: later than any tick a run or a
/// plan reaches, and small enough that adding a few steps to it cannot overflow.
inline constexpr Tick kTickInfinity = Tick{1} << 60;

/// A grid cell, row 0 is the top row, col 0 the left column.
struct Cell {
  int row = 0;
  int col = 0;
  friend auto operator<=>(const Cell&, const Cell&) = default;
};

/// "(row,col)", the form formulas and decompositions print cells in.
std::string to_string(const Cell& c);

}  // namespace mitl

template <>
struct std::hash<mitl::Cell> {
  std::size_t operator()(const mitl::Cell& c) const noexcept {
    return std::hash<long long>{}((static_cast<long long>(c.row) << 32) ^ static_cast<unsigned>(c.col));
  }
};
