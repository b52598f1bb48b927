// Tests of the scale-study generator (core/src/model/scenario_generator.cpp): what it writes
// loads, passes what `mitl check` checks, decomposes into requests for the next robot, is a
// function of its seed, honours the obstacle density with connected regions, and small ones
// run with every request accepted and every mission held.
#include <gtest/gtest.h>

#include <deque>
#include <set>
#include <string>
#include <vector>

#include "mitl/agents/make_agent.hpp"
#include "mitl/base/error.hpp"
#include "mitl/exchange/decompose.hpp"
#include "mitl/exchange/scenario_sweep.hpp"
#include "mitl/exchange/sweep.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/verdict.hpp"
#include "mitl/model/scenario_generator.hpp"
#include "mitl/world/lockstep.hpp"

namespace mitl {
namespace {

GeneratedScenario generate(const GeneratorOptions& o) {
  Result<GeneratedScenario> g = generate_scenario(o);
  EXPECT_TRUE(g.ok()) << (g.ok() ? "" : g.error().format());
  return g.value();
}

Scenario load(const GeneratedScenario& g) {
  Result<Scenario> sc = load_scenario(g.yaml, "generated.yaml");
  EXPECT_TRUE(sc.ok()) << (sc.ok() ? "" : sc.error().format()) << "\n" << g.yaml;
  return sc.value();
}

GeneratorOptions options(int robots, double obstacles, std::uint64_t seed) {
  GeneratorOptions o;
  o.robots = robots;
  o.obstacles = obstacles;
  o.seed = seed;
  return o;
}

/// The free cells of `reg` reachable from its first free cell, moving inside the region.
std::size_t reachable_in(const Scenario& sc, const Region& reg) {
  const std::vector<Cell> cells = reg.free_cells(sc.grid);
  if (cells.empty()) return 0;
  std::set<Cell> seen{cells.front()};
  std::deque<Cell> q{cells.front()};
  while (!q.empty()) {
    const Cell c = q.front();
    q.pop_front();
    for (const Cell& n : sc.grid.free_neighbors(c))
      if (reg.contains(n) && seen.insert(n).second) q.push_back(n);
  }
  return seen.size();
}

/// What `mitl check` checks (tools/check_command.cpp, sweep_report.cpp): every mission is in
/// the fragment, Eq. 8 holds and the exact check proves detection in every region.
void expect_valid(const Scenario& sc) {
  for (const RobotSpec& r : sc.robots) {
    if (r.mission.empty()) continue;
    const Result<Mission> m = analyze_mission(sc, r.name, r.mission);
    EXPECT_TRUE(m.ok()) << r.name << ": " << (m.ok() ? "" : m.error().format());
  }
  const std::optional<ScenarioSweep> sw = scenario_sweep(sc, true);
  ASSERT_TRUE(sw.has_value());
  EXPECT_TRUE(sw->bounds.eq8_holds);
  EXPECT_TRUE(sw->exact_holds);
}

/// Runs `sc` in one process on `world`; every request outcome must be an acceptance. Returns
/// how many requests were judged.
int run_expecting_every_request_accepted(const Scenario& sc, World& world) {
  InMemoryBus bus = in_memory_bus_for(sc);
  run_world(world, bus);
  int requests = 0;
  for (const TraceEvent& e : world.recording().events) {
    if (e.type != EventKind::Replan) continue;
    for (const RequestOutcome& out : e.outcomes) {
      ++requests;
      EXPECT_TRUE(out.accepted) << e.robot << ": " << out.detail;
    }
  }
  return requests;
}

TEST(ScenarioGenerator, LayoutIsNearSquareInSnakeOrder) {
  struct Case {
    int robots, rows, cols, regions;
  };
  for (const Case c : {Case{1, 8, 8, 1}, Case{4, 16, 16, 4}, Case{7, 24, 24, 9}, Case{32, 32, 64, 32},
                       Case{128, 64, 128, 128}}) {
    const GeneratedScenario g = generate(options(c.robots, 0, 1));
    EXPECT_EQ(g.grid_rows, c.rows) << c.robots;
    EXPECT_EQ(g.grid_cols, c.cols) << c.robots;
    EXPECT_EQ(g.regions, c.regions) << c.robots;
    const Scenario sc = load(g);
    ASSERT_EQ(static_cast<int>(sc.regions.size()), c.regions);
    EXPECT_EQ(static_cast<int>(sc.robots.size()), c.robots + 1);  // and the agile robot
    // Consecutive regions of the snake share a border, so the agile robot's nearest-first
    // order and the collaborative pairs follow it.
    for (std::size_t k = 0; k + 1 < sc.regions.size(); ++k) {
      const Region& a = sc.regions[k];
      const Region& b = sc.regions[k + 1];
      const bool side_by_side = a.row_lo == b.row_lo && (a.col_hi + 1 == b.col_lo || b.col_hi + 1 == a.col_lo);
      const bool stacked = a.col_lo == b.col_lo && a.row_hi + 1 == b.row_lo;
      EXPECT_TRUE(side_by_side || stacked) << a.name << " and " << b.name;
    }
  }
}

TEST(ScenarioGenerator, EveryScenarioLoadsAndIsValid) {
  std::vector<GeneratorOptions> all;
  for (int robots : {1, 2, 4, 7, 9, 16})
    for (double density : {0.0, 0.15, 0.3}) all.push_back(options(robots, density, 100 + static_cast<std::uint64_t>(robots)));
  GeneratorOptions cheb = options(6, 0.2, 3);
  cheb.metric = SensingMetric::Chebyshev;
  GeneratorOptions task = options(5, 0.1, 4);
  task.collab = GeneratedCollab::Task;
  task.exchange = ExchangeMode::Eager;
  GeneratorOptions odd = options(3, 0.1, 5);
  odd.region_rows = 5;
  odd.region_cols = 9;
  odd.bound = GeneratedBound::WorstCase;
  all.insert(all.end(), {cheb, task, odd});
  for (const GeneratorOptions& o : all) {
    SCOPED_TRACE("robots " + std::to_string(o.robots) + " density " + std::to_string(o.obstacles) + " seed " +
                 std::to_string(o.seed));
    const GeneratedScenario g = generate(o);
    const Scenario sc = load(g);
    expect_valid(sc);
    EXPECT_EQ(sc.metric, o.metric);
    EXPECT_EQ(sc.exchange, o.exchange);
    EXPECT_EQ(g.ticks_per_unit, sc.ticks_per_unit);
    EXPECT_EQ(g.end_tick, default_end_tick(sc));
    const std::optional<ScenarioSweep> sw = scenario_sweep(sc, false);
    ASSERT_TRUE(sw.has_value());
    EXPECT_EQ(g.exchange_bound, o.bound == GeneratedBound::PaperTotal ? sw->bounds.t_total : sw->t_worst);
  }
}

TEST(ScenarioGenerator, MissionsAskTheNextRobotAfterTheExchangeBound) {
  for (const GeneratedCollab collab : {GeneratedCollab::Meet, GeneratedCollab::Task}) {
    GeneratorOptions o = options(9, 0.2, 42);
    o.collab = collab;
    const GeneratedScenario g = generate(o);
    const Scenario sc = load(g);
    for (int i = 1; i <= o.robots; ++i) {
      const std::string me = "R" + std::to_string(i), next = "R" + std::to_string(i + 1);
      SCOPED_TRACE(me);
      const RobotSpec* r = sc.robot(me);
      ASSERT_NE(r, nullptr);
      EXPECT_EQ(r->region, "W" + std::to_string(i));
      const Result<Mission> m = analyze_mission(sc, me, r->mission);
      ASSERT_TRUE(m.ok()) << m.error().format();
      // An own G, an own F, and (all but the last robot) one term with the next robot.
      ASSERT_EQ(m->terms.size(), i < o.robots ? 3u : 2u);
      EXPECT_EQ(m->terms[0].kind, TermKind::Always);
      EXPECT_EQ(m->terms[0].cls, TermClass::Own);
      EXPECT_EQ(m->terms[1].kind, TermKind::Eventually);
      EXPECT_EQ(m->terms[1].cls, TermClass::Own);
      const Result<Decomposition, NoSolution> d = decompose(sc, *m);
      ASSERT_TRUE(d.ok()) << d.error().reason;
      if (i == o.robots) {
        EXPECT_TRUE(d->requests.empty());
        continue;
      }
      const MissionTerm& c = m->terms[2];
      EXPECT_EQ(c.kind, TermKind::Eventually);
      EXPECT_EQ(c.cls, collab == GeneratedCollab::Meet ? TermClass::Meet : TermClass::Collab);
      EXPECT_GT(c.lo, g.exchange_bound) << "the request would be due before the agile robot delivers it";
      // The meeting cell lies in the host's region (the promise must be plannable there), the
      // task cell in the next robot's.
      const Region* where = sc.region(collab == GeneratedCollab::Meet ? r->region : sc.robot(next)->region);
      EXPECT_TRUE(where->contains(c.atoms.back().cell));
      ASSERT_EQ(d->requests.size(), 1u);
      EXPECT_EQ(d->requests.begin()->first, next);
    }
  }
}

// --tasks poisson:RATE: the file without tasks plus a horizon and tasks, drawn from a stream of
// their own; every task loads and analyzes, arrives within the missions' span, every second one
// asks the next robot after the delivery-latency bound; a run of it breaks nothing and keeps
// every mission (the exchange delivers what the tasks produce).
TEST(ScenarioGenerator, TasksAreAddedWithoutChangingTheRestOfTheFile) {
  GeneratorOptions o;
  o.robots = 6;
  o.seed = 11;
  const auto plain = generate_scenario(o);
  o.task_rate = 0.2;
  const auto online = generate_scenario(o);
  ASSERT_TRUE(plain.ok() && online.ok());
  ASSERT_GT(online->tasks, 2);
  const std::string& a = plain->yaml;
  const std::string& b = online->yaml;
  // The first line (the command) names --tasks; the rest of the plain file is a prefix.
  const std::string body = a.substr(a.find('\n'));
  EXPECT_NE(b.find("--tasks poisson:0.2"), std::string::npos);
  ASSERT_EQ(b.substr(b.find('\n'), body.size()), body);
  auto loaded = load_scenario(b, "online.yaml");
  ASSERT_TRUE(loaded.ok()) << loaded.error().format();
  const Scenario& sc = loaded.value();
  ASSERT_EQ(static_cast<int>(sc.tasks.size()), online->tasks);
  EXPECT_FALSE(first_invalid_formula(sc).has_value());
  const auto sw = scenario_sweep(sc, false);
  ASSERT_TRUE(sw && sw->latency_bound);
  int collab = 0;
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    const Mission m = analyze_task(sc, i).value();
    for (const MissionTerm& t : m.terms)
      if (t.cls == TermClass::Collab) {
        ++collab;
        EXPECT_GT(t.lo, sc.tasks[i].at + *sw->latency_bound);
      }
  }
  EXPECT_EQ(collab, online->tasks / 2);
  World world(sc);
  InMemoryBus bus = in_memory_bus_for(sc);
  run_world(world, bus);
  for (const auto& [robot, v] : world.recording().verdict) EXPECT_TRUE(v.satisfied) << robot;
}

TEST(ScenarioGenerator, SameSeedSameBytesOtherSeedOtherScenario) {
  const GeneratorOptions o = options(16, 0.2, 7);
  const std::string a = generate(o).yaml;
  EXPECT_EQ(a, generate(o).yaml);
  EXPECT_NE(a, generate(options(16, 0.2, 8)).yaml);
}

TEST(ScenarioGenerator, ObstacleDensityIsHonouredAndRegionsStayConnected) {
  for (const double density : {0.0, 0.1, 0.25, 0.4}) {
    GeneratorOptions o = options(9, density, 11);
    o.region_rows = 10;
    o.region_cols = 7;
    const Scenario sc = load(generate(o));
    const int expected = static_cast<int>(density * 70 + 0.5);
    for (const Region& reg : sc.regions) {
      SCOPED_TRACE(reg.name + " at density " + std::to_string(density));
      const std::vector<Cell> free = reg.free_cells(sc.grid);
      EXPECT_EQ(static_cast<int>(free.size()), 70 - expected);
      EXPECT_EQ(reachable_in(sc, reg), free.size());
    }
    for (const RobotSpec& r : sc.robots) EXPECT_TRUE(sc.grid.is_free(r.start)) << r.name;
  }
}

TEST(ScenarioGenerator, ImpossibleRequestsAreValuesAndMisuseThrows) {
  // Nine of ten cells of a 2x5 region cannot be blocked with its start and door kept free.
  GeneratorOptions dense = options(4, 0.9, 1);
  dense.region_rows = 2;
  dense.region_cols = 5;
  const Result<GeneratedScenario> d = generate_scenario(dense);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().key, "obstacles");
  // 32x32 regions of 200x200 cells do not fit a 4096x4096 grid.
  GeneratorOptions huge = options(1024, 0, 1);
  huge.region_rows = huge.region_cols = 200;
  const Result<GeneratedScenario> big = generate_scenario(huge);
  ASSERT_FALSE(big.ok());
  EXPECT_EQ(big.error().key, "robots");
  GeneratorOptions named = options(2, 0, 1);
  named.name = "two\nlines";
  ASSERT_FALSE(generate_scenario(named).ok());
  EXPECT_EQ(generate_scenario(named).error().key, "name");
  named.name = "quote \" and: colon";
  EXPECT_EQ(load(generate(named)).name, "quote \" and: colon");

  EXPECT_THROW((void)generate_scenario(options(0, 0, 1)), InvalidArgument);
  EXPECT_THROW((void)generate_scenario(options(4, 1.0, 1)), InvalidArgument);
  EXPECT_THROW((void)generate_scenario(options(4, -0.1, 1)), InvalidArgument);
  GeneratorOptions tiny = options(4, 0, 1);
  tiny.region_cols = 1;
  EXPECT_THROW((void)generate_scenario(tiny), InvalidArgument);
}

TEST(ScenarioGenerator, SmallScenariosRunWithEveryRequestAccepted) {
  for (const GeneratorOptions& o : {options(4, 0, 1), options(6, 0.2, 2), options(9, 0.3, 3)}) {
    SCOPED_TRACE("robots " + std::to_string(o.robots) + " seed " + std::to_string(o.seed));
    const Scenario sc = load(generate(o));
    World world(sc);
    const int requests = run_expecting_every_request_accepted(sc, world);
    EXPECT_EQ(requests, o.robots - 1);  // one request per robot but the last
    ASSERT_EQ(static_cast<int>(world.recording().verdict.size()), o.robots);
    for (const auto& [robot, v] : world.recording().verdict) EXPECT_TRUE(v.satisfied) << robot;
  }
}

}  // namespace
}  // namespace mitl

// ---- the paper style (GeneratorStyle::Paper, the timing study of Fig. 6) ----------------------

#include "mitl/experiment/run_matrix.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/planning/central_scenario.hpp"
#include "mitl/planning/replan.hpp"

namespace mitl {
namespace {

GeneratorOptions paper_options(int robots, int rows, int cols, std::uint64_t seed) {
  GeneratorOptions o;
  o.style = GeneratorStyle::Paper;
  o.robots = robots;
  o.region_rows = rows;
  o.region_cols = cols;
  o.seed = seed;
  return o;
}

TEST(ScenarioGenerator, FamilyStaysByteIdentical) {
  // Hashes of `mitl generate` output before the paper style existed: the family must not move.
  GeneratorOptions a = options(4, 0, 1);
  EXPECT_EQ(fnv1a64(generate(a).yaml), 0x680977ef233fe9e8ull);
  GeneratorOptions b = options(2, 0, 5);
  b.region_rows = 3;
  b.region_cols = 2;
  EXPECT_EQ(fnv1a64(generate(b).yaml), 0xbd5793857cb9c301ull);
  GeneratorOptions c = options(9, 0.2, 3);
  c.region_rows = 6;
  c.region_cols = 7;
  EXPECT_EQ(fnv1a64(generate(c).yaml), 0xeeb71f2a24d74e58ull);
  GeneratorOptions d = options(6, 0, 11);
  d.collab = GeneratedCollab::Task;
  d.bound = GeneratedBound::WorstCase;
  d.metric = SensingMetric::Chebyshev;
  d.exchange = ExchangeMode::Eager;
  EXPECT_EQ(fnv1a64(generate(d).yaml), 0xfcdca17850b73adeull);
}

TEST(ScenarioGenerator, PaperStyleIsSeededAndSizedAsAsked) {
  const GeneratorOptions o = paper_options(4, 3, 2, 7);
  const std::string a = generate(o).yaml;
  EXPECT_EQ(a, generate(o).yaml);
  EXPECT_NE(a, generate(paper_options(4, 3, 2, 8)).yaml);
  EXPECT_NE(a, generate(options(4, 0, 7)).yaml);
  struct Case {
    int robots, rows, cols, grid_rows, grid_cols;
  };
  for (const Case& k : {Case{2, 3, 2, 3, 4}, Case{4, 3, 2, 6, 4}, Case{2, 4, 3, 4, 6}, Case{4, 10, 10, 20, 20},
                        Case{1, 5, 5, 5, 5}}) {
    SCOPED_TRACE(std::to_string(k.robots) + " robots, " + std::to_string(k.rows) + "x" + std::to_string(k.cols));
    const GeneratedScenario g = generate(paper_options(k.robots, k.rows, k.cols, 3));
    EXPECT_EQ(g.grid_rows, k.grid_rows);
    EXPECT_EQ(g.grid_cols, k.grid_cols);
    const Scenario sc = load(g);
    EXPECT_EQ(sc.name, "paper-" + std::to_string(k.robots) + "-" + std::to_string(k.rows) + "x" + std::to_string(k.cols) + "-s3");
    EXPECT_EQ(sc.grid.rows(), k.grid_rows);
    EXPECT_EQ(sc.grid.cols(), k.grid_cols);
    ASSERT_EQ(static_cast<int>(sc.regions.size()), g.regions);
    for (const Region& reg : sc.regions) {
      EXPECT_EQ(reg.height(), k.rows) << reg.name;
      EXPECT_EQ(reg.width(), k.cols) << reg.name;
      EXPECT_EQ(static_cast<int>(reg.free_cells(sc.grid).size()), k.rows * k.cols) << reg.name << ": no obstacles";
    }
    int heavy = 0;
    for (const RobotSpec& r : sc.robots) heavy += r.kind == RobotKind::Heavy ? 1 : 0;
    EXPECT_EQ(heavy, k.robots);
  }
  GeneratorOptions blocked = paper_options(2, 4, 4, 1);
  blocked.obstacles = 0.1;
  const Result<GeneratedScenario> no = generate_scenario(blocked);
  ASSERT_FALSE(no.ok());
  EXPECT_EQ(no.error().key, "obstacles");
}

// Every mission analyzes and is in the fragment, in the case study's style: 1-3 own terms in
// the robot's region, at most one collaborative term on another robot at a cell of its own
// region, after the exchange bound; and every instance is feasible: each independent task has
// a plan the Monitor validates, and for small ones the centralized baseline finds a joint plan
// the Monitor validates against every mission.
TEST(ScenarioGenerator, PaperStyleMissionsAreInTheFragmentAndFeasible) {
  std::set<std::string> kinds_seen;
  for (const auto& [robots, rows, cols] :
       {std::tuple{2, 3, 2}, std::tuple{4, 3, 3}, std::tuple{2, 4, 3}, std::tuple{4, 5, 5}, std::tuple{2, 10, 10}})
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      SCOPED_TRACE(std::to_string(robots) + " robots, " + std::to_string(rows) + "x" + std::to_string(cols) + ", seed " +
                   std::to_string(seed));
      const GeneratedScenario g = generate(paper_options(robots, rows, cols, seed));
      const Scenario sc = load(g);
      for (const RobotSpec& r : sc.robots) {
        if (r.kind != RobotKind::Heavy) continue;
        ASSERT_FALSE(r.mission.empty()) << r.name;
        const Result<Mission> m = analyze_mission(sc, r.name, r.mission);
        ASSERT_TRUE(m.ok()) << m.error().format();
        const Region& own = *sc.region(r.region);
        int own_terms = 0, others = 0;
        for (const MissionTerm& t : m->terms) {
          for (const MissionAtom& a : t.atoms) EXPECT_TRUE(own.contains(a.cell)) << r.name << ": " << r.mission;
          if (t.cls == TermClass::Own) {
            ++own_terms;
            continue;
          }
          ++others;
          const MissionAtom& partner = t.atoms.back();
          EXPECT_NE(partner.robot, r.name);
          kinds_seen.insert(std::string(to_string(t.cls)) + (t.kind == TermKind::Always ? " G" : " F"));
          // After the exchange bound: the request can have arrived.
          EXPECT_GT(t.lo, g.exchange_bound) << r.mission;
        }
        EXPECT_GE(own_terms, 1);
        EXPECT_LE(own_terms, 3);
        EXPECT_LE(others, 1);
        const Result<Decomposition, NoSolution> d = decompose(sc, m.value());
        ASSERT_TRUE(d.ok()) << r.name << ": " << d.error().reason << "\n" << g.yaml;
        EXPECT_TRUE(run_satisfies(sc, r.name, d->path, d->independent)) << r.name;
        // The timing hook changes nothing.
        DecomposeStats stats;
        const Result<Decomposition, NoSolution> timed = decompose(sc, m.value(), ScanMethod::Binary, &stats);
        ASSERT_TRUE(timed.ok());
        EXPECT_EQ(timed->path, d->path);
        EXPECT_EQ(to_string(independent_formula(timed.value())), to_string(independent_formula(d.value())));
        EXPECT_EQ(static_cast<int>(stats.synthesis_s.size()), d->syntheses);
      }
      if (robots != 2 || rows * cols > 16) continue;
      auto setup = central_setup(sc);
      ASSERT_TRUE(setup.ok());
      CentralOptions opt;
      opt.deadline_s = 20;
      const CentralResult res = synthesize_central(setup->problem, opt);
      ASSERT_EQ(res.status, CentralStatus::Found) << g.yaml;
      JointRun run;
      for (std::size_t i = 0; i < res.paths.size(); ++i)
        for (StateId s : res.paths[i]) run.paths[setup->problem.robots[i].name].push_back(setup->problem.robots[i].wts->label(s));
      const Monitor monitor(run, sc.ticks_per_unit);
      for (const RobotSpec& r : sc.robots) {
        if (r.kind != RobotKind::Heavy) continue;
        EXPECT_TRUE(monitor.holds(analyze_mission(sc, r.name, r.mission)->formula)) << r.name;
      }
    }
  EXPECT_EQ(kinds_seen, (std::set<std::string>{"collab F", "collab G", "meet F", "meet G"}));
}

}  // namespace
}  // namespace mitl

// ---- several agile robots (GeneratorOptions::agiles, `mitl generate --agile K`) ---------------

#include "mitl/exchange/agile_plan.hpp"
#include "mitl/experiment/run_metrics.hpp"

namespace mitl {
namespace {

GeneratorOptions multi_options(int robots, int agiles, std::optional<AgileStrategy> strategy, double obstacles = 0,
                               std::uint64_t seed = 1) {
  GeneratorOptions o = options(robots, obstacles, seed);
  o.agiles = agiles;
  o.strategy = strategy;
  return o;
}

TEST(ScenarioGenerator, OneAgileRobotStaysTheSingleRobotsFile) {
  // agiles = 1 without a strategy is the default, byte for byte, in both styles and every mode.
  for (const ExchangeMode mode : {ExchangeMode::Paper, ExchangeMode::Eager, ExchangeMode::Direct}) {
    GeneratorOptions o = options(6, 0.1, 4);
    o.exchange = mode;
    GeneratorOptions one = o;
    one.agiles = 1;
    EXPECT_EQ(generate(o).yaml, generate(one).yaml);
    EXPECT_EQ(generate(o).yaml.find("agile_strategy"), std::string::npos);
    EXPECT_NE(generate(o).yaml.find("exchange: " + std::string(to_string(mode)) + "\n"), std::string::npos);
  }
  // A strategy given with one agile robot is written (and changes nothing else that loads).
  GeneratorOptions s = options(4, 0, 1);
  s.strategy = AgileStrategy::Staggered;
  const GeneratedScenario g = generate(s);
  EXPECT_NE(g.yaml.find("agile_strategy: staggered\n"), std::string::npos);
  EXPECT_NE(g.yaml.find(" --strategy staggered`"), std::string::npos);
  const Scenario sc = load(g);
  EXPECT_EQ(sc.agile_strategy, AgileStrategy::Staggered);
  EXPECT_EQ(sc.agiles().size(), 1u);
  EXPECT_EQ(g.exchange_bound, generate(options(4, 0, 1)).exchange_bound);
}

TEST(ScenarioGenerator, SeveralAgileRobotsStartOnTheirChains) {
  struct Case {
    int robots, agiles;
    AgileStrategy strategy;
    double obstacles;
    GeneratedBound bound;
    SensingMetric metric;
  };
  for (const Case& c : {Case{16, 2, AgileStrategy::Partition, 0, GeneratedBound::PaperTotal, SensingMetric::Euclidean},
                        Case{16, 4, AgileStrategy::Staggered, 0.2, GeneratedBound::WorstCase, SensingMetric::Euclidean},
                        Case{9, 3, AgileStrategy::Partition, 0.1, GeneratedBound::WorstCase, SensingMetric::Chebyshev},
                        Case{10, 4, AgileStrategy::Partition, 0, GeneratedBound::PaperTotal, SensingMetric::Euclidean},
                        Case{7, 7, AgileStrategy::Staggered, 0, GeneratedBound::PaperTotal, SensingMetric::Euclidean},
                        Case{64, 8, AgileStrategy::Partition, 0, GeneratedBound::PaperTotal, SensingMetric::Euclidean}}) {
    SCOPED_TRACE(std::to_string(c.robots) + " heavy, " + std::to_string(c.agiles) + " agile, " +
                 std::string(to_string(c.strategy)));
    GeneratorOptions o = multi_options(c.robots, c.agiles, c.strategy, c.obstacles, 3);
    o.bound = c.bound;
    o.metric = c.metric;
    const GeneratedScenario g = generate(o);
    EXPECT_EQ(g.yaml, generate(o).yaml);  // seeded
    const Scenario sc = load(g);
    if (c.robots <= 16) expect_valid(sc);
    EXPECT_EQ(sc.agile_strategy, c.strategy);
    const std::vector<const RobotSpec*> agiles = sc.agiles();
    ASSERT_EQ(static_cast<int>(agiles.size()), c.agiles);
    const AgilePlan plan = agile_plan(sc);
    ASSERT_EQ(plan.shares.size(), agiles.size());
    std::size_t longest = 0, covered = 0;
    for (std::size_t k = 0; k < agiles.size(); ++k) {
      EXPECT_EQ(agiles[k]->name, k == 0 ? std::string("R0") : "A" + std::to_string(k));
      EXPECT_TRUE(sc.grid.is_free(agiles[k]->start)) << agiles[k]->name;
      const AgileShare& s = plan.shares[k];
      ASSERT_FALSE(s.chain.empty()) << s.robot;
      // Nearly equal chains, the earlier robots taking the longer ones.
      if (k == 0) longest = s.chain.size();
      EXPECT_TRUE(s.chain.size() == longest || s.chain.size() + 1 == longest) << s.robot;
      if (k > 0) {
        EXPECT_LE(s.chain.size(), plan.shares[k - 1].chain.size());
      }
      covered += s.chain.size();
      // Agile robot k starts on the top-left cell of the first region of agile_plan()'s chain k.
      const Region& first = sc.regions[static_cast<std::size_t>(s.chain.front())];
      EXPECT_EQ(agiles[k]->start, (Cell{first.row_lo, first.col_lo})) << s.robot;
    }
    EXPECT_EQ(static_cast<int>(covered), c.robots);
    // The windows follow the multi-agile bound of the scenario's strategy.
    const std::optional<ScenarioSweep> sw = scenario_sweep(sc, false);
    ASSERT_TRUE(sw.has_value());
    EXPECT_EQ(sw->agile_count, c.agiles);
    EXPECT_EQ(g.exchange_bound, c.bound == GeneratedBound::PaperTotal ? sw->t_total : sw->t_worst);
    for (const RobotSpec& r : sc.robots) {
      if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
      const Result<Mission> m = analyze_mission(sc, r.name, r.mission);
      ASSERT_TRUE(m.ok()) << m.error().format();
      for (const MissionTerm& t : m->terms)
        if (t.cls != TermClass::Own) {
          EXPECT_GT(t.lo, g.exchange_bound) << r.name;
        }
    }
  }
}

TEST(ScenarioGenerator, SeveralAgileRobotsShortenTheBound) {
  // The bound is recomputed for the agile robots, not the single robot's: with 16 regions,
  // four partitioned chains bound the exchange well below one robot's two rounds.
  const GeneratedScenario one = generate(multi_options(16, 1, std::nullopt));
  const GeneratedScenario four = generate(multi_options(16, 4, AgileStrategy::Partition));
  EXPECT_LT(four.exchange_bound, one.exchange_bound);
  EXPECT_NE(four.yaml.find(" --agile 4 --strategy partition`"), std::string::npos);
  EXPECT_NE(four.yaml.find("agile_strategy: partition\n"), std::string::npos);
  // No strategy given with K > 1: partition, written.
  EXPECT_EQ(generate(multi_options(16, 4, std::nullopt)).yaml, four.yaml);
  // The paper style takes the agile robots too.
  GeneratorOptions p = paper_options(6, 4, 4, 2);
  p.agiles = 3;
  p.strategy = AgileStrategy::Staggered;
  const Scenario sc = load(generate(p));
  EXPECT_EQ(sc.agiles().size(), 3u);
  EXPECT_EQ(sc.agile_strategy, AgileStrategy::Staggered);
}

TEST(ScenarioGenerator, AgileCountOutOfRange) {
  const Result<GeneratedScenario> r = generate_scenario(multi_options(3, 4, std::nullopt));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().key, "agile");
  EXPECT_THROW((void)generate_scenario(multi_options(100, 0, std::nullopt)), InvalidArgument);
  EXPECT_THROW((void)generate_scenario(multi_options(100, 65, std::nullopt)), InvalidArgument);
}

TEST(ScenarioGenerator, SmallMultiAgileScenariosRunWithinTheBound) {
  for (const AgileStrategy strategy : {AgileStrategy::Partition, AgileStrategy::Staggered}) {
    SCOPED_TRACE(std::string(to_string(strategy)));
    const Scenario sc = load(generate(multi_options(6, 2, strategy, 0.1, 5)));
    World world(sc);
    const int requests = run_expecting_every_request_accepted(sc, world);
    EXPECT_EQ(requests, 5);
    for (const auto& [robot, v] : world.recording().verdict) EXPECT_TRUE(v.satisfied) << robot;
    const std::optional<Tick> end = exchange_end_tick(sc, world.recording());
    ASSERT_TRUE(end.has_value());
    EXPECT_LE(*end, scenario_sweep(sc, false)->t_worst);
  }
}

}  // namespace
}  // namespace mitl
