// mitl-operator (what `mitl task` runs): gives a running world a task for one of its heavy
// robots over DDS (live injection, docs/design.md §3c), proving the run's secret from
// $MITL_RUN_ID. Prints the tick the task arrives at, or why the world refused it.
// Exit codes: 0 taken, 1 refused, 2 bad input, 5 no world answered, 70 internal error.
#include <CLI/CLI.hpp>

#include <chrono>
#include <fstream>
#include <iostream>
#include <sstream>

#include "mitl/formula/mission.hpp"
#include "mitl/protocol/run_secret.hpp"
#include "mitl/transport/dds_operator.hpp"
#include "mitl/transport/dds_options.hpp"
#include "mitl/transport/transport_error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"Give a running mitl-world a task for one of its heavy robots"};
  std::string scenario_path, robot, mission, file;
  int timeout_ms = 10000;
  mitl::transport::DdsOptions dds;
  app.add_option("scenario", scenario_path, "The run's scenario (for the roster)")->required()->check(CLI::ExistingFile);
  app.add_option("--robot", robot, "The heavy robot given the task")->required();
  app.add_option("mission", mission, "The task's formula (docs/formula.md)");
  app.add_option("--file", file, "Read the formula from this file instead")->check(CLI::ExistingFile);
  app.add_option("--timeout-ms", timeout_ms, "How long to wait for the world's answer")->check(CLI::Range(100, 600000))->capture_default_str();
  dds.add_to(app, "Fast DDS XML profile (default: $MITL_DDS_PROFILE or built-in QoS)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "mitl task: " << e.what() << "\n";
    return 2;
  }
  if (const std::string e = dds.error(); !e.empty()) {
    std::cerr << "mitl task: " << e << "\n";
    return 2;
  }
  if (mission.empty() == file.empty()) {
    std::cerr << "mitl task: give the formula or --file (one of them)\n";
    return 2;
  }
  if (!file.empty()) {
    std::ifstream in(file);
    std::ostringstream s;
    s << in.rdbuf();
    mission = s.str();
    while (!mission.empty() && (mission.back() == '\n' || mission.back() == '\r')) mission.pop_back();
  }
  // An operator proves the run's secret; without it the world takes nothing from us.
  const mitl::protocol::RunSecretInput secret = mitl::protocol::read_run_secret(std::nullopt);
  if (!secret.error.empty() || !secret.secret) {
    std::cerr << "mitl task: " << (secret.error.empty() ? "no run secret: export the run's $MITL_RUN_ID" : secret.error) << "\n";
    return 2;
  }
  auto sc = mitl::load_scenario_file(scenario_path);
  if (!sc) {
    std::cerr << sc.error().format() << "\n";
    return 2;
  }
  const mitl::RobotSpec* spec = sc->robot(robot);
  if (!spec || spec->kind != mitl::RobotKind::Heavy) {
    std::cerr << "mitl task: --robot " << robot << " is not a heavy robot of " << scenario_path << "\n";
    return 2;
  }
  // What the world would refuse whatever its tick is refused here, before anything goes out:
  // a scenario without a horizon, and a formula that does not parse or analyze (bad cells, an
  // unknown robot in a collab term, ...). The rest (windows already past, a robot dropped) is
  // the world's to say.
  if (!sc->horizon) {
    std::cerr << "mitl task: " << scenario_path << " has no horizon: a run of it takes no tasks\n";
    return 2;
  }
  {
    mitl::Scenario with = *sc;
    mitl::TaskSpec t;
    t.at = 0;
    t.at_text = "0";
    t.robot = robot;
    t.mission = mission;
    t.index = with.tasks.size();
    const std::size_t k = mitl::insert_task(with.tasks, std::move(t));
    if (auto m = mitl::analyze_task(with, k); !m) {
      std::cerr << "mitl task: the formula: " << m.error().message << "\n";
      return 2;
    }
  }
  try {
    mitl::transport::DdsConfig config;
    dds.apply_to(config);
    config.security_identity = "operator";  // make_pki.sh's operator: mitl/task out, mitl/task_reply in
    std::vector<std::string> roster;
    for (const auto& r : sc->robots) roster.push_back(r.name);
    mitl::transport::DdsOperator op(config, roster, *secret.secret);
    const auto r = op.give(robot, mission, std::chrono::milliseconds(timeout_ms));
    if (r.ok()) {
      std::cout << "taken: " << robot << " gets it at tick " << r.value() << " (t="
                << mitl::ticks_as_time(r.value(), sc->ticks_per_unit) << ")\n";
      return 0;
    }
    std::cout << "refused: " << r.error() << "\n";
    return r.error().find("answered within") != std::string::npos ? 5 : 1;
  } catch (const std::exception& e) {
    std::cerr << "mitl task: " << e.what() << "\n";
    return 70;
  }
}
