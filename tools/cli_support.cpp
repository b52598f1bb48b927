#include "cli_support.hpp"

#include "mitl/exchange/task_arrivals.hpp"

#include <sstream>

#include <fstream>

#include "command.hpp"

namespace mitl::cli {

Scenario load_or_fail(const std::string& path) {
  auto sc = load_scenario_file(path);
  if (!sc) fail(sc.error());
  return std::move(sc).value();
}

std::string scenario_text_with_arrivals(const std::string& path, const std::string& arrivals, std::uint64_t seed) {
  const auto rate = parse_arrivals(arrivals);
  if (!rate) fail("--arrivals: " + rate.error());
  const Scenario sc = load_or_fail(path);
  const auto extra = arrival_tasks_yaml(sc, rate.value(), seed);
  if (!extra) fail("--arrivals " + arrivals + ": " + extra.error());
  std::string text = read_text_file(path);
  if (!text.empty() && text.back() != '\n') text += '\n';
  text += extra.value();
  auto loaded = load_scenario(text, path);
  if (!loaded) fail("--arrivals " + arrivals + ": the scenario with its tasks does not load: " + loaded.error().format());
  if (auto bad = first_invalid_formula(loaded.value())) fail("--arrivals " + arrivals + ": " + bad->message);
  return text;
}

const RobotSpec& robot_or_fail(const Scenario& sc, const std::string& name) {
  const RobotSpec* r = sc.robot(name);
  if (!r) {
    std::string known;
    for (const auto& x : sc.robots) known += (known.empty() ? "" : ", ") + x.name;
    fail("--robot: no robot named '" + name + "' in " + sc.file + " (robots: " + known + ")");
  }
  return *r;
}

Mission mission_or_fail(const Scenario& sc, const std::string& robot, const std::string& text, bool from_scenario) {
  auto m = analyze_mission(sc, robot, text, from_scenario);
  if (!m) fail(m.error());
  return std::move(m).value();
}

nlohmann::json cells_json(const std::vector<Cell>& cells) {
  auto out = nlohmann::json::array();
  for (const Cell& c : cells) out.push_back({c.row, c.col});
  return out;
}

std::string term_text(const MissionTerm& t) {
  std::vector<Formula> atoms;
  for (const auto& a : t.atoms) atoms.push_back(make_atom(a.robot, a.cell));
  Formula psi = make_conjunction(atoms);
  Formula f = t.kind == TermKind::Eventually ? make_eventually(t.interval, psi) : make_always(t.interval, psi);
  return to_string(f);
}

std::string read_text_file(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) return {};
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

}  // namespace mitl::cli
