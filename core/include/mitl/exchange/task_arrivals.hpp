#pragma once
/// \file task_arrivals.hpp
/// Random online tasks for any loaded scenario (docs/experiment.md, the campaign axis
/// `arrivals`; `mitl sim` / `mitl launch --arrivals poisson:RATE`): the tasks `mitl generate
/// --tasks` draws for its family, drawn here from the scenario itself (its heavy robots, their
/// regions' free cells, its exchange bound), so that a campaign can sweep the arrival rate over
/// shipped scenario files.
#include <cstdint>
#include <string>
#include <string_view>

#include "mitl/base/result.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// The largest arrival rate taken, in tasks per time unit.
inline constexpr double kMaxArrivalRate = 100;

/// "poisson:RATE" -> RATE (a plain decimal, 0 < RATE <= kMaxArrivalRate); otherwise the reason.
[[nodiscard]] Result<double, std::string> parse_arrivals(std::string_view text);

/// The YAML to append to `scenario`'s file (`horizon:` and `tasks:`) for online tasks arriving
/// as a Poisson process of `rate` tasks per time unit over the missions' span (the largest
/// window end of the missions, time units), drawn from `seed` alone. Each task is for a heavy
/// robot drawn uniformly: an own term `F[lo,lo+6] R@(row,col)` at a free cell of its region drawn
/// uniformly, `lo` a region's crossing (height + width) plus 0..5 after the arrival; every second
/// task also a collab term `F[c,c+10] S@(row,col)` for the next heavy robot S (roster order,
/// cyclic), `c` one time unit past the delivery-latency bound (2 t_worst, ScenarioSweep) after
/// the arrival, so the request can be delivered in time when the bound's premise holds. The
/// horizon is the last window's end. At most 100,000 tasks.
/// Failures (the reason): the scenario already has tasks or a horizon, has no agile robot, no
/// heavy robot with a region, or a region without a free cell; a rate outside (0, 100].
[[nodiscard]] Result<std::string, std::string> arrival_tasks_yaml(const Scenario& scenario, double rate,
                                                                  std::uint64_t seed);

}  // namespace mitl
