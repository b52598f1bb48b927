#include "mitl/formula/formula_parser.hpp"

#include <algorithm>
#include <climits>
#include <new>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "formula_lexer.hpp"

namespace mitl {

namespace {

using detail::Lexer;
using detail::Tok;
using detail::Token;

constexpr int kMaxFractionDigits = 9;

/// A parsed subformula with its nesting level (operators and parentheses on the deepest path,
/// atoms are 0) and the byte range it spans, parentheses included. `f == nullptr` = failure.
struct Sub {
  Formula f;
  int height = 0;
  int begin = 0;
  int end = 0;
};

std::string quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

/// Recursive descent over the precedence ladder -> | & U unary primary. Left-associative
/// levels loop instead of recursing; only parentheses and unary operators recurse, and both
/// are bounded by ParseLimits::max_depth before the recursive call is made.
class Parser {
 public:
  Parser(std::string_view text, const ParseLimits& limits) : text_(text), limits_(limits), lex_(text) {}

  Result<Formula> run() {
    if (text_.size() > limits_.max_length || text_.size() > static_cast<std::size_t>(INT_MAX / 2)) {
      const int at = static_cast<int>(std::min<std::size_t>(limits_.max_length, static_cast<std::size_t>(INT_MAX / 2)));
      fail(at, at + 1, "formula is longer than the limit of " + std::to_string(limits_.max_length) + " bytes");
      return Result<Formula>::failure(std::move(*error_));
    }
    Sub s = parse_implies();
    if (s.f) {
      const Token t = lex_.peek();
      if (t.kind != Tok::End) fail(t, "unexpected " + quoted(detail::describe(t)) + " after the end of the formula");
    }
    if (error_) return Result<Formula>::failure(std::move(*error_));
    return s.f;
  }

 private:
  // ---- errors ------------------------------------------------------------------------------

  /// Records the first error only: later ones are consequences of it.
  Sub fail(int begin, int end, std::string message) {
    if (error_) return {};
    const auto b = static_cast<std::size_t>(std::clamp(begin, 0, static_cast<int>(text_.size())));
    const std::size_t nl = b == 0 ? std::string_view::npos : text_.rfind('\n', b - 1);
    const std::size_t line_start = nl == std::string_view::npos ? 0 : nl + 1;
    std::size_t line_end = text_.find('\n', b);
    if (line_end == std::string_view::npos) line_end = text_.size();
    if (line_end > line_start && text_[line_end - 1] == '\r') --line_end;
    Diagnostic d;
    d.message = std::move(message);
    d.line = 1 + static_cast<int>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(line_start), '\n'));
    d.column = static_cast<int>(b - line_start) + 1;
    d.source_line = std::string(text_.substr(line_start, line_end - line_start));
    d.caret_begin = static_cast<int>(b - line_start);
    const int room = static_cast<int>(line_end) - static_cast<int>(b);
    d.caret_length = std::max(1, std::min(end - static_cast<int>(b), room));
    error_ = std::move(d);
    return {};
  }

  /// At end of input the caret goes just past the last consumed token, on its line.
  Sub fail(const Token& t, std::string message) {
    if (t.kind == Tok::End) return fail(lex_.position(), lex_.position() + 1, std::move(message));
    return fail(t.begin, t.end, std::move(message));
  }

  Sub too_deep(int begin, int end) {
    return fail(begin, end, "formula nests more than " + std::to_string(limits_.max_depth) +
                                " levels of operators and parentheses");
  }

  // ---- node construction -------------------------------------------------------------------

  static std::shared_ptr<Node> node(Op op, int begin, int end) {
    auto n = std::make_shared<Node>();
    n->op = op;
    n->range = SourceRange{begin, end};
    return n;
  }

  Sub binary(Op op, const Token& op_tok, Sub a, Sub b, Interval interval = {}) {
    const int height = std::max(a.height, b.height) + 1;
    if (height > limits_.max_depth) return too_deep(op_tok.begin, op_tok.end);
    auto n = node(op, a.begin, b.end);
    n->interval = interval;
    n->kids = {std::move(a.f), std::move(b.f)};
    return {std::move(n), height, a.begin, b.end};
  }

  /// Accounts for one more level of recursion (an open parenthesis or unary operator).
  bool enter(const Token& at) {
    if (++depth_ > limits_.max_depth) {
      too_deep(at.begin, at.end);
      return false;
    }
    return true;
  }

  // ---- grammar -----------------------------------------------------------------------------

  Sub parse_implies() {
    std::vector<Sub> items;
    std::vector<Token> arrows;
    items.push_back(parse_or());
    if (!items.back().f) return {};
    while (lex_.peek().kind == Tok::Implies) {
      arrows.push_back(lex_.next());
      // The fold below nests one level per arrow; stop before collecting an unbounded chain.
      if (static_cast<int>(arrows.size()) > limits_.max_depth) return too_deep(arrows.back().begin, arrows.back().end);
      items.push_back(parse_or());
      if (!items.back().f) return {};
    }
    // Right-associative: a -> b -> c is a -> (b -> c).
    Sub acc = std::move(items.back());
    for (std::size_t i = items.size() - 1; i-- > 0;) {
      acc = binary(Op::Implies, arrows[i], std::move(items[i]), std::move(acc));
      if (!acc.f) return {};
    }
    return acc;
  }

  Sub parse_or() {
    Sub acc = parse_and();
    while (acc.f && lex_.peek().kind == Tok::Or) {
      const Token op = lex_.next();
      Sub rhs = parse_and();
      if (!rhs.f) return {};
      acc = binary(Op::Or, op, std::move(acc), std::move(rhs));
    }
    return acc;
  }

  Sub parse_and() {
    Sub acc = parse_until();
    while (acc.f && lex_.peek().kind == Tok::And) {
      const Token op = lex_.next();
      Sub rhs = parse_until();
      if (!rhs.f) return {};
      acc = binary(Op::And, op, std::move(acc), std::move(rhs));
    }
    return acc;
  }

  Sub parse_until() {
    Sub acc = parse_unary();
    while (acc.f && lex_.peek().kind == Tok::Until) {
      const Token op = lex_.next();
      std::optional<Interval> iv = parse_interval(op);
      if (!iv) return {};
      Sub rhs = parse_unary();
      if (!rhs.f) return {};
      acc = binary(Op::Until, op, std::move(acc), std::move(rhs), *iv);
    }
    return acc;
  }

  Sub parse_unary() {
    const Token t = lex_.peek();
    if (t.kind != Tok::Not && t.kind != Tok::Eventually && t.kind != Tok::Always) return parse_primary();
    lex_.next();
    Interval iv;
    if (t.kind != Tok::Not) {
      std::optional<Interval> parsed = parse_interval(t);
      if (!parsed) return {};
      iv = *parsed;
    }
    if (!enter(t)) return {};
    Sub kid = parse_unary();
    --depth_;
    if (!kid.f) return {};
    if (kid.height + 1 > limits_.max_depth) return too_deep(t.begin, t.end);
    const Op op = t.kind == Tok::Not ? Op::Not : t.kind == Tok::Eventually ? Op::Eventually : Op::Always;
    auto n = node(op, t.begin, kid.end);
    n->interval = iv;
    n->kids = {std::move(kid.f)};
    return {std::move(n), kid.height + 1, t.begin, kid.end};
  }

  Sub parse_primary() {
    const Token t = lex_.peek();
    switch (t.kind) {
      case Tok::LParen: {
        lex_.next();
        if (!enter(t)) return {};
        Sub inner = parse_implies();
        --depth_;
        if (!inner.f) return {};
        const Token close = lex_.peek();
        if (close.kind != Tok::RParen)
          return fail(close, "expected ')' to close the '(' at column " + std::to_string(column_of(t.begin)) +
                                 ", found " + quoted_or_end(close));
        lex_.next();
        if (inner.height + 1 > limits_.max_depth) return too_deep(t.begin, t.end);
        return {std::move(inner.f), inner.height + 1, t.begin, close.end};
      }
      case Tok::True:
      case Tok::False: {
        lex_.next();
        return {node(t.kind == Tok::True ? Op::True : Op::False, t.begin, t.end), 0, t.begin, t.end};
      }
      case Tok::Ident: return parse_atom();
      case Tok::Until:
        return fail(t, "'U[a,b]' needs a formula on its left, e.g. 'R1@A U[0,5] R1@B'");
      case Tok::Invalid: return fail(t, "unexpected character " + quoted(t.text));
      case Tok::End: return fail(t, "expected a formula, found end of input");
      default: return fail(t, "expected a formula, found " + quoted(t.text));
    }
  }

  Sub parse_atom() {
    const Token robot = lex_.next();
    const Token at = lex_.peek();
    if (at.kind != Tok::At) {
      if (robot.text == "F" || robot.text == "G")
        return fail(robot, quoted(robot.text) + " is an operator only before an interval, e.g. " +
                               std::string(robot.text) + "[0,5] R1@(1,3)");
      return fail(at, "expected '@' after robot name " + quoted(robot.text) + ", found " + quoted_or_end(at));
    }
    lex_.next();
    auto n = node(Op::Atom, robot.begin, robot.end);
    if (!parse_cell(n->cell)) return {};
    const int end = lex_.position();
    n->range.end = end;
    n->robot = std::string(robot.text);
    return {std::move(n), 0, robot.begin, end};
  }

  /// Fills `out` in place (a returned std::variant trips a false -Wmaybe-uninitialized in g++ 12).
  bool parse_cell(CellRef& out) {
    const Token t = lex_.next();
    if (t.kind == Tok::LParen) {
      std::optional<std::int64_t> row = parse_whole("row", INT_MAX);
      if (!row) return false;
      if (!expect(Tok::Comma, "',' between row and column")) return false;
      std::optional<std::int64_t> col = parse_whole("column", INT_MAX);
      if (!col) return false;
      if (!expect(Tok::RParen, "')' after the column")) return false;
      out.ref.emplace<CellRef::Coord>(CellRef::Coord{Cell{static_cast<int>(*row), static_cast<int>(*col)}});
      return true;
    }
    if (t.is_word()) {
      const Token dot = lex_.peek();
      if (dot.kind != Tok::Dot || dot.begin != t.end) {
        out.ref.emplace<CellRef::Named>().name = std::string(t.text);
        return true;
      }
      lex_.next();
      const Token num = lex_.peek();
      if (num.kind != Tok::Number || num.begin != dot.end) {
        fail(num, "expected a cell index right after " + quoted(std::string(t.text) + "."));
        return false;
      }
      std::optional<std::int64_t> index = parse_whole("region index", INT64_MAX);
      if (!index) return false;
      auto& ri = out.ref.emplace<CellRef::RegionIndex>();
      ri.region = std::string(t.text);
      ri.index = *index;
      return true;
    }
    fail(t, "expected a cell after '@': (row,col), REGION.INDEX or NAME, found " + quoted_or_end(t));
    return false;
  }

  /// A non-negative whole number no larger than `max`.
  std::optional<std::int64_t> parse_whole(const std::string& what, std::int64_t max) {
    const Token t = lex_.next();
    if (t.kind == Tok::Minus) {
      const Token num = lex_.peek();
      fail(t.begin, num.kind == Tok::Number ? num.end : t.end, what + " must be non-negative");
      return std::nullopt;
    }
    if (t.kind != Tok::Number) {
      fail(t, "expected a " + what + " (a non-negative whole number), found " + quoted_or_end(t));
      return std::nullopt;
    }
    std::int64_t v = 0;
    for (char c : t.text) {
      if (c == '.') {
        fail(t, what + " " + quoted(t.text) + " must be a whole number");
        return std::nullopt;
      }
      if (v > (max - (c - '0')) / 10) {
        fail(t, what + " " + quoted(t.text) + " is too large (at most " + std::to_string(max) + ")");
        return std::nullopt;
      }
      v = v * 10 + (c - '0');
    }
    return v;
  }

  /// "[a,b]", "[a,inf)" or "[a,inf]" (inf also spelled as the infinity sign). The upper end
  /// decides the closer: ')' only after inf, since a finite end is always included.
  std::optional<Interval> parse_interval(const Token& op) {
    const Token open = lex_.next();
    if (open.kind != Tok::LBracket) {
      fail(open, "expected an interval '[a,b]' after " + quoted(op.text) + ", found " + quoted_or_end(open));
      return std::nullopt;
    }
    std::optional<TimeValue> lo = parse_bound(/*upper=*/false);
    if (!lo) return std::nullopt;
    if (!expect(Tok::Comma, "',' between the interval bounds")) return std::nullopt;
    std::optional<TimeValue> hi = parse_bound(/*upper=*/true);
    if (!hi) return std::nullopt;
    const Token close = lex_.next();
    if (hi->infinite) {
      if (close.kind != Tok::RParen && close.kind != Tok::RBracket) {
        fail(close, "expected ')' to close the interval [" + lo->to_string() + ",inf, found " + quoted_or_end(close));
        return std::nullopt;
      }
      return Interval{*lo, *hi};
    }
    if (close.kind == Tok::RParen) {
      fail(close, "a finite upper bound is included: close the interval with ']' (only [a,inf) is open)");
      return std::nullopt;
    }
    if (close.kind != Tok::RBracket) {
      fail(close, "expected ']' to close the interval, found " + quoted_or_end(close));
      return std::nullopt;
    }
    if (*hi < *lo) {
      fail(open.begin, close.end,
           "interval [" + lo->to_string() + "," + hi->to_string() + "] is reversed: the lower bound exceeds the upper");
      return std::nullopt;
    }
    return Interval{*lo, *hi};
  }

  /// Whether t spells infinity: the word "inf" or the infinity sign.
  static bool is_infinity(const Token& t) {
    return t.kind == Tok::Infinity || (t.kind == Tok::Ident && t.text == "inf");
  }

  /// A non-negative decimal: digits, optionally '.' and at most 9 fractional digits, whose
  /// digits read as one integer (the mantissa) fit in int64; or, for the `upper` bound, inf.
  std::optional<TimeValue> parse_bound(bool upper) {
    const Token t = lex_.next();
    if (is_infinity(t)) {
      if (upper) return TimeValue::infinity();
      fail(t, "the lower bound cannot be inf: only the upper bound may be unbounded, e.g. F[0,inf)");
      return std::nullopt;
    }
    if (t.kind == Tok::Minus) {
      const Token num = lex_.peek();
      fail(t.begin, num.kind == Tok::Number ? num.end : t.end, "interval bounds must be non-negative");
      return std::nullopt;
    }
    if (t.kind != Tok::Number) {
      fail(t, std::string("expected an interval bound (a non-negative number") + (upper ? " or inf" : "") +
                  "), found " + quoted_or_end(t));
      return std::nullopt;
    }
    TimeValue v;
    bool fraction = false;
    for (char c : t.text) {
      if (c == '.') {
        fraction = true;
        continue;
      }
      if (fraction && ++v.scale > kMaxFractionDigits) {
        fail(t, "bound " + quoted(t.text) + " has more than " + std::to_string(kMaxFractionDigits) +
                    " fractional digits");
        return std::nullopt;
      }
      if (v.mantissa > (INT64_MAX - (c - '0')) / 10) {
        fail(t, "bound " + quoted(t.text) + " is too large: its digits overflow a 64-bit integer");
        return std::nullopt;
      }
      v.mantissa = v.mantissa * 10 + (c - '0');
    }
    return v;
  }

  bool expect(Tok kind, const std::string& what) {
    const Token t = lex_.next();
    if (t.kind == kind) return true;
    fail(t, "expected " + what + ", found " + quoted_or_end(t));
    return false;
  }

  [[nodiscard]] int column_of(int offset) const {
    const auto b = static_cast<std::size_t>(offset);
    const std::size_t nl = b == 0 ? std::string_view::npos : text_.rfind('\n', b - 1);
    return static_cast<int>(nl == std::string_view::npos ? b : b - nl - 1) + 1;
  }

  static std::string quoted_or_end(const Token& t) {
    return t.kind == Tok::End ? std::string("end of input") : quoted(t.text);
  }

  std::string_view text_;
  ParseLimits limits_;
  Lexer lex_;
  int depth_ = 0;
  std::optional<Diagnostic> error_;
};

}  // namespace

Result<Formula> parse_formula(std::string_view text, const ParseLimits& limits) {
  try {
    return Parser(text, limits).run();
  } catch (const std::bad_alloc&) {
    // The only exception the parser can meet; the contract is to never throw on bad input.
    Diagnostic d;
    d.message = "out of memory while parsing the formula";
    return Result<Formula>::failure(std::move(d));
  }
}

}  // namespace mitl
