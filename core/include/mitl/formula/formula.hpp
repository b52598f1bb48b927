#pragma once
/// \file formula.hpp
/// MITL formula AST (docs/design.md §4). Nodes are immutable and shared; build them with the
/// factory functions below or with parse_formula() (formula_parser.hpp).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/base/diagnostic.hpp"

namespace mitl {

/// An exact non-negative decimal time value in time units: mantissa / 10^scale, or the
/// unbounded end ∞ of `F[a,inf)` (docs/design.md §2 allows b = ∞).
/// "2.5" is {25, 1}; "7" is {7, 0}; ∞ is TimeValue::infinity(). Two finite values are equal
/// when they denote the same number; ∞ equals only ∞ and is greater than every finite value.
struct TimeValue {
  std::int64_t mantissa = 0;  ///< >= 0; ignored when infinite
  int scale = 0;              ///< number of decimal digits, 0..9; ignored when infinite
  bool infinite = false;      ///< ∞: only ever an interval's upper bound
  /// The unbounded upper end.
  [[nodiscard]] static constexpr TimeValue infinity() { return TimeValue{0, 0, true}; }
  /// mantissa * ticks_per_unit / 10^scale when that is an integer that fits; nullopt otherwise
  /// (the bound does not land on the tick grid, or overflows, or ticks_per_unit < 1).
  /// ∞ gives kTickInfinity. A finite value may exceed kTickInfinity ticks: callers that use
  /// kTickInfinity as "unbounded" must test `infinite`, not the tick count.
  [[nodiscard]] std::optional<Tick> to_ticks(int ticks_per_unit) const;
  /// Shortest decimal text: "7", "2.5"; "inf" for ∞.
  [[nodiscard]] std::string to_string() const;
  friend bool operator==(const TimeValue& a, const TimeValue& b);
  friend bool operator<(const TimeValue& a, const TimeValue& b);
  friend bool operator<=(const TimeValue& a, const TimeValue& b) { return !(b < a); }
};

/// Interval in time units: [lo, hi] (closed) for finite hi, [lo, ∞) when hi is infinite.
/// lo is always finite (the parser and the temporal factories enforce it).
struct Interval {
  TimeValue lo;
  TimeValue hi;
  /// Whether the upper end is ∞.
  [[nodiscard]] bool unbounded() const { return hi.infinite; }
  friend bool operator==(const Interval&, const Interval&) = default;
};

/// Canonical text of an interval as the parser reads it: "[2.5,7]", "[3,inf)".
std::string to_string(const Interval& i);

/// A cell as written in a formula: "(row,col)", "REGION.INDEX" or a named cell "NAME".
struct CellRef {
  struct Coord {
    Cell cell;
    friend bool operator==(const Coord&, const Coord&) = default;
  };
  struct RegionIndex {
    std::string region;
    std::int64_t index = 0;
    friend bool operator==(const RegionIndex&, const RegionIndex&) = default;
  };
  struct Named {
    std::string name;
    friend bool operator==(const Named&, const Named&) = default;
  };
  std::variant<Coord, RegionIndex, Named> ref;
  /// The resolved cell when this is a Coord.
  [[nodiscard]] const Cell* coord() const { return std::get_if<Coord>(&ref) ? &std::get<Coord>(ref).cell : nullptr; }
  friend bool operator==(const CellRef&, const CellRef&) = default;
};

enum class Op { True, False, Atom, Not, And, Or, Implies, Eventually, Always, Until };

struct Node;
/// Shared immutable formula.
using Formula = std::shared_ptr<const Node>;

/// One AST node. Binary operators (And, Or, Implies, Until) have two children, unary (Not,
/// Eventually, Always) one, atoms and constants none.
struct Node {
  Op op = Op::True;
  std::string robot;      ///< Atom: robot name, e.g. "R1"
  CellRef cell;           ///< Atom: where
  Interval interval;      ///< Eventually, Always, Until
  std::vector<Formula> kids;
  SourceRange range;      ///< where the node came from in the parsed text (not compared)
};

/// Structural equality (ignores source ranges).
bool equal(const Formula& a, const Formula& b);

// Factories (ranges default to empty).
Formula make_true();
Formula make_false();
Formula make_atom(std::string robot, CellRef cell);
Formula make_atom(std::string robot, Cell cell);
Formula make_not(Formula f);
Formula make_and(Formula a, Formula b);
Formula make_or(Formula a, Formula b);
Formula make_implies(Formula a, Formula b);
/// The temporal factories throw InvalidArgument when i.lo is infinite (a window that opens at
/// ∞ has no meaning and no text); reversed finite intervals are allowed (an empty window).
Formula make_eventually(Interval i, Formula f);
Formula make_always(Interval i, Formula f);
Formula make_until(Interval i, Formula a, Formula b);

/// Conjunction of all items (left-associated); `true` when empty.
Formula make_conjunction(const std::vector<Formula>& items);
/// The top-level conjuncts of f: And nodes flattened left to right; a non-And is one conjunct.
std::vector<Formula> conjuncts(const Formula& f);

/// Prints f in the ASCII syntax of docs/design.md §4 with minimal parentheses; an unbounded interval
/// prints as "[a,inf)". parse_formula() of the output gives a formula equal() to f (when every
/// interval is ordered, lo <= hi, as the parser guarantees). Example: "G[7,10] R1@(1,3) & F[50,55] R1@(1,5)".
std::string to_string(const Formula& f);
/// Prints a cell reference as written: "(1,3)", "W1.13", "T1".
std::string to_string(const CellRef& c);

}  // namespace mitl
