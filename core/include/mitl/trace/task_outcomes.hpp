#pragma once
/// \file task_outcomes.hpp
/// What became of a scenario's online tasks in a recorded run (docs/trace.md "Tasks"): the
/// trace writer's `tasks` section, check_trace(), the run summary and `mitl experiment`'s task
/// columns all derive it here, so they cannot disagree.
#include <optional>
#include <string>
#include <vector>

#include "mitl/model/scenario.hpp"
#include "mitl/trace/recording.hpp"

namespace mitl {

/// One request a task produced for another robot.
struct TaskRequestOutcome {
  std::string request;             ///< the formula
  std::optional<Tick> collected;   ///< the first collect event carrying it at or after the task's tick
  std::optional<Tick> delivered;   ///< the first deliver event carrying it at or after the task's tick
};

/// One task of the scenario (scenario.tasks, arrival order).
struct TaskOutcome {
  std::optional<Tick> taken_at;  ///< the tick of its `task` event; nullopt when the run ended first
  std::optional<std::size_t> event;  ///< that event's index in the recording's events
  bool accepted = false;         ///< its own part was taken
  std::vector<TaskRequestOutcome> requests;
  /// The task's formula on the recorded run by the Monitor; nullopt for a truncated recording
  /// or a formula that does not analyze.
  std::optional<bool> holds;
};

/// Per task of `sc`, in order: its `task` event is the first one not matched by an earlier task
/// of the same robot with the same formula at or after its arrival.
[[nodiscard]] std::vector<TaskOutcome> task_outcomes(const Scenario& sc, const Recording& rec);

}  // namespace mitl
