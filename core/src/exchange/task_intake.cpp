#include "mitl/exchange/task_intake.hpp"

#include <algorithm>
#include <limits>

namespace mitl {

TaskSplit split_task(const Mission& task, const UpdateInput& ctx, ScanMethod method) {
  const Scenario& sc = *ctx.scenario;
  TaskSplit out;
  const std::vector<FMeetSlot> f_meets = split_terms(task.terms, out.own, out.requests, out.meet_requests);
  // Each F-meet's a' in term order, as decompose() does, but feasibility is "plannable from the
  // recorded past together with everything held": the task must not break what was accepted.
  std::vector<bool> active(out.own.size(), true);
  for (const FMeetSlot& m : f_meets) active[m.slot] = false;
  auto with = [&](std::size_t slot, const MissionTerm& candidate) {
    std::vector<MissionTerm> terms = ctx.held;
    for (std::size_t i = 0; i < out.own.size(); ++i)
      if (i == slot) terms.push_back(candidate);
      else if (active[i]) terms.push_back(out.own[i]);
    return terms;
  };
  for (const FMeetSlot& meet : f_meets) {
    const MissionTerm base = out.own[meet.slot];
    std::int64_t cap = std::numeric_limits<std::int64_t>::max();
    if (base.hi >= kTickInfinity) {
      // As in decompose(): past every other term's last finite tick plus a trip across the
      // workspace, a later a' no longer changes feasibility.
      Tick last = ctx.now;
      for (const MissionTerm& t : with(meet.slot, base)) last = std::max(last, t.hi < kTickInfinity ? t.hi : t.lo);
      const Tick beyond = last + static_cast<Tick>(ctx.wts->size() + 1) * ctx.wts->step_ticks() - base.lo;
      cap = std::max<Tick>(0, (beyond + sc.ticks_per_unit - 1) / sc.ticks_per_unit);
    }
    const std::int64_t n = meet_candidates(base, cap);
    auto candidate = [&](std::int64_t k) { return meet_candidate(base, k, sc.ticks_per_unit); };
    const std::int64_t found = first_feasible(n, method, [&](std::int64_t k) {
      return plan_from_history(sc, ctx.robot, *ctx.wts, *ctx.history, ctx.now, with(meet.slot, candidate(k)), ctx.limits)
          .ok();
    });
    out.own[meet.slot] = candidate(found < 0 ? n : found);
    active[meet.slot] = true;
    MissionTerm& r = out.meet_requests[meet.partner].at(meet.request);
    r.interval.lo = out.own[meet.slot].interval.lo;
    r.lo = out.own[meet.slot].lo;
    if (found < 0) break;  // the update refuses the own part; later promises keep their a
  }
  return out;
}

}  // namespace mitl
