// TimeValue arithmetic, AST helpers and the printer; the printer's output must parse back to
// an equal formula (checked on random ASTs).
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "mitl/base/error.hpp"
#include "mitl/formula/formula.hpp"
#include "mitl/formula/formula_parser.hpp"

namespace mitl {
namespace {

Formula named(const std::string& robot, const std::string& cell) {
  return make_atom(robot, CellRef{CellRef::Named{cell}});
}
Interval iv(std::int64_t lo, std::int64_t hi) { return Interval{TimeValue{lo, 0}, TimeValue{hi, 0}}; }
/// [lo, inf)
Interval from(std::int64_t lo) { return Interval{TimeValue{lo, 0}, TimeValue::infinity()}; }
constexpr TimeValue kInf = TimeValue::infinity();

const Formula a = named("R1", "A");
const Formula b = named("R1", "B");
const Formula c = named("R1", "C");

TEST(TimeValue, ToStringIsShortest) {
  EXPECT_EQ((TimeValue{7, 0}).to_string(), "7");
  EXPECT_EQ((TimeValue{25, 1}).to_string(), "2.5");
  EXPECT_EQ((TimeValue{250, 2}).to_string(), "2.5");
  EXPECT_EQ((TimeValue{700, 2}).to_string(), "7");
  EXPECT_EQ((TimeValue{5, 3}).to_string(), "0.005");
  EXPECT_EQ((TimeValue{0, 4}).to_string(), "0");
  EXPECT_EQ((TimeValue{INT64_MAX, 9}).to_string(), "9223372036.854775807");
}

TEST(TimeValue, EqualityAndOrderAreNumeric) {
  EXPECT_EQ((TimeValue{25, 1}), (TimeValue{250, 2}));
  EXPECT_EQ((TimeValue{7, 0}), (TimeValue{7000000000, 9}));
  EXPECT_FALSE((TimeValue{25, 1}) == (TimeValue{25, 2}));
  EXPECT_LT((TimeValue{25, 2}), (TimeValue{25, 1}));
  EXPECT_LT((TimeValue{2, 0}), (TimeValue{21, 1}));
  EXPECT_LT((TimeValue{INT64_MAX, 9}), (TimeValue{9223372037, 0}));
  EXPECT_FALSE((TimeValue{25, 1}) < (TimeValue{250, 2}));
  EXPECT_LE((TimeValue{25, 1}), (TimeValue{250, 2}));
  EXPECT_FALSE((TimeValue{3, 0}) <= (TimeValue{29, 1}));
}

TEST(TimeValue, ToTicks) {
  EXPECT_EQ((TimeValue{7, 0}).to_ticks(11), 77);
  EXPECT_EQ((TimeValue{25, 1}).to_ticks(2), 5);
  EXPECT_EQ((TimeValue{25, 1}).to_ticks(1), std::nullopt);
  EXPECT_EQ((TimeValue{1, 9}).to_ticks(1000000000), 1);
  EXPECT_EQ((TimeValue{0, 0}).to_ticks(3), 0);
  EXPECT_EQ((TimeValue{INT64_MAX, 0}).to_ticks(1), INT64_MAX);
  EXPECT_EQ((TimeValue{INT64_MAX, 0}).to_ticks(2), std::nullopt);  // overflow
  EXPECT_EQ((TimeValue{INT64_MAX, 9}).to_ticks(1000000000), INT64_MAX);
  EXPECT_EQ((TimeValue{INT64_MAX, 9}).to_ticks(3), std::nullopt);  // off the tick grid
  EXPECT_EQ((TimeValue{4611686018427387904, 0}).to_ticks(2), std::nullopt);
  EXPECT_EQ((TimeValue{4611686018427387903, 0}).to_ticks(2), 9223372036854775806);
  EXPECT_EQ((TimeValue{7, 0}).to_ticks(0), std::nullopt);
  EXPECT_EQ((TimeValue{-1, 0}).to_ticks(1), std::nullopt);
}

TEST(TimeValue, Infinity) {
  EXPECT_TRUE(kInf.infinite);
  EXPECT_FALSE((TimeValue{7, 0}).infinite);
  EXPECT_EQ(kInf.to_string(), "inf");
  // Equal only to itself, whatever the (ignored) mantissa and scale say.
  EXPECT_EQ(kInf, kInf);
  EXPECT_EQ(kInf, (TimeValue{5, 3, true}));
  EXPECT_FALSE(kInf == (TimeValue{0, 0}));
  EXPECT_FALSE((TimeValue{INT64_MAX, 0}) == kInf);
  // Above every finite value, never below anything.
  for (const TimeValue& v : {TimeValue{0, 0}, TimeValue{25, 1}, TimeValue{INT64_MAX, 0}, TimeValue{INT64_MAX, 9}}) {
    EXPECT_LT(v, kInf) << v.to_string();
    EXPECT_LE(v, kInf) << v.to_string();
    EXPECT_FALSE(kInf < v) << v.to_string();
    EXPECT_FALSE(kInf <= v) << v.to_string();
  }
  EXPECT_FALSE(kInf < kInf);
  EXPECT_LE(kInf, kInf);
  // In ticks: kTickInfinity for every valid ticks_per_unit, nothing for an invalid one.
  EXPECT_EQ(kInf.to_ticks(1), kTickInfinity);
  EXPECT_EQ(kInf.to_ticks(11), kTickInfinity);
  EXPECT_EQ(kInf.to_ticks(0), std::nullopt);
}

TEST(Interval, Text) {
  EXPECT_EQ(to_string(iv(2, 7)), "[2,7]");
  EXPECT_EQ(to_string(Interval{{25, 1}, {7, 0}}), "[2.5,7]");
  EXPECT_EQ(to_string(from(3)), "[3,inf)");
  EXPECT_EQ(to_string(Interval{{25, 1}, kInf}), "[2.5,inf)");
  EXPECT_TRUE(from(3).unbounded());
  EXPECT_FALSE(iv(3, 3).unbounded());
  EXPECT_EQ(from(3), (Interval{{30, 1}, kInf}));
  EXPECT_FALSE(from(3) == iv(3, INT64_MAX));
}

TEST(FormulaPrinter, CellRefs) {
  EXPECT_EQ(to_string(CellRef{CellRef::Coord{Cell{1, 3}}}), "(1,3)");
  EXPECT_EQ(to_string(CellRef{CellRef::RegionIndex{"W1", 13}}), "W1.13");
  EXPECT_EQ(to_string(CellRef{CellRef::Named{"T1"}}), "T1");
}

TEST(FormulaPrinter, HeaderExample) {
  const Formula f = make_and(make_always(iv(7, 10), make_atom("R1", Cell{1, 3})),
                             make_eventually(iv(50, 55), make_atom("R1", Cell{1, 5})));
  EXPECT_EQ(to_string(f), "G[7,10] R1@(1,3) & F[50,55] R1@(1,5)");
}

TEST(FormulaPrinter, MinimalParentheses) {
  EXPECT_EQ(to_string(make_true()), "true");
  EXPECT_EQ(to_string(make_false()), "false");
  EXPECT_EQ(to_string(make_or(make_and(a, b), c)), "R1@A & R1@B | R1@C");
  EXPECT_EQ(to_string(make_and(make_or(a, b), c)), "(R1@A | R1@B) & R1@C");
  EXPECT_EQ(to_string(make_and(a, make_and(b, c))), "R1@A & (R1@B & R1@C)");
  EXPECT_EQ(to_string(make_and(make_and(a, b), c)), "R1@A & R1@B & R1@C");
  EXPECT_EQ(to_string(make_implies(a, make_implies(b, c))), "R1@A -> R1@B -> R1@C");
  EXPECT_EQ(to_string(make_implies(make_implies(a, b), c)), "(R1@A -> R1@B) -> R1@C");
  EXPECT_EQ(to_string(make_until(iv(0, 1), make_until(iv(2, 3), a, b), c)), "R1@A U[2,3] R1@B U[0,1] R1@C");
  EXPECT_EQ(to_string(make_until(iv(0, 1), a, make_until(iv(2, 3), b, c))), "R1@A U[0,1] (R1@B U[2,3] R1@C)");
  EXPECT_EQ(to_string(make_and(a, make_until(iv(0, 1), b, c))), "R1@A & R1@B U[0,1] R1@C");
  EXPECT_EQ(to_string(make_until(iv(0, 1), make_and(a, b), c)), "(R1@A & R1@B) U[0,1] R1@C");
  EXPECT_EQ(to_string(make_not(make_and(a, b))), "!(R1@A & R1@B)");
  EXPECT_EQ(to_string(make_not(make_not(a))), "!!R1@A");
  EXPECT_EQ(to_string(make_not(make_eventually(iv(0, 1), a))), "!F[0,1] R1@A");
  EXPECT_EQ(to_string(make_eventually(iv(0, 1), make_until(iv(0, 2), a, b))), "F[0,1] (R1@A U[0,2] R1@B)");
  EXPECT_EQ(to_string(make_until(iv(0, 2), make_eventually(iv(0, 1), a), b)), "F[0,1] R1@A U[0,2] R1@B");
  EXPECT_EQ(to_string(make_eventually(Interval{{25, 1}, {500, 2}}, make_always(iv(0, 0), a))),
            "F[2.5,5] G[0,0] R1@A");
}

TEST(FormulaPrinter, InfiniteUpperBounds) {
  EXPECT_EQ(to_string(make_eventually(from(3), a)), "F[3,inf) R1@A");
  EXPECT_EQ(to_string(make_always(from(0), a)), "G[0,inf) R1@A");
  EXPECT_EQ(to_string(make_until(from(2), a, b)), "R1@A U[2,inf) R1@B");
  EXPECT_EQ(to_string(make_always(iv(0, 5), make_eventually(Interval{{25, 1}, kInf}, a))), "G[0,5] F[2.5,inf) R1@A");
  EXPECT_EQ(to_string(make_not(make_until(from(0), a, make_always(from(1), b)))), "!(R1@A U[0,inf) G[1,inf) R1@B)");
}

TEST(FormulaAst, InfiniteBoundsInEqualityAndFactories) {
  EXPECT_TRUE(equal(make_eventually(from(3), a), make_eventually(Interval{{30, 1}, kInf}, a)));
  EXPECT_FALSE(equal(make_eventually(from(3), a), make_eventually(iv(3, INT64_MAX), a)));
  EXPECT_FALSE(equal(make_always(from(3), a), make_always(from(4), a)));
  // A window that opens at infinity has no text: the factories refuse it.
  EXPECT_THROW(make_eventually(Interval{kInf, kInf}, a), InvalidArgument);
  EXPECT_THROW(make_always(Interval{kInf, {5, 0}}, a), InvalidArgument);
  EXPECT_THROW(make_until(Interval{kInf, kInf}, a, b), InvalidArgument);
}

TEST(FormulaAst, EqualIgnoresRangesAndComparesEverythingElse) {
  auto r = parse_formula("  F[0,5] R1@A");
  ASSERT_TRUE(r);
  EXPECT_TRUE(equal(r.value(), make_eventually(iv(0, 5), a)));
  EXPECT_FALSE(equal(a, b));
  EXPECT_FALSE(equal(a, named("R2", "A")));
  EXPECT_FALSE(equal(a, make_atom("R1", CellRef{CellRef::RegionIndex{"A", 0}})));
  EXPECT_FALSE(equal(make_eventually(iv(0, 5), a), make_always(iv(0, 5), a)));
  EXPECT_FALSE(equal(make_eventually(iv(0, 5), a), make_eventually(iv(0, 6), a)));
  EXPECT_TRUE(equal(make_eventually(Interval{{5, 1}, {1, 0}}, a), make_eventually(Interval{{50, 2}, {10, 1}}, a)));
  EXPECT_FALSE(equal(make_and(a, b), make_and(b, a)));
  EXPECT_FALSE(equal(make_and(a, b), make_or(a, b)));
  EXPECT_TRUE(equal(nullptr, nullptr));
  EXPECT_FALSE(equal(a, nullptr));
}

TEST(FormulaAst, FactoriesRejectNull) {
  EXPECT_THROW(make_not(nullptr), InvalidArgument);
  EXPECT_THROW(make_and(a, nullptr), InvalidArgument);
  EXPECT_THROW(make_until(iv(0, 1), nullptr, a), InvalidArgument);
}

TEST(FormulaAst, ConjunctionAndConjuncts) {
  EXPECT_TRUE(equal(make_conjunction({}), make_true()));
  EXPECT_TRUE(equal(make_conjunction({a}), a));
  EXPECT_TRUE(equal(make_conjunction({a, b, c}), make_and(make_and(a, b), c)));
  const auto parts = conjuncts(make_and(a, make_and(make_or(b, c), make_and(c, a))));
  ASSERT_EQ(parts.size(), 4u);
  EXPECT_TRUE(equal(parts[0], a));
  EXPECT_TRUE(equal(parts[1], make_or(b, c)));
  EXPECT_TRUE(equal(parts[2], c));
  EXPECT_TRUE(equal(parts[3], a));
  EXPECT_EQ(conjuncts(make_or(a, b)).size(), 1u);
  EXPECT_TRUE(conjuncts(nullptr).empty());
  std::vector<Formula> many(1000, a);
  EXPECT_EQ(conjuncts(make_conjunction(many)).size(), 1000u);
}

/// Random ASTs over tricky names (keyword letters as robots and cells) and exact bounds.
class RandomFormula {
 public:
  explicit RandomFormula(std::uint32_t seed) : rng_(seed) {}

  Formula make(int depth) {
    const int pick = depth <= 0 ? uniform(0, 2) : uniform(0, 9);
    switch (pick) {
      case 0: return atom();
      case 1: return atom();
      case 2: return uniform(0, 1) ? make_true() : make_false();
      case 3: return make_not(make(depth - 1));
      case 4: return make_and(make(depth - 1), make(depth - 1));
      case 5: return make_or(make(depth - 1), make(depth - 1));
      case 6: return make_implies(make(depth - 1), make(depth - 1));
      case 7: return make_eventually(interval(), make(depth - 1));
      case 8: return make_always(interval(), make(depth - 1));
      default: return make_until(interval(), make(depth - 1), make(depth - 1));
    }
  }

 private:
  int uniform(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }

  std::string name() {
    static const char* const names[] = {"R1", "R2", "F", "G", "U", "true", "false", "x_1", "_", "W3"};
    return names[uniform(0, 9)];
  }

  Formula atom() {
    switch (uniform(0, 2)) {
      case 0: return make_atom(name(), Cell{uniform(0, 30), uniform(0, 1) ? uniform(0, 30) : INT32_MAX});
      case 1: return make_atom(name(), CellRef{CellRef::RegionIndex{name(), uniform(0, 1) ? uniform(0, 99) : INT64_MAX}});
      default: return make_atom(name(), CellRef{CellRef::Named{name()}});
    }
  }

  TimeValue value() {
    TimeValue v{uniform(0, 1) ? uniform(0, 100) : std::uniform_int_distribution<std::int64_t>(0, INT64_MAX)(rng_),
                uniform(0, 9)};
    return v;
  }

  /// Ordered, as the parser produces them; about one in four is unbounded, [x,inf).
  Interval interval() {
    TimeValue x = value();
    TimeValue y = uniform(0, 3) == 0 ? x : value();
    if (y < x) std::swap(x, y);
    if (uniform(0, 3) == 0) y = uniform(0, 1) ? TimeValue::infinity() : TimeValue{value().mantissa, 3, true};
    return {x, y};
  }

  std::mt19937 rng_;
};

TEST(FormulaPrinter, RandomFormulasRoundTrip) {
  RandomFormula gen(20240611);
  int unbounded = 0;
  for (int i = 0; i < 5000; ++i) {
    const Formula f = gen.make(1 + i % 6);
    const std::string text = to_string(f);
    auto r = parse_formula(text);
    ASSERT_TRUE(r) << text << "\n" << r.error().format();
    EXPECT_TRUE(equal(f, r.value())) << text << "\nreparsed: " << to_string(r.value());
    EXPECT_EQ(to_string(r.value()), text);
    if (text.find(",inf)") != std::string::npos) ++unbounded;
  }
  EXPECT_GT(unbounded, 1000);  // the property is exercised on infinite bounds too
}

}  // namespace
}  // namespace mitl
