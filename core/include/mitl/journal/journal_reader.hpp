#pragma once
/// \file journal_reader.hpp
/// Reads a run journal (journal_writer.hpp), complete or cut off, back into the run it records:
/// the scenario as run, the recording up to the last tick the file holds, the rounds, and,
/// for a complete journal, the verdict and the "run" object the writer ended with. From that
/// `journal_trace()` writes the run's trace (`mitl trace`).
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/base/diagnostic.hpp"
#include "mitl/base/result.hpp"
#include "mitl/journal/journal_writer.hpp"
#include "mitl/model/message.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/runtime/replay_bus.hpp"
#include "mitl/trace/recording.hpp"
#include "mitl/trace/trace.hpp"

namespace mitl {

/// One closed round as the journal holds it: what a resumed run replays (replay_bus.hpp).
using JournalRound = ReplayRound;

/// A journal read back.
struct Journal {
  JournalHeader header;
  /// The scenario loaded from the journal's text, with the recorded overrides applied.
  Scenario scenario;
  /// Paths over ticks 0 .. ticks-1 and the events up to there; `verdict` is the written one
  /// for a complete journal and evaluate_missions_so_far()'s (with `truncated` set) otherwise.
  Recording recording;
  Tick ticks = 1;                     ///< ticks covered (the paths' length)
  std::vector<JournalRound> rounds;   ///< in tick order
  /// The live tasks the run was given, in order (also inserted into `scenario.tasks`).
  std::vector<GivenTask> given;
  bool complete = false;              ///< `/mitl/end` read: the whole run is there (the file's summary may be cut)
  /// Empty when complete; else where and why the journal stops.
  std::string truncation;
  /// The "run" object: `/mitl/end`'s for a complete journal, else `/mitl/run`'s with
  /// "journal": {"truncated_at_tick": ..., "stopped": ...} added.
  RunInfo run;
};

/// Reads the journal at `path`. Failure (a Diagnostic naming the file and, for a bad record,
/// the channel and the key): not an MCAP file, a damaged record before the end, no
/// `/mitl/run` first, a scenario that no longer loads, a payload that is not what its channel
/// says (bad JSON, a missing or mistyped key, ticks out of order, a robot index off the
/// roster). A journal cut off at its end is not a failure. Never throws.
Result<Journal, Diagnostic> read_journal(const std::string& path);
/// read_journal() of a journal's bytes; `file_name` goes into the diagnostics.
Result<Journal, Diagnostic> read_journal_bytes(std::string_view bytes, const std::string& file_name);

/// The journal a run whose files are in `dir` resumes from: of DIR/run.mcap and
/// DIR/run.prev.mcap the readable one that holds more ticks (a resumed run that died again while
/// it replayed wrote less than it resumed from). Unless it is complete, it is renamed to
/// DIR/run.prev.mcap, so that the resumed run writes DIR/run.mcap anew. Failure: neither
/// reads (the diagnostic of run.mcap's), or the rename fails.
Result<Journal, Diagnostic> journal_to_resume(const std::string& dir);

/// The trace of a journal: write_trace() of its scenario, recording and run. For a complete
/// journal this is the trace the run wrote (trace.json), byte for byte.
std::string journal_trace(const Journal& journal);

}  // namespace mitl
