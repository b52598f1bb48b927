#pragma once
/// \file recording.hpp
/// What a run produced, as the world records it and the trace format carries it.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/formula/verdict.hpp"
#include "mitl/model/cell.hpp"
#include "mitl/model/message.hpp"
#include "mitl/model/timed_path.hpp"

namespace mitl {

/// What a recorded event is (docs/trace.md, "events"); spelled in traces as to_string() says.
enum class EventKind {
  Collect,         ///< "collect": the agile robot took a heavy robot's requests
  Deliver,         ///< "deliver": the agile robot handed requests to their recipient
  Ack,             ///< "ack": an acknowledgement of a bundle
  Lost,            ///< "lost": a message the world did not deliver (no link, loss fault, dropped)
  InvalidMessage,  ///< "invalid_message": a message refused (wrong sender, unknown recipient)
  Plan,            ///< "plan": an agent's first plan
  Replan,          ///< "replan": an agent replanned on delivered requests
  NoSolution,      ///< "no_solution": an agent found no plan
  Drop,            ///< "drop": the world dropped a robot
  InvalidMove,     ///< "invalid_move": a move the world refused
  Relay,           ///< "relay": an agile robot handed requests to another agile robot
  Task,            ///< "task": an online task reached its robot (AgentReport::Kind::Task)
};

/// The kind's name in traces ("collect", "invalid_message", ...).
[[nodiscard]] const char* to_string(EventKind kind);
/// The kind named `name`; nullopt for any other text.
[[nodiscard]] std::optional<EventKind> parse_event_kind(std::string_view name);

/// One recorded event. Which fields are used depends on its kind (`type`):
///  collect / deliver: from, to, seq, requests (formula texts);
///  ack: from, to, seq, ack_seq, accepted;
///  lost: from, to, seq, reason ("not linked", "loss fault", "recipient dropped");
///  invalid_message: from, to, seq, reason (refused: wrong sender field, unknown recipient);
///  plan / replan / no_solution: robot, ok (written "accepted"), mission, requests;
///  replan also: outcomes, one per entry of requests in the same order (what became of each);
///  task: as replan; requests[0] the task, outcomes[0] its own part, requests[1..] the requests
///  it produced for others (AgentReport::Kind::Task);
///  drop: robot, reason; invalid_move: robot, reason.
struct TraceEvent {
  Tick tick = 0;
  EventKind type = EventKind::Drop;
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
  /// Every robot's cell at ticks 0 .. end, the same number of ticks for all; stored as changes
  /// (timed_path.hpp), so a long run of few moves stays small.
  std::map<std::string, TimedPath> paths;
  std::vector<TraceEvent> events;               ///< in tick order, then in order of occurrence
  std::map<std::string, RobotVerdict> verdict;  ///< heavy robots with a mission
  /// The run was cut short (rebuilt from a journal whose writer died): the paths end at the
  /// last tick recorded, and the verdict is evaluate_missions_so_far()'s (terms may be undecided).
  bool truncated = false;
  friend bool operator==(const Recording&, const Recording&) = default;
};

}  // namespace mitl
