#pragma once
/// \file trace_reader.hpp
/// Reads the recording part of a mitl-trace/1 file back (for `mitl launch`'s summary), through
/// core's read_trace().
#include <string>

#include "mitl/trace/recording.hpp"

namespace mitl::cli {

/// Paths, events (replans with their per-request outcomes, docs/trace.md) and verdict of the
/// trace at `path`; exits 2 naming the file and the first problem when it is not a readable
/// trace.
Recording read_recording(const std::string& path);

}  // namespace mitl::cli
