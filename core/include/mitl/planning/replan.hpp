#pragma once
/// \file replan.hpp
/// The update rule of Sec. IV-4, judged on the whole window (docs/design.md §1, step 4).
///
/// A robot replanning at tick `now` knows its own recorded run: the cell it observed itself
/// on at every tick before `now`. A term whose window began before `now` is judged on that
/// past first:
///   - G[a,b] c holds only if the robot stood on c at every tick of [a, now); then it must
///     stay through b (the planner gets G[now, b] c). Otherwise it is lost.
///   - F[a,b] c already met at some tick of [a, now) is credited and adds no obligation;
///     otherwise only [now, b] remains, and a window that has ended unmet is lost.
/// A request is accepted only if every one of its terms, past and future, will hold: the
/// plan for the future comes from synthesize() starting at `now` from the current cell (the
/// move in progress included), and the recorded past followed by that plan is checked by the
/// Monitor against every term with its original window before anything is accepted. Because
/// the running plan, continued, is always a candidate for the terms it already satisfies,
/// replanning those terms alone never fails and never settles later (see synth.hpp).
#include <optional>
#include <string>
#include <vector>

#include "mitl/model/timed_path.hpp"
#include "mitl/model/cell.hpp"
#include "mitl/model/message.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/planning/synth.hpp"
#include "mitl/model/wts.hpp"

namespace mitl {

/// Where a term stands at tick `now` against the recorded past.
enum class PastStatus {
  Open,  ///< still to be met (wholly or from `now` on)
  Met,   ///< already met for good: an F visited inside its window, or a G whose window is over
  Lost,  ///< can no longer hold: a G left inside its window, or an F whose window ended unmet
};

/// Judges an own term (one atom) at tick `now`; history[k] is the robot's cell at tick k, for
/// k < now at least (later entries are ignored). Throws InvalidArgument when history is
/// shorter than `now`.
PastStatus judge_past(const MissionTerm& term, const TimedPath& history, Tick now);

/// Why a set of terms cannot be planned from `now`.
struct PlanRefusal {
  RejectReason reason = RejectReason::Conflict;  ///< Past, Conflict or Budget
  std::vector<int> terms;  ///< Past: the lost terms; Conflict: a minimal conflicting subset
  std::string detail;      ///< one sentence for humans
};

/// A run that continues the recorded past.
struct PlanFromNow {
  TimedPath path;          ///< path[k] is the cell at tick now + k; path[0] is the current cell
  bool earliest = true;    ///< Plan::earliest of the synthesis
};

/// Plans `terms` (own terms of `robot`, original windows) from tick `now` on `wts`, where the
/// robot stands on history[now]; history holds ticks 0..now. Terms are judged on the past
/// first (any Lost term refuses with Past), the open ones synthesized, and the past followed
/// by the plan checked by the Monitor against every term not already lost. Never throws for a
/// well-formed input; throws InvalidArgument when history does not reach `now` or its last
/// cell is not a state of `wts`.
Result<PlanFromNow, PlanRefusal> plan_from_history(const Scenario& scenario, const std::string& robot,
                                                   const Wts& wts, const TimedPath& history, Tick now,
                                                   const std::vector<MissionTerm>& terms,
                                                   const SynthesisLimits& limits = {});

/// Whether the run `cells` (cells[k] at tick k, parked after its end) satisfies every term,
/// checked by the Monitor on the terms as formulas (time units, scenario.ticks_per_unit).
bool run_satisfies(const Scenario& scenario, const std::string& robot, const std::vector<Cell>& cells,
                   const std::vector<MissionTerm>& terms);
/// The same for a run held as its changes; costs time in the terms' windows and the changes,
/// not in the run's length.
bool run_satisfies(const Scenario& scenario, const std::string& robot, const TimedPath& run,
                   const std::vector<MissionTerm>& terms);

/// Input of one update (a delivery at tick `now`).
struct UpdateInput {
  const Scenario* scenario = nullptr;
  std::string robot;
  const Wts* wts = nullptr;             ///< where the new run may go (the whole free grid)
  Tick now = 0;
  const TimedPath* history = nullptr;  ///< ticks 0..now
  std::vector<MissionTerm> held;        ///< the obligations the running run satisfies
  /// The delivered requests in delivery order, each parsed into own terms of `robot`; an
  /// entry with a value in `refused` instead is not planned at all.
  std::vector<std::vector<MissionTerm>> offered;
  std::vector<std::optional<RequestOutcome>> refused;  ///< same size as offered
  SynthesisLimits limits;
};

/// What the update decided.
struct UpdateResult {
  std::vector<RequestOutcome> outcomes;  ///< one per offered request
  /// The obligations from now on: the held ones not lost, plus every accepted request's terms.
  std::vector<MissionTerm> obligations;
  /// The new run when some request was accepted (verified by the Monitor); nullopt: keep the
  /// running run.
  std::optional<PlanFromNow> plan;
};

/// All offered requests at once first; if that fails, greedily in delivery order, so one
/// impossible request does not sink the others. Each refusal names its reason.
UpdateResult update_plan(const UpdateInput& in);

}  // namespace mitl
