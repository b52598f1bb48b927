// `mitl check`: validate a scenario and every mission; show the term classes and sweep bounds.
#include <iostream>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "command.hpp"
#include "mitl/planning/synth.hpp"
#include "sweep_report.hpp"

namespace mitl::cli {
namespace {

/// Where ticks_per_unit came from (scenario.cpp, finish_timing()).
std::string ticks_origin(const Scenario& sc) {
  if (sc.ticks_per_unit_given) return "";
  const std::vector<const RobotSpec*> agiles = sc.agiles();
  if (agiles.empty()) return " (default)";
  bool paper = true;
  for (const RobotSpec* a : agiles) paper = paper && eq8_paper_min_ratio(sc.regions, a->sensing_radius, a->hatch);
  if (paper) return agiles.size() == 1 ? " (derived from Eq. 8)" : " (derived from Eq. 8, the most demanding agile robot)";
  if (agiles.size() == 1) return " (Eq. 8 is impossible: the exact check's smallest proven ratio, 1 when it proves none)";
  return " (derived per agile robot from Eq. 8, or where it is impossible from the exact check's smallest proven "
         "ratio; the largest decides)";
}

int run_check(const std::string& path) {
  const Scenario sc = load_or_fail(path);
  if (auto bad = first_invalid_formula(sc)) fail(*bad);
  std::cout << "scenario " << sc.name << ": " << sc.grid.rows() << "x" << sc.grid.cols() << " grid, "
            << sc.regions.size() << " regions, " << sc.robots.size() << " robots, ticks_per_unit "
            << sc.ticks_per_unit << ticks_origin(sc) << "\n";
  for (const RobotSpec& r : sc.robots) {
    if (r.kind == RobotKind::Agile) {
      std::cout << r.name << " (agile): start " << to_string(r.start) << ", sensing radius " << r.sensing_radius
                << ", hatch " << r.hatch << (r.flies ? ", flies" : ", ground") << "\n";
      continue;
    }
    std::cout << r.name << " (heavy, region " << r.region << "): start " << to_string(r.start) << "\n";
    if (r.mission.empty()) {
      std::cout << "  no mission\n";
      continue;
    }
    const Mission m = mission_or_fail(sc, r.name, r.mission, true);
    for (const MissionTerm& t : m.terms) std::cout << "  " << to_string(t.cls) << "\t" << term_text(t) << "\n";
    // The independent task keeps the own F terms (meets become G promises); past the exact
    // planner's limit only the anytime search plans it, which may answer "unknown".
    int own_f = 0;
    for (const MissionTerm& t : m.terms) own_f += t.cls == TermClass::Own && t.kind == TermKind::Eventually;
    if (const int limit = SynthesisLimits{}.max_exact_eventually; own_f > limit)
      std::cout << "warning: " << r.name << " has " << own_f << " own F terms, more than the exact planner's limit of "
                << limit << ": its run comes from the anytime search (sound, not proven earliest) and the robot "
                << "reports \"no solution (unknown)\" if none is found within the budget\n";
  }
  if (sc.horizon) std::cout << "horizon t=" << sc.horizon_text << " (tick " << *sc.horizon << ")\n";
  for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
    const TaskSpec& t = sc.tasks[i];
    std::cout << "task at t=" << t.at_text << " (tick " << t.at << ") for " << t.robot << "\n";
    const Mission task = analyze_task(sc, i).value();
    for (const MissionTerm& term : task.terms)
      std::cout << "  " << to_string(term.cls) << "\t" << term_text(term) << "\n";
  }
  print_sweep_report(std::cout, sc);
  std::cout << "valid\n";
  return 0;
}

}  // namespace

Runner add_check(CLI::App& app) {
  auto file = std::make_shared<std::string>();
  CLI::App* sub = app.add_subcommand("check", "Validate a scenario and classify every mission's terms");
  sub->add_option("scenario", *file, "Scenario YAML file")->required();
  return [file] { return run_check(*file); };
}

}  // namespace mitl::cli
