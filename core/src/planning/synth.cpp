/// \file synth.cpp
/// Exact single-robot synthesis for conjunctions of `F[lo,hi] s` / `G[lo,hi] s` terms.
///
/// Epochs. With S = step_ticks, epoch e is ticks [e*S, (e+1)*S); the state is constant inside
/// an epoch, so a run is a label sequence x_e for e >= e0 (the epoch of start_tick). Clipping a
/// window to [max(lo, start_tick), hi] and mapping both ends to epochs [a, b] is exact: every
/// epoch meeting the clipped window meets it at ticks >= start_tick. F: x_e = s for some e in
/// [a, b]; G: for all of them. The robot has stood on the start since the boundary of e0, and
/// the world lets it arrive elsewhere at every later boundary, so a departure may be dated at
/// e0 itself (e_dep = e0): a replan in the middle of a step can still make the move the old
/// run was about to make, which keeps that run a candidate.
///
/// Visits. A run is a chain of visits (state, arrival epoch r, last epoch L). A transition
/// (u -> x, w) begun at epoch L - w + 1 keeps the label u for w epochs, so it needs
/// L >= r + w - 1 and L >= e_dep + w - 1, and the visit of x starts at L + 1. Hence from a
/// visit of u that arrived at r and must last through tau, the earliest arrival at v != u is
///   A(u, r, tau, v) = min over (u -> x, w) of max(r + w, tau + 1, e_dep + w) + D(x, v),
/// D being the shortest distance in steps (intermediate visits last exactly one edge each).
/// A is monotone in r and tau. With weights > 1 both r and tau matter (a robot may start a
/// long edge in the middle of a G it still satisfies), so neither alone is a sufficient state.
///
/// Simplification. G terms with an empty clipped window are vacuous, F terms with one are
/// infeasible. G ranges on one state that touch merge; any overlap left is then between
/// different states: a conflict. An F whose range meets a G range on its state is implied, and
/// so is an F whose range contains that of another F on the same state.
///
/// DP (exactness). Give each remaining F its first satisfying epoch and each G its range: these
/// events are disjoint in time (an F epoch inside a G range would be on G's state, and those F
/// were dropped), so sorted by time the G events come in the fixed order of their ranges. The
/// DP runs over keys (F-set done, G count done) and last event, keeping the Pareto set of
/// (r, tau): arrival of the visit holding the last event and the epoch it must last through.
/// An event on another state uses A; one on the same state stays in the visit (leaving and
/// coming back never helps: no event constrains the epochs in between). Completeness: along a
/// real run's sorted events, by induction some kept pair is <= the run's own pair
/// componentwise, because every rule is monotone. Soundness: rebuilding a chain as "stay until
/// the latest departure the pair allows, then follow a shortest path" puts every event inside
/// its visit, visits in time order, and covers each G range by one visit on its state.
///
/// Earliest. Along a chain tau never decreases, so the last label's tau is the step at which
/// the run settles its last term. The DP keeps going after it first reaches the goal and
/// returns the goal label of least tau; labels whose tau is not below the best goal found so
/// far are cut (they can only settle later). By the completeness argument above that least tau
/// is the earliest of all runs, so a replan with no new term never settles later than the run
/// it replaces.
///
/// Search. A bounded depth-first pass (earliest event first) finds easy runs without the
/// table and gives the DP an incumbent to cut with; the DP then decides. Both drop a label as
/// dead when a pending F or the next G cannot be reached in time even directly (A bounds every
/// detour from below).
///
/// Limits (SynthesisLimits, never an exception): above max_exact_eventually F terms left after
/// simplification, or when the DP keeps more than max_labels entries (many F terms with wide
/// windows: the DP is exponential in F terms, G terms cost a linear factor), the depth-first
/// search runs with a larger budget instead (anytime: any chain it finds is sound by the same
/// argument, and the plan is checked term by term before it is returned); if it finds nothing
/// the answer is out_of_budget, not infeasible. A horizon beyond max_path_ticks is out_of_budget
/// too (the plan is per tick).
///
/// Infinite ends. hi == kTickInfinity maps to an epoch far beyond every finite one: a G there
/// holds its state for good (nothing can follow it) and an F there only asks for a visit some
/// time; the per-tick plan stops once every finite window and every arrival is covered, and the
/// robot parks on its last state.
#include <algorithm>
#include <cassert>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <queue>
#include <string>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "mitl/base/error.hpp"
#include "mitl/planning/synth.hpp"

namespace mitl {
namespace {

constexpr std::int64_t kInf = std::numeric_limits<std::int64_t>::max() / 4;
constexpr long kQuickBudget = 4096;
constexpr int kQuickMinEventually = 7;  // below this the DP is cheap and exact at once
constexpr std::size_t kImproveLabels = std::size_t{1} << 18;  // DP table when improving an incumbent

Tick floor_div(Tick a, Tick b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0)) ? 1 : 0); }

/// Shortest paths (in steps) *to* one target: dist[y] and the first edge of a shortest path
/// from y (next state, its steps).
struct TreeTo {
  std::vector<std::int64_t> dist;
  std::vector<StateId> next;
  std::vector<int> next_steps;
};

/// Reverse Dijkstra from `target` over `rev` (rev[v] = edges u -> v as (u, steps)); plain BFS
/// when every transition lasts one step.
TreeTo shortest_paths_to(const std::vector<std::vector<Transition>>& rev, StateId target, bool unit) {
  const std::size_t n = rev.size();
  TreeTo tree{std::vector<std::int64_t>(n, kInf), std::vector<StateId>(n, -1), std::vector<int>(n, 0)};
  tree.dist[static_cast<std::size_t>(target)] = 0;
  if (unit) {
    std::vector<StateId> queue{target};
    for (std::size_t head = 0; head < queue.size(); ++head) {
      const StateId v = queue[head];
      for (const Transition& e : rev[static_cast<std::size_t>(v)]) {
        const auto u = static_cast<std::size_t>(e.to);
        if (tree.dist[u] < kInf) continue;
        tree.dist[u] = tree.dist[static_cast<std::size_t>(v)] + 1;
        tree.next[u] = v;
        tree.next_steps[u] = 1;
        queue.push_back(e.to);
      }
    }
    return tree;
  }
  using Item = std::pair<std::int64_t, StateId>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
  heap.emplace(0, target);
  while (!heap.empty()) {
    const auto [dv, v] = heap.top();
    heap.pop();
    if (dv > tree.dist[static_cast<std::size_t>(v)]) continue;
    for (const Transition& e : rev[static_cast<std::size_t>(v)]) {
      const auto u = static_cast<std::size_t>(e.to);
      if (dv + e.steps >= tree.dist[u]) continue;
      tree.dist[u] = dv + e.steps;
      tree.next[u] = v;
      tree.next_steps[u] = e.steps;
      heap.emplace(tree.dist[u], e.to);
    }
  }
  return tree;
}

/// A remaining term in epochs, after simplification.
struct EpochTerm {
  StateId state = 0;
  Tick a = 0;  ///< first epoch
  Tick b = 0;  ///< last epoch
};

/// One chain entry: the last event `last` (an F index, or nf for "the G just counted") was met
/// in a visit that arrived at epoch r and must last through epoch tau.
struct Label {
  std::int64_t r = 0;
  std::int64_t tau = 0;
  int last = 0;
  int parent = -1;  ///< DP: index in the predecessor key's label list
};

/// A visit of `state` arriving at r that must last through tau, in time order.
struct Visit {
  StateId state = 0;
  std::int64_t r = 0;
  std::int64_t tau = 0;
};

/// A successor: the event met next (an F index, or nf for the next G) and the new label.
struct Move {
  int event = 0;
  Label label;
};

/// The terms of one subset after simplification.
struct Reduced {
  std::vector<EpochTerm> fs;  ///< F terms left
  std::vector<EpochTerm> gs;  ///< merged G ranges in time order
  [[nodiscard]] int nf() const { return static_cast<int>(fs.size()); }
  [[nodiscard]] std::uint64_t ng() const { return gs.size(); }
};

/// What a search concluded.
enum class Verdict { Found, Infeasible, Unknown };

/// The outcome of solving one subset of the terms.
struct Solved {
  Verdict verdict = Verdict::Infeasible;
  std::vector<Visit> visits;  ///< Found
  bool earliest = false;      ///< Found: proven to settle earliest
};

/// Shared state of one synthesize() call: shortest-path data and the epoch frame.
class Solver {
 public:
  explicit Solver(const SynthesisProblem& p);

  /// Steps from `from` to the term state `to`.
  [[nodiscard]] std::int64_t dist(StateId from, StateId to) const {
    return tree(to).dist[static_cast<std::size_t>(from)];
  }

  /// A(u, r, tau, v) of the file comment, and the first edge achieving it (slow: scans edges).
  [[nodiscard]] std::int64_t arrival(StateId u, std::int64_t r, std::int64_t tau, StateId v,
                                     const Transition** first = nullptr) const;

  /// Decides the terms in `subset`; `earliest` asks for the earliest-settling run.
  [[nodiscard]] Solved solve(const std::vector<int>& subset, bool earliest) const;

  /// Per-tick path through `visits` (latest allowed departure, then a shortest path); nullopt
  /// when it would be longer than the limits allow.
  [[nodiscard]] std::optional<Plan> build_plan(const std::vector<Visit>& visits) const;

  [[nodiscard]] Tick step() const { return step_; }

 private:
  [[nodiscard]] const TreeTo& tree(StateId to) const {
    return trees_[static_cast<std::size_t>(slot_[static_cast<std::size_t>(to)])];
  }
  /// A(u, r, tau, v) from the hop table; u is the start or a term state, v a term state.
  [[nodiscard]] std::int64_t fast_arrival(StateId u, std::int64_t r, std::int64_t tau, StateId v) const;
  [[nodiscard]] std::optional<Reduced> reduce(const std::vector<int>& subset) const;
  /// The state of the visit holding `last`, once `g` G ranges are done.
  [[nodiscard]] StateId state_of(const Reduced& rd, std::uint64_t g, int last) const {
    if (last < rd.nf()) return rd.fs[static_cast<std::size_t>(last)].state;
    return g == 0 ? p_.start : rd.gs[g - 1].state;
  }
  /// Fills `out` with the successors of `cur` once `g` G ranges and the F terms `done(j)` are
  /// met; false when `cur` is dead (a pending F or the next G cannot be reached in time even
  /// directly, and detours only arrive later).
  template <class Done>
  bool expand(const Reduced& rd, std::uint64_t g, const Done& done, const Label& cur, std::vector<Move>& out) const;
  /// Depth-first, earliest event first, within `budget` expansions; works for any number of
  /// terms. It enumerates the same chains as the DP (without its dominance cuts), so running
  /// out of chains before the budget proves infeasibility: Found with the chain's visits,
  /// Infeasible, or Unknown (budget spent).
  [[nodiscard]] Solved depth_first(const Reduced& rd, long budget) const;
  /// The exhaustive DP. `earliest`: keep going to the least final tau, cutting labels at or
  /// beyond `bound` (an incumbent's final tau). Found / Infeasible (nothing below `bound`) /
  /// Unknown (out of labels).
  [[nodiscard]] Solved full_search(const Reduced& rd, bool earliest, std::int64_t bound, std::size_t max_labels) const;

  const SynthesisProblem& p_;
  Tick step_;
  Tick e0_ = 0;
  Tick e_dep_ = 0;
  std::vector<int> slot_;       ///< term state -> index in trees_
  std::vector<TreeTo> trees_;
  std::vector<int> src_slot_;   ///< start or term state -> row of the hop table
  /// hops_[row * trees_.size() + column]: Pareto set of (first edge steps, steps after it).
  std::vector<std::vector<std::pair<std::int64_t, std::int64_t>>> hops_;
};

Solver::Solver(const SynthesisProblem& p) : p_(p), step_(p.wts->step_ticks()) {
  e0_ = floor_div(p.start_tick, step_);
  e_dep_ = e0_;
  const auto n = static_cast<std::size_t>(p.wts->size());
  std::vector<std::vector<Transition>> rev(n);
  bool unit = true;
  for (StateId u = 0; u < p.wts->size(); ++u)
    for (const Transition& tr : p.wts->out(u)) {
      rev[static_cast<std::size_t>(tr.to)].push_back({u, tr.steps});
      unit = unit && tr.steps == 1;
    }
  slot_.assign(n, -1);
  for (const TimedTerm& t : p.terms) {
    int& slot = slot_[static_cast<std::size_t>(t.state)];
    if (slot >= 0) continue;
    slot = static_cast<int>(trees_.size());
    trees_.push_back(shortest_paths_to(rev, t.state, unit));
  }
  src_slot_.assign(n, -1);
  std::vector<StateId> rows{p.start};
  for (const TimedTerm& t : p.terms) rows.push_back(t.state);
  for (StateId u : rows) {
    int& row = src_slot_[static_cast<std::size_t>(u)];
    if (row >= 0) continue;
    row = static_cast<int>(hops_.size() / std::max<std::size_t>(trees_.size(), 1));
    for (const TreeTo& to_v : trees_) {
      std::vector<std::pair<std::int64_t, std::int64_t>> front;
      for (const Transition& tr : p.wts->out(u)) {
        const std::int64_t rest = to_v.dist[static_cast<std::size_t>(tr.to)];
        if (rest < kInf) front.emplace_back(tr.steps, rest);
      }
      std::sort(front.begin(), front.end());
      std::vector<std::pair<std::int64_t, std::int64_t>> kept;  // w ascending, rest descending
      for (const auto& h : front)
        if (kept.empty() || h.second < kept.back().second) kept.push_back(h);
      hops_.push_back(std::move(kept));
    }
  }
}

std::int64_t Solver::arrival(StateId u, std::int64_t r, std::int64_t tau, StateId v, const Transition** first) const {
  const TreeTo& to_v = tree(v);
  std::int64_t best = kInf;
  for (const Transition& tr : p_.wts->out(u)) {
    const std::int64_t rest = to_v.dist[static_cast<std::size_t>(tr.to)];
    if (rest >= kInf) continue;
    const std::int64_t at = std::max({r + tr.steps, tau + 1, e_dep_ + tr.steps}) + rest;
    if (at < best) {
      best = at;
      if (first) *first = &tr;
    }
  }
  return best;
}

std::int64_t Solver::fast_arrival(StateId u, std::int64_t r, std::int64_t tau, StateId v) const {
  const std::size_t row = static_cast<std::size_t>(src_slot_[static_cast<std::size_t>(u)]);
  const auto& front = hops_[row * trees_.size() + static_cast<std::size_t>(slot_[static_cast<std::size_t>(v)])];
  std::int64_t best = kInf;
  for (const auto& [w, rest] : front) best = std::min(best, std::max({r + w, tau + 1, e_dep_ + w}) + rest);
  return best;
}

std::optional<Reduced> Solver::reduce(const std::vector<int>& subset) const {
  Reduced rd;
  std::vector<EpochTerm> gs;
  for (int i : subset) {
    const TimedTerm& t = p_.terms[static_cast<std::size_t>(i)];
    const Tick lo = std::max(t.lo, p_.start_tick);
    if (lo > t.hi) {
      if (t.kind == TermKind::Eventually) return std::nullopt;  // window lies in the past
      continue;                                               // vacuous G
    }
    (t.kind == TermKind::Eventually ? rd.fs : gs).push_back({t.state, floor_div(lo, step_), floor_div(t.hi, step_)});
  }
  std::sort(gs.begin(), gs.end(), [](const EpochTerm& x, const EpochTerm& y) {
    return x.state != y.state ? x.state < y.state : x.a < y.a;
  });
  for (const EpochTerm& g : gs) {
    if (!rd.gs.empty() && rd.gs.back().state == g.state && g.a <= rd.gs.back().b + 1)
      rd.gs.back().b = std::max(rd.gs.back().b, g.b);
    else
      rd.gs.push_back(g);
  }
  std::sort(rd.gs.begin(), rd.gs.end(), [](const EpochTerm& x, const EpochTerm& y) { return x.a < y.a; });
  for (std::size_t k = 1; k < rd.gs.size(); ++k)
    if (rd.gs[k].a <= rd.gs[k - 1].b) return std::nullopt;
  std::erase_if(rd.fs, [&](const EpochTerm& f) {
    return std::any_of(rd.gs.begin(), rd.gs.end(),
                       [&](const EpochTerm& g) { return g.state == f.state && g.a <= f.b && f.a <= g.b; });
  });
  // An F whose window contains the window of another F on the same state is implied by it.
  std::vector<EpochTerm> kept;
  for (std::size_t j = 0; j < rd.fs.size(); ++j) {
    const EpochTerm& f = rd.fs[j];
    bool implied = false;
    for (std::size_t k = 0; k < rd.fs.size() && !implied; ++k) {
      const EpochTerm& o = rd.fs[k];
      const bool inside = o.state == f.state && f.a <= o.a && o.b <= f.b;
      const bool same = o.a == f.a && o.b == f.b;
      implied = k != j && inside && (!same || k < j);
    }
    if (!implied) kept.push_back(f);
  }
  rd.fs = std::move(kept);
  return rd;
}

template <class Done>
bool Solver::expand(const Reduced& rd, std::uint64_t g, const Done& done, const Label& cur, std::vector<Move>& out) const {
  out.clear();
  const int nf = rd.nf();
  const StateId u = state_of(rd, g, cur.last);
  for (int j = 0; j < nf; ++j) {
    if (done(j)) continue;
    const EpochTerm& f = rd.fs[static_cast<std::size_t>(j)];
    Label next{cur.r, 0, j, -1};
    if (f.state != u) next.r = fast_arrival(u, cur.r, cur.tau, f.state);
    const std::int64_t e = std::max(next.r, f.a);
    if (e > f.b) return false;
    next.tau = f.state == u ? std::max(cur.tau, e) : e;
    if (g < rd.ng()) {  // j may go next only if the next G can still be made after it
      const EpochTerm& gt = rd.gs[g];
      if ((gt.state == f.state ? next.r : fast_arrival(f.state, next.r, next.tau, gt.state)) > gt.a) continue;
    }
    out.push_back({j, next});
  }
  if (g < rd.ng()) {
    const EpochTerm& gt = rd.gs[g];
    Label next{cur.r, std::max(cur.tau, gt.b), nf, -1};
    if (gt.state != u) next = {fast_arrival(u, cur.r, cur.tau, gt.state), gt.b, nf, -1};
    if (next.r > gt.a) return false;
    out.push_back({nf, next});
  }
  return true;
}

Solved Solver::depth_first(const Reduced& rd, long budget) const {
  const int nf = rd.nf();
  std::vector<char> done(static_cast<std::size_t>(nf), 0);
  std::uint64_t g = 0;
  int left = nf;
  std::vector<Move> chain{{nf, {e0_, e0_, nf, -1}}};  // chain[0] is the start
  std::vector<std::vector<Move>> options;             // per depth: untried moves, best last
  const auto is_done = [&](int j) { return done[static_cast<std::size_t>(j)] != 0; };
  std::vector<Move> buffer;
  // Earliest event first; ties go to the earliest deadline, then the earliest arrival.
  auto deadline = [&](const Move& m) {
    return m.event < nf ? rd.fs[static_cast<std::size_t>(m.event)].b : rd.gs[g].b;
  };
  auto open = [&]() {
    if (!expand(rd, g, is_done, chain.back().label, buffer)) buffer.clear();
    std::sort(buffer.begin(), buffer.end(), [&](const Move& x, const Move& y) {
      return std::tuple(x.label.tau, deadline(x), x.label.r, x.event) >
             std::tuple(y.label.tau, deadline(y), y.label.r, y.event);
    });
    options.push_back(buffer);
  };
  auto goal = [&]() { return left == 0 && g == rd.ng(); };
  Solved out;
  if (!goal()) open();
  while (!goal()) {
    if (--budget < 0) {
      out.verdict = Verdict::Unknown;
      return out;
    }
    std::vector<Move>& opts = options.back();
    if (opts.empty()) {  // backtrack
      options.pop_back();
      if (chain.size() == 1) return out;  // every chain tried: infeasible
      const Move& m = chain.back();
      if (m.event < nf) {
        done[static_cast<std::size_t>(m.event)] = 0;
        ++left;
      } else {
        --g;
      }
      chain.pop_back();
      continue;
    }
    const Move m = opts.back();
    opts.pop_back();
    if (m.event < nf) {
      done[static_cast<std::size_t>(m.event)] = 1;
      --left;
    } else {
      ++g;
    }
    chain.push_back(m);
    if (!goal()) open();
  }
  out.verdict = Verdict::Found;
  std::uint64_t gs_done = 0;
  for (std::size_t k = 0; k < chain.size(); ++k) {
    if (k > 0 && chain[k].event == nf) ++gs_done;
    out.visits.push_back({state_of(rd, gs_done, chain[k].label.last), chain[k].label.r, chain[k].label.tau});
  }
  return out;
}

Solved Solver::full_search(const Reduced& rd, bool earliest, std::int64_t bound, std::size_t max_labels) const {
  const int nf = rd.nf();
  const std::uint64_t full = (std::uint64_t{1} << nf) - 1;
  const std::uint64_t goal = (rd.ng() << nf) | full;
  // Every transition increases the key, so popping keys in increasing order finalizes a
  // key's labels before any successor is derived from them; the goal key is the largest.
  std::unordered_map<std::uint64_t, std::vector<Label>> table;
  std::priority_queue<std::uint64_t, std::vector<std::uint64_t>, std::greater<>> pending;
  std::size_t labels_total = 0;
  bool reached = false;
  bool overflow = false;
  auto insert = [&](std::uint64_t key, const Label& label) {
    if (label.tau >= bound) return;  // settles no earlier than the best run known
    auto [it, fresh] = table.try_emplace(key);
    if (fresh) pending.push(key);
    std::vector<Label>& labels = it->second;
    for (const Label& l : labels)
      if (l.last == label.last && l.r <= label.r && l.tau <= label.tau) return;
    std::erase_if(labels, [&](const Label& l) { return l.last == label.last && label.r <= l.r && label.tau <= l.tau; });
    labels.push_back(label);
    if (++labels_total > max_labels) overflow = true;
    if (key == goal) {
      reached = true;
      if (earliest) bound = std::min(bound, label.tau);  // from now on only strictly earlier runs count
    }
  };
  insert(0, {e0_, e0_, nf, -1});
  std::vector<Move> next;
  while (!pending.empty() && !overflow && !(reached && !earliest)) {
    const std::uint64_t key = pending.top();
    pending.pop();
    if (key == goal) break;
    const std::uint64_t g = key >> nf;
    const std::uint64_t fmask = key & full;
    const auto is_done = [&](int j) { return ((fmask >> j) & 1U) != 0; };
    const std::vector<Label>& labels = table.at(key);
    for (std::size_t li = 0; li < labels.size() && !overflow; ++li) {
      if (labels[li].tau >= bound || !expand(rd, g, is_done, labels[li], next)) continue;
      for (Move& m : next) {
        m.label.parent = static_cast<int>(li);
        insert(m.event == nf ? key + (std::uint64_t{1} << nf) : key | (std::uint64_t{1} << m.event), m.label);
        if (overflow || (reached && !earliest)) break;
      }
    }
  }
  Solved out;
  if (!reached) {
    out.verdict = overflow ? Verdict::Unknown : Verdict::Infeasible;
    return out;
  }
  // The goal label that settles earliest (least tau, then least r).
  const std::vector<Label>& finals = table.at(goal);
  std::size_t index = 0;
  for (std::size_t k = 1; k < finals.size(); ++k)
    if (std::pair(finals[k].tau, finals[k].r) < std::pair(finals[index].tau, finals[index].r)) index = k;
  std::vector<std::pair<std::uint64_t, Label>> chain;
  std::uint64_t key = goal;
  for (;;) {
    const Label& l = table.at(key)[index];
    chain.emplace_back(key, l);
    if (l.parent < 0) break;
    key = l.last == nf ? key - (std::uint64_t{1} << nf) : key & ~(std::uint64_t{1} << l.last);
    index = static_cast<std::size_t>(l.parent);
  }
  std::reverse(chain.begin(), chain.end());
  out.verdict = Verdict::Found;
  out.earliest = earliest && !overflow;
  for (const auto& [k, l] : chain) out.visits.push_back({state_of(rd, k >> nf, l.last), l.r, l.tau});
  return out;
}

Solved Solver::solve(const std::vector<int>& subset, bool earliest) const {
  const std::optional<Reduced> rd = reduce(subset);
  if (!rd) return {};
  const int nf = rd->nf();
  // The DP key packs the F mask and the G count into 64 bits.
  const bool exact = nf <= std::min(p_.limits.max_exact_eventually, 20) && rd->ng() < (std::uint64_t{1} << (62 - nf));
  if (!exact) return depth_first(*rd, p_.limits.anytime_nodes);  // Found is not proven earliest
  Solved quick;
  quick.verdict = Verdict::Unknown;
  if (nf >= kQuickMinEventually) quick = depth_first(*rd, kQuickBudget);
  if (quick.verdict == Verdict::Infeasible) return quick;
  const bool have = quick.verdict == Verdict::Found;
  if (have && !earliest) return quick;
  // With a run in hand the DP only improves it: a smaller table, then the incumbent stands.
  const std::size_t labels = have ? std::min(p_.limits.max_labels, kImproveLabels) : p_.limits.max_labels;
  Solved dp = full_search(*rd, earliest, have ? quick.visits.back().tau : kInf, labels);
  if (dp.verdict == Verdict::Found) return dp;
  if (have) {
    quick.earliest = dp.verdict == Verdict::Infeasible;  // nothing strictly earlier exists
    return quick;
  }
  if (dp.verdict == Verdict::Infeasible) return dp;
  // The DP ran out of labels with nothing in hand: the anytime search decides if it can.
  return depth_first(*rd, p_.limits.anytime_nodes);
}

std::optional<Plan> Solver::build_plan(const std::vector<Visit>& visits) const {
  // The path covers every finite window end, every start of an unbounded window, and every
  // arrival; after it the robot parks on its last state.
  Tick horizon = p_.start_tick;
  for (const TimedTerm& t : p_.terms) horizon = std::max(horizon, t.hi < kTickInfinity ? t.hi : t.lo);
  for (const Visit& v : visits) horizon = std::max<Tick>(horizon, v.r * step_);
  if (horizon - p_.start_tick >= p_.limits.max_path_ticks) return std::nullopt;
  Plan plan;
  plan.start_tick = p_.start_tick;
  plan.path.reserve(static_cast<std::size_t>(horizon - p_.start_tick + 1));
  Tick now = p_.start_tick;  // first tick not yet written
  StateId at = p_.start;
  auto hold_until = [&](Tick end) {  // stay labelled `at` for ticks [now, end)
    for (end = std::min(end, horizon + 1); now < end; ++now) plan.path.push_back(at);
  };
  for (std::size_t k = 1; k < visits.size(); ++k) {
    const Visit& from = visits[k - 1];
    const Visit& to = visits[k];
    if (to.state == from.state) continue;  // the same visit goes on
    const Transition* first = nullptr;
    [[maybe_unused]] const std::int64_t arrive = arrival(from.state, from.r, from.tau, to.state, &first);
    assert(first != nullptr && arrive == to.r);
    // The departure may be dated at e0, before start_tick: the arrival is what counts.
    const Tick depart = std::max({from.r, from.tau - first->steps + 1, e_dep_});
    hold_until(depart * step_);
    hold_until((depart + first->steps) * step_);
    at = first->to;
    ++plan.moves;
    const TreeTo& to_v = tree(to.state);
    while (at != to.state) {
      const auto y = static_cast<std::size_t>(at);
      hold_until(now + to_v.next_steps[y] * step_);
      at = to_v.next[y];
      ++plan.moves;
    }
  }
  hold_until(horizon + 1);
  return plan;
}

/// Whether `plan` meets every term of `p`, tick by tick (the parked tail included): the
/// anytime search's answers are checked before they leave synthesize().
bool meets_all(const SynthesisProblem& p, const Plan& plan) {
  const auto n = static_cast<Tick>(plan.path.size());
  auto at = [&](Tick t) { return plan.path[static_cast<std::size_t>(std::min(t - plan.start_tick, n - 1))]; };
  const Tick last = plan.start_tick + n - 1;
  for (const TimedTerm& t : p.terms) {
    const Tick lo = std::max(t.lo, p.start_tick);
    if (lo > t.hi) {
      if (t.kind == TermKind::Eventually) return false;
      continue;
    }
    const Tick top = std::min(t.hi, last);
    bool any = false, all = true;
    for (Tick k = lo; k <= top; ++k) {
      const bool on = at(k) == t.state;
      any = any || on;
      all = all && on;
    }
    if (t.hi > last) {  // the parked tail
      const bool parked = at(last) == t.state;
      any = any || parked;
      all = all && parked;
    }
    if (t.kind == TermKind::Eventually ? !any : !all) return false;
  }
  // Moves only at step boundaries, along transitions of the WTS (weights as holds).
  for (Tick k = 1; k < n; ++k) {
    const StateId a = plan.path[static_cast<std::size_t>(k - 1)], b = plan.path[static_cast<std::size_t>(k)];
    if (a == b) continue;
    if ((plan.start_tick + k) % p.wts->step_ticks() != 0) return false;
    const auto out = p.wts->out(a);
    if (std::none_of(out.begin(), out.end(), [&](const Transition& tr) { return tr.to == b; })) return false;
  }
  return true;
}

std::string bound_text(Tick t) { return t >= kTickInfinity ? "inf" : std::to_string(t); }

std::string describe(const SynthesisProblem& p, int i) {
  const TimedTerm& t = p.terms[static_cast<std::size_t>(i)];
  return "term " + std::to_string(i) + " (" + (t.kind == TermKind::Eventually ? "F[" : "G[") + std::to_string(t.lo) +
         "," + bound_text(t.hi) + "] " + to_string(p.wts->label(t.state)) + ")";
}

/// One sentence explaining a minimal conflict.
std::string explain(const SynthesisProblem& p, const Solver& solver, const std::vector<int>& conflict) {
  if (conflict.size() == 1) {
    const int i = conflict.front();
    const TimedTerm& t = p.terms[static_cast<std::size_t>(i)];
    const std::string from = to_string(p.wts->label(p.start));
    if (t.hi < p.start_tick)
      return describe(p, i) + " ends before the start tick " + std::to_string(p.start_tick) + ".";
    const std::int64_t d = solver.dist(p.start, t.state);
    if (d >= kInf) return describe(p, i) + " is unreachable from the start " + from + " inside the allowed world.";
    return describe(p, i) + " is " + std::to_string(d) + " steps of " + std::to_string(solver.step()) +
           " ticks from the start " + from + ", too far to make it in time.";
  }
  std::string list;
  for (std::size_t k = 0; k < conflict.size(); ++k)
    list += (k == 0 ? "" : k + 1 == conflict.size() ? " and " : ", ") + describe(p, conflict[k]);
  const bool all_g = std::all_of(conflict.begin(), conflict.end(), [&](int i) {
    return p.terms[static_cast<std::size_t>(i)].kind == TermKind::Always;
  });
  if (all_g && conflict.size() == 2) return list + " require different cells at the same time.";
  return list + " cannot all be met: no run reaches their cells within their windows.";
}

void validate(const SynthesisProblem& p) {
  if (p.wts == nullptr) throw InvalidArgument("synthesize: null wts");
  const int n = p.wts->size();
  if (p.start < 0 || p.start >= n) throw InvalidArgument("synthesize: unknown start state");
  for (const TimedTerm& t : p.terms) {
    if (t.state < 0 || t.state >= n) throw InvalidArgument("synthesize: term on an unknown state");
    if (t.lo > t.hi) throw InvalidArgument("synthesize: term with lo > hi");
    if (t.lo < 0 || t.hi > kTickInfinity) throw InvalidArgument("synthesize: term bound outside [0, kTickInfinity]");
  }
  if (p.start_tick < 0 || p.start_tick >= kTickInfinity) throw InvalidArgument("synthesize: start tick out of range");
}

Result<Plan, Infeasible> out_of_budget(std::string reason) {
  Infeasible why;
  why.out_of_budget = true;
  why.reason = std::move(reason);
  return Result<Plan, Infeasible>::failure(std::move(why));
}

}  // namespace

Result<Plan, Infeasible> synthesize(const SynthesisProblem& problem) {
  validate(problem);
  const Solver solver(problem);
  std::vector<int> all(problem.terms.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  Solved solved = solver.solve(all, problem.earliest);
  if (solved.verdict == Verdict::Found) {
    std::optional<Plan> plan = solver.build_plan(solved.visits);
    if (!plan)
      return out_of_budget("the plan would be longer than " + std::to_string(problem.limits.max_path_ticks) +
                           " ticks (the planner stores one state per tick)");
    plan->earliest = solved.earliest;
    // The exact searches are proven sound; the anytime one is too, but its answer is checked
    // anyway because nothing else vouches for it beyond the limits.
    if (!solved.earliest && !meets_all(problem, *plan))
      return out_of_budget("the anytime search produced a run that fails a term (a bug: please report it)");
    return std::move(*plan);
  }
  if (solved.verdict == Verdict::Unknown)
    return out_of_budget("out of budget: the planner could not decide these terms within its limits (" +
                         std::to_string(problem.terms.size()) + " terms; the exact search handles up to " +
                         std::to_string(problem.limits.max_exact_eventually) +
                         " independent F terms with wide windows)");

  // Deletion filter: a term leaves the conflict only if the rest is proven infeasible without
  // it (an undecided rest keeps it, so the set stays a proven conflict).
  std::vector<int> conflict = all;
  for (int i : all) {
    std::vector<int> without;
    for (int k : conflict)
      if (k != i) without.push_back(k);
    if (solver.solve(without, false).verdict == Verdict::Infeasible) conflict = std::move(without);
  }
  Infeasible why;
  why.reason = explain(problem, solver, conflict);
  why.conflict = std::move(conflict);
  return Result<Plan, Infeasible>::failure(std::move(why));
}

}  // namespace mitl
