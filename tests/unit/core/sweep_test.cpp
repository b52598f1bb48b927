// Tests of the agile robot's serpentine sweep and the Sec. IV-3 bounds (sweep.hpp).
#include "mitl/exchange/sweep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <filesystem>
#include <optional>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "mitl/base/error.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/world/world.hpp"

namespace mitl {
namespace {

constexpr SensingMetric kMetrics[] = {SensingMetric::Euclidean, SensingMetric::Chebyshev};
constexpr SweepCorner kCorners[] = {SweepCorner::TopLeft, SweepCorner::TopRight, SweepCorner::BottomLeft,
                                    SweepCorner::BottomRight};

Grid open_grid(int rows, int cols) { return Grid(rows, cols, std::vector<bool>(static_cast<std::size_t>(rows * cols), false)); }

bool dense(const std::vector<Cell>& p) {
  for (std::size_t i = 1; i < p.size(); ++i)
    if (manhattan(p[i - 1], p[i]) != 1) return false;
  return true;
}

/// The first cell of `reg` (free cells only when `only_free`) not within r0 of the path.
std::optional<Cell> uncovered(const Grid& g, const Region& reg, const std::vector<Cell>& path, const SweepParams& p,
                              bool only_free = false) {
  std::vector<bool> seen(static_cast<std::size_t>(g.size()), false);
  const int k = static_cast<int>(p.sensing_radius) + 1;
  for (const Cell& c : path)
    for (int dr = -k; dr <= k; ++dr)
      for (int dc = -k; dc <= k; ++dc) {
        const Cell n{c.row + dr, c.col + dc};
        if (g.in_bounds(n) && within_range(c, n, p.sensing_radius, p.metric)) seen[static_cast<std::size_t>(g.index(n))] = true;
      }
  for (int r = reg.row_lo; r <= reg.row_hi; ++r)
    for (int c = reg.col_lo; c <= reg.col_hi; ++c)
      if ((!only_free || g.is_free({r, c})) && !seen[static_cast<std::size_t>(g.index({r, c}))]) return Cell{r, c};
  return std::nullopt;
}

/// Fewest lanes by exhaustive search over row subsets, independent of the closed form: every row
/// within k of a lane, both edge rows within ke of one, consecutive lanes at most h apart.
int fewest_lanes_brute(int height, int k, int ke, int h) {
  int best = height + 1;
  for (unsigned mask = 1; mask < (1u << height); ++mask) {
    std::vector<int> lanes;
    for (int r = 0; r < height; ++r)
      if (mask & (1u << r)) lanes.push_back(r);
    bool ok = lanes.front() <= ke && lanes.back() >= height - 1 - ke;
    for (std::size_t i = 1; ok && i < lanes.size(); ++i) ok = lanes[i] - lanes[i - 1] <= h;
    for (int r = 0; ok && r < height; ++r)
      ok = std::any_of(lanes.begin(), lanes.end(), [&](int l) { return std::abs(l - r) <= k; });
    if (ok) best = std::min(best, static_cast<int>(lanes.size()));
  }
  return best;
}

/// Exact pursuit check: can SOME heavy trajectory inside `reg` (4-moves at least K ticks apart,
/// the first whenever it likes) stay out of R0's range for every tick of `path`? Tracks the set
/// of (cell, ticks since the last move, capped at K) states no sensing has ruled out.
bool can_escape(const Region& reg, const std::vector<Cell>& path, const SweepParams& p, int K) {
  const int h = reg.height(), w = reg.width();
  auto at = [&](int r, int c, int d) { return static_cast<std::size_t>(((r * w) + c) * (K + 1) + d); };
  auto seen = [&](std::size_t t, int r, int c) {
    return within_range(path[t], {reg.row_lo + r, reg.col_lo + c}, p.sensing_radius, p.metric);
  };
  std::vector<char> alive(static_cast<std::size_t>(h * w * (K + 1)), 0), next;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) alive[at(r, c, K)] = !seen(0, r, c);
  for (std::size_t t = 1; t < path.size(); ++t) {
    next.assign(alive.size(), 0);
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        for (int d = 0; d <= K; ++d) {
          if (!alive[at(r, c, d)]) continue;
          next[at(r, c, std::min(K, d + 1))] = 1;
          if (d + 1 < K) continue;
          const int nr[4] = {r - 1, r + 1, r, r}, nc[4] = {c, c, c - 1, c + 1};
          for (int q = 0; q < 4; ++q)
            if (nr[q] >= 0 && nr[q] < h && nc[q] >= 0 && nc[q] < w) next[at(nr[q], nc[q], 0)] = 1;
        }
    for (int r = 0; r < h; ++r)
      for (int c = 0; c < w; ++c)
        if (seen(t, r, c))
          for (int d = 0; d <= K; ++d) next[at(r, c, d)] = 0;
    alive.swap(next);
  }
  return std::find(alive.begin(), alive.end(), 1) != alive.end();
}

/// One random heavy robot against one full serpentine: starts on a random cell, may move at
/// ticks phase, phase+K, ...; `evasive` picks among moves out of R0's current range when it can.
bool random_robot_sensed(const Region& reg, const std::vector<Cell>& path, const SweepParams& p, int K, bool evasive,
                         std::mt19937& rng) {
  Cell h{std::uniform_int_distribution<int>(reg.row_lo, reg.row_hi)(rng),
         std::uniform_int_distribution<int>(reg.col_lo, reg.col_hi)(rng)};
  const int phase = std::uniform_int_distribution<int>(0, K - 1)(rng);
  for (std::size_t t = 0; t < path.size(); ++t) {
    if (t > 0 && static_cast<int>(t % static_cast<std::size_t>(K)) == phase) {
      std::vector<Cell> options{h};
      for (const Cell& n : {Cell{h.row - 1, h.col}, Cell{h.row + 1, h.col}, Cell{h.row, h.col - 1}, Cell{h.row, h.col + 1}})
        if (reg.contains(n)) options.push_back(n);
      std::vector<Cell> safe;
      if (evasive)
        for (const Cell& o : options)
          if (!within_range(path[t], o, p.sensing_radius, p.metric)) safe.push_back(o);
      const auto& pool = safe.empty() ? options : safe;
      h = pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)];
    }
    if (within_range(path[t], h, p.sensing_radius, p.metric)) return true;
  }
  return false;
}

/// Free cells reachable from `src` (independent flood fill for the no-fly checks).
std::vector<bool> reachable(const Grid& g, Cell src) {
  std::vector<bool> out(static_cast<std::size_t>(g.size()), false);
  if (!g.is_free(src)) return out;
  std::deque<Cell> q{src};
  out[static_cast<std::size_t>(g.index(src))] = true;
  while (!q.empty()) {
    const Cell c = q.front();
    q.pop_front();
    for (const Cell& n : g.free_neighbors(c))
      if (!out[static_cast<std::size_t>(g.index(n))]) {
        out[static_cast<std::size_t>(g.index(n))] = true;
        q.push_back(n);
      }
  }
  return out;
}

// The paper's map (shared/reference/case_study_1.json, ascii_map).
const char* const kPaperMap =
    "....................\n................#...\n#.............##..#.\n#......#...#........\n"
    ".....#..##..........\n#...#...............\n.........#..........\n....#.............#.\n"
    ".#..................\n.........#..........\n.......#........#..#\n.#...............#.#\n"
    "..#....#........#...\n.................###\n#..##...............\n......#.............\n"
    "............##......\n#........#..#......#\n#...................\n.........##......#..\n";

TEST(Sweep, WithinRange) {
  EXPECT_TRUE(within_range({3, 3}, {3, 3}, 0, SensingMetric::Euclidean));
  EXPECT_FALSE(within_range({0, 0}, {1, 1}, 1, SensingMetric::Euclidean));
  EXPECT_TRUE(within_range({0, 0}, {1, 1}, 1, SensingMetric::Chebyshev));
  EXPECT_TRUE(within_range({0, 0}, {1, 1}, 1.4142135623730951, SensingMetric::Euclidean));
  EXPECT_TRUE(within_range({0, 0}, {2, 1}, 2.23606797749979, SensingMetric::Euclidean));  // rounded sqrt(5)
  EXPECT_FALSE(within_range({0, 0}, {2, 1}, 2, SensingMetric::Euclidean));
  EXPECT_TRUE(within_range({0, 0}, {-2, 0}, 2, SensingMetric::Euclidean));
  EXPECT_TRUE(within_range({5, 5}, {3, 7}, 2, SensingMetric::Chebyshev));
  EXPECT_FALSE(within_range({0, 0}, {3, 0}, 2.5, SensingMetric::Chebyshev));
  EXPECT_FALSE(within_range({0, 0}, {0, 0}, -1, SensingMetric::Euclidean));
}

TEST(Sweep, LaneRowsAndReach) {
  const Region w1{"W1", 0, 9, 0, 9};
  EXPECT_EQ(lane_rows(w1, {2, 2, true, SensingMetric::Euclidean}), (std::vector<int>{1, 3, 5, 7, 9}));
  EXPECT_EQ(lane_rows(w1, {2, 2, true, SensingMetric::Chebyshev}), (std::vector<int>{2, 4, 6, 8}));
  // k = ke = 3, s = min(4, 7): two lanes, the second clamped inside the region.
  EXPECT_EQ(lane_rows(w1, {3, 4, true, SensingMetric::Chebyshev}), (std::vector<int>{3, 7}));
  EXPECT_EQ(lane_rows({"X", 4, 6, 0, 0}, {0.5, 3, true, SensingMetric::Euclidean}), (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(lane_rows({"X", 7, 7, 2, 5}, {3, 1, true, SensingMetric::Euclidean}), (std::vector<int>{7}));
  EXPECT_EQ(lane_rows({"X", 2, 6, 0, 3}, {3, 1, true, SensingMetric::Euclidean}), (std::vector<int>{4}));  // middle
  EXPECT_EQ(lane_rows(w1, {1e12, 2, true, SensingMetric::Euclidean}), (std::vector<int>{4}));
  EXPECT_EQ(start_corners(w1, {1e12, 2, true, SensingMetric::Chebyshev})[3], (Cell{5, 9}));  // mirror of row 4
  EXPECT_EQ(robust_reach({1, 1, true, SensingMetric::Euclidean}), 0);
  EXPECT_EQ(robust_reach({1.5, 1, true, SensingMetric::Euclidean}), 1);
  EXPECT_EQ(robust_reach({2, 1, true, SensingMetric::Euclidean}), 1);
  EXPECT_EQ(robust_reach({3, 1, true, SensingMetric::Euclidean}), 2);
  EXPECT_EQ(robust_reach({2, 1, true, SensingMetric::Chebyshev}), 2);
  EXPECT_EQ(robust_reach({0.5, 1, true, SensingMetric::Chebyshev}), 0);
  EXPECT_THROW(lane_rows(w1, {2, 0, true, SensingMetric::Euclidean}), InvalidArgument);
  EXPECT_THROW(lane_rows(w1, {-1, 2, true, SensingMetric::Euclidean}), InvalidArgument);
  EXPECT_THROW(lane_rows({"E", 3, 2, 0, 0}, {2, 2, true, SensingMetric::Euclidean}), InvalidArgument);
  EXPECT_THROW(serpentine(open_grid(5, 5), {"O", 0, 5, 0, 4}, {2, 2, true, SensingMetric::Euclidean}, {0, 0}),
               InvalidArgument);
}

TEST(Sweep, FlyingSerpentineIsDenseInsideCoveringAndMinimal) {
  std::mt19937 rng(20240611);
  const double radii[] = {1, 2, 3, 1.5, 2.5, 0.5};
  for (int iter = 0; iter < 1500; ++iter) {
    const int h = std::uniform_int_distribution<int>(1, 15)(rng);
    const int w = std::uniform_int_distribution<int>(1, 12)(rng);
    const SweepParams p{radii[iter % 6], 1 + iter % 4, true, kMetrics[(iter / 6) % 2]};
    // A region inside a larger grid with obstacles everywhere: flying ignores them.
    Grid g(h + 6, w + 6, std::vector<bool>(static_cast<std::size_t>((h + 6) * (w + 6)), true));
    const Region reg{"R", 3, 3 + h - 1, 2, 2 + w - 1};
    const std::vector<int> lanes = lane_rows(reg, p);
    for (std::size_t i = 1; i < lanes.size(); ++i) ASSERT_LE(lanes[i] - lanes[i - 1], p.hatch);
    if (h <= 12) {
      ASSERT_EQ(static_cast<int>(lanes.size()), fewest_lanes_brute(h, lane_reach(p.sensing_radius), robust_reach(p), p.hatch))
          << h << "x" << w << " r0=" << p.sensing_radius << " h=" << p.hatch;
    }
    std::size_t length = 0;
    for (SweepCorner corner : kCorners) {
      const auto path = serpentine_from_corner(g, reg, p, corner, {0, 0});
      SCOPED_TRACE(std::to_string(h) + "x" + std::to_string(w) + " r0=" + std::to_string(p.sensing_radius) +
                   " h=" + std::to_string(p.hatch) + " corner=" + std::to_string(static_cast<int>(corner)));
      ASSERT_FALSE(path.empty());
      ASSERT_TRUE(dense(path));
      ASSERT_TRUE(std::all_of(path.begin(), path.end(), [&](Cell c) { return reg.contains(c); }));
      const auto miss = uncovered(g, reg, path, p);
      ASSERT_FALSE(miss.has_value()) << "uncovered " << to_string(*miss);
      if (length == 0) length = path.size();
      ASSERT_EQ(path.size(), length) << "all four starts sweep equally long";
      // Moves: every lane crosses the width, turns add up to the distance between edge lanes.
      ASSERT_EQ(path.size() - 1, lanes.size() * static_cast<std::size_t>(w - 1) +
                                     static_cast<std::size_t>(lanes.back() - lanes.front()));
      ASSERT_EQ(path.front(), start_corners(reg, p)[static_cast<std::size_t>(corner)]);
    }
  }
}

TEST(Sweep, StartCornerChoiceAndDirection) {
  const Grid g = open_grid(20, 20);
  const SweepParams p{2, 2, true, SensingMetric::Euclidean};
  const Region sq{"S", 0, 8, 0, 8};  // lanes 1, 3, 5, 7; the mirror (bottom) lanes 7, 5, 3, 1
  const auto corners = start_corners(sq, p);
  EXPECT_EQ(corners[0], (Cell{1, 0}));
  EXPECT_EQ(corners[1], (Cell{1, 8}));
  EXPECT_EQ(corners[2], (Cell{7, 0}));
  EXPECT_EQ(corners[3], (Cell{7, 8}));
  EXPECT_EQ(serpentine(g, sq, p, {4, 4}).front(), (Cell{1, 0}));  // four-way tie: top-left
  EXPECT_EQ(serpentine(g, sq, p, {4, 8}).front(), (Cell{1, 8}));  // tie TR/BR: top-right
  EXPECT_EQ(serpentine(g, sq, p, {7, 4}).front(), (Cell{7, 0}));  // tie BL/BR: bottom-left
  EXPECT_EQ(serpentine(g, sq, p, {19, 19}).front(), (Cell{7, 8}));
  const auto tl = serpentine(g, sq, p, {0, 0});
  EXPECT_EQ(tl[1], (Cell{1, 1}));        // first lane runs toward the far side
  EXPECT_EQ(tl[9], (Cell{2, 8}));        // then turns down at the lane end
  EXPECT_EQ(tl.back(), (Cell{7, 0}));    // four lanes end back on the start side
  const auto br = serpentine(g, sq, p, {19, 19});
  EXPECT_EQ(br[1], (Cell{7, 7}));
  EXPECT_EQ(br.back(), (Cell{1, 8}));
  for (std::size_t i = 0; i < tl.size(); ++i) EXPECT_EQ(br[i], (Cell{8 - tl[i].row, 8 - tl[i].col}));
}

TEST(Sweep, Travel) {
  const Grid g = open_grid(5, 5);
  EXPECT_EQ(travel(g, {0, 0}, {2, 3}, true), (std::vector<Cell>{{1, 0}, {2, 0}, {2, 1}, {2, 2}, {2, 3}}));
  EXPECT_EQ(travel(g, {3, 4}, {1, 4}, true), (std::vector<Cell>{{2, 4}, {1, 4}}));
  EXPECT_TRUE(travel(g, {2, 2}, {2, 2}, true).empty());
  EXPECT_THROW(travel(g, {0, 0}, {5, 0}, true), InvalidArgument);
  // A wall with one gap: the ground path detours through it and never touches '#'.
  auto walled = Grid::from_ascii(".....\n####.\n.....\n.####\n.....\n");
  ASSERT_TRUE(walled.ok());
  const auto p = travel(*walled, {0, 0}, {4, 4}, false);
  ASSERT_EQ(p.size(), 16u);
  EXPECT_EQ(p.back(), (Cell{4, 4}));
  EXPECT_EQ(manhattan(p.front(), {0, 0}), 1);
  EXPECT_TRUE(dense(p));
  EXPECT_TRUE(std::all_of(p.begin(), p.end(), [&](Cell c) { return walled->is_free(c); }));
  EXPECT_EQ(travel(*walled, {0, 0}, {4, 4}, true).size(), 8u);  // flying ignores the walls
  auto sealed = Grid::from_ascii("...\n.##\n.#.\n");
  ASSERT_TRUE(sealed.ok());
  EXPECT_TRUE(travel(*sealed, {0, 0}, {2, 2}, false).empty());
}

TEST(Sweep, ClosestRegion) {
  const std::vector<Region> regs{{"W1", 0, 9, 0, 9}, {"W2", 0, 9, 10, 19}, {"W3", 10, 19, 10, 19}, {"W4", 10, 19, 0, 9}};
  const SweepParams p{2, 2, true, SensingMetric::Euclidean};
  EXPECT_EQ(closest_region(regs, {false, false, false, false}, {0, 4}, p), 0);
  // W2's (8,10) and W4's (11,9) are both 2 away: the lower index wins.
  EXPECT_EQ(closest_region(regs, {true, false, false, false}, {9, 9}, p), 1);
  EXPECT_EQ(closest_region(regs, {true, false, false, false}, {10, 5}, p), 3);
  EXPECT_EQ(closest_region(regs, {true, true, false, true}, {0, 0}, p), 2);
  EXPECT_EQ(closest_region(regs, {true, true, true, true}, {0, 0}, p), -1);
  // Rectangle corners: W2's (9,10) and W4's (10,9) tie at distance 1.
  EXPECT_EQ(closest_region(regs, {true, false, false, false}, {9, 9}), 1);
  EXPECT_EQ(closest_region(regs, {false, false, false, false}, {19, 12}), 2);
  EXPECT_THROW(closest_region(regs, {false}, {0, 0}), InvalidArgument);
}

TEST(Sweep, NoFlyDetoursStayFreeAndReachEveryReachableLaneCell) {
  std::mt19937 rng(7);
  for (int iter = 0; iter < 400; ++iter) {
    const int rows = std::uniform_int_distribution<int>(3, 18)(rng);
    const int cols = std::uniform_int_distribution<int>(3, 18)(rng);
    std::vector<bool> blocked(static_cast<std::size_t>(rows * cols));
    std::bernoulli_distribution obstacle(iter % 3 == 0 ? 0.1 : 0.3);
    for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = obstacle(rng);
    const Grid g(rows, cols, blocked);
    const int rlo = std::uniform_int_distribution<int>(0, rows - 1)(rng);
    const int clo = std::uniform_int_distribution<int>(0, cols - 1)(rng);
    const Region reg{"R", rlo, std::uniform_int_distribution<int>(rlo, rows - 1)(rng), clo,
                     std::uniform_int_distribution<int>(clo, cols - 1)(rng)};
    const SweepParams fly{static_cast<double>(1 + iter % 3), 1 + iter % 4, true, kMetrics[iter % 2]};
    SweepParams ground = fly;
    ground.flies = false;
    const Cell from{std::uniform_int_distribution<int>(0, rows - 1)(rng), std::uniform_int_distribution<int>(0, cols - 1)(rng)};
    if (!g.is_free(from)) continue;
    const auto path = serpentine(g, reg, ground, from);
    const auto lanes = serpentine(g, reg, fly, from);  // the waypoints, in sweep order
    const auto reach = reachable(g, from);
    SCOPED_TRACE("iter " + std::to_string(iter));
    ASSERT_TRUE(dense(path));
    ASSERT_TRUE(std::all_of(path.begin(), path.end(), [&](Cell c) { return g.is_free(c); }));
    ASSERT_TRUE(std::all_of(path.begin(), path.end(), [&](Cell c) { return reach[static_cast<std::size_t>(g.index(c))]; }));
    // The reachable waypoints appear in the path in sweep order.
    std::size_t k = 0;
    for (const Cell& w : lanes) {
      if (!reach[static_cast<std::size_t>(g.index(w))]) continue;
      while (k < path.size() && path[k] != w) ++k;
      ASSERT_LT(k, path.size()) << "lane cell " << to_string(w) << " missed";
    }
    if (!path.empty()) {
      const auto first = std::find_if(lanes.begin(), lanes.end(), [&](Cell c) { return reach[static_cast<std::size_t>(g.index(c))]; });
      EXPECT_EQ(path.front(), *first);
    }
  }
  // Without obstacles the ground sweep is the flying sweep.
  const Grid open = open_grid(12, 12);
  const Region reg{"R", 1, 10, 2, 9};
  EXPECT_EQ(serpentine(open, reg, {2, 2, false, SensingMetric::Euclidean}, {0, 0}),
            serpentine(open, reg, {2, 2, true, SensingMetric::Euclidean}, {0, 0}));
}

TEST(Sweep, PaperCaseStudyBounds) {
  // The loaded scenario when the file and loader are there, else the reference data embedded above.
  const std::string file = std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml";
  std::optional<Grid> grid;
  std::vector<Region> regs{{"W1", 0, 9, 0, 9}, {"W2", 0, 9, 10, 19}, {"W3", 10, 19, 10, 19}, {"W4", 10, 19, 0, 9}};
  SweepParams p{2, 2, true, SensingMetric::Euclidean};
  Cell start{0, 4};
  int heavy_step = 11;
  if (std::filesystem::exists(file)) {
    auto sc = load_scenario_file(file);
    ASSERT_TRUE(sc.ok()) << sc.error().message;
    const RobotSpec* r0 = sc->agile();
    ASSERT_NE(r0, nullptr);
    EXPECT_EQ(sc->grid.to_ascii(), Grid::from_ascii(kPaperMap)->to_ascii());
    grid = sc->grid;
    regs = sc->regions;
    p = {r0->sensing_radius, r0->hatch, r0->flies, sc->metric};
    start = r0->start;
    heavy_step = sc->robot("R1")->step_ticks;
    EXPECT_EQ(r0->step_ticks, 1);
  } else {
    grid = *Grid::from_ascii(kPaperMap);
  }
  ASSERT_EQ(regs.size(), 4u);
  ASSERT_EQ(p.metric, SensingMetric::Euclidean);
  // By hand, Euclidean r0 = 2 (k = 2, ke = 1), h_a = 2: lanes at offsets 1, 3, 5, 7, 9 of every
  // region, 5 lanes x 9 moves + 8 turn moves = 53 moves = t_pe. Start corners of W1 (1,0) (1,9)
  // (8,0) (8,9): the farthest source is W3's (19,19) -> (1,0), 18 + 19 = 37 = t_transfer; by
  // symmetry the same for W2 (from W4's (19,0)), W3 (from W1's (0,0)), W4 (from W2's (0,19));
  // agile_start (0,4) is at most 33 away. t_total = 2 rounds x 4 x (37 + 53) = 720 ticks.
  const SweepBounds b = sweep_bounds(*grid, regs, p, 1, heavy_step, start);
  // Eq. 8 as published: (2 N_x + h_a) / (2 r0 - h_a) = (20 + 2) / (4 - 2) = 11.
  EXPECT_DOUBLE_EQ(b.eq8_required_ratio, 11.0);
  EXPECT_EQ(b.eq8_region_ratio, (std::vector<double>{11, 11, 11, 11}));
  EXPECT_EQ(b.eq8_min_ratio, 11);
  EXPECT_EQ(eq8_paper_min_ratio(regs, p.sensing_radius, p.hatch), 11);
  EXPECT_TRUE(b.eq8_possible);
  EXPECT_DOUBLE_EQ(b.eq8_actual_ratio, 11.0);
  EXPECT_TRUE(b.eq8_holds);
  // From anywhere on the 20x20 grid: W1's start corners (1,0) (1,9) (8,0) (8,9), the farthest
  // grid corner (19,19) -> (1,0) is 18 + 19 = 37, as from W3 (the grid corner is W3's).
  EXPECT_EQ(b.t_reach, (std::vector<Tick>{37, 37, 37, 37}));
  EXPECT_EQ(b.t_pe, (std::vector<Tick>{53, 53, 53, 53}));
  EXPECT_EQ(b.t_transfer, (std::vector<Tick>{37, 37, 37, 37}));
  EXPECT_EQ(b.t_total, 720);
  // Chebyshev (the authors' video run): ke = k = 2, lanes 2, 4, 6, 8: 4 x 9 + 6 = 42 moves;
  // corners (2,0)... farthest 17 + 19 = 36; t_total = 2 x 4 x (36 + 42) = 624.
  const SweepBounds c = sweep_bounds(*grid, regs, {2, 2, true, SensingMetric::Chebyshev}, 1, 11, start);
  EXPECT_EQ(c.t_pe, (std::vector<Tick>{42, 42, 42, 42}));
  EXPECT_EQ(c.t_transfer, (std::vector<Tick>{36, 36, 36, 36}));
  EXPECT_EQ(c.t_total, 624);
  // Their video's 7 agile moves per heavy move violate Eq. 8; ticks scale every bound.
  const SweepBounds v = sweep_bounds(*grid, regs, p, 3, 21, start, 1);
  EXPECT_FALSE(v.eq8_holds);
  EXPECT_DOUBLE_EQ(v.eq8_actual_ratio, 7.0);
  EXPECT_EQ(v.t_total, 3 * 4 * (37 + 53));
  // On the ground R0 skips lane cells on obstacles and detours around them; a blocked corner
  // moves a start cell (W4's (18,0) -> (18,1)), so a transfer can even get shorter.
  SweepParams ground = p;
  ground.flies = false;
  const SweepBounds gb = sweep_bounds(*grid, regs, ground, 1, 11, start);
  Tick sum = 0;
  for (std::size_t i = 0; i < 4; ++i) {
    sum += gb.t_pe[i] + gb.t_transfer[i];
    EXPECT_GE(gb.t_transfer[i], 30);
    RecordProperty("ground_t_pe_" + regs[i].name, std::to_string(gb.t_pe[i]));
    RecordProperty("ground_t_transfer_" + regs[i].name, std::to_string(gb.t_transfer[i]));
  }
  RecordProperty("ground_t_total", std::to_string(gb.t_total));
  EXPECT_EQ(gb.t_total, 2 * sum);
  EXPECT_THROW(sweep_bounds(*grid, regs, p, 0, 11, start), InvalidArgument);
  EXPECT_THROW(sweep_bounds(*grid, regs, p, 1, 11, {20, 0}), InvalidArgument);
}

TEST(Sweep, Eq8MakesEscapeImpossibleWhenBandsOverlap) {
  // Exact, for a heavy robot freer than the world's (it may move whenever its last move is K
  // ticks old, not only at its step boundaries): for h_a < 2 r0 (integer r0) no trajectory
  // escapes a full serpentine at the paper's K.
  for (int r0 = 1; r0 <= 3; ++r0)
    for (int hatch = 1; hatch <= 2 * r0 - 1; ++hatch)
      for (SensingMetric m : kMetrics)
        for (int h = 1; h <= 12; ++h)
          for (int w = 1; w <= 12; ++w) {
            const Grid g = open_grid(h, w);
            const Region reg{"R", 0, h - 1, 0, w - 1};
            const SweepParams p{static_cast<double>(r0), hatch, true, m};
            const int K = static_cast<int>(eq8_paper_min_ratio({reg}, p.sensing_radius, hatch).value());
            // The other three starts are mirror images of these two on a symmetric rectangle.
            for (SweepCorner corner : {SweepCorner::TopLeft, SweepCorner::TopRight})
              ASSERT_FALSE(can_escape(reg, serpentine_from_corner(g, reg, p, corner, {0, 0}), p, K))
                  << h << "x" << w << " r0=" << r0 << " h_a=" << hatch << " metric=" << static_cast<int>(m);
          }
}

TEST(Sweep, EscapesWhenTheConditionFails) {
  const Grid g = open_grid(10, 10);
  const Region reg{"W", 0, 9, 0, 9};
  const SweepParams p{2, 2, true, SensingMetric::Euclidean};
  const auto path = serpentine(g, reg, p, {0, 0});
  EXPECT_FALSE(can_escape(reg, path, p, 11));
  EXPECT_TRUE(can_escape(reg, path, p, 1));  // as fast as R0
  EXPECT_TRUE(can_escape(reg, path, p, 5));
  // h_a = 2 r0: the bands overlap too little. The old reading of Eq. 8 (width - 1 + h_a = 13)
  // was met, yet a heavy robot escapes; the paper's Eq. 8 says no speed suffices.
  const SweepParams wide{2, 4, true, SensingMetric::Chebyshev};
  EXPECT_TRUE(can_escape(reg, serpentine(g, reg, wide, {0, 0}), wide, 13));
  EXPECT_FALSE(eq8_paper_min_ratio({reg}, 2, 4).has_value());
  // Lanes inset by floor(r0) under Euclidean sensing: the edge row is touched in one column
  // only, and one timed sideways move slips past (why the edge lanes use the robust reach).
  std::vector<Cell> inset;
  for (int lane : {2, 4, 6, 8}) {
    const bool rightward = lane % 4 == 2;
    if (!inset.empty()) inset.push_back({lane - 1, inset.back().col});  // the turn
    for (int i = 0; i < 10; ++i) inset.push_back({lane, rightward ? i : 9 - i});
  }
  ASSERT_TRUE(dense(inset));
  EXPECT_TRUE(can_escape(reg, inset, p, 1000));
}

TEST(Sweep, RandomHeavyRobotIsSensedAtEq8Speed) {
  std::mt19937 rng(99);
  int fast_misses = 0;
  for (int seed = 0; seed < 3000; ++seed) {
    const int h = 2 + seed % 11;
    const int w = 2 + (seed / 11) % 11;
    const SweepParams p{2, 2, true, kMetrics[seed % 2]};
    const Grid g = open_grid(h, w);
    const Region reg{"R", 0, h - 1, 0, w - 1};
    const auto path = serpentine_from_corner(g, reg, p, kCorners[seed % 4], {0, 0});
    const int K = static_cast<int>(eq8_paper_min_ratio({reg}, p.sensing_radius, p.hatch).value());
    ASSERT_TRUE(random_robot_sensed(reg, path, p, K, seed % 3 != 0, rng)) << "seed " << seed;
    // Same sweep, a heavy robot moving every agile tick: it gets away now and then.
    if (!random_robot_sensed(reg, path, p, 1, true, rng)) ++fast_misses;
  }
  EXPECT_GT(fast_misses, 0);
  RecordProperty("fast_misses_of_3000", std::to_string(fast_misses));
}

/// Reference for find_evasion(), written for clarity: world ticks (no gcd reduction), a set of
/// cells per (corner, phase), linked() straight from world.hpp. Phases are those a sweep that
/// starts on an agile boundary can see: multiples of gcd(a, h).
bool reference_escapes(const Grid& g, const Region& reg, const SweepParams& p, const RobotSpec& heavy, int a, int h,
                       Cell reach_from) {
  RobotSpec agile;
  agile.kind = RobotKind::Agile;
  agile.sensing_radius = p.sensing_radius;
  const std::vector<Cell> free = reg.free_cells(g);
  if (free.empty()) return false;
  const int step = std::gcd(a, h);
  for (SweepCorner corner : kCorners) {
    const auto path = serpentine_from_corner(g, reg, p, corner, reach_from);
    if (path.empty()) return true;
    for (int phase = 0; phase < h; phase += step) {
      std::set<Cell> s;
      auto unlinked = [&](Cell c, long t) {
        return !linked(g, agile, path[static_cast<std::size_t>(t / a)], heavy, c, p.metric);
      };
      for (const Cell& c : free)
        if (unlinked(c, 0)) s.insert(c);
      const long end = static_cast<long>(path.size() - 1) * a;
      for (long t = 1; t <= end; ++t) {
        std::set<Cell> next;
        for (const Cell& c : s) {
          next.insert(c);
          if (t % h != phase) continue;
          for (const Cell& n : {Cell{c.row - 1, c.col}, Cell{c.row + 1, c.col}, Cell{c.row, c.col - 1}, Cell{c.row, c.col + 1}})
            if (reg.contains(n) && g.is_free(n)) next.insert(n);
        }
        s.clear();
        for (const Cell& c : next)
          if (unlinked(c, t)) s.insert(c);
      }
      if (!s.empty()) return true;
    }
  }
  return false;
}

std::string ascii(const Grid& g) {
  std::string out;
  for (const std::string& row : g.to_ascii()) out += row + "\n";
  return out;
}

RobotSpec heavy_robot(double radius) {
  RobotSpec r;
  r.name = "H";
  r.kind = RobotKind::Heavy;
  r.sensing_radius = radius;
  return r;
}

TEST(Sweep, Eq8AsPublished) {
  // (2 N_x + h_a) / (2 r0 - h_a), N_x the width: the lanes run along rows over all columns.
  const Region paper{"W", 0, 9, 0, 9};
  EXPECT_DOUBLE_EQ(eq8_paper_ratio(paper, 2, 2), 11.0);
  EXPECT_EQ(eq8_paper_min_ratio({paper}, 2, 2), 11);
  const Region seven{"S", 0, 3, 0, 6};
  EXPECT_DOUBLE_EQ(eq8_paper_ratio(seven, 1, 1), 15.0);  // (14 + 1) / (2 - 1)
  EXPECT_EQ(eq8_paper_min_ratio({seven}, 1, 1), 15);
  // The height does not enter; the widest region decides; ratios round up.
  EXPECT_DOUBLE_EQ(eq8_paper_ratio({"T", 0, 0, 0, 9}, 2, 2), 11.0);
  EXPECT_EQ(eq8_paper_min_ratio({paper, {"B", 0, 4, 10, 29}}, 2, 2), 21);  // (40 + 2) / 2
  EXPECT_EQ(eq8_paper_min_ratio({paper}, 3, 1), 5);                         // 21 / 5 = 4.2
  EXPECT_EQ(eq8_paper_min_ratio({paper}, 1.5, 2), 22);                      // 22 / 1
  // A decimal radius gets the ratio it stands for: 22 / 2.2 is 10, not 10.000000000000002.
  EXPECT_EQ(eq8_paper_min_ratio({paper}, 2.1, 2), 10);
  EXPECT_EQ(eq8_paper_min_ratio({}, 2, 2), 1);
  // h_a >= 2 r0: the bands do not overlap, no speed suffices.
  EXPECT_TRUE(std::isinf(eq8_paper_ratio(paper, 2, 4)));
  EXPECT_FALSE(eq8_paper_min_ratio({paper}, 2, 4).has_value());
  EXPECT_FALSE(eq8_paper_min_ratio({paper}, 1, 3).has_value());
  EXPECT_FALSE(eq8_paper_holds({paper}, 2, 4, 1e9));
  EXPECT_TRUE(eq8_paper_holds({paper}, 2, 2, 11));
  EXPECT_FALSE(eq8_paper_holds({paper}, 2, 2, 10.99));
  EXPECT_TRUE(eq8_paper_holds({paper}, 3, 1, 4.2));  // a fractional ratio can meet it
  EXPECT_THROW((void)eq8_paper_ratio(paper, 2, 0), InvalidArgument);
  EXPECT_THROW((void)eq8_paper_ratio(paper, -1, 1), InvalidArgument);

  const Grid g = open_grid(10, 10);
  const SweepBounds impossible = sweep_bounds(g, {paper}, {2, 4, true, SensingMetric::Euclidean}, 1, 1000, {0, 0});
  EXPECT_FALSE(impossible.eq8_possible);
  EXPECT_FALSE(impossible.eq8_holds);
  EXPECT_EQ(impossible.eq8_min_ratio, 0);
  EXPECT_TRUE(std::isinf(impossible.eq8_required_ratio));
}

TEST(Sweep, EvasionCheckMatchesReference) {
  std::mt19937 rng(7);
  int escapes = 0, detected = 0;
  for (int iter = 0; iter < 300; ++iter) {
    const int h = 1 + static_cast<int>(rng() % 6), w = 1 + static_cast<int>(rng() % 7);
    std::vector<bool> blocked(static_cast<std::size_t>((h + 2) * (w + 2)), false);
    for (auto&& b : blocked) b = rng() % 100 < 12;
    const Grid g(h + 2, w + 2, blocked);
    const Region reg{"R", 1, h, 1, w};
    const SweepParams p{std::array<double, 5>{1, 1.5, 2, 2.5, 3}[rng() % 5], 1 + static_cast<int>(rng() % 3),
                        rng() % 4 != 0, kMetrics[rng() % 2]};
    const RobotSpec heavy = heavy_robot(static_cast<double>(rng() % 4));
    const int a = 1 + static_cast<int>(rng() % 3), k = 1 + static_cast<int>(rng() % 9);
    Cell from{static_cast<int>(rng() % static_cast<unsigned>(h + 2)), static_cast<int>(rng() % static_cast<unsigned>(w + 2))};
    if (!p.flies && !g.is_free(from)) continue;
    const bool ref = reference_escapes(g, reg, p, heavy, a, k, from);
    const EvasionResult got = find_evasion(g, reg, p, heavy, a, k, from);
    ASSERT_NE(got.verdict, Evasion::Undecided);
    ASSERT_EQ(got.verdict == Evasion::Escapes, ref)
        << "iter " << iter << ": " << h << "x" << w << " r0=" << p.sensing_radius << " h_a=" << p.hatch
        << " flies=" << p.flies << " heavy r=" << heavy.sensing_radius << " a=" << a << " K=" << k << " from "
        << to_string(from) << "\n"
        << ascii(g);
    (ref ? escapes : detected) += 1;
  }
  EXPECT_GT(escapes, 20);
  EXPECT_GT(detected, 20);
  // The world's heavy robot moves only at its step boundaries; the one of can_escape() may move
  // whenever its last move is K ticks old, so it escapes whenever ours does.
  for (int h = 2; h <= 8; ++h)
    for (int w = 2; w <= 8; ++w)
      for (int k = 1; k <= 8; ++k) {
        const Grid g = open_grid(h, w);
        const Region reg{"R", 0, h - 1, 0, w - 1};
        const SweepParams p{1, 1, true, SensingMetric::Euclidean};
        if (find_evasion(g, reg, p, heavy_robot(0), 1, k, {0, 0}).verdict == Evasion::Escapes)
          for (SweepCorner c : kCorners)
            if (!can_escape(reg, serpentine_from_corner(g, reg, p, c, {0, 0}), p, k)) ADD_FAILURE() << h << "x" << w << " K=" << k;
      }
  EXPECT_THROW((void)find_evasion(open_grid(3, 3), {"R", 0, 2, 0, 2}, {1, 1, true, SensingMetric::Euclidean},
                                  RobotSpec{}, 1, 0, {0, 0}),
               InvalidArgument);
}

TEST(Sweep, EvasionCheckOnThePaperCaseStudy) {
  const Grid g = *Grid::from_ascii(kPaperMap);
  const std::vector<Region> regs{{"W1", 0, 9, 0, 9}, {"W2", 0, 9, 10, 19}, {"W3", 10, 19, 10, 19}, {"W4", 10, 19, 0, 9}};
  const SweepParams p{2, 2, true, SensingMetric::Euclidean};
  const RobotSpec heavy = heavy_robot(1);
  for (const Region& reg : regs) {
    SCOPED_TRACE(reg.name);
    // At the paper's speed no heavy robot escapes, from any corner, at any phase.
    EXPECT_EQ(find_evasion(g, reg, p, heavy, 1, 11, {0, 4}).verdict, Evasion::Detected);
    // As fast as R0 it gets away.
    const EvasionResult fast = find_evasion(g, reg, p, heavy, 1, 1, {0, 4});
    EXPECT_EQ(fast.verdict, Evasion::Escapes);
    const ExactRatio e = exact_min_ratio(g, reg, p, heavy, {0, 4});
    EXPECT_EQ(e.paper, 11);
    // Checked past the paper's ratio up to the sweep's 54 cells: every ratio from min_ratio up.
    EXPECT_TRUE(e.unbounded);
    EXPECT_EQ(e.upper, 54);
    EXPECT_FALSE(e.escape_above.has_value());
    ASSERT_TRUE(e.min_ratio.has_value());
    EXPECT_LE(*e.min_ratio, 11);
    EXPECT_EQ(find_evasion(g, reg, p, heavy, 1, *e.min_ratio - 1, {0, 4}).verdict, Evasion::Escapes);
    RecordProperty("exact_min_ratio_" + reg.name, std::to_string(*e.min_ratio));
  }
  // On the ground R0 detours around obstacles and the paper's ratio can fall short: in W3 a
  // heavy robot escapes at 11; every ratio from 14 up is proven.
  SweepParams ground = p;
  ground.flies = false;
  EXPECT_EQ(find_evasion(g, regs[2], ground, heavy, 1, 11, {0, 4}).verdict, Evasion::Escapes);
  const ExactRatio w3 = exact_min_ratio(g, regs[2], ground, heavy, {0, 4});
  EXPECT_EQ(w3.min_ratio, 14);
  EXPECT_TRUE(w3.unbounded);
  EXPECT_EQ(exact_min_ratio(g, regs[2], ground, heavy, {0, 4}, false).min_ratio, std::nullopt);
  // Scaled steps are the same problem: agile 3 ticks, heavy 33 ticks.
  EXPECT_EQ(find_evasion(g, regs[0], p, heavy, 3, 33, {0, 4}).verdict, Evasion::Detected);
  // The authors' video run: 7 agile moves per heavy move.
  EXPECT_EQ(find_evasion(g, regs[0], p, heavy, 3, 21, {0, 4}).verdict,
            find_evasion(g, regs[0], p, heavy, 1, 7, {0, 4}).verdict);
  // A tiny budget is reported, not guessed.
  EXPECT_EQ(find_evasion(g, regs[0], p, heavy, 1, 11, {0, 4}, 10).verdict, Evasion::Undecided);
  EXPECT_TRUE(exact_min_ratio(g, regs[0], p, heavy, {0, 4}, true, 10).undecided);
}

TEST(Sweep, ExactMinimumIsAtMostThePapersRatio) {
  // The paper's Eq. 8 is a sufficient condition; on the grid it stays sufficient for r0 >= 1:
  // the exact check proves a ratio <= the paper's for every open region up to 10x10, both
  // metrics, integer and fractional radii, every hatch with h_a < 2 r0.
  int cases = 0;
  for (SensingMetric m : kMetrics)
    for (double r0 : {1.0, 1.5, std::sqrt(2.0), 2.0, 2.5, 3.0})
      for (int hatch = 1; hatch < 2 * r0; ++hatch)
        for (int h = 1; h <= 10; h += 3)
          for (int w = 1; w <= 10; ++w) {
            const Grid g = open_grid(h, w);
            const Region reg{"R", 0, h - 1, 0, w - 1};
            const SweepParams p{r0, hatch, true, m};
            const ExactRatio e = exact_min_ratio(g, reg, p, heavy_robot(1), {0, 0}, false);
            ASSERT_FALSE(e.undecided);
            ASSERT_TRUE(e.min_ratio.has_value()) << h << "x" << w << " r0=" << r0 << " h_a=" << hatch;
            ASSERT_LE(*e.min_ratio, e.paper.value());
            ++cases;
          }
  RecordProperty("cases", std::to_string(cases));
  // r0 < 1: a lane senses its own row only, and one sidestep timed with R0's pass escapes
  // whatever the speed, although Eq. 8 asks only for 4 * width + 2.
  const Grid g = open_grid(10, 10);
  const ExactRatio small =
      exact_min_ratio(g, {"R", 0, 9, 0, 9}, {0.75, 1, true, SensingMetric::Euclidean}, heavy_robot(0), {0, 0}, false);
  EXPECT_EQ(small.paper, 42);
  EXPECT_EQ(small.upper, 42);
  EXPECT_FALSE(small.min_ratio.has_value());
  for (int k : {42, 100, 1000})
    EXPECT_EQ(find_evasion(g, {"R", 0, 9, 0, 9}, {0.75, 1, true, SensingMetric::Euclidean}, heavy_robot(0), 1, k, {0, 0}).verdict,
              Evasion::Escapes);
  // h_a >= 2 r0: impossible for the paper, yet on the grid a slow enough heavy robot is found
  // (r0 = 2, h_a = 4: lanes 2k + 1 = 5 rows apart never leave a row between two bands).
  const ExactRatio wide =
      exact_min_ratio(g, {"R", 0, 9, 0, 9}, {2, 4, true, SensingMetric::Euclidean}, heavy_robot(1), {0, 0});
  EXPECT_FALSE(wide.paper.has_value());
  EXPECT_TRUE(wide.unbounded);
  ASSERT_TRUE(wide.min_ratio.has_value());
  RecordProperty("wide_hatch_min_ratio", std::to_string(*wide.min_ratio));
}

TEST(Sweep, ExchangeWorstCase) {
  SweepBounds b;
  b.t_pe = {53, 53, 10};
  b.t_reach = {37, 37, 5};
  // Two rounds x (2 sweeps x (37 + 53 + 41)) for each owned region, + 2 for the last answers.
  EXPECT_EQ(exchange_worst_case(b, {true, true, false}, 2, 40), 2 * 2 * 2 * (37 + 53 + 41) + 2);
  EXPECT_EQ(exchange_worst_case(b, {false, false, false}, 2, 40), 2);
  EXPECT_EQ(exchange_worst_case(b, {true, false, false}, 1, 0, 1), 37 + 53 + 1 + 2);
  EXPECT_THROW((void)exchange_worst_case(b, {true}, 2, 40), InvalidArgument);
  EXPECT_THROW((void)exchange_worst_case(b, {true, true, true}, 0, 40), InvalidArgument);
  EXPECT_THROW((void)exchange_worst_case(b, {true, true, true}, 2, -1), InvalidArgument);
}

}  // namespace
}  // namespace mitl
