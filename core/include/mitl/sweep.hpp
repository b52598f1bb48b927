#pragma once
/// \file sweep.hpp
/// The agile robot's serpentine (boustrophedon) sweep of a work region and the time bounds of
/// Sec. IV-3 (Lemmas IV-3/4/5, Eq. 8) of the paper.
///
/// Lane placement (the one rule everything here follows). Let H be the region's height and
///   k  = floor(r0), the coverage reach: every lane spans all columns and a lane cell (L, c) is
///        at distance |r - L| from (r, c) in both metrics, so a lane covers rows L-k..L+k;
///   ke = the robust reach, the largest d <= k at which the sensing disc still spans three
///        columns ((d, 1) within r0 of (0, 0)): Chebyshev ke = k, Euclidean ke = floor(sqrt(r0^2 - 1))
///        (0 when r0 < 1). A row the disc touches in one column only (Euclidean r0 = 2, offset 2)
///        is covered for a standing robot, but a heavy robot on it slips past with one sideways
///        move timed with R0's pass. Interior such rows lie inside the neighbouring lane's band;
///        the two region edges have no neighbour, so the edge lanes sit within ke of them;
///   s  = min(h_a, 2k + 1), the lane spacing: at most h_a as the hatch demands, and never so far
///        apart that a row falls between two bands.
/// Counting rows from the start edge (the top for a top start, the bottom for a bottom start),
/// lane i sits at offset ke' + i*s with ke' = min(ke, H - 1), the last lane clamped to H - 1, and
///     n = 1                               when H - 1 <= 2ke,
///     n = 1 + ceil((H - 1 - 2ke) / s)     otherwise.
/// A single lane (n = 1) sits on the middle row instead, offset floor((H - 1) / 2).
/// That n is the fewest lanes possible: the first lane must be within ke of the start edge, the
/// last within ke of the far edge, and consecutive lanes at most s apart. A bottom start is the
/// mirror image of a top start, so all four starts give sweeps of the same length (flying).
/// Paper case (10x10, r0 = 2, h_a = 2): Euclidean lanes at offsets 1, 3, 5, 7, 9 (53 moves);
/// Chebyshev 2, 4, 6, 8 (42 moves, the authors' lanes "inset by r0").
///
/// Detection under Eq. 8 (checked exactly in tests/unit/sweep_test.cpp: no heavy trajectory,
/// one move per heavy step at most, escapes a full flying serpentine, for every region up to 12x12,
/// r0 in {1, 2, 3}, both metrics) holds when h_a <= 2*floor(r0) - 1, the paper's r0 = 2,
/// h_a = 2 included. For a larger h_a a heavy robot can cross the overlap of two consecutive
/// lane bands (2k + 2 - s rows) between two lane passes over its column, which are less than two
/// heavy steps apart, so Eq. 8 is then not sufficient.
#include <array>
#include <vector>

#include "mitl/cell.hpp"
#include "mitl/grid.hpp"
#include "mitl/region.hpp"
#include "mitl/scenario.hpp"

namespace mitl {

/// How the agile robot sweeps.
struct SweepParams {
  double sensing_radius = 2;  ///< r0 in cells, finite and >= 0
  int hatch = 2;              ///< h_a, the largest allowed distance between lanes, >= 1
  bool flies = true;          ///< may fly over obstacles; otherwise only free cells are used
  SensingMetric metric = SensingMetric::Euclidean;
};

/// The four lane ends a serpentine may start from, in tie-break order.
enum class SweepCorner { TopLeft = 0, TopRight = 1, BottomLeft = 2, BottomRight = 3 };

/// True when the centres of a and b are at most r apart: Euclidean dr^2 + dc^2 <= r^2 (with a
/// 1e-9 relative slack so radii such as 1.41421356 written in decimal still reach the diagonal),
/// Chebyshev max(|dr|, |dc|) <= r. A negative r is never in range.
bool within_range(Cell a, Cell b, double r, SensingMetric m);

/// k = floor(r0): how many rows above and below a full-width lane it covers.
/// Throws InvalidArgument when r0 is negative or not finite.
int lane_reach(double sensing_radius);

/// ke: the robust reach of the file comment (rows a lane covers over at least three columns).
/// Throws InvalidArgument as lane_reach().
int robust_reach(const SweepParams& params);

/// The lane rows of `region` in sweep order for a top start (a bottom start uses the mirror
/// rows, see the file comment). Throws InvalidArgument for an empty region or bad params.
std::vector<int> lane_rows(const Region& region, const SweepParams& params);

/// The four lane-end start cells, indexed by SweepCorner: top-left and top-right on the first
/// lane of a top start, bottom-left and bottom-right on the first lane of a bottom start.
std::array<Cell, 4> start_corners(const Region& region, const SweepParams& params);

/// The full serpentine of `region` as a dense path (consecutive cells 4-adjacent), first cell
/// included, starting at the start corner closest (Manhattan) to `from`, ties broken in
/// SweepCorner order. Lanes run along rows over the whole width col_lo..col_hi; the robot turns
/// at the lane end and moves straight up or down to the next lane.
///
/// Flying: the path stays inside the region and every region cell is within r0 of it.
/// Not flying: the flying path's cells are the waypoints; obstacle waypoints and waypoints not
/// reachable over free cells from `from` (from the first free waypoint when `from` is not free)
/// are skipped, and consecutive kept waypoints are joined by a shortest free path, inside the
/// region when one exists there, else over the whole grid. Every reachable lane cell is visited,
/// so coverage holds for the cells within r0 of reachable lane cells; the path is empty when no
/// lane cell is reachable. Throws InvalidArgument when the region is empty or leaves the grid,
/// or the params are out of range.
std::vector<Cell> serpentine(const Grid& grid, const Region& region, const SweepParams& params, Cell from);

/// The serpentine from a given corner; reachability (not flying) is judged from `reach_from`
/// as in serpentine(). serpentine() is this with the corner chosen from `from`.
std::vector<Cell> serpentine_from_corner(const Grid& grid, const Region& region, const SweepParams& params,
                                         SweepCorner corner, Cell reach_from);

/// A dense path from `from` to `to`, `from` excluded, `to` included (empty when from == to).
/// Flying: L-shaped, rows first, then columns. Not flying: a shortest path over free cells
/// (neighbours tried N, S, W, E, so it is deterministic); empty when `to` is unreachable.
/// Throws InvalidArgument when either cell is outside the grid.
std::vector<Cell> travel(const Grid& grid, Cell from, Cell to, bool flies);

/// Index of the unvisited region whose nearest start corner is closest (Manhattan) to `from`;
/// ties go to the lower index; -1 when every region is visited. The corners are those of
/// start_corners(region, params). Throws InvalidArgument when visited.size() != regions.size().
int closest_region(const std::vector<Region>& regions, const std::vector<bool>& visited, Cell from,
                   const SweepParams& params);
/// The same with the rectangle's own corners as start corners (the lane ends when r0 < 1);
/// for r0 >= 1 pass the params to use the real lane ends.
int closest_region(const std::vector<Region>& regions, const std::vector<bool>& visited, Cell from);

/// Time bounds of the exchange (all in ticks).
struct SweepBounds {
  /// Lemma IV-3, per region: moves of the full serpentine times agile_step_ticks, the longest
  /// over the four start corners (they are equal when flying).
  std::vector<Tick> t_pe;
  /// Eq. 8: eq8_min_ratio(regions, h_a), i.e. max over regions of (width - 1 + h_a), 1 with no
  /// regions.
  int eq8_required_ratio = 0;
  /// heavy_step_ticks / agile_step_ticks.
  double eq8_actual_ratio = 0;
  /// eq8_actual_ratio >= eq8_required_ratio.
  bool eq8_holds = false;
  /// Lemma IV-5, conservative: rounds * sum over regions i of (t_transfer[i] + t_pe[i]).
  Tick t_total = 0;
  /// Per region: the longest travel to the start cell of any of its four serpentines from
  /// anywhere R0 may be when it heads there, times agile_step_ticks. The visiting order is
  /// decided online, so "anywhere" is agile_start and every cell of every other region (of the
  /// region itself when it is the only one, for the next round). Flying: Manhattan distance;
  /// not flying: shortest free path, sources R0 cannot reach ignored.
  std::vector<Tick> t_transfer;
};

/// Computes SweepBounds. Throws InvalidArgument when a step is < 1, rounds < 0, agile_start is
/// outside the grid, or a region/params are invalid as for serpentine().
SweepBounds sweep_bounds(const Grid& grid, const std::vector<Region>& regions, const SweepParams& params,
                         int agile_step_ticks, int heavy_step_ticks, Cell agile_start, int rounds = 2);

}  // namespace mitl
