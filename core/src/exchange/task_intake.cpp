#include "mitl/exchange/task_intake.hpp"

#include <algorithm>
#include <limits>

namespace mitl {

TaskSplit split_task(const Mission& task, const UpdateInput& ctx, ScanMethod method) {
  const Scenario& sc = *ctx.scenario;
  TaskSplit out;
  struct FMeet {
    std::size_t slot;     // index into out.own of the promise to refine
    std::string partner;
    std::size_t request;  // index into out.meet_requests[partner]
  };
  std::vector<FMeet> f_meets;
  for (const MissionTerm& t : task.terms) {
    switch (t.cls) {
      case TermClass::Own:
        out.own.push_back(t);
        break;
      case TermClass::Collab:
        for (const auto& a : t.atoms) out.requests[a.robot].push_back(request_term(t, a, t.kind, t.interval, t.lo));
        break;
      case TermClass::Meet:
        out.own.push_back(request_term(t, t.own_atom(), TermKind::Always, t.interval, t.lo));
        for (std::size_t k = 1; k < t.atoms.size(); ++k)
          out.meet_requests[t.atoms[k].robot].push_back(request_term(t, t.atoms[k], t.kind, t.interval, t.lo));
        if (t.kind == TermKind::Eventually) {
          const std::string& partner = t.atoms.at(1).robot;
          f_meets.push_back({out.own.size() - 1, partner, out.meet_requests[partner].size() - 1});
        }
        break;
    }
  }
  // Each F-meet's a' in term order, as decompose() does, but feasibility is "plannable from the
  // recorded past together with everything held": the task must not break what was accepted.
  std::vector<bool> active(out.own.size(), true);
  for (const FMeet& m : f_meets) active[m.slot] = false;
  auto with = [&](std::size_t slot, const MissionTerm& candidate) {
    std::vector<MissionTerm> terms = ctx.held;
    for (std::size_t i = 0; i < out.own.size(); ++i)
      if (i == slot) terms.push_back(candidate);
      else if (active[i]) terms.push_back(out.own[i]);
    return terms;
  };
  for (const FMeet& meet : f_meets) {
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
