#pragma once
/// \file link.hpp
/// Who can talk to whom: the sensing predicate of docs/design.md §2, shared by the world (which
/// gates radio messages over it), the sweep analysis and the trace checker.
#include "mitl/model/cell.hpp"
#include "mitl/model/grid.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// Link predicate of docs/design.md §2: a senses b when dist(a,b) <= a's radius under the metric and,
/// for a heavy robot a, the segment between the cell centres touches no obstacle cell
/// (supercover; end cells excluded). Two robots are linked when either senses the other.
bool senses(const Grid& grid, const RobotSpec& a, Cell pa, Cell pb, SensingMetric metric);
bool linked(const Grid& grid, const RobotSpec& a, Cell pa, const RobotSpec& b, Cell pb, SensingMetric metric);

}  // namespace mitl
