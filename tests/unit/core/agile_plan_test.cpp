// agile_plan() and exchange_bounds() (core/include/mitl/exchange/agile_plan.hpp): how several
// agile robots share the regions, and the time bounds of the exchange. Checked on hand-written
// scenarios and on seeded random ones (regions with and without a heavy robot, 1 to 4 agile
// robots, both strategies).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mitl/base/error.hpp"
#include "mitl/exchange/agile_plan.hpp"
#include "mitl/exchange/scenario_sweep.hpp"
#include "mitl/exchange/sweep.hpp"
#include "mitl/model/scenario.hpp"
#include "support/soundness_scenario.hpp"

namespace mitl {
namespace {

Scenario load(const std::string& yaml) {
  auto sc = load_scenario(yaml, "agile_plan.yaml");
  if (!sc.ok()) {
    ADD_FAILURE() << sc.error().format() << "\n" << yaml;
    return {};
  }
  return std::move(sc.value());
}

int region_index(const Scenario& sc, const std::string& name) {
  for (std::size_t i = 0; i < sc.regions.size(); ++i)
    if (sc.regions[i].name == name) return static_cast<int>(i);
  return -1;
}

/// Regions (indices) that have a heavy robot.
std::set<int> owned_regions(const Scenario& sc) {
  std::set<int> out;
  for (const RobotSpec& r : sc.robots)
    if (r.kind == RobotKind::Heavy) out.insert(region_index(sc, r.region));
  return out;
}

int fastest_heavy_step(const Scenario& sc) {
  int fastest = 0;
  for (const RobotSpec& r : sc.robots)
    if (r.kind == RobotKind::Heavy) {
      const int s = effective_step_ticks(sc, r);
      fastest = fastest == 0 ? s : std::min(fastest, s);
    }
  return fastest > 0 ? fastest : std::max(1, sc.ticks_per_unit);
}

/// A random scenario: one row band of `n` regions of 3x3 (some without a heavy robot), K agile
/// robots without `regions:` lists, at random cells.
std::string random_yaml(std::uint64_t seed, int agiles, const std::string& strategy) {
  std::mt19937_64 rng(seed);
  auto uni = [&](int lo, int hi) { return static_cast<int>(lo + rng() % static_cast<std::uint64_t>(hi - lo + 1)); };
  const int n = uni(1, 7), h = uni(2, 4), w = uni(2, 4);
  std::vector<bool> heavy(static_cast<std::size_t>(n));
  bool any = false;
  for (int i = 0; i < n; ++i) any |= (heavy[static_cast<std::size_t>(i)] = uni(0, 3) != 0);
  if (!any) heavy[static_cast<std::size_t>(uni(0, n - 1))] = true;
  std::ostringstream y;
  y << "name: plan-" << seed << "\nticks_per_unit: " << uni(1, 5) << "\nagile_strategy: " << strategy << "\nmap: |\n";
  for (int r = 0; r < h; ++r) y << "  " << std::string(static_cast<std::size_t>(n * w), '.') << "\n";
  y << "regions:\n";
  for (int i = 0; i < n; ++i)
    y << "  W" << i + 1 << ": {rows: [0, " << h - 1 << "], cols: [" << i * w << ", " << i * w + w - 1 << "]}\n";
  y << "robots:\n";
  for (int a = 0; a < agiles; ++a)
    y << "  A" << a << ": {kind: agile, start: [" << uni(0, h - 1) << ", " << uni(0, n * w - 1)
      << "], sensing_radius: " << (uni(0, 1) ? 2 : 1.5) << ", hatch: " << uni(1, 2) << "}\n";
  for (int i = 0; i < n; ++i)
    if (heavy[static_cast<std::size_t>(i)])
      y << "  R" << i + 1 << ": {kind: heavy, start: [" << uni(0, h - 1) << ", " << i * w + uni(0, w - 1)
        << "], region: W" << i + 1 << ", sensing_radius: 1}\n";
  return y.str();
}

/// Every property of the file comment of agile_plan.hpp that holds for robots without lists.
void check_plan(const Scenario& sc, const std::string& what) {
  SCOPED_TRACE(what);
  const AgilePlan plan = agile_plan(sc);
  const std::vector<const RobotSpec*> agiles = sc.agiles();
  const std::size_t k = agiles.size();
  EXPECT_EQ(plan.strategy, sc.agile_strategy);

  // The route visits every region once.
  std::vector<int> sorted = plan.route;
  std::sort(sorted.begin(), sorted.end());
  std::vector<int> all(sc.regions.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  EXPECT_EQ(sorted, all) << "the route is not a permutation of the regions";

  // One share per agile robot, in file order.
  ASSERT_EQ(plan.shares.size(), k);
  for (std::size_t j = 0; j < k; ++j) {
    EXPECT_EQ(plan.shares[j].robot, agiles[j]->name);
    EXPECT_EQ(plan.share(agiles[j]->name), &plan.shares[j]);
  }
  EXPECT_EQ(plan.share("nobody"), nullptr);

  // The chains, concatenated in file order, are exactly the owned regions in route order: so
  // they partition the owned regions and each is contiguous in route order.
  const std::set<int> owned = owned_regions(sc);
  std::vector<int> owned_route;
  for (int i : plan.route)
    if (owned.count(i)) owned_route.push_back(i);
  std::vector<int> concat;
  std::size_t shortest = owned_route.size() + 1, longest = 0;
  for (const AgileShare& s : plan.shares) {
    concat.insert(concat.end(), s.chain.begin(), s.chain.end());
    shortest = std::min(shortest, s.chain.size());
    longest = std::max(longest, s.chain.size());
  }
  EXPECT_EQ(concat, owned_route) << "chains are not the owned regions cut in route order";
  EXPECT_LE(longest - shortest, 1U) << "chains not balanced";
  // Earlier robots take the longer chains.
  for (std::size_t j = 1; j < k; ++j) EXPECT_GE(plan.shares[j - 1].chain.size(), plan.shares[j].chain.size());

  // The collector of each region.
  ASSERT_EQ(plan.collector.size(), sc.regions.size());
  for (std::size_t i = 0; i < sc.regions.size(); ++i) {
    if (!owned.count(static_cast<int>(i))) {
      EXPECT_EQ(plan.collector[i], "") << "region " << sc.regions[i].name << " has no heavy robot";
      continue;
    }
    const AgileShare* s = plan.share(plan.collector[i]);
    ASSERT_NE(s, nullptr) << "region " << sc.regions[i].name << " has no collector";
    EXPECT_EQ(std::count(s->chain.begin(), s->chain.end(), static_cast<int>(i)), 1);
  }

  // Deliveries, meeting and times.
  const bool meets = k >= 2 && sc.agile_strategy == AgileStrategy::Partition;
  EXPECT_EQ(plan.meets(), meets);
  EXPECT_EQ(plan.meeting.has_value(), meets);
  for (const AgileShare& s : plan.shares) EXPECT_EQ(s.deliver, meets ? s.chain : plan.route);
  if (meets) {
    EXPECT_TRUE(sc.grid.in_bounds(*plan.meeting));
    EXPECT_GT(plan.meet_by, 0);
    EXPECT_EQ(plan.leave_by, plan.meet_by + kRelayWindow);
  }

  const int heavy_step = fastest_heavy_step(sc);
  const ExchangeBounds b = exchange_bounds(sc, plan, heavy_step);
  ASSERT_EQ(b.per_robot.size(), k);
  EXPECT_GT(b.t_worst, 0);
  EXPECT_GE(b.t_worst, b.t_total) << "the worst case is below the paper's bound";
  if (meets) {
    EXPECT_GT(b.t_worst, plan.leave_by);
  }
  const auto sw = scenario_sweep(sc, false);
  ASSERT_TRUE(sw.has_value());
  EXPECT_EQ(sw->t_worst, b.t_worst);
  EXPECT_EQ(sw->t_total, b.t_total);
  EXPECT_EQ(sw->agile_count, static_cast<int>(k));

  if (k == 1) {
    // The single robot's values, whatever the strategy.
    const RobotSpec& a = *agiles.front();
    const SweepBounds single = sweep_bounds(sc.grid, sc.regions, SweepParams{a.sensing_radius, a.hatch, a.flies, sc.metric},
                                            effective_step_ticks(sc, a), heavy_step, a.start);
    std::vector<bool> mask(sc.regions.size(), false);
    for (int i : owned) mask[static_cast<std::size_t>(i)] = true;
    EXPECT_EQ(b.t_total, single.t_total);
    EXPECT_EQ(b.t_worst, exchange_worst_case(single, mask, kMaxSweeps, kExchangeTimeout));
    EXPECT_EQ(sw->t_worst, exchange_worst_case(sw->bounds, mask, kMaxSweeps, kExchangeTimeout));
    EXPECT_EQ(sw->t_total, sw->bounds.t_total);
  }
}

TEST(AgilePlan, RandomScenariosAreCutIntoBalancedContiguousChains) {
  int checked = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed)
    for (int agiles = 1; agiles <= 4; ++agiles)
      for (const std::string strategy : {"partition", "staggered"}) {
        const std::string yaml = random_yaml(seed, agiles, strategy);
        const Scenario sc = load(yaml);
        if (::testing::Test::HasFailure()) return;
        check_plan(sc, "seed " + std::to_string(seed) + ", " + std::to_string(agiles) + " agile, " + strategy + "\n" + yaml);
        if (::testing::Test::HasFailure()) return;
        ++checked;
      }
  EXPECT_EQ(checked, 480);
}

TEST(AgilePlan, SoundnessScenariosToo) {
  for (std::uint64_t seed = 1; seed <= 40; ++seed)
    for (int agiles = 1; agiles <= 3; ++agiles)
      for (const std::string strategy : {"partition", "staggered"}) {
        testing::SoundnessOptions o;
        o.agiles = agiles;
        o.strategy = strategy;
        const std::string yaml = testing::soundness_scenario_yaml(seed, o);
        const Scenario sc = load(yaml);
        if (::testing::Test::HasFailure()) return;
        check_plan(sc, "soundness seed " + std::to_string(seed) + ", " + std::to_string(agiles) + " agile, " + strategy);
        if (::testing::Test::HasFailure()) return;
      }
}

TEST(AgilePlan, ShippedThreeAgileScenario) {
  auto sc = load_scenario_file(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/three_agile.yaml");
  ASSERT_TRUE(sc.ok()) << sc.error().format();
  check_plan(sc.value(), "three_agile.yaml");
  const AgilePlan plan = agile_plan(sc.value());
  ASSERT_EQ(plan.shares.size(), 3U);
  // Four owned regions over three robots: 2, 1, 1.
  EXPECT_EQ(plan.shares[0].chain.size(), 2U);
  EXPECT_EQ(plan.shares[1].chain.size(), 1U);
  EXPECT_EQ(plan.shares[2].chain.size(), 1U);
}

const char* kListed = R"(name: listed
agile_strategy: partition
map: |
  ........
  ........
  ........
regions:
  A: {rows: [0, 2], cols: [0, 1]}
  B: {rows: [0, 2], cols: [2, 3]}
  C: {rows: [0, 2], cols: [4, 5]}
  D: {rows: [0, 2], cols: [6, 7]}
robots:
  R0: {kind: agile, start: [0, 0], sensing_radius: 2, hatch: 1, regions: [D, A]}
  S0: {kind: agile, start: [2, 7], sensing_radius: 2, hatch: 1, regions: [C]}
  T0: {kind: agile, start: [1, 3], sensing_radius: 2, hatch: 1}
  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1}
  R2: {kind: heavy, start: [0, 2], region: B, sensing_radius: 1}
  R4: {kind: heavy, start: [0, 7], region: D, sensing_radius: 1}
)";

TEST(AgilePlan, ExplicitRegionListsAreRespected) {
  for (const std::string strategy : {"partition", "staggered"}) {
    std::string yaml = kListed;
    yaml.replace(yaml.find("partition"), 9, strategy);
    const Scenario sc = load(yaml);
    ASSERT_FALSE(::testing::Test::HasFailure());
    const AgilePlan plan = agile_plan(sc);
    ASSERT_EQ(plan.shares.size(), 3U);
    const int a = region_index(sc, "A"), b = region_index(sc, "B"), d = region_index(sc, "D");
    // R0 listed D and A (both with a heavy robot); S0 listed C, which has none: its chain is
    // empty; T0 has no list and takes what is left, B.
    const std::vector<int>& r0 = plan.shares[0].chain;
    EXPECT_EQ(std::set<int>(r0.begin(), r0.end()), (std::set<int>{a, d}));
    EXPECT_EQ(r0.size(), 2U);
    EXPECT_TRUE(plan.shares[1].chain.empty());
    EXPECT_EQ(plan.shares[2].chain, std::vector<int>{b});
    EXPECT_EQ(plan.collector[static_cast<std::size_t>(a)], "R0");
    EXPECT_EQ(plan.collector[static_cast<std::size_t>(d)], "R0");
    EXPECT_EQ(plan.collector[static_cast<std::size_t>(b)], "T0");
    EXPECT_EQ(plan.collector[static_cast<std::size_t>(region_index(sc, "C"))], "");
    EXPECT_EQ(plan.meets(), strategy == "partition");
    if (plan.meets()) {
      EXPECT_TRUE(sc.grid.in_bounds(*plan.meeting));
      EXPECT_EQ(plan.leave_by, plan.meet_by + kRelayWindow);
    }
    const ExchangeBounds eb = exchange_bounds(sc, plan, fastest_heavy_step(sc));
    EXPECT_EQ(eb.per_robot.size(), 3U);
    EXPECT_GE(eb.t_worst, eb.t_total);
  }
}

TEST(AgilePlan, EveryRobotListingItsRegions) {
  const Scenario sc = load(R"(name: all-listed
map: |
  ......
  ......
regions:
  A: {rows: [0, 1], cols: [0, 1]}
  B: {rows: [0, 1], cols: [2, 3]}
  C: {rows: [0, 1], cols: [4, 5]}
robots:
  R0: {kind: agile, start: [0, 0], sensing_radius: 2, hatch: 1, regions: [B]}
  S0: {kind: agile, start: [1, 5], sensing_radius: 2, hatch: 1, regions: [C, A]}
  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1}
  R2: {kind: heavy, start: [0, 2], region: B, sensing_radius: 1}
  R3: {kind: heavy, start: [0, 5], region: C, sensing_radius: 1}
)");
  ASSERT_FALSE(::testing::Test::HasFailure());
  const AgilePlan plan = agile_plan(sc);
  EXPECT_EQ(plan.strategy, AgileStrategy::Partition);  // the default
  ASSERT_EQ(plan.shares.size(), 2U);
  EXPECT_EQ(plan.shares[0].chain, std::vector<int>{1});
  const std::vector<int>& s0 = plan.shares[1].chain;
  EXPECT_EQ(std::set<int>(s0.begin(), s0.end()), (std::set<int>{0, 2}));
  EXPECT_EQ(plan.collector, (std::vector<std::string>{"S0", "R0", "S0"}));
  EXPECT_TRUE(plan.meets());
  EXPECT_EQ(plan.shares[0].deliver, plan.shares[0].chain);
  EXPECT_EQ(plan.shares[1].deliver, plan.shares[1].chain);
}

TEST(AgilePlan, OneAgileRobotKeepsTheSingleRobotBoundsForBothStrategies) {
  auto base = load_scenario_file(std::string(MITL_SOURCE_DIR) + "/deploy/scenarios/paper_case_study.yaml");
  ASSERT_TRUE(base.ok()) << base.error().format();
  for (const AgileStrategy s : {AgileStrategy::Partition, AgileStrategy::Staggered}) {
    Scenario sc = base.value();
    sc.agile_strategy = s;
    check_plan(sc, "paper case study, " + std::string(to_string(s)));
    const AgilePlan plan = agile_plan(sc);
    EXPECT_FALSE(plan.meets());
    EXPECT_EQ(plan.meet_by, 0);
    EXPECT_EQ(plan.leave_by, 0);
    ASSERT_EQ(plan.shares.size(), 1U);
    EXPECT_EQ(plan.shares[0].deliver, plan.route);
  }
}

TEST(AgilePlan, WithoutAnAgileRobotIsAnInvalidArgument) {
  const Scenario sc = load(R"(name: no-agile
map: |
  ....
  ....
regions:
  A: {rows: [0, 1], cols: [0, 1]}
  B: {rows: [0, 1], cols: [2, 3]}
robots:
  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1}
  R2: {kind: heavy, start: [1, 3], region: B, sensing_radius: 1}
)");
  ASSERT_FALSE(::testing::Test::HasFailure());
  EXPECT_THROW((void)agile_plan(sc), InvalidArgument);
  EXPECT_FALSE(scenario_sweep(sc, false).has_value());
}

}  // namespace
}  // namespace mitl
