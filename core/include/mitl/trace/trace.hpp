#pragma once
/// \file trace.hpp
/// The `mitl-trace/1` JSON format (docs/trace.md, docs/design.md §4): writing it, and checking that a
/// trace obeys its own rules without the scenario file.
#include <string>
#include <vector>

#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/trace/recording.hpp"

namespace mitl {

/// Run metadata: the only non-deterministic part of a trace (wall time, pids, transport...).
/// Stored as a JSON object text so core does not impose its shape.
struct RunInfo {
  std::string json = "{}";
};

/// Serializes scenario + recording + run into the trace JSON text (2-space indent, keys in a
/// fixed order, trailing newline), each path as its changes ({"ticks": N, "changes": [[tick,
/// row, col], ...]}, docs/trace.md). Everything but "run" is a pure function of its inputs.
std::string write_trace(const Scenario& scenario, const Recording& recording, const RunInfo& run);

/// Problems found by check_trace(); empty means the trace obeys its rules.
struct TraceProblems {
  std::vector<std::string> problems;
};

/// Checks a trace text on its own: first everything read_trace() (trace_reader.hpp) reports,
/// one problem per diagnostic ("key: message"), then on the parts that read: moves only to the
/// same or 4-adjacent cells, never onto obstacles for heavy robots, cell changes only at each
/// robot's step boundaries, every collect/deliver/ack event over a link at its tick (recomputed
/// from the map, radii, kinds and metric in the trace), every replan's per-request "outcomes"
/// consistent (one per request with its text, a known reason exactly when rejected, the event's
/// "accepted" true exactly when some outcome is, and the same flags as the robot's ack of that
/// delivery when the trace has it), and the verdict re-evaluated by the monitor from the trace's
/// missions equals the recorded verdict. Both path forms (compact and the old dense one) are
/// accepted. docs/trace.md lists every rule.
TraceProblems check_trace(const std::string& trace_json);

}  // namespace mitl
