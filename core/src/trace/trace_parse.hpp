#pragma once
// The reader behind read_trace() that keeps going: it returns what it could read together with
// the diagnostics, and says which parts are whole, so that check_trace() can report every
// structural problem and still check the rules of the parts that did read.
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "json_fields.hpp"
#include "mitl/trace/trace_reader.hpp"

namespace mitl::trace_detail {

/// What parse_trace() could read. Parts that did not read are left at their defaults (a robot
/// keeps its name, an event its index) and flagged.
struct ParsedTrace {
  TraceFile file;
  std::vector<Diagnostic> diagnostics;  ///< empty iff the whole trace read
  bool json_ok = false;     ///< the text is a JSON object; nothing else is set otherwise
  bool grid_ok = false;     ///< "map" read: file.scenario.grid is the trace's
  bool metric_ok = false;   ///< "sensing.metric" read
  bool model_ok = false;    ///< ticks_per_unit, map, regions, cells and every robot read
  std::vector<bool> robot_ok;   ///< per file.scenario.robots entry: spec and path read
  std::vector<bool> event_ok;   ///< per file.recording.events entry: every field read
  std::vector<bool> event_tick_ok;  ///< its tick read (for the context of its diagnostics)
  /// Replans without "outcomes" (written before they were recorded): their outcomes are not
  /// checked, where an empty list for some requests would be a problem.
  std::set<std::size_t> replans_without_outcomes;
  bool verdict_ok = false;  ///< "verdict" is an object
  std::set<std::string> verdict_unreadable;  ///< robots whose verdict entry did not read
  /// "tasks" as written, one entry per task whose at, robot and mission read (those are in
  /// file.scenario.tasks, same order); tasks_ok: the array and every entry read.
  std::vector<Json> tasks;
  bool tasks_ok = false;
};

/// Reads as much of `text` as it can; never throws.
ParsedTrace parse_trace(std::string_view text);

/// Reads "events" (in trace_event_reader.cpp): appends one TraceEvent per array entry, and its
/// flags, to `out`.
void read_events(const Json& events, Fields& f, ParsedTrace& out);

}  // namespace mitl::trace_detail
