#pragma once
/// \file in_memory_bus.hpp
/// The single-process AgentBus: `mitl sim` runs every agent in the world's process through it,
/// and the DDS buses (transport/) run the same world loop (world/lockstep.hpp) over separate
/// processes, which is why both give one trace.
#include <map>
#include <memory>
#include <string>

#include "mitl/runtime/agent.hpp"
#include "mitl/runtime/bus.hpp"

namespace mitl {

/// Calls each agent's step() directly, in roster order.
class InMemoryBus : public AgentBus {
 public:
  explicit InMemoryBus(std::map<std::string, std::unique_ptr<Agent>> agents);
  std::map<std::string, Decision> round(Tick tick, const std::map<std::string, Observation>& observations) override;
  void finish(Tick final_tick) override;

 private:
  std::map<std::string, std::unique_ptr<Agent>> agents_;
};

}  // namespace mitl
