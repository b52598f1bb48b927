#pragma once
/// \file formula_parser.hpp
/// Parser for the mission formula syntax of docs/design.md §4.
#include <string_view>

#include "mitl/formula/formula.hpp"
#include "mitl/base/result.hpp"

namespace mitl {

/// Limits that keep hostile input from exhausting the stack or memory.
struct ParseLimits {
  int max_depth = 200;          ///< maximum nesting of operators and parentheses
  std::size_t max_length = 1 << 20;  ///< maximum input length in bytes
};

/// Parses `text`. Accepts ASCII and Unicode operators (F <> ◇, G [] □, & ∧, | ∨, ! ¬, ->).
/// Intervals are `[a,b]` with a <= b, or `[a,inf)` (also `[a,inf]`, `[a,∞)`) for an unbounded
/// upper end; inf as a lower bound, and ')' after a finite upper bound, are errors.
/// Precedence: unary tightest, then U, then &, then |, then -> (right-assoc); &, |, U are
/// left-assoc. Never throws on bad input: returns a Diagnostic whose `source_line` is the
/// input line and whose caret marks the offending range (column is 1-based in bytes).
Result<Formula> parse_formula(std::string_view text, const ParseLimits& limits = {});

}  // namespace mitl
