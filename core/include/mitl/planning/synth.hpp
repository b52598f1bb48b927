#pragma once
/// \file synth.hpp
/// Exact single-robot synthesis for conjunctions of `F[a,b] R@c` and `G[a,b] R@c` terms
/// (replaces the UPPAAL call of the paper).
///
/// Semantics (docs/design.md §2, wts.hpp): the robot occupies one state per tick; it may leave a
/// state only at step boundaries (ticks that are multiples of the WTS's step_ticks). A term
/// `F` over [lo, hi] (absolute ticks, inclusive) holds when the robot is on `state` at some tick
/// in [lo, hi]; `G` holds when it is on `state` at every tick in [lo, hi]. Ticks before
/// `start_tick` are the past: the planner only constrains ticks >= start_tick (callers judge
/// the part of a window before start_tick against the recorded run, see replan.hpp).
#include <cstddef>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/base/result.hpp"
#include "mitl/model/wts.hpp"

namespace mitl {

enum class TermKind { Eventually, Always };

/// One term in absolute ticks.
struct TimedTerm {
  TermKind kind = TermKind::Eventually;
  StateId state = 0;
  Tick lo = 0;  ///< inclusive, lo <= hi
  Tick hi = 0;  ///< inclusive
};

/// How much work synthesize() may do before it gives up with an honest "unknown"
/// (Infeasible::out_of_budget). The defaults keep every call well under a second.
struct SynthesisLimits {
  /// The exact dynamic program is exponential in the F terms left after simplification; above
  /// this many only the anytime search runs (<= 20: the DP keys are 64-bit masks).
  int max_exact_eventually = 20;
  /// Partial runs the exact DP may keep before it gives up.
  std::size_t max_labels = std::size_t{1} << 22;
  /// Nodes the anytime depth-first search may expand (beyond the exact limits, or when the DP
  /// gave up).
  long anytime_nodes = long{1} << 18;
  /// Longest per-tick plan, in ticks (a plan is stored per tick).
  Tick max_path_ticks = Tick{1} << 24;
};

/// Input of a synthesis call.
struct SynthesisProblem {
  SynthesisProblem() = default;
  /// The usual four fields; `earliest` and `limits` keep their defaults.
  SynthesisProblem(const Wts* w, StateId s, Tick t, std::vector<TimedTerm> ts)
      : wts(w), start(s), start_tick(t), terms(std::move(ts)) {}

  const Wts* wts = nullptr;  ///< the allowed world (e.g. the robot's region only)
  StateId start = 0;         ///< the robot's state at start_tick
  /// The first tick of the plan. It may lie inside a step: the robot has stood on `start`
  /// since the last step boundary <= start_tick and may arrive elsewhere at the next boundary
  /// (the world lets a move land at every boundary after start_tick), so the run the robot
  /// was following is always a candidate.
  Tick start_tick = 0;
  std::vector<TimedTerm> terms;
  /// true: among satisfying runs return one that settles the last term earliest (the F terms'
  /// first visits and the G terms' ends, in steps); false: any satisfying run (cheaper: for
  /// feasibility checks).
  bool earliest = true;
  SynthesisLimits limits;
};

/// A satisfying run: path[k] is the state at tick start_tick + k, for k = 0 .. until the last
/// term's window has ended (at least one element). After the path ends the robot stays put.
/// Terms with an infinite end (hi == kTickInfinity) are met by the path and that parked tail.
struct Plan {
  Tick start_tick = 0;
  std::vector<StateId> path;
  int moves = 0;  ///< number of transitions taken (not counting idles)
  /// true when the run is proven to settle its last term at the earliest step possible; false
  /// when the anytime search found it (beyond the exact limits), which claims only validity.
  bool earliest = true;
};

/// Why no run was returned.
struct Infeasible {
  std::vector<int> conflict;  ///< indices into SynthesisProblem::terms; a minimal conflicting subset
  std::string reason;         ///< one sentence for humans
  /// true: the planner ran out of budget (SynthesisLimits) before deciding; nothing is known
  /// about feasibility and `conflict` is empty.
  bool out_of_budget = false;
};

/// Exact synthesis within SynthesisLimits: returns a plan iff a satisfying run exists, or an
/// out_of_budget failure when the limits are reached first (never an exception for a
/// well-formed problem, however large). Beyond the exact limits an anytime search is tried
/// and any run it finds is checked against every term before it is returned. Among satisfying
/// runs it prefers ones without wandering (shortest paths between task cells, idling otherwise).
/// Throws InvalidArgument for malformed problems (null wts, unknown states, lo > hi).
Result<Plan, Infeasible> synthesize(const SynthesisProblem& problem);

/// Brute-force oracle for tests: explicit search over (state, tick, satisfied-set). Exact
/// but exponential; same contract as synthesize() except for which plan is returned, that
/// `conflict` lists all terms, and that it throws InvalidArgument for problems too large for it.
Result<Plan, Infeasible> synthesize_brute_force(const SynthesisProblem& problem);

}  // namespace mitl
