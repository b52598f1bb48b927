// `mitl sim`: the whole decentralized method in one process over the in-memory bus.
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>

#include "cli_support.hpp"
#include "command.hpp"
#include "mitl/agents/make_agent.hpp"
#include "mitl/formula/verdict.hpp"
#include "mitl/journal/journal_reader.hpp"
#include "mitl/journal/journal_writer.hpp"
#include "mitl/runtime/replay_bus.hpp"
#include "mitl/world/journal_recorder.hpp"
#include "mitl/world/lockstep.hpp"
#include "mitl/trace/trace.hpp"
#include "run_summary.hpp"
#include "trace_reader.hpp"

namespace mitl::cli {
namespace {

struct SimOptions {
  std::string scenario;
  std::string out;
  std::string exchange;
  std::string agile_strategy;
  double loss = 0;
  std::uint64_t seed = 1;
  std::string lookahead = "on";
  bool journal_sync = false;
  bool no_journal = false;
  int journal_ms = 50;
  std::string resume;
  std::string tasks_from;
  std::string arrivals;  ///< "poisson:RATE": online tasks drawn from --seed (task_arrivals.hpp)
};

/// What one run of `mitl sim` starts from: a scenario file, or a journal to resume.
struct Start {
  Scenario sc;
  WorldFaults faults;
  JournalHeader header;
  LoopOptions loop;
  std::vector<JournalRound> replay;   ///< --resume: the rounds to replay
  nlohmann::ordered_json resumed;     ///< --resume: what was resumed, for "run"
};

Start from_scenario(const SimOptions& o) {
  Start s;
  // With --arrivals the run's scenario is the file plus the tasks drawn for it; it is written
  // to OUT/scenario.yaml (a plain `mitl sim` of that file gives the same trace) and journaled.
  std::string text;
  if (!o.arrivals.empty()) {
    if (!o.tasks_from.empty()) fail("--arrivals and --tasks-from: give one of them");
    text = scenario_text_with_arrivals(o.scenario, o.arrivals, o.seed);
    s.sc = std::move(load_scenario(text, o.scenario).value());
    const std::string copy = (std::filesystem::path(o.out) / "scenario.yaml").string();
    std::ofstream(copy, std::ios::binary) << text;
  } else {
    s.sc = load_or_fail(o.scenario);
    text = read_text_file(o.scenario);
  }
  if (auto bad = first_invalid_formula(s.sc)) fail(*bad);
  if (!o.tasks_from.empty()) {
    s.sc = with_trace_tasks(std::move(s.sc), o.tasks_from, "--tasks-from " + o.tasks_from);
    if (auto bad = first_invalid_formula(s.sc)) fail("--tasks-from " + o.tasks_from + ": " + bad->message);
    s.header.tasks = s.sc.tasks;
  }
  if (!o.exchange.empty()) s.sc = with_exchange(s.sc, exchange_mode_from(o.exchange).value_or(ExchangeMode::Paper));
  if (!o.agile_strategy.empty())
    s.sc.agile_strategy = agile_strategy_from(o.agile_strategy).value_or(AgileStrategy::Partition);
  s.faults.loss = o.loss;
  s.faults.seed = o.seed;
  JournalHeader& h = s.header;
  h.writer = "mitl sim";
  h.scenario_file = o.scenario;
  h.scenario_yaml = text;
  h.exchange = s.sc.exchange;
  h.agile_strategy = s.sc.agile_strategy;
  h.loss = s.faults.loss;
  h.seed = s.faults.seed;
  h.lookahead = o.lookahead != "off";
  h.end_tick = default_end_tick(s.sc);
  s.loop.lookahead = o.lookahead == "off" ? Lookahead::Off : Lookahead::On;
  return s;
}

/// --resume DIR: the run its journal holds, to be replayed and continued (journal_to_resume()).
Start from_journal(const SimOptions& o) {
  auto resumed = journal_to_resume(o.resume);
  if (!resumed) fail(resumed.error());
  Journal& j = resumed.value();
  if (j.complete) throw Exit{0, "--resume " + o.resume + ": the run is complete (its journal has /mitl/end): nothing to resume"};
  const std::string previous = (std::filesystem::path(o.resume) / "run.prev.mcap").string();
  Start s;
  s.sc = j.scenario;
  s.faults.loss = j.header.loss;
  s.faults.seed = j.header.seed;
  s.faults.delay = j.header.delay;
  s.header = j.header;
  s.header.writer = "mitl sim";
  s.loop.lookahead = j.header.lookahead ? Lookahead::On : Lookahead::Off;
  s.loop.lockstep_from = j.header.lockstep_from;
  s.resumed = {{"journal", previous}, {"at_tick", j.ticks - 1}, {"rounds_replayed", j.rounds.size()}};
  s.replay = std::move(j.rounds);
  std::cout << "resuming the run of " << previous << ": " << s.replay.size() << " rounds to replay, up to tick "
            << j.ticks - 1 << " of " << j.header.end_tick << "\n";
  return s;
}

int run_sim(const SimOptions& o) {
  if (o.resume.empty() == o.scenario.empty()) fail("give a scenario file or --resume DIR (not both)");
  const std::string out = o.resume.empty() ? o.out : o.resume;
  if (out.empty()) fail("--out is required");
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) fail("--out: cannot create directory " + out + ": " + ec.message());
  Start s = o.resume.empty() ? from_scenario(o) : from_journal(o);
  const Scenario& sc = s.sc;

  // The clock starts where mitl-world's does once discovery is over: agents built and
  // prepared (their processes do that while they discover each other), the world not yet.
  InMemoryBus agents = in_memory_bus_for(sc);
  // Resuming: the journal's rounds are replayed through fresh agents (their catch-up: each
  // must decide what the journal says), then the run goes on live.
  ReplayBus bus(std::move(s.replay), agents, ReplayBus::Agents::CatchUp);
  // The journal (DIR/run.mcap) is written as the run goes: a run killed half-way leaves what
  // it did on disk, and `mitl trace DIR` rebuilds the trace from it (`mitl sim --resume DIR`
  // continues it).
  const std::string lookahead = s.loop.lookahead == Lookahead::Off ? "off" : "on";
  s.header.run_json = nlohmann::ordered_json{{"transport", "in-memory"}, {"processes", 1}, {"lookahead", lookahead}}.dump();
  const std::string journal_path = (std::filesystem::path(out) / "run.mcap").string();
  std::unique_ptr<JournalWriter> journal;
  std::optional<JournalRecorder> recorder;
  if (!o.no_journal) {
    auto created = JournalWriter::create(journal_path, sc, s.header);
    if (!created) fail("--out: " + created.error().format());
    journal = std::move(created.value());
    JournalPolicy policy;
    policy.sync = o.journal_sync;
    policy.interval = std::chrono::milliseconds(o.journal_ms);
    recorder.emplace(*journal, policy);
    recorder->attach(s.loop);
  }
  const auto t0 = std::chrono::steady_clock::now();
  World world(sc, s.faults);
  for (const std::string& r : s.header.never_joined) world.drop(r, "never joined");
  TickCallback on_tick;
  if (recorder) on_tick = [&](const World& w) { recorder->on_tick(w); };
  LoopStats stats;
  try {
    stats = run_world(world, bus, on_tick, s.loop);
  } catch (const InvalidState& e) {
    if (o.resume.empty()) throw;
    fail("--resume " + o.resume + ": " + e.what());  // the journal is not this build's run
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::ordered_json run = {{"transport", "in-memory"}, {"processes", 1}, {"wall_s", wall},
                                {"lookahead", lookahead}, {"rounds", stats.rounds}, {"agent_steps", stats.agent_steps}};
  if (!s.resumed.is_null()) run["resumed"] = s.resumed;
  if (recorder && !recorder->finish(world, RunInfo{run.dump()})) fail("--out: cannot write the journal " + journal_path);
  const std::string path = (std::filesystem::path(out) / "trace.json").string();
  std::ofstream f(path);
  f << write_trace(sc, world.recording(), RunInfo{run.dump()});
  if (!f) fail("--out: cannot write " + path);
  return print_run_summary(std::cout, sc, world.recording(), path, wall);
}

}  // namespace

Runner add_sim(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* sub = app.add_subcommand("sim", "Run the decentralized method in one process and write a trace");
  sub->add_option("scenario", o->scenario, "Scenario YAML file");
  sub->add_option("--out", o->out, "Output directory for trace.json and the journal run.mcap");
  sub->add_flag("--journal-sync", o->journal_sync, "fdatasync the journal at every flush (survives a machine crash, slower)");
  sub->add_option("--journal-ms", o->journal_ms, "The most that recorded data waits before it reaches the journal file")
      ->check(CLI::Range(1, 100));
  sub->add_flag("--no-journal", o->no_journal, "Write no journal (run.mcap), only trace.json: for measuring what the journal costs");
  sub->add_option("--exchange", o->exchange, "Request exchange: paper (two rounds), eager or direct (round 2 by earliest due request)")
      ->check(CLI::IsMember({"paper", "eager", "direct"}));
  sub->add_option("--agile-strategy", o->agile_strategy, "partition | staggered: overrides the scenario's agile_strategy (its ticks_per_unit stays as loaded)")
      ->check(CLI::IsMember({"partition", "staggered"}));
  sub->add_option("--loss", o->loss, "Fraction of radio messages the world drops")->check(CLI::Range(0.0, 1.0));
  sub->add_option("--seed", o->seed, "Seed of the loss fault");
  sub->add_option("--tasks-from", o->tasks_from,
                  "Run the tasks of this trace (its scenario's and those given live with `mitl task`) instead of "
                  "the scenario's: a launch with live tasks is reproduced in one process")
      ->check(CLI::ExistingFile);
  sub->add_option("--arrivals", o->arrivals,
                  "poisson:RATE: add online tasks arriving at RATE per time unit, drawn for this scenario from "
                  "--seed (docs/experiment.md); the scenario run is written to OUT/scenario.yaml");
  sub->add_option("--lookahead", o->lookahead,
                  "on: a round only where some robot's observation leaves its promise (the default); off: a round "
                  "every tick. The trace is the same apart from \"run\"")
      ->check(CLI::IsMember({"on", "off"}));
  // Defined last: excludes() names options that must exist already.
  sub->add_option("--resume", o->resume,
                  "Continue the run whose journal DIR/run.mcap was cut short (the process died): its rounds are "
                  "replayed, then the run goes on; the trace is that of the run without the interruption")
      ->excludes("--out", "--exchange", "--agile-strategy", "--loss", "--seed", "--lookahead", "--tasks-from", "--arrivals");
  return [o] { return run_sim(*o); };
}

}  // namespace mitl::cli
