// mitl-heavy / mitl-agile: one robot as its own OS process. Loads the scenario, keeps only its
// own mission, and runs the same deterministic agent as `mitl sim` behind a DDS WorldLink.
// main() only wires things.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cerrno>
#include <cstring>
#include <iostream>
#include <sched.h>
#include <unistd.h>

#include "mitl/agents/make_agent.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/transport/dds_options.hpp"
#include "mitl/transport/dds_world_link.hpp"
#include "mitl/protocol/run_secret.hpp"

namespace {

/// Puts this thread, and so every thread it starts afterwards (Fast DDS's among them), under
/// `policy`. SCHED_BATCH is the default for agents: a world and its agents sharing too few cores
/// run every round through the world's one listener thread, and an agent woken by the world's
/// write of its observation would otherwise preempt that thread before it has written the other
/// robots' (measured on 2 cores: round 326 against 352 us, median of 10 alternating runs).
/// An agent's latency only matters through the world, which keeps the normal policy.
bool set_policy(int policy, const std::string& kind) {
  sched_param param{};
  if (::sched_setscheduler(0, policy, &param) == 0) return true;
  std::cerr << "mitl-" << kind << ": cannot set the scheduling policy: " << std::strerror(errno) << "\n";
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string kind = MITL_AGENT_KIND;
  CLI::App app{"mitl-" + kind + ": one " + kind + " robot of a mitl-coord run, over DDS"};
  std::string scenario_path, robot;
  mitl::transport::DdsOptions dds;
  std::string run_id;
  bool insecure = false;
  // Longer than the world waits for every agent (30 s): when one robot never joins, the world
  // starts without it after that wait, and the others must still be there.
  int startup_ms = 60000, idle_ms = 30000, world_ms = 10000;
  std::string sched = "batch";
  app.add_option("--scenario", scenario_path, "Scenario YAML file")->required();
  app.add_option("--robot", robot, "Robot name")->required();
  // The world's --exchange overrides the scenario's policy for the trace; the agile robots act
  // on it, so every process of a run must be given the same (mitl launch passes it to all).
  std::string exchange, agile_strategy;
  app.add_option("--exchange", exchange, "paper | eager | direct: overrides the scenario's exchange policy")
      ->check(CLI::IsMember({"paper", "eager", "direct"}));
  // The same for the agile robots' plan, which every heavy and agile robot derives on its own.
  app.add_option("--agile-strategy", agile_strategy, "partition | staggered: overrides the scenario's agile_strategy (its ticks_per_unit stays as loaded)")
      ->check(CLI::IsMember({"partition", "staggered"}));
  dds.add_to(app, "Fast DDS XML profile (default: $MITL_DDS_PROFILE or built-in QoS)");
  // Not envname("MITL_RUN_ID"): a malformed secret must be reported as coming from where it
  // came from, which read_run_secret() knows and CLI11 does not say.
  app.add_option("--run-id", run_id,
                 "The run's secret, 32 lowercase hex digits: follow only a world started with it, and prove to it "
                 "that we were. Default: $MITL_RUN_ID, which is preferred (a command line is readable by every "
                 "local user)");
  app.add_flag("--insecure", insecure,
               "Allow running without a secret: then follow the first world heard, whoever runs it (a given "
               "secret is still required of the world)");
  app.add_option("--startup-timeout-ms", startup_ms, "How long to wait for the world")->check(CLI::Range(100, 600000));
  // Above the world's default rejoin window (10 s) and deadline: while the world waits for a robot
  // that rejoins, the other robots hear nothing and must not give the run up.
  app.add_option("--idle-timeout-ms", idle_ms, "How long to wait between ticks (a paced run's quiet robot waits as long as its promise)")
      ->check(CLI::Range(100, 86400000))
      ->capture_default_str();
  app.add_option("--world-timeout-ms", world_ms,
                 "When the world is gone, wait this long for a new one (mitl-world --resume) that proves the run's "
                 "secret, and follow it (0: exit when the world is gone)")
      ->check(CLI::Range(0, 600000))
      ->capture_default_str();
  app.add_option("--sched", sched, "Scheduling policy: batch (default; never preempts the world's thread) or normal")
      ->check(CLI::IsMember({"batch", "normal"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "mitl-" << kind << ": " << e.what() << "\n";
    return 2;
  }
  if (const std::string e = dds.error(); !e.empty()) {
    std::cerr << "mitl-" << kind << ": " << e << "\n";
    return 2;
  }
  // Before anything else: without a secret any participant on the domain could pass for the
  // world and steer this robot, so that takes an explicit --insecure.
  const mitl::protocol::RunSecretInput secret = mitl::protocol::read_run_secret(
      app.count("--run-id") > 0 ? std::optional<std::string>(run_id) : std::nullopt);
  if (!secret.error.empty()) {
    std::cerr << "mitl-" << kind << ": " << secret.error << "\n";
    return 2;
  }
  if (!secret.secret && !insecure) {
    std::cerr << "mitl-" << kind << ": no run secret: pass the world's in $MITL_RUN_ID (32 lowercase hex digits; "
                 "or --run-id), or --insecure to follow any world\n";
    return 2;
  }
  auto sc = mitl::load_scenario_file(scenario_path);
  if (!sc) {
    std::cerr << sc.error().format() << "\n";
    return 2;
  }
  if (!exchange.empty()) sc->exchange = mitl::exchange_mode_from(exchange).value_or(mitl::ExchangeMode::Paper);
  if (!agile_strategy.empty())
    sc->agile_strategy = mitl::agile_strategy_from(agile_strategy).value_or(mitl::AgileStrategy::Partition);
  const mitl::RobotSpec* spec = sc->robot(robot);
  if (!spec || (spec->kind == mitl::RobotKind::Heavy) != (kind == "heavy")) {
    std::cerr << "mitl-" << kind << ": --robot " << robot << " is not a " << kind << " robot of " << scenario_path << "\n";
    return 2;
  }
  if (auto bad = mitl::first_invalid_formula(sc.value())) {
    std::cerr << bad->format() << "\n";
    return 2;
  }
  // Before the link starts Fast DDS's threads, which inherit it; best effort.
  (void)set_policy(sched == "batch" ? SCHED_BATCH : SCHED_OTHER, kind);
  try {
    auto agent = mitl::make_agent(sc.value(), robot);  // keeps only this robot's mission
    mitl::transport::LinkOptions opt;
    opt.vendor = dds.vendor();
    dds.apply_to(opt.dds);
    opt.dds.security_identity = robot;
    for (const auto& r : sc->robots) opt.roster.push_back(r.name);
    opt.robot = robot;
    opt.grid = {sc->grid.rows(), sc->grid.cols()};
    opt.secret = secret.secret;  // nullopt (--insecure): follow the first world heard
    opt.startup_timeout = std::chrono::milliseconds(startup_ms);
    opt.idle_timeout = std::chrono::milliseconds(idle_ms);
    opt.world_timeout = std::chrono::milliseconds(world_ms);
    mitl::transport::DdsWorldLink link(opt);
    agent->prepare();  // while the participants discover each other, not in the first rounds
    const std::int64_t ticks = link.serve([&](const mitl::Observation& o) { return agent->step(o); });
    using mitl::transport::LinkEnd;
    switch (link.end_reason()) {
      case LinkEnd::Ended:
        std::cerr << "mitl-" << kind << " " << robot << ": the run ended after " << ticks << " ticks; exiting\n";
        return 0;
      case LinkEnd::Dropped:
        std::cerr << "mitl-" << kind << " " << robot << ": the world dropped this robot after " << ticks
                  << " ticks; exiting\n";
        return 4;
      case LinkEnd::WorldLost:
        std::cerr << "mitl-" << kind << " " << robot << ": the world disappeared; exiting\n";
        return 5;
      default:
        std::cerr << "mitl-" << kind << " " << robot << ": no observation from the world in time; exiting\n";
        return 5;
    }
  } catch (const std::exception& e) {
    std::cerr << "mitl-" << kind << " " << robot << ": " << e.what() << "\n";
    return 70;
  }
}
