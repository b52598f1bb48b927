#pragma once
/// \file lockstep.hpp
/// The lockstep loop shared by `mitl sim` (InMemoryBus, one process) and `mitl-world` (a DDS
/// bus, one process per robot). Because the loop and the agents are the same, both produce the
/// same recording. It sees agents only through AgentBus, so world/ does not depend on agents/.
#include <functional>

#include "mitl/runtime/bus.hpp"
#include "mitl/world/world.hpp"

namespace mitl {

/// Called after every tick (e.g. live progress); may be empty. It runs on whichever thread the
/// bus advances the world on (AgentBus::drive), one call at a time.
using TickCallback = std::function<void(const World&)>;

/// Runs the lockstep loop until world.finished(), then tells the bus and evaluates the verdict.
void run_world(World& world, AgentBus& bus, const TickCallback& on_tick = {});

/// The scenario with its exchange mode replaced.
Scenario with_exchange(Scenario scenario, ExchangeMode mode);

}  // namespace mitl
