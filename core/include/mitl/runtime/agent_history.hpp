#pragma once
/// \file agent_history.hpp
/// What one robot's agent was sent and answered, in order, and how a fresh agent (a restarted
/// process) is brought to the state of the one it replaces: agents are deterministic state
/// machines whose only input is their observations (docs/design.md §3), so stepping a fresh
/// agent through the same observations rebuilds the same state exactly, and its decisions
/// along the way must be the recorded ones, which is checked.
#include <string>
#include <vector>

#include "mitl/model/message.hpp"
#include "mitl/runtime/agent.hpp"

namespace mitl {

/// One observation sent to an agent and the decision it answered with.
struct AgentStep {
  Observation observation;
  Decision decision;
  friend bool operator==(const AgentStep&, const AgentStep&) = default;
};

/// An agent's steps, in the order they happened.
using AgentHistory = std::vector<AgentStep>;

/// Steps `fresh` through `history`. Returns "" when every decision equals the recorded one;
/// otherwise says at which tick the fresh agent answered differently (it is then in some other
/// state and must not be used). Exceptions from the agent propagate.
std::string catch_up(Agent& fresh, const AgentHistory& history);

}  // namespace mitl
