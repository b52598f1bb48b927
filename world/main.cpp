// mitl-world: the arbiter process. Lockstep clock over DDS, move validation, radio gating,
// faults (loss, delay), recording, verdict, trace. The loop is run_world(), the same one
// `mitl sim` uses, so both write the same trace apart from "run". main() only wires things.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <thread>
#include <memory>

#include "mitl/formula/mission.hpp"
#include "mitl/formula/verdict.hpp"
#include "mitl/journal/journal_reader.hpp"
#include "mitl/journal/journal_writer.hpp"
#include "mitl/runtime/replay_bus.hpp"
#include "mitl/world/journal_recorder.hpp"
#include "mitl/world/lockstep.hpp"
#include "mitl/trace/trace.hpp"
#include "mitl/transport/dds_bus.hpp"
#include "mitl/transport/dds_options.hpp"
#include "mitl/protocol/run_secret.hpp"

namespace {

// "R2:3" -> (R2, 3)
bool parse_delay(const std::string& s, std::string& robot, int& ticks) {
  const auto colon = s.rfind(':');
  if (colon == std::string::npos || colon == 0) return false;
  robot = s.substr(0, colon);
  try {
    std::size_t used = 0;
    ticks = std::stoi(s.substr(colon + 1), &used);
    return used == s.size() - colon - 1 && ticks >= 0 && ticks <= 1000000;
  } catch (const std::exception&) {
    return false;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"mitl-world: the world arbiter of a mitl-coord run over DDS"};
  std::string scenario_path, out_dir, exchange, agile_strategy;
  mitl::transport::DdsOptions dds;
  double loss = 0;
  std::uint64_t seed = 1;
  std::string run_id;
  bool insecure = false;
  std::vector<std::string> delays;
  int deadline_ms = 2000, wait_ms = 30000, rejoin_ms = 10000;
  bool progress = false;
  bool journal_sync = false;
  bool no_journal = false;
  int journal_ms = 50;
  int progress_ms = 100;
  int pace_ms = 0;
  std::vector<long> progress_ticks;
  app.add_option("--scenario", scenario_path, "Scenario YAML file")->required();
  app.add_option("--out", out_dir, "Output directory for trace.json and the journal run.mcap")->required();
  std::string resume_dir;
  app.add_option("--resume", resume_dir,
                 "Resume the run whose world died: rebuild the world from DIR's journal (its rounds replayed, the "
                 "running agents not asked again) and go on with the agents that waited for it "
                 "(mitl-heavy/mitl-agile --world-timeout-ms); the scenario, faults and lookahead are the journal's");
  app.add_flag("--journal-sync", journal_sync, "fdatasync the journal at every flush (survives a machine crash, slower)");
  app.add_flag("--no-journal", no_journal, "Write no journal (run.mcap): for measuring what the journal costs");
  app.add_option("--journal-ms", journal_ms, "The most that recorded data waits before it reaches the journal file")
      ->check(CLI::Range(1, 100));
  app.add_option("--exchange", exchange, "paper | eager | direct")->check(CLI::IsMember({"paper", "eager", "direct"}));
  app.add_option("--agile-strategy", agile_strategy, "partition | staggered: overrides the scenario's agile_strategy (its ticks_per_unit stays as loaded)")
      ->check(CLI::IsMember({"partition", "staggered"}));
  app.add_option("--loss", loss, "Fraction of radio messages dropped")->check(CLI::Range(0.0, 1.0));
  app.add_option("--seed", seed, "Seed of the loss fault");
  app.add_option("--delay", delays, "ROBOT:TICKS extra delivery delay (repeatable)");
  dds.add_to(app, "Fast DDS XML profile");
  // Not envname("MITL_RUN_ID"): a malformed secret must be reported as coming from where it
  // came from, which read_run_secret() knows and CLI11 does not say.
  app.add_option("--run-id", run_id,
                 "The run's secret, 32 lowercase hex digits: only agents started with the same one are accepted. "
                 "Default: $MITL_RUN_ID, which is preferred (a command line is readable by every local user)");
  app.add_flag("--insecure", insecure,
               "Also accept agents that prove no secret (anyone on the domain can then pass for a robot); "
               "with no secret given, run with a fresh one that no agent knows");
  std::string lookahead = "on";
  std::vector<std::string> lockstep_from;
  app.add_option("--lockstep-from", lockstep_from,
                 "ROBOT@TICK: from this tick on, ask the robot every tick (set by mitl launch for a kill or stall "
                 "fault; repeatable)");
  app.add_option("--lookahead", lookahead,
                 "on: a round only where some robot leaves its promise (default); off: a round every tick")
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--deadline-ms", deadline_ms, "Per-tick deadline for decisions")->check(CLI::Range(10, 600000));
  app.add_option("--rejoin-ms", rejoin_ms,
                 "How long a round waits for a robot whose agent is lost or late to rejoin: a new process for it "
                 "(same secret) is caught up and takes its place (0: no rejoin, the robot is dropped)")
      ->check(CLI::Range(0, 600000))
      ->capture_default_str();
  app.add_option("--pace-ms", pace_ms,
                 "Every tick takes at least this many ms of wall time (lockstep kept: a slow robot is still "
                 "waited for; the trace is the same). 0: as fast as the agents answer. For watching a run and "
                 "for operators giving live tasks (mitl task)")
      ->check(CLI::Range(0, 60000))
      ->capture_default_str();
  app.add_option("--wait-agents-ms", wait_ms, "How long to wait for every agent to be ready")
      ->check(CLI::Range(100, 3600000));
  app.add_flag("--progress", progress, "Print progress lines on stdout");
  app.add_option("--progress-ms", progress_ms, "At most one progress line per this many ms (0: every tick)")
      ->check(CLI::Range(0, 60000));
  app.add_option("--progress-at-tick", progress_ticks, "Also print a progress line at this tick (repeatable)")
      ->check(CLI::Range(0L, 1L << 40));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "mitl-world: " << e.what() << "\n";
    return 2;
  }
  if (const std::string e = dds.error(); !e.empty()) {
    std::cerr << "mitl-world: " << e << "\n";
    return 2;
  }
  // Before anything else: without a secret any participant on the domain could pass for an
  // agent, so that takes an explicit --insecure.
  const mitl::protocol::RunSecretInput secret = mitl::protocol::read_run_secret(
      app.count("--run-id") > 0 ? std::optional<std::string>(run_id) : std::nullopt);
  if (!secret.error.empty()) {
    std::cerr << "mitl-world: " << secret.error << "\n";
    return 2;
  }
  if (!secret.secret && !insecure) {
    std::cerr << "mitl-world: no run secret: pass one in $MITL_RUN_ID (32 lowercase hex digits, e.g. `openssl rand "
                 "-hex 16`; or --run-id), or --insecure to accept any agent\n";
    return 2;
  }
  auto loaded = mitl::load_scenario_file(scenario_path);
  if (!loaded) {
    std::cerr << loaded.error().format() << "\n";
    return 2;
  }
  mitl::Scenario sc = loaded.value();
  if (auto bad = mitl::first_invalid_formula(sc)) {
    std::cerr << bad->format() << "\n";
    return 2;
  }
  if (!exchange.empty()) sc = mitl::with_exchange(sc, mitl::exchange_mode_from(exchange).value_or(mitl::ExchangeMode::Paper));
  if (!agile_strategy.empty())
    sc.agile_strategy = mitl::agile_strategy_from(agile_strategy).value_or(mitl::AgileStrategy::Partition);
  std::map<std::string, mitl::Tick> lockstep_ticks;
  for (const std::string& spec : lockstep_from) {
    const auto at = spec.find('@');
    const std::string robot = spec.substr(0, at);
    long long tick = -1;
    try {
      if (at != std::string::npos) tick = std::stoll(spec.substr(at + 1));
    } catch (const std::exception&) {
    }
    if (at == std::string::npos || tick < 0 || !sc.robot(robot)) {
      std::cerr << "mitl-world: --lockstep-from " << spec << ": expected ROBOT@TICK with a robot of the scenario\n";
      return 2;
    }
    lockstep_ticks[robot] = tick;
  }
  mitl::WorldFaults faults;
  faults.loss = loss;
  faults.seed = seed;
  for (const auto& d : delays) {
    std::string robot;
    int ticks = 0;
    if (!parse_delay(d, robot, ticks) || !sc.robot(robot)) {
      std::cerr << "mitl-world: --delay " << d << ": expected ROBOT:TICKS with a robot of the scenario\n";
      return 2;
    }
    faults.delay[robot] = ticks;
  }
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    std::cerr << "mitl-world: --out: cannot create " << out_dir << ": " << ec.message() << "\n";
    return 2;
  }
  // --resume: the run as the dead world's journal has it (docs/design.md §4, "Restarts and
  // resuming"): its scenario, faults, lookahead and lockstep ticks replace the flags'.
  std::optional<mitl::Journal> resumed;
  if (!resume_dir.empty()) {
    auto j = mitl::journal_to_resume(resume_dir);
    if (!j) {
      std::cerr << "mitl-world: --resume: " << j.error().format() << "\n";
      return 2;
    }
    if (j.value().complete) {
      std::cerr << "mitl-world: --resume " << resume_dir << ": the run is complete: nothing to resume\n";
      return 2;
    }
    resumed = std::move(j.value());
    sc = resumed->scenario;
    faults.loss = loss = resumed->header.loss;
    faults.seed = seed = resumed->header.seed;
    faults.delay = resumed->header.delay;
    lookahead = resumed->header.lookahead ? "on" : "off";
    lockstep_ticks = resumed->header.lockstep_from;
    std::cout << "resuming: " << resumed->rounds.size() << " rounds to replay, up to tick " << resumed->ticks - 1 << std::endl;
  }

  try {
    mitl::transport::BusOptions opt;
    opt.vendor = dds.vendor();
    dds.apply_to(opt.dds);
    opt.dds.security_identity = "world";
    for (const auto& r : sc.robots) opt.roster.push_back(r.name);
    opt.grid = {sc.grid.rows(), sc.grid.cols()};
    opt.secret = secret.secret;  // nullopt (--insecure): the bus draws one that no agent knows
    opt.tick_deadline = std::chrono::milliseconds(deadline_ms);
    // The secret was given to the agents too: only they can prove it. --insecure keeps
    // accepting agents that prove nothing (a wrong proof is still refused).
    opt.require_agent_run_id = !insecure;
    opt.rejoin_window = std::chrono::milliseconds(rejoin_ms);
    opt.live_tasks = sc.horizon.has_value();  // only a scenario with a horizon takes tasks
    mitl::transport::DdsBus bus(opt);
    // Resuming: robots dropped before the journal ends are not waited for (their processes
    // are gone); the replay drops them again at their ticks.
    if (resumed) {
      for (const mitl::TraceEvent& e : resumed->recording.events)
        if (e.type == mitl::EventKind::Drop) bus.drop_before_start(e.robot);
      for (const std::string& r : resumed->header.never_joined) bus.drop_before_start(r);
    }
    const auto t_discovery = std::chrono::steady_clock::now();
    auto missing = bus.wait_for_agents(std::chrono::milliseconds(wait_ms));
    if (resumed) {
      // An agent that did not wait for the new world is not dropped at tick 0 (the replay would
      // not be this run's): it misses its next live round and is dropped then.
      if (!missing.empty()) {
        std::cerr << "mitl-world: agents that did not come back to the resumed world:";
        for (const auto& r : missing) std::cerr << " " << r;
        std::cerr << "\n";
      }
      missing = resumed->header.never_joined;
    }
    const auto t0 = std::chrono::steady_clock::now();
    // The journal: DIR/run.mcap, written as the run goes (docs/design.md §4).
    mitl::JournalHeader header;
    header.writer = "mitl-world";
    header.scenario_file = scenario_path;
    {
      std::ifstream in(scenario_path, std::ios::binary);
      std::ostringstream text;
      text << in.rdbuf();
      header.scenario_yaml = text.str();
    }
    header.exchange = sc.exchange;
    header.agile_strategy = sc.agile_strategy;
    header.loss = faults.loss;
    header.seed = faults.seed;
    header.delay = faults.delay;
    header.lookahead = lookahead != "off";
    header.end_tick = mitl::default_end_tick(sc);
    header.lockstep_from = lockstep_ticks;
    header.never_joined = missing;
    if (resumed) {
      header.scenario_yaml = resumed->header.scenario_yaml;
      // The dead world's live tasks are this run's from the start (the journal inserted them
      // into the scenario's tasks): a journal of the resumed world must keep them too.
      if (resumed->header.tasks || !resumed->given.empty()) header.tasks = sc.tasks;
    }
    header.run_json = nlohmann::ordered_json{{"transport", dds.transport}, {"domain", dds.domain},
                                             {"run_tag", bus.run_tag()}, {"lookahead", lookahead}}
                          .dump();
    const std::string journal_path = (std::filesystem::path(out_dir) / "run.mcap").string();
    std::unique_ptr<mitl::JournalWriter> journal;
    std::optional<mitl::JournalRecorder> recorder;
    if (!no_journal) {
      auto created = mitl::JournalWriter::create(journal_path, sc, header);
      if (!created) {
        std::cerr << "mitl-world: --out: " << created.error().format() << "\n";
        return 2;
      }
      journal = std::move(created.value());
      mitl::JournalPolicy policy;
      policy.interval = std::chrono::milliseconds(journal_ms);
      policy.sync = journal_sync;
      recorder.emplace(*journal, policy);
    }
    mitl::World world(sc, faults);
    for (const auto& r : missing) world.drop(r, "never joined");
    if (!missing.empty() && !resumed) {
      std::cerr << "mitl-world: agents not ready after " << wait_ms << " ms:";
      for (const auto& r : missing) std::cerr << " " << r;
      std::cerr << " (dropped)\n";
    }
    // Round times over the rounds held (ticks where some agent was asked), not over every tick:
    // with lookahead most ticks hold none and cost nanoseconds.
    std::vector<double> round_us;
    std::optional<mitl::Tick> round_tick;  // the tick of the last round held (LoopOptions::on_round)
    auto last = std::chrono::steady_clock::now();
    std::size_t seen_events = 0;
    int collected = 0, delivered = 0, accepted = 0;
    std::set<std::pair<std::string, std::uint32_t>> counted;
    std::set<std::string> reported_drops;
    std::sort(progress_ticks.begin(), progress_ticks.end());
    const auto progress_period = std::chrono::milliseconds(progress_ms);
    auto last_progress = std::chrono::steady_clock::time_point{};
    int last_counts = -1;
    auto on_tick = [&](const mitl::World& w) {
      if (recorder) recorder->on_tick(w);
      const auto now = std::chrono::steady_clock::now();
      if (round_tick && *round_tick + 1 == w.tick())
        round_us.push_back(std::chrono::duration<double, std::micro>(now - last).count());
      last = now;
      const auto& ev = w.events();  // not recording(): that syncs every path's length
      for (; seen_events < ev.size(); ++seen_events) {
        const auto& e = ev[seen_events];
        const bool first = counted.insert({std::string(mitl::to_string(e.type)) + e.from, e.seq}).second;
        if (e.type == mitl::EventKind::Collect && first) collected += static_cast<int>(e.requests.size());
        if (e.type == mitl::EventKind::Deliver && first) delivered += static_cast<int>(e.requests.size());
        if (e.type == mitl::EventKind::Replan)
          for (const auto& o : e.outcomes) accepted += o.accepted ? 1 : 0;
        if (e.type == mitl::EventKind::Drop && reported_drops.insert(e.robot).second)
          std::cout << "drop robot=" << e.robot << " tick=" << e.tick << " reason=" << e.reason << std::endl;
      }
      // Throttled: a line per tick is a write and a wake-up of `mitl launch` per tick, which on a
      // small machine competes with the agents for the CPU. Ticks a launcher asked for (where its
      // faults fire) and changes of the counters are printed at once.
      const bool changed = collected + delivered + accepted != last_counts;
      const bool asked = std::binary_search(progress_ticks.begin(), progress_ticks.end(), static_cast<long>(w.tick()));
      if (progress && (changed || asked || w.tick() >= w.end_tick() || now - last_progress >= progress_period)) {
        last_progress = now;
        last_counts = collected + delivered + accepted;
        std::cout << "progress tick=" << w.tick() << " end=" << w.end_tick() << " time=" << static_cast<double>(w.tick()) / sc.ticks_per_unit
                  << " alive=" << w.alive().size() << "/" << sc.robots.size() << " collected=" << collected
                  << " delivered=" << delivered << " accepted=" << accepted
                  // When the round was done, on the host's monotonic clock (steady_clock, the
                  // clock every process on the host shares): a launcher that kills the world
                  // measures by it how far the journal lagged behind the rounds.
                  << " clock_us=" << std::chrono::duration_cast<std::chrono::microseconds>(now.time_since_epoch()).count()
                  << std::endl;
      }
    };
    mitl::LoopOptions loop;
    loop.lookahead = lookahead == "off" ? mitl::Lookahead::Off : mitl::Lookahead::On;
    loop.lockstep_from = lockstep_ticks;
    if (recorder) recorder->attach(loop);
    loop.on_round = [&round_tick, journal = loop.on_round](mitl::Tick t, const auto& sent, const auto& decisions) {
      round_tick = t;
      if (journal) journal(t, sent, decisions);
    };
    // Once per tick: the pace first (--pace-ms; a tick that took longer is not made up for),
    // then live tasks (`mitl task`): the orders proven since the last tick, each given to the
    // world now and answered with what became of it. Ticks the resumed world replays from the
    // journal are neither paced nor given orders: their tasks are the journal's.
    const mitl::Tick replay_end = resumed ? static_cast<mitl::Tick>(resumed->ticks) : 0;
    auto next_tick_at = std::chrono::steady_clock::now();
    loop.give_tasks = [&](mitl::World& w) {
      if (w.tick() < replay_end) return;
      if (pace_ms > 0) {
        std::this_thread::sleep_until(next_tick_at);
        next_tick_at = std::max(next_tick_at + std::chrono::milliseconds(pace_ms), std::chrono::steady_clock::now());
      }
      for (const auto& order : bus.take_task_orders()) {
        const auto taken = w.give_task(order.robot, order.mission);
        bus.answer_task_order(order, taken.ok() ? mitl::Result<mitl::Tick, std::string>(w.tick())
                                                : mitl::Result<mitl::Tick, std::string>::failure(taken.error()));
      }
    };
    // Resuming, the journal's rounds are answered from the journal (the agents lived through
    // them), then the agents are asked again.
    std::vector<mitl::ReplayRound> replay;
    if (resumed) replay = std::move(resumed->rounds);
    const std::size_t replayed = replay.size();
    mitl::ReplayBus driven(std::move(replay), bus, mitl::ReplayBus::Agents::Skip);
    const mitl::LoopStats stats = mitl::run_world(world, driven, on_tick, loop);
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double discovery = std::chrono::duration<double>(t0 - t_discovery).count();

    std::vector<double> sorted = round_us;
    std::sort(sorted.begin(), sorted.end());
    auto pct = [&](double p) { return sorted.empty() ? 0.0 : sorted[static_cast<std::size_t>(p * (sorted.size() - 1))]; };
    nlohmann::ordered_json processes = {{"world", ::getpid()}};
    nlohmann::ordered_json vendors = {{"world", dds.transport}};
    for (const auto& r : sc.robots) {
      if (auto pid = bus.agent_pid(r.name)) processes[r.name] = *pid;
      vendors[r.name] = bus.agent_vendor(r.name);
    }
    nlohmann::ordered_json run = {{"transport", dds.transport},
                                  {"vendors", vendors},
                                  {"domain", dds.domain},
                                  {"run_tag", bus.run_tag()},  // the secret itself is written nowhere
                                  {"processes", processes},
                                  {"dropped", bus.dropped()},
                                  {"discovery_s", discovery},
                                  {"wall_s", wall},
                                  // Up to the last tick applied: wall_s without the end-of-run
                                  // handshake (every agent confirms it saw the end) and the verdict.
                                  {"ticks_s", std::chrono::duration<double>(last - t0).count()},
                                  {"lookahead", lookahead},
                                  {"rounds", stats.rounds},
                                  {"agent_steps", stats.agent_steps},
                                  {"asked", stats.asked},
                                  {"round_us_median", pct(0.5)},
                                  {"round_us_p99", pct(0.99)},
                                  {"faults", {{"loss", loss}, {"seed", seed}, {"delay", faults.delay}}}};
    if (resumed)
      run["resumed"] = {{"journal", (std::filesystem::path(resume_dir) / "run.prev.mcap").string()},
                        {"at_tick", resumed->ticks - 1},
                        {"rounds_replayed", replayed}};
    if (rejoin_ms > 0) {
      nlohmann::ordered_json rejoined = nlohmann::ordered_json::array();
      for (const auto& r : bus.rejoins())
        rejoined.push_back({{"robot", r.robot}, {"tick", r.tick}, {"steps", r.steps}, {"catch_up_ms", r.catch_up_ms}, {"pid", r.pid}});
      run["rejoin_ms"] = rejoin_ms;
      run["rejoins"] = std::move(rejoined);
    }
    if (recorder && !recorder->finish(world, mitl::RunInfo{run.dump()})) {
      std::cerr << "mitl-world: cannot write the journal " << journal_path << "\n";
      return 2;
    }
    const std::string path = (std::filesystem::path(out_dir) / "trace.json").string();
    std::ofstream f(path);
    f << mitl::write_trace(world.scenario(), world.recording(), mitl::RunInfo{run.dump()});  // with live tasks
    if (!f) {
      std::cerr << "mitl-world: cannot write " << path << "\n";
      return 2;
    }
    bool all = !world.recording().verdict.empty();
    for (const auto& [r, v] : world.recording().verdict) all = all && v.satisfied;
    std::cout << "done trace=" << path << " verdict=" << (all ? "hold" : "violated") << std::endl;
    return all ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "mitl-world: " << e.what() << "\n";
    return 70;
  }
}
