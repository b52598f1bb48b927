#pragma once
/// \file formula.hpp
/// MITL formula AST (DESIGN.md §4). Nodes are immutable and shared; build them with the
/// factory functions below or with parse_formula() (formula_parser.hpp).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "mitl/cell.hpp"
#include "mitl/diagnostic.hpp"

namespace mitl {

/// An exact non-negative decimal time value in time units: mantissa / 10^scale.
/// "2.5" is {25, 1}; "7" is {7, 0}. Two values are equal when they denote the same number.
struct TimeValue {
  std::int64_t mantissa = 0;  ///< >= 0
  int scale = 0;              ///< number of decimal digits, 0..9
  /// mantissa * ticks_per_unit / 10^scale when that is an integer that fits; nullopt otherwise
  /// (the bound does not land on the tick grid, or overflows).
  [[nodiscard]] std::optional<Tick> to_ticks(int ticks_per_unit) const;
  /// Shortest decimal text: "7", "2.5".
  [[nodiscard]] std::string to_string() const;
  friend bool operator==(const TimeValue& a, const TimeValue& b);
  friend bool operator<(const TimeValue& a, const TimeValue& b);
  friend bool operator<=(const TimeValue& a, const TimeValue& b) { return !(b < a); }
};

/// Interval [lo, hi] in time units (closed).
struct Interval {
  TimeValue lo;
  TimeValue hi;
  friend bool operator==(const Interval&, const Interval&) = default;
};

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
Formula make_eventually(Interval i, Formula f);
Formula make_always(Interval i, Formula f);
Formula make_until(Interval i, Formula a, Formula b);

/// Conjunction of all items (left-associated); `true` when empty.
Formula make_conjunction(const std::vector<Formula>& items);
/// The top-level conjuncts of f: And nodes flattened left to right; a non-And is one conjunct.
std::vector<Formula> conjuncts(const Formula& f);

/// Prints f in the ASCII syntax of DESIGN.md §4 with minimal parentheses; parse_formula() of
/// the output gives a formula equal() to f. Example: "G[7,10] R1@(1,3) & F[50,55] R1@(1,5)".
std::string to_string(const Formula& f);
/// Prints a cell reference as written: "(1,3)", "W1.13", "T1".
std::string to_string(const CellRef& c);

}  // namespace mitl
