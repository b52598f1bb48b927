#include "mitl/formula/monitor.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "mitl/base/error.hpp"

namespace mitl {

namespace {

/// Truth per tick over a range of ticks; a byte per tick because the sliding windows index it
/// heavily.
using Bytes = std::vector<std::uint8_t>;

/// A formula's truth at ticks lo .. lo + v.size() - 1.
struct Signal {
  Tick lo = 0;
  Bytes v;
  [[nodiscard]] std::uint8_t at(Tick t) const { return v[static_cast<std::size_t>(t - lo)]; }
};

/// Evaluates bottom-up, each node only on the ticks its parent needs: a window [a, b] at ticks
/// L..U needs its operand at L+a .. U+b. Checking one term of a long run then costs time in the
/// term's windows, not in the run. Every position is constant after the horizon H, hence so is
/// every signal, so a window reaching past H is answered by its part inside [0, H] plus s[H];
/// ranges are clamped to [0, H] accordingly.
class Evaluator {
 public:
  Evaluator(const std::map<std::string, TimedPath>& paths, int ticks_per_unit, Tick horizon)
      : paths_(paths), ticks_per_unit_(ticks_per_unit), h_(horizon) {}

  /// f's truth at ticks L..U, 0 <= L <= U <= H.
  Signal eval(const Formula& f, Tick L, Tick U) const {
    if (!f) throw InvalidArgument("Monitor: null formula");
    check_arity(*f);
    const auto n = static_cast<std::size_t>(U - L + 1);
    switch (f->op) {
      case Op::True: return {L, Bytes(n, 1)};
      case Op::False: return {L, Bytes(n, 0)};
      case Op::Atom: return atom(*f, L, U);
      case Op::Not: {
        Signal s = eval(f->kids[0], L, U);
        for (auto& v : s.v) v = !v;
        return s;
      }
      case Op::And:
      case Op::Or:
      case Op::Implies: {
        Signal a = eval(f->kids[0], L, U);
        const Signal b = eval(f->kids[1], L, U);
        for (std::size_t t = 0; t < n; ++t) {
          if (f->op == Op::And) a.v[t] = a.v[t] && b.v[t];
          if (f->op == Op::Or) a.v[t] = a.v[t] || b.v[t];
          if (f->op == Op::Implies) a.v[t] = !a.v[t] || b.v[t];
        }
        return a;
      }
      case Op::Eventually: return window(f, L, U, /*all=*/false);
      case Op::Always: return window(f, L, U, /*all=*/true);
      case Op::Until: return until(f, L, U);
    }
    throw InvalidArgument("Monitor: unknown operator in " + to_string(f));
  }

 private:
  static void check_arity(const Node& n) {
    std::size_t want = 0;
    switch (n.op) {
      case Op::True:
      case Op::False:
      case Op::Atom: want = 0; break;
      case Op::Not:
      case Op::Eventually:
      case Op::Always: want = 1; break;
      case Op::And:
      case Op::Or:
      case Op::Implies:
      case Op::Until: want = 2; break;
    }
    if (n.kids.size() != want) throw InvalidArgument("Monitor: malformed formula node (wrong number of operands)");
    for (const auto& k : n.kids)
      if (!k) throw InvalidArgument("Monitor: null operand in formula");
  }

  Signal atom(const Node& n, Tick L, Tick U) const {
    const std::string text = n.robot + "@" + to_string(n.cell);
    const Cell* cell = n.cell.coord();
    if (!cell)
      throw InvalidArgument("Monitor: atom " + text +
                            " has an unresolved cell; resolve REGION.INDEX and named cells to (row,col) first");
    const auto it = paths_.find(n.robot);
    if (it == paths_.end()) throw InvalidArgument("Monitor: unknown robot '" + n.robot + "' in atom " + text);
    const TimedPath& path = it->second;
    // Stretch by stretch, from the one holding tick L; the last cell persists up to the
    // horizon (and beyond).
    Signal s{L, Bytes(static_cast<std::size_t>(U - L + 1), 0)};
    const auto& changes = path.changes();
    auto first = std::upper_bound(changes.begin(), changes.end(), L,
                                  [](Tick t, const TimedPath::Change& c) { return t < c.tick; });
    if (first != changes.begin()) --first;
    for (auto c = first; c != changes.end() && c->tick <= U; ++c) {
      if (c->cell != *cell) continue;
      const auto i = static_cast<std::size_t>(c - changes.begin());
      const Tick last = i + 1 < changes.size() ? path.last_tick_of(i) : h_;
      const Tick from = std::max(c->tick, L), to = std::min(last, U);
      if (from <= to)
        std::fill(s.v.begin() + (from - L), s.v.begin() + (to - L) + 1, std::uint8_t{1});
    }
    return s;
  }

  /// Interval bounds in ticks; throws when a bound is off the tick grid. An infinite upper
  /// bound is kTickInfinity, which shift() maps to H + 1 like any end past the horizon: on a
  /// run that is constant after H, [t+a, inf) and [t+a, H+1] contain the same truth values.
  std::pair<Tick, Tick> ticks(const Formula& f) const {
    const Node& n = *f;
    auto conv = [&](const TimeValue& v) {
      const std::optional<Tick> t = v.to_ticks(ticks_per_unit_);
      if (!t)
        throw InvalidArgument("Monitor: bound " + v.to_string() + " does not land on a tick (ticks_per_unit = " +
                              std::to_string(ticks_per_unit_) + ") or overflows, in " + to_string(f));
      return *t;
    };
    return {conv(n.interval.lo), conv(n.interval.hi)};
  }

  /// t + d clamped to H + 1, which stands for "beyond the horizon" (d >= 0, t <= H). Compares
  /// d with H - t rather than adding, so d = kTickInfinity (or INT64_MAX) cannot overflow.
  [[nodiscard]] Tick shift(Tick t, Tick d) const { return d > h_ - t ? h_ + 1 : t + d; }
  /// shift() kept inside [0, H]: the last tick a signal is needed at for a window ending there.
  [[nodiscard]] Tick reach(Tick t, Tick d) const { return std::min(shift(t, d), h_); }

  /// Whether n's window is empty: a > b for a finite b. An unbounded window never is, even
  /// when a finite lower bound has more ticks than kTickInfinity.
  static bool empty_window(const Node& n, Tick a, Tick b) { return !n.interval.unbounded() && a > b; }

  /// pre[k] = number of true values among the first k of s.
  static std::vector<std::int64_t> prefix(const Signal& s) {
    std::vector<std::int64_t> pre(s.v.size() + 1, 0);
    for (std::size_t i = 0; i < s.v.size(); ++i) pre[i + 1] = pre[i] + s.v[i];
    return pre;
  }
  /// True values of s at ticks lo..hi (inside s's range).
  static std::int64_t count(const Signal& s, const std::vector<std::int64_t>& pre, Tick lo, Tick hi) {
    return pre[static_cast<std::size_t>(hi - s.lo) + 1] - pre[static_cast<std::size_t>(lo - s.lo)];
  }

  /// F (any) or G (all) of the operand over [t+a, t+b] for t in L..U, via prefix sums.
  Signal window(const Formula& n, Tick L, Tick U, bool all) const {
    const auto [a, b] = ticks(n);
    const auto size = static_cast<std::size_t>(U - L + 1);
    // An empty window: F is false, G vacuously true.
    if (empty_window(*n, a, b)) {
      (void)eval(n->kids[0], L, U);  // still a well-formed operand, as on any other input
      return {L, Bytes(size, all ? 1 : 0)};
    }
    const Signal s = eval(n->kids[0], reach(L, a), reach(U, b));
    const std::vector<std::int64_t> pre = prefix(s);
    Signal out{L, Bytes(size)};
    for (Tick t = L; t <= U; ++t) {
      const Tick lo = shift(t, a);
      const Tick hi = shift(t, b);
      bool v = false;
      if (lo > h_) {
        v = s.at(h_);  // the whole window lies where s is constant
      } else {
        const Tick top = std::min(hi, h_);  // the part past H repeats s[H], already counted
        const std::int64_t c = count(s, pre, lo, top);
        v = all ? c == top - lo + 1 : c > 0;
      }
      out.v[static_cast<std::size_t>(t - L)] = v;
    }
    return out;
  }

  /// phi U[a,b] psi: some t' in [t+a, t+b] with psi(t') and phi on [t, t'). With nf(t) the
  /// first tick >= t where phi fails, phi holds on [t, t') iff t' <= nf(t), so the witness
  /// window is [t+a, min(t+b, nf(t))]: one prefix-sum query per t.
  Signal until(const Formula& n, Tick L, Tick U) const {
    const auto [a, b] = ticks(n);
    const auto size = static_cast<std::size_t>(U - L + 1);
    if (empty_window(*n, a, b)) {
      (void)eval(n->kids[0], L, U);
      (void)eval(n->kids[1], L, U);
      return {L, Bytes(size, 0)};
    }
    const Tick top_needed = reach(U, b);
    const Signal phi = eval(n->kids[0], L, top_needed);
    const Signal psi = eval(n->kids[1], reach(L, a), top_needed);
    // nf over L..top_needed, backwards. Past H phi is constant: if phi[H] holds it never fails
    // (H + 1 = "never"). Short of H, "not before top_needed + 1" is all any window here can see.
    std::vector<Tick> nf(static_cast<std::size_t>(top_needed - L + 1));
    nf.back() = phi.at(top_needed) ? top_needed + 1 : top_needed;
    for (Tick t = top_needed; t-- > L;)
      nf[static_cast<std::size_t>(t - L)] = phi.at(t) ? nf[static_cast<std::size_t>(t - L + 1)] : t;
    const std::vector<std::int64_t> pre = prefix(psi);
    Signal out{L, Bytes(size)};
    for (Tick t = L; t <= U; ++t) {
      const Tick lo = shift(t, a);
      const Tick hi = std::min(shift(t, b), nf[static_cast<std::size_t>(t - L)]);
      bool v = false;
      if (lo > hi) {
        v = false;
      } else if (lo > h_) {
        v = psi.at(h_);
      } else {
        const Tick top = std::min(hi, h_);
        v = count(psi, pre, lo, top) > 0;
      }
      out.v[static_cast<std::size_t>(t - L)] = v;
    }
    return out;
  }

  const std::map<std::string, TimedPath>& paths_;
  int ticks_per_unit_;
  Tick h_;
};

std::map<std::string, TimedPath> timed(const JointRun& run) {
  std::map<std::string, TimedPath> out;
  for (const auto& [robot, path] : run.paths) out.emplace(robot, TimedPath(path));
  return out;
}

}  // namespace

Monitor::Monitor(const JointRun& run, int ticks_per_unit) : Monitor(timed(run), ticks_per_unit) {}

Monitor::Monitor(std::map<std::string, TimedPath> paths, int ticks_per_unit)
    : paths_(std::move(paths)), ticks_per_unit_(ticks_per_unit) {
  if (ticks_per_unit < 1)
    throw InvalidArgument("Monitor: ticks_per_unit must be >= 1, got " + std::to_string(ticks_per_unit));
  std::size_t longest = 1;
  for (const auto& [robot, path] : paths_) {
    if (path.empty()) throw InvalidArgument("Monitor: the path of robot '" + robot + "' is empty");
    longest = std::max(longest, path.size());
  }
  horizon_ = static_cast<Tick>(longest) - 1;
}

bool Monitor::holds(const Formula& f, Tick t) const {
  if (t < 0) throw InvalidArgument("Monitor::holds: negative tick " + std::to_string(t));
  // Past the horizon every signal is constant.
  const Tick at = std::min(t, horizon_);
  return Evaluator(paths_, ticks_per_unit_, horizon_).eval(f, at, at).at(at) != 0;
}

std::vector<bool> Monitor::signal(const Formula& f) const {
  const Signal s = Evaluator(paths_, ticks_per_unit_, horizon_).eval(f, 0, horizon_);
  return {s.v.begin(), s.v.end()};
}

}  // namespace mitl
