// `mitl sim`: the whole decentralized method in one process over the in-memory bus.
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
#include "mitl/journal/journal_writer.hpp"
#include "mitl/world/journal_recorder.hpp"
#include "mitl/world/lockstep.hpp"
#include "mitl/trace/trace.hpp"
#include "run_summary.hpp"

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
};

int run_sim(const SimOptions& o) {
  Scenario sc = load_or_fail(o.scenario);
  for (const RobotSpec& r : sc.robots)
    if (!r.mission.empty()) (void)mission_or_fail(sc, r.name, r.mission, true);
  if (!o.exchange.empty()) sc = with_exchange(sc, exchange_mode_from(o.exchange).value_or(ExchangeMode::Paper));
  if (!o.agile_strategy.empty())
    sc.agile_strategy = agile_strategy_from(o.agile_strategy).value_or(AgileStrategy::Partition);
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  if (ec) fail("--out: cannot create directory " + o.out + ": " + ec.message());

  WorldFaults faults;
  faults.loss = o.loss;
  faults.seed = o.seed;
  // The clock starts where mitl-world's does once discovery is over: agents built and
  // prepared (their processes do that while they discover each other), the world not yet.
  InMemoryBus bus = in_memory_bus_for(sc);
  // The journal (DIR/run.mcap) is written as the run goes: a run killed half-way leaves what
  // it did on disk, and `mitl trace DIR` rebuilds the trace from it.
  JournalHeader header;
  header.writer = "mitl sim";
  header.scenario_file = o.scenario;
  header.scenario_yaml = read_text_file(o.scenario);
  header.exchange = sc.exchange;
  header.agile_strategy = sc.agile_strategy;
  header.loss = faults.loss;
  header.seed = faults.seed;
  header.lookahead = o.lookahead != "off";
  header.end_tick = default_end_tick(sc);
  header.run_json = nlohmann::ordered_json{{"transport", "in-memory"}, {"processes", 1}, {"lookahead", o.lookahead}}.dump();
  const std::string journal_path = (std::filesystem::path(o.out) / "run.mcap").string();
  std::unique_ptr<JournalWriter> journal;
  std::optional<JournalRecorder> recorder;
  LoopOptions loop;
  loop.lookahead = o.lookahead == "off" ? Lookahead::Off : Lookahead::On;
  if (!o.no_journal) {
    auto created = JournalWriter::create(journal_path, sc, header);
    if (!created) fail("--out: " + created.error().format());
    journal = std::move(created.value());
    JournalPolicy policy;
    policy.sync = o.journal_sync;
    policy.interval = std::chrono::milliseconds(o.journal_ms);
    recorder.emplace(*journal, policy);
    recorder->attach(loop);
  }
  const auto t0 = std::chrono::steady_clock::now();
  World world(sc, faults);
  TickCallback on_tick;
  if (recorder) on_tick = [&](const World& w) { recorder->on_tick(w); };
  const LoopStats stats = run_world(world, bus, on_tick, loop);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::ordered_json run = {{"transport", "in-memory"}, {"processes", 1}, {"wall_s", wall},
                                {"lookahead", o.lookahead}, {"rounds", stats.rounds}, {"agent_steps", stats.agent_steps}};
  if (recorder && !recorder->finish(world, RunInfo{run.dump()})) fail("--out: cannot write the journal " + journal_path);
  const std::string path = (std::filesystem::path(o.out) / "trace.json").string();
  std::ofstream f(path);
  f << write_trace(sc, world.recording(), RunInfo{run.dump()});
  if (!f) fail("--out: cannot write " + path);
  return print_run_summary(std::cout, sc, world.recording(), path, wall);
}

}  // namespace

Runner add_sim(CLI::App& app) {
  auto o = std::make_shared<SimOptions>();
  CLI::App* sub = app.add_subcommand("sim", "Run the decentralized method in one process and write a trace");
  sub->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  sub->add_option("--out", o->out, "Output directory for trace.json and the journal run.mcap")->required();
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
  sub->add_option("--lookahead", o->lookahead,
                  "on: a round only where some robot's observation leaves its promise (the default); off: a round "
                  "every tick. The trace is the same apart from \"run\"")
      ->check(CLI::IsMember({"on", "off"}));
  return [o] { return run_sim(*o); };
}

}  // namespace mitl::cli
