#pragma once
/// \file verdict.hpp
/// Judging missions on a recorded run with the Monitor: what the world reports at the end of a
/// run and what check_trace() recomputes from a trace.
#include <map>
#include <string>
#include <vector>

#include "mitl/model/cell.hpp"
#include "mitl/model/message.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/model/timed_path.hpp"

namespace mitl {

/// Verdict of one mission term under the monitor.
struct TermVerdict {
  std::string term;  ///< the term's text, cells as written in the mission
  bool satisfied = false;
  /// Only for a run cut short (evaluate_missions_so_far()): no continuation of the recorded
  /// ticks is known, and the term's verdict depends on one. `satisfied` is then false.
  bool undecided = false;
  friend bool operator==(const TermVerdict&, const TermVerdict&) = default;
};
struct RobotVerdict {
  bool satisfied = false;  ///< every term satisfied
  /// No term violated but some undecided (a run cut short); `satisfied` is then false.
  bool undecided = false;
  std::vector<TermVerdict> terms;
  friend bool operator==(const RobotVerdict&, const RobotVerdict&) = default;
};

/// The default last tick of a run: the largest window end (in ticks) over the missions of all
/// heavy robots and the online tasks, every task's arrival and the horizon, plus the largest
/// heavy step. Throws InvalidArgument when a mission or task does not analyze.
Tick default_end_tick(const Scenario& scenario);
/// Monitors every heavy robot's mission (robots without one are skipped) on `paths`. Terms are
/// the top-level conjuncts as written; a robot is satisfied when all its terms are. Throws
/// InvalidArgument when a mission does not pass analyze_mission() or a robot has no path (or an
/// empty one). Time and memory are linear in the ticks and the paths' changes, never in
/// robots x ticks.
std::map<std::string, RobotVerdict> evaluate_missions(const Scenario& scenario,
                                                      const std::map<std::string, TimedPath>& paths);

/// evaluate_missions() for a run cut short after the last tick H of `paths` (a journal whose
/// writer died, docs/trace.md "Truncated traces"): a term is decided only when no continuation
/// of the run can change its verdict, i.e. when its window [a, b] (in ticks) is empty or ends at
/// or before H, or when a ≤ H and it is an F already met or a G already failed in [a, H].
/// Every other term is `undecided`. A decided term has the Monitor's verdict on `paths`.
std::map<std::string, RobotVerdict> evaluate_missions_so_far(const Scenario& scenario,
                                                             const std::map<std::string, TimedPath>& paths);

}  // namespace mitl
