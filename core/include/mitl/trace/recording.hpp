#pragma once
/// \file recording.hpp
/// What a run produced, as the world records it and the trace format carries it.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "mitl/formula/verdict.hpp"
#include "mitl/model/cell.hpp"
#include "mitl/model/message.hpp"

namespace mitl {

/// One recorded event. Which fields are used depends on `type`:
///  collect / deliver: from, to, seq, requests (formula texts);
///  ack: from, to, seq, ack_seq, accepted;
///  lost: from, to, seq, reason ("not linked", "loss fault", "recipient dropped");
///  invalid_message: from, to, seq, reason (refused: wrong sender field, unknown recipient);
///  plan / replan / no_solution: robot, ok (written "accepted"), mission, requests;
///  replan also: outcomes, one per entry of requests in the same order (what became of each);
///  drop: robot, reason; invalid_move: robot, reason.
struct TraceEvent {
  Tick tick = 0;
  std::string type;
  std::string from, to, robot;
  std::uint32_t seq = 0;
  std::vector<std::string> requests;
  std::vector<bool> accepted;
  /// plan/replan: accepted. For a replan: switched to a new run, i.e. some outcome is accepted.
  bool ok = false;
  /// replan: per delivered request, as the agent reported it (AgentReport::outcomes).
  std::vector<RequestOutcome> outcomes;
  std::string mission;
  std::string reason;
  std::uint32_t ack_seq = 0;  ///< ack: the acknowledged message's seq
  friend bool operator==(const TraceEvent&, const TraceEvent&) = default;
};

/// Everything a run produced, the deterministic part of a trace.
struct Recording {
  std::map<std::string, std::vector<Cell>> paths;  ///< dense, tick 0 .. end
  std::vector<TraceEvent> events;                  ///< in tick order, then in order of occurrence
  std::map<std::string, RobotVerdict> verdict;     ///< heavy robots with a mission
};

}  // namespace mitl
