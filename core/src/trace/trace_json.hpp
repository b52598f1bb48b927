#pragma once
// Parts of the trace writer (trace.cpp) that the journal (core/src/journal) writes in the same
// form: an event as a trace event object, and the verdict object.
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "mitl/formula/verdict.hpp"
#include "mitl/trace/recording.hpp"

namespace mitl::trace_detail {

/// The event as in a trace's "events" array (docs/trace.md).
nlohmann::ordered_json event_to_json(const TraceEvent& e);
/// The trace's "verdict" object; an undecided robot or term has "satisfied": null.
nlohmann::ordered_json verdict_json(const std::map<std::string, RobotVerdict>& verdict);

}  // namespace mitl::trace_detail
