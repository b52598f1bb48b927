// Online tasks (docs/design.md "Online tasks"): tasks given to heavy robots during the run.
// The property, on random scenarios of the soundness family with random tasks arriving before,
// during and after their windows and the exchange: the run never throws and its trace passes
// check_trace(); every obligation a robot ever took on (its plan, every accepted request, every
// accepted task's own part) holds on the final run, judged by the Monitor, so no task ever
// breaks what was accepted before; and when every request (the missions' and the tasks') and
// every task's own part was accepted, every mission and every task holds.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "support/in_process_run.hpp"
#include "support/soundness_scenario.hpp"
#include "mitl/formula/formula_parser.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/exchange/agile_plan.hpp"
#include "mitl/exchange/scenario_sweep.hpp"
#include "mitl/formula/verdict.hpp"
#include "mitl/trace/trace.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/world/lockstep.hpp"
#include "mitl/world/world.hpp"

namespace mitl {
namespace {

int runs_from_env(int fallback) {
  const char* v = std::getenv("MITL_ONLINE_RUNS");
  return v ? std::max(1, std::atoi(v)) : fallback;
}

std::uint64_t first_seed() {
  const char* v = std::getenv("MITL_ONLINE_SEED");
  return v ? std::strtoull(v, nullptr, 10) : 1;
}

/// The free cells of `robot`'s region.
std::vector<Cell> region_cells(const Scenario& sc, const RobotSpec& r) {
  std::vector<Cell> out;
  const Region* w = sc.region(r.region);
  for (int row = w->row_lo; row <= w->row_hi; ++row)
    for (int col = w->col_lo; col <= w->col_hi; ++col)
      if (sc.grid.is_free(Cell{row, col})) out.push_back(Cell{row, col});
  return out;
}

/// `base` (a scenario of the soundness family) with a horizon and 1-4 random tasks: own F and G
/// terms in the robot's region, collab terms for another robot, now and then a meet; arrivals
/// and windows spread from before the exchange to past the missions' last window.
std::string with_tasks(const std::string& base, const Scenario& sc, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 7919 + 17);
  auto uni = [&](long lo, long hi) { return lo + static_cast<long>(rng() % static_cast<std::uint64_t>(hi - lo + 1)); };
  std::vector<const RobotSpec*> heavy;
  for (const RobotSpec& r : sc.robots)
    if (r.kind == RobotKind::Heavy) heavy.push_back(&r);
  const long end = default_end_tick(sc) / sc.ticks_per_unit + 1;
  std::ostringstream y;
  long horizon = 0;
  const int n = static_cast<int>(uni(1, 4));
  std::ostringstream tasks;
  for (int i = 0; i < n; ++i) {
    const RobotSpec& r = *heavy[static_cast<std::size_t>(uni(0, static_cast<long>(heavy.size()) - 1))];
    const long at = uni(0, end + 10);
    auto cell_of = [&](const RobotSpec& who) {
      const auto cells = region_cells(sc, who);
      const Cell c = cells[static_cast<std::size_t>(uni(0, static_cast<long>(cells.size()) - 1))];
      return "(" + std::to_string(c.row) + "," + std::to_string(c.col) + ")";
    };
    auto window = [&](long from) {
      const long a = std::max<long>(0, from + uni(-8, 25));
      return "[" + std::to_string(a) + "," + std::to_string(a + uni(0, 12)) + "]";
    };
    std::string mission;
    const int terms = static_cast<int>(uni(1, 3));
    for (int k = 0; k < terms; ++k) {
      if (!mission.empty()) mission += " & ";
      const long kind = uni(0, 9);
      const RobotSpec& other = *heavy[static_cast<std::size_t>(uni(0, static_cast<long>(heavy.size()) - 1))];
      if (kind < 6 || other.name == r.name) {
        mission += std::string(uni(0, 1) ? "F" : "G") + window(at) + " " + r.name + "@" + cell_of(r);
      } else if (kind < 9) {
        mission += std::string(uni(0, 1) ? "F" : "G") + window(at + 20) + " " + other.name + "@" + cell_of(other);
      } else {
        const std::string c = cell_of(r);
        mission += std::string(uni(0, 1) ? "F" : "G") + window(at + 20) + " (" + r.name + "@" + c + " & " + other.name +
                   "@" + c + ")";
      }
    }
    horizon = std::max(horizon, at);
    tasks << "  - {at: " << at << ", robot: " << r.name << ", mission: \"" << mission << "\"}\n";
  }
  // Half the runs end soon after the last arrival; the others last long enough for the
  // continual exchange to deliver what the tasks produced (up to three round pairs more).
  const std::optional<ScenarioSweep> sw = scenario_sweep(sc, false);
  const long pair = sw ? sw->t_worst / sc.ticks_per_unit + 1 : 0;
  y << base << "horizon: " << horizon + (uni(0, 1) ? uni(0, 40) : uni(pair, 3 * pair)) + 1 << "\ntasks:\n" << tasks.str();
  return y.str();
}

/// Whether the formula `text` (cells as written, e.g. "(1,2)" or named) holds on `paths`.
bool holds(const Scenario& sc, const std::map<std::string, TimedPath>& paths, const std::string& text) {
  auto parsed = parse_formula(text);
  if (!parsed) throw InvalidArgument("does not parse: " + text);
  auto resolved = resolve_cells(parsed.value(), sc);
  if (!resolved) throw InvalidArgument("does not resolve: " + text);
  return Monitor(paths, sc.ticks_per_unit).holds(resolved.value(), 0);
}

struct Tally {
  int latency_checked = 0;  ///< produced requests whose delivery the latency bound covers
  /// Partition robots with a meeting (no bound claimed): produced requests with two meeting
  /// periods left before the horizon, and of these the ones delivered.
  int meeting_reachable = 0, meeting_delivered = 0;
  int skipped = 0, runs = 0, tasks = 0, own_accepted = 0, own_refused = 0, produced = 0, premise = 0, premise_with_tasks = 0;
};

/// The property over `runs` scenarios of the family `o`, from the first seed on.
Tally check_family(const testing::SoundnessOptions& o, int runs) {
  Tally tally;
  for (std::uint64_t seed = first_seed(); seed < first_seed() + static_cast<std::uint64_t>(runs); ++seed) {
    const std::string base = testing::soundness_scenario_yaml(seed, o);
    auto base_sc = load_scenario(base, "online.yaml");
    if (!base_sc.ok()) {
      ADD_FAILURE() << base_sc.error().format();
      return tally;
    }
    const std::string yaml = with_tasks(base, base_sc.value(), seed);
    auto loaded = load_scenario(yaml, "online.yaml");
    if (!loaded.ok()) {
      ADD_FAILURE() << "seed " << seed << ": " << loaded.error().format() << "\n" << yaml;
      return tally;
    }
    const Scenario& sc = loaded.value();
    if (auto bad = first_invalid_formula(sc)) {
      // A random task outside the fragment (e.g. a meet on a cell the partner cannot share) is
      // refused by the loader's checks; that is covered elsewhere.
      ++tally.skipped;
      continue;
    }
    // The requests each robot's mission issues (decompose()); the tasks' come from their events.
    bool every_plan = true;
    std::set<std::pair<std::string, std::string>> expected = testing::mission_requests(sc, every_plan);
    testing::InProcessRun run;
    try {
      run = testing::run_in_process(sc);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "seed " << seed << " threw: " << e.what() << "\n" << yaml;
      return tally;
    }
    const Recording& rec = run.rec;
    const TraceProblems problems = check_trace(run.trace);
    if (!problems.problems.empty()) {
      ADD_FAILURE() << "seed " << seed << ": " << problems.problems.front() << "\n" << yaml;
      return tally;
    }
    ++tally.runs;

    std::set<std::pair<std::string, std::string>> accepted;
    bool every_task_own = true;
    int task_events = 0;
    for (const TraceEvent& e : rec.events) {
      if (e.type == EventKind::NoSolution) every_plan = false;
      // Everything a robot held at any time, held to the end: nothing accepted is broken later.
      if (e.ok && (e.type == EventKind::Plan || e.type == EventKind::Replan || e.type == EventKind::Task) &&
          !e.mission.empty()) {
        EXPECT_TRUE(holds(sc, rec.paths, e.mission))
            << "seed " << seed << ": " << e.robot << " accepted " << e.mission << " at tick " << e.tick
            << " and the final run breaks it\n"
            << yaml;
      }
      if (e.type == EventKind::Replan)
        for (std::size_t i = 0; i < e.requests.size(); ++i)
          if (e.outcomes[i].accepted) accepted.insert({e.robot, e.requests[i]});
      if (e.type == EventKind::Task) {
        ++task_events;
        ++tally.tasks;
        (e.ok ? tally.own_accepted : tally.own_refused) += 1;
        every_task_own = every_task_own && e.ok;
        for (std::size_t i = 1; i < e.requests.size(); ++i) {
          ++tally.produced;
          // The target is the robot the request constrains: its atoms name only it.
          for (const RobotSpec& r : sc.robots)
            if (e.requests[i].find(r.name + "@") != std::string::npos) expected.insert({r.name, e.requests[i]});
        }
      }
    }
    EXPECT_EQ(task_events, static_cast<int>(sc.tasks.size())) << "seed " << seed << ": a task never reached its robot";
    // The printed latency bound: a request a task produces at t is delivered by t + bound
    // when detection holds and the round pair that collects it starts before the horizon.
    const std::optional<ScenarioSweep> sw = scenario_sweep(sc);
    if (sw && sw->latency_bound && (sw->exact_all_hold || sw->eq8_all_hold)) {
      for (const TraceEvent& e : rec.events) {
        if (e.type != EventKind::Task || e.tick + sw->t_worst >= *sc.horizon) continue;
        for (std::size_t i = 1; i < e.requests.size(); ++i) {
          bool delivered = false;
          for (const TraceEvent& d : rec.events)
            if (d.type == EventKind::Deliver && d.tick >= e.tick && d.tick <= e.tick + *sw->latency_bound &&
                std::find(d.requests.begin(), d.requests.end(), e.requests[i]) != d.requests.end())
              delivered = true;
          ++tally.latency_checked;
          EXPECT_TRUE(delivered) << "seed " << seed << ": " << e.requests[i] << " produced at tick " << e.tick
                                 << " not delivered within the bound " << *sw->latency_bound << "\n"
                                 << yaml;
        }
      }
    }
    // Partition robots meet once per round pair (AgilePlan::period): a request produced two
    // periods before the horizon has a meeting and a delivery round ahead of it.
    if (sw && !sw->latency_bound && (sw->exact_all_hold || sw->eq8_all_hold)) {
      const AgilePlan plan = agile_plan(sc);
      for (const TraceEvent& e : rec.events) {
        if (!plan.meets() || e.type != EventKind::Task || e.tick + 2 * plan.period >= *sc.horizon) continue;
        for (std::size_t i = 1; i < e.requests.size(); ++i) {
          ++tally.meeting_reachable;
          for (const TraceEvent& d : rec.events)
            if (d.type == EventKind::Deliver && d.tick >= e.tick &&
                std::find(d.requests.begin(), d.requests.end(), e.requests[i]) != d.requests.end()) {
              ++tally.meeting_delivered;
              break;
            }
        }
      }
    }
    const bool premise = every_plan && every_task_own &&
                         std::includes(accepted.begin(), accepted.end(), expected.begin(), expected.end());
    if (!premise) continue;
    ++tally.premise;
    if (task_events > 0) ++tally.premise_with_tasks;
    for (const auto& [robot, v] : rec.verdict)
      EXPECT_TRUE(v.satisfied) << "seed " << seed << ": everything accepted but " << robot << "'s mission fails\n" << yaml;
    for (const TaskSpec& t : sc.tasks)
      EXPECT_TRUE(holds(sc, rec.paths, t.mission))
          << "seed " << seed << ": everything accepted but the task " << t.mission << " of " << t.robot << " fails\n"
          << yaml;
  }
  std::cout << "[ online " << (o.agiles == 1 ? std::string("1 agile") : std::to_string(o.agiles) + " agile, " + o.strategy + ", " + o.exchange) << " ] " << tally.runs << " runs (" << tally.skipped << " scenarios skipped: a task outside the fragment), " << tally.tasks << " tasks: own part accepted "
            << tally.own_accepted << ", refused " << tally.own_refused << "; " << tally.produced
            << " requests produced (" << tally.latency_checked << " within reach of the latency bound, "
            << tally.meeting_delivered << " of " << tally.meeting_reachable << " delivered after a partition meeting)"
            << "; everything accepted in " << tally.premise << " runs (" << tally.premise_with_tasks
            << " with tasks)\n";
  return tally;
}

void expect_meaningful(const Tally& tally, int runs) {
  EXPECT_LT(tally.skipped, runs / 10);
  EXPECT_GT(tally.latency_checked, runs / 10);
  EXPECT_GT(tally.own_accepted, tally.tasks / 5);
  EXPECT_GT(tally.own_refused, 0);
  EXPECT_GT(tally.premise_with_tasks, runs / 50);
}

TEST(OnlineTasks, NothingAcceptedIsEverBrokenAndEverythingAcceptedHolds) {
  const int runs = runs_from_env(1500);
  expect_meaningful(check_family({}, runs), runs);
}

// The same with two or three agile robots under both strategies and every exchange policy:
// staggered robots keep making rounds until the horizon, partition robots too, meeting once
// per round pair (docs/design.md "Online tasks").
TEST(OnlineTasks, SeveralAgileRobotsBreakNothingEither) {
  const int runs = std::max(1, runs_from_env(1500) / 5);
  for (const char* strategy : {"staggered", "partition"})
    for (const char* exchange : {"paper", "eager", "direct"}) {
      testing::SoundnessOptions o;
      o.agiles = 2 + static_cast<int>(std::string(exchange) == "eager");
      o.strategy = strategy;
      o.exchange = exchange;
      const Tally t = check_family(o, runs);
      EXPECT_EQ(t.runs + t.skipped, runs);
      EXPECT_GT(t.own_accepted, 0);
      if (std::string(strategy) == "partition") {
        // Continual rounds with a meeting per pair: every request with two periods ahead of it
        // was delivered (1,500 runs: 159 of 159; one-shot meetings delivered none of them).
        EXPECT_GT(t.meeting_reachable, 0) << strategy << " " << exchange;
        EXPECT_EQ(t.meeting_delivered, t.meeting_reachable) << strategy << " " << exchange;
      }
    }
}

// Live injection (World::give_task through LoopOptions::give_tasks, what `mitl task` feeds over
// DDS): a run whose agents know no task, given the scenario's tasks by an operator at their
// arrival ticks, has the trace of the run whose scenario has them. This is what makes `mitl sim
// --tasks-from` reproduce a launch with live tasks. Both lookahead modes: a promise made in
// ignorance of a coming task is broken by the world, which asks the robot at the arrival.
TEST(LiveTasks, TasksGivenDuringTheRunGiveTheTraceOfTheScenarioThatHasThem) {
  const int runs = std::max(1, runs_from_env(1500) / 5);
  int compared = 0, given = 0;
  for (std::uint64_t seed = first_seed(); seed < first_seed() + static_cast<std::uint64_t>(runs); ++seed) {
    const std::string base = testing::soundness_scenario_yaml(seed, {});
    auto base_sc = load_scenario(base, "live.yaml");
    ASSERT_TRUE(base_sc.ok()) << base_sc.error().format();
    auto loaded = load_scenario(with_tasks(base, base_sc.value(), seed), "live.yaml");
    ASSERT_TRUE(loaded.ok()) << loaded.error().format();
    const Scenario& sc = loaded.value();
    if (first_invalid_formula(sc)) continue;
    const testing::InProcessRun want = testing::run_in_process(sc);
    // The same scenario without its tasks: only the operator knows them.
    auto bare = mitl::with_tasks(sc, {});
    ASSERT_TRUE(bare.ok()) << bare.error();
    for (const Lookahead mode : {Lookahead::On, Lookahead::Off}) {
      World world(bare.value(), {}, default_end_tick(sc));
      InMemoryBus bus = in_memory_bus_for(bare.value());
      LoopOptions loop;
      loop.lookahead = mode;
      std::size_t next = 0;
      loop.give_tasks = [&](World& w) {
        for (; next < sc.tasks.size() && sc.tasks[next].at == w.tick(); ++next) {
          const auto r = w.give_task(sc.tasks[next].robot, sc.tasks[next].mission);
          EXPECT_TRUE(r.ok()) << "seed " << seed << ": " << (r.ok() ? "" : r.error());
          ++given;
        }
      };
      run_world(world, bus, {}, loop);
      EXPECT_EQ(next, sc.tasks.size()) << "seed " << seed << ": a task was never given";
      const std::string got = write_trace(world.scenario(), world.recording(), RunInfo{});
      EXPECT_EQ(got, want.trace) << "seed " << seed << (mode == Lookahead::On ? " (lookahead on)" : " (lookahead off)");
      ++compared;
    }
  }
  std::cout << "[ live tasks ] " << compared << " runs compared, " << given << " tasks given live\n";
  EXPECT_GT(compared, runs);
}

// Rule: the world takes a live task only where the same task in the scenario would be valid,
// and says why not: an unknown or agile robot, a robot no longer in the run, no horizon or one
// passed, a formula that does not analyze, windows past the run's end.
TEST(LiveTasks, TheWorldRefusesWhatAScenarioCouldNotHold) {
  const std::string base = testing::soundness_scenario_yaml(3, {});
  auto sc = load_scenario(base + "horizon: 40\n", "live.yaml");
  ASSERT_TRUE(sc.ok()) << sc.error().format();
  const Scenario& s = sc.value();
  const RobotSpec* heavy = nullptr;
  const RobotSpec* agile = s.agile();
  for (const RobotSpec& r : s.robots)
    if (r.kind == RobotKind::Heavy && !heavy) heavy = &r;
  ASSERT_TRUE(heavy && agile);
  const Cell c = region_cells(s, *heavy).front();
  const std::string here = heavy->name + "@(" + std::to_string(c.row) + "," + std::to_string(c.col) + ")";
  World w(s);
  auto why = [&](const std::string& robot, const std::string& mission) {
    const auto r = w.give_task(robot, mission);
    return r.ok() ? std::string("taken") : r.error();
  };
  EXPECT_NE(why("R99", "F[1,2] " + here).find("unknown robot"), std::string::npos);
  EXPECT_NE(why(agile->name, "F[1,2] " + here).find("agile"), std::string::npos);
  EXPECT_NE(why(heavy->name, "").find("empty"), std::string::npos);
  EXPECT_NE(why(heavy->name, "F[1,2"), "taken") << "a formula that does not parse";
  const long past_end = w.end_tick() / s.ticks_per_unit + 5;
  EXPECT_NE(why(heavy->name, "F[" + std::to_string(past_end) + "," + std::to_string(past_end + 1) + "] " + here).find("after the run"),
            std::string::npos);
  EXPECT_EQ(why(heavy->name, "F[1,2] " + here), "taken");
  EXPECT_EQ(w.scenario().tasks.size(), 1u);
  EXPECT_EQ(w.tasked(), std::vector<std::size_t>{w.index_of(heavy->name)});
  EXPECT_EQ(w.observation(w.index_of(heavy->name)).tasks, std::vector<std::string>{"F[1,2] " + here});
  w.drop(heavy->name, "test");
  EXPECT_NE(why(heavy->name, "F[1,2] " + here).find("no longer"), std::string::npos);
  World none(load_scenario(base, "live.yaml").value());
  const auto r = none.give_task(heavy->name, "F[1,2] " + here);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().find("no horizon"), std::string::npos) << r.error();
}

}  // namespace
}  // namespace mitl
