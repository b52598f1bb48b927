#include "mitl/experiment/run_metrics.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "mitl/trace/task_outcomes.hpp"

namespace mitl {
namespace {

std::optional<long long> integer_field(const nlohmann::json& run, const char* key) {
  if (!run.is_object()) return std::nullopt;
  const auto it = run.find(key);
  if (it == run.end() || !it->is_number_integer()) return std::nullopt;
  return it->get<long long>();
}

}  // namespace

std::optional<Tick> exchange_end_tick(const Scenario& sc, const Recording& rec) {
  if (sc.agile() == nullptr) return std::nullopt;
  bool replanned = false;
  Tick last = -1;
  // A message counts once, at its first copy; an acknowledgement once per message it answers,
  // and only one that tells an agile robot its delivery or relay arrived: a retry, a late
  // duplicate ack, or the ack that finally tells a heavy robot its bundle was collected long
  // ago (it only stops its resending) carries nothing for the exchange.
  std::set<std::tuple<EventKind, std::string, std::uint32_t>> messages;
  std::set<std::tuple<std::string, std::string, std::uint32_t>> acks;
  for (const TraceEvent& e : rec.events) {
    bool news = false;
    switch (e.type) {
      case EventKind::Replan: replanned = news = true; break;
      case EventKind::Collect:
      case EventKind::Deliver:
      case EventKind::Relay: news = messages.insert({e.type, e.from, e.seq}).second; break;
      case EventKind::Ack: {
        const RobotSpec* to = sc.robot(e.to);
        news = to != nullptr && to->kind == RobotKind::Agile && acks.insert({e.from, e.to, e.ack_seq}).second;
        break;
      }
      default: break;
    }
    if (news) last = std::max(last, e.tick);
  }
  if (!replanned) return std::nullopt;
  return last;
}

RunMetrics measure_run(const TraceFile& trace, const std::vector<FaultSpec>& faults) {
  const Scenario& sc = trace.scenario;
  const Recording& rec = trace.recording;
  RunMetrics m;
  m.ticks_per_unit = sc.ticks_per_unit > 0 ? sc.ticks_per_unit : 1;
  const double k = m.ticks_per_unit;
  m.all_held = !rec.verdict.empty();
  for (const auto& [robot, v] : rec.verdict) {
    m.verdict[robot] = v.satisfied;
    m.all_held = m.all_held && v.satisfied;
  }
  if (!rec.paths.empty()) m.ticks = static_cast<int>(rec.paths.begin()->second.size());
  std::set<std::tuple<EventKind, std::string, std::uint32_t>> seen;  // retries repeat a message
  std::map<std::string, Tick> drop_tick;
  for (const TraceEvent& e : rec.events) {
    switch (e.type) {
      case EventKind::Collect:
      case EventKind::Deliver:
        if (seen.insert({e.type, e.from, e.seq}).second)
          (e.type == EventKind::Collect ? m.collected : m.delivered) += static_cast<int>(e.requests.size());
        break;
      case EventKind::Replan:
        for (const RequestOutcome& o : e.outcomes) ++(o.accepted ? m.accepted : m.rejected);
        break;
      case EventKind::Drop:
        m.dropped.push_back(e.robot);
        drop_tick.emplace(e.robot, e.tick);
        break;
      case EventKind::Lost:
        ++m.lost;
        if (e.reason == "loss fault") ++m.lost_to_fault;
        break;
      default:
        break;
    }
  }
  m.exchange_end = exchange_end_tick(sc, rec);
  if (m.exchange_end) m.exchange_time = static_cast<double>(*m.exchange_end) / k;
  for (const FaultSpec& f : faults) {
    if (!fault_kind_info(f.kind).targets_process) continue;
    ++m.process_faults;
    const auto d = drop_tick.find(f.robot);
    const long long at = fault_tick(f.at, m.ticks_per_unit);
    if (d == drop_tick.end() || d->second < at) continue;
    ++m.faults_detected;
    const double latency = static_cast<double>(d->second - at) / k;
    m.detection_latency = std::max(m.detection_latency.value_or(latency), latency);
  }
  // The tasks as the trace writer derives them (so as check_trace() checks them).
  for (const TaskOutcome& t : task_outcomes(sc, rec)) {
    ++m.tasks;
    if (t.accepted) ++m.tasks_taken;
    if (t.holds.value_or(false)) ++m.tasks_held;
    for (const TaskRequestOutcome& q : t.requests) {
      ++m.task_requests;
      if (!q.delivered || !t.taken_at) continue;
      ++m.task_delivered;
      m.task_latencies.push_back(static_cast<double>(*q.delivered - *t.taken_at) / k);
    }
  }
  const nlohmann::json run = nlohmann::json::parse(trace.run.json, nullptr, false);
  m.rounds = integer_field(run, "rounds");
  m.agent_steps = integer_field(run, "agent_steps");
  return m;
}

}  // namespace mitl
