// Sensing and the link predicate of docs/design.md §2: distance between cell centres under the
// scenario's metric and, for heavy robots, a supercover line of sight.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>

#include "mitl/model/link.hpp"

namespace mitl {
namespace {

/// Whether the integer d2 is <= r * r, decided exactly (the rounded product r * r could flip
/// the answer on the boundary, e.g. for a radius read as a decimal from YAML).
bool within_squared(std::int64_t d2, double r) {
  if (!(r >= 0)) return false;  // negative or NaN radius senses nothing
  if (d2 == 0) return true;
  const double p = r * r;
  if (std::isinf(p)) return true;
  const double e = std::fma(r, r, -p);  // r * r == p + e exactly
  // Sensing distances are tiny, so d2 is exact as a double.
  const double d = static_cast<double>(d2);
  if (d <= p / 2) return true;   // p + e > p / 2 for every p > 0
  if (d >= 2 * p) return false;  // p + e < 2 * p
  // Sterbenz: p / 2 < d < 2 p makes d - p exact.
  return d - p <= e;
}

/// Whether the closed segment between the centres of a and b touches the closed square of
/// cell c. Coordinates are doubled so that centres and corners are integers and the test is
/// exact: the segment meets the square iff their bounding boxes overlap (the caller only
/// passes cells inside the segment's box) and the square's corners are not all strictly on one
/// side of the segment's line (separating axis theorem).
bool segment_touches(Cell a, Cell b, Cell c) {
  const std::int64_t ax = 2 * std::int64_t{a.col} + 1, ay = 2 * std::int64_t{a.row} + 1;
  const std::int64_t dx = 2 * (std::int64_t{b.col} - a.col), dy = 2 * (std::int64_t{b.row} - a.row);
  bool pos = false, neg = false;
  for (int k = 0; k < 4; ++k) {
    const std::int64_t x = 2 * std::int64_t{c.col} + 2 * (k & 1);
    const std::int64_t y = 2 * std::int64_t{c.row} + 2 * (k >> 1);
    const std::int64_t cross = dx * (y - ay) - dy * (x - ax);
    if (cross > 0) pos = true;
    if (cross < 0) neg = true;
    if (cross == 0) return true;  // a corner on the line: the ray touches this cell
  }
  return pos && neg;
}

/// Supercover line of sight: no obstacle cell other than the two end cells is touched.
bool line_of_sight(const Grid& grid, Cell a, Cell b) {
  const int r0 = std::min(a.row, b.row), r1 = std::max(a.row, b.row);
  const int c0 = std::min(a.col, b.col), c1 = std::max(a.col, b.col);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      const Cell x{r, c};
      if (x == a || x == b) continue;
      if (!grid.in_bounds(x) || grid.is_free(x)) continue;
      if (segment_touches(a, b, x)) return false;
    }
  }
  return true;
}

}  // namespace

bool senses(const Grid& grid, const RobotSpec& a, Cell pa, Cell pb, SensingMetric metric) {
  const std::int64_t dr = std::llabs(std::int64_t{pa.row} - pb.row);
  const std::int64_t dc = std::llabs(std::int64_t{pa.col} - pb.col);
  const bool in_range = metric == SensingMetric::Euclidean
                            ? within_squared(dr * dr + dc * dc, a.sensing_radius)
                            : static_cast<double>(std::max(dr, dc)) <= a.sensing_radius;
  if (!in_range) return false;
  // The agile robot flies above the obstacles, so nothing blocks its view.
  return a.kind == RobotKind::Agile || line_of_sight(grid, pa, pb);
}

bool linked(const Grid& grid, const RobotSpec& a, Cell pa, const RobotSpec& b, Cell pb, SensingMetric metric) {
  return senses(grid, a, pa, pb, metric) || senses(grid, b, pb, pa, metric);
}

}  // namespace mitl
