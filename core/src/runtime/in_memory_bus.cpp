#include "mitl/runtime/in_memory_bus.hpp"

namespace mitl {

InMemoryBus::InMemoryBus(std::map<std::string, std::unique_ptr<Agent>> agents) : agents_(std::move(agents)) {}

std::map<std::string, Decision> InMemoryBus::round(Tick, const std::map<std::string, Observation>& observations) {
  std::map<std::string, Decision> out;
  for (const auto& [name, obs] : observations) {
    auto it = agents_.find(name);
    if (it != agents_.end()) out[name] = it->second->step(obs);
  }
  return out;
}

void InMemoryBus::finish(Tick) {}

}  // namespace mitl
