#pragma once
/// \file term_timeline.hpp
/// When the Monitor's verdict on a mission term becomes fixed along a recorded run: the tick
/// from which no continuation of the run can change it. `mitl replay` shows a term "pending"
/// before that tick and satisfied / violated from it on; the final answer is always the
/// Monitor's own `holds(term, 0)`.
///
/// For a term `F[a,b] ψ` or `G[a,b] ψ` with ψ free of temporal operators (every mission term,
/// docs/formula.md) the decision follows from ψ's signal as the Monitor computes it, H being
/// the run's last tick (Monitor::horizon()):
///   F: satisfied at the first tick of [a, b] where ψ holds; violated at b when it never does.
///   G: violated at the first tick of [a, b] where ψ fails; satisfied at b when it never does.
///   An empty window (a > b) is decided at tick 0 (F false, G true).
///   A window that reaches past H (b > H, `[a,inf)` included) is judged on the run's constant
///   tail (docs/design.md §2), so what is still open at H is decided at H, the end of the run.
#include <map>
#include <string>
#include <vector>

#include "mitl/formula/formula.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/model/cell.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/model/timed_path.hpp"

namespace mitl {

/// What a term is at some tick of the run.
enum class TermStatus { Pending, Satisfied, Violated };

/// "pending", "satisfied" or "violated".
const char* to_string(TermStatus s);

/// A term's verdict and the tick it is decided at.
struct TermTimeline {
  std::string term;         ///< the term's text (as written, for mission_timelines())
  bool satisfied = false;   ///< the Monitor's verdict at tick 0, `holds(term, 0)`
  Tick decided_at = 0;      ///< in [0, monitor.horizon()]: first tick at which it is decided
  /// Pending before decided_at, the verdict from it on.
  [[nodiscard]] TermStatus status_at(Tick t) const {
    return t < decided_at ? TermStatus::Pending : satisfied ? TermStatus::Satisfied : TermStatus::Violated;
  }
  friend bool operator==(const TermTimeline&, const TermTimeline&) = default;
};

/// The timeline of `term` (`F I ψ` or `G I ψ`, ψ without temporal operators, cells resolved)
/// on the monitor's run, with bounds converted by `ticks_per_unit` (the monitor's). `term` of
/// the result is to_string(term). Throws InvalidArgument when the term has another shape, or
/// on whatever Monitor::signal() rejects (unresolved cell, unknown robot, bound off the tick
/// grid); throws InvalidState if the decision disagrees with Monitor::holds() (a bug).
/// Time O(H), like one Monitor::signal().
TermTimeline term_timeline(const Monitor& monitor, const Formula& term, int ticks_per_unit);

/// One timeline per top-level term of every heavy robot's mission, in mission order, robots
/// without a mission skipped, on `paths` — the counterpart of evaluate_missions() (verdict.hpp):
/// the same robots, term texts and verdicts. Throws InvalidArgument as evaluate_missions() does
/// (a mission that does not pass analyze_mission(), a robot without a path).
std::map<std::string, std::vector<TermTimeline>> mission_timelines(const Scenario& scenario,
                                                                   const std::map<std::string, TimedPath>& paths);

}  // namespace mitl
