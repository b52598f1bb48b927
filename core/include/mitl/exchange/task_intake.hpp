#pragma once
/// \file task_intake.hpp
/// Alg. 1 for a conjunct that arrives while the robot runs (an online task, docs/design.md
/// "Online tasks"): the same split as decompose() (own terms, a promise per meet term, requests
/// for the others), but planned against what the robot already holds and the run it has
/// recorded, from the tick the task arrives, as a delivered request is (replan.hpp).
#include <map>
#include <string>
#include <vector>

#include "mitl/exchange/decompose.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/planning/replan.hpp"

namespace mitl {

/// An online task split for its robot.
struct TaskSplit {
  /// The robot's own part: its own terms and, per meet term, the promise to stay on the
  /// meeting cell (G[a,b] for a G-meet, G[a',b] for an F-meet), in the task's term order.
  std::vector<MissionTerm> own;
  /// Requests for the others from collab terms, by target: sent whatever becomes of `own`.
  std::map<std::string, std::vector<MissionTerm>> requests;
  /// The partners' parts of meet terms, by target (an F-meet's narrowed to [a',b]): sent only
  /// when `own` is accepted, since they meet the robot's promise.
  std::map<std::string, std::vector<MissionTerm>> meet_requests;
};

/// Splits `task` (of robot ctx.robot, analyzed with analyze_task()) at tick ctx.now. An F-meet's
/// a' is the smallest for which ctx.held, the own part so far and the promise can be planned
/// from the recorded past (plan_from_history, feasibility monotone in a'); when none can, the
/// latest candidate, which the update then refuses with its reason. Reads ctx.scenario, robot,
/// wts, now, history, held and limits.
TaskSplit split_task(const Mission& task, const UpdateInput& ctx, ScanMethod method = ScanMethod::Binary);

}  // namespace mitl
