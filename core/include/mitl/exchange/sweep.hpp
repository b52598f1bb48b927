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
/// Eq. 8 (scenario.hpp, eq8_paper_ratio()) with N_x = the region's width: the lanes run along
/// rows over all columns col_lo..col_hi, so the extent along a lane is the width, and between
/// two passes over one column on consecutive lanes R0 makes at most 2 (width - 1) + s <=
/// 2 N_x + h_a moves. The paper argues in the plane; on the grid a band is 2k + 1 rows (robustly
/// 2ke + 1) and a heavy robot moves whole cells at its step boundaries, so find_evasion()
/// decides detection exactly and exact_min_ratio() gives the smallest ratio it proves. Found
/// with them (a subset is in tests/unit/sweep_test.cpp): for r0 >= 1 and h_a < 2 r0 every open
/// region up to 12x12 (r0 in {1, 1.25, 1.5, sqrt 2, 2, 2.5, sqrt 5, 3}, both metrics) and
/// ~1500 random regions up to 10x10 with 10% obstacles (flying) are proven at every ratio from
/// some minimum up, and that minimum never exceeds the paper's ratio (the case study: 7
/// against 11; no gap above the minimum was ever found). Eq. 8 ignores obstacles: a ground
/// sweep's detours can make it fall short (case study W3 on the ground: 14 > 11). For r0 < 1 it is
/// not sufficient on the grid: a lane senses only its own row and one sidestep timed with R0's
/// pass escapes at any speed. For h_a >= 2 r0 the paper has no value, yet lanes are at most
/// 2k + 1 apart, so where consecutive bands still overlap a slow enough robot is found (r0 = 2,
/// h_a = 4: every ratio from 22 up on 10 columns).
#include <array>
#include <optional>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/model/grid.hpp"
#include "mitl/model/region.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// Ticks the agile robot waits next to a heavy robot for an answer before it gives up on it.
inline constexpr Tick kExchangeTimeout = 40;
/// Full sweeps of one region before the agile robot gives up on finding its robot.
inline constexpr int kMaxSweeps = 2;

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

/// Hop distances over free cells from `src` to every cell, indexed by Grid::index (-1:
/// unreachable or blocked; all -1 when `src` is blocked). Precondition: src is in the grid.
std::vector<int> free_distances(const Grid& grid, Cell src);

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
  /// Eq. 8 as published, per region: eq8_paper_ratio(region, r0, h_a), the heavy/agile step
  /// ratio it requires; +infinity when h_a >= 2 r0.
  std::vector<double> eq8_region_ratio;
  /// The largest of eq8_region_ratio (the widest region), 1 with no regions.
  double eq8_required_ratio = 1;
  /// eq8_paper_min_ratio(): the smallest integer ratio meeting it; 0 when impossible.
  long long eq8_min_ratio = 1;
  /// False when h_a >= 2 r0 (and a region exists): Eq. 8 cannot hold for any speed.
  bool eq8_possible = true;
  /// heavy_step_ticks / agile_step_ticks, heavy_step_ticks being the FASTEST heavy robot's.
  double eq8_actual_ratio = 0;
  /// eq8_paper_holds() at eq8_actual_ratio (false when impossible).
  bool eq8_holds = false;
  /// Lemma IV-5, the paper's bound: rounds * sum over regions i of (t_transfer[i] + t_pe[i]).
  /// It assumes one sweep per region and instant exchanges; see exchange_worst_case() for what
  /// the agile robot of agile_agent.cpp really does.
  Tick t_total = 0;
  /// Per region: the longest travel to the start cell of any of its four serpentines from
  /// anywhere R0 may be when it heads there, times agile_step_ticks. The visiting order is
  /// decided online, so "anywhere" is agile_start and every cell of every other region (of the
  /// region itself when it is the only one, for the next round). Flying: Manhattan distance;
  /// not flying: shortest free path, sources R0 cannot reach ignored.
  std::vector<Tick> t_transfer;
  /// Per region: the longest travel to any of its start cells from ANY cell R0 can occupy
  /// (flying: every grid cell; not flying: every free cell it can reach), times
  /// agile_step_ticks. R0 may turn to a region from anywhere: mid-travel, after a region
  /// was "served on the way", or inside the region itself for a re-sweep.
  std::vector<Tick> t_reach;
};

/// Computes SweepBounds; heavy_step_ticks should be the fastest heavy robot's step (the one
/// that can escape a sweep). Throws InvalidArgument when a step is < 1, rounds < 0, agile_start
/// is outside the grid, or a region/params are invalid as for serpentine().
SweepBounds sweep_bounds(const Grid& grid, const std::vector<Region>& regions, const SweepParams& params,
                         int agile_step_ticks, int heavy_step_ticks, Cell agile_start, int rounds = 2);

/// A worst-case bound, in ticks, on the last exchange event (collect, deliver, ack, replan) the
/// agile robot of agile_agent.cpp takes part in while it runs its procedure, whatever the
/// heavy robots do and whether or not Eq. 8 holds. R0 serves each region whose `owned` entry is
/// true at most once per round (rounds <= 2), each visit at most `max_sweeps` sweeps (travel
/// from anywhere, t_reach, plus the serpentine, t_pe) and at most `max_sweeps` exchange waits
/// of at most exchange_timeout + 1 ticks (a wait ends at a lost link, which starts the next
/// sweep or the next visit, or at the timeout); a message sent at its last decision is
/// recorded one tick later and the answer to a delivery one more: so
///     rounds * sum over owned i of max_sweeps * (t_reach[i] + t_pe[i] + exchange_timeout + 1) + 2.
/// Eq. 8 (or find_evasion()) decides whether the robot is FOUND within a sweep, not how long
/// the procedure takes. Not covered: a late resend of an exchange left unfinished (R0 gave up
/// on a robot, or an ack was lost) when that robot later comes within range of R0. Throws
/// InvalidArgument when owned.size() != bounds.t_pe.size(), max_sweeps < 1, the timeout < 0
/// or rounds < 0.
Tick exchange_worst_case(const SweepBounds& bounds, const std::vector<bool>& owned, int max_sweeps,
                         Tick exchange_timeout, int rounds = 2);

/// Outcome of the exact evasion check.
enum class Evasion {
  Detected,   ///< every heavy trajectory is linked with R0 at some tick of the sweep
  Escapes,    ///< some trajectory stays unlinked through a whole sweep
  Undecided,  ///< the work budget ran out first
};

/// find_evasion()'s answer; corner and phase name one escape when verdict == Escapes.
struct EvasionResult {
  Evasion verdict = Evasion::Detected;
  SweepCorner corner = SweepCorner::TopLeft;
  int phase = 0;  ///< the heavy robot's step boundaries are at ticks phase + m * heavy step of the sweep
  long long work = 0;  ///< work units spent (see kEvasionBudget)
};

/// Work units find_evasion() and exact_min_ratio() spend at most by default (one unit: one
/// 64-cell word of a row updated), about a second of CPU; regions of a few thousand cells fit
/// easily. Regions whose link masks would need more than 32 MiB are Undecided without trying.
inline constexpr long long kEvasionBudget = 400'000'000;

/// Exact evasion check, beyond the paper. Decides whether a heavy robot `heavy` (kind Heavy;
/// only its sensing radius matters), confined to the free cells of `region` and making at most
/// one 4-neighbour move per heavy_step_ticks at its own step boundaries, can stay unlinked
/// (linked() of world.hpp: R0 senses through obstacles, the heavy robot only with line of sight)
/// through a whole sweep from some start cell. The sweep is serpentine_from_corner(..., corner,
/// reach_from), R0 arriving on its first cell at tick 0 and moving one cell per
/// agile_step_ticks; it ends when R0 reaches the last cell. Every corner is tried and every
/// phase of the heavy robot's boundaries relative to the sweep start: both robots move only at
/// multiples of their steps (world.cpp) and a sweep starts on an agile boundary, so the phases
/// are the multiples of gcd(agile, heavy) below the heavy step (0..K-1 when the agile step is 1
/// and the heavy step K).
/// Method: a reachability search over (cell, tick). The set of cells where the robot can be at
/// tick t without ever having been linked starts as every free unlinked cell; at a heavy
/// boundary it grows by one 4-neighbour step (free region cells only), then loses the cells
/// linked with R0's cell at t. Detection is guaranteed iff the set is empty at the end, for
/// every corner and phase. A region without free cells is Detected; a sweep that is empty (a
/// ground robot reaching no lane cell) lets any robot escape. Undecided when the work exceeds
/// `budget` (see kEvasionBudget). Throws InvalidArgument when a step is < 1, `heavy` is not a
/// heavy robot or its radius is negative or not finite, reach_from is off the grid, or the
/// region/params are invalid.
EvasionResult find_evasion(const Grid& grid, const Region& region, const SweepParams& params, const RobotSpec& heavy,
                           int agile_step_ticks, int heavy_step_ticks, Cell reach_from,
                           long long budget = kEvasionBudget);

/// The smallest heavy/agile step ratio the exact check proves for one region.
struct ExactRatio {
  /// The smallest K such that find_evasion() (agile step 1, heavy step K') is Detected for
  /// every K' in [K, upper]; nullopt when `upper` itself is not proven. Above the paper's
  /// ratio only when that ratio is not enough (see exact_min_ratio()). Nothing guarantees that
  /// detection is monotone in K (a slower robot has other step boundaries, which a timed
  /// sidestep might fit), so the whole range is checked; no counterexample is known.
  std::optional<int> min_ratio;
  /// The top of the range: the paper's ratio or n, whichever is smaller, n being the cells of
  /// the longest of the four sweeps. Every K >= n has the verdict of n (the heavy robot then
  /// has at most one step boundary during a sweep, at a tick of its choice).
  int upper = 0;
  /// upper == n: min_ratio then holds for every larger ratio, the paper's included, and no
  /// min_ratio means that no speed suffices.
  bool unbounded = false;
  /// eq8_paper_min_ratio() for this region alone (nullopt when h_a >= 2 r0).
  std::optional<long long> paper;
  /// With `extend`: the smallest ratio above the paper's at which a robot escapes (detection
  /// is then not monotone in the ratio); nullopt when none was found.
  std::optional<int> escape_above;
  bool undecided = false;  ///< the budget ran out: min_ratio covers only what was decided
};

/// Computes ExactRatio with find_evasion(), scanning K = upper, upper - 1, ... down to the
/// first K that is not Detected. With `extend` and the paper's ratio below n, it goes on while
/// the budget lasts: when the paper's ratio is proven, with K = upper + 1 .. n (all proven
/// makes the range unbounded, an escape sets escape_above); when it is not, with K = n, n - 1,
/// ... down to the paper's, so min_ratio becomes the smallest ratio that suffices, above the
/// paper's. A spent budget leaves the range as it was. Throws as find_evasion().
ExactRatio exact_min_ratio(const Grid& grid, const Region& region, const SweepParams& params, const RobotSpec& heavy,
                           Cell reach_from, bool extend = true, long long budget = kEvasionBudget);

}  // namespace mitl
