// Online tasks of a scenario replaced from elsewhere (a trace's, a journal's): with_tasks().
#include <algorithm>
#include <cstdio>

#include "mitl/model/scenario.hpp"

namespace mitl {

Result<Scenario, std::string> with_tasks(Scenario scenario, std::vector<TaskSpec> tasks) {
  using R = Result<Scenario, std::string>;
  if (!tasks.empty() && !scenario.horizon) return R::failure("tasks: the scenario has no horizon, which tasks need");
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    TaskSpec& t = tasks[i];
    const std::string key = "tasks[" + std::to_string(i) + "]";
    const RobotSpec* r = scenario.robot(t.robot);
    if (r == nullptr) return R::failure(key + ".robot: unknown robot '" + t.robot + "'");
    if (r->kind != RobotKind::Heavy) return R::failure(key + ".robot: " + t.robot + " is an agile robot; tasks go to heavy robots");
    if (t.mission.find_first_not_of(" \t\r\n") == std::string::npos) return R::failure(key + ".mission: must be a non-empty formula");
    if (t.at < 0) return R::failure(key + ".at: negative");
    if (t.at > *scenario.horizon)
      return R::failure(key + ".at: task arrives at tick " + std::to_string(t.at) + ", after the horizon (tick " +
                        std::to_string(*scenario.horizon) + ")");
    if (t.at_text.empty()) t.at_text = ticks_as_time(t.at, scenario.ticks_per_unit);
    t.index = i;
    t.mission_location = {};
  }
  std::stable_sort(tasks.begin(), tasks.end(), [](const TaskSpec& a, const TaskSpec& b) { return a.at < b.at; });
  scenario.tasks = std::move(tasks);
  return scenario;
}

std::size_t insert_task(std::vector<TaskSpec>& tasks, TaskSpec task) {
  const auto place =
      std::upper_bound(tasks.begin(), tasks.end(), task.at, [](Tick at, const TaskSpec& s) { return at < s.at; });
  const auto k = static_cast<std::size_t>(place - tasks.begin());
  tasks.insert(place, std::move(task));
  return k;
}

std::string ticks_as_time(Tick tick, int ticks_per_unit) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", static_cast<double>(tick) / std::max(1, ticks_per_unit));
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

}  // namespace mitl
