#pragma once
/// \file cli_support.hpp
/// Small helpers shared by the subcommands: load-or-exit-2 wrappers and JSON of cells.
#include <nlohmann/json.hpp>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "mitl/formula/mission.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl::cli {

/// Loads and validates the scenario, or ends with exit 2 and the diagnostic.
Scenario load_or_fail(const std::string& path);
/// The bytes of file `path`; empty when it cannot be read (callers tell a missing file apart).
std::string read_text_file(const std::filesystem::path& path);
/// The robot's spec, or exit 2 naming the unknown robot.
const RobotSpec& robot_or_fail(const Scenario& sc, const std::string& name);
/// Analyzes a mission, or exit 2 with the diagnostic.
Mission mission_or_fail(const Scenario& sc, const std::string& robot, const std::string& text, bool from_scenario);
/// --arrivals poisson:RATE (`mitl sim`, `mitl launch`, campaigns' `arrivals`): the text of the
/// scenario file `path` with online tasks drawn for it from `seed` appended
/// (arrival_tasks_yaml(), task_arrivals.hpp), checked by loading it; exit 2 naming the flag
/// otherwise.
std::string scenario_text_with_arrivals(const std::string& path, const std::string& arrivals, std::uint64_t seed);
/// [[row, col], ...]
nlohmann::json cells_json(const std::vector<Cell>& cells);
/// The text of one term, cells as (row,col): "G[7,10] R1@(1,3)".
std::string term_text(const MissionTerm& t);

}  // namespace mitl::cli
