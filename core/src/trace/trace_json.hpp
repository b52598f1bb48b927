#pragma once
// Parts of the trace writer (trace.cpp) that the journal (core/src/journal) writes in the same
// form: an event as a trace event object, and the verdict object.
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "mitl/formula/verdict.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/trace/recording.hpp"

namespace mitl::trace_detail {

/// The event as in a trace's "events" array (docs/trace.md).
nlohmann::ordered_json event_to_json(const TraceEvent& e);
/// The trace's "verdict" object; an undecided robot or term has "satisfied": null.
nlohmann::ordered_json verdict_json(const std::map<std::string, RobotVerdict>& verdict);
/// The trace's "tasks" array (docs/trace.md "Tasks"), derived from `sc`'s tasks and `rec`'s
/// events and paths; check_trace() derives it again and compares.
nlohmann::ordered_json tasks_json(const Scenario& sc, const Recording& rec);

}  // namespace mitl::trace_detail
