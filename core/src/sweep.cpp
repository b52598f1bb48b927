#include "mitl/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <limits>
#include <string>

#include "mitl/error.hpp"

namespace mitl {
namespace {

void check_params(const SweepParams& p) {
  if (p.hatch < 1) throw InvalidArgument("sweep: hatch must be >= 1, got " + std::to_string(p.hatch));
  (void)lane_reach(p.sensing_radius);
}

void check_region(const Grid& grid, const Region& r) {
  if (r.row_lo > r.row_hi || r.col_lo > r.col_hi) throw InvalidArgument("sweep: region " + r.name + " is empty");
  if (!grid.in_bounds({r.row_lo, r.col_lo}) || !grid.in_bounds({r.row_hi, r.col_hi}))
    throw InvalidArgument("sweep: region " + r.name + " leaves the grid");
}

/// Lane offsets from the start edge (0 = the start edge's row), see the file comment of sweep.hpp.
std::vector<int> lane_offsets(int height, const SweepParams& p) {
  // Reach beyond the region is meaningless and would overflow 2k + 1 for huge radii.
  const int k = std::min(lane_reach(p.sensing_radius), height - 1);
  const int ke = std::min(robust_reach(p), height - 1);
  const int s = static_cast<int>(std::min<long long>(p.hatch, 2LL * k + 1));
  const int span = height - 1 - 2 * ke;  // rows between the two edge lanes' positions
  const int n = span <= 0 ? 1 : 1 + (span + s - 1) / s;
  // One lane reaches both edges from anywhere in [H-1-ke, ke]; the middle row is the farthest
  // from both edges, so it also leaves a heavy robot the least room (and a huge r0 no oddity).
  if (n == 1) return {(height - 1) / 2};
  std::vector<int> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) out.push_back(std::min(ke + i * s, height - 1));
  return out;
}

/// The flying serpentine from a corner: lanes over the full width, straight turns at the ends.
std::vector<Cell> flying_serpentine(const Region& r, const SweepParams& p, SweepCorner corner) {
  const bool top = corner == SweepCorner::TopLeft || corner == SweepCorner::TopRight;
  const bool left = corner == SweepCorner::TopLeft || corner == SweepCorner::BottomLeft;
  std::vector<Cell> path;
  int col = left ? r.col_lo : r.col_hi;
  bool rightward = left;
  for (int off : lane_offsets(r.height(), p)) {
    const int row = top ? r.row_lo + off : r.row_hi - off;
    if (!path.empty()) {
      // Turn: straight along the end column down (or up) to the next lane.
      const int step = row > path.back().row ? 1 : -1;
      for (int rr = path.back().row + step; rr != row + step; rr += step) path.push_back({rr, col});
    } else {
      path.push_back({row, col});
    }
    const int end = rightward ? r.col_hi : r.col_lo;
    const int step = rightward ? 1 : -1;
    for (int c = col + step; c != end + step; c += step) path.push_back({row, c});
    col = end;
    rightward = !rightward;
  }
  return path;
}

/// Breadth-first search over free cells, optionally only inside `inside`. Returns the path from
/// `from` (excluded) to `to` (included); `found` says whether `to` was reached.
std::vector<Cell> bfs_path(const Grid& grid, Cell from, Cell to, const Region* inside, bool& found) {
  found = false;
  if (!grid.is_free(from) || !grid.is_free(to)) return {};
  if (inside != nullptr && (!inside->contains(from) || !inside->contains(to))) return {};
  if (from == to) {
    found = true;
    return {};
  }
  std::vector<int> parent(static_cast<std::size_t>(grid.size()), -2);
  std::deque<Cell> queue{from};
  parent[static_cast<std::size_t>(grid.index(from))] = -1;
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    if (c == to) break;
    for (const Cell& n : grid.free_neighbors(c)) {
      if (inside != nullptr && !inside->contains(n)) continue;
      int& par = parent[static_cast<std::size_t>(grid.index(n))];
      if (par != -2) continue;
      par = grid.index(c);
      queue.push_back(n);
    }
  }
  if (parent[static_cast<std::size_t>(grid.index(to))] == -2) return {};
  std::vector<Cell> path;
  for (int i = grid.index(to); i != grid.index(from); i = parent[static_cast<std::size_t>(i)])
    path.push_back(grid.cell(i));
  std::reverse(path.begin(), path.end());
  found = true;
  return path;
}

/// Hop distances over free cells from `src` to every cell (-1: unreachable or blocked).
std::vector<int> bfs_distances(const Grid& grid, Cell src) {
  std::vector<int> dist(static_cast<std::size_t>(grid.size()), -1);
  if (!grid.is_free(src)) return dist;
  std::deque<Cell> queue{src};
  dist[static_cast<std::size_t>(grid.index(src))] = 0;
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    const int d = dist[static_cast<std::size_t>(grid.index(c))];
    for (const Cell& n : grid.free_neighbors(c)) {
      int& dn = dist[static_cast<std::size_t>(grid.index(n))];
      if (dn != -1) continue;
      dn = d + 1;
      queue.push_back(n);
    }
  }
  return dist;
}

/// Index (SweepCorner order) of the corner nearest to `from`; the first wins ties.
int nearest_corner(const std::array<Cell, 4>& corners, Cell from) {
  int best = 0;
  for (int i = 1; i < 4; ++i)
    if (manhattan(corners[static_cast<std::size_t>(i)], from) < manhattan(corners[static_cast<std::size_t>(best)], from))
      best = i;
  return best;
}

int closest_region_impl(const std::vector<Region>& regions, const std::vector<bool>& visited, Cell from,
                        const SweepParams& params) {
  if (visited.size() != regions.size())
    throw InvalidArgument("closest_region: visited has " + std::to_string(visited.size()) + " entries for " +
                          std::to_string(regions.size()) + " regions");
  int best = -1;
  int best_d = std::numeric_limits<int>::max();
  for (std::size_t i = 0; i < regions.size(); ++i) {
    if (visited[i]) continue;
    const auto corners = start_corners(regions[i], params);
    const int d = manhattan(corners[static_cast<std::size_t>(nearest_corner(corners, from))], from);
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

}  // namespace

bool within_range(Cell a, Cell b, double r, SensingMetric m) {
  if (!(r >= 0)) return false;
  const long long dr = std::llabs(static_cast<long long>(a.row) - b.row);
  const long long dc = std::llabs(static_cast<long long>(a.col) - b.col);
  if (m == SensingMetric::Chebyshev) return static_cast<double>(std::max(dr, dc)) <= r;
  // dr^2 + dc^2 is an exact integer. The slack lets a radius written as a rounded decimal
  // reach the distance it stands for: sqrt(5) as 2.23606797749979 squares to 4.999999999999999.
  const double d2 = static_cast<double>(dr * dr + dc * dc);
  return d2 <= r * r * (1 + 1e-9);
}

int lane_reach(double sensing_radius) {
  if (!std::isfinite(sensing_radius) || sensing_radius < 0)
    throw InvalidArgument("sweep: sensing radius must be finite and >= 0, got " + std::to_string(sensing_radius));
  // A reach beyond any grid side is as good as that side; clamp before converting to int.
  return static_cast<int>(std::floor(std::min(sensing_radius, 1e9)));
}

int robust_reach(const SweepParams& params) {
  const double r = params.sensing_radius;
  const int k = lane_reach(r);
  auto wide = [&](int d) { return within_range({0, 0}, {d, 1}, r, params.metric); };
  if (!wide(0)) return 0;  // r0 < 1: the disc is one column wide on every row
  if (params.metric == SensingMetric::Chebyshev) return k;
  // Euclidean: d^2 + 1 <= r0^2; the closed form seeds the search, within_range() has the last
  // word so the slack there and here agree (the disc narrows with d, so both loops stop).
  int d = static_cast<int>(std::min<double>(k, std::floor(std::sqrt(r * r - 1))));
  while (d < k && wide(d + 1)) ++d;
  while (d > 0 && !wide(d)) --d;
  return d;
}

std::vector<int> lane_rows(const Region& region, const SweepParams& params) {
  check_params(params);
  if (region.row_lo > region.row_hi || region.col_lo > region.col_hi)
    throw InvalidArgument("sweep: region " + region.name + " is empty");
  std::vector<int> rows = lane_offsets(region.height(), params);
  for (int& r : rows) r += region.row_lo;
  return rows;
}

std::array<Cell, 4> start_corners(const Region& region, const SweepParams& params) {
  const std::vector<int> offs = lane_rows(region, params);
  const int top = offs.front();
  const int bottom = region.row_hi - (top - region.row_lo);
  return {Cell{top, region.col_lo}, Cell{top, region.col_hi}, Cell{bottom, region.col_lo},
          Cell{bottom, region.col_hi}};
}

std::vector<Cell> serpentine_from_corner(const Grid& grid, const Region& region, const SweepParams& params,
                                         SweepCorner corner, Cell reach_from) {
  check_params(params);
  check_region(grid, region);
  std::vector<Cell> waypoints = flying_serpentine(region, params, corner);
  if (params.flies) return waypoints;

  // Reachability is a property of the free-cell component R0 is in; judge it once.
  Cell anchor = reach_from;
  if (!grid.is_free(anchor)) {
    const auto it = std::find_if(waypoints.begin(), waypoints.end(), [&](Cell c) { return grid.is_free(c); });
    if (it == waypoints.end()) return {};
    anchor = *it;
  }
  const std::vector<int> reach = bfs_distances(grid, anchor);
  std::vector<Cell> path;
  for (const Cell& w : waypoints) {
    if (reach[static_cast<std::size_t>(grid.index(w))] < 0) continue;
    if (path.empty()) {
      path.push_back(w);
      continue;
    }
    const Cell cur = path.back();
    if (manhattan(cur, w) == 1) {
      path.push_back(w);  // both free and adjacent: the common case needs no search
      continue;
    }
    bool found = false;
    std::vector<Cell> hop = bfs_path(grid, cur, w, &region, found);
    // Same component as the anchor, so the whole-grid search cannot fail.
    if (!found) hop = bfs_path(grid, cur, w, nullptr, found);
    path.insert(path.end(), hop.begin(), hop.end());
  }
  return path;
}

std::vector<Cell> serpentine(const Grid& grid, const Region& region, const SweepParams& params, Cell from) {
  const int corner = nearest_corner(start_corners(region, params), from);
  return serpentine_from_corner(grid, region, params, static_cast<SweepCorner>(corner), from);
}

std::vector<Cell> travel(const Grid& grid, Cell from, Cell to, bool flies) {
  if (!grid.in_bounds(from) || !grid.in_bounds(to))
    throw InvalidArgument("travel: " + to_string(from) + " -> " + to_string(to) + " leaves the grid");
  if (!flies) {
    bool found = false;
    return bfs_path(grid, from, to, nullptr, found);
  }
  std::vector<Cell> path;
  Cell c = from;
  while (c.row != to.row) {
    c.row += to.row > c.row ? 1 : -1;
    path.push_back(c);
  }
  while (c.col != to.col) {
    c.col += to.col > c.col ? 1 : -1;
    path.push_back(c);
  }
  return path;
}

int closest_region(const std::vector<Region>& regions, const std::vector<bool>& visited, Cell from,
                   const SweepParams& params) {
  return closest_region_impl(regions, visited, from, params);
}

int closest_region(const std::vector<Region>& regions, const std::vector<bool>& visited, Cell from) {
  // r0 = 0 puts the first lane on the region's edge row, so the lane ends are the rectangle corners.
  return closest_region_impl(regions, visited, from, SweepParams{0, 1, true, SensingMetric::Euclidean});
}

SweepBounds sweep_bounds(const Grid& grid, const std::vector<Region>& regions, const SweepParams& params,
                         int agile_step_ticks, int heavy_step_ticks, Cell agile_start, int rounds) {
  if (agile_step_ticks < 1 || heavy_step_ticks < 1)
    throw InvalidArgument("sweep_bounds: step ticks must be >= 1");
  if (rounds < 0) throw InvalidArgument("sweep_bounds: rounds must be >= 0");
  if (!grid.in_bounds(agile_start)) throw InvalidArgument("sweep_bounds: agile start leaves the grid");
  check_params(params);
  for (const Region& r : regions) check_region(grid, r);

  SweepBounds b;
  Tick per_round = 0;
  for (std::size_t i = 0; i < regions.size(); ++i) {
    const Region& reg = regions[i];

    // Lemma IV-3 and the start cells R0 may head for (first cells of the four serpentines).
    Tick moves = 0;
    std::vector<Cell> starts;
    for (int c = 0; c < 4; ++c) {
      const auto path = serpentine_from_corner(grid, reg, params, static_cast<SweepCorner>(c), agile_start);
      if (path.empty()) continue;
      moves = std::max<Tick>(moves, static_cast<Tick>(path.size()) - 1);
      starts.push_back(path.front());
    }
    const Tick t_pe = moves * agile_step_ticks;

    // Sources: agile_start and every cell of the regions that may be swept just before this one.
    auto is_source_region = [&](std::size_t j) { return j != i || regions.size() == 1; };
    Tick longest = 0;
    for (const Cell& s : starts) {
      if (params.flies) {
        longest = std::max<Tick>(longest, manhattan(agile_start, s));
        // Manhattan distance to a point is largest at a rectangle corner.
        for (std::size_t j = 0; j < regions.size(); ++j) {
          if (!is_source_region(j)) continue;
          const Region& o = regions[j];
          for (const Cell& oc : {Cell{o.row_lo, o.col_lo}, Cell{o.row_lo, o.col_hi}, Cell{o.row_hi, o.col_lo},
                                 Cell{o.row_hi, o.col_hi}})
            longest = std::max<Tick>(longest, manhattan(oc, s));
        }
      } else {
        const std::vector<int> dist = bfs_distances(grid, s);
        longest = std::max<Tick>(longest, std::max(0, dist[static_cast<std::size_t>(grid.index(agile_start))]));
        for (std::size_t j = 0; j < regions.size(); ++j) {
          if (!is_source_region(j)) continue;
          for (const Cell& oc : regions[j].free_cells(grid))
            longest = std::max<Tick>(longest, dist[static_cast<std::size_t>(grid.index(oc))]);
        }
      }
    }
    const Tick t_transfer = longest * agile_step_ticks;
    b.t_pe.push_back(t_pe);
    b.t_transfer.push_back(t_transfer);
    per_round += t_pe + t_transfer;
  }
  b.eq8_required_ratio = eq8_min_ratio(regions, params.hatch);
  b.eq8_actual_ratio = static_cast<double>(heavy_step_ticks) / agile_step_ticks;
  b.eq8_holds = b.eq8_actual_ratio >= b.eq8_required_ratio;
  b.t_total = per_round * rounds;
  return b;
}

}  // namespace mitl
