/// \file central.cpp
/// Exact joint synthesis over the product WTS (Remark III-C.1), see central.hpp for the contract.
///
/// Search. Time is cut into *layers*: start_tick and every later tick (up to the horizon H, see
/// below) at which some robot can arrive somewhere, i.e. the union of all robots' step
/// boundaries. Between two layers no position changes, so layer k stands for the *segment* of
/// ticks [L_k, L_{k+1} - 1] (the last one for [L_last, H]) and every term can be evaluated per
/// segment instead of per tick. A joint state is (one node per robot, set of F terms already
/// satisfied); the future of a joint state depends on nothing else, so deduplicating per layer is
/// exact. Layers are expanded breadth first (each one built when it is reached, so nothing is
/// stored per layer but its states, an offset and its tick); each stored state keeps its
/// parent's index so one run can be rebuilt. States violating a G or missing an F whose window
/// is over are never stored. The search stops at the first layer whose segment reaches the
/// settling tick T0 (below) and holds a state with every F satisfied: that state's run, parked
/// there, is the answer. Without unbounded windows T0 = H, that layer is the last one and
/// every state in it has every F satisfied, so the mission holds iff the last layer is
/// non-empty.
///
/// Unbounded windows (hi == kTickInfinity: `F[a,inf)`, `G[a,inf)`; a finite run parks on its
/// last labels forever). Let T0 = max(start_tick, every finite window end, every unbounded
/// window start), the *settling tick*. After T0 nothing depends on time any more: every finite
/// term is over, every G[a,inf) pins each of its robots to its atom's state, each F[a,inf) not
/// yet met needs one tick at which all its atoms hold, and a robot no G[a,inf) mentions is
/// free. Stopping early is sound: at a layer whose segment reaches T0, a state with every F
/// satisfied has passed every G[a,inf) on that segment, so parking on that segment's labels
/// (a robot still in transit is shown on its origin, i.e. it idles instead, which is legal)
/// satisfies the whole mission.
///
/// Horizon (completeness): if some run rho satisfies the mission, one does so by
///     H = T0 + sum over unbounded F terms j of M_j,   M_j = max over robots i of j of V_i * step_i
/// (V_i: robot i's unrolled nodes; a transition lasts at most V_i steps). Build it from rho (a
/// real run: every transition it begins, it completes): keep rho up to a cut C (first C = T0)
/// and meet every F[a,inf) still open at the cut at a cost of less than M_j ticks each, in one
/// of two ways.
///  * Catch-up: if rho meets an open term j at tau_j while one of j's robots is still in a
///    transition it began at or before C, then tau_j < C + M_j; keep rho up to the earliest
///    such tau_j (which meets j, maybe more) and repeat with that cut.
///  * Trips: otherwise meet the open terms one at a time in the order rho does. In the trip for
///    term j, started at tick t, every free robot of j walks a shortest unrolled path to the
///    rest node of its atom's state (its *anchor*: rho is on it, or left it for the transition
///    it is in, at the meeting) and idles there until the last one arrives; everybody else
///    idles (one in transit finishes its transition, as rho does). The path exists: the robot
///    stands on its anchor of an earlier trip or, if none, on rho's node at the cut or further
///    along the transition that node is in; rho visits the new anchor after that anchor (if
///    rho was still in the same transition at the earlier meeting, the two anchors coincide)
///    and, by the no-catch-up condition, after the cut and that transition. So the path has
///    d <= V_i - 1 edges, and as the robot's next node change is at most 2 * step_i - 1 ticks
///    after t (the first one after start_tick may be that late), it arrives by
///    t + 2 * step_i - 1 + (d - 1) * step_i < t + M_j.
/// A robot pinned by a G[a,inf) is labelled with its pin in rho from T0 on, so a transition it
/// is in after T0 leads back to the pin; it idles, and an atom of an open term on it is its
/// pin. Nothing else constrains anything after T0. Hence searching the layers up to H loses no
/// satisfying run (the reachability pruning below uses H as the deadline of an unbounded F for
/// the same reason), and a search that reaches H without a goal proves the mission
/// infeasible. H saturates at kTickInfinity, which only weakens that pruning.
///
/// Budget: a run is returned per tick, so a problem whose T0 (or the layer the search would
/// reach next) is start_tick + max_path_ticks or later stops with OutOfMemory before anything
/// per tick is allocated; the search never goes past min(H, start_tick + max_path_ticks - 1),
/// so every call ends (the deadline is polled at every layer and every insertion).
///
/// Multi-step transitions are unrolled per robot: a transition of w > 1 steps becomes a chain of
/// w-1 in-transit nodes labelled with its origin, so every edge of the unrolled graph lasts one
/// step and a node says both where the robot is and how far along its transition it is.
///
/// Complexity. With V_i unrolled nodes for robot i, f F terms and L layers, at most
/// L * prod_i V_i * 2^f joint states exist, each with up to prod_i deg_i successors: exponential
/// in the number of robots, which is the point of the comparison. Successors are generated one
/// robot at a time with deduplication in between (advance()), so a layer costs about
/// sum_i |stage| * deg_i insertions instead of |layer| * prod_i deg_i. The window structure keeps
/// the F-mask part small (bits of terms whose window has not started are all 0, those of terms
/// whose window is over are all 1). Memory: one key (1-4 words) plus a 4-byte parent per state,
/// and 16 bytes per layer (its offset and tick); the constraints of a layer are rebuilt from the
/// terms when the layer is reached.
///
/// Pruning (all of it keeps the search exact, i.e. never removes a state that has a satisfying
/// completion):
///  * G terms are conjunctions of per-robot atoms, so a G active in a segment is checked per
///    robot: a candidate node whose label differs is a violation, not a heuristic cut.
///  * Reachability in time: BFS over the unrolled graph gives d(m, s), the fewest steps from node
///    m to a node labelled s. A robot holding m at layer tick t can next change node at its first
///    boundary nc > t (no earlier than start_tick + step), so it cannot be on s before
///    nc + (d - 1) * step when d > 0. That is a lower bound on every run, hence a state in which
///    some atom of an unsatisfied F (deadline hi, or H when hi is infinite: see the horizon
///    argument) or of a not-yet-started G (deadline lo) cannot
///    be met in time has no satisfying completion. Candidates are tested against the parent's
///    F mask; that loses nothing, since a node off s cannot satisfy that F in the new segment.
///  * An F term whose window has ended without being satisfied kills the state (`required`).
///  * A robot with no pending obligation (every F that mentions it is satisfied and no G that
///    mentions it is still ahead) only takes its default successor (idle, or the next link of its
///    transition). Exchange argument: in any satisfying completion, replacing that robot's future
///    with idling satisfies the same terms, since none of the remaining ones mention it.
#include "mitl/planning/central.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <climits>
#include <cstddef>
#include <deque>
#include <limits>
#include <new>

#include "mitl/base/error.hpp"

namespace mitl {
namespace {

using Clock = std::chrono::steady_clock;
constexpr int kMaxWords = 4;
constexpr int kUnreachable = INT_MAX;
constexpr std::uint32_t kNoParent = UINT32_MAX;
constexpr Tick kNever = std::numeric_limits<Tick>::max();
constexpr std::size_t kMaxNodes = std::size_t{1} << 24;  ///< per robot, unrolled

/// One robot's WTS with multi-step transitions unrolled (see the file comment).
struct RobotGraph {
  int step = 1;
  std::vector<StateId> label;           ///< node -> WTS state the robot is on
  std::vector<std::vector<int>> succ;   ///< succ[n][0] is the default move (idle / continue)
};

RobotGraph unroll(const Wts& w) {
  RobotGraph g;
  g.step = w.step_ticks();
  const int n = w.size();
  for (StateId s = 0; s < n; ++s) {
    g.label.push_back(s);
    g.succ.push_back({s});
  }
  for (StateId s = 0; s < n; ++s) {
    for (const Transition& t : w.out(s)) {
      int next = t.to;
      // Built backwards so each in-transit node is created knowing its successor.
      for (int k = t.steps - 1; k >= 1; --k) {
        const int id = static_cast<int>(g.label.size());
        g.label.push_back(s);
        g.succ.push_back({next});
        next = id;
      }
      auto& out = g.succ[static_cast<std::size_t>(s)];
      if (std::find(out.begin(), out.end(), next) == out.end()) out.push_back(next);
    }
  }
  return g;
}

/// d(m, s) for every node m: fewest unrolled edges to a node labelled s (0 when on s).
std::vector<int> distances_to(const RobotGraph& g, StateId s) {
  const std::size_t n = g.label.size();
  std::vector<std::vector<int>> pred(n);
  for (std::size_t m = 0; m < n; ++m)
    for (int t : g.succ[m]) pred[static_cast<std::size_t>(t)].push_back(static_cast<int>(m));
  std::vector<int> dist(n, kUnreachable);
  std::vector<int> queue;
  for (std::size_t m = 0; m < n; ++m)
    if (g.label[m] == s) {
      dist[m] = 0;
      queue.push_back(static_cast<int>(m));
    }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int m = queue[head];
    for (int p : pred[static_cast<std::size_t>(m)])
      if (dist[static_cast<std::size_t>(p)] == kUnreachable) {
        dist[static_cast<std::size_t>(p)] = dist[static_cast<std::size_t>(m)] + 1;
        queue.push_back(p);
      }
  }
  return dist;
}

Tick ceil_multiple(Tick t, Tick step) { return (t + step - 1) / step * step; }

/// a + b for a, b >= 0, saturating at kTickInfinity.
Tick add_sat(Tick a, Tick b) { return b >= kTickInfinity - a ? kTickInfinity : a + b; }

/// Most steps a robot may still need when its next node change is at `nc`: arriving after
/// nc + (d - 1) * step > deadline is too late.
int max_steps(Tick deadline, Tick nc, int step) {
  if (deadline < nc) return 0;
  const Tick d = (deadline - nc) / step + 1;
  return d >= kUnreachable ? kUnreachable - 1 : static_cast<int>(d);
}

/// A reachability test for one robot at one layer; `fbit` == 0 means unconditional (future G),
/// otherwise it applies only while that F term is unsatisfied.
struct Check {
  const std::vector<int>* dist = nullptr;
  int max_d = 0;
  std::uint64_t fbit = 0;
};

constexpr StateId kNoReq = -1;
constexpr StateId kConflict = -2;

struct RobotLayer {
  bool moves = false;       ///< the robot can change node at this layer's tick
  StateId g_req = kNoReq;   ///< state an active G pins it to (kConflict: two different ones)
  bool g_pending = false;   ///< some G mentioning the robot has not ended before this tick
  std::vector<Check> checks;
};

/// The constraints of one layer, derived from the terms when the layer is reached.
struct Layer {
  Tick tick = 0;
  Tick seg_end = 0;
  std::uint64_t active_f = 0;  ///< F terms whose window overlaps this segment
  std::uint64_t required = 0;  ///< F terms that must be satisfied once this segment is done
  std::vector<RobotLayer> robots;
};

/// Where a robot's node lives in the packed key (fields never straddle words).
struct Field {
  int word = 0;
  int shift = 0;
  std::uint64_t mask = 0;
};

/// A term after normalization: window clipped to start_tick, hi == kTickInfinity when unbounded.
struct Term {
  TermKind kind;
  Tick lo;
  Tick hi;
  std::vector<JointAtom> atoms;
  std::uint64_t fbit;
  std::vector<const std::vector<int>*> dist;  ///< per atom: its distance table
};

/// Everything the search needs, derived once from the problem.
struct Model {
  std::vector<RobotGraph> graphs;
  std::vector<Field> fields;
  std::vector<std::vector<std::uint64_t>> node_sat;  ///< per robot/node: F terms its atoms allow
  std::vector<std::uint64_t> robot_f;                ///< per robot: F terms mentioning it
  std::vector<Term> terms;
  std::vector<Tick> first_change;                    ///< per robot: its first possible arrival
  std::uint64_t f_bits = 0;                          ///< low bits of word 0 holding the F mask
  int words = 1;
  Tick settle = 0;   ///< T0 of the file comment; == horizon without unbounded F terms
  Tick horizon = 0;  ///< H of the file comment (saturated at kTickInfinity)

  /// The layer tick after `t`: the next tick at which some robot can arrive (kNever: none).
  [[nodiscard]] Tick next_tick(Tick t) const {
    Tick next = kNever;
    for (std::size_t i = 0; i < graphs.size(); ++i) {
      const Tick step = graphs[i].step;
      next = std::min(next, std::max(first_change[i], (t / step + 1) * step));
    }
    return next;
  }

  /// Fills `layer` with the constraints of the layer at `tick` (`first`: the start layer).
  void build_layer(Tick tick, bool first, Layer& layer) const {
    const std::size_t nr = graphs.size();
    const Tick next = next_tick(tick);
    layer.tick = tick;
    layer.seg_end = next > horizon ? horizon : next - 1;
    layer.active_f = 0;
    layer.required = 0;
    layer.robots.resize(nr);
    for (std::size_t i = 0; i < nr; ++i) {
      RobotLayer& rl = layer.robots[i];
      const Tick step = graphs[i].step;
      rl.moves = !first && tick >= first_change[i] && tick % step == 0;
      rl.g_req = kNoReq;
      rl.g_pending = false;
      rl.checks.clear();
    }
    for (const Term& t : terms) {
      const bool overlaps = t.lo <= layer.seg_end && t.hi >= layer.tick;
      if (t.fbit) {
        if (overlaps) layer.active_f |= t.fbit;
        if (t.hi <= layer.seg_end) layer.required |= t.fbit;
      }
      if (t.hi < layer.tick) continue;  // over: F handled by `required`, G needs nothing more
      for (std::size_t a = 0; a < t.atoms.size(); ++a) {
        const auto i = static_cast<std::size_t>(t.atoms[a].robot);
        RobotLayer& rl = layer.robots[i];
        const Tick step = graphs[i].step;
        const Tick nc = std::max(first_change[i], (layer.tick / step + 1) * step);
        if (t.fbit) {
          // An unbounded F is met by H in some satisfying run if any exists (file comment).
          rl.checks.push_back({t.dist[a], max_steps(std::min(t.hi, horizon), nc, graphs[i].step), t.fbit});
          continue;
        }
        rl.g_pending = true;
        if (overlaps) {
          if (rl.g_req == kNoReq) rl.g_req = t.atoms[a].state;
          else if (rl.g_req != t.atoms[a].state) rl.g_req = kConflict;
        } else {
          rl.checks.push_back({t.dist[a], max_steps(t.lo, nc, graphs[i].step), 0});
        }
      }
    }
  }
};

/// Validates and normalizes the problem. Throws std::bad_alloc (reported as OutOfMemory) when a
/// robot's unrolled graph would have more than kMaxNodes nodes: a transition of w steps costs
/// w - 1 nodes, so a huge weight must not be unrolled blindly (nor overflow the int node ids).
Model build_model(const CentralProblem& p, std::deque<std::vector<int>>& dist_store) {
  if (p.start_tick < 0 || p.start_tick >= kTickInfinity)
    throw InvalidArgument("synthesize_central: start_tick must be in [0, kTickInfinity)");
  const std::size_t nr = p.robots.size();
  Model m;
  for (const CentralRobot& r : p.robots) {
    if (!r.wts) throw InvalidArgument("synthesize_central: robot " + r.name + " has no Wts");
    if (r.start < 0 || r.start >= r.wts->size())
      throw InvalidArgument("synthesize_central: robot " + r.name + " starts on an unknown state");
  }
  // Normalize: clip windows to start_tick, drop the ones entirely in the past, map every end
  // at or beyond kTickInfinity to kTickInfinity (unbounded).
  int nf = 0;
  m.settle = p.start_tick;
  for (const JointTerm& t : p.terms) {
    if (t.lo > t.hi) throw InvalidArgument("synthesize_central: term with lo > hi");
    if (t.lo >= kTickInfinity) throw InvalidArgument("synthesize_central: term window opens at kTickInfinity");
    for (const JointAtom& a : t.atoms) {
      if (a.robot < 0 || static_cast<std::size_t>(a.robot) >= nr)
        throw InvalidArgument("synthesize_central: atom names an unknown robot");
      if (a.state < 0 || a.state >= p.robots[static_cast<std::size_t>(a.robot)].wts->size())
        throw InvalidArgument("synthesize_central: atom names an unknown state");
    }
    if (t.hi < p.start_tick) continue;
    std::uint64_t bit = 0;
    if (t.kind == TermKind::Eventually) {
      if (nf == 64) throw InvalidArgument("synthesize_central: more than 64 F terms");
      bit = std::uint64_t{1} << nf++;
    }
    const bool unbounded = t.hi >= kTickInfinity;
    const Tick lo = std::max(t.lo, p.start_tick);
    m.terms.push_back({t.kind, lo, unbounded ? kTickInfinity : t.hi, t.atoms, bit, {}});
    m.settle = std::max(m.settle, unbounded ? lo : t.hi);
  }
  m.f_bits = nf == 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << nf) - 1;

  for (const CentralRobot& r : p.robots) {
    std::size_t nodes = static_cast<std::size_t>(r.wts->size());
    for (StateId s = 0; s < r.wts->size() && nodes <= kMaxNodes; ++s)
      for (const Transition& t : r.wts->out(s)) nodes += static_cast<std::size_t>(std::max(t.steps, 1) - 1);
    if (nodes > kMaxNodes) throw std::bad_alloc();
    m.graphs.push_back(unroll(*r.wts));
  }

  // Horizon (file comment): at most M_j = max over j's robots of V_i * step_i per unbounded F.
  m.horizon = m.settle;
  for (const Term& t : m.terms) {
    if (!t.fbit || t.hi < kTickInfinity) continue;
    Tick trip = 0;
    for (const JointAtom& a : t.atoms) {
      const RobotGraph& g = m.graphs[static_cast<std::size_t>(a.robot)];
      const auto nodes = static_cast<Tick>(g.label.size());
      trip = std::max(trip, nodes > kTickInfinity / g.step ? kTickInfinity : nodes * g.step);
    }
    m.horizon = add_sat(m.horizon, trip);
  }

  // Key layout: the F mask first, then one field per robot, packed greedily.
  int bit = nf;
  for (const RobotGraph& g : m.graphs) {
    const int width = static_cast<int>(std::bit_width(g.label.size() - 1));
    if (width == 0) {  // a one-node robot needs no bits; keep it off words that may not exist
      m.fields.push_back(Field{0, 0, 0});
      continue;
    }
    if (bit % 64 + width > 64) bit = (bit / 64 + 1) * 64;
    m.fields.push_back(Field{bit / 64, bit % 64, (std::uint64_t{1} << width) - 1});
    bit += width;
  }
  m.words = std::max(1, (bit + 63) / 64);
  if (m.words > kMaxWords) throw InvalidArgument("synthesize_central: joint state wider than 256 bits");

  // Per robot/node F satisfaction and the F terms each robot takes part in.
  m.node_sat.resize(nr);
  m.robot_f.assign(nr, 0);
  for (std::size_t i = 0; i < nr; ++i) {
    const RobotGraph& g = m.graphs[i];
    m.node_sat[i].assign(g.label.size(), m.f_bits);
    for (const Term& t : m.terms) {
      if (!t.fbit) continue;
      for (const JointAtom& a : t.atoms) {
        if (static_cast<std::size_t>(a.robot) != i) continue;
        m.robot_f[i] |= t.fbit;
        for (std::size_t n = 0; n < g.label.size(); ++n)
          if (g.label[n] != a.state) m.node_sat[i][n] &= ~t.fbit;
      }
    }
  }

  // Distance tables, one per distinct (robot, state) target.
  std::vector<std::vector<std::pair<StateId, const std::vector<int>*>>> dist_index(nr);
  auto dist_for = [&](const JointAtom& a) -> const std::vector<int>* {
    auto& idx = dist_index[static_cast<std::size_t>(a.robot)];
    for (const auto& [s, d] : idx)
      if (s == a.state) return d;
    dist_store.push_back(distances_to(m.graphs[static_cast<std::size_t>(a.robot)], a.state));
    idx.emplace_back(a.state, &dist_store.back());
    return &dist_store.back();
  };
  for (Term& t : m.terms)
    for (const JointAtom& a : t.atoms) t.dist.push_back(dist_for(a));

  // A robot's first arrival is one step after its first boundary at or after start_tick.
  for (std::size_t i = 0; i < nr; ++i) {
    const Tick step = m.graphs[i].step;
    m.first_change.push_back(ceil_multiple(p.start_tick, step) + step);
  }
  return m;
}

/// Whether robot node `n` may be held during layer `rl` given the satisfied F terms `mask`.
bool admissible(const RobotGraph& g, const RobotLayer& rl, int n, std::uint64_t mask) {
  if (rl.g_req == kConflict) return false;
  if (rl.g_req != kNoReq && g.label[static_cast<std::size_t>(n)] != rl.g_req) return false;
  for (const Check& c : rl.checks) {
    if (c.fbit & mask) continue;
    if ((*c.dist)[static_cast<std::size_t>(n)] > c.max_d) return false;
  }
  return true;
}

inline std::uint64_t mix(std::uint64_t x) {
  x ^= x >> 33;
  x *= 0xff51afd7ed558ccdULL;
  x ^= x >> 33;
  x *= 0xc4ceb9fe1a85ec53ULL;
  x ^= x >> 33;
  return x;
}

/// Layered breadth-first search with keys of W 64-bit words.
template <int W>
class Search {
 public:
  using Key = std::array<std::uint64_t, W>;

  Search(const Model& model, const CentralOptions& options, Clock::time_point deadline, Tick last_tick)
      : m_(model), options_(options), deadline_(deadline), last_tick_(last_tick) {}

  CentralResult run(const CentralProblem& p) {
    CentralResult result;
    const std::size_t nr = m_.graphs.size();
    Layer cur;
    Layer next;
    m_.build_layer(p.start_tick, true, cur);
    current_.clear();
    reset_table(0);

    // Layer 0: every robot at rest on its start state.
    Key k0{};
    std::uint64_t sat = m_.f_bits;
    bool ok = true;
    for (std::size_t i = 0; i < nr; ++i) {
      const int n = p.robots[i].start;
      ok = ok && admissible(m_.graphs[i], cur.robots[i], n, 0);
      put(k0, i, n);
      sat &= m_.node_sat[i][static_cast<std::size_t>(n)];
    }
    const std::uint64_t mask0 = cur.active_f & sat;
    if (ok && !(cur.required & ~mask0)) {
      k0[0] |= mask0;
      insert(current_, k0, kNoParent, true);
    }
    commit(cur.tick);

    // Expand until a goal (file comment), an empty layer, the horizon or a budget stops it.
    bool found = false;
    std::size_t goal = 0;
    while (status_ == Status::Running) {
      const std::size_t k = ticks_.size() - 1;
      const std::size_t begin = offsets_[k], end = offsets_[k + 1];
      if (cur.seg_end >= m_.settle)
        for (std::size_t s = begin; s < end && !found; ++s)
          if ((keys_[s][0] & m_.f_bits) == m_.f_bits) {
            found = true;
            goal = s - begin;
          }
      if (found || begin == end) break;
      const Tick t = m_.next_tick(cur.tick);
      if (t > m_.horizon) break;  // the horizon is done: infeasible
      if (t > last_tick_) {       // the run would be longer than max_path_ticks
        status_ = Status::OutOfMemory;
        break;
      }
      m_.build_layer(t, false, next);
      advance(next);
      if (status_ != Status::Running) break;
      commit(next.tick);
      std::swap(cur, next);
    }
    result.states_explored = stored_;
    if (status_ == Status::TimedOut) result.status = CentralStatus::TimedOut;
    else if (status_ == Status::OutOfMemory) result.status = CentralStatus::OutOfMemory;
    else if (!found) result.status = CentralStatus::Infeasible;
    else {
      result.status = CentralStatus::Found;
      result.paths = rebuild(p.start_tick, goal);
    }
    return result;
  }

 private:
  enum class Status { Running, TimedOut, OutOfMemory };
  /// Deduplicated states with, for each, the index of its parent in the previous full layer.
  struct Buffer {
    std::vector<Key> keys;
    std::vector<std::uint32_t> parent;
    void clear() {
      keys.clear();
      parent.clear();
    }
  };

  void put(Key& key, std::size_t robot, int node) const {
    const Field& f = m_.fields[robot];
    auto& word = key[static_cast<std::size_t>(f.word)];
    word = (word & ~(f.mask << f.shift)) | (static_cast<std::uint64_t>(node) << f.shift);
  }
  int get(const Key& key, std::size_t robot) const {
    const Field& f = m_.fields[robot];
    return static_cast<int>((key[static_cast<std::size_t>(f.word)] >> f.shift) & f.mask);
  }
  static std::size_t hash(const Key& key) {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL;
    for (std::uint64_t w : key) h = mix(h ^ w);
    return static_cast<std::size_t>(h);
  }

  /// Empties the table, sized for about `expected` entries: the next buffer is usually about as
  /// big as the one it is built from, and a table much larger than needed costs a memset each
  /// time it is cleared.
  void reset_table(std::size_t expected) {
    std::size_t cap = 1024;
    while (cap < 2 * expected) cap *= 2;
    if (cap != table_.size()) table_ = std::vector<std::uint32_t>(cap, 0);
    else std::fill(table_.begin(), table_.end(), 0);
  }

  /// Adds `key` to `out` unless present; the table indexes `out` only. `stored`: `out` is the
  /// layer being built (its states count as stored), not a stage buffer.
  void insert(Buffer& out, const Key& key, std::uint32_t parent, bool stored) {
    tick_clock();
    const std::size_t mask = table_.size() - 1;
    for (std::size_t s = hash(key) & mask;; s = (s + 1) & mask) {
      const std::uint32_t v = table_[s];
      if (v == 0) {
        if (stored_ + transient_ >= options_.max_states || out.keys.size() >= kNoParent - 1) {
          status_ = Status::OutOfMemory;
          return;
        }
        table_[s] = static_cast<std::uint32_t>(out.keys.size() + 1);
        out.keys.push_back(key);
        out.parent.push_back(parent);
        if (stored) ++stored_;
        else ++transient_;
        if (2 * out.keys.size() > table_.size()) rehash(out);
        return;
      }
      if (out.keys[v - 1] == key) return;
    }
  }

  void rehash(const Buffer& out) {
    table_ = std::vector<std::uint32_t>(table_.size() * 2, 0);
    const std::size_t mask = table_.size() - 1;
    for (std::size_t i = 0; i < out.keys.size(); ++i) {
      std::size_t s = hash(out.keys[i]) & mask;
      while (table_[s] != 0) s = (s + 1) & mask;
      table_[s] = static_cast<std::uint32_t>(i + 1);
    }
  }

  /// Polls the clock every few thousand units of work: cheap, and keeps overshoot small.
  void tick_clock() {
    if ((++work_ & 4095) != 0) return;
    const auto now = Clock::now();
    if (now > deadline_) status_ = Status::TimedOut;
    if (options_.progress && now >= next_progress_) {
      options_.progress(stored_, std::chrono::duration<double>(now - started_).count());
      next_progress_ = now + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(std::max(0.1, options_.progress_every_s)));
    }
  }

  /// Appends the layer just built (`current_`, at `tick`) to the stored layers.
  void commit(Tick tick) {
    if (offsets_.empty()) offsets_.push_back(0);
    keys_.insert(keys_.end(), current_.keys.begin(), current_.keys.end());
    parents_.insert(parents_.end(), current_.parent.begin(), current_.parent.end());
    offsets_.push_back(keys_.size());
    ticks_.push_back(tick);
    current_.clear();
    tick_clock();  // a layer is work even when it stores little
  }

  /// Builds layer `next` from the last stored layer one robot at a time (operator
  /// decomposition): stage j holds the distinct tuples in which the first j moving robots have
  /// made their move. Deduplicating after every robot costs sum_j |stage j-1| * deg_j
  /// insertions instead of |layer k| * prod_j deg_j, and gives exactly the same layer: moves of
  /// different robots are independent within one layer (each robot's admissibility depends only
  /// on its own node and the F mask, which no stage changes), and the joint F update and
  /// `required` test run on complete tuples only. A stage tuple reached from several parents
  /// keeps the first: each of them can move its already-moved robots to the tuple's nodes, so
  /// the run rebuilt through it is legal.
  void advance(const Layer& next) {
    const std::size_t nr = m_.graphs.size();
    std::vector<std::size_t> movers;
    for (std::size_t i = 0; i < nr; ++i)
      if (next.robots[i].moves) movers.push_back(i);

    // Stage 0: parents whose non-moving robots may hold their node through the next segment.
    stage_.clear();
    const std::size_t begin = offsets_[offsets_.size() - 2], end = offsets_.back();
    for (std::size_t idx = begin; idx < end; ++idx) {
      const Key& key = keys_[idx];
      const std::uint64_t mask = key[0] & m_.f_bits;
      bool ok = true;
      for (std::size_t i = 0; i < nr && ok; ++i)
        ok = next.robots[i].moves || admissible(m_.graphs[i], next.robots[i], get(key, i), mask);
      if (ok) {
        stage_.keys.push_back(key);
        stage_.parent.push_back(static_cast<std::uint32_t>(idx - begin));
      }
    }
    transient_ = stage_.keys.size();

    current_.clear();
    for (std::size_t j = 0; j < movers.size() && status_ == Status::Running; ++j) {
      const std::size_t i = movers[j];
      const RobotGraph& g = m_.graphs[i];
      const RobotLayer& rl = next.robots[i];
      const bool last = j + 1 == movers.size();
      Buffer& out = last ? current_ : next_;
      out.clear();
      reset_table(stage_.keys.size());
      for (std::size_t s = 0; s < stage_.keys.size() && status_ == Status::Running; ++s) {
        Key key = stage_.keys[s];
        const std::uint64_t mask = key[0] & m_.f_bits;
        const auto& succ = g.succ[static_cast<std::size_t>(get(key, i))];
        const bool free_robot = !rl.g_pending && !(m_.robot_f[i] & ~mask);
        const std::size_t count = free_robot ? 1 : succ.size();
        for (std::size_t c = 0; c < count; ++c) {
          if (!admissible(g, rl, succ[c], mask)) continue;
          put(key, i, succ[c]);
          if (last) emit(out, next, key, stage_.parent[s]);
          else insert(out, key, stage_.parent[s], false);
        }
      }
      if (!last) {
        std::swap(stage_, next_);
        transient_ = stage_.keys.size();
      }
    }
    if (movers.empty()) {  // no robot changes node: only the F update of the new segment
      reset_table(stage_.keys.size());
      for (std::size_t s = 0; s < stage_.keys.size() && status_ == Status::Running; ++s)
        emit(current_, next, stage_.keys[s], stage_.parent[s]);
    }
    transient_ = 0;
  }

  /// Applies the new segment's F satisfaction to a complete tuple and stores it in layer k + 1.
  void emit(Buffer& out, const Layer& layer, Key key, std::uint32_t parent) {
    std::uint64_t sat = layer.active_f;
    for (std::size_t i = 0; i < m_.graphs.size(); ++i) sat &= m_.node_sat[i][static_cast<std::size_t>(get(key, i))];
    key[0] |= sat;
    if (layer.required & ~key[0]) return;
    insert(out, key, parent, true);
  }

  /// The run through state `goal` of the last stored layer, per tick up to the later of T0 and
  /// that layer's tick; after it every robot stays on the label of its last node.
  std::vector<std::vector<StateId>> rebuild(Tick start_tick, std::size_t goal) const {
    const std::size_t nr = m_.graphs.size();
    const std::size_t layers = ticks_.size();
    std::vector<int> at(layers * nr);
    std::size_t idx = goal;
    for (std::size_t k = layers; k-- > 0;) {
      const Key& key = keys_[offsets_[k] + idx];
      for (std::size_t i = 0; i < nr; ++i) at[k * nr + i] = get(key, i);
      idx = parents_[offsets_[k] + idx];
    }
    const Tick end = std::max(m_.settle, ticks_.back());
    std::vector<std::vector<StateId>> paths(nr);
    for (auto& path : paths) path.reserve(static_cast<std::size_t>(end - start_tick + 1));
    for (std::size_t k = 0; k < layers; ++k) {
      const Tick to = k + 1 < layers ? ticks_[k + 1] - 1 : end;
      for (std::size_t i = 0; i < nr; ++i) {
        const StateId s = m_.graphs[i].label[static_cast<std::size_t>(at[k * nr + i])];
        paths[i].insert(paths[i].end(), static_cast<std::size_t>(to - ticks_[k] + 1), s);
      }
    }
    return paths;
  }

  const Model& m_;
  const CentralOptions& options_;
  Clock::time_point deadline_;
  Clock::time_point started_ = Clock::now();
  /// The first report comes a period after the start: a quick search reports nothing.
  Clock::time_point next_progress_ = started_ + std::chrono::duration_cast<Clock::duration>(
                                                    std::chrono::duration<double>(std::max(0.1, options_.progress_every_s)));
  Tick last_tick_;                   ///< latest tick a returned path may cover
  std::deque<Key> keys_;             ///< every stored layer's states, layer after layer
  std::deque<std::uint32_t> parents_;  ///< per stored state: parent's index in the previous layer
  std::vector<std::size_t> offsets_;   ///< layer k is [offsets_[k], offsets_[k + 1])
  std::vector<Tick> ticks_;            ///< per stored layer: its tick
  Buffer current_;                     ///< the layer being built
  Buffer stage_;
  Buffer next_;
  std::vector<std::uint32_t> table_;
  std::uint64_t stored_ = 0;
  std::uint64_t transient_ = 0;  ///< states in the current stage buffers
  std::uint64_t work_ = 0;
  Status status_ = Status::Running;
};

}  // namespace

CentralResult synthesize_central(const CentralProblem& problem, const CentralOptions& options) {
  const auto t0 = Clock::now();
  const auto budget = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
      std::clamp(options.deadline_s, 0.0, 1e9)));
  // A deque because the model points into it and push_back must not move earlier tables.
  std::deque<std::vector<int>> dist_store;
  CentralResult result;
  try {
    const Model model = build_model(problem, dist_store);
    // A run is returned per tick from start_tick to at least T0: longer than max_path_ticks is
    // over budget before anything per tick is allocated.
    const Tick ticks = std::max<Tick>(options.max_path_ticks, 1);
    const Tick last_tick = add_sat(problem.start_tick, ticks - 1);
    if (model.settle > last_tick) {
      result.status = CentralStatus::OutOfMemory;
    } else {
      const auto deadline = t0 + budget;
      switch (model.words) {
        case 1: result = Search<1>(model, options, deadline, last_tick).run(problem); break;
        case 2: result = Search<2>(model, options, deadline, last_tick).run(problem); break;
        default: result = Search<kMaxWords>(model, options, deadline, last_tick).run(problem); break;
      }
    }
  } catch (const std::bad_alloc&) {
    result = CentralResult{};
    result.status = CentralStatus::OutOfMemory;
  }
  result.synthesis_us = std::chrono::duration<double, std::micro>(Clock::now() - t0).count();
  return result;
}

const char* to_string(CentralStatus status) {
  switch (status) {
    case CentralStatus::Found: return "Found";
    case CentralStatus::Infeasible: return "Infeasible";
    case CentralStatus::TimedOut: return "TimedOut";
    case CentralStatus::OutOfMemory: return "OutOfMemory";
  }
  return "?";
}

}  // namespace mitl
