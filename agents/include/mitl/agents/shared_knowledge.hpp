#pragma once
/// \file shared_knowledge.hpp
/// What every agent of one process knows alike: the scenario without anyone's mission (map,
/// regions, named cells, roster) and the planner's view of the whole free grid. `mitl sim`
/// runs a thousand agents in one process; each holding its own copy of a 256x256 map and its
/// own whole-grid WTS would cost gigabytes, so they share one, built when first asked for.
#include <map>
#include <memory>
#include <mutex>
#include <optional>

#include "mitl/exchange/agile_plan.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/model/wts.hpp"

namespace mitl {

/// Immutable after construction apart from the lazily built WTSs, which are safe to ask for
/// from several threads. Agents hold it by shared_ptr.
class SharedKnowledge {
 public:
  /// Keeps `scenario` with every robot's mission erased: an agent's own mission is given to it
  /// separately, so no agent can read another's.
  explicit SharedKnowledge(const Scenario& scenario);

  [[nodiscard]] const Scenario& scenario() const { return sc_; }
  /// agile_plan(scenario()), computed once; nullptr when there is no agile robot.
  [[nodiscard]] const AgilePlan* agile_plan() const { return plan_ ? &*plan_ : nullptr; }

  /// Wts::from_grid(scenario().grid, step_ticks), built on the first call for each step length
  /// and kept; the reference stays valid as long as this object. Throws as from_grid does.
  [[nodiscard]] const Wts& grid_wts(int step_ticks) const;

 private:
  Scenario sc_;
  std::optional<AgilePlan> plan_;
  mutable std::mutex mutex_;
  mutable std::map<int, std::unique_ptr<const Wts>> wts_;
};

}  // namespace mitl
