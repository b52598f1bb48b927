#include "trace_reader.hpp"

#include <algorithm>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_support.hpp"
#include "command.hpp"
#include "mitl/trace/trace_reader.hpp"

namespace mitl::cli {

Recording read_recording(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) fail(path + ": cannot read the trace");
  std::stringstream text;
  text << f.rdbuf();
  if (!f) fail(path + ": cannot read the trace");
  auto trace = read_trace(text.str());
  if (!trace) {
    const std::vector<Diagnostic>& all = trace.error().diagnostics;
    const std::string more = all.size() > 1 ? " (and " + std::to_string(all.size() - 1) + " more problems)" : "";
    fail(path + ": " + all.front().format() + more);
  }
  return std::move(trace.value().recording);
}

Scenario with_trace_tasks(Scenario sc, const std::string& trace_path, const std::string& what) {
  const std::string text = read_text_file(trace_path);
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) fail(what + ": not a JSON trace");
  std::vector<TaskSpec> tasks;
  if (auto it = j.find("tasks"); it != j.end()) {
    if (!it->is_array()) fail(what + ": tasks: not an array");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const auto& t = (*it)[i];
      const std::string key = what + ": tasks[" + std::to_string(i) + "]";
      if (!t.is_object() || !t.contains("at") || !t["at"].is_number_unsigned() || !t.contains("robot") ||
          !t["robot"].is_string() || !t.contains("mission") || !t["mission"].is_string())
        fail(key + ": needs at (a tick), robot and mission (strings)");
      TaskSpec s;
      s.at = t["at"].get<Tick>();
      s.robot = t["robot"].get<std::string>();
      s.mission = t["mission"].get<std::string>();
      tasks.push_back(std::move(s));
    }
  }
  for (const TaskSpec& own : sc.tasks) {
    const bool there = std::any_of(tasks.begin(), tasks.end(), [&](const TaskSpec& t) {
      return t.at == own.at && t.robot == own.robot && t.mission == own.mission;
    });
    if (!there)
      fail(what + ": the trace is not of this scenario: it lacks tasks[" + std::to_string(own.index) +
           "] (" + own.robot + " at " + own.at_text + ")");
  }
  auto replaced = with_tasks(std::move(sc), std::move(tasks));
  if (!replaced) fail(what + ": " + replaced.error());
  return std::move(replaced.value());
}

}  // namespace mitl::cli
