#include "mitl/runtime/agent_history.hpp"

namespace mitl {

std::string catch_up(Agent& fresh, const AgentHistory& history) {
  for (const AgentStep& s : history) {
    const Decision d = fresh.step(s.observation);
    if (d != s.decision)
      return "at tick " + std::to_string(s.observation.tick) + " the restarted agent decided otherwise than the one it replaces";
  }
  return "";
}

}  // namespace mitl
