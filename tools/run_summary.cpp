#include "run_summary.hpp"

#include "mitl/trace/task_outcomes.hpp"

#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "mitl/exchange/scenario_sweep.hpp"
#include "mitl/exchange/sweep.hpp"
#include "mitl/formula/mission.hpp"
#include "mitl/formula/monitor.hpp"
#include "mitl/experiment/run_metrics.hpp"
#include "sweep_report.hpp"

namespace mitl::cli {

int print_run_summary(std::ostream& out, const Scenario& sc, const Recording& rec, const std::string& trace_path,
                      double wall_s) {
  const double k = sc.ticks_per_unit;
  auto when = [&](Tick t) {
    std::ostringstream s;
    s << "t=" << std::setprecision(4) << static_cast<double>(t) / k << " (tick " << t << ")";
    return s.str();
  };
  std::set<std::tuple<std::string, std::string, std::uint32_t>> shown;  // retries repeat a message
  for (const TraceEvent& e : rec.events) {
    if ((e.type == EventKind::Collect || e.type == EventKind::Deliver || e.type == EventKind::Relay) &&
        !shown.insert({to_string(e.type), e.from, e.seq}).second)
      continue;
    // Who carried what: with several agile robots the collector, the relays and the deliverer
    // differ.
    if (e.type == EventKind::Collect && !e.requests.empty()) {
      out << e.to << " collected " << e.requests.size() << " request(s) from " << e.from << " at " << when(e.tick) << "\n";
    } else if (e.type == EventKind::Relay && !e.requests.empty()) {
      out << e.from << " relayed " << e.requests.size() << " request(s) to " << e.to << " at " << when(e.tick) << "\n";
    } else if (e.type == EventKind::Deliver && !e.requests.empty()) {
      out << e.from << " delivered " << e.requests.size() << " request(s) to " << e.to << " at " << when(e.tick) << "\n";
    } else if (e.type == EventKind::Replan) {
      if (e.outcomes.size() == e.requests.size()) {
        // One line per delivered request: which were taken, and why the others were not.
        for (std::size_t i = 0; i < e.requests.size(); ++i) {
          const RequestOutcome& o = e.outcomes[i];
          out << e.robot << (o.accepted ? " accepted [" : " rejected [") << e.requests[i] << "] at " << when(e.tick);
          if (!o.accepted) {
            out << ": " << to_string(o.reason);
            if (!o.detail.empty()) out << (o.reason == RejectReason::Conflict ? " with " : ": ") << o.detail;
          }
          out << "\n";
        }
      } else {
        // A trace from before per-request outcomes: only whether the robot switched runs.
        out << e.robot << (e.ok ? " accepted" : " rejected") << " requests at " << when(e.tick);
        for (const auto& r : e.requests) out << "  [" << r << "]";
        out << "\n";
      }
    } else if (e.type == EventKind::Task && !e.requests.empty() && e.outcomes.size() == e.requests.size()) {
      const RequestOutcome& own = e.outcomes[0];
      out << e.robot << " given task [" << e.requests[0] << "] at " << when(e.tick) << ": own part "
          << (own.accepted ? "taken" : std::string("refused (") + to_string(own.reason) +
                                           (own.detail.empty() ? "" : ": " + own.detail) + ")");
      if (e.requests.size() > 1) out << "; " << e.requests.size() - 1 << " request(s) for others handed on";
      out << "\n";
    } else if (e.type == EventKind::Drop) {
      out << e.robot << " dropped at " << when(e.tick) << ": " << e.reason << "\n";
    } else if (e.type == EventKind::NoSolution) {
      // An undecided task (the planner's budget) is reported as "unknown: why", not as a conflict.
      if (e.mission.rfind("unknown:", 0) == 0) out << e.robot << ": no solution found (" << e.mission << ")\n";
      else out << e.robot << ": no solution (conflict: " << e.mission << ")\n";
    }
  }
  // Messages the radio did not carry, by reason (retries repeat them until they get through).
  std::map<std::string, int> lost;
  int lost_all = 0;
  for (const TraceEvent& e : rec.events)
    if (e.type == EventKind::Lost) ++lost[e.reason], ++lost_all;
  if (lost_all > 0) {
    out << "messages lost: " << lost_all << " (";
    bool first = true;
    for (const auto& [reason, n] : lost) out << (first ? "" : ", ") << n << " " << reason, first = false;
    out << "); retries resend a message until it is acknowledged\n";
  }
  // The exchange ends with the last event that carried something new (exchange_end_tick(): an
  // ack can follow the last replan); `mitl experiment` reports the same tick as the exchange time.
  if (const std::optional<Tick> end = exchange_end_tick(sc, rec)) {
    const Tick last_event = *end;
    // The bounds only (the exact evasion checks are `mitl check`'s business); the fastest heavy
    // robot decides Eq. 8.
    const ScenarioSweep sw = scenario_sweep(sc, false).value();
    if (sw.latency_bound) {
      // Continual exchange: rounds go on until the horizon, so the two-round bounds say nothing.
      out << "exchange continual until the horizon t=" << sc.horizon_text << "; last exchange event at "
          << when(last_event) << "\n";
    } else {
      out << "exchange finished at " << when(last_event) << "; worst-case bound " << when(sw.t_worst)
          << (last_event <= sw.t_worst ? " (within)" : " (EXCEEDED)")
          << (sw.agile_count == 1 ? " [R0 as implemented: re-sweeps and exchange waits included]\n"
                                  : " [the agile robots as implemented: re-sweeps, exchange waits and meeting included]\n");
      out << "  the paper's t_total (Lemma IV-5) = " << when(sw.t_total)
          << (last_event <= sw.t_total ? " (within)" : " (beyond)")
          << ": one sweep per region, no waits; not a guarantee for this implementation\n";
    }
    if (sw.latency_bound)
      out << "  delivery latency bound (continual exchange until the horizon): " << static_cast<double>(*sw.latency_bound) / k
          << " time units (" << *sw.latency_bound << " ticks) from a task producing a request to its delivery\n";
    for (const AgileDetection& d : sw.detection)
      if (!d.eq8_holds)
        out << "  Eq. 8 does not hold at the fastest heavy robot's speed: " << d.robot
            << " may sweep past a robot (mitl check)\n";
  }
  bool all = true, undecided = false;
  for (const auto& [robot, v] : rec.verdict) {
    all = all && v.satisfied;
    undecided = undecided || v.undecided;
    out << robot << ": " << (v.satisfied ? "satisfied" : v.undecided ? "undecided" : "VIOLATED");
    for (const auto& t : v.terms)
      if (!t.satisfied) out << "  [" << (t.undecided ? "undecided" : "violated") << ": " << t.term << "]";
    out << "\n";
  }
  // Each task judged by the Monitor on the recorded run, as a mission is (a task whose own part
  // was refused may still hold, or not).
  // Per task also when it was taken up and, per request it produced, when that was delivered
  // and its latency (docs/trace.md "Tasks": the same derivation as the trace's section).
  bool tasks_hold = true;
  if (!sc.tasks.empty() && !rec.truncated) {
    const std::vector<TaskOutcome> outcomes = task_outcomes(sc, rec);
    for (std::size_t i = 0; i < sc.tasks.size(); ++i) {
      const TaskOutcome& o = outcomes[i];
      if (!o.holds) continue;  // validated before the run
      tasks_hold = tasks_hold && *o.holds;
      out << "task at " << when(sc.tasks[i].at) << " for " << sc.tasks[i].robot << ": " << (*o.holds ? "holds" : "VIOLATED")
          << "  [" << sc.tasks[i].mission << "]";
      if (!o.taken_at) {
        out << "; the run ended before it reached its robot";
      } else {
        out << "; taken up at " << when(*o.taken_at) << (o.accepted ? "" : " (own part refused)");
        for (const TaskRequestOutcome& q : o.requests) {
          out << "; request [" << q.request << "] ";
          if (q.delivered)
          {
            std::ostringstream latency;
            latency << std::setprecision(4) << static_cast<double>(*q.delivered - *o.taken_at) / k;
            out << "delivered at " << when(*q.delivered) << ", latency " << latency.str() << " time units";
          }
          else
            out << "not delivered";
        }
      }
      out << "\n";
    }
  }
  if (rec.truncated && !rec.paths.empty())
    out << "the run was cut short at tick " << rec.paths.begin()->second.ticks() - 1
        << ": a term whose window had not closed is undecided\n";
  out << "verdict: "
      << (all ? (tasks_hold ? (sc.tasks.empty() ? "all missions hold" : "all missions and tasks hold")
                            : "all missions hold, some task does not")
              : undecided && rec.truncated ? "not every mission was decided before the run ended"
                                                                  : "some mission does not hold")
      << "\n";
  out << "trace: " << trace_path << "  (" << std::setprecision(3) << wall_s << " s wall)\n";
  return all ? 0 : 1;
}

}  // namespace mitl::cli
