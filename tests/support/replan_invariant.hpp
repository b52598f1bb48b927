#pragma once
// The replanning invariant (replan.hpp): replanning the obligations a robot already follows,
// with no new request, from the recorded run at any tick, never fails and never settles later
// than the run it replaces. Checked here with the Monitor and a settle time computed from the
// run alone, never with the planner's bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "mitl/formula/mission.hpp"
#include "mitl/planning/replan.hpp"
#include "mitl/world/world.hpp"
#include "mitl/model/wts.hpp"

namespace mitl::testing {

/// The tick at which `terms` are all settled on `run` (F: first visit in the window, the
/// parked tail included; G: the window's end; unbounded G count by their start).
inline Tick settle_tick(const std::vector<Cell>& run, const std::vector<MissionTerm>& terms) {
  Tick last = 0;
  const auto n = static_cast<Tick>(run.size());
  for (const MissionTerm& t : terms) {
    if (t.kind == TermKind::Always) {
      last = std::max(last, t.hi < kTickInfinity ? t.hi : t.lo);
      continue;
    }
    Tick k = t.lo;
    while (k <= t.hi && k < n - 1 && run[static_cast<std::size_t>(k)] != t.own_atom().cell) ++k;
    last = std::max(last, k);
  }
  return last;
}

/// For every heavy robot of the recording, replans the obligations of the run it ended up
/// following (its last plan or accepted replan) at every `stride`-th tick from that replan on,
/// and checks the invariant. Returns the number of replans checked (adds test failures).
inline int check_replan_never_later(const Scenario& sc, const Recording& rec, int stride) {
  int checked = 0;
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    std::string held_text;
    Tick from = 0;
    bool planned = false;
    for (const TraceEvent& e : rec.events) {
      if (e.robot != r.name) continue;
      if (e.type == mitl::EventKind::Plan) {
        planned = true;
        held_text = e.mission;
      } else if (e.type == mitl::EventKind::Replan && e.ok) {
        held_text = e.mission;
        from = e.tick;
      }
    }
    if (!planned) continue;  // no solution: nothing is followed
    auto m = analyze_mission(sc, r.name, held_text, false);
    EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().format());
    if (!m.ok()) return checked;
    const std::vector<MissionTerm>& held = m->terms;
    const std::vector<Cell> path = rec.paths.at(r.name).to_dense();
    const Wts wts = Wts::from_grid(sc.grid, effective_step_ticks(sc, r));
    const Tick step = wts.step_ticks();
    EXPECT_TRUE(run_satisfies(sc, r.name, path, held)) << r.name << " does not meet what it follows";
    const Tick old_settle = settle_tick(path, held);
    for (Tick now = from; now < static_cast<Tick>(path.size()); now += stride) {
      const TimedPath history(std::vector<Cell>(path.begin(), path.begin() + now + 1));
      auto p = plan_from_history(sc, r.name, wts, history, now, held);
      EXPECT_TRUE(p.ok()) << r.name << " at tick " << now << ": " << (p.ok() ? "" : p.error().detail);
      if (!p.ok()) return checked;
      std::vector<Cell> run(path.begin(), path.begin() + now);
      const std::vector<Cell> plan = p->path.to_dense();
      run.insert(run.end(), plan.begin(), plan.end());
      EXPECT_TRUE(run_satisfies(sc, r.name, run, held)) << r.name << " at tick " << now;
      if (p->earliest) {  // beyond the exact limits only validity is claimed
        EXPECT_LE(settle_tick(run, held) / step, old_settle / step) << r.name << " at tick " << now;
      }
      ++checked;
    }
  }
  return checked;
}

}  // namespace mitl::testing
