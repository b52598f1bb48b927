#pragma once
/// \file central_scenario.hpp
/// Builds the centralized baseline's joint problem from a scenario: every heavy robot over
/// the whole free grid (no region limits, no communication limits), the conjunction of all
/// missions as joint terms.
#include <memory>
#include <string>
#include <vector>

#include "mitl/planning/central.hpp"
#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// The joint problem and the WTSs it points into. Move-only: problem.robots[i].wts points
/// into `wts`, whose elements never move.
struct CentralSetup {
  std::vector<std::unique_ptr<Wts>> wts;  ///< one per heavy robot, roster order
  CentralProblem problem;                 ///< robots in roster order (heavy only)
};

/// Analyzes every heavy robot's mission (Diagnostic on the first bad one) and returns the
/// joint problem starting at tick 0 from the robots' starts. A term `F[a,inf)` / `G[a,inf)`
/// becomes a JointTerm with hi = kTickInfinity.
Result<CentralSetup> central_setup(const Scenario& scenario);

}  // namespace mitl
