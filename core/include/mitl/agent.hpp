#pragma once
/// \file agent.hpp
/// Agents are deterministic state machines (docs/design.md §3): no clock, no threads, no hidden
/// randomness. The same objects run in one process over InMemoryBus and one per OS process
/// over DDS, which is why both runs of a scenario give the same trace.
#include <memory>
#include <string>

#include "mitl/message.hpp"
#include "mitl/scenario.hpp"

namespace mitl {

/// One robot's controller.
class Agent {
 public:
  virtual ~Agent() = default;
  /// The decision for obs.tick. Observations arrive for ticks 0, 1, 2, ... in order.
  virtual Decision step(const Observation& obs) = 0;
  [[nodiscard]] virtual const std::string& name() const = 0;
};

/// A scenario as one robot may know it: map, regions, named cells, roster, and only its own
/// mission (everyone else's mission text is erased).
Scenario restrict_to_robot(const Scenario& scenario, const std::string& robot);

/// HeavyAgent or AgileAgent for `robot`, built from restrict_to_robot(scenario, robot).
/// Throws InvalidArgument for an unknown robot.
std::unique_ptr<Agent> make_agent(const Scenario& scenario, const std::string& robot);

}  // namespace mitl
