#pragma once
/// \file synth.hpp
/// Exact single-robot synthesis for conjunctions of `F[a,b] R@c` and `G[a,b] R@c` terms
/// (replaces the UPPAAL call of the paper).
///
/// Semantics (DESIGN.md §2, wts.hpp): the robot occupies one state per tick; it may leave a
/// state only at step boundaries (ticks that are multiples of the WTS's step_ticks). A term
/// `F` over [lo, hi] (absolute ticks, inclusive) holds when the robot is on `state` at some tick
/// in [lo, hi]; `G` holds when it is on `state` at every tick in [lo, hi]. Ticks before
/// `start_tick` are the past: the planner only constrains ticks >= start_tick (callers drop
/// completed terms and clip terms in progress before calling).
#include <cstdint>
#include <string>
#include <vector>

#include "mitl/cell.hpp"
#include "mitl/result.hpp"
#include "mitl/wts.hpp"

namespace mitl {

enum class TermKind { Eventually, Always };

/// One term in absolute ticks.
struct TimedTerm {
  TermKind kind = TermKind::Eventually;
  StateId state = 0;
  Tick lo = 0;  ///< inclusive, lo <= hi
  Tick hi = 0;  ///< inclusive
};

/// Input of a synthesis call.
struct SynthesisProblem {
  const Wts* wts = nullptr;  ///< the allowed world (e.g. the robot's region only)
  StateId start = 0;         ///< the robot's state at start_tick
  Tick start_tick = 0;
  std::vector<TimedTerm> terms;
};

/// A satisfying run: path[k] is the state at tick start_tick + k, for k = 0 .. until the last
/// term's window has ended (at least one element). After the path ends the robot stays put.
struct Plan {
  Tick start_tick = 0;
  std::vector<StateId> path;
  int moves = 0;  ///< number of transitions taken (not counting idles)
};

/// Why no run exists.
struct Infeasible {
  std::vector<int> conflict;  ///< indices into SynthesisProblem::terms; a minimal conflicting subset
  std::string reason;         ///< one sentence for humans
};

/// Exact synthesis: returns a plan iff a satisfying run exists. Among satisfying runs it
/// prefers ones without wandering (shortest paths between task cells, idling otherwise).
/// Throws InvalidArgument for malformed problems (null wts, unknown states, lo > hi).
Result<Plan, Infeasible> synthesize(const SynthesisProblem& problem);

/// Brute-force oracle for tests: explicit search over (state, tick, satisfied-set). Exact
/// but exponential; same contract as synthesize() except for which plan is returned and
/// that `conflict` lists all terms.
Result<Plan, Infeasible> synthesize_brute_force(const SynthesisProblem& problem);

}  // namespace mitl
