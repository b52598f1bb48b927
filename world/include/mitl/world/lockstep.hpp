#pragma once
/// \file lockstep.hpp
/// The lockstep loop shared by `mitl sim` (InMemoryBus, one process) and `mitl-world` (a DDS
/// bus, one process per robot). Because the loop and the agents are the same, both produce the
/// same recording. It sees agents only through AgentBus, so world/ does not depend on agents/.
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "mitl/runtime/bus.hpp"
#include "mitl/world/world.hpp"

namespace mitl {

/// Called after every tick (e.g. live progress); may be empty. It runs on whichever thread the
/// bus advances the world on (AgentBus::drive), one call at a time.
using TickCallback = std::function<void(const World&)>;

/// Whether the loop takes the agents' promises (Decision::quiet_until, docs/design.md §3.6).
enum class Lookahead {
  On,   ///< a round only at ticks where some robot is not quiet or has no promise left
  Off,  ///< a round at every tick for every robot (the plain lockstep; same trace)
};

/// Called for every closed round, before its decisions are applied: the tick, the observations
/// sent and the decisions received (a robot asked but missing missed its deadline). Runs on
/// the thread that advances the world, like TickCallback.
using RoundCallback = std::function<void(Tick, const std::map<std::string, Observation>&,
                                         const std::map<std::string, Decision>&)>;

/// How the loop asks the agents.
struct LoopOptions {
  Lookahead lookahead = Lookahead::On;
  /// Robot -> tick from which its promises are not taken: it is asked every tick from then on.
  /// For a robot a fault will hit at that tick (a killed or stopped process): its promises must
  /// not move it on after it is gone, and its loss is noticed as in the plain lockstep run.
  std::map<std::string, Tick> lockstep_from;
  /// Sees every round (e.g. the journal, journal_recorder.hpp); may be empty.
  RoundCallback on_round;
  /// Called once per tick, before the loop decides whom to ask: where live tasks enter
  /// (World::give_task). A robot given one is asked at that tick. May be empty.
  std::function<void(World&)> give_tasks;
};

/// What the loop did, for the trace's "run" object.
struct LoopStats {
  std::int64_t rounds = 0;         ///< rounds held (ticks at which some agent was asked)
  std::int64_t agent_steps = 0;    ///< observations sent, over all rounds
  std::int64_t ticks = 0;          ///< ticks advanced
  std::map<std::string, std::int64_t> asked;  ///< observations sent, per robot
};

/// Runs the loop until world.finished(), then tells the bus and evaluates the verdict. With
/// Lookahead::On a robot is asked only when its observation would differ from what it was
/// promised on (or when the bus says it is due, AgentBus::due()); the others' promised
/// decisions are applied as if they had been sent. The recording is the same either way.
LoopStats run_world(World& world, AgentBus& bus, const TickCallback& on_tick = {}, const LoopOptions& options = {});
/// run_world with only the lookahead mode set.
LoopStats run_world(World& world, AgentBus& bus, const TickCallback& on_tick, Lookahead lookahead);

/// The scenario with its exchange mode replaced.
Scenario with_exchange(Scenario scenario, ExchangeMode mode);

}  // namespace mitl
