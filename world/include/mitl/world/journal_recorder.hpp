#pragma once
/// \file journal_recorder.hpp
/// Feeds a run to its journal (mitl/journal/journal_writer.hpp) as the lockstep loop goes, and
/// keeps the promise of docs/design.md §4 ("The journal"): whatever a round produced reaches
/// the file (the kernel) within `JournalPolicy::interval`, whether the loop is busy or waits
/// for a stalled agent. A flusher thread does that; the loop's callbacks and the flusher share
/// one mutex, so the journal sees whole ticks and whole rounds only.
#include <chrono>
#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "mitl/journal/journal_writer.hpp"
#include "mitl/world/lockstep.hpp"
#include "mitl/world/world.hpp"

namespace mitl {

/// When the journal is written.
struct JournalPolicy {
  /// The most that recorded data waits before it reaches the kernel (the issue asks 100 ms).
  std::chrono::milliseconds interval{50};
  /// Also fdatasync(2) at every flush (--journal-sync): survives a machine crash, costs a
  /// disk round trip per flush.
  bool sync = false;
  /// Also flush after every this many ticks (0: only by time). Deterministic chunking, for
  /// tests that cut a journal between chunks of a run that takes milliseconds.
  Tick flush_ticks = 0;
};

/// Records one run. Usage: construct with the writer, call attach() on the loop's options,
/// pass on_tick() from the loop's TickCallback, then finish() after run_world().
class JournalRecorder {
 public:
  /// Starts the flusher thread. `writer` must outlive the recorder.
  JournalRecorder(JournalWriter& writer, JournalPolicy policy = {});
  /// Stops the flusher (without finishing the journal: what was flushed stays readable).
  ~JournalRecorder();
  JournalRecorder(const JournalRecorder&) = delete;
  JournalRecorder& operator=(const JournalRecorder&) = delete;

  /// Sets options.on_round to record every round.
  void attach(LoopOptions& options);
  /// Records the advance the world just made (call from the loop's TickCallback).
  void on_tick(const World& world);
  /// Stops the flusher, records the end (the world's verdict and `run`) and closes the file.
  /// False when the journal could not be written, now or at any flush before.
  bool finish(const World& world, const RunInfo& run);
  /// False once a write to the journal failed.
  [[nodiscard]] bool ok() const;

 private:
  void flusher();
  JournalWriter& writer_;
  JournalPolicy policy_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false;
  bool failed_ = false;
  std::thread thread_;
  std::size_t seen_events_ = 0;
  std::size_t seen_given_ = 0;
  // The link graph as the journal last saw it: partners per robot, and the pairs (a < b).
  std::vector<std::vector<std::size_t>> partners_;  // sorted, as World::linked()
  std::vector<std::pair<std::size_t, std::size_t>> pairs_;
  std::vector<std::size_t> touched_;
};

}  // namespace mitl
