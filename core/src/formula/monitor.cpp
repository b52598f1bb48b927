#include "mitl/formula/monitor.hpp"

#include <algorithm>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

#include "mitl/base/error.hpp"

namespace mitl {

namespace {

/// Truth per tick 0..H; a byte per tick because the sliding windows index it heavily.
using Signal = std::vector<std::uint8_t>;

/// Evaluates bottom-up. Every position is constant after the horizon H, hence so is every
/// signal, so a window reaching past H is answered by its part inside [0, H] plus s[H].
class Evaluator {
 public:
  Evaluator(const std::map<std::string, TimedPath>& paths, int ticks_per_unit, Tick horizon)
      : paths_(paths), ticks_per_unit_(ticks_per_unit), h_(horizon), n_(static_cast<std::size_t>(horizon) + 1) {}

  Signal eval(const Formula& f) const {
    if (!f) throw InvalidArgument("Monitor: null formula");
    check_arity(*f);
    switch (f->op) {
      case Op::True: return Signal(n_, 1);
      case Op::False: return Signal(n_, 0);
      case Op::Atom: return atom(*f);
      case Op::Not: {
        Signal s = eval(f->kids[0]);
        for (auto& v : s) v = !v;
        return s;
      }
      case Op::And:
      case Op::Or:
      case Op::Implies: {
        Signal a = eval(f->kids[0]);
        const Signal b = eval(f->kids[1]);
        for (std::size_t t = 0; t < n_; ++t) {
          if (f->op == Op::And) a[t] = a[t] && b[t];
          if (f->op == Op::Or) a[t] = a[t] || b[t];
          if (f->op == Op::Implies) a[t] = !a[t] || b[t];
        }
        return a;
      }
      case Op::Eventually: return window(f, eval(f->kids[0]), /*all=*/false);
      case Op::Always: return window(f, eval(f->kids[0]), /*all=*/true);
      case Op::Until: return until(f, eval(f->kids[0]), eval(f->kids[1]));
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

  Signal atom(const Node& n) const {
    const std::string text = n.robot + "@" + to_string(n.cell);
    const Cell* cell = n.cell.coord();
    if (!cell)
      throw InvalidArgument("Monitor: atom " + text +
                            " has an unresolved cell; resolve REGION.INDEX and named cells to (row,col) first");
    const auto it = paths_.find(n.robot);
    if (it == paths_.end()) throw InvalidArgument("Monitor: unknown robot '" + n.robot + "' in atom " + text);
    const TimedPath& path = it->second;
    // Stretch by stretch; the last cell persists up to the horizon (and beyond).
    Signal s(n_, 0);
    const auto& changes = path.changes();
    for (std::size_t i = 0; i < changes.size(); ++i) {
      if (changes[i].cell != *cell) continue;
      const Tick last = i + 1 < changes.size() ? path.last_tick_of(i) : h_;
      std::fill(s.begin() + changes[i].tick, s.begin() + last + 1, std::uint8_t{1});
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

  /// Whether n's window is empty: a > b for a finite b. An unbounded window never is, even
  /// when a finite lower bound has more ticks than kTickInfinity.
  static bool empty_window(const Node& n, Tick a, Tick b) { return !n.interval.unbounded() && a > b; }

  static std::vector<std::int64_t> prefix(const Signal& s) {
    std::vector<std::int64_t> pre(s.size() + 1, 0);
    for (std::size_t i = 0; i < s.size(); ++i) pre[i + 1] = pre[i] + s[i];
    return pre;
  }

  /// F (any) or G (all) of s over [t+a, t+b] for every t, via prefix sums: O(H).
  Signal window(const Formula& n, const Signal& s, bool all) const {
    const auto [a, b] = ticks(n);
    // An empty window: F is false, G vacuously true.
    if (empty_window(*n, a, b)) return Signal(n_, all ? 1 : 0);
    const std::vector<std::int64_t> pre = prefix(s);
    const auto last = static_cast<std::size_t>(h_);
    Signal out(n_);
    for (Tick t = 0; t <= h_; ++t) {
      const Tick lo = shift(t, a);
      const Tick hi = shift(t, b);
      bool v = false;
      if (lo > h_) {
        v = s[last];  // the whole window lies where s is constant
      } else {
        const Tick top = std::min(hi, h_);  // the part past H repeats s[H], already counted
        const std::int64_t count = pre[static_cast<std::size_t>(top) + 1] - pre[static_cast<std::size_t>(lo)];
        v = all ? count == top - lo + 1 : count > 0;
      }
      out[static_cast<std::size_t>(t)] = v;
    }
    return out;
  }

  /// phi U[a,b] psi: some t' in [t+a, t+b] with psi(t') and phi on [t, t'). With nf(t) the
  /// first tick >= t where phi fails, phi holds on [t, t') iff t' <= nf(t), so the witness
  /// window is [t+a, min(t+b, nf(t))]: one prefix-sum query per t.
  Signal until(const Formula& n, const Signal& phi, const Signal& psi) const {
    const auto [a, b] = ticks(n);
    if (empty_window(*n, a, b)) return Signal(n_, 0);
    const auto last = static_cast<std::size_t>(h_);
    std::vector<Tick> nf(n_);
    // Past H phi is constant: if phi[H] holds it never fails (H + 1 = "never").
    nf[last] = phi[last] ? h_ + 1 : h_;
    for (std::size_t t = last; t-- > 0;) nf[t] = phi[t] ? nf[t + 1] : static_cast<Tick>(t);
    const std::vector<std::int64_t> pre = prefix(psi);
    Signal out(n_);
    for (Tick t = 0; t <= h_; ++t) {
      const Tick lo = shift(t, a);
      const Tick hi = std::min(shift(t, b), nf[static_cast<std::size_t>(t)]);
      bool v = false;
      if (lo > hi) {
        v = false;
      } else if (lo > h_) {
        v = psi[last];
      } else {
        const Tick top = std::min(hi, h_);
        v = pre[static_cast<std::size_t>(top) + 1] - pre[static_cast<std::size_t>(lo)] > 0;
      }
      out[static_cast<std::size_t>(t)] = v;
    }
    return out;
  }

  const std::map<std::string, TimedPath>& paths_;
  int ticks_per_unit_;
  Tick h_;
  std::size_t n_;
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
  const Signal s = Evaluator(paths_, ticks_per_unit_, horizon_).eval(f);
  return s[static_cast<std::size_t>(std::min(t, horizon_))] != 0;
}

std::vector<bool> Monitor::signal(const Formula& f) const {
  const Signal s = Evaluator(paths_, ticks_per_unit_, horizon_).eval(f);
  return {s.begin(), s.end()};
}

}  // namespace mitl
