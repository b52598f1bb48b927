// Restarts in one process (docs/design.md §4, "Restarts and resuming"): agents are deterministic
// and the world is the only source of their inputs, so a robot's agent replaced mid-run by a
// fresh one caught up with the old one's observations, and a world rebuilt from its journal's
// rounds, continue the run exactly: the trace equals the trace of the run without restarts.
// The same catch-up (agent_history.hpp) and replay (replay_bus.hpp) serve the processes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "mitl/agents/make_agent.hpp"
#include "mitl/formula/verdict.hpp"
#include "mitl/journal/journal_reader.hpp"
#include "mitl/journal/journal_writer.hpp"
#include "mitl/runtime/replay_bus.hpp"
#include "mitl/trace/trace.hpp"
#include "mitl/world/journal_recorder.hpp"
#include "mitl/world/lockstep.hpp"
#include "support/journal_support.hpp"
#include "support/soundness_scenario.hpp"

namespace mitl {
namespace {

namespace fs = std::filesystem;
const RunInfo kRun{"{\"transport\":\"in-memory\"}"};

int runs_from_env(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v ? std::atoi(v) : fallback;
}

/// The seed of the restart moments and cut points: MITL_RESTART_SEED, else `fallback`.
std::uint64_t seed_from_env(std::uint64_t fallback) {
  const char* v = std::getenv("MITL_RESTART_SEED");
  return v ? std::strtoull(v, nullptr, 10) : fallback;
}

struct TempDir : testing::TempDir {
  TempDir() : testing::TempDir("mitl_restart_test") {}
};

std::string plain_run(const Scenario& sc, const WorldFaults& f) {
  World world(sc, f);
  InMemoryBus bus = in_memory_bus_for(sc);
  run_world(world, bus);
  return write_trace(sc, world.recording(), kRun);
}

/// A bus whose agents can be restarted, as processes are.
InMemoryBus restartable_bus(const Scenario& sc) {
  InMemoryBus bus = in_memory_bus_for(sc);
  bus.enable_restarts([sc](const std::string& robot) {
    auto a = make_agent(sc, robot);
    a->prepare();
    return a;
  });
  return bus;
}

Scenario scenario_of(std::uint64_t seed, std::string& yaml) {
  testing::SoundnessOptions o;
  o.agiles = 1 + static_cast<int>(seed % 3);
  yaml = testing::soundness_scenario_yaml(seed, o);
  auto sc = load_scenario(yaml, "restart.yaml");
  EXPECT_TRUE(sc.ok()) << sc.error().format();
  return sc.value();
}

TEST(Restart, AgentsRestartedAtRandomTicksLeaveTheTraceUnchanged) {
  const int runs = runs_from_env("MITL_RESTART_RUNS", 200);
  std::mt19937_64 rng(seed_from_env(19));
  int restarts = 0;
  for (int seed = 1; seed <= runs; ++seed) {
    std::string yaml;
    const Scenario sc = scenario_of(static_cast<std::uint64_t>(seed), yaml);
    WorldFaults f;
    f.loss = seed % 5 == 0 ? 0.25 : 0;
    f.seed = static_cast<std::uint64_t>(seed);
    const std::string plain = plain_run(sc, f);
    // Restart 1-4 random robots at random ticks of the run.
    World world(sc, f);
    InMemoryBus bus = restartable_bus(sc);
    std::map<Tick, std::string> at;
    for (int k = 1 + static_cast<int>(rng() % 4); k > 0; --k)
      at[static_cast<Tick>(rng() % static_cast<std::uint64_t>(world.end_tick()))] =
          sc.robots[rng() % sc.robots.size()].name;
    run_world(world, bus, [&](const World& w) {
      auto it = at.find(w.tick());
      if (it == at.end()) return;
      const std::string problem = bus.restart(it->second);
      EXPECT_EQ(problem, "") << "seed " << seed << ": " << it->second << " at tick " << w.tick();
      ++restarts;
    });
    EXPECT_EQ(write_trace(sc, world.recording(), kRun), plain) << "seed " << seed << ": restarts changed the run";
  }
  EXPECT_GT(restarts, runs);  // at least one per run on average: the property was exercised
}

TEST(Restart, AFreshAgentThatDivergesIsNotTakenOn) {
  std::string yaml;
  const Scenario sc = scenario_of(3, yaml);
  World world(sc);
  InMemoryBus bus = in_memory_bus_for(sc);
  // The "fresh" agent is another robot's: its decisions cannot be the ones recorded.
  const std::string victim = sc.robots.back().name, other = sc.robots.front().name;
  bus.enable_restarts([&](const std::string&) { return make_agent(sc, other); });
  bool tried = false;
  run_world(world, bus, [&](const World& w) {
    if (tried || w.tick() < 20) return;
    tried = true;
    EXPECT_NE(bus.restart(victim), "");
  });
  EXPECT_TRUE(tried);
  EXPECT_EQ(write_trace(sc, world.recording(), kRun), plain_run(sc, {})) << "the old agent stays on";
}

/// A run of `sc` with its journal at `path`, flushed every 3 ticks (many places to cut).
std::string journaled_run(const Scenario& sc, const std::string& yaml, const WorldFaults& f, const fs::path& path) {
  const JournalHeader h = testing::journal_header(sc, yaml, f, "restart_test");
  auto w = JournalWriter::create(path.string(), sc, h);
  EXPECT_TRUE(w.ok());
  JournalPolicy policy;
  policy.flush_ticks = 3;
  JournalRecorder recorder(*w.value(), policy);
  LoopOptions loop;
  recorder.attach(loop);
  World world(sc, f);
  InMemoryBus bus = in_memory_bus_for(sc);
  run_world(world, bus, [&](const World& wd) { recorder.on_tick(wd); }, loop);
  EXPECT_TRUE(recorder.finish(world, kRun));
  return write_trace(sc, world.recording(), kRun);
}

/// The world resumed from `journal` (cut anywhere) with fresh agents that catch up through the
/// replayed rounds, and agents restarted at `restart_at` ticks after that: its trace.
std::size_t g_replayed = 0;  // rounds replayed over all resumed runs: the property was exercised

std::string resumed_run(const Journal& j, const std::map<Tick, std::string>& restart_at = {}) {
  WorldFaults f;
  f.loss = j.header.loss;
  f.seed = j.header.seed;
  f.delay = j.header.delay;
  World world(j.scenario, f);
  for (const std::string& r : j.header.never_joined) world.drop(r, "never joined");
  InMemoryBus live = restartable_bus(j.scenario);
  ReplayBus bus(j.rounds, live, ReplayBus::Agents::CatchUp);
  LoopOptions loop;
  loop.lookahead = j.header.lookahead ? Lookahead::On : Lookahead::Off;
  loop.lockstep_from = j.header.lockstep_from;
  run_world(world, bus, [&](const World& w) {
    auto it = restart_at.find(w.tick());
    if (it != restart_at.end() && !bus.replaying()) {
      EXPECT_EQ(live.restart(it->second), "");
    }
  }, loop);
  EXPECT_EQ(bus.replayed(), j.rounds.size());
  g_replayed += bus.replayed();
  return write_trace(j.scenario, world.recording(), kRun);
}

TEST(Restart, AWorldResumedFromAJournalCutAnywhereGivesTheUninterruptedTrace) {
  TempDir dir;
  const int runs = runs_from_env("MITL_RESTART_RUNS", 200);
  std::mt19937_64 rng(seed_from_env(23));
  int resumed = 0;
  for (int seed = 1; seed <= runs; ++seed) {
    std::string yaml;
    const Scenario sc = scenario_of(static_cast<std::uint64_t>(seed) + 1000, yaml);
    WorldFaults f;
    f.loss = seed % 4 == 0 ? 0.3 : 0;
    f.seed = static_cast<std::uint64_t>(seed);
    const fs::path path = dir.path / "run.mcap";
    const std::string uninterrupted = journaled_run(sc, yaml, f, path);
    const std::string bytes = testing::slurp(path);
    // The world dies at a random byte of its journal; it is resumed from what was written,
    // and now and then a robot's process dies later in the resumed run.
    const std::size_t cut = 8 + rng() % (bytes.size() - 8);
    const fs::path cut_path = dir.path / "cut.mcap";
    std::ofstream(cut_path, std::ios::binary) << bytes.substr(0, cut);
    auto j = read_journal(cut_path.string());
    if (!j.ok()) continue;  // cut before the run started: there is nothing to resume
    std::map<Tick, std::string> restarts;
    if (seed % 3 == 0) restarts[j.value().ticks + static_cast<Tick>(rng() % 50)] = sc.robots[rng() % sc.robots.size()].name;
    EXPECT_EQ(resumed_run(j.value(), restarts), uninterrupted)
        << "seed " << seed << ": resumed at tick " << j.value().ticks - 1 << " after " << j.value().rounds.size() << " rounds";
    ++resumed;
  }
  EXPECT_GT(resumed, runs / 2);
  EXPECT_GT(g_replayed, static_cast<std::size_t>(resumed) * 2) << "the resumed runs replayed almost nothing";
}

TEST(Restart, AJournalOfAnotherRunIsRefusedWhenReplayed) {
  TempDir dir;
  std::string yaml_a, yaml_b;
  const Scenario a = scenario_of(7, yaml_a);
  (void)journaled_run(a, yaml_a, {}, dir.path / "a.mcap");
  auto j = read_journal((dir.path / "a.mcap").string());
  ASSERT_TRUE(j.ok());
  ASSERT_FALSE(j.value().rounds.empty());
  // The same rounds replayed against another loss pattern: the rounds asked differ.
  Journal other = j.value();
  other.header.loss = 0.9;
  other.header.seed = 99;
  EXPECT_THROW((void)resumed_run(other), InvalidState);
}

}  // namespace
}  // namespace mitl
