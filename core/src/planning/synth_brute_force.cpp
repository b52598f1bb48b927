/// \file synth_brute_force.cpp
/// The test oracle for synthesize(): an explicit search that shares nothing with synth.cpp.
///
/// A search node is (boundary tick b, state s, set of F terms already seen) and means "the
/// robot stands on s at tick b and may start a transition now". Every tick the robot spends
/// on a state, idling or in transit, is checked against every term directly in ticks: an
/// active G on another state kills the branch, an active F on this state is marked done. The
/// future depends only on the node, so visiting each node once is exact. The search goes in
/// increasing tick order until every tick up to the last window end has been checked.
#include <algorithm>
#include <cstdint>
#include <map>
#include <unordered_set>
#include <vector>

#include "mitl/base/error.hpp"
#include "mitl/planning/synth.hpp"

namespace mitl {

Result<Plan, Infeasible> synthesize_brute_force(const SynthesisProblem& problem) {
  if (problem.wts == nullptr) throw InvalidArgument("synthesize_brute_force: null wts");
  const Wts& wts = *problem.wts;
  if (problem.start < 0 || problem.start >= wts.size())
    throw InvalidArgument("synthesize_brute_force: unknown start state");
  std::vector<int> f_bit(problem.terms.size(), -1);
  int f_count = 0;
  int unbounded_f = 0;
  Tick horizon = problem.start_tick;
  for (std::size_t i = 0; i < problem.terms.size(); ++i) {
    const TimedTerm& t = problem.terms[i];
    if (t.state < 0 || t.state >= wts.size()) throw InvalidArgument("synthesize_brute_force: unknown state");
    if (t.lo > t.hi) throw InvalidArgument("synthesize_brute_force: lo > hi");
    if (t.kind == TermKind::Eventually) f_bit[i] = f_count++;
    if (t.hi >= kTickInfinity) unbounded_f += t.kind == TermKind::Eventually ? 1 : 0;
    horizon = std::max(horizon, t.hi >= kTickInfinity ? t.lo : t.hi);
  }
  // Unbounded windows: after every finite bound the robot is free, and each F[a,inf) still
  // open can be met by one more trip of at most |states| steps; a G[a,inf) is checked on the
  // state the run parks on. So searching that much further loses no run.
  const Tick step = wts.step_ticks();
  const bool unbounded = std::any_of(problem.terms.begin(), problem.terms.end(),
                                     [](const TimedTerm& t) { return t.hi >= kTickInfinity; });
  if (unbounded) horizon += static_cast<Tick>(unbounded_f + 1) * (wts.size() + 1) * step;
  // Node keys pack (tick offset, state, seen) into 20 + 24 + 20 bits: the oracle is for small problems.
  if (f_count > 20 || wts.size() >= (1 << 24) || horizon - problem.start_tick >= (Tick{1} << 19))
    throw InvalidArgument("synthesize_brute_force: problem too large for the oracle");
  const std::uint32_t all_done = (std::uint32_t{1} << f_count) - 1;

  // Robot on `s` during ticks [from, to): false if an active G forbids it; marks F terms seen.
  auto occupy = [&](StateId s, Tick from, Tick to, std::uint32_t& seen) {
    for (Tick k = std::max(from, problem.start_tick); k < to && k <= horizon; ++k) {
      for (std::size_t i = 0; i < problem.terms.size(); ++i) {
        const TimedTerm& t = problem.terms[i];
        if (k < t.lo || k > t.hi) continue;
        if (t.kind == TermKind::Always && t.state != s) return false;
        if (t.kind == TermKind::Eventually && t.state == s) seen |= std::uint32_t{1} << f_bit[i];
      }
    }
    return true;
  };

  struct Node {
    Tick tick;
    StateId state;
    std::uint32_t seen;
    int parent;
  };
  const Tick root = problem.start_tick - ((problem.start_tick % step) + step) % step;
  std::vector<Node> nodes;
  std::unordered_set<std::uint64_t> visited;  // (tick - start_tick, state, seen) packed
  std::map<Tick, std::vector<int>> frontier;  // tick -> node ids, processed in tick order
  auto add = [&](Tick tick, StateId s, std::uint32_t seen, int parent) {
    const auto packed = (static_cast<std::uint64_t>(tick - root) << 44) |
                        (static_cast<std::uint64_t>(s) << 20) | seen;
    if (!visited.insert(packed).second) return;
    nodes.push_back({tick, s, seen, parent});
    frontier[tick].push_back(static_cast<int>(nodes.size()) - 1);
  };

  // The robot has stood on the start since the last boundary at or before start_tick, and
  // may arrive elsewhere at any later boundary: the root is that boundary, with nothing
  // before start_tick checked (it is the past).
  nodes.push_back({root, problem.start, 0, -1});
  frontier[root].push_back(0);

  int goal = -1;
  while (!frontier.empty() && goal < 0) {
    auto bucket = frontier.begin();
    const Tick tick = bucket->first;
    const std::vector<int> ids = std::move(bucket->second);
    frontier.erase(bucket);
    for (int id : ids) {
      const Node node = nodes[static_cast<std::size_t>(id)];
      if (tick > horizon) {
        // Parked on node.state from here on: every unbounded G must be on it.
        const bool parked_ok = std::all_of(problem.terms.begin(), problem.terms.end(), [&](const TimedTerm& t) {
          return t.kind != TermKind::Always || t.hi < kTickInfinity || t.state == node.state;
        });
        if (node.seen == all_done && parked_ok) {
          goal = id;
          break;
        }
        continue;
      }
      std::uint32_t seen = node.seen;
      if (occupy(node.state, tick, tick + step, seen)) add(tick + step, node.state, seen, id);
      for (const Transition& tr : wts.out(node.state)) {
        seen = node.seen;
        const Tick arrive = tick + static_cast<Tick>(tr.steps) * step;
        if (occupy(node.state, tick, arrive, seen)) add(arrive, tr.to, seen, id);
      }
    }
  }

  if (goal < 0) {
    Infeasible why;
    for (std::size_t i = 0; i < problem.terms.size(); ++i) why.conflict.push_back(static_cast<int>(i));
    why.reason = "no run satisfies all terms (exhaustive search)";
    return Result<Plan, Infeasible>::failure(std::move(why));
  }

  // Node chain back to the root; the robot is on node i's state from its tick to the next's.
  std::vector<int> chain;
  for (int id = goal; id >= 0; id = nodes[static_cast<std::size_t>(id)].parent) chain.push_back(id);
  Plan plan;
  plan.start_tick = problem.start_tick;
  for (std::size_t k = chain.size(); k-- > 1;) {
    const Node& here = nodes[static_cast<std::size_t>(chain[k])];
    const Node& next = nodes[static_cast<std::size_t>(chain[k - 1])];
    for (Tick t = std::max(here.tick, problem.start_tick); t < next.tick && t <= horizon; ++t)
      plan.path.push_back(here.state);
  }
  if (plan.path.empty()) plan.path.push_back(problem.start);
  for (std::size_t k = 1; k < plan.path.size(); ++k)
    if (plan.path[k] != plan.path[k - 1]) ++plan.moves;
  return plan;
}

}  // namespace mitl
