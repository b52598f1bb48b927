// Property test of the exchange bounds (sweep.hpp): on random scenarios run in one process, the
// exchange ends within the worst-case bound exchange_worst_case() that `mitl sim` prints
// whenever the speed condition holds (Eq. 8, or the exact evasion check at the scenario's
// steps). Runs last at least twice that bound, so a late event would show.
//
// What is proven and what is only observed: R0's procedure ends by t_worst - 2 whatever
// happens (asserted for every scenario), and every exchange event while it runs is at most 2
// ticks later. An event after R0 finished is a late resend of an exchange it left unfinished
// (typically a heavy robot whose ack was lost resending its bundle when its plan brings it
// back within range of the parked R0); nothing bounds those, they are counted and, so far,
// all fall within the bound. The paper's t_total (Lemma IV-5) is counted, not asserted: it
// ignores the re-sweeps and the exchange waits.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <memory>
#include <string>

#include "support/random_scenario.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/agents/agile_agent.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/world/lockstep.hpp"
#include "mitl/exchange/scenario_sweep.hpp"
#include "mitl/exchange/sweep.hpp"

namespace mitl {
namespace {

struct RunResult {
  Tick last_exchange = -1;  ///< last tick of a collect / deliver / ack / replan event, -1 none
  Tick agile_done = -1;     ///< the tick of R0's decision that finished its procedure, -1 never
  Tick end = 0;             ///< the run's last tick
};

RunResult simulate(const Scenario& sc, Tick at_least_until) {
  std::map<std::string, std::unique_ptr<Agent>> agents;
  const AgileAgent* agile = nullptr;
  for (const RobotSpec& r : sc.robots) {
    agents[r.name] = make_agent(sc, r.name);
    if (r.kind == RobotKind::Agile) agile = dynamic_cast<const AgileAgent*>(agents[r.name].get());
  }
  InMemoryBus bus(std::move(agents));
  World world(sc, {}, std::max(default_end_tick(sc), at_least_until));
  RunResult out;
  // Every tick a round: R0's state is read after each tick, and with promises an agent catches
  // up on the quiet ticks only when it is next asked (the recording is the same either way).
  run_world(
      world, bus,
      [&](const World& w) {
        // Called after the world applied the decisions of tick w.tick() - 1.
        if (out.agile_done < 0 && agile != nullptr && agile->finished()) out.agile_done = w.tick() - 1;
      },
      Lookahead::Off);
  for (const TraceEvent& e : world.recording().events)
    if (e.type == mitl::EventKind::Collect || e.type == mitl::EventKind::Deliver || e.type == mitl::EventKind::Ack || e.type == mitl::EventKind::Replan)
      out.last_exchange = std::max(out.last_exchange, e.tick);
  out.end = world.tick();
  return out;
}

/// Four families: the generator's defaults (Eq. 8 derived, so it holds), explicit fast heavy
/// robots (Eq. 8 fails; the exact check decides), r0 = 1 with h_a = 1, and r0 = 3 with h_a = 2.
testing::RandomScenarioOptions options(std::uint64_t seed) {
  testing::RandomScenarioOptions o;
  o.min_heavy = 2;
  o.max_heavy = 4;
  switch (seed % 4) {
    case 1: o.ticks_per_unit = 2 + static_cast<int>((seed / 4) % 6); break;
    case 2: o.agile_radius = 1, o.hatch = 1; break;
    case 3: o.agile_radius = 3; break;
    default: break;
  }
  return o;
}

TEST(ExchangeBound, ExchangeFinishesWithinTheWorstCaseBound) {
  const auto started = std::chrono::steady_clock::now();
  int runs = 0, exchanged = 0, premise = 0, eq8 = 0, exact_only = 0, within_paper = 0, within_worst_all = 0;
  int late = 0;                    // runs with an exchange event after R0 finished (+2 ticks)
  int done_after_paper = 0;        // premise runs in which R0 itself finished after t_total
  std::uint64_t beyond_paper = 0;  // first seed whose exchange outlasted t_total under the premise
  double tightest = 0;  // largest last_exchange / t_worst seen under the premise
  for (std::uint64_t seed = 1; seed <= 520; ++seed) {
    const std::string yaml = testing::random_scenario_yaml(seed, options(seed));
    auto loaded = load_scenario(yaml, "random.yaml");
    ASSERT_TRUE(loaded.ok()) << loaded.error().format() << "\n" << yaml;
    const Scenario& sc = loaded.value();
    const ScenarioSweep sw = scenario_sweep(sc).value();
    const RunResult r = simulate(sc, 2 * sw.t_worst);
    ++runs;
    // The procedure itself always ends in time (it does not depend on the speed condition).
    ASSERT_GE(r.agile_done, 0) << "seed " << seed << ": R0 still busy at the end, tick " << r.end << "\n" << yaml;
    ASSERT_LE(r.agile_done, sw.t_worst - 2) << "seed " << seed << "\n" << yaml;
    if (r.last_exchange < 0) continue;
    ++exchanged;
    late += r.last_exchange > r.agile_done + 2 ? 1 : 0;
    within_worst_all += r.last_exchange <= sw.t_worst ? 1 : 0;
    const bool holds = sw.bounds.eq8_holds || sw.exact_holds;
    if (!holds) continue;
    ++premise;
    eq8 += sw.bounds.eq8_holds ? 1 : 0;
    exact_only += sw.bounds.eq8_holds ? 0 : 1;
    within_paper += r.last_exchange <= sw.bounds.t_total ? 1 : 0;
    done_after_paper += r.agile_done > sw.bounds.t_total ? 1 : 0;
    if (r.last_exchange > sw.bounds.t_total && beyond_paper == 0) beyond_paper = seed;
    tightest = std::max(tightest, static_cast<double>(r.last_exchange) / static_cast<double>(sw.t_worst));
    EXPECT_LE(r.last_exchange, sw.t_worst)
        << "seed " << seed << ": last exchange event at tick " << r.last_exchange << ", R0 done at " << r.agile_done
        << "\n"
        << yaml;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  std::cout << "[ stats    ] " << runs << " random scenarios, " << exchanged << " with an exchange; the speed "
            << "condition held in " << premise << " (Eq. 8 in " << eq8 << ", only the exact check in " << exact_only
            << "); within the worst-case bound: all " << premise << " of those (at most " << tightest
            << " of it), " << within_worst_all << " of all " << exchanged << "; within the paper's t_total: "
            << within_paper << " of " << premise << " (first beyond: seed " << beyond_paper << "; R0 itself finished "
            << "after it in " << done_after_paper << "); exchange events after R0 "
            << "finished in " << late << "; " << seconds << " s\n";
  RecordProperty("premise", std::to_string(premise));
  EXPECT_GE(runs, 500);
  EXPECT_GT(premise, runs / 2);  // the generator must exercise the premise
  EXPECT_GT(exact_only, 0);      // and the exact check beyond Eq. 8
}

}  // namespace
}  // namespace mitl
