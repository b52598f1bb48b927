// `mitl check`: validate a scenario and every mission; show the term classes and sweep bounds.
#include <iostream>

#include "cli_support.hpp"
#include "command.hpp"
#include "sweep_report.hpp"

namespace mitl::cli {
namespace {

int run_check(const std::string& path) {
  const Scenario sc = load_or_fail(path);
  std::cout << "scenario " << sc.name << ": " << sc.grid.rows() << "x" << sc.grid.cols() << " grid, "
            << sc.regions.size() << " regions, " << sc.robots.size() << " robots, ticks_per_unit "
            << sc.ticks_per_unit << (sc.ticks_per_unit_given ? "" : sc.agile() ? " (derived from Eq. 8)" : " (default)")
            << "\n";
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
