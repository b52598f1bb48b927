// Tests of synthesize() and its brute-force oracle. Every returned plan is checked twice, by
// independent means: the motion rules of wts.hpp, and the formula under mitl::Monitor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "mitl/formula/formula.hpp"
#include "mitl/model/grid.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/model/region.hpp"
#include "mitl/planning/synth.hpp"
#include "mitl/model/wts.hpp"

namespace mitl {
namespace {

Grid grid_of(const char* ascii) { return Grid::from_ascii(ascii).value(); }

TimedTerm fterm(StateId s, Tick lo, Tick hi) { return {TermKind::Eventually, s, lo, hi}; }
TimedTerm gterm(StateId s, Tick lo, Tick hi) { return {TermKind::Always, s, lo, hi}; }

StateId at(const Wts& w, int r, int c) { return w.find({r, c}).value(); }

Tick horizon_of(const SynthesisProblem& p) {
  Tick h = p.start_tick;
  for (const TimedTerm& t : p.terms) h = std::max(h, t.hi < kTickInfinity ? t.hi : t.lo);
  return h;
}

/// The problem as a formula over robot "R" with windows clipped to start_tick (the past is not
/// constrained): a G that ended before start is dropped, an F that did is `false`.
Formula formula_of(const SynthesisProblem& p) {
  std::vector<Formula> items;
  for (const TimedTerm& t : p.terms) {
    const Tick lo = std::max(t.lo, p.start_tick);
    if (lo > t.hi) {
      if (t.kind == TermKind::Eventually) items.push_back(make_false());
      continue;
    }
    const Interval i{TimeValue{lo, 0}, TimeValue{t.hi, 0}};
    const Formula atom = make_atom("R", p.wts->label(t.state));
    items.push_back(t.kind == TermKind::Eventually ? make_eventually(i, atom) : make_always(i, atom));
  }
  return make_conjunction(items);
}

/// Motion rules: changes only at boundaries, along a transition whose full duration was spent
/// on the origin after the robot got there (or since the boundary before start_tick).
::testing::AssertionResult obeys_motion(const SynthesisProblem& p, const Plan& plan) {
  const Wts& w = *p.wts;
  const Tick s = w.step_ticks();
  if (plan.start_tick != p.start_tick) return ::testing::AssertionFailure() << "wrong start_tick";
  if (plan.path.empty() || plan.path[0] != p.start) return ::testing::AssertionFailure() << "path must begin at start";
  // With an unbounded window the path may go on to the last arrival; it then parks.
  const bool unbounded = std::any_of(p.terms.begin(), p.terms.end(), [](const TimedTerm& t) { return t.hi >= kTickInfinity; });
  const auto want = static_cast<std::size_t>(horizon_of(p) - p.start_tick + 1);
  if (unbounded ? plan.path.size() < want : plan.path.size() != want)
    return ::testing::AssertionFailure() << "path length " << plan.path.size() << " does not end at the last window";
  // The robot has stood on the start since the last boundary at or before start_tick.
  Tick since = p.start_tick - p.start_tick % s;
  int moves = 0;
  for (std::size_t k = 1; k < plan.path.size(); ++k) {
    const StateId u = plan.path[k - 1];
    const StateId v = plan.path[k];
    if (u == v) continue;
    const Tick t = p.start_tick + static_cast<Tick>(k);
    if (t % s != 0) return ::testing::AssertionFailure() << "change at non-boundary tick " << t;
    const auto out = w.out(u);
    const bool ok = std::any_of(out.begin(), out.end(), [&](const Transition& tr) {
      return tr.to == v && t - static_cast<Tick>(tr.steps) * s >= since;
    });
    if (!ok) return ::testing::AssertionFailure() << "no transition fits the change at tick " << t;
    since = t;
    ++moves;
  }
  if (moves != plan.moves) return ::testing::AssertionFailure() << "moves " << plan.moves << " but path has " << moves;
  return ::testing::AssertionSuccess();
}

::testing::AssertionResult satisfies(const SynthesisProblem& p, const Plan& plan) {
  JointRun run;
  std::vector<Cell>& cells = run.paths["R"];
  for (Tick t = 0; t < p.start_tick; ++t) cells.push_back(p.wts->label(p.start));
  for (StateId s : plan.path) cells.push_back(p.wts->label(s));
  const Monitor monitor(run, 1);
  if (!monitor.holds(formula_of(p), 0)) return ::testing::AssertionFailure() << "monitor rejects the plan";
  return ::testing::AssertionSuccess();
}

/// Synthesizes, checks agreement with the oracle, validates every plan; returns the result.
Result<Plan, Infeasible> checked(const SynthesisProblem& p) {
  auto fast = synthesize(p);
  auto slow = synthesize_brute_force(p);
  EXPECT_EQ(fast.ok(), slow.ok()) << (fast.ok() ? "synthesize found a plan" : fast.error().reason);
  for (const auto* r : {&fast, &slow}) {
    if (!r->ok()) continue;
    EXPECT_TRUE(obeys_motion(p, r->value()));
    EXPECT_TRUE(satisfies(p, r->value()));
  }
  return fast;
}

class SynthTest : public ::testing::Test {
 protected:
  Grid open_ = grid_of(
      "......\n"
      "......\n"
      "......\n"
      "......\n");
  Wts w1_ = Wts::from_grid(open_, 1);
};

TEST_F(SynthTest, EmptyMissionIsAOneTickPlan) {
  auto r = checked({&w1_, at(w1_, 1, 1), 4, {}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->path, std::vector<StateId>{at(w1_, 1, 1)});
  EXPECT_EQ(r->moves, 0);
}

TEST_F(SynthTest, StandingOnTheCellAtStartCounts) {
  const StateId s = at(w1_, 0, 0);
  auto r = checked({&w1_, s, 0, {fterm(s, 0, 0), gterm(s, 0, 5)}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->moves, 0);
  EXPECT_EQ(r->path.size(), 6U);
}

TEST_F(SynthTest, CoincidingTaskCells) {
  const StateId s = at(w1_, 1, 1);
  auto r = checked({&w1_, at(w1_, 0, 0), 0, {fterm(s, 2, 6), gterm(s, 3, 4), fterm(s, 0, 10), gterm(s, 4, 9)}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->moves, 2);
}

TEST_F(SynthTest, AdjacentTaskCellsWithTightWindows) {
  const StateId a = at(w1_, 0, 1);
  const StateId b = at(w1_, 0, 2);
  EXPECT_TRUE(checked({&w1_, at(w1_, 0, 0), 0, {fterm(a, 1, 1), fterm(b, 2, 2)}}).ok());
  EXPECT_FALSE(checked({&w1_, at(w1_, 0, 0), 0, {fterm(b, 1, 1), fterm(a, 1, 3)}}).ok());
  // Passing over a on the way to b satisfies a during travel.
  EXPECT_TRUE(checked({&w1_, at(w1_, 0, 0), 0, {fterm(b, 0, 2), fterm(a, 0, 1)}}).ok());
}

TEST_F(SynthTest, GThenFOnTheSameAndTheNextCell) {
  const StateId a = at(w1_, 0, 2);
  const StateId b = at(w1_, 0, 3);
  EXPECT_TRUE(checked({&w1_, at(w1_, 0, 0), 0, {gterm(a, 2, 4), fterm(a, 5, 5)}}).ok());
  EXPECT_TRUE(checked({&w1_, at(w1_, 0, 0), 0, {gterm(a, 2, 4), fterm(b, 5, 5)}}).ok());
  // With 2-tick steps ticks 4 and 5 share an epoch, so b cannot be reached at tick 5.
  const Wts w2 = Wts::from_grid(open_, 2);
  EXPECT_FALSE(checked({&w2, at(w2, 0, 1), 0, {gterm(at(w2, 0, 2), 2, 4), fterm(at(w2, 0, 3), 5, 5)}}).ok());
  EXPECT_TRUE(checked({&w2, at(w2, 0, 1), 0, {gterm(at(w2, 0, 2), 2, 4), fterm(at(w2, 0, 3), 6, 6)}}).ok());
}

TEST_F(SynthTest, OverlappingAlwaysOnDifferentCellsConflict) {
  const StateId a = at(w1_, 0, 0);
  const StateId b = at(w1_, 0, 1);
  auto r = checked({&w1_, a, 0, {fterm(at(w1_, 3, 5), 0, 30), gterm(a, 2, 5), gterm(b, 5, 8)}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().conflict, (std::vector<int>{1, 2}));
  EXPECT_NE(r.error().reason.find("same time"), std::string::npos) << r.error().reason;
  // Touching but not overlapping is fine when the cells are adjacent.
  EXPECT_TRUE(checked({&w1_, a, 0, {gterm(a, 2, 4), gterm(b, 5, 8)}}).ok());
}

TEST_F(SynthTest, MinimalConflictLeavesOutInnocentTerms) {
  const StateId far = at(w1_, 3, 5);
  auto r = checked({&w1_, at(w1_, 0, 0), 0,
                    {fterm(at(w1_, 1, 0), 0, 8), fterm(far, 0, 12), gterm(at(w1_, 0, 0), 0, 2), fterm(far, 9, 20)}});
  ASSERT_TRUE(r.ok());
  // Going to far (8 steps) by tick 10 and being on (0,0) until tick 6 cannot both hold.
  auto bad = checked({&w1_, at(w1_, 0, 0), 0,
                      {fterm(at(w1_, 1, 0), 0, 8), fterm(far, 0, 10), gterm(at(w1_, 0, 0), 0, 6)}});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().conflict, (std::vector<int>{1, 2}));
}

TEST(SynthGrid, UnreachableCell) {
  const Grid g = grid_of(
      "..#..\n"
      "..#..\n"
      "..#..\n");
  const Wts w = Wts::from_grid(g, 1);
  auto r = checked({&w, at(w, 0, 0), 0, {fterm(at(w, 1, 1), 0, 50), fterm(at(w, 1, 4), 0, 50)}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().conflict, std::vector<int>{1});
  EXPECT_NE(r.error().reason.find("unreachable"), std::string::npos) << r.error().reason;
}

TEST(SynthGrid, RegionRestriction) {
  const Grid g = grid_of(
      ".....\n"
      "###..\n"
      ".....\n");
  const Wts all = Wts::from_grid(g, 1);
  // In the whole grid (2,0) is reachable around the wall, through column 3.
  EXPECT_TRUE(checked({&all, at(all, 0, 0), 0, {fterm(at(all, 2, 0), 0, 20)}}).ok());
  const Region left{"W1", 0, 2, 0, 2};
  const std::vector<bool> mask = left.mask(g);
  const Wts w = Wts::from_grid(g, 1, &mask);
  auto r = checked({&w, at(w, 0, 0), 0, {fterm(at(w, 2, 0), 0, 20)}});
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().conflict, std::vector<int>{0});
  EXPECT_FALSE(w.find({0, 3}).has_value());
}

TEST_F(SynthTest, StepTicksEleven) {
  const Wts w = Wts::from_grid(open_, 11);
  EXPECT_TRUE(checked({&w, at(w, 0, 0), 0, {fterm(at(w, 0, 3), 0, 33)}}).ok());
  auto r = checked({&w, at(w, 0, 0), 0, {fterm(at(w, 0, 3), 0, 32)}});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("3 steps of 11 ticks"), std::string::npos) << r.error().reason;
  auto ok = checked({&w, at(w, 0, 0), 0, {gterm(at(w, 0, 1), 11, 21), fterm(at(w, 0, 3), 40, 44)}});
  ASSERT_TRUE(ok.ok());
  EXPECT_EQ(ok->moves, 3);
  EXPECT_EQ(ok->path.size(), 45U);
}

TEST_F(SynthTest, MidStepReplanMayArriveAtTheNextBoundary) {
  const Wts w = Wts::from_grid(open_, 11);
  const StateId s = at(w, 0, 0);
  const StateId n = at(w, 0, 1);
  // Planning at tick 5, inside the step [0, 11): the robot has stood on s since tick 0 and the
  // world lets it arrive on n at tick 11, exactly what a plan made at tick 0 could do.
  EXPECT_FALSE(checked({&w, s, 5, {fterm(n, 5, 10)}}).ok());
  auto r = checked({&w, s, 5, {fterm(n, 5, 11)}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->path.size(), 7U);
  EXPECT_EQ(r->path.back(), n);
  const Tick from_tick_zero = [&] {
    auto z = synthesize({&w, s, 0, {fterm(n, 5, 11)}});
    return z.ok() ? 11 : -1;
  }();
  EXPECT_EQ(from_tick_zero, 11);
  // Two steps away: tick 22, not 33.
  EXPECT_TRUE(checked({&w, s, 5, {fterm(at(w, 0, 2), 5, 22)}}).ok());
  // Standing on the start at tick 5 satisfies a window that includes it...
  EXPECT_TRUE(checked({&w, s, 5, {fterm(s, 0, 5), fterm(n, 0, 22)}}).ok());
  // ...but a window that ended before tick 5 is gone.
  auto past = checked({&w, s, 5, {fterm(n, 0, 40), fterm(s, 0, 4)}});
  ASSERT_FALSE(past.ok());
  EXPECT_EQ(past.error().conflict, std::vector<int>{1});
  EXPECT_NE(past.error().reason.find("before the start tick"), std::string::npos) << past.error().reason;
}

TEST_F(SynthTest, AlwaysInProgressAtStart) {
  const StateId s = at(w1_, 2, 2);
  EXPECT_TRUE(checked({&w1_, s, 7, {gterm(s, 3, 12), fterm(at(w1_, 2, 3), 13, 13)}}).ok());
  EXPECT_FALSE(checked({&w1_, s, 7, {gterm(at(w1_, 2, 3), 3, 12)}}).ok());
  // An always that ended in the past is vacuous.
  EXPECT_TRUE(checked({&w1_, s, 7, {gterm(at(w1_, 0, 0), 0, 6)}}).ok());
}

TEST(SynthWts, WeightedTransitions) {
  Wts w(2);
  const StateId a = w.add_state({0, 0});
  const StateId b = w.add_state({0, 1});
  const StateId c = w.add_state({5, 5});
  const StateId d = w.add_state({9, 9});
  w.add_transition(a, b, 5);  // direct but slow
  w.add_transition(a, c, 1);
  w.add_transition(c, b, 2);  // via c: 3 steps
  w.add_transition(b, d, 1);
  // b by tick 6 (3 steps of 2 ticks) only via c; the plan must not take the 5-step edge.
  auto r = checked({&w, a, 0, {fterm(b, 0, 6)}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->moves, 2);
  EXPECT_FALSE(checked({&w, a, 0, {fterm(b, 0, 5)}}).ok());
  // c is visited on the way, so an F on c at tick 2..3 costs nothing extra.
  EXPECT_TRUE(checked({&w, a, 0, {fterm(b, 0, 6), fterm(c, 2, 3), fterm(d, 7, 8)}}).ok());
  // Directed: nothing leads back to a.
  EXPECT_FALSE(checked({&w, a, 0, {fterm(d, 0, 40), fterm(a, 50, 60)}}).ok());
  // While on the 2-step edge c -> b the robot is still labelled with its origin c.
  EXPECT_TRUE(checked({&w, a, 0, {gterm(c, 2, 7), fterm(b, 8, 8)}}).ok());
  EXPECT_FALSE(checked({&w, a, 0, {gterm(c, 2, 7), fterm(b, 0, 7)}}).ok());
}

TEST(SynthWts, InvalidProblemsThrow) {
  Wts w(1);
  const StateId a = w.add_state({0, 0});
  EXPECT_THROW((void)synthesize({nullptr, 0, 0, {}}), InvalidArgument);
  EXPECT_THROW((void)synthesize({&w, 3, 0, {}}), InvalidArgument);
  EXPECT_THROW((void)synthesize({&w, a, 0, {fterm(7, 0, 1)}}), InvalidArgument);
  EXPECT_THROW((void)synthesize({&w, a, 0, {fterm(a, 3, 1)}}), InvalidArgument);
  EXPECT_THROW((void)synthesize_brute_force({&w, a, 0, {fterm(a, 3, 1)}}), InvalidArgument);
}

TEST(SynthLimits, TwentyWideTermsManyAlwaysAndTooMany) {
  const Grid g(10, 10, std::vector<bool>(100, false));
  const Wts w = Wts::from_grid(g, 2);
  SynthesisProblem p{&w, at(w, 0, 0), 0, {}};
  auto cell = [&](int k) { return at(w, k % 10, (k / 10) * 5 + (3 * k) % 5); };  // 20 distinct cells
  for (int k = 0; k < 20; ++k) p.terms.push_back(fterm(cell(k), 0, 2000));
  for (int k = 0; k < 20; ++k) p.terms.push_back(fterm(cell(k), 0, 2000 + k));
  auto r = synthesize(p);  // the duplicates and the wider copies are implied
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(obeys_motion(p, *r));
  EXPECT_TRUE(satisfies(p, *r));
  // A serpentine of 40 consecutive G terms costs little: G terms do not multiply the DP.
  SynthesisProblem snake{&w, at(w, 0, 0), 0, {}};
  for (int k = 0; k < 40; ++k) {
    const int row = k / 10;
    const int col = row % 2 == 0 ? k % 10 : 9 - k % 10;
    snake.terms.push_back(gterm(at(w, row, col), 4 * k, 4 * k + 1));
  }
  snake.terms.push_back(fterm(at(w, 9, 9), 0, 200));
  auto s = checked(snake);
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(satisfies(snake, *s));
  p.terms.push_back(fterm(at(w, 9, 9), 0, 2000));  // the 21st distinct F: beyond the exact DP
  auto beyond = synthesize(p);
  ASSERT_TRUE(beyond.ok()) << beyond.error().reason;  // easy: the anytime search finds a run
  EXPECT_FALSE(beyond->earliest);
  EXPECT_TRUE(obeys_motion(p, *beyond));
  EXPECT_TRUE(satisfies(p, *beyond));
}

TEST(SynthLimits, ManyWaypointsBeyondTheExactLimitGetAPlanWhenOneIsEasy) {
  const Grid g(12, 12, std::vector<bool>(144, false));
  const Wts w = Wts::from_grid(g, 3);
  for (int count : {30, 60}) {
    // A tour of `count` waypoints, each with a generous window after the previous one.
    SynthesisProblem p{&w, at(w, 0, 0), 0, {}};
    for (int k = 0; k < count; ++k) {
      const int row = (k / 12) % 12;
      const int col = row % 2 == 0 ? k % 12 : 11 - k % 12;
      p.terms.push_back(fterm(at(w, row, col), 0, Tick{3} * 4 * (k + 1) + 60));
    }
    auto r = synthesize(p);
    ASSERT_TRUE(r.ok()) << count << ": " << r.error().reason;
    EXPECT_FALSE(r->earliest);
    EXPECT_TRUE(obeys_motion(p, *r));
    EXPECT_TRUE(satisfies(p, *r)) << count;
  }
}

TEST(SynthLimits, BeyondTheExactLimitAnExhaustedSearchStillProvesAConflict) {
  const Grid g(10, 10, std::vector<bool>(100, false));
  const Wts w = Wts::from_grid(g, 1);
  SynthesisProblem p{&w, at(w, 0, 0), 0, {}};
  for (int k = 0; k < 22; ++k) p.terms.push_back(fterm(at(w, k / 10, k % 10), 0, 400));
  p.terms.push_back(fterm(at(w, 9, 9), 0, 5));  // 18 steps away: never in time
  auto r = synthesize(p);
  ASSERT_FALSE(r.ok());
  EXPECT_FALSE(r.error().out_of_budget) << r.error().reason;
  EXPECT_EQ(r.error().conflict, std::vector<int>{22});
}

TEST(SynthLimits, OutOfBudgetIsAnHonestUnknownNotAnException) {
  const Grid g(10, 10, std::vector<bool>(100, false));
  const Wts w = Wts::from_grid(g, 2);
  SynthesisProblem p{&w, at(w, 0, 0), 0, {}};
  // 25 wide F terms whose cells are scattered, and a budget too small to find anything.
  for (int k = 0; k < 25; ++k) p.terms.push_back(fterm(at(w, (7 * k) % 10, (3 * k + k / 10) % 10), 0, 60 + 4 * k));
  p.limits.anytime_nodes = 3;
  auto r = synthesize(p);
  ASSERT_FALSE(r.ok());
  EXPECT_TRUE(r.error().out_of_budget);
  EXPECT_TRUE(r.error().conflict.empty());
  EXPECT_NE(r.error().reason.find("out of budget"), std::string::npos) << r.error().reason;
  // The same within the exact limit but with a tiny DP table: unknown again, never a throw.
  SynthesisProblem q{&w, at(w, 0, 0), 0, {}};
  for (int k = 0; k < 6; ++k) q.terms.push_back(fterm(at(w, (7 * k) % 10, (3 * k) % 10), 0, 400));
  q.limits.max_labels = 2;
  q.limits.anytime_nodes = 1;
  auto u = synthesize(q);
  ASSERT_FALSE(u.ok());
  EXPECT_TRUE(u.error().out_of_budget);
  q.limits = {};
  EXPECT_TRUE(synthesize(q).ok());
}

// ---------------------------------------------------------------- randomized comparison

struct RandomInstance {
  std::unique_ptr<Wts> wts;  // on the heap so that problem.wts survives moves
  SynthesisProblem problem;
};

/// Terms with deliberately shared, adjacent and start cells and windows around start_tick.
void add_random_terms(RandomInstance& inst, std::mt19937_64& rng, int min_terms, int max_terms) {
  const Wts& w = *inst.wts;
  auto pick = [&](int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng); };
  auto chance = [&](double p) { return std::bernoulli_distribution(p)(rng); };
  const int s = w.step_ticks();
  inst.problem.start_tick = chance(0.5) ? 0 : pick(2 * s + 4);
  const int count = min_terms + pick(max_terms - min_terms + 1);
  std::vector<StateId> used{inst.problem.start};
  for (int k = 0; k < count; ++k) {
    StateId st = pick(w.size());
    const int how = pick(10);
    if (how < 2) {
      st = inst.problem.start;
    } else if (how < 4) {
      st = used[static_cast<std::size_t>(pick(static_cast<int>(used.size())))];
    } else if (how < 7) {
      const StateId base = used[static_cast<std::size_t>(pick(static_cast<int>(used.size())))];
      const auto out = w.out(base);
      if (!out.empty()) st = out[static_cast<std::size_t>(pick(static_cast<int>(out.size())))].to;
    }
    used.push_back(st);
    // Many terms need roomier windows, or nearly every instance would be infeasible.
    const bool many = max_terms > 4;
    const bool always = chance(many ? 0.15 : 0.35);
    const Tick lo = pick(static_cast<int>(inst.problem.start_tick) + 12 * s + 6);
    const Tick hi = lo + pick(always ? 3 * s + 2 : (many ? 30 : 8) * s + 4);
    inst.problem.terms.push_back({always ? TermKind::Always : TermKind::Eventually, st, lo, hi});
  }
}

RandomInstance random_grid_instance(std::uint64_t seed, int min_terms, int max_terms, int max_side = 12) {
  std::mt19937_64 rng(seed);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  RandomInstance inst;
  for (;;) {
    const int rows = pick(6, max_side);
    const int cols = pick(6, max_side);
    const double density = std::uniform_real_distribution<double>(0.0, 0.3)(rng);
    std::vector<bool> blocked(static_cast<std::size_t>(rows * cols));
    for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = std::bernoulli_distribution(density)(rng);
    const Grid grid(rows, cols, std::move(blocked));
    const int step = pick(1, 3);
    const Cell start{pick(0, rows - 1), pick(0, cols - 1)};
    if (!grid.is_free(start)) continue;
    if (std::bernoulli_distribution(0.25)(rng)) {
      const Region r{"W", std::max(0, start.row - pick(1, 4)), std::min(rows - 1, start.row + pick(1, 4)),
                     std::max(0, start.col - pick(1, 4)), std::min(cols - 1, start.col + pick(1, 4))};
      const std::vector<bool> mask = r.mask(grid);
      inst.wts = std::make_unique<Wts>(Wts::from_grid(grid, step, &mask));
    } else {
      inst.wts = std::make_unique<Wts>(Wts::from_grid(grid, step));
    }
    inst.problem.wts = inst.wts.get();
    inst.problem.start = *inst.wts->find(start);
    break;
  }
  add_random_terms(inst, rng, min_terms, max_terms);
  return inst;
}

/// A random directed WTS with transition weights 1..3.
RandomInstance random_weighted_instance(std::uint64_t seed, int min_terms, int max_terms) {
  std::mt19937_64 rng(seed);
  auto pick = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  RandomInstance inst;
  inst.wts = std::make_unique<Wts>(pick(1, 3));
  const int n = pick(3, 12);
  for (int i = 0; i < n; ++i) inst.wts->add_state({i, 0});
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (i != j && std::bernoulli_distribution(2.5 / n)(rng)) inst.wts->add_transition(i, j, pick(1, 3));
  inst.problem.wts = inst.wts.get();
  inst.problem.start = pick(0, n - 1);
  add_random_terms(inst, rng, min_terms, max_terms);
  return inst;
}

std::string dump(const SynthesisProblem& p) {
  std::string s = "start " + to_string(p.wts->label(p.start)) + " at " + std::to_string(p.start_tick) + ", step " +
                  std::to_string(p.wts->step_ticks()) + ":";
  for (const TimedTerm& t : p.terms)
    s += std::string(t.kind == TermKind::Eventually ? " F[" : " G[") + std::to_string(t.lo) + "," +
         std::to_string(t.hi) + "]" + to_string(p.wts->label(t.state));
  return s;
}

/// The conflict must be infeasible and minimal, by the oracle's account.
void expect_minimal_conflict(const SynthesisProblem& p, const std::vector<int>& conflict) {
  auto sub = [&](int skip) {
    SynthesisProblem q = p;
    q.terms.clear();
    for (int i : conflict)
      if (i != skip) q.terms.push_back(p.terms[static_cast<std::size_t>(i)]);
    return q;
  };
  ASSERT_FALSE(conflict.empty());
  EXPECT_FALSE(synthesize_brute_force(sub(-1)).ok()) << "conflict subset is feasible";
  for (int i : conflict) EXPECT_TRUE(synthesize_brute_force(sub(i)).ok()) << "conflict not minimal without " << i;
}

/// Compares synthesize() with the oracle on `grid` grid and `weighted` weighted instances;
/// returns the number of feasible ones. Every plan from either is validated.
int compare_random(std::uint64_t base, int grid, int weighted, int min_terms, int max_terms, int max_side) {
  int feasible = 0;
  for (int i = 0; i < grid + weighted; ++i) {
    const std::uint64_t seed = base + static_cast<std::uint64_t>(i);
    const RandomInstance inst = i < grid ? random_grid_instance(seed, min_terms, max_terms, max_side)
                                         : random_weighted_instance(seed, min_terms, max_terms);
    const SynthesisProblem& p = inst.problem;
    SCOPED_TRACE("seed " + std::to_string(seed) + (i < grid ? " (grid): " : " (weighted): ") + dump(p));
    const auto fast = synthesize(p);
    const auto slow = synthesize_brute_force(p);
    EXPECT_EQ(fast.ok(), slow.ok()) << (fast.ok() ? "only synthesize found a plan" : fast.error().reason);
    if (fast.ok() != slow.ok()) return -1;
    for (const auto* r : {&fast, &slow}) {
      if (!r->ok()) continue;
      EXPECT_TRUE(obeys_motion(p, r->value()));
      EXPECT_TRUE(satisfies(p, r->value()));
    }
    if (fast.ok()) {
      ++feasible;
    } else {
      expect_minimal_conflict(p, fast.error().conflict);
      EXPECT_FALSE(fast.error().reason.empty());
    }
    if (::testing::Test::HasFailure()) return -1;
  }
  return feasible;
}

TEST(SynthRandom, AgreesWithBruteForceAndEveryPlanHolds) {
  constexpr int kGrid = 2000;
  constexpr int kWeighted = 600;
  const int feasible = compare_random(0x5eed0000ULL, kGrid, kWeighted, 1, 4, 12);
  ASSERT_GE(feasible, 0);
  std::cout << "[ synth ] " << kGrid + kWeighted << " instances (1-4 terms) agree: " << feasible << " feasible, "
            << kGrid + kWeighted - feasible << " infeasible\n";
  EXPECT_GT(feasible, (kGrid + kWeighted) / 5);
  EXPECT_GT(kGrid + kWeighted - feasible, (kGrid + kWeighted) / 5);
}

// 7+ F terms also take the depth-first fast path before the DP.
TEST(SynthRandom, ManyTermsAgreeWithBruteForce) {
  constexpr int kGrid = 120;
  constexpr int kWeighted = 120;
  const int feasible = compare_random(0x7e4d0000ULL, kGrid, kWeighted, 7, 8, 8);
  ASSERT_GE(feasible, 0);
  std::cout << "[ synth ] " << kGrid + kWeighted << " instances (7-8 terms) agree: " << feasible << " feasible, "
            << kGrid + kWeighted - feasible << " infeasible\n";
  EXPECT_GT(feasible, (kGrid + kWeighted) / 10);
}


/// The step at which `plan` settles every term of `p` (F: first visit inside the clipped
/// window, the parked tail counted; G: its end), computed from the path alone.
Tick settle_epoch(const SynthesisProblem& p, const Plan& plan) {
  const Tick s = p.wts->step_ticks();
  const auto n = static_cast<Tick>(plan.path.size());
  Tick last = p.start_tick;
  for (const TimedTerm& t : p.terms) {
    const Tick lo = std::max(t.lo, p.start_tick);
    if (lo > t.hi) continue;
    if (t.kind == TermKind::Always) {
      if (t.hi < kTickInfinity) last = std::max(last, t.hi);
      continue;
    }
    Tick k = lo;
    while (k - p.start_tick < n - 1 && k <= t.hi && plan.path[static_cast<std::size_t>(k - p.start_tick)] != t.state) ++k;
    last = std::max(last, std::max(k, lo));
  }
  return last / s;
}

// The DP settles earliest: never later than the oracle's run (any satisfying run would do),
// unbounded windows included; and the anytime search alone (exact limit 0) agrees with the
// oracle whenever it decides, its runs checked by the monitor.
TEST(SynthRandom, EarliestAndAnytimeAgreeWithBruteForceUnboundedWindowsIncluded) {
  int decided = 0, feasible = 0;
  for (int i = 0; i < 1200; ++i) {
    const std::uint64_t seed = 0x5e771e00ULL + static_cast<std::uint64_t>(i);
    RandomInstance inst = i % 4 == 3 ? random_weighted_instance(seed, 1, 5) : random_grid_instance(seed, 1, 5, 9);
    std::mt19937_64 rng(seed ^ 0xabcdefULL);
    for (TimedTerm& t : inst.problem.terms)
      if (std::bernoulli_distribution(0.15)(rng)) t.hi = kTickInfinity;
    const SynthesisProblem& p = inst.problem;
    SCOPED_TRACE("seed " + std::to_string(seed) + ": " + dump(p));
    const auto fast = synthesize(p);
    const auto slow = synthesize_brute_force(p);
    ASSERT_EQ(fast.ok(), slow.ok()) << (fast.ok() ? "only synthesize found a plan" : fast.error().reason);
    if (fast.ok()) {
      ++feasible;
      EXPECT_TRUE(fast->earliest);
      EXPECT_TRUE(obeys_motion(p, *fast));
      EXPECT_TRUE(satisfies(p, *fast));
      EXPECT_LE(settle_epoch(p, *fast), settle_epoch(p, *slow));
    }
    SynthesisProblem anytime = p;
    anytime.limits.max_exact_eventually = 0;
    const auto any = synthesize(anytime);
    if (any.ok() || !any.error().out_of_budget) {
      ++decided;
      EXPECT_EQ(any.ok(), slow.ok());
      if (any.ok()) {
        EXPECT_TRUE(obeys_motion(p, *any));
        EXPECT_TRUE(satisfies(p, *any));
      }
    }
    if (::testing::Test::HasFailure()) return;
  }
  std::cout << "[ synth ] 1200 instances with unbounded windows: " << feasible << " feasible; the anytime search alone "
            << "decided " << decided << "\n";
  EXPECT_GT(feasible, 200);
  EXPECT_GT(decided, 1000);
}

// ---------------------------------------------------------------- unbounded windows

TEST_F(SynthTest, UnboundedAlwaysParksOnItsCell) {
  const StateId s = at(w1_, 0, 0);
  const StateId c = at(w1_, 2, 3);
  auto r = checked({&w1_, s, 0, {gterm(c, 6, kTickInfinity)}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->path.back(), c);
  EXPECT_EQ(r->path.size(), 7U);  // to the window's start; parked on c after that
  // Nothing can follow it on another cell, and two of them on different cells conflict.
  EXPECT_FALSE(checked({&w1_, s, 0, {gterm(c, 6, kTickInfinity), fterm(s, 20, 30)}}).ok());
  EXPECT_FALSE(checked({&w1_, s, 0, {gterm(c, 6, kTickInfinity), gterm(s, 40, kTickInfinity)}}).ok());
  // Before it, anything reachable in time.
  EXPECT_TRUE(checked({&w1_, s, 0, {fterm(at(w1_, 0, 5), 0, 8), gterm(c, 14, kTickInfinity)}}).ok());
}

TEST_F(SynthTest, UnboundedEventuallyIsMetSomeTime) {
  const StateId s = at(w1_, 0, 0);
  const StateId far = at(w1_, 2, 5);
  auto r = checked({&w1_, s, 0, {fterm(far, 0, kTickInfinity), gterm(s, 0, 10)}});
  ASSERT_TRUE(r.ok());
  EXPECT_EQ(r->path.back(), far);
  // An unbounded F after an unbounded G on the same cell is implied; on another cell it is lost.
  EXPECT_TRUE(checked({&w1_, s, 0, {gterm(far, 20, kTickInfinity), fterm(far, 30, kTickInfinity)}}).ok());
  EXPECT_FALSE(checked({&w1_, s, 0, {gterm(far, 20, kTickInfinity), fterm(s, 30, kTickInfinity)}}).ok());
}

}  // namespace
}  // namespace mitl
