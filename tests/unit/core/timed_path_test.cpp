// Tests of TimedPath (core/include/mitl/model/timed_path.hpp): it stands for the dense vector it
// was built from (every tick reads the same cell), stores only the changes, and is canonical.
#include "mitl/model/timed_path.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <random>
#include <vector>

#include "mitl/base/error.hpp"

namespace mitl {
namespace {

constexpr Cell A{0, 0}, B{0, 1}, C{1, 1};

/// A random dense path: runs of random lengths over a few cells, so that both long waits and
/// changes at consecutive ticks occur.
std::vector<Cell> random_dense(std::mt19937& rng) {
  std::uniform_int_distribution<int> length(1, 120), run(1, 12), coord(0, 2);
  std::vector<Cell> out;
  const int n = length(rng);
  while (static_cast<int>(out.size()) < n) {
    const Cell c{coord(rng), coord(rng)};
    out.insert(out.end(), static_cast<std::size_t>(std::min(run(rng), n - static_cast<int>(out.size()))), c);
  }
  return out;
}

std::size_t change_count(const std::vector<Cell>& dense) {
  std::size_t n = dense.empty() ? 0 : 1;
  for (std::size_t k = 1; k < dense.size(); ++k) n += dense[k] != dense[k - 1];
  return n;
}

TEST(TimedPath, EmptyPath) {
  const TimedPath p;
  EXPECT_TRUE(p.empty());
  EXPECT_EQ(p.size(), 0U);
  EXPECT_TRUE(p.changes().empty());
  EXPECT_TRUE(p.to_dense().empty());
  EXPECT_THROW((void)p.front(), InvalidState);
  EXPECT_THROW((void)p.back(), InvalidState);
  EXPECT_THROW((void)p.at(0), InvalidArgument);
  EXPECT_EQ(p, TimedPath(std::vector<Cell>{}));
}

TEST(TimedPath, PushBackStoresOnlyChanges) {
  TimedPath p;
  for (Cell c : {A, A, B, B, B, A}) p.push_back(c);
  EXPECT_EQ(p.size(), 6U);
  EXPECT_EQ(p.ticks(), 6);
  EXPECT_EQ(p.changes(), (std::vector<TimedPath::Change>{{0, A}, {2, B}, {5, A}}));
  EXPECT_EQ(p.front(), A);
  EXPECT_EQ(p.back(), A);
  EXPECT_EQ(p[3], B);
  EXPECT_EQ(p.at(5), A);
  EXPECT_EQ(p.last_tick_of(0), 1);
  EXPECT_EQ(p.last_tick_of(1), 4);
  EXPECT_EQ(p.last_tick_of(2), 5);
  EXPECT_THROW((void)p.at(6), InvalidArgument);
  EXPECT_THROW((void)p.at(-1), InvalidArgument);
  EXPECT_EQ(p, (TimedPath{A, A, B, B, B, A}));
}

TEST(TimedPath, RandomDenseVectorsRoundTrip) {
  std::mt19937 rng(20240611);
  for (int trial = 0; trial < 300; ++trial) {
    const std::vector<Cell> dense = random_dense(rng);
    const TimedPath p(dense);
    ASSERT_EQ(p.to_dense(), dense) << "trial " << trial;
    ASSERT_EQ(p.size(), dense.size());
    EXPECT_EQ(p.changes().size(), change_count(dense)) << "trial " << trial;
    EXPECT_EQ(p.front(), dense.front());
    EXPECT_EQ(p.back(), dense.back());
    for (std::size_t k = 0; k < dense.size(); ++k) {
      ASSERT_EQ(p[k], dense[k]) << "trial " << trial << " tick " << k;
      ASSERT_EQ(p.at(static_cast<Tick>(k)), dense[k]) << "trial " << trial << " tick " << k;
    }
    // push_back one tick at a time gives the same value.
    TimedPath q;
    for (Cell c : dense) q.push_back(c);
    EXPECT_EQ(q, p);
    // So does append() at the changes plus extend() to the end.
    TimedPath r;
    for (const TimedPath::Change& ch : p.changes()) r.append(ch.tick, ch.cell);
    r.extend(p.ticks());
    EXPECT_EQ(r, p);
  }
}

TEST(TimedPath, EqualityIsEqualityOfTheDenseVectors) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 300; ++trial) {
    std::vector<Cell> a = random_dense(rng);
    std::vector<Cell> b = a;
    std::uniform_int_distribution<std::size_t> at(0, a.size() - 1);
    switch (trial % 4) {
      case 0: break;                                       // the same
      case 1: b[at(rng)] = Cell{5, 5}; break;              // one tick elsewhere
      case 2: b.push_back(b.back()); break;                // one tick longer, same cells
      case 3: b = random_dense(rng); break;                // unrelated
    }
    EXPECT_EQ(TimedPath(a) == TimedPath(b), a == b) << "trial " << trial;
  }
}

TEST(TimedPath, AppendAndExtend) {
  TimedPath p;
  p.append(0, A);
  p.append(5, B);
  EXPECT_EQ(p.to_dense(), (std::vector<Cell>{A, A, A, A, A, B}));
  p.append(6, B);  // the cell already held: no change stored
  EXPECT_EQ(p.changes().size(), 2U);
  p.extend(9);
  EXPECT_EQ(p.size(), 9U);
  EXPECT_EQ(p.at(8), B);
  p.extend(9);  // no-op
  EXPECT_EQ(p.size(), 9U);
  EXPECT_EQ(p, (TimedPath{A, A, A, A, A, B, B, B, B}));

  EXPECT_THROW(p.append(8, C), InvalidArgument);  // before the end
  EXPECT_THROW(p.extend(8), InvalidArgument);     // shorter
  TimedPath empty;
  EXPECT_THROW(empty.append(1, A), InvalidArgument);  // an empty path starts at tick 0
  EXPECT_THROW(empty.extend(3), InvalidArgument);     // nothing to hold
  EXPECT_THROW(empty.append(std::numeric_limits<Tick>::max(), A), InvalidArgument);
}

}  // namespace
}  // namespace mitl
