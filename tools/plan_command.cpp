// `mitl plan`: single-robot synthesis of an own-terms-only mission.
#include <chrono>
#include <iostream>
#include <optional>

#include "cli_support.hpp"
#include "command.hpp"
#include "mitl/planning/central_scenario.hpp"
#include "mitl/planning/synth.hpp"
#include "mitl/model/wts.hpp"

namespace mitl::cli {
namespace {

struct PlanOptions {
  std::string scenario;
  std::string robot;
  std::string mission;
  bool region_only = false;
  bool json = false;
  bool central = false;
  double deadline_s = 60;
};

// Centralized baseline: all heavy robots jointly. Exit 0 found, 1 infeasible, 3 out of budget.
int run_central(const PlanOptions& o) {
  const Scenario sc = load_or_fail(o.scenario);
  auto setup = central_setup(sc);
  if (!setup) fail(setup.error());
  CentralOptions opt;
  opt.deadline_s = o.deadline_s;
  // A joint search can take its whole budget: say every few seconds how far it got.
  opt.progress = [&](std::uint64_t states, double seconds) {
    std::cerr << "centralized: " << states << " joint states after " << static_cast<long long>(seconds) << " s (budget "
              << o.deadline_s << " s)" << std::endl;
  };
  const CentralResult res = synthesize_central(setup->problem, opt);
  const bool found = res.status == CentralStatus::Found;
  const bool over_budget = res.status == CentralStatus::TimedOut || res.status == CentralStatus::OutOfMemory;
  nlohmann::ordered_json paths = nlohmann::ordered_json::object();
  if (found)
    for (std::size_t i = 0; i < res.paths.size(); ++i) {
      const CentralRobot& r = setup->problem.robots[i];
      std::vector<Cell> cells;
      for (StateId s : res.paths[i]) cells.push_back(r.wts->label(s));
      paths[r.name] = cells_json(cells);
    }
  if (o.json) {
    nlohmann::ordered_json j = {{"feasible", found},
                                {"timed_out", res.status == CentralStatus::TimedOut},
                                {"out_of_memory", res.status == CentralStatus::OutOfMemory},
                                {"paths", paths},
                                {"synthesis_us", static_cast<long long>(res.synthesis_us)},
                                {"states_explored", res.states_explored}};
    std::cout << j.dump() << "\n";
  } else {
    std::cout << "centralized: " << to_string(res.status) << " after " << res.states_explored << " joint states, "
              << static_cast<long long>(res.synthesis_us) << " us\n";
    // The plan found: per robot its cell from each tick it changes (its last cell it keeps).
    if (found)
      for (std::size_t i = 0; i < res.paths.size(); ++i) {
        const CentralRobot& r = setup->problem.robots[i];
        std::cout << r.name << ":";
        std::optional<Cell> prev;
        for (std::size_t k = 0; k < res.paths[i].size(); ++k) {
          const Cell c = r.wts->label(res.paths[i][k]);
          if (prev && *prev == c) continue;
          std::cout << (prev ? ", " : " ") << "(" << c.row << "," << c.col << ") from tick "
                    << setup->problem.start_tick + static_cast<Tick>(k);
          prev = c;
        }
        std::cout << "\n";
      }
  }
  return found ? 0 : over_budget ? 3 : 1;
}

int run_plan(const PlanOptions& o) {
  if (o.central) return run_central(o);
  if (o.robot.empty()) fail("plan: --robot is required (or --central for the joint baseline)");
  const Scenario sc = load_or_fail(o.scenario);
  const RobotSpec& r = robot_or_fail(sc, o.robot);
  if (r.kind != RobotKind::Heavy) fail("--robot: " + r.name + " is the agile robot; only heavy robots have missions");
  const bool from_scenario = o.mission.empty();
  const std::string text = from_scenario ? r.mission : o.mission;
  if (text.empty()) fail("robot " + r.name + " has no mission in " + sc.file + "; give one with --mission");
  const Mission m = mission_or_fail(sc, r.name, text, from_scenario);
  for (const auto& t : m.terms)
    if (t.cls != TermClass::Own)
      fail((from_scenario ? sc.file + ": key 'robots." + r.name + ".mission': " : std::string("--mission: ")) +
           "term " + term_text(t) + " is a " + std::string(to_string(t.cls)) + " term; `mitl plan` synthesizes " +
           "own terms only (use `mitl decompose` or `mitl sim` for the whole method)");

  std::vector<bool> mask;
  if (o.region_only) mask = sc.region(r.region)->mask(sc.grid);
  const Wts wts = Wts::from_grid(sc.grid, r.step_ticks, o.region_only ? &mask : nullptr);

  const auto t0 = std::chrono::steady_clock::now();
  auto terms = timed_terms(m.terms, wts);
  Result<Plan, Infeasible> plan = terms ? synthesize({&wts, *wts.find(r.start), 0, terms.value()})
                                        : Result<Plan, Infeasible>::failure(terms.error());
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() - t0).count();

  if (!plan && plan.error().out_of_budget) {
    if (o.json) {
      nlohmann::json j = {{"robot", r.name},        {"feasible", nullptr}, {"out_of_budget", true},
                          {"reason", plan.error().reason}, {"synthesis_us", us}};
      std::cout << j.dump() << "\n";
    }
    std::cerr << "mitl plan: " << r.name << ": unknown: " << plan.error().reason << "\n";
    return 3;
  }
  std::vector<Cell> path;
  std::vector<std::string> conflict;
  if (plan) {
    for (StateId s : plan->path) path.push_back(wts.label(s));
  } else {
    for (int i : plan.error().conflict) conflict.push_back(term_text(m.terms.at(static_cast<std::size_t>(i))));
  }
  if (o.json) {
    nlohmann::json j = {{"robot", r.name},     {"feasible", plan.ok()}, {"start_tick", 0},
                        {"path", cells_json(path)}, {"conflict", conflict},  {"synthesis_us", us}};
    if (plan) j["earliest"] = plan->earliest;
    std::cout << j.dump() << "\n";
  } else if (plan) {
    std::cout << r.name << ": feasible" << (o.region_only ? " inside " + r.region : std::string()) << ", "
              << plan->moves << " moves, path over ticks 0.." << path.size() - 1 << " (" << us << " us)"
              << (plan->earliest ? "" : "; found by the anytime search beyond the exact limits (not proven earliest)")
              << "\n";
    Cell prev = path.front();
    std::cout << "  t=0 " << to_string(prev) << "\n";
    for (std::size_t k = 1; k < path.size(); ++k)
      if (path[k] != prev) std::cout << "  t=" << k << " " << to_string(prev = path[k]) << "\n";
  } else {
    std::cout << r.name << ": infeasible: " << plan.error().reason << "\n  conflicting terms:";
    for (const auto& c : conflict) std::cout << "\n    " << c;
    std::cout << "\n";
  }
  return plan ? 0 : 1;
}

}  // namespace

Runner add_plan(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* sub = app.add_subcommand("plan", "Synthesize a timed run for one robot's own terms");
  sub->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  sub->add_option("--robot", o->robot, "Heavy robot to plan for (required unless --central)");
  sub->add_option("--mission", o->mission, "Mission formula (default: the robot's mission in the scenario)");
  sub->add_flag("--region-only", o->region_only, "Stay inside the robot's work region");
  sub->add_flag("--json", o->json, "Print JSON");
  sub->add_flag("--central", o->central, "Centralized baseline: all heavy robots jointly, no communication limits");
  sub->add_option("--deadline-s", o->deadline_s, "Wall-clock budget of --central in seconds")
      ->check(CLI::Range(0.001, 1e6));
  return [o] { return run_plan(*o); };
}

}  // namespace mitl::cli
