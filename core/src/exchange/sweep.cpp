#include "mitl/exchange/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <limits>
#include <numeric>
#include <string>

#include "mitl/base/error.hpp"
#include "mitl/model/link.hpp"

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

std::vector<int> free_distances(const Grid& grid, Cell src) {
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
  const std::vector<int> reach = free_distances(grid, anchor);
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

  // Cells R0 can ever occupy when it does not fly: the free component it starts in.
  const std::vector<int> from_start = params.flies ? std::vector<int>{} : free_distances(grid, agile_start);
  const Cell grid_corners[4] = {{0, 0}, {0, grid.cols() - 1}, {grid.rows() - 1, 0}, {grid.rows() - 1, grid.cols() - 1}};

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
    Tick reach = 0;  // from anywhere R0 can be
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
        for (const Cell& gc : grid_corners) reach = std::max<Tick>(reach, manhattan(gc, s));
      } else {
        const std::vector<int> dist = free_distances(grid, s);
        longest = std::max<Tick>(longest, std::max(0, dist[static_cast<std::size_t>(grid.index(agile_start))]));
        for (std::size_t j = 0; j < regions.size(); ++j) {
          if (!is_source_region(j)) continue;
          for (const Cell& oc : regions[j].free_cells(grid))
            longest = std::max<Tick>(longest, dist[static_cast<std::size_t>(grid.index(oc))]);
        }
        // s is in R0's component (serpentine_from_corner keeps reachable waypoints only), so
        // every cell R0 can be on reaches it.
        for (std::size_t k = 0; k < dist.size(); ++k)
          if (from_start[k] >= 0) reach = std::max<Tick>(reach, dist[k]);
      }
    }
    const Tick t_transfer = longest * agile_step_ticks;
    b.t_pe.push_back(t_pe);
    b.t_transfer.push_back(t_transfer);
    b.t_reach.push_back(reach * agile_step_ticks);
    b.eq8_region_ratio.push_back(eq8_paper_ratio(reg, params.sensing_radius, params.hatch));
    b.eq8_required_ratio = std::max(b.eq8_required_ratio, b.eq8_region_ratio.back());
    per_round += t_pe + t_transfer;
  }
  const std::optional<long long> k = eq8_paper_min_ratio(regions, params.sensing_radius, params.hatch);
  b.eq8_possible = k.has_value();
  b.eq8_min_ratio = k.value_or(0);
  b.eq8_actual_ratio = static_cast<double>(heavy_step_ticks) / agile_step_ticks;
  b.eq8_holds = eq8_paper_holds(regions, params.sensing_radius, params.hatch, b.eq8_actual_ratio);
  b.t_total = per_round * rounds;
  return b;
}

Tick exchange_worst_case(const SweepBounds& bounds, const std::vector<bool>& owned, int max_sweeps,
                         Tick exchange_timeout, int rounds) {
  if (owned.size() != bounds.t_pe.size() || bounds.t_reach.size() != bounds.t_pe.size())
    throw InvalidArgument("exchange_worst_case: owned has " + std::to_string(owned.size()) + " entries for " +
                          std::to_string(bounds.t_pe.size()) + " regions");
  if (max_sweeps < 1) throw InvalidArgument("exchange_worst_case: max_sweeps must be >= 1");
  if (exchange_timeout < 0) throw InvalidArgument("exchange_worst_case: negative exchange timeout");
  if (rounds < 0) throw InvalidArgument("exchange_worst_case: rounds must be >= 0");
  // One visit: each sweep travels from wherever R0 is and runs the serpentine (a sweep is
  // abandoned, never resumed, once an exchange wait ends), and each sweep holds at most one
  // wait. Regions without a heavy robot are never visited.
  Tick per_round = 0;
  for (std::size_t i = 0; i < owned.size(); ++i)
    if (owned[i]) per_round += max_sweeps * (bounds.t_reach[i] + bounds.t_pe[i] + exchange_timeout + 1);
  // The last decision's message is recorded a tick later, the heavy robot's answer one more.
  return per_round * rounds + 2;
}

namespace {

/// Region cells as bit rows (bit c of row r: region cell (row_lo + r, col_lo + c)).
struct CellBits {
  int rows = 0;
  int words = 0;  // 64-bit words per row
  std::vector<std::uint64_t> bits;
  CellBits(int r, int cols) : rows(r), words((cols + 63) / 64), bits(static_cast<std::size_t>(r) * words, 0) {}
  std::uint64_t* row(int r) { return bits.data() + static_cast<std::size_t>(r) * words; }
  [[nodiscard]] const std::uint64_t* row(int r) const { return bits.data() + static_cast<std::size_t>(r) * words; }
  void set(int r, int c) { row(r)[c / 64] |= std::uint64_t{1} << (c % 64); }
  [[nodiscard]] bool any() const {
    return std::any_of(bits.begin(), bits.end(), [](std::uint64_t w) { return w != 0; });
  }
};

/// The cells linked with R0 at each cell of one sweep: rows lo..lo+count-1 of the region.
struct LinkMasks {
  std::vector<int> lo, count;
  std::vector<std::size_t> offset;  // into words
  std::vector<std::uint64_t> words;
};

LinkMasks link_masks(const Grid& grid, const Region& reg, const CellBits& free, const std::vector<Cell>& path,
                     const RobotSpec& agile, const RobotSpec& heavy, SensingMetric metric) {
  // Beyond this reach nothing is linked (both radii are finite; the +1 absorbs the slack of
  // the distance test); clamped so a huge radius stays a region-sized box.
  const double reach_d = std::ceil(std::max(agile.sensing_radius, heavy.sensing_radius)) + 1;
  const int reach = static_cast<int>(std::min<double>(reach_d, reg.height() + reg.width() + 2.0));
  LinkMasks m;
  for (const Cell& p : path) {
    const int r_lo = std::max(reg.row_lo, p.row - reach), r_hi = std::min(reg.row_hi, p.row + reach);
    const int c_lo = std::max(reg.col_lo, p.col - reach), c_hi = std::min(reg.col_hi, p.col + reach);
    m.offset.push_back(m.words.size());
    m.lo.push_back(std::max(0, r_lo - reg.row_lo));
    m.count.push_back(std::max(0, r_hi - r_lo + 1));
    m.words.resize(m.words.size() + static_cast<std::size_t>(m.count.back()) * free.words, 0);
    std::uint64_t* base = m.words.data() + m.offset.back();
    for (int r = r_lo; r <= r_hi; ++r)
      for (int c = c_lo; c <= c_hi; ++c) {
        const int lr = r - reg.row_lo, lc = c - reg.col_lo;
        if (!(free.row(lr)[lc / 64] >> (lc % 64) & 1)) continue;
        if (linked(grid, agile, p, heavy, {r, c}, metric))
          base[static_cast<std::size_t>(r - r_lo) * free.words + static_cast<std::size_t>(lc / 64)] |=
              std::uint64_t{1} << (lc % 64);
      }
  }
  return m;
}

void remove_linked(CellBits& s, const LinkMasks& m, std::size_t j) {
  const std::uint64_t* mask = m.words.data() + m.offset[j];
  for (int i = 0; i < m.count[j]; ++i) {
    std::uint64_t* row = s.row(m.lo[j] + i);
    for (int w = 0; w < s.words; ++w) row[w] &= ~mask[static_cast<std::size_t>(i) * s.words + static_cast<std::size_t>(w)];
  }
}

/// One heavy step: every cell of `s` or a 4-neighbour of one, free cells only.
void dilate(const CellBits& s, const CellBits& free, CellBits& out) {
  const int W = s.words;
  for (int r = 0; r < s.rows; ++r) {
    const std::uint64_t* cur = s.row(r);
    const std::uint64_t* up = r > 0 ? s.row(r - 1) : nullptr;
    const std::uint64_t* down = r + 1 < s.rows ? s.row(r + 1) : nullptr;
    const std::uint64_t* ok = free.row(r);
    std::uint64_t* dst = out.row(r);
    for (int w = 0; w < W; ++w) {
      std::uint64_t x = cur[w] | cur[w] << 1 | cur[w] >> 1;
      if (w > 0) x |= cur[w - 1] >> 63;      // column 64w - 1 moves right into 64w
      if (w + 1 < W) x |= cur[w + 1] << 63;  // column 64(w+1) moves left into 64w + 63
      if (up != nullptr) x |= up[w];
      if (down != nullptr) x |= down[w];
      dst[w] = x & ok[w];  // also clears the bits past the last column
    }
  }
}

/// Link masks above this many words (32 MiB, the four sweeps together) are not built: such a
/// region is Undecided.
constexpr long long kMaxMaskWords = 1LL << 22;

/// Everything one region's evasion checks share, whatever the steps: the free cells, the four
/// sweeps and the cells linked with R0 on each of their cells.
struct SweepModel {
  CellBits free{0, 0};
  bool any_free = false;
  std::array<std::vector<Cell>, 4> paths;  // SweepCorner order
  std::array<LinkMasks, 4> masks;
  long long longest = 1;  // cells of the longest sweep
  long long work = 0;     // spent building it
  bool too_large = false;
};

void check_evasion_args(const Grid& grid, const Region& region, const SweepParams& params, const RobotSpec& heavy,
                        Cell reach_from) {
  if (heavy.kind != RobotKind::Heavy) throw InvalidArgument("find_evasion: " + heavy.name + " is not a heavy robot");
  if (!std::isfinite(heavy.sensing_radius) || heavy.sensing_radius < 0)
    throw InvalidArgument("find_evasion: heavy sensing radius must be finite and >= 0");
  check_params(params);
  check_region(grid, region);
  if (!grid.in_bounds(reach_from)) throw InvalidArgument("find_evasion: reach_from leaves the grid");
}

SweepModel build_model(const Grid& grid, const Region& region, const SweepParams& params, const RobotSpec& heavy,
                       Cell reach_from, long long budget) {
  const int H = region.height(), W = region.width();
  SweepModel m;
  m.free = CellBits(H, W);
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c)
      if (grid.is_free({region.row_lo + r, region.col_lo + c})) m.free.set(r, c);
  m.any_free = m.free.any();
  if (!m.any_free) return m;
  // Price the masks before building anything: a flying sweep has lanes * width + height cells
  // at most (a ground one about as many), each with a mask of the rows within reach, built by
  // testing the link with every cell of the box within reach.
  const double reach = std::ceil(std::max(params.sensing_radius, heavy.sensing_radius)) + 1;
  const long long mask_rows = static_cast<long long>(std::min<double>(H, 2 * reach + 1));
  const long long box = mask_rows * static_cast<long long>(std::min<double>(W, 2 * reach + 1));
  const long long est_cells = static_cast<long long>(lane_rows(region, params).size()) * W + H;
  if (4 * est_cells * mask_rows * m.free.words > kMaxMaskWords || 4 * est_cells * box > budget) {
    m.too_large = true;
    return m;
  }
  RobotSpec agile;
  agile.name = "R0";
  agile.kind = RobotKind::Agile;
  agile.sensing_radius = params.sensing_radius;
  agile.flies = params.flies;
  long long words = 0;
  for (int c = 0; c < 4; ++c) {
    m.paths[static_cast<std::size_t>(c)] = serpentine_from_corner(grid, region, params, static_cast<SweepCorner>(c), reach_from);
    const auto& path = m.paths[static_cast<std::size_t>(c)];
    m.longest = std::max<long long>(m.longest, static_cast<long long>(path.size()));
    words += static_cast<long long>(path.size()) * mask_rows * m.free.words;
    m.work += static_cast<long long>(path.size()) * box;
    if (words > kMaxMaskWords || m.work > budget) {
      m.too_large = true;  // a ground detour made it longer than priced
      return m;
    }
    m.masks[static_cast<std::size_t>(c)] = link_masks(grid, region, m.free, path, agile, heavy, params.metric);
  }
  return m;
}

EvasionResult run_model(const SweepModel& m, int agile_step_ticks, int heavy_step_ticks, long long budget) {
  EvasionResult out;
  out.work = m.work;
  if (m.too_large) {
    out.verdict = Evasion::Undecided;
    return out;
  }
  if (!m.any_free) return out;  // nobody can be there
  // Both robots move only at multiples of their steps and the sweep starts on an agile
  // boundary: in units of g = gcd ticks the agile step a and heavy step h are coprime and
  // every phase 0..h-1 of the heavy boundaries relative to the sweep start occurs.
  const int g = std::gcd(agile_step_ticks, heavy_step_ticks);
  const long long a = agile_step_ticks / g, h = heavy_step_ticks / g;
  const int H = m.free.rows;
  CellBits s = m.free, tmp = m.free;
  const long long dilate_work = static_cast<long long>(H) * m.free.words;
  for (int corner = 0; corner < 4; ++corner) {
    const std::vector<Cell>& path = m.paths[static_cast<std::size_t>(corner)];
    const LinkMasks& masks = m.masks[static_cast<std::size_t>(corner)];
    out.corner = static_cast<SweepCorner>(corner);
    if (path.empty()) {  // no sweep at all: staying anywhere is safe
      out.verdict = Evasion::Escapes;
      return out;
    }
    const long long end = static_cast<long long>(path.size() - 1) * a;  // R0 reaches the last cell
    for (long long phase = 0; phase < h; ++phase) {
      s.bits = m.free.bits;
      remove_linked(s, masks, 0);
      bool alive = true;
      for (long long t = 1; t <= end && alive; ++t) {
        const bool agile_moves = t % a == 0;
        const bool heavy_moves = t % h == phase;
        if (!agile_moves && !heavy_moves) continue;  // nothing changes this tick
        const std::size_t j = static_cast<std::size_t>(t / a);
        out.work += static_cast<long long>(masks.count[j]) * m.free.words;
        if (heavy_moves) {
          out.work += dilate_work;
          if (out.work > budget) {
            out.verdict = Evasion::Undecided;
            return out;
          }
          dilate(s, m.free, tmp);
          std::swap(s.bits, tmp.bits);
        }
        remove_linked(s, masks, j);
        // The set only shrinks between heavy moves, and an empty set stays empty.
        if (heavy_moves) alive = s.any();
      }
      if (alive && s.any()) {
        out.verdict = Evasion::Escapes;
        out.phase = static_cast<int>(phase * g);
        return out;
      }
    }
  }
  out.corner = SweepCorner::TopLeft;
  out.verdict = Evasion::Detected;
  return out;
}

}  // namespace

EvasionResult find_evasion(const Grid& grid, const Region& region, const SweepParams& params, const RobotSpec& heavy,
                           int agile_step_ticks, int heavy_step_ticks, Cell reach_from, long long budget) {
  if (agile_step_ticks < 1 || heavy_step_ticks < 1) throw InvalidArgument("find_evasion: step ticks must be >= 1");
  check_evasion_args(grid, region, params, heavy, reach_from);
  return run_model(build_model(grid, region, params, heavy, reach_from, budget), agile_step_ticks, heavy_step_ticks,
                   budget);
}

ExactRatio exact_min_ratio(const Grid& grid, const Region& region, const SweepParams& params, const RobotSpec& heavy,
                           Cell reach_from, bool extend, long long budget) {
  check_evasion_args(grid, region, params, heavy, reach_from);
  ExactRatio out;
  const SweepModel model = build_model(grid, region, params, heavy, reach_from, budget);
  long long left = budget - model.work;
  // With an agile step of 1 and a heavy step K >= n (n: ticks R0 is on a sweep, its cells),
  // the heavy robot has at most one step boundary during the sweep, at any tick of its choice:
  // every such K has the verdict of K = n, so the range ends there.
  const long long n = model.longest;
  const std::optional<long long> paper = eq8_paper_min_ratio({region}, params.sensing_radius, params.hatch);
  out.paper = paper;
  out.upper = static_cast<int>(paper ? std::min(*paper, n) : n);
  out.unbounded = out.upper == n;
  if (model.too_large) {
    out.undecided = true;
    return out;
  }
  // Each run_model() call counts the model's price again; hand it that back.
  auto run = [&](long long k) {
    const EvasionResult r = run_model(model, 1, static_cast<int>(k), left + model.work);
    left -= r.work - model.work;
    return r.verdict;
  };
  for (long long k = out.upper; k >= 1; --k) {
    const Evasion v = run(k);
    if (v == Evasion::Undecided) {
      out.undecided = true;
      break;
    }
    if (v == Evasion::Escapes) break;
    out.min_ratio = static_cast<int>(k);
  }
  if (!extend || out.undecided || out.unbounded) return out;
  if (!out.min_ratio) {
    // A robot escapes at the paper's ratio (a ground sweep's detours, obstacles, r0 < 1): find
    // the smallest ratio that does suffice, scanning down from n, where every ratio above has
    // the same verdict.
    std::optional<int> found;
    for (long long k = n; k > out.upper; --k) {
      const Evasion v = run(k);
      if (v == Evasion::Undecided) return out;
      if (v == Evasion::Escapes) break;
      found = static_cast<int>(k);
    }
    out.min_ratio = found;
    out.upper = static_cast<int>(n);
    out.unbounded = true;
    return out;
  }
  // Past the paper's ratio, while the budget lasts: either every ratio up to n (and so every
  // ratio) is proven too, or an escape above the paper's ratio shows that the detection is
  // not monotone.
  for (long long k = out.upper + 1; k <= n; ++k) {
    const Evasion v = run(k);
    if (v == Evasion::Undecided) return out;
    if (v == Evasion::Escapes) {
      out.escape_above = static_cast<int>(k);
      return out;
    }
  }
  out.upper = static_cast<int>(n);
  out.unbounded = true;
  return out;
}

}  // namespace mitl
