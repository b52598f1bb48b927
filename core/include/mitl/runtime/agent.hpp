#pragma once
/// \file agent.hpp
/// Agents are deterministic state machines (docs/design.md §3): no clock, no threads, no hidden
/// randomness. The same objects run in one process over InMemoryBus and one per OS process
/// over DDS, which is why both runs of a scenario give the same trace.
#include <memory>
#include <string>

#include "mitl/model/message.hpp"

namespace mitl {

/// One robot's controller.
class Agent {
 public:
  virtual ~Agent() = default;
  /// The decision for obs.tick. Observations arrive in tick order, from tick 0; a tick is
  /// skipped only while the previous decision's promise covers it (Decision::quiet_until), and
  /// the agent must then act as if it had received the quiet observations of the skipped ticks.
  virtual Decision step(const Observation& obs) = 0;
  /// Builds ahead of the run what its steps would otherwise build on first use (e.g. the
  /// whole-grid WTS a replan plans on), so that no round waits for it: a robot's process calls
  /// it while discovery runs, `mitl sim` before its clock starts. Changes no decision; calling
  /// it is optional, and calling it again does nothing.
  virtual void prepare() {}
  [[nodiscard]] virtual const std::string& name() const = 0;
};

}  // namespace mitl
