#pragma once
/// \file replay_bus.hpp
/// Resuming a run from its journal (docs/design.md §4, "Resuming"): the world is rebuilt by
/// running the same loop again from tick 0 on the journal's rounds. The world, the loop and
/// the agents are deterministic, so the same scenario, faults and decisions give the same
/// rounds; ReplayBus answers each with its journaled decisions and checks that the loop asks
/// exactly the journaled round (a journal of another scenario or build would diverge). When
/// the journal's rounds are used up it hands the run over to the live bus.
#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "mitl/runtime/bus.hpp"

namespace mitl {

/// One closed round of a journal: what was sent and what came back.
struct ReplayRound {
  Tick tick = 0;
  std::map<std::string, Observation> observations;
  std::map<std::string, Decision> decisions;
  friend bool operator==(const ReplayRound&, const ReplayRound&) = default;
};

/// See file comment.
class ReplayBus final : public AgentBus {
 public:
  /// How the live bus's agents take part in the replayed rounds.
  enum class Agents {
    /// They are fresh (a new process, or all of `mitl sim`'s): every replayed round is also
    /// sent to them, and their decisions must be the journaled ones. That is their catch-up.
    CatchUp,
    /// They already lived through those rounds (running processes that outlived their world):
    /// replayed rounds are answered from the journal alone.
    Skip,
  };

  /// `rounds` in tick order; `live` must outlive this bus.
  ReplayBus(std::vector<ReplayRound> rounds, AgentBus& live, Agents agents);

  /// A replayed round while rounds are left (throws InvalidState with what differs when the
  /// loop asks another round than the journal's, or, with Agents::CatchUp, when an agent
  /// answers otherwise); the live bus's afterwards.
  std::map<std::string, Decision> round(Tick tick, const std::map<std::string, Observation>& observations) override;
  /// Replays with round() until the journal is used up, then lets the live bus drive.
  void drive(Round first, const Advance& advance) override;
  void finish(Tick final_tick) override { live_.finish(final_tick); }
  /// While replaying: the robots of the journaled round at `tick` (so that the loop asks what
  /// the original run's bus had it ask), none at other ticks; then the live bus's.
  [[nodiscard]] std::vector<std::string> due(Tick tick) override;

  /// Rounds replayed so far, and in all.
  [[nodiscard]] std::size_t replayed() const { return next_; }
  [[nodiscard]] std::size_t rounds() const { return rounds_.size(); }
  [[nodiscard]] bool replaying() const { return next_ < rounds_.size(); }

 private:
  std::vector<ReplayRound> rounds_;
  AgentBus& live_;
  Agents agents_;
  std::size_t next_ = 0;
};

}  // namespace mitl
