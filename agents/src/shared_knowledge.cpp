#include "mitl/agents/shared_knowledge.hpp"

namespace mitl {

SharedKnowledge::SharedKnowledge(const Scenario& scenario) : sc_(scenario) {
  for (RobotSpec& r : sc_.robots) r.mission.clear();
  sc_.tasks.clear();  // each heavy agent is given its own
  if (sc_.agile() != nullptr) plan_ = mitl::agile_plan(sc_);
}

const Wts& SharedKnowledge::grid_wts(int step_ticks) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = wts_[step_ticks];
  if (!slot) slot = std::make_unique<const Wts>(Wts::from_grid(sc_.grid, step_ticks));
  return *slot;
}

}  // namespace mitl
