// Tests of the centralized baseline (central.hpp). Every Found plan is checked twice, by
// independent means: mitl::Monitor evaluates the mission formula over the returned joint run,
// and check_motion() replays the motion rules of wts.hpp. Feasibility is compared with a naive
// tick-by-tick reference search written here and, on one-robot instances, with the
// single-robot planner synthesize() and its brute-force oracle. Unbounded windows
// (hi = kTickInfinity) are judged on the parked tail by the monitor.
#include "mitl/planning/central.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <numeric>
#include <random>
#include <set>
#include <tuple>

#include "mitl/planning/central_scenario.hpp"
#include "mitl/base/error.hpp"
#include "mitl/formula/formula.hpp"
#include "mitl/model/grid.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/planning/synth.hpp"

namespace mitl {
namespace {

Grid open_grid(int rows, int cols) { return Grid(rows, cols, std::vector<bool>(static_cast<std::size_t>(rows * cols), false)); }

/// Mask of the cells with col_lo <= col <= col_hi.
std::vector<bool> columns(const Grid& g, int col_lo, int col_hi) {
  std::vector<bool> m(static_cast<std::size_t>(g.size()), false);
  for (int r = 0; r < g.rows(); ++r)
    for (int c = col_lo; c <= col_hi; ++c) m[static_cast<std::size_t>(g.index({r, c}))] = true;
  return m;
}

StateId at(const Wts& w, Cell c) {
  auto s = w.find(c);
  if (!s) throw InvalidArgument("test: cell not in the Wts");
  return *s;
}

JointTerm term(TermKind kind, Tick lo, Tick hi, std::vector<JointAtom> atoms) {
  return JointTerm{kind, lo, hi, std::move(atoms)};
}

constexpr Tick kInf = kTickInfinity;

bool unbounded(const JointTerm& t) { return t.hi >= kInf; }

/// T0: the latest of start_tick, every finite window end and every unbounded window start.
Tick settling_tick(const CentralProblem& p) {
  Tick t0 = p.start_tick;
  for (const JointTerm& t : p.terms) t0 = std::max(t0, unbounded(t) ? t.lo : t.hi);
  return t0;
}

/// The mission as a formula, for the monitor (bounds in ticks, ticks_per_unit = 1).
Formula mission_formula(const CentralProblem& p) {
  std::vector<Formula> items;
  for (const JointTerm& t : p.terms) {
    std::vector<Formula> atoms;
    for (const JointAtom& a : t.atoms) {
      const CentralRobot& r = p.robots[static_cast<std::size_t>(a.robot)];
      atoms.push_back(make_atom(r.name, r.wts->label(a.state)));
    }
    const Interval iv{TimeValue{t.lo, 0}, unbounded(t) ? TimeValue::infinity() : TimeValue{t.hi, 0}};
    const Formula body = make_conjunction(atoms);
    items.push_back(t.kind == TermKind::Eventually ? make_eventually(iv, body) : make_always(iv, body));
  }
  return make_conjunction(items);
}

/// Dense run from tick 0: the start cell before start_tick, then the returned path.
JointRun joint_run(const CentralProblem& p, const CentralResult& r) {
  JointRun run;
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    const CentralRobot& robot = p.robots[i];
    std::vector<Cell> cells(static_cast<std::size_t>(p.start_tick), robot.wts->label(robot.start));
    for (StateId s : r.paths[i]) cells.push_back(robot.wts->label(s));
    run.paths[robot.name] = cells;
  }
  return run;
}

/// Motion rules: a change of state at tick t must be the arrival of a transition of w steps
/// begun at a boundary b = t - w*step >= start_tick, with no other change since b.
::testing::AssertionResult check_motion(const CentralProblem& p, const CentralResult& r) {
  if (r.paths.size() != p.robots.size()) return ::testing::AssertionFailure() << "wrong number of paths";
  for (std::size_t i = 0; i < p.robots.size(); ++i) {
    const Wts& w = *p.robots[i].wts;
    const auto& path = r.paths[i];
    if (path.empty() || path[0] != p.robots[i].start) return ::testing::AssertionFailure() << "robot " << i << " bad start";
    Tick last_change = p.start_tick;
    for (std::size_t k = 1; k < path.size(); ++k) {
      if (path[k] == path[k - 1]) continue;
      const Tick t = p.start_tick + static_cast<Tick>(k);
      bool ok = false;
      for (const Transition& tr : w.out(path[k - 1])) {
        const Tick b = t - static_cast<Tick>(tr.steps) * w.step_ticks();
        ok = ok || (tr.to == path[k] && b >= last_change && b % w.step_ticks() == 0);
      }
      if (!ok) return ::testing::AssertionFailure() << "robot " << i << " illegal change at tick " << t;
      last_change = t;
    }
  }
  return ::testing::AssertionSuccess();
}

/// Found-plan validation: the right length (up to the end of the last window; with unbounded
/// windows at least up to the settling tick, the same for every robot), legal motion, and the
/// monitor accepts the mission (unbounded windows on the parked tail).
void expect_valid(const CentralProblem& p, const CentralResult& r) {
  ASSERT_EQ(r.status, CentralStatus::Found);
  const Tick horizon = settling_tick(p);
  const bool any_unbounded = std::any_of(p.terms.begin(), p.terms.end(), unbounded);
  for (const auto& path : r.paths) {
    if (any_unbounded) {
      EXPECT_GE(static_cast<Tick>(path.size()), horizon - p.start_tick + 1);
      EXPECT_EQ(path.size(), r.paths.front().size());
    } else {
      EXPECT_EQ(static_cast<Tick>(path.size()), horizon - p.start_tick + 1);
    }
  }
  EXPECT_TRUE(check_motion(p, r));
  const Monitor monitor(joint_run(p, r), 1);
  EXPECT_TRUE(monitor.holds(mission_formula(p), 0)) << to_string(mission_formula(p));
}

/// Naive reference: explicit per-tick search over (per robot: state, transit target, arrival
/// tick; satisfied F set), using the Wts transitions directly (no unrolling, no pruning).
/// Unbounded windows without any horizon argument: from the settling tick T0 on, a state with
/// every F met (having passed every G at that tick) parks and wins; after T0 nothing depends on
/// time but the phase of the step boundaries, so the search stops when no state (arrival
/// relative to now, phase modulo the steps' lcm) is new.
bool reference_feasible(const CentralProblem& p) {
  using Local = std::tuple<int, int, Tick>;  // state, target (-1 at rest), arrival
  using State = std::pair<std::vector<Local>, unsigned>;
  const Tick horizon = settling_tick(p);
  const bool any_unbounded = std::any_of(p.terms.begin(), p.terms.end(), unbounded);
  Tick period = 1;
  for (const CentralRobot& r : p.robots) period = std::lcm(period, static_cast<Tick>(r.wts->step_ticks()));
  std::set<std::pair<State, Tick>> seen;  // after T0: (state with relative arrivals, phase)
  std::set<State> frontier;
  std::vector<Local> init;
  for (const CentralRobot& r : p.robots) init.emplace_back(r.start, -1, 0);
  frontier.insert({init, 0u});
  const unsigned all = (1u << p.terms.size()) - 1;
  for (Tick t = p.start_tick;; ++t) {
    std::set<State> checked;
    for (auto [locals, mask] : frontier) {
      bool alive = true;
      for (std::size_t j = 0; j < p.terms.size(); ++j) {
        const JointTerm& term = p.terms[j];
        if (t < term.lo || t > term.hi) continue;
        bool holds = true;
        for (const JointAtom& a : term.atoms) holds = holds && std::get<0>(locals[static_cast<std::size_t>(a.robot)]) == a.state;
        if (term.kind == TermKind::Always && !holds) alive = false;
        if (term.kind == TermKind::Eventually && holds) mask |= 1u << j;
      }
      for (std::size_t j = 0; j < p.terms.size(); ++j)
        if (p.terms[j].kind == TermKind::Always) mask |= 1u << j;  // G bits: survival is the test
      if (alive) checked.insert({locals, mask});
    }
    if (t >= horizon) {
      for (const auto& s : checked)
        if (s.second == all) return true;
      if (!any_unbounded) return false;
    }
    if (t > horizon) {  // time-invariant from here on: keep only configurations not seen yet
      std::set<State> fresh;
      for (const auto& [locals, mask] : checked) {
        std::vector<Local> rel = locals;
        for (auto& [s, target, arrive] : rel)
          if (target >= 0) arrive -= t;
        if (seen.insert({{rel, mask}, t % period}).second) fresh.insert({locals, mask});
      }
      if (fresh.empty()) return false;
      checked = std::move(fresh);
    }
    std::set<State> next;
    for (const auto& [locals, mask] : checked) {
      std::vector<std::vector<Local>> options(locals.size());
      for (std::size_t i = 0; i < locals.size(); ++i) {
        const auto [s, target, arrive] = locals[i];
        const Wts& w = *p.robots[i].wts;
        if (target >= 0) {
          options[i].push_back(arrive == t + 1 ? Local{target, -1, 0} : locals[i]);
          continue;
        }
        options[i].push_back(locals[i]);
        if (t % w.step_ticks() != 0) continue;
        for (const Transition& tr : w.out(s)) {
          const Tick arr = t + static_cast<Tick>(tr.steps) * w.step_ticks();
          options[i].push_back(arr == t + 1 ? Local{tr.to, -1, 0} : Local{s, tr.to, arr});
        }
      }
      std::vector<std::size_t> pick(locals.size(), 0);
      for (;;) {
        std::vector<Local> combo;
        for (std::size_t i = 0; i < locals.size(); ++i) combo.push_back(options[i][pick[i]]);
        next.insert({combo, mask});
        std::size_t i = 0;
        while (i < pick.size() && ++pick[i] == options[i].size()) pick[i++] = 0;
        if (i == pick.size()) break;
      }
    }
    frontier = std::move(next);
  }
}

CentralOptions options(double deadline_s, std::size_t max_states) {
  CentralOptions o;
  o.deadline_s = deadline_s;
  o.max_states = max_states;
  return o;
}
CentralOptions generous() { return options(30.0, 50'000'000); }

TEST(Central, MeetInWindow) {
  const Grid g = open_grid(3, 5);
  const Wts w = Wts::from_grid(g, 1);
  CentralProblem p{{{"R1", &w, at(w, {0, 0})}, {"R2", &w, at(w, {0, 4})}},
                   {term(TermKind::Eventually, 4, 6, {{0, at(w, {1, 2})}, {1, at(w, {1, 2})}})}};
  const CentralResult r = synthesize_central(p, generous());
  expect_valid(p, r);
  EXPECT_GT(r.states_explored, 0u);
  EXPECT_GT(r.synthesis_us, 0.0);
  // Both need 3 moves to (1,2): a window ending at tick 2 is too early.
  p.terms[0].lo = 0;
  p.terms[0].hi = 2;
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  p.terms[0].hi = 3;
  expect_valid(p, synthesize_central(p, generous()));
}

TEST(Central, AlwaysMeetWithOwnTerms) {
  const Grid g = open_grid(4, 4);
  const Wts w = Wts::from_grid(g, 1);
  const StateId meet = at(w, {2, 2});
  CentralProblem p{{{"R1", &w, at(w, {0, 0})}, {"R2", &w, at(w, {3, 3})}},
                   {term(TermKind::Always, 6, 8, {{0, meet}, {1, meet}}),
                    term(TermKind::Eventually, 0, 3, {{0, at(w, {0, 3})}}),
                    term(TermKind::Always, 1, 2, {{1, at(w, {3, 2})}})}};
  expect_valid(p, synthesize_central(p, generous()));
  // R1 is on (0,3) at tick 3 at the earliest and 3 more moves from (2,2): a G from 5 is too early.
  p.terms[0].lo = 5;
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
}

TEST(Central, MeetInfeasibleWhenRegionsTooFar) {
  // Two side-by-side 3x3 regions; both robots may use the union, but R2 starts at the far side.
  const Grid g = open_grid(3, 6);
  const auto left = columns(g, 0, 2);
  const Wts w1 = Wts::from_grid(g, 1, &left);
  const Wts both = Wts::from_grid(g, 1);
  CentralProblem p{{{"R1", &w1, at(w1, {0, 0})}, {"R2", &both, at(both, {2, 5})}},
                   {term(TermKind::Eventually, 0, 4, {{0, at(w1, {1, 1})}, {1, at(both, {1, 1})}})}};
  // R2 needs 1 + 4 moves to (1,1): a window ending at tick 4 is too early, one ending at 5 is not.
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  p.terms[0].hi = 5;
  expect_valid(p, synthesize_central(p, generous()));
}

TEST(Central, DifferentStepTicks) {
  const Grid g = open_grid(1, 5);
  const Wts fast = Wts::from_grid(g, 1);
  const Wts slow = Wts::from_grid(g, 3);
  const StateId c2 = at(fast, {0, 2});
  CentralProblem p{{{"R1", &fast, at(fast, {0, 0})}, {"R2", &slow, at(slow, {0, 4})}},
                   {term(TermKind::Eventually, 0, 5, {{0, c2}, {1, at(slow, {0, 2})}})}};
  // R2 arrives at (0,2) at tick 6 at the earliest.
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  p.terms[0].hi = 6;
  expect_valid(p, synthesize_central(p, generous()));
  // From start_tick 1, R2's first boundary is 3: arrivals at 6 and 9.
  p.start_tick = 1;
  p.terms[0] = term(TermKind::Eventually, 1, 8, {{0, c2}, {1, at(slow, {0, 2})}});
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  p.terms[0].hi = 9;
  expect_valid(p, synthesize_central(p, generous()));
  // G on R1 at (0,1) over [2,7] while R2 walks: R1 must wait in place, step changes interleave.
  p.terms.push_back(term(TermKind::Always, 2, 7, {{0, at(fast, {0, 1})}}));
  expect_valid(p, synthesize_central(p, generous()));
}

TEST(Central, MultiStepTransitions) {
  Wts w(2);
  const StateId a = w.add_state({0, 0});
  const StateId b = w.add_state({0, 1});
  const StateId c = w.add_state({0, 2});
  w.add_transition(a, b, 3);  // 6 ticks
  w.add_transition(a, c, 1);
  w.add_transition(c, b, 1);
  w.add_transition(b, a, 1);
  CentralProblem p{{{"R1", &w, a}}, {term(TermKind::Eventually, 0, 3, {{0, b}})}};
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  p.terms[0].hi = 4;  // a -> c -> b: 2 + 2 ticks
  expect_valid(p, synthesize_central(p, generous()));
  // Must stay on a over [0,3]; via c it arrives at 4 + 2 + 2 = 8, directly at 0 + 6 = 6, and the
  // long transition keeps the robot on a until it arrives.
  p.terms = {term(TermKind::Always, 0, 5, {{0, a}}), term(TermKind::Eventually, 6, 6, {{0, b}})};
  const CentralResult r = synthesize_central(p, generous());
  expect_valid(p, r);
  ASSERT_EQ(r.paths.size(), 1u);
  EXPECT_EQ(r.paths[0][6], b);
}

TEST(Central, StartTickClipsAndDropsTerms) {
  const Grid g = open_grid(2, 3);
  const Wts w = Wts::from_grid(g, 1);
  CentralProblem p{{{"R1", &w, at(w, {0, 0})}},
                   {term(TermKind::Always, 0, 2, {{0, at(w, {1, 2})}}),       // entirely in the past
                    term(TermKind::Always, 3, 6, {{0, at(w, {0, 0})}}),       // in progress
                    term(TermKind::Eventually, 5, 9, {{0, at(w, {1, 2})}})},
                   4};
  const CentralResult r = synthesize_central(p, generous());
  ASSERT_EQ(r.status, CentralStatus::Found);
  ASSERT_EQ(r.paths[0].size(), 6u);  // ticks 4..9
  EXPECT_TRUE(check_motion(p, r));
  EXPECT_EQ(r.paths[0][0], at(w, {0, 0}));
  EXPECT_EQ(r.paths[0][2], at(w, {0, 0}));  // tick 6 still pinned
  EXPECT_EQ(r.paths[0][5], at(w, {1, 2}));  // 3 moves from tick 6
}

TEST(Central, TrivialAndContradictoryMissions) {
  const Grid g = open_grid(2, 2);
  const Wts w = Wts::from_grid(g, 1);
  CentralProblem p{{{"R1", &w, 0}, {"R2", &w, 3}}, {}};
  CentralResult r = synthesize_central(p, generous());
  ASSERT_EQ(r.status, CentralStatus::Found);
  EXPECT_EQ(r.paths, (std::vector<std::vector<StateId>>{{0}, {3}}));
  p.terms = {term(TermKind::Always, 2, 4, {{0, 1}}), term(TermKind::Always, 4, 5, {{0, 2}})};
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  p.terms = {term(TermKind::Eventually, 2, 4, {{0, 1}, {0, 2}})};
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
}

TEST(Central, RejectsMalformedProblems) {
  const Grid g = open_grid(2, 2);
  const Wts w = Wts::from_grid(g, 1);
  const CentralOptions o = generous();
  EXPECT_THROW(synthesize_central(CentralProblem{{{"R1", nullptr, 0}}, {}}, o), InvalidArgument);
  EXPECT_THROW(synthesize_central(CentralProblem{{{"R1", &w, 7}}, {}}, o), InvalidArgument);
  EXPECT_THROW(synthesize_central(CentralProblem{{{"R1", &w, 0}}, {term(TermKind::Eventually, 0, 1, {{1, 0}})}}, o),
               InvalidArgument);
  EXPECT_THROW(synthesize_central(CentralProblem{{{"R1", &w, 0}}, {term(TermKind::Eventually, 0, 1, {{0, 9}})}}, o),
               InvalidArgument);
  EXPECT_THROW(synthesize_central(CentralProblem{{{"R1", &w, 0}}, {term(TermKind::Always, 3, 1, {{0, 0}})}}, o),
               InvalidArgument);
  EXPECT_THROW(synthesize_central(CentralProblem{{{"R1", &w, 0}}, {}, -1}, o), InvalidArgument);
}

TEST(Central, WideKeysAndSingleStateRobots) {
  // Ten robots on a 10x10 grid need 70 bits per joint state (two key words); one more robot
  // with a single state needs none. Each robot must step to the cell next to its start at tick
  // 1, which keeps the search to one joint state per layer.
  const Grid g = open_grid(10, 10);
  const Wts w = Wts::from_grid(g, 1);
  Wts lone(1);
  lone.add_state({0, 0});
  CentralProblem p;
  for (int i = 0; i < 10; ++i) {
    p.robots.push_back({"R" + std::to_string(i), &w, at(w, {i, 0})});
    p.terms.push_back(term(TermKind::Eventually, 1, 1, {{i, at(w, {i, 1})}}));
  }
  p.robots.push_back({"L", &lone, 0});
  p.terms.push_back(term(TermKind::Always, 2, 3, {{10, 0}, {0, at(w, {0, 1})}}));
  expect_valid(p, synthesize_central(p, generous()));
  // 40 robots (280 bits) do not pack; nor do 65 F terms.
  CentralProblem wide;
  for (int i = 0; i < 40; ++i) wide.robots.push_back({"R" + std::to_string(i), &w, 0});
  EXPECT_THROW(synthesize_central(wide, generous()), InvalidArgument);
  CentralProblem many{{{"R1", &w, 0}}, std::vector<JointTerm>(65, term(TermKind::Eventually, 0, 1, {{0, 0}}))};
  EXPECT_THROW(synthesize_central(many, generous()), InvalidArgument);
}

/// Four robots on a 10x10 grid with far, loose windows: far too many joint states to finish.
CentralProblem big_instance(const Wts& w) {
  CentralProblem p{{{"R1", &w, at(w, {0, 0})}, {"R2", &w, at(w, {0, 9})}, {"R3", &w, at(w, {9, 9})},
                    {"R4", &w, at(w, {9, 0})}},
                   {}};
  p.terms.push_back(term(TermKind::Eventually, 40, 60, {{0, at(w, {5, 5})}, {1, at(w, {5, 5})}}));
  p.terms.push_back(term(TermKind::Eventually, 40, 60, {{2, at(w, {4, 4})}, {3, at(w, {4, 4})}}));
  p.terms.push_back(term(TermKind::Eventually, 30, 60, {{0, at(w, {9, 9})}}));
  return p;
}

TEST(Central, TinyDeadlineTimesOut) {
  const Grid g = open_grid(10, 10);
  const Wts w = Wts::from_grid(g, 1);
  const auto t0 = std::chrono::steady_clock::now();
  const CentralResult r = synthesize_central(big_instance(w), options(0.01, 1'000'000'000));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.status, CentralStatus::TimedOut);
  EXPECT_LT(s, 2.0);
  EXPECT_GT(r.states_explored, 0u);
}

TEST(Central, TinyMaxStatesIsOutOfMemory) {
  const Grid g = open_grid(10, 10);
  const Wts w = Wts::from_grid(g, 1);
  const CentralResult r = synthesize_central(big_instance(w), options(60.0, 1000));
  EXPECT_EQ(r.status, CentralStatus::OutOfMemory);
  EXPECT_LE(r.states_explored, 1000u);
}

/// Random tiny instance: 3x3..4x4 grid (3x3 for 3 robots) with some obstacles, robots with step
/// 1 or 2, sometimes confined to part of the grid or given extra multi-step transitions, 1-3
/// terms over random robot subsets, each unbounded ([lo, inf)) with probability unbounded_pct
/// percent. Windows start at or after start_tick so the padded run the monitor sees is
/// constrained exactly like the planner's.
struct RandomCase {
  Grid grid;
  std::vector<Wts> wts;
  CentralProblem problem;
};

RandomCase random_case(std::mt19937& rng, int robots, int unbounded_pct = 0) {
  auto uni = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  const int rows = robots == 2 ? uni(3, 4) : 3;
  const int cols = robots == 2 ? uni(3, 4) : 3;
  const std::vector<Cell> starts{{0, 0}, {rows - 1, cols - 1}, {0, cols - 1}};
  std::vector<bool> blocked(static_cast<std::size_t>(rows * cols), false);
  for (std::size_t k = 0; k < blocked.size(); ++k) blocked[k] = uni(0, 99) < 15;
  for (const Cell& c : starts) blocked[static_cast<std::size_t>(c.row * cols + c.col)] = false;
  RandomCase rc{Grid(rows, cols, blocked), {}, {}};
  const Grid& g = rc.grid;
  for (int i = 0; i < robots; ++i) {
    const int step = uni(1, 2);
    if (i < 2 && uni(0, 3) == 0) {
      // Robot 0 gets the left part, robot 1 the right part (each containing its start corner).
      const auto mask = i == 0 ? columns(g, 0, cols / 2) : columns(g, cols / 2, cols - 1);
      rc.wts.push_back(Wts::from_grid(g, step, &mask));
    } else {
      rc.wts.push_back(Wts::from_grid(g, step));
    }
    Wts& w = rc.wts.back();
    if (uni(0, 2) == 0)
      for (int e = uni(1, 3); e > 0; --e) w.add_transition(uni(0, w.size() - 1), uni(0, w.size() - 1), uni(2, 3));
  }
  CentralProblem& p = rc.problem;
  p.start_tick = uni(0, 2);
  for (int i = 0; i < robots; ++i) {
    const Wts& w = rc.wts[static_cast<std::size_t>(i)];
    p.robots.push_back({"R" + std::to_string(i + 1), &w, at(w, starts[static_cast<std::size_t>(i)])});
  }
  const int nterms = uni(1, 3);
  for (int k = 0; k < nterms; ++k) {
    JointTerm t;
    t.kind = uni(0, 1) ? TermKind::Eventually : TermKind::Always;
    t.lo = p.start_tick + uni(0, 6);
    t.hi = t.lo + uni(0, t.kind == TermKind::Always ? 2 : 4);
    if (unbounded_pct > 0 && uni(0, 99) < unbounded_pct) t.hi = kInf;  // no draw otherwise: same seeds
    const int who = uni(1, (1 << robots) - 1);  // non-empty subset of the robots
    for (int i = 0; i < robots; ++i) {
      if (!(who >> i & 1)) continue;
      const Wts& w = rc.wts[static_cast<std::size_t>(i)];
      t.atoms.push_back({i, uni(0, w.size() - 1)});
    }
    p.terms.push_back(t);
  }
  return rc;
}

void agree_with_reference(std::uint32_t seed, int robots, int cases, int min_each, int unbounded_pct = 0) {
  std::mt19937 rng(seed);
  int found = 0;
  int infeasible = 0;
  int with_unbounded = 0;
  for (int n = 0; n < cases; ++n) {
    RandomCase rc = random_case(rng, robots, unbounded_pct);
    with_unbounded += std::any_of(rc.problem.terms.begin(), rc.problem.terms.end(), unbounded) ? 1 : 0;
    // Moving the case may move the Wts vector's owner: re-point the robots at the elements.
    for (std::size_t i = 0; i < rc.wts.size(); ++i) rc.problem.robots[i].wts = &rc.wts[i];
    const bool expected = reference_feasible(rc.problem);
    const CentralResult r = synthesize_central(rc.problem, generous());
    ASSERT_TRUE(r.status == CentralStatus::Found || r.status == CentralStatus::Infeasible) << "case " << n;
    ASSERT_EQ(r.status == CentralStatus::Found, expected) << "case " << n << ": " << to_string(mission_formula(rc.problem));
    if (expected) {
      ++found;
      expect_valid(rc.problem, r);
      if (::testing::Test::HasFailure()) FAIL() << "case " << n;
    } else {
      ++infeasible;
    }
  }
  // The generator must exercise both outcomes for the comparison to mean anything.
  EXPECT_GE(found, min_each);
  EXPECT_GE(infeasible, min_each);
  if (unbounded_pct > 0) {
    EXPECT_GE(with_unbounded, cases / 2);
  }
}

TEST(Central, AgreesWithNaiveReferenceOnRandomTwoRobotInstances) { agree_with_reference(20240611, 2, 400, 60); }

TEST(Central, AgreesWithNaiveReferenceOnRandomThreeRobotInstances) { agree_with_reference(7, 3, 100, 15); }

TEST(Central, AgreesWithNaiveReferenceOnRandomUnboundedTwoRobotInstances) {
  agree_with_reference(4242, 2, 400, 60, 40);
}

TEST(Central, AgreesWithNaiveReferenceOnRandomUnboundedThreeRobotInstances) { agree_with_reference(99, 3, 100, 15, 40); }

// ---- Unbounded windows: F[a,inf) and G[a,inf) (hi = kTickInfinity) ----

/// The robot's path with the parked tail made explicit: its state at absolute tick t.
StateId state_at(const CentralProblem& p, const CentralResult& r, std::size_t robot, Tick t) {
  const auto& path = r.paths.at(robot);
  const auto k = static_cast<std::size_t>(std::min<Tick>(t - p.start_tick, static_cast<Tick>(path.size()) - 1));
  return path[k];
}

TEST(Central, UnboundedAlwaysParks) {
  const Grid g = open_grid(1, 5);
  const Wts w = Wts::from_grid(g, 1);
  const StateId c2 = at(w, {0, 2});
  CentralProblem p{{{"R1", &w, at(w, {0, 0})}}, {term(TermKind::Always, 3, kInf, {{0, c2}})}};
  CentralResult r = synthesize_central(p, generous());
  ASSERT_NO_FATAL_FAILURE(expect_valid(p, r));
  ASSERT_EQ(r.paths[0].size(), 4u);  // ticks 0..3: T0 is the window's start
  EXPECT_EQ(r.paths[0].back(), c2);   // and it parks there
  // Two moves away from (0,2): a window opening at tick 1 is too early.
  p.terms[0].lo = 1;
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  // A finite visit elsewhere first, then park: (0,4) at tick 4 at the earliest, back at 6.
  p.terms = {term(TermKind::Eventually, 0, 4, {{0, at(w, {0, 4})}}), term(TermKind::Always, 6, kInf, {{0, c2}})};
  r = synthesize_central(p, generous());
  ASSERT_NO_FATAL_FAILURE(expect_valid(p, r));
  EXPECT_EQ(state_at(p, r, 0, 1'000'000), c2);
  p.terms[1].lo = 5;
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  // After the park begins nothing may lead elsewhere, however late.
  p.terms = {term(TermKind::Always, 2, kInf, {{0, at(w, {0, 1})}}), term(TermKind::Eventually, 50, 60, {{0, c2}})};
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  // A G[a,inf) whose window began before start_tick is clipped, not dropped.
  p = CentralProblem{{{"R1", &w, c2}}, {term(TermKind::Always, 0, kInf, {{0, c2}})}, 5};
  r = synthesize_central(p, generous());
  ASSERT_NO_FATAL_FAILURE(expect_valid(p, r));
  EXPECT_EQ(r.paths[0], std::vector<StateId>{c2});
  p.robots[0].start = at(w, {0, 1});
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
}

TEST(Central, UnboundedEventuallyMetLate) {
  const Grid g = open_grid(1, 5);
  const Wts w = Wts::from_grid(g, 2);
  const StateId c0 = at(w, {0, 0});
  const StateId c4 = at(w, {0, 4});
  // Pinned to (0,0) through tick 25: the first move may start at boundary 24 (in transit the
  // robot is still on its origin) and lands at 26, then three more of 2 ticks each: (0,4) at
  // tick 32 at the earliest, long after the F window opened and after every finite bound.
  CentralProblem p{{{"R1", &w, c0}},
                   {term(TermKind::Always, 0, 25, {{0, c0}}), term(TermKind::Eventually, 10, kInf, {{0, c4}})}};
  CentralResult r = synthesize_central(p, generous());
  ASSERT_NO_FATAL_FAILURE(expect_valid(p, r));
  ASSERT_EQ(r.paths[0].size(), 33u);  // ticks 0..32: the path runs on to the visit
  EXPECT_EQ(r.paths[0][25], c0);
  EXPECT_EQ(r.paths[0][26], at(w, {0, 1}));
  EXPECT_EQ(r.paths[0][31], at(w, {0, 3}));
  EXPECT_EQ(r.paths[0][32], c4);
  // Parking on the cell counts: on (0,4) early, the window opening at 1000 is met by the tail.
  p.terms = {term(TermKind::Eventually, 0, 8, {{0, c4}}), term(TermKind::Eventually, 1000, kInf, {{0, c4}})};
  r = synthesize_central(p, generous());
  ASSERT_NO_FATAL_FAILURE(expect_valid(p, r));
  EXPECT_EQ(r.paths[0].size(), 1001u);
  EXPECT_EQ(r.paths[0].back(), c4);
  // ...but not if it must be elsewhere at the end: on (0,4) at tick 1000 at the latest
  // departure, then four moves back to (0,0), where it parks from 1008.
  p.terms.push_back(term(TermKind::Always, 1008, kInf, {{0, c0}}));
  r = synthesize_central(p, generous());
  ASSERT_NO_FATAL_FAILURE(expect_valid(p, r));
  ASSERT_EQ(r.paths[0].size(), 1009u);
  EXPECT_EQ(r.paths[0][1000], c4);
  EXPECT_EQ(r.paths[0].back(), c0);
  p.terms.back().lo = 1007;
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  p.terms.back().lo = 1000;  // (0,4) and (0,0) at once from tick 1000 on
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  // One-way worlds: once on b there is no way back, and c is never reachable. Infeasible, and
  // decided at the horizon rather than by searching forever.
  Wts one_way(1);
  const StateId a = one_way.add_state({0, 0});
  const StateId b = one_way.add_state({0, 1});
  const StateId c = one_way.add_state({0, 2});
  one_way.add_transition(a, b, 3);
  CentralProblem q{{{"R1", &one_way, a}},
                   {term(TermKind::Eventually, 2, kInf, {{0, b}}), term(TermKind::Always, 7, kInf, {{0, a}})}};
  EXPECT_EQ(synthesize_central(q, generous()).status, CentralStatus::Infeasible);
  q.terms[1] = term(TermKind::Eventually, 7, kInf, {{0, a}});  // a at 7, then b: fine
  r = synthesize_central(q, generous());
  ASSERT_NO_FATAL_FAILURE(expect_valid(q, r));
  EXPECT_EQ(r.paths[0].back(), b);
  q.terms[1] = term(TermKind::Eventually, 0, kInf, {{0, c}});
  EXPECT_EQ(synthesize_central(q, generous()).status, CentralStatus::Infeasible);
  // On a through tick 5: the 3-step transition may start at 3 (in transit it is still on a).
  q.terms[1] = term(TermKind::Always, 0, 5, {{0, a}});
  r = synthesize_central(q, generous());
  ASSERT_NO_FATAL_FAILURE(expect_valid(q, r));
  ASSERT_EQ(r.paths[0].size(), 7u);
  EXPECT_EQ(r.paths[0][5], a);
  EXPECT_EQ(r.paths[0][6], b);
}

TEST(Central, TwoRobotsWithUnboundedTerms) {
  const Grid g = open_grid(3, 5);
  const Wts w1 = Wts::from_grid(g, 1);
  const Wts w2 = Wts::from_grid(g, 2);
  const StateId park1 = at(w1, {1, 2});
  CentralProblem p{{{"R1", &w1, at(w1, {0, 0})}, {"R2", &w2, at(w2, {2, 4})}},
                   {term(TermKind::Always, 4, kInf, {{0, park1}}),                                  // R1 parks
                    term(TermKind::Eventually, 6, kInf, {{0, park1}, {1, at(w2, {1, 3})}}),          // meet
                    term(TermKind::Eventually, 0, kInf, {{1, at(w2, {0, 4})}}),                      // R2 own
                    term(TermKind::Always, 20, kInf, {{1, at(w2, {2, 0})}}),                         // R2 parks
                    term(TermKind::Eventually, 9, kInf, {{0, park1}, {1, at(w2, {0, 4})}})}};        // late meet
  CentralResult r = synthesize_central(p, generous());
  ASSERT_NO_FATAL_FAILURE(expect_valid(p, r));
  EXPECT_EQ(r.paths[0].back(), park1);
  EXPECT_EQ(r.paths[1].back(), at(w2, {2, 0}));
  // The joint F[a,inf) must be met with both robots at once, after R1 parked.
  bool met = false;
  for (Tick t = 6; t < p.start_tick + static_cast<Tick>(r.paths[0].size()); ++t)
    met = met || (state_at(p, r, 0, t) == park1 && state_at(p, r, 1, t) == at(w2, {1, 3}));
  EXPECT_TRUE(met);
  // Both robots parked for good, on cells an unbounded joint F wants elsewhere once they are
  // parked: infeasible.
  p.terms.push_back(term(TermKind::Eventually, 25, kInf, {{0, park1}, {1, at(w2, {2, 1})}}));
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
  // Without R2's park that last meet is fine, after everything else.
  p.terms.erase(p.terms.begin() + 3);
  expect_valid(p, synthesize_central(p, generous()));
}

TEST(Central, ConflictingUnboundedAlwaysIsInfeasible) {
  const Grid g = open_grid(3, 3);
  const Wts w = Wts::from_grid(g, 1);
  CentralProblem p{{{"R1", &w, at(w, {0, 0})}, {"R2", &w, at(w, {2, 2})}},
                   {term(TermKind::Always, 2, kInf, {{0, at(w, {0, 1})}}),
                    term(TermKind::Always, 40, kInf, {{0, at(w, {1, 1})}}),
                    term(TermKind::Eventually, 0, kInf, {{1, at(w, {0, 2})}})}};
  const auto t0 = std::chrono::steady_clock::now();
  const CentralResult r = synthesize_central(p, generous());
  EXPECT_EQ(r.status, CentralStatus::Infeasible);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  // The same cell twice is one park, and R2 is free to go.
  p.terms[1].atoms[0].state = at(w, {0, 1});
  expect_valid(p, synthesize_central(p, generous()));
  // Two robots pinned by one joint G[a,inf), one of them by another G[a,inf) elsewhere.
  p.terms = {term(TermKind::Always, 3, kInf, {{0, at(w, {1, 1})}, {1, at(w, {1, 2})}}),
             term(TermKind::Always, 5, kInf, {{1, at(w, {2, 2})}})};
  EXPECT_EQ(synthesize_central(p, generous()).status, CentralStatus::Infeasible);
}

TEST(Central, HugeBoundsAreOutOfBudgetNotAHang) {
  const Grid g = open_grid(2, 2);
  const Wts w = Wts::from_grid(g, 1);
  const auto t0 = std::chrono::steady_clock::now();
  const Tick far = Tick{1} << 59;
  // A per-tick run to a window end or start near 2^59 cannot be returned: OutOfMemory at once.
  for (const JointTerm& t : {term(TermKind::Eventually, 0, far, {{0, 3}}), term(TermKind::Always, far, kInf, {{0, 3}}),
                             term(TermKind::Eventually, far, kInf, {{0, 3}}), term(TermKind::Always, kInf - 1, kInf, {{0, 0}})}) {
    CentralProblem p{{{"R1", &w, 0}}, {t, term(TermKind::Eventually, 0, kInf, {{0, 1}})}};
    const CentralResult r = synthesize_central(p, generous());
    EXPECT_EQ(r.status, CentralStatus::OutOfMemory);
    EXPECT_EQ(r.paths.size(), 0u);
  }
  // A late start is fine: only the length of the run counts. (The monitor sees the run from
  // start_tick on, where the clipped window F[0,inf) is F[0,inf) again.)
  CentralProblem late{{{"R1", &w, 0}}, {term(TermKind::Eventually, 0, kInf, {{0, 3}})}, kInf - 10};
  CentralResult r = synthesize_central(late, generous());
  ASSERT_EQ(r.status, CentralStatus::Found);
  EXPECT_TRUE(check_motion(late, r));
  EXPECT_EQ(r.paths[0].back(), 3);
  CentralProblem shifted = late;
  shifted.start_tick = 0;
  ASSERT_NO_FATAL_FAILURE(expect_valid(shifted, r));
  // max_path_ticks bounds the search past T0 too: a visit at tick 2 needs 3 ticks of path.
  CentralProblem p{{{"R1", &w, 0}}, {term(TermKind::Eventually, 0, kInf, {{0, 3}})}};
  CentralOptions tight = generous();
  tight.max_path_ticks = 2;
  EXPECT_EQ(synthesize_central(p, tight).status, CentralStatus::OutOfMemory);
  tight.max_path_ticks = 3;
  expect_valid(p, synthesize_central(p, tight));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  // A transition of 2^30 steps would unroll into 2^30 nodes: refused as over budget.
  Wts heavy(1);
  heavy.add_state({0, 0});
  heavy.add_state({0, 1});
  heavy.add_transition(0, 1, 1 << 30);
  EXPECT_EQ(synthesize_central(CentralProblem{{{"R1", &heavy, 0}}, {term(TermKind::Eventually, 0, kInf, {{0, 1}})}},
                               generous())
                .status,
            CentralStatus::OutOfMemory);
  // Malformed: a window that opens at infinity, a start at infinity.
  EXPECT_THROW(synthesize_central(CentralProblem{{{"R1", &w, 0}}, {term(TermKind::Always, kInf, kInf, {{0, 0}})}},
                                  generous()),
               InvalidArgument);
  EXPECT_THROW(synthesize_central(CentralProblem{{{"R1", &w, 0}}, {}, kInf}, generous()), InvalidArgument);
}

/// One-robot random instances (finite and unbounded windows) against the single-robot planner
/// and its brute-force oracle: the same verdict, and every plan of each accepted by the
/// monitor. start_tick is put on a step boundary: inside a step synthesize() lets the robot
/// arrive at the next boundary (it has stood on the start since the previous one), while the
/// baseline's robot is at rest from start_tick on.
TEST(Central, AgreesWithSingleRobotPlannerOnRandomInstances) {
  std::mt19937 rng(31337);
  int found = 0, infeasible = 0, with_unbounded = 0;
  for (int n = 0; n < 600; ++n) {
    RandomCase rc = random_case(rng, 1, n % 3 == 0 ? 0 : 45);
    rc.problem.robots[0].wts = &rc.wts[0];
    CentralProblem& p = rc.problem;
    const Wts& w = rc.wts[0];
    p.start_tick -= p.start_tick % w.step_ticks();  // windows still start at or after it
    SynthesisProblem sp(&w, p.robots[0].start, p.start_tick, {});
    for (const JointTerm& t : p.terms) {
      ASSERT_EQ(t.atoms.size(), 1u);
      sp.terms.push_back(TimedTerm{t.kind, t.atoms[0].state, t.lo, unbounded(t) ? kInf : t.hi});
    }
    with_unbounded += std::any_of(p.terms.begin(), p.terms.end(), unbounded) ? 1 : 0;
    const CentralResult r = synthesize_central(p, generous());
    const auto single = synthesize(sp);
    const auto oracle = synthesize_brute_force(sp);
    ASSERT_TRUE(single.ok() || !single.error().out_of_budget) << "case " << n;
    ASSERT_TRUE(r.status == CentralStatus::Found || r.status == CentralStatus::Infeasible) << "case " << n;
    const std::string what = "case " + std::to_string(n) + ": " + to_string(mission_formula(p));
    ASSERT_EQ(r.status == CentralStatus::Found, single.ok()) << what;
    ASSERT_EQ(oracle.ok(), single.ok()) << what;
    if (!single.ok()) {
      ++infeasible;
      continue;
    }
    ++found;
    ASSERT_NO_FATAL_FAILURE(expect_valid(p, r));
    for (const Plan* plan : {&single.value(), &oracle.value()}) {
      CentralResult as_central;
      as_central.status = CentralStatus::Found;
      as_central.paths = {plan->path};
      EXPECT_TRUE(check_motion(p, as_central)) << what;
      const Monitor monitor(joint_run(p, as_central), 1);
      EXPECT_TRUE(monitor.holds(mission_formula(p), 0)) << what;
    }
    if (::testing::Test::HasFailure()) FAIL() << what;
  }
  EXPECT_GE(found, 100);
  EXPECT_GE(infeasible, 100);
  EXPECT_GE(with_unbounded, 200);
}

TEST(Central, ScenarioWithUnboundedMissions) {
  const char* yaml = R"yaml(name: central-unbounded
map: |
  ....
  .#..
  ....
regions:
  A: {rows: [0, 2], cols: [0, 1]}
  B: {rows: [0, 2], cols: [2, 3]}
ticks_per_unit: 2
robots:
  R1:
    kind: heavy
    start: [0, 0]
    region: A
    sensing_radius: 1
    mission: "F[1,inf) R1@(2,1) & G[6,inf) R1@(2,3)"
  R2:
    kind: heavy
    start: [0, 3]
    region: B
    sensing_radius: 1
    mission: "G[8,inf) R2@(0,2) & F[3,inf) (R2@(1,3) & R1@(2,3))"
)yaml";
  auto sc = load_scenario(yaml, "central_unbounded.yaml");
  ASSERT_TRUE(sc.ok()) << sc.error().format();
  auto setup = central_setup(sc.value());
  ASSERT_TRUE(setup.ok()) << setup.error().format();
  const CentralProblem& p = setup->problem;
  ASSERT_EQ(p.terms.size(), 4u);
  for (const JointTerm& t : p.terms) EXPECT_EQ(t.hi, kInf);
  const CentralResult r = synthesize_central(p, generous());
  ASSERT_EQ(r.status, CentralStatus::Found);
  EXPECT_TRUE(check_motion(p, r));
  // The monitor reads the missions as written, in time units.
  const Monitor monitor(joint_run(p, r), sc->ticks_per_unit);
  for (const RobotSpec& robot : sc->robots) {
    if (robot.mission.empty()) continue;
    auto m = analyze_mission(sc.value(), robot.name, robot.mission, true);
    ASSERT_TRUE(m.ok());
    EXPECT_TRUE(monitor.holds(m->formula, 0)) << robot.name;
  }
  EXPECT_EQ(r.paths[0].back(), *setup->wts[0]->find({2, 3}));
  EXPECT_EQ(r.paths[1].back(), *setup->wts[1]->find({0, 2}));
}

}  // namespace
}  // namespace mitl
