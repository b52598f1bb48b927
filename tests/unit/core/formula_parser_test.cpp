// Parser of the mission formula syntax (docs/design.md §4): operators, aliases, precedence,
// diagnostics with carets, limits, and robustness against garbage.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "mitl/formula/formula.hpp"
#include "mitl/formula/formula_parser.hpp"

namespace mitl {
namespace {

Formula parse_ok(std::string_view text, const ParseLimits& limits = {}) {
  auto r = parse_formula(text, limits);
  if (!r) {
    ADD_FAILURE() << "parse of \"" << text << "\" failed: " << r.error().format();
    return nullptr;
  }
  return r.value();
}

Diagnostic parse_err(std::string_view text, const ParseLimits& limits = {}) {
  auto r = parse_formula(text, limits);
  if (r) {
    ADD_FAILURE() << "parse of \"" << text << "\" unexpectedly succeeded: " << to_string(r.value());
    return {};
  }
  return r.error();
}

/// The caret's text inside the source line.
std::string caret_text(const Diagnostic& d) {
  return d.source_line.substr(static_cast<std::size_t>(d.caret_begin), static_cast<std::size_t>(d.caret_length));
}

Formula at(const std::string& robot, int row, int col) { return make_atom(robot, Cell{row, col}); }
Formula at_named(const std::string& robot, const std::string& name) {
  return make_atom(robot, CellRef{CellRef::Named{name}});
}
Interval iv(std::int64_t lo, std::int64_t hi) { return Interval{TimeValue{lo, 0}, TimeValue{hi, 0}}; }
/// [lo, inf)
Interval from(std::int64_t lo) { return Interval{TimeValue{lo, 0}, TimeValue::infinity()}; }

#define EXPECT_PARSES_TO(text, expected)                                                            \
  do {                                                                                            \
    Formula got_ = parse_ok(text);                                                                \
    Formula want_ = (expected);                                                                   \
    EXPECT_TRUE(equal(got_, want_)) << "text: " << (text) << "\n got: " << (got_ ? to_string(got_) : "<fail>") \
                                    << "\nwant: " << to_string(want_);                            \
  } while (0)

const Formula a = at_named("R1", "A");
const Formula b = at_named("R1", "B");
const Formula c = at_named("R1", "C");

TEST(FormulaParser, Constants) {
  EXPECT_PARSES_TO("true", make_true());
  EXPECT_PARSES_TO("  false\n", make_false());
  EXPECT_PARSES_TO("(true)", make_true());
}

TEST(FormulaParser, CellForms) {
  EXPECT_PARSES_TO("R1@(1,3)", at("R1", 1, 3));
  EXPECT_PARSES_TO("R1 @ ( 1 , 3 )", at("R1", 1, 3));
  EXPECT_PARSES_TO("R1@W1.13", make_atom("R1", CellRef{CellRef::RegionIndex{"W1", 13}}));
  EXPECT_PARSES_TO("R_2@T1", at_named("R_2", "T1"));
  EXPECT_PARSES_TO("_x9@_y", at_named("_x9", "_y"));
  EXPECT_PARSES_TO("R1@(2147483647,0)", at("R1", 2147483647, 0));
  EXPECT_PARSES_TO("R1@W1.9223372036854775807",
                   make_atom("R1", CellRef{CellRef::RegionIndex{"W1", INT64_MAX}}));
}

TEST(FormulaParser, EveryAsciiOperator) {
  EXPECT_PARSES_TO("!R1@A", make_not(a));
  EXPECT_PARSES_TO("R1@A & R1@B", make_and(a, b));
  EXPECT_PARSES_TO("R1@A | R1@B", make_or(a, b));
  EXPECT_PARSES_TO("R1@A -> R1@B", make_implies(a, b));
  EXPECT_PARSES_TO("F[0,5] R1@A", make_eventually(iv(0, 5), a));
  EXPECT_PARSES_TO("G[2,3] R1@A", make_always(iv(2, 3), a));
  EXPECT_PARSES_TO("R1@A U[1,4] R1@B", make_until(iv(1, 4), a, b));
  EXPECT_PARSES_TO("F [0,5] R1@A", make_eventually(iv(0, 5), a));
  EXPECT_PARSES_TO("R1@A U [1,4] R1@B", make_until(iv(1, 4), a, b));
  EXPECT_PARSES_TO("F[ 0 , 5 ]R1@A", make_eventually(iv(0, 5), a));
}

TEST(FormulaParser, UnicodeAndAsciiAliases) {
  EXPECT_PARSES_TO("\xC2\xAC R1@A", make_not(a));                 // ¬
  EXPECT_PARSES_TO("R1@A \xE2\x88\xA7 R1@B", make_and(a, b));     // ∧
  EXPECT_PARSES_TO("R1@A\xE2\x88\xA8R1@B", make_or(a, b));        // ∨
  EXPECT_PARSES_TO("R1@A \xE2\x86\x92 R1@B", make_implies(a, b));  // →
  EXPECT_PARSES_TO("\xE2\x97\x87[0,5] R1@A", make_eventually(iv(0, 5), a));  // ◇
  EXPECT_PARSES_TO("\xE2\x96\xA1[0,5] R1@A", make_always(iv(0, 5), a));      // □
  EXPECT_PARSES_TO("<>[0,5] R1@A", make_eventually(iv(0, 5), a));
  EXPECT_PARSES_TO("[][0,5] R1@A", make_always(iv(0, 5), a));
  EXPECT_PARSES_TO("[] [0,5] <>[1,2] R1@A", make_always(iv(0, 5), make_eventually(iv(1, 2), a)));
}

TEST(FormulaParser, Precedence) {
  EXPECT_PARSES_TO("R1@A | R1@B & R1@C", make_or(a, make_and(b, c)));
  EXPECT_PARSES_TO("R1@A & R1@B | R1@C", make_or(make_and(a, b), c));
  EXPECT_PARSES_TO("R1@A & R1@B U[0,1] R1@C", make_and(a, make_until(iv(0, 1), b, c)));
  EXPECT_PARSES_TO("R1@A U[0,1] R1@B & R1@C", make_and(make_until(iv(0, 1), a, b), c));
  EXPECT_PARSES_TO("!R1@A U[0,1] R1@B", make_until(iv(0, 1), make_not(a), b));
  EXPECT_PARSES_TO("F[0,1] R1@A U[0,2] R1@B", make_until(iv(0, 2), make_eventually(iv(0, 1), a), b));
  EXPECT_PARSES_TO("F[0,1] R1@A & R1@B", make_and(make_eventually(iv(0, 1), a), b));
  EXPECT_PARSES_TO("!R1@A & R1@B", make_and(make_not(a), b));
  EXPECT_PARSES_TO("R1@A -> R1@B | R1@C", make_implies(a, make_or(b, c)));
  EXPECT_PARSES_TO("R1@A | R1@B -> R1@C", make_implies(make_or(a, b), c));
  EXPECT_PARSES_TO("!(R1@A & R1@B)", make_not(make_and(a, b)));
  EXPECT_PARSES_TO("F[0,1] (R1@A | R1@B)", make_eventually(iv(0, 1), make_or(a, b)));
}

TEST(FormulaParser, Associativity) {
  EXPECT_PARSES_TO("R1@A & R1@B & R1@C", make_and(make_and(a, b), c));
  EXPECT_PARSES_TO("R1@A | R1@B | R1@C", make_or(make_or(a, b), c));
  EXPECT_PARSES_TO("R1@A -> R1@B -> R1@C", make_implies(a, make_implies(b, c)));
  EXPECT_PARSES_TO("(R1@A -> R1@B) -> R1@C", make_implies(make_implies(a, b), c));
  EXPECT_PARSES_TO("R1@A U[0,1] R1@B U[2,3] R1@C", make_until(iv(2, 3), make_until(iv(0, 1), a, b), c));
  EXPECT_PARSES_TO("!!R1@A", make_not(make_not(a)));
  EXPECT_PARSES_TO("F[0,1] G[2,3] !R1@A", make_eventually(iv(0, 1), make_always(iv(2, 3), make_not(a))));
}

TEST(FormulaParser, KeywordLettersAreNamesOutsideOperatorPosition) {
  EXPECT_PARSES_TO("F@(0,0)", at("F", 0, 0));
  EXPECT_PARSES_TO("G @ X", at_named("G", "X"));
  EXPECT_PARSES_TO("U@U", at_named("U", "U"));
  EXPECT_PARSES_TO("true@(1,1)", at("true", 1, 1));
  EXPECT_PARSES_TO("R1@false", at_named("R1", "false"));
  EXPECT_PARSES_TO("R1@F.2", make_atom("R1", CellRef{CellRef::RegionIndex{"F", 2}}));
  EXPECT_PARSES_TO("R1@U U[0,1] U@G", make_until(iv(0, 1), at_named("R1", "U"), at_named("U", "G")));
  EXPECT_PARSES_TO("F[0,1] F@F", make_eventually(iv(0, 1), at_named("F", "F")));
  EXPECT_PARSES_TO("Fx@(0,0) & G1@(1,1)", make_and(at("Fx", 0, 0), at("G1", 1, 1)));
}

TEST(FormulaParser, DecimalBounds) {
  EXPECT_PARSES_TO("F[2.5,7] R1@A", make_eventually(Interval{{25, 1}, {7, 0}}, a));
  EXPECT_PARSES_TO("F[0.000000001,1] R1@A", make_eventually(Interval{{1, 9}, {1, 0}}, a));
  EXPECT_PARSES_TO("F[007,7.50] R1@A", make_eventually(Interval{{7, 0}, {75, 1}}, a));
  EXPECT_PARSES_TO("G[9223372036854775807,9223372036854775807] R1@A",
                   make_always(iv(INT64_MAX, INT64_MAX), a));
  EXPECT_PARSES_TO("G[3,3] R1@A", make_always(iv(3, 3), a));
}

TEST(FormulaParser, InfiniteUpperBound) {
  EXPECT_PARSES_TO("F[3,inf) R1@A", make_eventually(from(3), a));
  EXPECT_PARSES_TO("G[0,inf) R1@A", make_always(from(0), a));
  EXPECT_PARSES_TO("R1@A U[2,inf) R1@B", make_until(from(2), a, b));
  EXPECT_PARSES_TO("F[ 3 , inf ) R1@A", make_eventually(from(3), a));
  EXPECT_PARSES_TO("F[3,inf] R1@A", make_eventually(from(3), a));  // convenience spelling
  EXPECT_PARSES_TO("F[3,\xE2\x88\x9E) R1@A", make_eventually(from(3), a));  // ∞
  EXPECT_PARSES_TO("F[3,\xE2\x88\x9E] R1@A", make_eventually(from(3), a));
  EXPECT_PARSES_TO("<>[3,inf) R1@A", make_eventually(from(3), a));
  EXPECT_PARSES_TO("[][3,inf) R1@A", make_always(from(3), a));
  EXPECT_PARSES_TO("\xE2\x96\xA1[3,inf) R1@A", make_always(from(3), a));
  EXPECT_PARSES_TO("F[2.5,inf) R1@A", make_eventually(Interval{{25, 1}, TimeValue::infinity()}, a));
  EXPECT_PARSES_TO("F[9223372036854775807,inf) R1@A", make_eventually(from(INT64_MAX), a));
  EXPECT_PARSES_TO("F[0,inf) G[1,inf) R1@A", make_eventually(from(0), make_always(from(1), a)));
  EXPECT_PARSES_TO("G[0,5] F[1,inf) R1@A", make_always(iv(0, 5), make_eventually(from(1), a)));
  EXPECT_PARSES_TO("!F[0,inf) R1@A & R1@B", make_and(make_not(make_eventually(from(0), a)), b));
  EXPECT_PARSES_TO("R1@A U[0,inf) R1@B U[1,2] R1@C", make_until(iv(1, 2), make_until(from(0), a, b), c));
  EXPECT_PARSES_TO("F[0,inf) (R1@A | R1@B)", make_eventually(from(0), make_or(a, b)));
  // The bound is canonical in the AST: [a,inf] and [a,inf) are the same formula.
  const Formula closed = parse_ok("G[1,inf] R1@A");
  ASSERT_TRUE(closed);
  EXPECT_TRUE(closed->interval.unbounded());
  EXPECT_EQ(to_string(closed), "G[1,inf) R1@A");
  EXPECT_EQ(to_string(parse_ok("F[3,\xE2\x88\x9E) R1@A")), "F[3,inf) R1@A");
}

TEST(FormulaParser, InfIsStillANameOutsideBounds) {
  EXPECT_PARSES_TO("inf@(0,0)", at("inf", 0, 0));
  EXPECT_PARSES_TO("R1@inf", at_named("R1", "inf"));
  EXPECT_PARSES_TO("R1@inf.2", make_atom("R1", CellRef{CellRef::RegionIndex{"inf", 2}}));
  EXPECT_PARSES_TO("F[0,inf) inf@inf", make_eventually(from(0), at_named("inf", "inf")));
  EXPECT_PARSES_TO("F[0,3] R1@inf", make_eventually(iv(0, 3), at_named("R1", "inf")));
}

TEST(FormulaParser, PaperMissions) {
  const Formula r1 = parse_ok("G[7,10] R1@W1.13 & F[50,55] (R1@W1.15 & R4@W1.15)");
  ASSERT_TRUE(r1);
  auto w1 = [](std::int64_t k) { return CellRef{CellRef::RegionIndex{"W1", k}}; };
  EXPECT_TRUE(equal(r1, make_and(make_always(iv(7, 10), make_atom("R1", w1(13))),
                                 make_eventually(iv(50, 55), make_and(make_atom("R1", w1(15)),
                                                                      make_atom("R4", w1(15)))))));
  const Formula r3 = parse_ok("F[8,12] R3@W3.43 & G[25,28] R3@W3.75 & G[60,65] (R3@W3.55 & R2@W3.55)");
  ASSERT_TRUE(r3);
  const auto terms = conjuncts(r3);
  ASSERT_EQ(terms.size(), 3u);
  EXPECT_EQ(terms[0]->op, Op::Eventually);
  EXPECT_EQ(terms[1]->op, Op::Always);
  EXPECT_EQ(terms[2]->op, Op::Always);
  EXPECT_EQ(conjuncts(terms[2]->kids[0]).size(), 2u);
  const Formula r2 = parse_ok("G[12,15] R2@W2.4  &  G[30,35] R2@W2.8  &  G[67,70] R1@W2.15");
  ASSERT_TRUE(r2);
  EXPECT_EQ(conjuncts(r2).size(), 3u);
  EXPECT_EQ(to_string(r2), "G[12,15] R2@W2.4 & G[30,35] R2@W2.8 & G[67,70] R1@W2.15");
}

TEST(FormulaParser, SourceRanges) {
  const std::string text = "R1@(1,3) & F[0,5] R2@T";
  const Formula f = parse_ok(text);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->range, (SourceRange{0, static_cast<int>(text.size())}));
  EXPECT_EQ(f->kids[0]->range, (SourceRange{0, 8}));
  EXPECT_EQ(f->kids[1]->range, (SourceRange{11, static_cast<int>(text.size())}));
  EXPECT_EQ(f->kids[1]->kids[0]->range, (SourceRange{18, static_cast<int>(text.size())}));
}

TEST(FormulaParserErrors, UnexpectedEndPointsPastLastToken) {
  const Diagnostic d = parse_err("R1@(1,3) &   ");
  EXPECT_EQ(d.line, 1);
  EXPECT_EQ(d.column, 11);
  EXPECT_EQ(d.caret_begin, 10);
  EXPECT_EQ(d.caret_length, 1);
  EXPECT_EQ(d.source_line, "R1@(1,3) &   ");
  EXPECT_NE(d.message.find("end of input"), std::string::npos) << d.message;
  EXPECT_FALSE(parse_err("").message.empty());
  EXPECT_FALSE(parse_err("   ").message.empty());
}

TEST(FormulaParserErrors, CaretCoversOffendingToken) {
  Diagnostic d = parse_err("R1@(1,3) & & R2@(0,0)");
  EXPECT_EQ(d.column, 12);
  EXPECT_EQ(caret_text(d), "&");

  d = parse_err("R1@(1,3) R2@(0,0)");
  EXPECT_EQ(caret_text(d), "R2");
  EXPECT_NE(d.message.find("after the end"), std::string::npos) << d.message;

  d = parse_err("R1(1,3)");
  EXPECT_EQ(caret_text(d), "(");
  EXPECT_NE(d.message.find("'@'"), std::string::npos);

  d = parse_err("(R1@(1,3) & R1@(0,0)");
  EXPECT_EQ(d.caret_begin, 20);
  EXPECT_NE(d.message.find("')'"), std::string::npos);

  d = parse_err("R1@(1,3) $ R1@A");
  EXPECT_EQ(caret_text(d), "$");

  d = parse_err("R1@A & \xE2\x88\x80 R1@B");  // ∀ is not an operator: one caret span of 3 bytes
  EXPECT_EQ(caret_text(d), "\xE2\x88\x80");
  EXPECT_NE(d.message.find("unexpected character"), std::string::npos);

  d = parse_err("R1@");
  EXPECT_NE(d.message.find("cell"), std::string::npos);

  d = parse_err("R1@W1.");
  EXPECT_NE(d.message.find("index"), std::string::npos) << d.message;

  d = parse_err("F R1@A");
  EXPECT_EQ(caret_text(d), "F");
  EXPECT_NE(d.message.find("interval"), std::string::npos);

  d = parse_err("<> R1@A");
  EXPECT_EQ(caret_text(d), "R1");

  d = parse_err("U[0,1] R1@A");
  EXPECT_EQ(caret_text(d), "U");

  d = parse_err("F[0,1 R1@A");
  EXPECT_EQ(caret_text(d), "R1");
}

TEST(FormulaParserErrors, BadBounds) {
  Diagnostic d = parse_err("F[-1,2] R1@A");
  EXPECT_EQ(caret_text(d), "-1");
  EXPECT_NE(d.message.find("non-negative"), std::string::npos);

  d = parse_err("G[7,10] R1@A & F[55,50] R1@B");
  EXPECT_EQ(caret_text(d), "[55,50]");
  EXPECT_EQ(d.column, 17);
  EXPECT_NE(d.message.find("reversed"), std::string::npos);

  d = parse_err("F[2.5,2.25] R1@A");
  EXPECT_EQ(caret_text(d), "[2.5,2.25]");

  d = parse_err("F[0.0000000001,1] R1@A");
  EXPECT_EQ(caret_text(d), "0.0000000001");
  EXPECT_NE(d.message.find("fractional"), std::string::npos);

  d = parse_err("F[0,9223372036854775808] R1@A");
  EXPECT_EQ(caret_text(d), "9223372036854775808");
  EXPECT_NE(d.message.find("too large"), std::string::npos);

  d = parse_err("F[0,922337203685477580.8] R1@A");  // the mantissa overflows, not the value
  EXPECT_NE(d.message.find("too large"), std::string::npos);

  d = parse_err("F[a,2] R1@A");
  EXPECT_EQ(caret_text(d), "a");
  d = parse_err("F[1;2] R1@A");
  EXPECT_EQ(caret_text(d), ";");
  d = parse_err("F[1,2 R1@A");
  EXPECT_EQ(caret_text(d), "R1");
  d = parse_err("F[1.,2] R1@A");
  EXPECT_EQ(caret_text(d), ".");
}

TEST(FormulaParserErrors, BadInfiniteBounds) {
  // inf only as the upper bound.
  Diagnostic d = parse_err("F[inf,inf) R1@A");
  EXPECT_EQ(caret_text(d), "inf");
  EXPECT_EQ(d.column, 3);
  EXPECT_NE(d.message.find("lower bound cannot be inf"), std::string::npos) << d.message;
  d = parse_err("G[\xE2\x88\x9E,5] R1@A");
  EXPECT_EQ(caret_text(d), "\xE2\x88\x9E");
  EXPECT_NE(d.message.find("lower bound"), std::string::npos) << d.message;
  d = parse_err("R1@A U[inf,inf] R1@B");
  EXPECT_EQ(d.caret_begin, 7);
  EXPECT_EQ(caret_text(d), "inf");

  // An unclosed [a,inf: the caret is on what came instead of the closer.
  d = parse_err("F[0,inf R1@A");
  EXPECT_EQ(caret_text(d), "R1");
  EXPECT_NE(d.message.find("expected ')'"), std::string::npos) << d.message;
  EXPECT_NE(d.message.find("[0,inf"), std::string::npos) << d.message;
  d = parse_err("F[0,inf");
  EXPECT_EQ(d.caret_begin, 7);  // just past "inf", at end of input
  EXPECT_NE(d.message.find("end of input"), std::string::npos) << d.message;
  d = parse_err("F[0,inf,5] R1@A");
  EXPECT_EQ(caret_text(d), ",");

  // ')' closes only an unbounded interval: a finite upper bound is part of the window.
  d = parse_err("F[0,5) R1@A");
  EXPECT_EQ(caret_text(d), ")");
  EXPECT_EQ(d.column, 6);
  EXPECT_NE(d.message.find("']'"), std::string::npos) << d.message;
  d = parse_err("G[1.5,2.5) R1@A");
  EXPECT_EQ(caret_text(d), ")");

  // Other spellings of infinity are not bounds (and say that inf would be).
  d = parse_err("F[0,infinity) R1@A");
  EXPECT_EQ(caret_text(d), "infinity");
  EXPECT_NE(d.message.find("or inf"), std::string::npos) << d.message;
  d = parse_err("F[0,INF) R1@A");
  EXPECT_EQ(caret_text(d), "INF");
  d = parse_err("F[0,-inf) R1@A");
  EXPECT_EQ(caret_text(d), "-");
  // The lower-bound message does not offer inf.
  d = parse_err("F[x,inf) R1@A");
  EXPECT_EQ(caret_text(d), "x");
  EXPECT_EQ(d.message.find("or inf"), std::string::npos) << d.message;
  // An interval opened with '(' is not an interval.
  d = parse_err("F(0,inf) R1@A");
  EXPECT_EQ(caret_text(d), "F");
  // The sign outside an interval is just an unexpected token.
  d = parse_err("R1@A & \xE2\x88\x9E");
  EXPECT_EQ(caret_text(d), "\xE2\x88\x9E");
}

TEST(FormulaParserErrors, BadCoordinates) {
  Diagnostic d = parse_err("R1@(-1,3)");
  EXPECT_EQ(caret_text(d), "-1");
  d = parse_err("R1@(1,-3)");
  EXPECT_EQ(caret_text(d), "-3");
  d = parse_err("R1@(2147483648,0)");
  EXPECT_EQ(caret_text(d), "2147483648");
  EXPECT_NE(d.message.find("too large"), std::string::npos);
  d = parse_err("R1@(99999999999999999999999,0)");
  EXPECT_NE(d.message.find("too large"), std::string::npos);
  d = parse_err("R1@(1.5,0)");
  EXPECT_EQ(caret_text(d), "1.5");
  d = parse_err("R1@(1 2)");
  EXPECT_EQ(caret_text(d), "2");
  d = parse_err("R1@W1.99999999999999999999");
  EXPECT_NE(d.message.find("too large"), std::string::npos);
  d = parse_err("R1@W1.2.5");
  EXPECT_EQ(caret_text(d), "2.5");
}

TEST(FormulaParserErrors, MultiLineTextReportsTheLine) {
  const Diagnostic d = parse_err("R1@(1,3) &\r\n  G[5,2] R2@(0,0)\n & true");
  EXPECT_EQ(d.line, 2);
  EXPECT_EQ(d.column, 4);
  EXPECT_EQ(d.source_line, "  G[5,2] R2@(0,0)");
  EXPECT_EQ(caret_text(d), "[5,2]");
  const std::string shown = d.format();
  EXPECT_NE(shown.find("2:4:"), std::string::npos) << shown;
  EXPECT_NE(shown.find("\n     ^^^^^"), std::string::npos) << shown;
}

TEST(FormulaParserLimits, DeepNestingIsAnErrorNotACrash) {
  const int n = 100000;
  const std::string parens = std::string(n, '(') + "true" + std::string(n, ')');
  const std::string nots = std::string(n, '!') + "true";
  std::string evs;
  std::string ands = "true";
  std::string imps = "true";
  std::string untils = "true";
  for (int i = 0; i < n; ++i) {
    evs += "F[0,1] ";
    ands += " & true";
    imps += " -> true";
    untils += " U[0,1] true";
  }
  evs += "true";
  for (const std::string* text : std::vector<const std::string*>{&parens, &nots, &evs, &ands, &imps, &untils}) {
    const Diagnostic d = parse_err(*text, ParseLimits{200, 1 << 24});
    EXPECT_NE(d.message.find("nests more than 200"), std::string::npos) << d.message;
  }
  // Opening parentheses only, never closed: the limit is hit before the missing ')'.
  EXPECT_NE(parse_err(std::string(n, '(')).message.find("nests"), std::string::npos);
}

TEST(FormulaParserLimits, DepthLimitIsExact) {
  const ParseLimits five{5, 1 << 20};
  EXPECT_TRUE(parse_formula("!!!!!true", five));
  EXPECT_FALSE(parse_formula("!!!!!!true", five));
  EXPECT_TRUE(parse_formula("((((!true))))", five));
  EXPECT_FALSE(parse_formula("(((((!true)))))", five));
  EXPECT_TRUE(parse_formula("true & true & true & true & true & true", five));
  EXPECT_FALSE(parse_formula("true & true & true & true & true & true & true", five));
  EXPECT_TRUE(parse_formula(std::string(200, '!') + "true"));
  EXPECT_FALSE(parse_formula(std::string(201, '!') + "true"));
  const Diagnostic d = parse_err("!!!!!!true", five);
  EXPECT_EQ(d.caret_begin, 5);
}

TEST(FormulaParserLimits, MaxLength) {
  const ParseLimits small{200, 10};
  EXPECT_TRUE(parse_formula("R1@(1,3)", small));
  const Diagnostic d = parse_err("R1@(1,3) & R1@(1,4)", small);
  EXPECT_NE(d.message.find("longer than"), std::string::npos);
  EXPECT_EQ(d.caret_begin, 10);
}

/// Parsing never throws; whatever parses prints to text that parses back to an equal formula.
void check_robust(const std::string& text) {
  Result<Formula> r = Result<Formula>::failure({});
  ASSERT_NO_THROW(r = parse_formula(text)) << text;
  if (!r) {
    const Diagnostic& d = r.error();
    EXPECT_FALSE(d.message.empty());
    EXPECT_GE(d.caret_begin, 0);
    EXPECT_LE(static_cast<std::size_t>(d.caret_begin), d.source_line.size());
    EXPECT_GE(d.line, 1);
    return;
  }
  const std::string printed = to_string(r.value());
  auto again = parse_formula(printed);
  ASSERT_TRUE(again) << text << " -> " << printed << ": " << again.error().format();
  EXPECT_TRUE(equal(r.value(), again.value())) << text << " -> " << printed;
}

TEST(FormulaParserRobustness, RandomBytes) {
  std::mt19937 rng(12345);
  const std::string alphabet = "RFGU1@().,[]!&|-><_ 0123456789truefalseWinf\n\t\xC2\xAC\xE2\x88\xA7\x97\x87\x9E\xFF";
  for (int i = 0; i < 20000; ++i) {
    std::string s(std::uniform_int_distribution<int>(0, 40)(rng), ' ');
    for (auto& ch : s) ch = alphabet[std::uniform_int_distribution<std::size_t>(0, alphabet.size() - 1)(rng)];
    check_robust(s);
  }
}

TEST(FormulaParserRobustness, MutatedMissions) {
  const std::vector<std::string> seeds = {
      "G[7,10] R1@W1.13 & F[50,55] (R1@W1.15 & R4@W1.15)",
      "F[8,12] R3@W3.43 & G[25,28] R3@W3.75 & G[60,65] (R3@W3.55 & R2@W3.55)",
      "!(R1@(1,2) -> R2@T) U[0.5,2.25] \xE2\x97\x87[1,2] R1@(0,0) | []\xE2\x96\xA1[0,1] F@U",
      "G[3,inf) R1@W1.13 & F[0,\xE2\x88\x9E) inf@inf | R1@A U[2.5,inf] G[0,inf) R2@(1,1)"};
  const std::string pieces[] = {"(", ")", "[", "]", ",", ".", "@", "!", "&", "|", "->", "U", "F", "G",
                                "<>", "[]", "-", "0", "9", "2.5", " ", "R1", "\xE2\x88\xA8", "\xE2",
                                "inf", ",inf)", "\xE2\x88\x9E"};
  std::mt19937 rng(777);
  for (int i = 0; i < 20000; ++i) {
    std::string s = seeds[static_cast<std::size_t>(i) % seeds.size()];
    const int edits = std::uniform_int_distribution<int>(1, 4)(rng);
    for (int e = 0; e < edits && !s.empty(); ++e) {
      const std::size_t pos = std::uniform_int_distribution<std::size_t>(0, s.size() - 1)(rng);
      const std::string& p = pieces[std::uniform_int_distribution<std::size_t>(0, std::size(pieces) - 1)(rng)];
      switch (rng() % 3) {
        case 0: s.insert(pos, p); break;
        case 1: s.erase(pos, 1 + rng() % 3); break;
        default: s.replace(pos, 1, p); break;
      }
    }
    check_robust(s);
  }
}

}  // namespace
}  // namespace mitl
