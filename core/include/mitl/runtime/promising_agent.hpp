#pragma once
/// \file promising_agent.hpp
/// The part of lookahead (docs/design.md §3) every promising agent shares: stepping through
/// the quiet ticks the world skipped, then acting, then promising.
#include <string>
#include <vector>

#include "mitl/runtime/agent.hpp"

namespace mitl {

/// An Agent whose decisions carry promises (Decision::quiet_until). Subclasses say what one
/// tick does (act) and what they can promise after it (promise); step() keeps the contract of
/// Agent::step for skipped ticks.
class PromisingAgent : public Agent {
 public:
  /// Acts on the quiet observations of the ticks skipped since the last call (their cells are
  /// the ones this agent chose, their links those of the last observation, their inboxes
  /// empty), then on `obs`, and adds the promise. Throws InvalidState when a skipped tick's
  /// decision sends or reports something: the world skipped a tick it had not been promised.
  Decision step(const Observation& obs) final;

 protected:
  /// One tick of the agent's behaviour, without a promise.
  virtual Decision act(const Observation& obs) = 0;
  /// Adds to `d` (the answer act() gave to `obs`) the promise for the ticks after it; leaving
  /// d.quiet_until at 0 promises nothing. Whatever it promises must be what act() will decide.
  virtual void promise(const Observation& obs, Decision& d) const = 0;

 private:
  Tick last_tick_ = -1;                   ///< tick of the last observation acted on
  Cell last_next_;                        ///< the cell last decided
  std::vector<std::string> last_linked_;  ///< links of the last real observation
};

}  // namespace mitl
