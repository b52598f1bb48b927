#pragma once
/// \file trace_reader.hpp
/// Reads the recording part of a mitl-trace/1 file back (for `mitl launch`'s summary), through
/// core's read_trace().
#include <string>

#include "mitl/model/scenario.hpp"
#include "mitl/trace/recording.hpp"

namespace mitl::cli {

/// Paths, events (replans with their per-request outcomes, docs/trace.md) and verdict of the
/// trace at `path`; exits 2 naming the file and the first problem when it is not a readable
/// trace.
Recording read_recording(const std::string& path);

/// The tasks a run had, its scenario's and those given live (`mitl task`), read from the
/// "tasks" section of the trace at `trace_path`: `sc` with them in place of its own. The trace
/// must be of this scenario (every task of the file is among them). Exits 2 with `what` (e.g.
/// "--tasks-from FILE") leading the message otherwise.
Scenario with_trace_tasks(Scenario sc, const std::string& trace_path, const std::string& what);

}  // namespace mitl::cli
