// Rounds only when something can change (docs/design.md §3.6): a run that takes the agents'
// promises must record exactly what the plain lockstep records, on every kind of scenario and
// fault, while asking the agents far less often.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "mitl/agents/make_agent.hpp"
#include "mitl/model/scenario_generator.hpp"
#include "mitl/trace/trace.hpp"
#include "mitl/world/lockstep.hpp"
#include "support/random_scenario.hpp"
#include "support/soundness_scenario.hpp"

namespace mitl {
namespace {

const std::string kRoot = MITL_SOURCE_DIR;

struct Run {
  std::string trace;
  LoopStats stats;
};

Run simulate(const Scenario& sc, Lookahead mode, const WorldFaults& faults = {}) {
  World world(sc, faults);
  InMemoryBus bus = in_memory_bus_for(sc);
  const LoopStats stats = run_world(world, bus, {}, mode);
  return {write_trace(sc, world.recording(), RunInfo{"{}"}), stats};
}

/// Runs `sc` both ways and expects one trace; returns the two loop statistics.
std::pair<LoopStats, LoopStats> expect_same_run(const Scenario& sc, const std::string& what,
                                                const WorldFaults& faults = {}) {
  const Run off = simulate(sc, Lookahead::Off, faults);
  const Run on = simulate(sc, Lookahead::On, faults);
  EXPECT_EQ(on.trace, off.trace) << what << ": the run with promises recorded something else";
  EXPECT_EQ(on.stats.ticks, off.stats.ticks) << what;
  EXPECT_LE(on.stats.rounds, off.stats.rounds) << what;
  EXPECT_TRUE(check_trace(on.trace).problems.empty()) << what;
  return {off.stats, on.stats};
}

TEST(Lookahead, ShippedScenariosGiveTheLockstepTraceWithFewerRounds) {
  for (const std::string name : {"paper_case_study", "two_robots_small", "single_robot", "chebyshev_no_fly"}) {
    auto sc = load_scenario_file(kRoot + "/deploy/scenarios/" + name + ".yaml");
    ASSERT_TRUE(sc.ok()) << sc.error().format();
    for (const ExchangeMode mode : {ExchangeMode::Paper, ExchangeMode::Eager}) {
      const auto [off, on] = expect_same_run(with_exchange(sc.value(), mode), name);
      EXPECT_EQ(off.rounds, off.ticks) << name << ": without promises every tick is a round";
      // The case study's heavy robots sit in their regions for most of the run.
      if (name == "paper_case_study") {
        EXPECT_LT(on.rounds * 4, off.rounds) << on.rounds << " of " << off.rounds;
      }
    }
  }
}

TEST(Lookahead, FaultsKeepTheirMeaning) {
  auto sc = load_scenario_file(kRoot + "/deploy/scenarios/paper_case_study.yaml");
  ASSERT_TRUE(sc.ok());
  for (const double loss : {0.1, 0.3, 0.6}) {
    WorldFaults f;
    f.loss = loss;
    f.seed = 7;
    expect_same_run(sc.value(), "loss " + std::to_string(loss), f);
  }
  for (const int delay : {1, 3, 20}) {
    WorldFaults f;
    f.delay["R2"] = delay;
    f.delay["R0"] = delay / 2;
    expect_same_run(sc.value(), "delay " + std::to_string(delay), f);
  }
}

/// Seeds first_seed() .. first_seed() + runs - 1, from MITL_LOOKAHEAD_SEED (default 1) and
/// MITL_LOOKAHEAD_RUNS (default `fallback`): other seeds, same property, e.g. for a long run.
std::vector<std::uint64_t> seeds(int fallback) {
  const char* first = std::getenv("MITL_LOOKAHEAD_SEED");
  const char* runs = std::getenv("MITL_LOOKAHEAD_RUNS");
  const std::uint64_t from = first ? std::strtoull(first, nullptr, 10) : 1;
  const int n = runs ? std::max(1, std::atoi(runs)) : fallback;
  std::vector<std::uint64_t> out;
  for (int i = 0; i < n; ++i) out.push_back(from + static_cast<std::uint64_t>(i));
  return out;
}

TEST(Lookahead, RandomScenariosGiveTheLockstepTrace) {
  for (const std::uint64_t seed : seeds(40)) {
    auto sc = load_scenario(testing::random_scenario_yaml(seed), "random.yaml");
    ASSERT_TRUE(sc.ok()) << sc.error().format();
    WorldFaults f;
    f.loss = seed % 3 == 0 ? 0.2 : 0;
    f.seed = seed;
    // A delayed delivery makes its tick non-quiet for the recipient only.
    if (seed % 4 == 1) f.delay[sc->robots.back().name] = static_cast<int>(1 + seed % 5);
    expect_same_run(sc.value(), "random seed " + std::to_string(seed), f);
    if (HasFailure()) return;
  }
  for (const std::uint64_t seed : seeds(40)) {
    testing::SoundnessOptions o;
    o.tight = seed % 2 == 0;
    auto sc = load_scenario(testing::soundness_scenario_yaml(seed, o), "soundness.yaml");
    ASSERT_TRUE(sc.ok()) << sc.error().format();
    expect_same_run(sc.value(), "soundness seed " + std::to_string(seed));
    if (HasFailure()) return;
  }
}

TEST(Lookahead, ScaleFamilyGivesTheLockstepTrace) {
  // Many robots at once: promise queues, link changes and mail of several robots in one tick.
  for (const std::uint64_t seed : seeds(6)) {
    GeneratorOptions o;
    o.robots = 6 + static_cast<int>(seed % 4) * 3;
    o.region_rows = o.region_cols = 4 + static_cast<int>(seed % 3);
    o.obstacles = seed % 2 == 0 ? 0.15 : 0;
    o.seed = seed;
    o.collab = seed % 3 == 0 ? GeneratedCollab::Task : GeneratedCollab::Meet;
    o.exchange = seed % 4 == 3 ? ExchangeMode::Eager : ExchangeMode::Paper;
    auto gen = generate_scenario(o);
    ASSERT_TRUE(gen.ok()) << gen.error().format();
    auto sc = load_scenario(gen->yaml, "generated.yaml");
    ASSERT_TRUE(sc.ok()) << sc.error().format();
    WorldFaults f;
    f.loss = seed % 2 == 1 ? 0.3 : 0;
    f.seed = seed;
    const auto [off, on] = expect_same_run(sc.value(), "generated seed " + std::to_string(seed), f);
    EXPECT_LT(on.rounds * 4, off.rounds) << "seed " << seed << ": lookahead should skip most ticks";
    if (HasFailure()) return;
  }
}

/// Asks nobody unless it must; records which robots each round asked.
class RecordingBus final : public AgentBus {
 public:
  explicit RecordingBus(InMemoryBus inner) : inner_(std::move(inner)) {}
  std::map<std::string, Decision> round(Tick tick, const std::map<std::string, Observation>& observations) override {
    for (const auto& [name, o] : observations) asked[name].push_back(tick);
    return inner_.round(tick, observations);
  }
  void finish(Tick t) override { inner_.finish(t); }
  std::vector<std::string> due(Tick) override { return due_list; }

  std::map<std::string, std::vector<Tick>> asked;
  std::vector<std::string> due_list;

 private:
  InMemoryBus inner_;
};

TEST(Lookahead, ARobotTheBusSaysIsDueIsAskedEveryTickAndTheTraceStays) {
  auto sc = load_scenario_file(kRoot + "/deploy/scenarios/paper_case_study.yaml");
  ASSERT_TRUE(sc.ok());
  const std::string plain = simulate(sc.value(), Lookahead::Off).trace;
  World world(sc.value());
  RecordingBus bus(in_memory_bus_for(sc.value()));
  bus.due_list = {"R3"};
  run_world(world, bus, {}, Lookahead::On);
  EXPECT_EQ(write_trace(sc.value(), world.recording(), RunInfo{"{}"}), plain);
  EXPECT_EQ(static_cast<Tick>(bus.asked["R3"].size()), world.tick()) << "R3 was due at every tick";
  EXPECT_LT(bus.asked["R1"].size(), bus.asked["R3"].size());
}

TEST(Lookahead, ARobotInLockstepFromATickIsAskedAtEveryTickAfterIt) {
  auto sc = load_scenario_file(kRoot + "/deploy/scenarios/paper_case_study.yaml");
  ASSERT_TRUE(sc.ok());
  const std::string plain = simulate(sc.value(), Lookahead::Off).trace;
  World world(sc.value());
  RecordingBus bus(in_memory_bus_for(sc.value()));
  LoopOptions options;
  options.lockstep_from["R3"] = 200;
  run_world(world, bus, {}, options);
  EXPECT_EQ(write_trace(sc.value(), world.recording(), RunInfo{"{}"}), plain);
  const auto& asked = bus.asked["R3"];
  const auto first = std::find(asked.begin(), asked.end(), Tick{200});
  ASSERT_NE(first, asked.end()) << "R3 was not asked at tick 200";
  EXPECT_EQ(asked.end() - first, world.tick() - 200) << "R3 skipped a tick after 200";
  EXPECT_LT(first - asked.begin(), 200) << "R3 was asked at every tick before 200 too";
}

TEST(Lookahead, AgentsStepThroughSkippedTicksAsIfTheyHadBeenQuiet) {
  // One agent driven by hand: the decision after a gap equals the one of the agent that saw
  // every quiet tick.
  auto sc = load_scenario_file(kRoot + "/deploy/scenarios/paper_case_study.yaml");
  ASSERT_TRUE(sc.ok());
  for (const std::string robot : {"R0", "R1", "R3"}) {
    auto every = make_agent(sc.value(), robot);
    auto gaps = make_agent(sc.value(), robot);
    const Cell start = sc.value().robot(robot)->start;
    Observation o{0, start, {}, {}, {}};
    Decision d_every = every->step(o);
    Decision d_gaps = gaps->step(o);
    ASSERT_EQ(d_every, d_gaps);
    Cell cell = d_every.next;
    for (Tick t = 1; t < 300; ++t) {
      const Decision e = every->step(Observation{t, cell, {}, {}, {}});
      if (t <= d_gaps.quiet_until && t % 50 != 0) {
        EXPECT_TRUE(e.outbox.empty() && e.reports.empty()) << robot << " tick " << t;
        EXPECT_EQ(e.next, d_gaps.promised_next(t)) << robot << " broke its promise at tick " << t;
      } else {
        d_gaps = gaps->step(Observation{t, cell, {}, {}, {}});
        EXPECT_EQ(d_gaps, e) << robot << " tick " << t << ": after a gap";
      }
      cell = e.next;
    }
  }
}

}  // namespace
}  // namespace mitl
