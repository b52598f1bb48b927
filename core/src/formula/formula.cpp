#include "mitl/formula/formula.hpp"

#include <utility>

#include "mitl/base/error.hpp"

namespace mitl {

namespace {

// 10^0 .. 10^18: every power that fits in int64.
constexpr std::int64_t kPow10[] = {1LL,
                                   10LL,
                                   100LL,
                                   1000LL,
                                   10000LL,
                                   100000LL,
                                   1000000LL,
                                   10000000LL,
                                   100000000LL,
                                   1000000000LL,
                                   10000000000LL,
                                   100000000000LL,
                                   1000000000000LL,
                                   10000000000000LL,
                                   100000000000000LL,
                                   1000000000000000LL,
                                   10000000000000000LL,
                                   100000000000000000LL,
                                   1000000000000000000LL};
constexpr int kMaxExactScale = 18;

bool exact_scale(int scale) { return scale >= 0 && scale <= kMaxExactScale; }

// Integer part and fraction scaled to 18 digits; both carry the sign of the mantissa (C++
// division truncates), so comparing the pairs lexicographically compares the numbers.
std::pair<std::int64_t, std::int64_t> split(const TimeValue& v) {
  const std::int64_t p = kPow10[v.scale];
  return {v.mantissa / p, (v.mantissa % p) * kPow10[kMaxExactScale - v.scale]};
}

Formula make_node(Op op, std::vector<Formula> kids, Interval interval = {}) {
  for (const auto& k : kids)
    if (!k) throw InvalidArgument("formula factory: null child formula");
  // No text spells a window opening at infinity, so such a node could not round-trip.
  if (interval.lo.infinite) throw InvalidArgument("formula factory: the lower bound of an interval cannot be inf");
  auto n = std::make_shared<Node>();
  n->op = op;
  n->kids = std::move(kids);
  n->interval = interval;
  return n;
}

// Binding strength used by the printer; the parser's precedence ladder (docs/design.md §4).
enum Prec : int { kImplies = 1, kOr = 2, kAnd = 3, kUntil = 4, kUnary = 5, kPrimary = 6 };

int precedence(Op op) {
  switch (op) {
    case Op::Implies: return kImplies;
    case Op::Or: return kOr;
    case Op::And: return kAnd;
    case Op::Until: return kUntil;
    case Op::Not:
    case Op::Eventually:
    case Op::Always: return kUnary;
    case Op::True:
    case Op::False:
    case Op::Atom: return kPrimary;
  }
  return kPrimary;
}

void print(const Formula& f, int min_prec, std::string& out) {
  if (!f) {
    out += "<null>";
    return;
  }
  const int prec = precedence(f->op);
  const bool parens = prec < min_prec;
  if (parens) out += '(';
  auto kid = [&](std::size_t i, int p) {
    if (i < f->kids.size()) {
      print(f->kids[i], p, out);
    } else {
      out += "<missing>";
    }
  };
  switch (f->op) {
    case Op::True: out += "true"; break;
    case Op::False: out += "false"; break;
    case Op::Atom: out += f->robot + "@" + to_string(f->cell); break;
    case Op::Not:
      out += '!';
      kid(0, kUnary);
      break;
    case Op::Eventually:
    case Op::Always:
      out += f->op == Op::Eventually ? "F" : "G";
      out += to_string(f->interval) + " ";
      kid(0, kUnary);
      break;
    // Left-associative operators: the right operand must bind tighter; -> is right-associative.
    case Op::And:
      kid(0, kAnd);
      out += " & ";
      kid(1, kAnd + 1);
      break;
    case Op::Or:
      kid(0, kOr);
      out += " | ";
      kid(1, kOr + 1);
      break;
    case Op::Until:
      kid(0, kUntil);
      out += " U" + to_string(f->interval) + " ";
      kid(1, kUntil + 1);
      break;
    case Op::Implies:
      kid(0, kImplies + 1);
      out += " -> ";
      kid(1, kImplies);
      break;
  }
  if (parens) out += ')';
}

bool has_interval(Op op) { return op == Op::Eventually || op == Op::Always || op == Op::Until; }

}  // namespace

std::optional<Tick> TimeValue::to_ticks(int ticks_per_unit) const {
  if (ticks_per_unit < 1) return std::nullopt;
  if (infinite) return kTickInfinity;
  if (mantissa < 0 || !exact_scale(scale)) return std::nullopt;
  const std::int64_t p = kPow10[scale];
  const std::int64_t whole = mantissa / p;
  const std::int64_t frac = mantissa % p;
  std::int64_t whole_ticks = 0;
  std::int64_t frac_ticks = 0;
  if (__builtin_mul_overflow(whole, static_cast<std::int64_t>(ticks_per_unit), &whole_ticks)) return std::nullopt;
  if (__builtin_mul_overflow(frac, static_cast<std::int64_t>(ticks_per_unit), &frac_ticks)) return std::nullopt;
  if (frac_ticks % p != 0) return std::nullopt;  // not on the tick grid
  Tick total = 0;
  if (__builtin_add_overflow(whole_ticks, frac_ticks / p, &total)) return std::nullopt;
  return total;
}

std::string TimeValue::to_string() const {
  if (infinite) return "inf";
  std::string digits = std::to_string(mantissa);
  std::string sign;
  if (!digits.empty() && digits[0] == '-') {
    sign = "-";
    digits.erase(0, 1);
  }
  if (scale <= 0) {
    if (mantissa != 0) digits.append(static_cast<std::size_t>(-static_cast<long long>(scale)), '0');
    return sign + digits;
  }
  const auto s = static_cast<std::size_t>(scale);
  if (digits.size() <= s) digits.insert(0, s + 1 - digits.size(), '0');
  std::string int_part = digits.substr(0, digits.size() - s);
  std::string frac_part = digits.substr(digits.size() - s);
  while (!frac_part.empty() && frac_part.back() == '0') frac_part.pop_back();
  if (frac_part.empty()) return sign + int_part;
  return sign + int_part + "." + frac_part;
}

bool operator==(const TimeValue& a, const TimeValue& b) {
  if (a.infinite || b.infinite) return a.infinite == b.infinite;
  if (exact_scale(a.scale) && exact_scale(b.scale)) return split(a) == split(b);
  return a.mantissa == b.mantissa && a.scale == b.scale;  // outside the documented domain
}

bool operator<(const TimeValue& a, const TimeValue& b) {
  if (a.infinite || b.infinite) return !a.infinite;  // finite < inf; inf is not below anything
  if (exact_scale(a.scale) && exact_scale(b.scale)) return split(a) < split(b);
  return std::pair(a.mantissa, a.scale) < std::pair(b.mantissa, b.scale);
}

std::string to_string(const Interval& i) {
  // "[a,inf)": the window is open at infinity. The parser also reads "[a,inf]"; this is the
  // canonical spelling.
  if (i.hi.infinite) return "[" + i.lo.to_string() + ",inf)";
  return "[" + i.lo.to_string() + "," + i.hi.to_string() + "]";
}

bool equal(const Formula& a, const Formula& b) {
  if (a == b) return true;
  if (!a || !b) return false;
  if (a->op != b->op || a->kids.size() != b->kids.size()) return false;
  if (a->op == Op::Atom && (a->robot != b->robot || !(a->cell == b->cell))) return false;
  if (has_interval(a->op) && !(a->interval == b->interval)) return false;
  for (std::size_t i = 0; i < a->kids.size(); ++i)
    if (!equal(a->kids[i], b->kids[i])) return false;
  return true;
}

Formula make_true() { return make_node(Op::True, {}); }
Formula make_false() { return make_node(Op::False, {}); }

Formula make_atom(std::string robot, CellRef cell) {
  auto n = std::make_shared<Node>();
  n->op = Op::Atom;
  n->robot = std::move(robot);
  n->cell = std::move(cell);
  return n;
}

Formula make_atom(std::string robot, Cell cell) { return make_atom(std::move(robot), CellRef{CellRef::Coord{cell}}); }
Formula make_not(Formula f) { return make_node(Op::Not, {std::move(f)}); }
Formula make_and(Formula a, Formula b) { return make_node(Op::And, {std::move(a), std::move(b)}); }
Formula make_or(Formula a, Formula b) { return make_node(Op::Or, {std::move(a), std::move(b)}); }
Formula make_implies(Formula a, Formula b) { return make_node(Op::Implies, {std::move(a), std::move(b)}); }
Formula make_eventually(Interval i, Formula f) { return make_node(Op::Eventually, {std::move(f)}, i); }
Formula make_always(Interval i, Formula f) { return make_node(Op::Always, {std::move(f)}, i); }
Formula make_until(Interval i, Formula a, Formula b) { return make_node(Op::Until, {std::move(a), std::move(b)}, i); }

Formula make_conjunction(const std::vector<Formula>& items) {
  if (items.empty()) return make_true();
  Formula acc = items.front();
  if (!acc) throw InvalidArgument("make_conjunction: null formula");
  for (std::size_t i = 1; i < items.size(); ++i) acc = make_and(acc, items[i]);
  return acc;
}

std::vector<Formula> conjuncts(const Formula& f) {
  std::vector<Formula> out;
  if (!f) return out;
  // Explicit stack (right child pushed first) so long conjunction chains do not recurse.
  std::vector<Formula> stack{f};
  while (!stack.empty()) {
    Formula g = std::move(stack.back());
    stack.pop_back();
    if (g->op == Op::And && g->kids.size() == 2) {
      stack.push_back(g->kids[1]);
      stack.push_back(g->kids[0]);
    } else {
      out.push_back(std::move(g));
    }
  }
  return out;
}

std::string to_string(const Formula& f) {
  std::string out;
  print(f, 0, out);
  return out;
}

std::string to_string(const CellRef& c) {
  if (const auto* coord = std::get_if<CellRef::Coord>(&c.ref)) return to_string(coord->cell);
  if (const auto* ri = std::get_if<CellRef::RegionIndex>(&c.ref)) return ri->region + "." + std::to_string(ri->index);
  return std::get<CellRef::Named>(c.ref).name;
}

}  // namespace mitl
