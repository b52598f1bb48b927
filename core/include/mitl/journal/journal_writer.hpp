#pragma once
/// \file journal_writer.hpp
/// The run journal (docs/design.md §4, "The journal"; docs/trace.md): an MCAP file that the
/// world appends to while the run goes, so that a run killed at any moment leaves on disk
/// everything up to its last flush. It holds
///   - `/mitl/run`     once: the scenario file's text, the overrides and faults, the roster;
///   - `/mitl/ticks`   per flush: every tick advanced since the last one, as the cells that
///                     changed and the trace events recorded (the trace's own JSON form);
///   - `/mitl/round`   per round held: the observations sent and the decisions received;
///   - `/mitl/end`     once, at the end of a run: the verdict and the trace's "run" object;
///   - `/scene` (foxglove.SceneUpdate) and `/log` (foxglove.Log): the map, the term cells, the
///                     robots once per time unit in which they moved, the links, and one log
///                     line per event, so that Foxglove shows a run without a plugin.
/// Messages are JSON (message encoding "json") described by JSON Schemas; log times are
/// simulated time: tick t is t / ticks_per_unit seconds.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "mitl/base/diagnostic.hpp"
#include "mitl/base/result.hpp"
#include "mitl/model/message.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/trace/recording.hpp"
#include "mitl/trace/trace.hpp"

namespace mitl {

namespace mcap {
class McapWriter;
}

/// The journal's format tag, in `/mitl/run`.
inline constexpr const char* kJournalFormat = "mitl-journal/1";

/// What a run starts from, as `/mitl/run` records it: enough to load the same scenario again
/// (journal_reader.hpp) and to say what the run was.
struct JournalHeader {
  std::string writer;          ///< "mitl sim" or "mitl-world"
  std::string scenario_file;   ///< the path the scenario was loaded from (for messages)
  std::string scenario_yaml;   ///< the file's text as loaded
  /// The effective exchange policy and agile strategy (after --exchange / --agile-strategy).
  ExchangeMode exchange = ExchangeMode::Paper;
  AgileStrategy agile_strategy = AgileStrategy::Partition;
  double loss = 0;                        ///< the world's loss fault
  std::uint64_t seed = 1;                 ///< its seed
  std::map<std::string, int> delay;       ///< recipient -> extra ticks
  bool lookahead = true;                  ///< rounds only where something can change
  Tick end_tick = 0;                      ///< the run's last tick
  /// Robot -> tick from which the loop asked it every tick (LoopOptions::lockstep_from).
  std::map<std::string, Tick> lockstep_from;
  /// Robots dropped before tick 0 (their agents never joined), in roster order.
  std::vector<std::string> never_joined;
  /// The run's online tasks when they are not the scenario file's (`mitl sim --tasks-from`):
  /// they replace the file's (with_tasks(), scenario.hpp). nullopt: the file's.
  std::optional<std::vector<TaskSpec>> tasks;
  std::string run_json = "{}";            ///< what the writer knows of "run" at the start
};

/// One advance of the world, for JournalWriter::tick().
struct JournalTick {
  Tick tick = 0;  ///< the world's tick() after the advance (the moves take effect at it)
  /// (roster position, new cell) of every robot whose cell changed at `tick`.
  std::span<const std::pair<std::size_t, Cell>> moves;
  /// The events the advance recorded, in order.
  std::span<const TraceEvent> events;
  /// The link graph at `tick` as (a, b) roster positions with a < b, when it changed at this
  /// tick; nullptr when it did not. Used for the `/scene` links only.
  const std::vector<std::pair<std::size_t, std::size_t>>* links = nullptr;
  /// Live tasks given at `tick - 1` (World::given()), in the order given: a reader inserts them
  /// into the scenario's tasks (insert_task) as the world did.
  std::span<const GivenTask> given;
};

/// Appends a run to a journal file. Nothing reaches the file before flush(): the caller
/// decides when (mitl-world and mitl sim: journal_recorder.hpp). Not thread-safe.
class JournalWriter {
 public:
  /// Creates `path` (truncating it) and writes the header, the schemas, the channels, `/mitl/run`
  /// and the map; `scenario` is the scenario as run (overrides applied). Failure as a
  /// Diagnostic naming the file.
  static Result<std::unique_ptr<JournalWriter>, Diagnostic> create(const std::string& path, const Scenario& scenario,
                                                                  const JournalHeader& header);
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;

  /// Records one advance. Ticks must increase by one from 1.
  void tick(const JournalTick& t);
  /// Records a closed round: the observations sent for `tick` and the decisions received (a
  /// robot without one missed its deadline).
  void round(Tick tick, const std::map<std::string, Observation>& observations,
             const std::map<std::string, Decision>& decisions);
  /// Writes everything recorded so far to the file (write(2); `sync`: also fdatasync(2)).
  /// False once writing failed.
  bool flush(bool sync = false);
  /// Whether something was recorded since the last flush.
  [[nodiscard]] bool pending() const;
  /// Records `/mitl/end` (the verdict of `recording` and `run`) and closes the file.
  bool finish(const Recording& recording, const RunInfo& run, bool sync = false);
  /// The file's path.
  [[nodiscard]] const std::string& path() const;
  /// Bytes in the file and pending.
  [[nodiscard]] std::uint64_t size() const;

 private:
  struct Impl;
  explicit JournalWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace mitl
