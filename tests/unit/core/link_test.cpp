// Tests of the sensing / link predicate (core/src/link.cpp): metrics at the boundary, the
// supercover line of sight of heavy robots, and the agile robot's unobstructed view.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "mitl/world/world.hpp"

namespace {

using mitl::Cell;
using mitl::Grid;
using mitl::linked;
using mitl::RobotKind;
using mitl::RobotSpec;
using mitl::senses;
using mitl::SensingMetric;

Grid grid_of(const std::string& ascii) { return Grid::from_ascii(ascii).value(); }

RobotSpec robot(RobotKind kind, double radius) {
  RobotSpec r;
  r.name = kind == RobotKind::Heavy ? "R1" : "R0";
  r.kind = kind;
  r.sensing_radius = radius;
  return r;
}

const RobotSpec kHeavy1 = robot(RobotKind::Heavy, 1);

TEST(Link, EuclideanAndChebyshevDifferAtTheBoundary) {
  const Grid g = grid_of("....\n....\n....\n");
  const RobotSpec r1 = robot(RobotKind::Heavy, 1);
  const RobotSpec r2 = robot(RobotKind::Heavy, 2);
  // Diagonal neighbour: distance sqrt(2) > 1, but Chebyshev distance 1.
  EXPECT_FALSE(senses(g, r1, {0, 0}, {1, 1}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(g, r1, {0, 0}, {1, 1}, SensingMetric::Chebyshev));
  // Exactly on the circle counts.
  EXPECT_TRUE(senses(g, r2, {0, 0}, {2, 0}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(g, r2, {0, 0}, {0, 2}, SensingMetric::Chebyshev));
  // (2,1): sqrt(5) > 2, Chebyshev 2.
  EXPECT_FALSE(senses(g, r2, {0, 0}, {2, 1}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(g, r2, {0, 0}, {2, 1}, SensingMetric::Chebyshev));
  EXPECT_FALSE(senses(g, r2, {0, 0}, {0, 3}, SensingMetric::Chebyshev));
}

TEST(Link, EuclideanBoundaryIsExact) {
  // sqrt(41) rounds to a double whose exact square is just below 41, although the rounded
  // product r * r is 41: the cell at offset (5,4) is out of range.
  const double r = std::sqrt(41.0);
  ASSERT_GE(r * r, 41.0);
  Grid g(8, 8, std::vector<bool>(64, false));
  EXPECT_FALSE(senses(g, robot(RobotKind::Agile, r), {0, 0}, {5, 4}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(g, robot(RobotKind::Agile, std::nextafter(r, 10.0)), {0, 0}, {5, 4}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(g, robot(RobotKind::Agile, 1.5), {0, 0}, {1, 1}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(g, robot(RobotKind::Agile, 0), {3, 3}, {3, 3}, SensingMetric::Euclidean));
  EXPECT_FALSE(senses(g, robot(RobotKind::Agile, 0), {3, 3}, {3, 4}, SensingMetric::Euclidean));
}

TEST(Link, ObstacleBlocksHeavyButNotAgile) {
  const Grid g = grid_of(".#.\n...\n");
  const RobotSpec heavy = robot(RobotKind::Heavy, 2);
  const RobotSpec agile = robot(RobotKind::Agile, 2);
  EXPECT_FALSE(senses(g, heavy, {0, 0}, {0, 2}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(g, agile, {0, 0}, {0, 2}, SensingMetric::Euclidean));
  // Either one sensing the other is enough for a link.
  EXPECT_TRUE(linked(g, heavy, {0, 0}, agile, {0, 2}, SensingMetric::Euclidean));
  RobotSpec other = heavy;
  other.name = "R2";
  EXPECT_FALSE(linked(g, heavy, {0, 0}, other, {0, 2}, SensingMetric::Euclidean));
  // The row below is clear.
  EXPECT_TRUE(senses(g, heavy, {1, 0}, {1, 2}, SensingMetric::Euclidean));
}

TEST(Link, CornerTouchingRayIsBlocked) {
  // (0,0) -> (1,1) passes exactly through the corner shared by (0,1) and (1,0).
  EXPECT_FALSE(senses(grid_of(".#\n..\n"), kHeavy1, {0, 0}, {1, 1}, SensingMetric::Chebyshev));
  EXPECT_FALSE(senses(grid_of("..\n#.\n"), kHeavy1, {0, 0}, {1, 1}, SensingMetric::Chebyshev));
  EXPECT_TRUE(senses(grid_of("..\n..\n"), kHeavy1, {0, 0}, {1, 1}, SensingMetric::Chebyshev));
  // (0,0) -> (2,2) passes through two corners; (1,2) touches the second one.
  const RobotSpec far = robot(RobotKind::Heavy, 3);
  EXPECT_FALSE(senses(grid_of("...\n..#\n...\n"), far, {0, 0}, {2, 2}, SensingMetric::Euclidean));
  // (0,0) -> (1,2) crosses row 1 mid-edge: (0,1) and (1,1) are touched, (1,0) and (0,2) not.
  EXPECT_FALSE(senses(grid_of(".#.\n...\n"), far, {0, 0}, {1, 2}, SensingMetric::Euclidean));
  EXPECT_FALSE(senses(grid_of("...\n.#.\n"), far, {0, 0}, {1, 2}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(grid_of("...\n#..\n"), far, {0, 0}, {1, 2}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(grid_of("..#\n...\n"), far, {0, 0}, {1, 2}, SensingMetric::Euclidean));
}

TEST(Link, AdjacentCellsAreAlwaysVisible) {
  // Surrounded by obstacles, 4-neighbours still see each other: the segment stays inside the
  // two end cells.
  const Grid g = grid_of("###\n#..\n#.#\n");
  EXPECT_TRUE(senses(g, kHeavy1, {1, 1}, {1, 2}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(g, kHeavy1, {1, 1}, {2, 1}, SensingMetric::Euclidean));
  EXPECT_TRUE(senses(g, kHeavy1, {1, 1}, {1, 1}, SensingMetric::Euclidean));
  // An end cell being an obstacle does not block either (a robot may stand next to one).
  EXPECT_TRUE(senses(g, kHeavy1, {1, 1}, {0, 1}, SensingMetric::Euclidean));
}

// An independent line-of-sight oracle: Liang-Barsky clipping of the segment against each cell
// square in exact rational arithmetic (doubled coordinates keep everything integral).
struct Frac {
  std::int64_t n, d;  // d > 0
};
bool less(Frac a, Frac b) { return a.n * b.d < b.n * a.d; }

bool clip_hits(Cell a, Cell b, Cell c) {
  const std::int64_t p0[2] = {2 * a.row + 1, 2 * a.col + 1};
  const std::int64_t dir[2] = {2 * (b.row - a.row), 2 * (b.col - a.col)};
  const std::int64_t lo[2] = {2 * c.row, 2 * c.col}, hi[2] = {2 * c.row + 2, 2 * c.col + 2};
  Frac s_lo{0, 1}, s_hi{1, 1};
  for (int k = 0; k < 2; ++k) {
    if (dir[k] == 0) {
      if (p0[k] < lo[k] || p0[k] > hi[k]) return false;
      continue;
    }
    Frac s1{lo[k] - p0[k], dir[k]}, s2{hi[k] - p0[k], dir[k]};
    if (dir[k] < 0) {
      s1 = {-s1.n, -s1.d};
      s2 = {-s2.n, -s2.d};
      std::swap(s1, s2);
    }
    if (less(s_lo, s1)) s_lo = s1;
    if (less(s2, s_hi)) s_hi = s2;
  }
  return !less(s_hi, s_lo);
}

bool oracle_sight(const Grid& g, Cell a, Cell b) {
  for (int r = 0; r < g.rows(); ++r)
    for (int c = 0; c < g.cols(); ++c) {
      const Cell x{r, c};
      if (x == a || x == b || g.is_free(x)) continue;
      if (clip_hits(a, b, x)) return false;
    }
  return true;
}

TEST(Link, LineOfSightMatchesAnExactOracleAndIsSymmetric) {
  std::mt19937 rng(12345);
  const RobotSpec heavy = robot(RobotKind::Heavy, 100);
  RobotSpec heavy2 = robot(RobotKind::Heavy, 2.5);
  heavy2.name = "R2";
  const RobotSpec agile = robot(RobotKind::Agile, 3);
  int blocked = 0, clear = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const int rows = 7, cols = 9;
    std::vector<bool> cells(rows * cols);
    for (std::size_t i = 0; i < cells.size(); ++i) cells[i] = rng() % 10 < 3;
    const Grid g(rows, cols, cells);
    for (int i = 0; i < g.size(); ++i) {
      for (int j = 0; j < g.size(); ++j) {
        const Cell a = g.cell(i), b = g.cell(j);
        const bool s = senses(g, heavy, a, b, SensingMetric::Euclidean);
        ASSERT_EQ(s, oracle_sight(g, a, b)) << mitl::to_string(a) << " -> " << mitl::to_string(b);
        ASSERT_EQ(s, senses(g, heavy, b, a, SensingMetric::Euclidean));
        (s ? clear : blocked)++;
        for (SensingMetric m : {SensingMetric::Euclidean, SensingMetric::Chebyshev}) {
          ASSERT_EQ(linked(g, heavy2, a, agile, b, m), linked(g, agile, b, heavy2, a, m));
          ASSERT_EQ(linked(g, heavy2, a, heavy, b, m), linked(g, heavy, b, heavy2, a, m));
        }
      }
    }
  }
  // Both outcomes were exercised.
  EXPECT_GT(blocked, 1000);
  EXPECT_GT(clear, 1000);
}

}  // namespace
