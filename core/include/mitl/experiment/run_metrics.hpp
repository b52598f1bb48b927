#pragma once
/// \file run_metrics.hpp
/// What one run achieved, measured on its trace (read with read_trace(), never from a
/// program's output): verdicts, requests, the exchange time, drops and how long after the
/// fault they came, rounds.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "mitl/experiment/fault_spec.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/trace/recording.hpp"
#include "mitl/trace/trace_reader.hpp"

namespace mitl {

/// The tick at which the request exchange ended: the last replan, or first copy of a collect,
/// deliver or relay message, or first acknowledgement to an agile robot of a delivery or relay
/// (an ack can follow the last replan). Retries, duplicate acks and the ack of a collected
/// bundle (it only stops a heavy robot's resending) do not move it. nullopt when the scenario has no
/// agile robot or no robot ever replanned (nothing was exchanged). `mitl sim`'s summary prints it against the
/// worst-case bound; experiments report it as the exchange time.
[[nodiscard]] std::optional<Tick> exchange_end_tick(const Scenario& sc, const Recording& rec);

/// The measurements of one run.
struct RunMetrics {
  std::map<std::string, bool> verdict;  ///< heavy robot with a mission -> its mission held
  bool all_held = false;                ///< every mission held (false when there is none)
  int collected = 0;  ///< requests the agile robot collected (each message once: retries repeat it)
  int delivered = 0;  ///< requests it delivered (likewise)
  int accepted = 0;   ///< delivered requests a replan took
  int rejected = 0;   ///< delivered requests a replan refused
  std::optional<Tick> exchange_end;     ///< exchange_end_tick()
  std::optional<double> exchange_time;  ///< exchange_end in time units
  std::vector<std::string> dropped;     ///< robots the world dropped, in event order
  /// Kill and stall faults whose robot the world dropped at or after the fault's tick.
  int faults_detected = 0;
  /// Kill and stall faults of the run (the denominator of faults_detected).
  int process_faults = 0;
  /// The largest (drop tick - fault tick) over the detected faults, in time units: how long the
  /// world took to notice. nullopt when no fault was detected.
  std::optional<double> detection_latency;
  int lost = 0;            ///< messages not delivered, for any reason
  int lost_to_fault = 0;   ///< of these, lost to the loss fault
  std::optional<long long> rounds;       ///< run.rounds of the trace, when it says
  std::optional<long long> agent_steps;  ///< run.agent_steps, when it says
  /// Online tasks (the trace's "tasks" section, docs/trace.md): how many the scenario had,
  /// whose own part was taken, that hold by the Monitor, the requests they produced and how
  /// many of these were delivered, and per delivered request its latency (delivered - taken_at,
  /// time units), in task order.
  int tasks = 0;
  int tasks_taken = 0;
  int tasks_held = 0;
  int task_requests = 0;
  int task_delivered = 0;
  std::vector<double> task_latencies;
  int ticks = 0;                         ///< ticks of the run (its paths' length)
  int ticks_per_unit = 1;
};

/// Measures a run on its trace. `faults` are the faults the run was given (kill and stall
/// count for detection; the fault's tick is fault_tick(at, ticks_per_unit), as `mitl launch`
/// fires it).
[[nodiscard]] RunMetrics measure_run(const TraceFile& trace, const std::vector<FaultSpec>& faults);

}  // namespace mitl
