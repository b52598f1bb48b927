#include "mitl/runtime/in_memory_bus.hpp"

#include "mitl/base/error.hpp"

namespace mitl {

InMemoryBus::InMemoryBus(std::map<std::string, std::unique_ptr<Agent>> agents) : agents_(std::move(agents)) {}

std::map<std::string, Decision> InMemoryBus::round(Tick, const std::map<std::string, Observation>& observations) {
  std::map<std::string, Decision> out;
  for (const auto& [name, obs] : observations) {
    auto it = agents_.find(name);
    if (it == agents_.end()) continue;
    Decision d = it->second->step(obs);
    if (make_) history_[name].push_back(AgentStep{obs, d});
    out[name] = std::move(d);
  }
  return out;
}

void InMemoryBus::finish(Tick) {}

void InMemoryBus::enable_restarts(AgentFactory make) { make_ = std::move(make); }

std::string InMemoryBus::restart(const std::string& robot) {
  if (!make_) throw InvalidState("InMemoryBus::restart without enable_restarts()");
  auto it = agents_.find(robot);
  if (it == agents_.end()) throw InvalidArgument("InMemoryBus::restart: no agent for " + robot);
  std::unique_ptr<Agent> fresh = make_(robot);
  const std::string problem = catch_up(*fresh, history_[robot]);
  if (problem.empty()) it->second = std::move(fresh);
  return problem;
}

const AgentHistory& InMemoryBus::history(const std::string& robot) const {
  static const AgentHistory kNone;
  auto it = history_.find(robot);
  return it == history_.end() ? kNone : it->second;
}

}  // namespace mitl
