#include "mitl/runtime/promising_agent.hpp"

#include "mitl/base/error.hpp"

namespace mitl {

Decision PromisingAgent::step(const Observation& obs) {
  for (Tick t = last_tick_ + 1; last_tick_ >= 0 && t < obs.tick; ++t) {
    const Decision d = act(Observation{t, last_next_, last_linked_, {}, {}});
    if (!d.outbox.empty() || !d.reports.empty())
      throw InvalidState(name() + ": the world skipped tick " + std::to_string(t) + ", at which it had promised nothing");
    last_next_ = d.next;
  }
  Decision d = act(obs);
  last_tick_ = obs.tick;
  last_next_ = d.next;
  last_linked_ = obs.linked;
  promise(obs, d);
  return d;
}

}  // namespace mitl
