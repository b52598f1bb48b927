// The run journal (mitl/journal/journal_writer.hpp, journal_reader.hpp, journal_recorder.hpp):
// the trace rebuilt from a complete journal is the run's trace byte for byte, the rounds read
// back are the rounds the loop held, and every cut of the file (a world killed at any moment)
// rebuilds a trace that passes check_trace(), covers a prefix of the run's ticks and events,
// and whose decided verdicts agree with the whole run's.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "mitl/agents/make_agent.hpp"
#include "mitl/formula/verdict.hpp"
#include "mitl/journal/journal_reader.hpp"
#include "mitl/journal/journal_writer.hpp"
#include "mitl/journal/mcap_reader.hpp"
#include "mitl/trace/trace.hpp"
#include "mitl/trace/trace_reader.hpp"
#include "mitl/world/journal_recorder.hpp"
#include "mitl/world/lockstep.hpp"
#include "support/journal_support.hpp"
#include "support/random_scenario.hpp"
#include "support/soundness_scenario.hpp"

namespace mitl {
namespace {

namespace fs = std::filesystem;
const std::string kRoot = MITL_SOURCE_DIR;

using testing::slurp;
struct TempDir : testing::TempDir {
  TempDir() : testing::TempDir("mitl_journal_test") {}
};

struct Journaled {
  std::string trace;                 ///< write_trace of the run
  Recording recording;               ///< the world's
  std::vector<JournalRound> rounds;  ///< as the loop held them
  fs::path journal;
  std::vector<std::uint64_t> flush_sizes;  ///< the file's size after every flush
};

/// Runs `sc` over the in-memory bus with a journal at `path`, flushed every `flush_every` ticks
/// besides the recorder's timed flushes, so that a run of a few milliseconds still has many
/// chunks to cut between.
Journaled run_journaled(const Scenario& sc, const std::string& yaml, const fs::path& path, const WorldFaults& faults = {},
                        Lookahead lookahead = Lookahead::On, int flush_every = 7) {
  const JournalHeader h = testing::journal_header(sc, yaml, faults, "journal_test", lookahead == Lookahead::On);
  auto w = JournalWriter::create(path.string(), sc, h);
  EXPECT_TRUE(w.ok());
  Journaled out;
  out.journal = path;
  {
    JournalPolicy policy;
    policy.flush_ticks = flush_every;
    JournalRecorder recorder(*w.value(), policy);
    LoopOptions loop;
    loop.lookahead = lookahead;
    recorder.attach(loop);
    // Wrap the recorder's round callback to keep what the loop held.
    RoundCallback journal_round = loop.on_round;
    loop.on_round = [&](Tick t, const std::map<std::string, Observation>& o, const std::map<std::string, Decision>& d) {
      out.rounds.push_back(JournalRound{t, o, d});
      journal_round(t, o, d);
    };
    World world(sc, faults);
    InMemoryBus bus = in_memory_bus_for(sc);
    run_world(world, bus, [&](const World& wd) { recorder.on_tick(wd); }, loop);
    out.recording = world.recording();
    out.trace = write_trace(sc, world.recording(), RunInfo{"{\"transport\":\"in-memory\"}"});
    EXPECT_TRUE(recorder.finish(world, RunInfo{"{\"transport\":\"in-memory\"}"}));
  }
  return out;
}

Scenario load(const std::string& yaml) {
  auto sc = load_scenario(yaml, "test.yaml");
  EXPECT_TRUE(sc.ok()) << sc.error().format();
  return sc.value();
}

/// The offsets just after each complete top-level record of an MCAP file: every place a
/// writer killed between two write(2) calls can leave the file, plus cuts inside records.
std::vector<std::size_t> cut_points(const std::string& bytes, std::mt19937_64& rng, int random_cuts) {
  std::vector<std::size_t> cuts;
  std::size_t at = 8;
  while (at + 9 <= bytes.size()) {
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(static_cast<unsigned char>(bytes[at + 1 + static_cast<std::size_t>(i)])) << (8 * i);
    at += 9 + static_cast<std::size_t>(len);
    if (at <= bytes.size()) cuts.push_back(at);
  }
  for (int i = 0; i < random_cuts; ++i) cuts.push_back(8 + rng() % (bytes.size() - 8));
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  return cuts;
}

/// Checks a cut journal against the whole run.
void expect_cut_is_a_prefix(const fs::path& cut, const Journaled& full, const std::string& what) {
  auto j = read_journal(cut.string());
  if (!j.ok()) {
    // Only a cut before /mitl/run is complete has nothing to rebuild.
    EXPECT_NE(j.error().message.find("before the run started"), std::string::npos) << what << ": " << j.error().format();
    return;
  }
  const Journal& got = j.value();
  const std::string text = journal_trace(got);
  const TraceProblems problems = check_trace(text);
  EXPECT_TRUE(problems.problems.empty()) << what << ": " << (problems.problems.empty() ? "" : problems.problems.front());
  const Tick full_ticks = full.recording.paths.begin()->second.ticks();
  ASSERT_LE(got.ticks, full_ticks) << what;
  // Paths: the whole run's cells at every covered tick.
  for (const auto& [robot, path] : got.recording.paths) {
    const TimedPath& whole = full.recording.paths.at(robot);
    ASSERT_EQ(path.ticks(), got.ticks) << what;
    for (const auto& ch : path.changes()) EXPECT_EQ(whole.at(ch.tick), ch.cell) << what << " " << robot << " tick " << ch.tick;
    for (const auto& ch : whole.changes()) {
      if (ch.tick < got.ticks) {
        EXPECT_EQ(path.at(ch.tick), ch.cell) << what << " " << robot << " tick " << ch.tick;
      }
    }
  }
  // Events: a prefix of the whole run's, all those of the ticks before the last covered one
  // (at the last tick T the messages sent at T are in, the reports of the decisions for T not:
  // the world had not applied them).
  const auto& all = full.recording.events;
  ASSERT_LE(got.recording.events.size(), all.size()) << what;
  EXPECT_TRUE(std::equal(got.recording.events.begin(), got.recording.events.end(), all.begin())) << what;
  if (got.recording.events.size() < all.size()) {
    EXPECT_GE(all[got.recording.events.size()].tick, got.ticks - 1) << what << ": an event of a covered tick is missing";
  }
  // Rounds: a prefix of those held.
  ASSERT_LE(got.rounds.size(), full.rounds.size()) << what;
  for (std::size_t i = 0; i < got.rounds.size(); ++i) EXPECT_EQ(got.rounds[i], full.rounds[i]) << what << " round " << i;
  // Verdicts: a decided term agrees with the whole run.
  for (const auto& [robot, v] : got.recording.verdict) {
    const RobotVerdict& whole = full.recording.verdict.at(robot);
    ASSERT_EQ(v.terms.size(), whole.terms.size());
    for (std::size_t i = 0; i < v.terms.size(); ++i)
      if (!v.terms[i].undecided) {
        EXPECT_EQ(v.terms[i].satisfied, whole.terms[i].satisfied) << what << " " << robot << " term " << i;
      }
    if (!v.undecided) {
      EXPECT_EQ(v.satisfied, whole.satisfied) << what << " " << robot;
    }
  }
  if (got.complete) {
    EXPECT_EQ(text, full.trace) << what;
  } else {
    EXPECT_TRUE(got.recording.truncated) << what;
  }
}

TEST(Journal, ACompleteJournalRebuildsTheTraceByteForByte) {
  TempDir dir;
  for (const std::string name : {"paper_case_study", "two_robots_small", "three_agile", "chebyshev_no_fly"}) {
    const std::string yaml = slurp(kRoot + "/deploy/scenarios/" + name + ".yaml");
    const Scenario sc = load(yaml);
    for (const Lookahead mode : {Lookahead::On, Lookahead::Off}) {
      WorldFaults f;
      f.loss = 0.2;
      f.seed = 3;
      f.delay["R1"] = 2;
      const Journaled run = run_journaled(sc, yaml, dir.path / (name + ".mcap"), f, mode);
      auto j = read_journal(run.journal.string());
      ASSERT_TRUE(j.ok()) << j.error().format();
      EXPECT_TRUE(j.value().complete);
      EXPECT_EQ(journal_trace(j.value()), run.trace) << name;
      EXPECT_EQ(j.value().rounds, run.rounds) << name;
      EXPECT_EQ(j.value().header.delay, f.delay);
      EXPECT_EQ(j.value().header.lookahead, mode == Lookahead::On);
    }
  }
}

TEST(Journal, EveryCutRebuildsAPrefixOfTheRun) {
  TempDir dir;
  std::mt19937_64 rng(11);
  const std::string yaml = slurp(kRoot + "/deploy/scenarios/paper_case_study.yaml");
  const Scenario sc = load(yaml);
  const Journaled run = run_journaled(sc, yaml, dir.path / "case.mcap");
  const std::string bytes = slurp(run.journal);
  for (const std::size_t cut : cut_points(bytes, rng, 40)) {
    const fs::path p = dir.path / "cut.mcap";
    std::ofstream(p, std::ios::binary) << bytes.substr(0, cut);
    expect_cut_is_a_prefix(p, run, "cut at " + std::to_string(cut) + " of " + std::to_string(bytes.size()));
  }
}

TEST(Journal, RandomScenariosCutAtRandomRebuildPrefixes) {
  TempDir dir;
  const int runs = std::getenv("MITL_JOURNAL_RUNS") ? std::atoi(std::getenv("MITL_JOURNAL_RUNS")) : 40;
  std::mt19937_64 rng(5);
  for (int seed = 1; seed <= runs; ++seed) {
    testing::SoundnessOptions o;
    o.agiles = 1 + seed % 3;
    const std::string yaml = testing::soundness_scenario_yaml(static_cast<std::uint64_t>(seed), o);
    const Scenario sc = load(yaml);
    WorldFaults f;
    f.loss = seed % 4 == 0 ? 0.3 : 0;
    f.seed = static_cast<std::uint64_t>(seed);
    const Journaled run = run_journaled(sc, yaml, dir.path / "r.mcap", f);
    auto whole = read_journal(run.journal.string());
    ASSERT_TRUE(whole.ok()) << whole.error().format();
    EXPECT_EQ(journal_trace(whole.value()), run.trace) << "seed " << seed;
    const std::string bytes = slurp(run.journal);
    for (int k = 0; k < 6; ++k) {
      const std::size_t cut = 8 + rng() % (bytes.size() - 8);
      const fs::path p = dir.path / "cut.mcap";
      std::ofstream(p, std::ios::binary) << bytes.substr(0, cut);
      expect_cut_is_a_prefix(p, run, "seed " + std::to_string(seed) + " cut at " + std::to_string(cut));
    }
  }
}

// Rule: live tasks (World::give_task) are journaled in the order given, in their tick's batch
// and in the observation that carried each: a complete journal rebuilds the trace, tasks
// section included, byte for byte, and its rounds hand the tasks to their robots again.
TEST(Journal, LiveTasksAreJournaledAndComeBackInOrder) {
  TempDir dir;
  const std::string online = slurp(fs::path(kRoot) / "deploy/scenarios/case_study_online.yaml");
  const Scenario with = load(online);
  ASSERT_EQ(with.tasks.size(), 4u);
  // The file without its tasks: an operator gives them instead, at their arrivals.
  const std::string yaml = online.substr(0, online.find("\ntasks:")) + "\n";
  const Scenario bare = load(yaml);
  ASSERT_TRUE(bare.tasks.empty());
  JournalHeader h = testing::journal_header(bare, yaml, {}, "journal_test");
  h.end_tick = default_end_tick(with);
  const fs::path path = dir.path / "live.mcap";
  std::string trace;
  {
    auto w = JournalWriter::create(path.string(), bare, h);
    ASSERT_TRUE(w.ok());
    JournalRecorder recorder(*w.value(), JournalPolicy{});
    LoopOptions loop;
    recorder.attach(loop);
    std::size_t next = 0;
    loop.give_tasks = [&](World& world) {
      for (; next < with.tasks.size() && with.tasks[next].at == world.tick(); ++next)
        ASSERT_TRUE(world.give_task(with.tasks[next].robot, with.tasks[next].mission).ok());
    };
    World world(bare, {}, h.end_tick);
    InMemoryBus bus = in_memory_bus_for(bare);
    run_world(world, bus, [&](const World& wd) { recorder.on_tick(wd); }, loop);
    EXPECT_EQ(next, with.tasks.size());
    trace = write_trace(world.scenario(), world.recording(), RunInfo{"{}"});
    ASSERT_TRUE(recorder.finish(world, RunInfo{"{}"}));
  }
  auto j = read_journal(path.string());
  ASSERT_TRUE(j.ok()) << j.error().format();
  EXPECT_EQ(journal_trace(j.value()), trace);
  ASSERT_EQ(j.value().given.size(), 4u);
  std::size_t carried = 0;
  for (const JournalRound& r : j.value().rounds)
    for (const auto& [robot, o] : r.observations)
      for (const std::string& t : o.tasks) {
        ++carried;
        EXPECT_TRUE(std::any_of(with.tasks.begin(), with.tasks.end(), [&](const TaskSpec& s) {
          return s.robot == robot && s.mission == t && s.at == r.tick;
        })) << robot << " at " << r.tick << ": " << t;
      }
  EXPECT_EQ(carried, 4u);
  // The same run from the scenario that has the tasks: the same trace.
  World plain(with);
  InMemoryBus bus = in_memory_bus_for(with);
  run_world(plain, bus);
  EXPECT_EQ(write_trace(with, plain.recording(), RunInfo{"{}"}), trace);
}

TEST(Journal, DamagedOrForeignFilesAreErrorsNamingTheFile) {
  TempDir dir;
  const fs::path p = dir.path / "x.mcap";
  std::ofstream(p, std::ios::binary) << "{\"format\": \"mitl-trace/1\"}";
  auto j = read_journal(p.string());
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.error().file, p.string());
  EXPECT_FALSE(read_journal((dir.path / "missing.mcap").string()).ok());
  // An MCAP file of someone else's: no /mitl/run.
  {
    auto w = mcap::McapWriter::create(p.string(), "", "other");
    ASSERT_TRUE(w.ok());
    const auto c = w.value()->add_channel("/chatter", "json", 0);
    w.value()->write(c, 0, 0, "{}");
    ASSERT_TRUE(w.value()->close());
  }
  j = read_journal(p.string());
  ASSERT_FALSE(j.ok());
  EXPECT_NE(j.error().message.find("/mitl/run"), std::string::npos) << j.error().message;
}

TEST(Journal, TruncatedVerdictsAreUndecidedOnlyWhereTheFutureMatters) {
  // R1 must be at (0,0) during [2,4] and reach (0,3) within [0,20]; the run is cut at tick 10.
  const std::string yaml = R"yaml(name: so-far
ticks_per_unit: 1
map: |
  ....
regions:
  A: {rows: [0, 0], cols: [0, 3]}
robots:
  R1: {kind: heavy, start: [0, 0], region: A, sensing_radius: 1, mission: "G[2,4] R1@(0,0) & F[0,20] R1@(0,3) & F[12,14] R1@(0,1) & G[8,30] R1@(0,2)"}
  R0: {kind: agile, start: [0, 3], sensing_radius: 2, hatch: 2}
)yaml";
  const Scenario sc = load(yaml);
  std::map<std::string, TimedPath> paths;
  // At (0,0) through tick 5, then (0,1) at 6, (0,2) from 7 to 10: ticks 0..10.
  paths["R1"] = TimedPath({Cell{0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 0}, {0, 1}, {0, 2}, {0, 2}, {0, 2}, {0, 2}});
  paths["R0"] = TimedPath(std::vector<Cell>(11, Cell{0, 3}));
  const auto v = evaluate_missions_so_far(sc, paths).at("R1");
  ASSERT_EQ(v.terms.size(), 4u);
  EXPECT_FALSE(v.terms[0].undecided);  // G[2,4]: over by tick 10, held
  EXPECT_TRUE(v.terms[0].satisfied);
  EXPECT_TRUE(v.terms[1].undecided);   // F[0,20] (0,3): not met yet, window open
  EXPECT_TRUE(v.terms[2].undecided);   // F[12,14]: not open yet
  EXPECT_TRUE(v.terms[3].undecided);   // G[8,30]: holding so far, window open
  EXPECT_TRUE(v.undecided);
  EXPECT_FALSE(v.satisfied);
  // One tick later at (0,3): the F is met, the G failed (violated for good).
  paths["R1"].push_back(Cell{0, 3});
  paths["R0"].push_back(Cell{0, 3});
  const auto w = evaluate_missions_so_far(sc, paths).at("R1");
  EXPECT_FALSE(w.terms[1].undecided);
  EXPECT_TRUE(w.terms[1].satisfied);
  EXPECT_FALSE(w.terms[3].undecided);
  EXPECT_FALSE(w.terms[3].satisfied);
  EXPECT_FALSE(w.undecided);  // violated, whatever comes
  EXPECT_FALSE(w.satisfied);
}

}  // namespace
}  // namespace mitl
