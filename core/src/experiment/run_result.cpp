#include "mitl/experiment/run_result.hpp"

#include <nlohmann/json.hpp>

namespace mitl {
namespace {

using Json = nlohmann::ordered_json;

template <class T>
Json opt(const std::optional<T>& v) {
  return v ? Json(*v) : Json(nullptr);
}

Json metrics_json(const RunMetrics& m) {
  Json verdict = Json::object();
  for (const auto& [robot, held] : m.verdict) verdict[robot] = held;
  return {{"verdict", verdict},
          {"all_held", m.all_held},
          {"collected", m.collected},
          {"delivered", m.delivered},
          {"accepted", m.accepted},
          {"rejected", m.rejected},
          {"exchange_end_tick", opt(m.exchange_end)},
          {"exchange_time", opt(m.exchange_time)},
          {"dropped", m.dropped},
          {"process_faults", m.process_faults},
          {"faults_detected", m.faults_detected},
          {"detection_latency", opt(m.detection_latency)},
          {"lost", m.lost},
          {"lost_to_fault", m.lost_to_fault},
          {"rounds", opt(m.rounds)},
          {"agent_steps", opt(m.agent_steps)},
          {"tasks", m.tasks},
          {"tasks_taken", m.tasks_taken},
          {"tasks_held", m.tasks_held},
          {"task_requests", m.task_requests},
          {"task_delivered", m.task_delivered},
          {"task_latencies", m.task_latencies},
          {"ticks", m.ticks},
          {"ticks_per_unit", m.ticks_per_unit}};
}

template <class T>
std::optional<T> opt_get(const Json& j, const char* key) {
  const Json& v = j.at(key);
  if (v.is_null()) return std::nullopt;
  return v.get<T>();
}

RunMetrics metrics_from(const Json& j) {
  RunMetrics m;
  for (const auto& [robot, held] : j.at("verdict").items()) m.verdict[robot] = held.get<bool>();
  m.all_held = j.at("all_held").get<bool>();
  m.collected = j.at("collected").get<int>();
  m.delivered = j.at("delivered").get<int>();
  m.accepted = j.at("accepted").get<int>();
  m.rejected = j.at("rejected").get<int>();
  m.exchange_end = opt_get<Tick>(j, "exchange_end_tick");
  m.exchange_time = opt_get<double>(j, "exchange_time");
  m.dropped = j.at("dropped").get<std::vector<std::string>>();
  m.process_faults = j.at("process_faults").get<int>();
  m.faults_detected = j.at("faults_detected").get<int>();
  m.detection_latency = opt_get<double>(j, "detection_latency");
  m.lost = j.at("lost").get<int>();
  m.lost_to_fault = j.at("lost_to_fault").get<int>();
  m.rounds = opt_get<long long>(j, "rounds");
  m.agent_steps = opt_get<long long>(j, "agent_steps");
  // The task fields came later: a result written before them has no tasks.
  auto count = [&](const char* key) { return j.contains(key) ? j.at(key).get<int>() : 0; };
  m.tasks = count("tasks");
  m.tasks_taken = count("tasks_taken");
  m.tasks_held = count("tasks_held");
  m.task_requests = count("task_requests");
  m.task_delivered = count("task_delivered");
  if (j.contains("task_latencies")) m.task_latencies = j.at("task_latencies").get<std::vector<double>>();
  m.ticks = j.at("ticks").get<int>();
  m.ticks_per_unit = j.at("ticks_per_unit").get<int>();
  return m;
}

}  // namespace

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::Held: return "held";
    case RunStatus::Violated: return "violated";
    case RunStatus::Failed: return "failed";
    case RunStatus::Timeout: return "timeout";
  }
  return "failed";
}

RunStatus status_of(int exit_code, const std::optional<RunMetrics>& metrics) {
  if (!metrics) return RunStatus::Failed;
  if (exit_code == 0 && metrics->all_held) return RunStatus::Held;
  if (exit_code == 0 || exit_code == 1) return RunStatus::Violated;
  return RunStatus::Failed;
}

std::string write_run_result(const RunResult& r) {
  const Json j = {{"format", "mitl-experiment-run/1"},
                  {"id", r.id},
                  {"config", r.config_key},
                  {"status", to_string(r.status)},
                  {"exit_code", r.exit_code},
                  {"wall_s", r.wall_s},
                  {"trace", r.trace},
                  {"error", r.error},
                  {"command", r.command},
                  {"metrics", r.metrics ? metrics_json(*r.metrics) : Json(nullptr)}};
  return j.dump(2) + "\n";
}

Result<RunResult, std::string> read_run_result(std::string_view json_text, const RunConfig& expected) {
  using R = Result<RunResult, std::string>;
  const Json j = Json::parse(json_text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return R::failure("not JSON");
  try {
    if (j.at("format") != "mitl-experiment-run/1") return R::failure("not a mitl-experiment-run/1 result");
    RunResult r;
    r.id = j.at("id").get<std::string>();
    r.config_key = j.at("config").get<std::string>();
    if (r.id != expected.id || r.config_key != expected.config_key)
      return R::failure("written for another configuration (" + r.config_key + ")");
    const std::string status = j.at("status").get<std::string>();
    bool known = false;
    for (RunStatus s : {RunStatus::Held, RunStatus::Violated, RunStatus::Failed, RunStatus::Timeout})
      if (status == to_string(s)) {
        r.status = s;
        known = true;
      }
    if (!known) return R::failure("unknown status '" + status + "'");
    r.exit_code = j.at("exit_code").get<int>();
    r.wall_s = j.at("wall_s").get<double>();
    r.trace = j.at("trace").get<std::string>();
    r.error = j.at("error").get<std::string>();
    r.command = j.at("command").get<std::vector<std::string>>();
    if (!j.at("metrics").is_null()) r.metrics = metrics_from(j.at("metrics"));
    return r;
  } catch (const nlohmann::json::exception& e) {
    return R::failure(std::string("malformed result: ") + e.what());
  }
}

}  // namespace mitl
