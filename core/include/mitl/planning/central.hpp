#pragma once
/// \file central.hpp
/// Centralized baseline (Remark III-C.1 of the paper): exact joint synthesis for all robots over
/// the product WTS. Complete but exponential in the number of robots; it exists so the
/// decentralized method has something to be compared with.
///
/// Semantics (docs/design.md §2, wts.hpp): integer ticks; robot i has its own Wts and may begin a
/// transition only at ticks that are multiples of its step_ticks (and >= start_tick); a
/// transition of w steps begun at boundary t puts the robot on its target at t + w*step_ticks and
/// on its origin until then; idling is always allowed. A JointTerm is `F` or `G` over the
/// absolute ticks [lo, hi] (inclusive) of a conjunction of atoms "robot r is on state s":
/// `F` holds iff at some tick in [lo, hi] all atoms hold at once, `G` iff all atoms hold at every
/// tick in [lo, hi]. hi >= kTickInfinity (cell.hpp) makes the window unbounded, [lo, inf):
/// docs/design.md §2, a finite run ends parked on its last states forever, so `G[lo,inf)` holds iff
/// the atoms hold from lo on and the robots park on them, `F[lo,inf)` iff they hold together at
/// some tick >= lo (parking there counts). The mission is the conjunction of all terms. Only
/// ticks >= start_tick are constrained: a window is clipped to start at start_tick, and a term
/// whose window ended before start_tick imposes nothing.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/planning/synth.hpp"
#include "mitl/model/wts.hpp"

namespace mitl {

/// "Robot `robot` (index into CentralProblem::robots) is on state `state` of its own Wts."
struct JointAtom {
  int robot = 0;
  StateId state = 0;
};

/// F or G over absolute ticks [lo, hi] of the conjunction of `atoms` (true when empty).
struct JointTerm {
  TermKind kind = TermKind::Eventually;
  Tick lo = 0;  ///< inclusive, lo <= hi, lo < kTickInfinity
  Tick hi = 0;  ///< inclusive; >= kTickInfinity: unbounded
  std::vector<JointAtom> atoms;
};

/// One robot of the joint problem. `wts` must outlive the synthesize_central() call.
struct CentralRobot {
  std::string name;
  const Wts* wts = nullptr;
  StateId start = 0;  ///< at rest on this state at start_tick
};

/// Input of a centralized synthesis call.
struct CentralProblem {
  std::vector<CentralRobot> robots;
  std::vector<JointTerm> terms;
  Tick start_tick = 0;  ///< >= 0
};

/// Resource limits; all are explicit so benchmarks can tell "too big" from "infeasible".
struct CentralOptions {
  double deadline_s = 60;                 ///< wall-clock budget (steady clock)
  std::size_t max_states = 50'000'000;    ///< joint states stored over all layers
  /// Longest run returned, in ticks (CentralResult::paths is per tick, as is the search's
  /// layer list at worst): a problem whose windows end (or, unbounded, begin) later than
  /// start_tick + max_path_ticks - 1, or whose unbounded F terms are only met later, is
  /// OutOfMemory. The same default as SynthesisLimits::max_path_ticks.
  Tick max_path_ticks = Tick{1} << 24;
  /// Called about every `progress_every` of wall time while the search runs, with the joint
  /// states stored so far and the seconds elapsed (from the search's thread; may be empty).
  std::function<void(std::uint64_t states, double seconds)> progress;
  double progress_every_s = 5;
};

enum class CentralStatus {
  Found,       ///< a satisfying joint run exists; `paths` holds one
  Infeasible,  ///< proved: no joint run satisfies every term
  TimedOut,    ///< the deadline passed before the search finished
  OutOfMemory  ///< more than max_states joint states would be stored, a run would be longer
               ///< than max_path_ticks, a robot's WTS with its multi-step transitions unrolled
               ///< would exceed 2^24 nodes, or allocation failed
};

/// Outcome of synthesize_central().
struct CentralResult {
  CentralStatus status = CentralStatus::Infeasible;
  /// Found only: paths[i][k] is robot i's state at tick start_tick + k, for k = 0 .. E -
  /// start_tick (at least one element, the same for every robot). E is the settling tick T0,
  /// the latest of start_tick, every finite window end and every unbounded window start, or a
  /// later step boundary when an unbounded F is only met later. After E every robot stays put
  /// forever (a robot still in transit at E is shown on its origin: it idles instead), and the
  /// unbounded terms hold on that parked tail. Without unbounded windows E is the end of the
  /// last window.
  std::vector<std::vector<StateId>> paths;
  std::uint64_t states_explored = 0;  ///< distinct joint states stored over all layers
  double synthesis_us = 0;            ///< wall time of the call
};

/// Exact joint synthesis: status Found iff a satisfying joint run exists (unless a resource
/// limit stops the search first, which is reported as TimedOut / OutOfMemory, never as
/// Infeasible). Unbounded windows are exact too: the search stops at a finite horizon past T0
/// that provably loses no satisfying run (central.cpp), so every call ends. Throws
/// InvalidArgument for malformed problems: null wts, unknown start or atom states, atom robot
/// out of range, lo > hi, lo >= kTickInfinity, start_tick outside [0, kTickInfinity), more
/// than 64 F terms, or a joint state that does not pack into 256 bits.
CentralResult synthesize_central(const CentralProblem& problem, const CentralOptions& options);

/// "Found", "Infeasible", "TimedOut", "OutOfMemory".
const char* to_string(CentralStatus status);

}  // namespace mitl
