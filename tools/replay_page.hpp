#pragma once
/// \file replay_page.hpp
/// The page `mitl replay` writes: one self-contained HTML file (no network; opens from disk)
/// that plays a trace back on a <canvas>. Everything that needs the semantics is decided here,
/// in C++, and embedded as data: when each mission term is decided (term_timeline.hpp, the
/// Monitor), which robots are linked over which ticks (the world's link predicate through
/// LinkIndex), which message events are first copies rather than retries. The page's script
/// only looks values up by tick; it never evaluates a formula or a link.
///
/// The data is one JSON object (docs/design.md §3, "replay_page"): the scenario part of the
/// trace, each robot's path as its changes (flat [tick, row, col, ...]), the links as
/// intervals, the events in a compact positional form and one entry per mission term with its
/// verdict and decision tick; with online tasks also `tasks` (docs/replay.md "Online tasks"):
/// per task its task event's tick and outcome, its terms' cells and decision ticks, and per
/// request it made the ticks it was collected and delivered (as the trace's "tasks" section
/// derives them), its carriers and the recipient's answer. A trace without tasks has no
/// `tasks` key. Its size follows the trace's compact encoding, never robots x ticks; the page
/// expands positions per tick in the browser.
#include <string>

#include "mitl/base/result.hpp"
#include "mitl/trace/trace_reader.hpp"

namespace mitl::cli {

/// The JSON data of the page for `trace` (as read_trace() gave it). Fails, with the dotted key
/// of the part and no file name, when the trace holds what a replay cannot show although the
/// reader accepted it: a named cell, a start or a path cell off the map (`cells.NAME`,
/// `robots.R.start`, `robots.R.path`), a mission that does not analyze against the trace's
/// scenario (`robots.R.mission`, the analyzer's message), a task's formula that does not
/// (`tasks[i].mission`). Deterministic: the same trace gives
/// the same bytes.
Result<std::string> replay_data(const TraceFile& trace);

/// The whole page: the embedded HTML, CSS and script (tools/replay/) with replay_data() in a
/// `<script type="application/json" id="replay-data">` element, every `<` in it written as
/// `\u003c` so no `</script>` can end it early. Fails as replay_data() does. Deterministic.
Result<std::string> replay_page(const TraceFile& trace);

}  // namespace mitl::cli
