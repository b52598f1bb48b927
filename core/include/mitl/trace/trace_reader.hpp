#pragma once
/// \file trace_reader.hpp
/// The one reader of the `mitl-trace/1` format (docs/trace.md): check_trace(), `mitl render` and
/// `mitl launch`'s summary all read traces through read_trace(). It reads the structure (every
/// key, every type, every range) and leaves the rules that relate one part of a trace to
/// another (moves, links, outcomes against acks, the verdict) to check_trace().
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/base/diagnostic.hpp"
#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/trace/recording.hpp"
#include "mitl/trace/trace.hpp"

namespace mitl {

/// The longest run a trace may describe, in ticks. A path in the compact form costs a few bytes
/// whatever its length, so without a bound a short file could make every consumer that walks
/// the ticks (the monitor, `mitl render`) allocate without limit. 2^24 ticks is hours of
/// simulated time at any ticks_per_unit in use.
inline constexpr Tick kMaxTraceTicks = Tick{1} << 24;

/// Everything a mitl-trace/1 file holds.
struct TraceFile {
  /// The scenario part: `name`, `ticks_per_unit` (with ticks_per_unit_given), `grid` from "map",
  /// `regions` and `cells` in file order, `metric`, `exchange`, and `robots` in roster order with
  /// kind, sensing_radius, step_ticks (the effective value the trace records), start, and region
  /// and mission (heavy) or hatch and flies (agile). `file` is empty.
  Scenario scenario;
  /// Paths (one per robot, all of the same length), events with every field their type has
  /// (docs/trace.md; a missing "reason" of an accepted outcome reads as RejectReason::None, a
  /// missing "detail" as "", a replan written before outcomes were recorded has none), and the
  /// verdict as recorded (not re-evaluated).
  Recording recording;
  /// The "run" object, re-serialized compactly (key order kept).
  RunInfo run;
};

/// Why a text is not a readable trace: one diagnostic per malformed part, in file order, each
/// with the dotted key path of the part (`robots.R1.path[3]`, `events[12].outcomes[0].reason`;
/// empty for the text as a whole) and a one-sentence message; `file`, `line` and `column` are
/// not set. At most about 1000 are listed, the last then says the rest are not.
struct TraceReadError {
  std::vector<Diagnostic> diagnostics;
};

/// Reads a trace text: the format tag, every top-level key (and no other), the map as a grid,
/// regions inside it, named cells, the metric and exchange names, every robot's fields for its
/// kind, paths in either form of docs/trace.md (the dense `[[row, col], ...]` or the compact
/// `{"ticks": N, "changes": [[tick, row, col], ...]}`), of equal length and at most
/// kMaxTraceTicks ticks, events with the fields of their type and nothing else, a replan's
/// outcomes (each `request` equal to the request at its index, a known `reason`, present when
/// rejected), the verdict's shape, and "run" as an object. Never throws on any input; a text
/// that is not JSON, is nested deeper than a trace can be or breaks any of these rules is a
/// failure listing every problem found.
Result<TraceFile, TraceReadError> read_trace(std::string_view json_text);

}  // namespace mitl
