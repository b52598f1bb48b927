// Tests of the bucketed link graph (world/src/link_index.cpp) against the brute force over
// every pair with link.hpp's linked(), on random grids, obstacles, radii, metrics, moves and
// removals; and of the World that uses it: observations and radio gating as the brute force
// says, through random walks, messages and drops.
#include "mitl/world/link_index.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "mitl/base/error.hpp"
#include "mitl/model/link.hpp"
#include "mitl/world/world.hpp"

namespace mitl {
namespace {

int below(std::mt19937_64& rng, int n) { return static_cast<int>(rng() % static_cast<std::uint64_t>(n)); }
bool chance(std::mt19937_64& rng, double p) { return static_cast<double>(rng() >> 11) * 0x1.0p-53 < p; }

Grid random_grid(std::mt19937_64& rng, int rows, int cols, double density) {
  std::vector<bool> blocked(static_cast<std::size_t>(rows * cols));
  for (std::size_t k = 0; k < blocked.size(); ++k) blocked[k] = chance(rng, density);
  return Grid(rows, cols, blocked);
}

/// Radii that matter at the boundaries: below one cell, the diagonal, decimals, larger than
/// any grid here, and the ones that sense nothing or everything.
double random_radius(std::mt19937_64& rng) {
  static const double radii[] = {0, 0.5, 1, 1.41421356, std::sqrt(2.0), 1.5, 2, 2.2360679, 2.5, 3, 4.75, 7, 1000,
                                 -1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()};
  return radii[below(rng, static_cast<int>(std::size(radii)))];
}

std::vector<RobotSpec> random_roster(std::mt19937_64& rng, int n, bool wild_radii) {
  std::vector<RobotSpec> out;
  for (int i = 0; i < n; ++i) {
    RobotSpec r;
    r.name = "R" + std::to_string(i);
    r.kind = chance(rng, 0.2) ? RobotKind::Agile : RobotKind::Heavy;
    r.sensing_radius = wild_radii ? random_radius(rng) : 1 + below(rng, 3);
    out.push_back(r);
  }
  return out;
}

Cell random_cell(std::mt19937_64& rng, const Grid& g) { return {below(rng, g.rows()), below(rng, g.cols())}; }

/// The links of robot i among the present ones, by asking linked() about every pair.
std::vector<std::size_t> brute_force(const Grid& g, SensingMetric m, const std::vector<RobotSpec>& robots,
                                     const std::vector<std::optional<Cell>>& at, std::size_t i) {
  std::vector<std::size_t> out;
  if (!at[i]) return out;
  for (std::size_t j = 0; j < robots.size(); ++j)
    if (j != i && at[j] && linked(g, robots[i], *at[i], robots[j], *at[j], m)) out.push_back(j);
  return out;
}

TEST(LinkIndex, MatchesTheBruteForceThroughMovesAndRemovals) {
  std::mt19937_64 rng(20240611);
  long long links_seen = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int rows = 1 + below(rng, 40), cols = 1 + below(rng, 40);
    const Grid g = random_grid(rng, rows, cols, 0.4 * below(rng, 3) / 2);
    const SensingMetric metric = chance(rng, 0.5) ? SensingMetric::Euclidean : SensingMetric::Chebyshev;
    // Crowded small grids and sparse large ones; sometimes every robot on a few cells.
    const std::vector<RobotSpec> robots = random_roster(rng, below(rng, 60), chance(rng, 0.5));
    LinkIndex index(g, metric, robots);
    std::vector<std::optional<Cell>> at(robots.size());
    for (std::size_t i = 0; i < robots.size(); ++i) {
      if (chance(rng, 0.9)) {
        at[i] = random_cell(rng, g);
        index.place(i, *at[i]);
      }
    }
    for (int step = 0; step < 12; ++step) {
      index.refresh();
      for (std::size_t i = 0; i < robots.size(); ++i) {
        const std::vector<std::size_t> want = brute_force(g, metric, robots, at, i);
        ASSERT_EQ(index.linked(i), want) << "trial " << trial << " step " << step << " robot " << i;
        links_seen += static_cast<long long>(want.size());
        for (std::size_t j = 0; j < robots.size(); ++j)
          ASSERT_EQ(index.linked(i, j), std::find(want.begin(), want.end(), j) != want.end());
      }
      // Some robots step to a neighbour, some jump, some leave, some come back; a placement
      // on the same cell changes nothing.
      for (std::size_t i = 0; i < robots.size(); ++i) {
        const int what = below(rng, 10);
        if (what == 0) {
          index.remove(i);
          at[i].reset();
        } else if (what == 1) {
          at[i] = random_cell(rng, g);
          index.place(i, *at[i]);
        } else if (what <= 4 && at[i]) {
          Cell c = *at[i];
          (below(rng, 2) == 0 ? c.row : c.col) += below(rng, 2) == 0 ? -1 : 1;
          if (g.in_bounds(c)) {
            at[i] = c;
            index.place(i, c);
          }
        } else if (what == 5 && at[i]) {
          index.place(i, *at[i]);
        }
      }
    }
  }
  EXPECT_GT(links_seen, 10000) << "the random cases hardly link anything: the comparison proves little";
}

TEST(LinkIndex, PendingChangesAndBadArgumentsAreMisuse) {
  const Grid g(4, 4, std::vector<bool>(16, false));
  std::mt19937_64 rng(1);
  const std::vector<RobotSpec> robots = random_roster(rng, 2, false);
  LinkIndex index(g, SensingMetric::Euclidean, robots);
  EXPECT_TRUE(index.linked(0).empty());  // nobody placed yet
  index.place(0, {0, 0});
  EXPECT_THROW((void)index.linked(0), InvalidState);
  index.refresh();
  EXPECT_THROW(index.place(2, {0, 0}), InvalidArgument);
  EXPECT_THROW(index.place(1, {4, 0}), InvalidArgument);
  EXPECT_THROW(index.remove(5), InvalidArgument);
  EXPECT_THROW((void)index.linked(0, 9), InvalidArgument);
  index.place(1, {0, 1});
  index.refresh();
  EXPECT_EQ(index.linked(0), std::vector<std::size_t>{1});
  index.remove(1);
  index.remove(1);  // already absent: nothing to do
  index.refresh();
  EXPECT_TRUE(index.linked(0).empty());
  EXPECT_TRUE(index.linked(1).empty());
}

/// A scenario of random robots on a random grid, without regions or missions (the world only
/// needs the roster, the grid and the metric).
Scenario random_world_scenario(std::mt19937_64& rng) {
  Scenario sc;
  sc.name = "links";
  sc.grid = random_grid(rng, 3 + below(rng, 30), 3 + below(rng, 30), 0.25);
  sc.metric = chance(rng, 0.5) ? SensingMetric::Euclidean : SensingMetric::Chebyshev;
  sc.robots = random_roster(rng, 2 + below(rng, 40), chance(rng, 0.3));
  for (RobotSpec& r : sc.robots) {
    r.step_ticks = 1;
    if (r.kind == RobotKind::Agile) r.hatch = 1;
    do r.start = random_cell(rng, sc.grid);
    while (r.kind == RobotKind::Heavy && !sc.grid.is_free(r.start));
  }
  // Robot names in name order differ from the roster order (R10 < R2), as in real scenarios.
  std::shuffle(sc.robots.begin(), sc.robots.end(), rng);
  return sc;
}

TEST(LinkIndex, WorldObservesAndGatesAsTheBruteForce) {
  std::mt19937_64 rng(7);
  long long delivered = 0, not_linked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Scenario sc = random_world_scenario(rng);
    World world(sc, {}, 40);
    std::map<std::string, std::size_t> roster;
    for (std::size_t i = 0; i < sc.robots.size(); ++i) roster[sc.robots[i].name] = i;
    std::vector<Cell> pos;
    for (const RobotSpec& r : sc.robots) pos.push_back(r.start);
    while (!world.finished()) {
      std::vector<std::optional<Cell>> at(sc.robots.size());
      for (std::size_t i = 0; i < sc.robots.size(); ++i)
        if (world.alive(sc.robots[i].name)) at[i] = pos[i];
      const std::map<std::string, Observation> obs = world.observations();
      ASSERT_EQ(obs.size(), world.alive().size());
      std::map<std::string, Decision> decisions;
      for (const auto& [name, o] : obs) {
        const std::size_t i = roster.at(name);
        ASSERT_EQ(o.cell, pos[i]);
        std::vector<std::string> want;
        for (std::size_t j : brute_force(sc.grid, sc.metric, sc.robots, at, i)) want.push_back(sc.robots[j].name);
        std::sort(want.begin(), want.end());
        ASSERT_EQ(o.linked, want) << "trial " << trial << " tick " << world.tick() << " robot " << name;
        if (chance(rng, 0.01)) continue;  // no decision: the world drops the robot
        Decision d;
        d.tick = world.tick();
        d.next = pos[i];
        const std::vector<Cell> moves = sc.grid.free_neighbors(pos[i]);
        if (!moves.empty() && chance(rng, 0.7)) d.next = moves[static_cast<std::size_t>(below(rng, static_cast<int>(moves.size())))];
        for (int k = below(rng, 3); k > 0; --k) {
          RadioMessage m;
          m.sender = name;
          m.recipient = sc.robots[static_cast<std::size_t>(below(rng, static_cast<int>(sc.robots.size())))].name;
          m.seq = static_cast<std::uint32_t>(world.tick());
          m.kind = MessageKind::Ack;
          if (m.recipient != name) d.outbox.push_back(m);
        }
        decisions.emplace(name, d);
      }
      if (chance(rng, 0.02)) world.drop(sc.robots[static_cast<std::size_t>(below(rng, static_cast<int>(sc.robots.size())))].name, "test");
      const std::size_t first_new = world.recording().events.size();
      world.advance(decisions);
      for (std::size_t i = 0; i < sc.robots.size(); ++i) {
        auto d = decisions.find(sc.robots[i].name);
        if (d != decisions.end() && world.alive(sc.robots[i].name)) pos[i] = d->second.next;
      }
      // Every message of this tick went over a link of the new positions, or was lost for the
      // lack of one; the brute force decides which.
      const auto& events = world.recording().events;
      for (std::size_t k = first_new; k < events.size(); ++k) {
        const TraceEvent& e = events[k];
        if (e.type != EventKind::Ack && !(e.type == EventKind::Lost && e.reason == "not linked")) continue;
        const std::size_t a = roster.at(e.from), b = roster.at(e.to);
        const bool link = linked(sc.grid, sc.robots[a], pos[a], sc.robots[b], pos[b], sc.metric);
        EXPECT_EQ(link, e.type == EventKind::Ack) << "trial " << trial << " tick " << e.tick << " " << e.from
                                                    << " -> " << e.to;
        (e.type == EventKind::Ack ? delivered : not_linked) += 1;
      }
    }
  }
  EXPECT_GT(delivered, 100);
  EXPECT_GT(not_linked, 100);
}

}  // namespace
}  // namespace mitl
