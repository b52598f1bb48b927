// The journal recorder (journal_recorder.hpp).
#include "mitl/world/journal_recorder.hpp"

#include <algorithm>

namespace mitl {

JournalRecorder::JournalRecorder(JournalWriter& writer, JournalPolicy policy) : writer_(writer), policy_(policy) {
  thread_ = std::thread([this] { flusher(); });
}

JournalRecorder::~JournalRecorder() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void JournalRecorder::flusher() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stop_) {
    wake_.wait_for(lock, policy_.interval, [this] { return stop_; });
    if (stop_) break;
    if (!failed_ && writer_.pending() && !writer_.flush(policy_.sync)) failed_ = true;
  }
}

void JournalRecorder::attach(LoopOptions& options) {
  options.on_round = [this](Tick t, const std::map<std::string, Observation>& obs,
                            const std::map<std::string, Decision>& decisions) {
    std::lock_guard<std::mutex> lock(mutex_);
    writer_.round(t, obs, decisions);
  };
}

void JournalRecorder::on_tick(const World& world) {
  const auto& events = world.events();
  const std::span<const TraceEvent> fresh(events.data() + seen_events_, events.size() - seen_events_);
  seen_events_ = events.size();
  // Links change only where a robot moved or was dropped: look at those robots alone.
  if (partners_.size() != world.size()) partners_.assign(world.size(), {});
  std::vector<std::size_t>& touched = touched_;  // reused: a tick must not cost an allocation
  touched.clear();
  for (const auto& [i, c] : world.last_moves()) touched.push_back(i);
  for (const TraceEvent& e : fresh)
    if (e.type == EventKind::Drop) touched.push_back(world.index_of(e.robot));
  if (world.tick() == 1)
    for (std::size_t i = 0; i < world.size(); ++i) touched.push_back(i);  // the links of the start
  bool changed = false;
  static const std::vector<std::size_t> kNone;
  for (const std::size_t i : touched) {
    // World::linked() is sorted, like partners_: the common case (no change) allocates nothing.
    const std::vector<std::size_t>& now = world.live(i) ? world.linked(i) : kNone;
    if (now == partners_[i]) continue;
    changed = true;
    for (const std::size_t j : partners_[i]) std::erase(partners_[j], i);
    for (const std::size_t j : now) {
      auto& p = partners_[j];
      p.insert(std::lower_bound(p.begin(), p.end(), i), i);
    }
    partners_[i] = now;
  }
  if (changed) {
    pairs_.clear();
    for (std::size_t a = 0; a < partners_.size(); ++a)
      for (const std::size_t b : partners_[a])
        if (a < b) pairs_.emplace_back(a, b);
  }
  JournalTick t;
  t.tick = world.tick();
  t.moves = world.last_moves();
  t.events = fresh;
  t.links = changed ? &pairs_ : nullptr;
  const auto& given = world.given();
  t.given = std::span<const GivenTask>(given.data() + seen_given_, given.size() - seen_given_);
  seen_given_ = given.size();
  std::lock_guard<std::mutex> lock(mutex_);
  writer_.tick(t);
  if (policy_.flush_ticks > 0 && t.tick % policy_.flush_ticks == 0 && !failed_ && !writer_.flush(policy_.sync)) failed_ = true;
}

bool JournalRecorder::finish(const World& world, const RunInfo& run) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard<std::mutex> lock(mutex_);
  const bool ok = writer_.finish(world.recording(), run, policy_.sync);
  failed_ = failed_ || !ok;
  return !failed_;
}

bool JournalRecorder::ok() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return !failed_;
}

}  // namespace mitl
