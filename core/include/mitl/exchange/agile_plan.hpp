#pragma once
/// \file agile_plan.hpp
/// How several agile robots share the request exchange (docs/design.md §3a), computed ahead
/// from the scenario alone, so that every robot (agile and heavy) derives the same plan and
/// its time bound is known before the run.
///
/// The route is the order in which one agile robot would visit the regions: from the first
/// agile robot's start, repeatedly the unvisited region whose nearest sweep start corner is
/// closest (closest_region(), the single robot's own rule). The regions that have a heavy robot
/// are cut, in route order, into one contiguous chain per agile robot (balanced by count; an
/// agile robot with a `regions:` list takes those, the others share what is left). A region's
/// heavy robot hands its bundle to the collector of its region only.
///
/// Strategies (Scenario::agile_strategy), for K >= 2 agile robots:
///   partition  collect the chain (round 1), fly to the meeting cell, hand every other agile
///              robot the requests for its chain (relay, resent until acknowledged, an empty one
///              too so the receiver knows it has everything) and leave once every relay is
///              heard and acknowledged, or at leave_by whatever is missing (a robot that never
///              comes); then deliver in the chain (round 2).
///   staggered  collect the chain (round 1), then deliver what it carries in every region it
///              is due in (round 2); no agile robot waits for another.
/// With one agile robot both are the single robot's two rounds, exactly as before.
#include <optional>
#include <string>
#include <vector>

#include "mitl/exchange/sweep.hpp"
#include "mitl/model/cell.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// One agile robot's share of the exchange.
struct AgileShare {
  std::string robot;
  /// Regions it collects from (indices into Scenario::regions), in route order, each with a
  /// heavy robot.
  std::vector<int> chain;
  /// Regions it delivers to in round 2: partition: its chain; staggered and K = 1: every region.
  std::vector<int> deliver;
};

/// See file comment.
struct AgilePlan {
  AgileStrategy strategy = AgileStrategy::Partition;
  /// Every region, in route order.
  std::vector<int> route;
  /// The agile robots in file order.
  std::vector<AgileShare> shares;
  /// Per region: name of the agile robot that collects its heavy robot's requests; "" when the
  /// region has no heavy robot.
  std::vector<std::string> collector;
  /// Partition with K >= 2: where the agile robots meet after collecting.
  std::optional<Cell> meeting;
  /// Partition with K >= 2: the latest tick by which every agile robot that keeps to its
  /// procedure stands on the meeting cell (worst case of its collection plus the flight).
  Tick meet_by = 0;
  /// Partition with K >= 2: the agile robots leave the meeting by this tick at the latest.
  Tick leave_by = 0;
  /// Partition with K >= 2, continual exchange (a horizon): meeting k (0-based, one per round
  /// pair) is by meet_by + k period and left by leave_by + k period. period = leave_by + the
  /// delivery worst case + twice the longest flight to the meeting cell: a round pair after the
  /// first starts wherever the last one ended, not at the start cells the bounds assume. A
  /// slack, not a proof: a robot later than that relays at the next meeting instead.
  Tick period = 0;

  /// The share of `robot`; nullptr when it is not an agile robot of the plan.
  [[nodiscard]] const AgileShare* share(const std::string& robot) const;
  /// Whether the robots hand each other requests at the meeting cell (partition, K >= 2).
  [[nodiscard]] bool meets() const { return meeting.has_value(); }
  /// The regions the k-th agile robot (file order) sweeps, ascending: every region of the
  /// scenario (`region_count` of them) for a lone robot, as sweep_bounds() counts them; else
  /// its chain and where it delivers. Eq. 8 must hold for it there. Precondition: k < shares.size().
  [[nodiscard]] std::vector<int> swept(std::size_t k, std::size_t region_count) const;
};

/// Ticks the agile robots may spend at the meeting cell after meet_by, to hand each other
/// their relays: a relay is acknowledged two ticks after it is sent, resent while it is not.
inline constexpr Tick kRelayWindow = 40;

/// The plan of `scenario`. Throws InvalidArgument when it has no agile robot.
AgilePlan agile_plan(const Scenario& scenario);

/// Time bounds of the exchange with the scenario's strategy and agile robots (in ticks).
struct ExchangeBounds {
  /// The generalisation of Lemma IV-5 (one sweep per region, instant exchanges): for K = 1
  /// SweepBounds::t_total; partition: the longest chain's collection, the flight to the
  /// meeting and the longest chain's delivery; staggered: the longest collection plus a visit
  /// of every region.
  Tick t_total = 0;
  /// What the agile robots as implemented guarantee whatever the heavy robots do (the
  /// generalisation of exchange_worst_case()): the last exchange event an agile robot takes
  /// part in while it follows its procedure.
  Tick t_worst = 0;
  /// Per agile robot (file order): sweep_bounds() with its own sensing, hatch and start.
  std::vector<SweepBounds> per_robot;
};

/// ExchangeBounds of `scenario` under `plan` (agile_plan(scenario)); heavy_step_ticks as for
/// sweep_bounds(). Throws as sweep_bounds().
ExchangeBounds exchange_bounds(const Scenario& scenario, const AgilePlan& plan, int heavy_step_ticks);

}  // namespace mitl
