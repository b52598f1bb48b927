// The monitor against hand-made runs (semantics corner cases of docs/design.md §2) and against a
// brute-force evaluator that follows the definitions literally.
#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>

#include "mitl/base/error.hpp"
#include "mitl/formula/formula.hpp"
#include "mitl/formula/formula_parser.hpp"
#include "mitl/formula/monitor.hpp"

namespace mitl {
namespace {

Formula parse(std::string_view text) {
  auto r = parse_formula(text);
  if (!r) throw InvalidArgument("test formula does not parse: " + r.error().format());
  return r.value();
}

/// A path that stays `ticks` ticks on each (cell, ticks) segment in turn.
std::vector<Cell> path(std::initializer_list<std::pair<Cell, int>> segments) {
  std::vector<Cell> out;
  for (const auto& [cell, ticks] : segments) out.insert(out.end(), static_cast<std::size_t>(ticks), cell);
  return out;
}

/// A run of robots R1 and R2.
JointRun run2(std::vector<Cell> r1, std::vector<Cell> r2) {
  JointRun r;
  r.paths["R1"] = std::move(r1);
  r.paths["R2"] = std::move(r2);
  return r;
}

constexpr Cell P{0, 0};
constexpr Cell Q{0, 1};
constexpr Cell S{1, 0};

TEST(Monitor, RejectsBadConstruction) {
  EXPECT_THROW(Monitor(JointRun{{{"R1", {P}}}}, 0), InvalidArgument);
  EXPECT_THROW(Monitor(JointRun{{{"R1", {P}}, {"R2", {}}}}, 1), InvalidArgument);
  const Monitor m(JointRun{{{"R1", {P, Q}}, {"R2", {P, Q, S, S}}}}, 3);
  EXPECT_EQ(m.horizon(), 3);
  EXPECT_EQ(m.signal(parse("true")).size(), 4u);
  EXPECT_EQ(Monitor(JointRun{}, 1).horizon(), 0);
}

TEST(Monitor, AtomsAndBooleans) {
  const Monitor m(JointRun{{{"R1", {P, Q, S}}, {"R2", {Q, Q, Q}}}}, 1);
  EXPECT_EQ(m.signal(parse("R1@(0,1)")), (std::vector<bool>{false, true, false}));
  EXPECT_EQ(m.signal(parse("!R1@(0,1)")), (std::vector<bool>{true, false, true}));
  EXPECT_EQ(m.signal(parse("R1@(0,1) & R2@(0,1)")), (std::vector<bool>{false, true, false}));
  EXPECT_EQ(m.signal(parse("R1@(0,0) | R1@(1,0)")), (std::vector<bool>{true, false, true}));
  EXPECT_EQ(m.signal(parse("R1@(0,1) -> R2@(1,0)")), (std::vector<bool>{true, false, true}));
  EXPECT_TRUE(m.holds(parse("true")));
  EXPECT_FALSE(m.holds(parse("false")));
}

TEST(Monitor, BeingOnTheCellAtTheWindowStartCounts) {
  const Formula g = parse("G[7,10] R1@(1,3)");
  const Formula f = parse("F[7,10] R1@(1,3)");
  const Cell T{1, 3};
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{T, 30}})}}}, 1).holds(g));  // there from the start
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{P, 7}, {T, 4}, {P, 5}})}}}, 1).holds(g));  // exactly [7,10]
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 8}, {T, 4}, {P, 5}})}}}, 1).holds(g));  // one tick late
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 7}, {T, 3}, {P, 5}})}}}, 1).holds(g));  // leaves at 10
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{T, 1}, {P, 30}})}}}, 1).holds(parse("F[0,0] R1@(1,3)")));
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{P, 10}, {T, 1}, {P, 5}})}}}, 1).holds(f));  // last tick of window
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 11}, {T, 1}, {P, 5}})}}}, 1).holds(f));
}

TEST(Monitor, LastPositionPersistsBeyondThePath) {
  const Monitor m(JointRun{{{"R1", {P, Q, S}}, {"R2", {Q}}}}, 1);
  EXPECT_TRUE(m.holds(parse("F[50,55] R1@(1,0)")));
  EXPECT_FALSE(m.holds(parse("F[50,55] R1@(0,0)")));
  EXPECT_TRUE(m.holds(parse("G[2,1000000] R1@(1,0)")));  // G over a window far beyond the end
  EXPECT_FALSE(m.holds(parse("G[1,1000000] R1@(1,0)")));
  EXPECT_TRUE(m.holds(parse("G[0,100] R2@(0,1)")));
  EXPECT_TRUE(m.holds(parse("R1@(1,0)"), 1000));
  EXPECT_FALSE(m.holds(parse("R1@(0,0)"), 1000));
  EXPECT_TRUE(m.holds(parse("G[9223372036854775807,9223372036854775807] R1@(1,0)")));
  EXPECT_TRUE(m.holds(parse("R2@(0,1) U[9223372036854775807,9223372036854775807] R1@(1,0)")));
  EXPECT_THROW((void)m.holds(parse("true"), -1), InvalidArgument);
}

TEST(Monitor, UntilCornerCases) {
  // phi = R1@P, psi = R2@Q.
  const Formula u05 = parse("R1@(0,0) U[0,5] R2@(0,1)");
  // a = 0 and psi at t itself: phi is needed on the empty [t, t), so it may be false at t.
  EXPECT_TRUE(Monitor(run2({S}, {Q}), 1).holds(u05));
  // phi false exactly at t' (where psi holds), true before: holds.
  EXPECT_TRUE(Monitor(run2(path({{P, 3}, {S, 5}}), path({{S, 3}, {Q, 1}, {S, 4}})), 1).holds(u05));
  // phi fails one tick before psi's first witness: fails.
  EXPECT_FALSE(Monitor(run2(path({{P, 2}, {S, 6}}), path({{S, 3}, {Q, 1}, {S, 4}})), 1).holds(u05));
  // psi only before the window opens: fails; psi at exactly t+a with phi on [t, t+a): holds.
  const Formula u25 = parse("R1@(0,0) U[2,5] R2@(0,1)");
  EXPECT_FALSE(Monitor(run2(path({{P, 9}}), path({{S, 1}, {Q, 1}, {S, 7}})), 1).holds(u25));
  EXPECT_TRUE(Monitor(run2(path({{P, 2}, {S, 7}}), path({{S, 2}, {Q, 1}, {S, 6}})), 1).holds(u25));
  // phi must hold on [t, t+a) even though psi may only count from t+a.
  EXPECT_FALSE(Monitor(run2(path({{P, 1}, {S, 1}, {P, 7}}), path({{S, 2}, {Q, 1}, {S, 6}})), 1).holds(u25));
  // A later witness is fine while phi keeps holding; psi after the window is not.
  EXPECT_TRUE(Monitor(run2(path({{P, 9}}), path({{S, 5}, {Q, 1}, {S, 3}})), 1).holds(u25));
  EXPECT_FALSE(Monitor(run2(path({{P, 9}}), path({{S, 6}, {Q, 1}, {S, 3}})), 1).holds(u25));
  // Beyond the end of both paths: phi persists, psi persists.
  EXPECT_TRUE(Monitor(run2({P}, {S, Q}), 1).holds(parse("R1@(0,0) U[40,50] R2@(0,1)")));
  EXPECT_FALSE(Monitor(run2({P, S}, {S, Q}), 1).holds(parse("R1@(0,0) U[40,50] R2@(0,1)")));
}

// ---- unbounded windows [a,inf): the last position persists forever -------------------------

/// The cell the robot parks on (1,3).
constexpr Cell Dock{1, 3};

TEST(Monitor, AlwaysUnboundedNeedsTheCellUpToTheParkedTail) {
  const Formula g3 = parse("G[3,inf) R1@(1,3)");
  // Parked on T from tick 3 on: holds; from tick 4 on: tick 3 breaks it.
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{P, 3}, {Dock, 2}})}}}, 1).holds(g3));
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{P, 3}, {Dock, 1}})}}}, 1).holds(g3));  // T only as the tail
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 4}, {Dock, 2}})}}}, 1).holds(g3));
  // On T over the whole recorded run after a, but leaving at the end: the tail breaks it.
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 3}, {Dock, 5}, {P, 1}})}}}, 1).holds(g3));
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 3}, {Dock, 5}, {P, 2}})}}}, 1).holds(g3));
  // a beyond the run's end: only the parked cell matters.
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{P, 3}, {Dock, 1}})}}}, 1).holds(parse("G[50,inf) R1@(1,3)")));
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{Dock, 3}, {P, 1}})}}}, 1).holds(parse("G[50,inf) R1@(1,3)")));
  // Per tick: G[2,inf) at t needs T on [t+2, inf).
  const Monitor m(JointRun{{{"R1", path({{P, 3}, {Dock, 3}})}}}, 1);
  EXPECT_EQ(m.signal(parse("G[2,inf) R1@(1,3)")), (std::vector<bool>{false, true, true, true, true, true}));
  EXPECT_EQ(m.signal(parse("G[0,inf) R1@(1,3)")), (std::vector<bool>{false, false, false, true, true, true}));
  // [a,inf] is the same window.
  EXPECT_EQ(m.signal(parse("G[2,inf] R1@(1,3)")), m.signal(parse("G[2,inf) R1@(1,3)")));
}

TEST(Monitor, EventuallyUnboundedIsMetAfterAOrByTheParkedCell) {
  // T visited only at tick 5.
  const Monitor once(JointRun{{{"R1", path({{P, 5}, {Dock, 1}, {P, 3}})}}}, 1);
  EXPECT_TRUE(once.holds(parse("F[0,inf) R1@(1,3)")));
  EXPECT_TRUE(once.holds(parse("F[5,inf) R1@(1,3)")));
  EXPECT_FALSE(once.holds(parse("F[6,inf) R1@(1,3)")));
  EXPECT_EQ(once.signal(parse("F[2,inf) R1@(1,3)")),
            (std::vector<bool>{true, true, true, true, false, false, false, false, false}));
  EXPECT_FALSE(once.holds(parse("F[0,inf) R1@(1,0)")));  // never on S
  EXPECT_TRUE(once.holds(parse("!F[0,inf) R1@(1,0)")));
  // Parked on T: met for every a, however far beyond the run's end.
  const Monitor parked(JointRun{{{"R1", path({{P, 3}, {Dock, 1}})}}}, 1);
  for (const char* text : {"F[0,inf) R1@(1,3)", "F[3,inf) R1@(1,3)", "F[4,inf) R1@(1,3)", "F[1000,inf) R1@(1,3)",
                           "F[9223372036854775807,inf) R1@(1,3)", "G[9223372036854775807,inf) R1@(1,3)"})
    EXPECT_TRUE(parked.holds(parse(text))) << text;
  EXPECT_FALSE(parked.holds(parse("F[4,inf) R1@(0,0)")));
  EXPECT_FALSE(parked.holds(parse("F[3,inf) R1@(0,0)")));  // tick 3 is already on the dock
  EXPECT_TRUE(parked.holds(parse("F[0,inf) R1@(1,3)"), 1000000000000));  // t far past the horizon
  // A lower bound of more ticks than kTickInfinity is still a non-empty window.
  EXPECT_TRUE(parked.holds(parse("F[2305843009213693952,inf) R1@(1,3)")));  // 2^61
  EXPECT_FALSE(parked.holds(parse("G[2305843009213693952,inf) R1@(0,0)")));
  // Bounds scale with ticks_per_unit; a finite lower bound must still land on a tick.
  const Monitor halves(JointRun{{{"R1", path({{P, 3}, {Dock, 1}, {P, 1}})}}}, 2);
  EXPECT_TRUE(halves.holds(parse("F[1.5,inf) R1@(1,3)")));
  EXPECT_FALSE(halves.holds(parse("F[2,inf) R1@(1,3)")));
  EXPECT_THROW((void)halves.holds(parse("F[0.25,inf) R1@(1,3)")), InvalidArgument);
}

TEST(Monitor, UnboundedWindowsNested) {
  // F[0,10] G[0,inf): parks on T within 10.
  const Formula settle = parse("F[0,10] G[0,inf) R1@(1,3)");
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{P, 4}, {Dock, 1}})}}}, 1).holds(settle));
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{P, 10}, {Dock, 1}})}}}, 1).holds(settle));
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 11}, {Dock, 1}})}}}, 1).holds(settle));
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 4}, {Dock, 8}, {P, 1}})}}}, 1).holds(settle));
  // G[0,inf) F[0,3]: T recurs at least every 4 ticks, for ever (so it must end on T).
  const Formula recur = parse("G[0,inf) F[0,3] R1@(1,3)");
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{P, 3}, {Dock, 1}, {P, 3}, {Dock, 1}})}}}, 1).holds(recur));
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 3}, {Dock, 1}, {P, 4}, {Dock, 1}})}}}, 1).holds(recur));
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{P, 3}, {Dock, 1}, {P, 1}})}}}, 1).holds(recur));
  // G[0,inf) F[0,inf): infinitely often = the parked cell.
  EXPECT_TRUE(Monitor(JointRun{{{"R1", path({{P, 3}, {Dock, 1}})}}}, 1).holds(parse("G[0,inf) F[0,inf) R1@(1,3)")));
  EXPECT_FALSE(Monitor(JointRun{{{"R1", path({{Dock, 3}, {P, 1}})}}}, 1).holds(parse("G[0,inf) F[0,inf) R1@(1,3)")));
  // Inside a mission-like conjunction with finite terms and under negation.
  const Monitor m(JointRun{{{"R1", path({{P, 2}, {Q, 3}, {Dock, 1}})}, {"R2", {S}}}}, 1);
  EXPECT_TRUE(m.holds(parse("G[2,4] R1@(0,1) & F[5,inf) R1@(1,3) & G[0,inf) R2@(1,0)")));
  EXPECT_FALSE(m.holds(parse("G[2,4] R1@(0,1) & G[4,inf) R1@(1,3)")));
  EXPECT_TRUE(m.holds(parse("!G[4,inf) R1@(1,3)")));
  EXPECT_TRUE(m.holds(parse("R1@(0,0) -> F[0,inf) (R1@(1,3) & R2@(1,0))")));
}

TEST(Monitor, UntilUnbounded) {
  // phi = R1@P, psi = R2@Q.
  const Formula u = parse("R1@(0,0) U[2,inf) R2@(0,1)");
  // psi first at 7, phi on [0,7): holds.
  EXPECT_TRUE(Monitor(run2(path({{P, 7}, {S, 2}}), path({{S, 7}, {Q, 1}, {S, 1}})), 1).holds(u));
  // phi fails at 5, before psi: fails.
  EXPECT_FALSE(Monitor(run2(path({{P, 5}, {S, 4}}), path({{S, 7}, {Q, 1}, {S, 1}})), 1).holds(u));
  // psi only before the window opens: fails.
  EXPECT_FALSE(Monitor(run2(path({{P, 9}}), path({{S, 1}, {Q, 1}, {S, 7}})), 1).holds(u));
  // psi parked from tick 1: the witness is t' = 2, phi needed on [0,2) only.
  EXPECT_TRUE(Monitor(run2(path({{P, 2}, {S, 1}}), path({{S, 1}, {Q, 1}})), 1).holds(u));
  // psi only in the constant tail, far past the end of phi's path: phi must persist.
  EXPECT_TRUE(Monitor(run2({P}, path({{S, 20}, {Q, 1}})), 1).holds(u));
  EXPECT_FALSE(Monitor(run2(path({{P, 19}, {S, 1}}), path({{S, 20}, {Q, 1}})), 1).holds(u));
  // a beyond the run's end: phi and psi both persist.
  EXPECT_TRUE(Monitor(run2({P}, {S, Q}), 1).holds(parse("R1@(0,0) U[40,inf) R2@(0,1)")));
  EXPECT_FALSE(Monitor(run2({P, S}, {S, Q}), 1).holds(parse("R1@(0,0) U[40,inf) R2@(0,1)")));
  EXPECT_TRUE(Monitor(run2({P}, {S, Q}), 1).holds(parse("R1@(0,0) U[9223372036854775807,inf) R2@(0,1)")));
  // true U[a,inf) psi is F[a,inf) psi.
  const Monitor m(run2(path({{P, 3}, {S, 3}}), path({{S, 2}, {Q, 1}, {S, 2}, {Q, 1}, {S, 1}})), 1);
  for (int lo = 0; lo < 9; ++lo) {
    const std::string a = std::to_string(lo);
    EXPECT_EQ(m.signal(parse("true U[" + a + ",inf) R2@(0,1)")), m.signal(parse("F[" + a + ",inf) R2@(0,1)"))) << a;
  }
}

TEST(Monitor, FractionalBoundsWithTwoTicksPerUnit) {
  // Ticks 0..2 on P, 3 on Q, 4.. on S.
  const Monitor m(JointRun{{{"R1", path({{P, 3}, {Q, 1}, {S, 2}})}}}, 2);
  EXPECT_TRUE(m.holds(parse("F[1.5,1.5] R1@(0,1)")));
  EXPECT_FALSE(m.holds(parse("F[1,1] R1@(0,1)")));
  EXPECT_FALSE(m.holds(parse("F[2,2] R1@(0,1)")));
  EXPECT_TRUE(m.holds(parse("G[0,1] R1@(0,0)")));
  EXPECT_FALSE(m.holds(parse("G[0,1.5] R1@(0,0)")));
  EXPECT_TRUE(m.holds(parse("G[0.5,1] R1@(0,0)"), 0));
  EXPECT_TRUE(m.holds(parse("F[0.5,0.5] R1@(1,0)"), 3));
  EXPECT_THROW((void)m.holds(parse("F[0.25,1] R1@(0,0)")), InvalidArgument);
  EXPECT_NO_THROW((void)Monitor(JointRun{{{"R1", {P}}}}, 4).holds(parse("F[0.25,1] R1@(0,0)")));
}

TEST(Monitor, RejectsUnresolvedCellsAndUnknownRobots) {
  const Monitor m(JointRun{{{"R1", {P}}}}, 1);
  auto message = [&](std::string_view text) {
    try {
      (void)m.holds(parse(text));
    } catch (const InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(message("F[0,1] R1@W1.13").find("R1@W1.13"), std::string::npos);
  EXPECT_NE(message("true & R1@T1").find("R1@T1"), std::string::npos);
  EXPECT_NE(message("G[0,1] R9@(0,0)").find("R9"), std::string::npos);
  EXPECT_THROW((void)m.holds(nullptr), InvalidArgument);
}

TEST(Monitor, PaperMissionOnAHandMadeRun) {
  const Cell w13{1, 3};
  const Cell w15{1, 5};
  const Formula phi1 = parse("G[7,10] R1@(1,3) & F[50,55] (R1@(1,5) & R4@(1,5))");
  const auto r1 = path({{P, 5}, {w13, 8}, {S, 36}, {w15, 20}});  // on w13 over 5..12, w15 from 49
  EXPECT_TRUE(Monitor(JointRun{{{"R1", r1}, {"R4", path({{S, 52}, {w15, 3}})}}}, 1).holds(phi1));
  EXPECT_FALSE(Monitor(JointRun{{{"R1", r1}, {"R4", path({{S, 56}, {w15, 3}})}}}, 1).holds(phi1));
  // The same mission with ticks_per_unit = 11: every bound scales.
  std::vector<Cell> r1k;
  for (const Cell& cell : r1) r1k.insert(r1k.end(), 11, cell);
  EXPECT_TRUE(Monitor(JointRun{{{"R1", r1k}, {"R4", path({{S, 52 * 11}, {w15, 1}})}}}, 11).holds(phi1));
  EXPECT_FALSE(Monitor(JointRun{{{"R1", r1k}, {"R4", path({{S, 55 * 11 + 1}, {w15, 1}})}}}, 11).holds(phi1));
}

TEST(Monitor, LongHorizonIsLinear) {
  // O(H) per node: a window of 100000 ticks over a horizon of 300000 must be instant.
  std::vector<Cell> p(300000, P);
  p[150000] = Q;
  const Monitor m(JointRun{{{"R1", p}}}, 1);
  const std::vector<bool> s = m.signal(parse("F[0,100000] R1@(0,1) & G[0,100000] !R1@(1,0)"));
  ASSERT_EQ(s.size(), 300000u);
  EXPECT_FALSE(s[49999]);
  EXPECT_TRUE(s[50000]);
  EXPECT_TRUE(s[150000]);
  EXPECT_FALSE(s[150001]);
}

// ---- brute-force reference -----------------------------------------------------------------

/// The definitions of docs/design.md §2 read literally, over unbounded ticks.
class Reference {
 public:
  Reference(const JointRun& run, int ticks_per_unit) : run_(run), k_(ticks_per_unit) {
    for (const auto& [robot, p] : run.paths) h_ = std::max(h_, static_cast<Tick>(p.size()) - 1);
  }

  bool holds(const Formula& f, Tick t) {
    const auto key = std::make_pair(f.get(), t);
    if (auto it = memo_.find(key); it != memo_.end()) return it->second;
    const bool v = compute(f, t);
    memo_[key] = v;
    return v;
  }

 private:
  bool compute(const Formula& f, Tick t) {
    switch (f->op) {
      case Op::True: return true;
      case Op::False: return false;
      case Op::Atom: {
        const std::vector<Cell>& p = run_.paths.at(f->robot);
        return p[std::min<std::size_t>(static_cast<std::size_t>(t), p.size() - 1)] == *f->cell.coord();
      }
      case Op::Not: return !holds(f->kids[0], t);
      case Op::And: return holds(f->kids[0], t) && holds(f->kids[1], t);
      case Op::Or: return holds(f->kids[0], t) || holds(f->kids[1], t);
      case Op::Implies: return !holds(f->kids[0], t) || holds(f->kids[1], t);
      case Op::Eventually:
        for (Tick u = t + lo(f); u <= t + hi(f, t); ++u)
          if (holds(f->kids[0], u)) return true;
        return false;
      case Op::Always:
        for (Tick u = t + lo(f); u <= t + hi(f, t); ++u)
          if (!holds(f->kids[0], u)) return false;
        return true;
      case Op::Until:
        for (Tick u = t + lo(f); u <= t + hi(f, t); ++u) {
          if (!holds(f->kids[1], u)) continue;
          bool phi_before = true;
          for (Tick w = t; w < u && phi_before; ++w) phi_before = holds(f->kids[0], w);
          if (phi_before) return true;
        }
        return false;
    }
    return false;
  }
  Tick lo(const Formula& f) const { return *f->interval.lo.to_ticks(k_); }
  /// For [a,inf) the last tick scanned: every position, hence every subformula, is constant
  /// from the horizon on, so ticks past max(t+a, H) repeat the last one scanned; a margin of a
  /// few more ticks costs nothing and does not lean on that argument being tight.
  Tick hi(const Formula& f, Tick t) const {
    if (f->interval.hi.infinite) return std::max(t + lo(f), h_) + 4 - t;
    return *f->interval.hi.to_ticks(k_);
  }

  const JointRun& run_;
  int k_;
  Tick h_ = 0;
  std::map<std::pair<const Node*, Tick>, bool> memo_;
};

class RandomCase {
 public:
  explicit RandomCase(std::uint32_t seed) : rng_(seed) {}

  JointRun run() {
    JointRun r;
    for (const char* robot : {"R1", "R2"}) {
      std::vector<Cell>& p = r.paths[robot];
      p.resize(static_cast<std::size_t>(uniform(1, 14)));
      for (auto& c : p) c = cell();
    }
    return r;
  }

  Formula formula(int depth, int ticks_per_unit) {
    const int pick = depth <= 0 ? uniform(0, 1) : uniform(0, 10);
    switch (pick) {
      case 0: return make_atom(uniform(0, 1) ? "R1" : "R2", cell());
      case 1: return uniform(0, 5) == 0 ? (uniform(0, 1) ? make_true() : make_false()) : formula(0, ticks_per_unit);
      case 2: return make_not(formula(depth - 1, ticks_per_unit));
      case 3: return make_and(formula(depth - 1, ticks_per_unit), formula(depth - 1, ticks_per_unit));
      case 4: return make_or(formula(depth - 1, ticks_per_unit), formula(depth - 1, ticks_per_unit));
      case 5: return make_implies(formula(depth - 1, ticks_per_unit), formula(depth - 1, ticks_per_unit));
      case 6:
      case 7: return make_eventually(interval(ticks_per_unit), formula(depth - 1, ticks_per_unit));
      case 8: return make_always(interval(ticks_per_unit), formula(depth - 1, ticks_per_unit));
      default:
        return make_until(interval(ticks_per_unit), formula(depth - 1, ticks_per_unit),
                          formula(depth - 1, ticks_per_unit));
    }
  }

 private:
  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  Cell cell() {
    static constexpr Cell cells[] = {P, Q, S};
    return cells[uniform(0, 2)];
  }
  /// Bounds in ticks, written in units: halves ("1.5") when there are 2 ticks per unit.
  /// Occasionally reversed (only factories can build those): an empty window.
  /// Occasionally unbounded, [lo,inf).
  Interval interval(int ticks_per_unit) {
    int lo = uniform(0, 8);
    int hi = lo + uniform(0, 8);
    if (uniform(0, 15) == 0) std::swap(lo, hi);
    auto units = [&](int ticks) {
      return ticks_per_unit == 2 ? TimeValue{ticks * 5, 1} : TimeValue{ticks, 0};
    };
    if (uniform(0, 4) == 0) return {units(std::min(lo, hi)), TimeValue::infinity()};
    return {units(lo), units(hi)};
  }
  std::mt19937 rng_;
};

TEST(Monitor, AgreesWithBruteForceOnRandomFormulasAndRuns) {
  RandomCase gen(4242);
  int compared = 0;
  int unbounded = 0;
  for (int i = 0; i < 3000; ++i) {
    const int k = i % 2 == 0 ? 1 : 2;
    const JointRun run = gen.run();
    const Formula f = gen.formula(1 + i % 4, k);
    if (to_string(f).find(",inf)") != std::string::npos) ++unbounded;
    const Monitor m(run, k);
    Reference ref(run, k);
    const std::vector<bool> s = m.signal(f);
    ASSERT_EQ(s.size(), static_cast<std::size_t>(m.horizon()) + 1);
    for (Tick t = 0; t <= m.horizon() + 6; ++t) {
      const bool want = ref.holds(f, t);
      if (t <= m.horizon()) {
        ASSERT_EQ(s[static_cast<std::size_t>(t)], want) << "case " << i << " t=" << t << " k=" << k << ": " << to_string(f);
      }
      ASSERT_EQ(m.holds(f, t), want) << "case " << i << " t=" << t << " k=" << k << ": " << to_string(f);
      ++compared;
    }
  }
  EXPECT_GT(compared, 30000);
  EXPECT_GT(unbounded, 600);
}

}  // namespace
}  // namespace mitl
