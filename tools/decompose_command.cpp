// `mitl decompose`: Alg. 1 for every heavy robot — independent task and requests.
#include <iostream>

#include "cli_support.hpp"
#include "command.hpp"
#include "mitl/exchange/decompose.hpp"

namespace mitl::cli {
namespace {

struct DecomposeOptions {
  std::string scenario;
  bool json = false;
  std::string scan = "binary";
};

int run_decompose(const DecomposeOptions& o) {
  const Scenario sc = load_or_fail(o.scenario);
  const ScanMethod scan = o.scan == "linear" ? ScanMethod::Linear : ScanMethod::Binary;
  nlohmann::ordered_json robots = nlohmann::ordered_json::object();
  bool all_ok = true;
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    const Mission m = mission_or_fail(sc, r.name, r.mission, true);
    auto d = decompose(sc, m, scan);
    nlohmann::ordered_json j;
    if (d) {
      j["independent_task"] = to_string(independent_formula(d.value()));
      j["requests"] = nlohmann::ordered_json::object();
      for (const auto& [target, terms] : d->requests) j["requests"][target] = to_string(terms_formula(terms));
      j["syntheses"] = d->syntheses;
    } else {
      all_ok = false;
      j["no_solution"] = true;
      j["conflict"] = d.error().conflict;
      j["reason"] = d.error().reason;
      j["syntheses"] = d.error().syntheses;
    }
    robots[r.name] = j;
  }
  if (o.json) {
    std::cout << nlohmann::ordered_json{{"robots", robots}}.dump() << "\n";
  } else {
    for (const auto& [name, j] : robots.items()) {
      if (j.contains("no_solution")) {
        std::cout << name << ": no solution: " << j["reason"].get<std::string>() << "\n";
        for (const auto& c : j["conflict"]) std::cout << "  conflicting: " << c.get<std::string>() << "\n";
        continue;
      }
      std::cout << name << ": independent task " << j["independent_task"].get<std::string>() << "  ("
                << j["syntheses"].get<int>() << " syntheses)\n";
      for (const auto& [target, f] : j["requests"].items())
        std::cout << "  request to " << target << ": " << f.get<std::string>() << "\n";
    }
  }
  return all_ok ? 0 : 1;
}

}  // namespace

Runner add_decompose(CLI::App& app) {
  auto o = std::make_shared<DecomposeOptions>();
  CLI::App* sub = app.add_subcommand("decompose", "Split every mission into an independent task and requests (Alg. 1)");
  sub->add_option("scenario", o->scenario, "Scenario YAML file")->required();
  sub->add_flag("--json", o->json, "Print JSON");
  sub->add_option("--scan", o->scan, "How a' of F-meets is found")->check(CLI::IsMember({"binary", "linear"}));
  return [o] { return run_decompose(*o); };
}

}  // namespace mitl::cli
