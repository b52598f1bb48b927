#pragma once
/// \file bus.hpp
/// The ports between the world arbiter and the agents. Core defines them; adapters live
/// outside core: InMemoryBus (one process, calls agents directly) and DdsBus (one OS
/// process per robot). The world logic is the same over both, so both runs give one trace.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "mitl/model/message.hpp"

namespace mitl {

/// World side: one lockstep round.
class AgentBus {
 public:
  virtual ~AgentBus() = default;
  /// Sends every robot in `observations` its observation for tick `tick` and returns the
  /// decisions received for that tick. A robot missing from the result missed its deadline or
  /// was lost; the world then declares it dropped.
  virtual std::map<std::string, Decision> round(Tick tick, const std::map<std::string, Observation>& observations) = 0;

  /// One round to run: the tick and every robot's observation for it.
  struct Round {
    Tick tick = 0;
    std::map<std::string, Observation> observations;
  };
  /// The world's reaction to the decisions of a closed round: the next round, or nullopt when
  /// the run is over.
  using Advance = std::function<std::optional<Round>(const std::map<std::string, Decision>&)>;
  /// Runs rounds from `first` until `advance` returns nullopt: each round's decisions (as
  /// round() returns them) go to `advance`, whose result is the next round. The default is the
  /// round() loop. Adapters may instead call `advance` on the thread that receives the last
  /// decision of a round (never two at once, always in tick order), which saves a thread
  /// hand-off per tick. Exceptions from `advance` propagate to the caller.
  virtual void drive(Round first, const Advance& advance) {
    std::optional<Round> next = std::move(first);
    while (next) next = advance(round(next->tick, next->observations));
  }
  /// A round that was not held but replayed from a journal (a world resumed: replay_bus.hpp),
  /// with the decisions the agents gave then: a bus that catches rejoining agents up with
  /// their history must count it in. The default ignores it.
  virtual void replayed(Tick tick, const std::map<std::string, Observation>& observations,
                        const std::map<std::string, Decision>& decisions) {
    (void)tick;
    (void)observations;
    (void)decisions;
  }
  /// Tells every robot that the run is over (final tick). Called once.
  virtual void finish(Tick final_tick) = 0;
  /// Robots that must be asked at the next round even though they are quiet (e.g. a remote
  /// agent that has heard nothing for a while and would otherwise conclude the world is gone).
  /// Asking a quiet robot changes nothing in the recording: it decides what it promised.
  /// Called by the loop between rounds, on the thread that advances the world, with the tick
  /// whose robots it is choosing (a replay answers with the robots its journal asked then).
  [[nodiscard]] virtual std::vector<std::string> due(Tick tick) {
    (void)tick;
    return {};
  }
};

/// Agent side: the stream of observations for one robot.
class WorldLink {
 public:
  virtual ~WorldLink() = default;
  /// The next observation, or nullopt when the run has ended, the robot was dropped, or the
  /// world disappeared. Blocks (adapters bound the wait).
  virtual std::optional<Observation> next() = 0;
  /// Sends the decision for the observation last returned by next().
  virtual void reply(const Decision& decision) = 0;

  /// An agent's reaction to one observation.
  using Step = std::function<Decision(const Observation&)>;
  /// Runs an agent to the end of its run: step(o) for every observation, in tick order, each
  /// decision sent as soon as step returns; returns how many observations were served. The
  /// default is the next()/reply() loop. Adapters may instead call `step` on the thread that
  /// receives the observation (never two at once), which saves a thread hand-off per tick.
  /// Exceptions from `step` propagate to the caller.
  virtual std::int64_t serve(const Step& step) {
    std::int64_t served = 0;
    while (auto o = next()) {
      reply(step(*o));
      ++served;
    }
    return served;
  }
};

}  // namespace mitl
