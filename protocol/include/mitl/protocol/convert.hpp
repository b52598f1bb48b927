#pragma once
/// \file convert.hpp
/// convert() overload pairs between the core messages (mitl/message.hpp) and the wire types
/// generated from idl/mitl.idl.
///
/// Outbound (core -> wire) data comes from our own process and is trusted: a violation (unknown
/// robot, tick outside uint32, a bound exceeded) is misuse and throws mitl::InvalidArgument.
/// Inbound (wire -> core) data comes from another process and is untrusted: every id, cell,
/// count, length, run id and tick is checked and a violation is returned as a Diagnostic whose
/// `key` is the offending field path (e.g. "inbox[2].requests[0].formula"). Nothing is ever
/// truncated or clamped. convert() never logs; the bus and the link log what they reject.
#include <cstdint>
#include <limits>

#include "mitl/protocol/wire.hpp"
#include "mitl/model/cell.hpp"
#include "mitl/model/message.hpp"
#include "mitl/base/result.hpp"
#include "mitl/protocol/roster.hpp"
#include "mitl/protocol/wire_limits.hpp"

namespace mitl::protocol {

/// Closed tick interval an inbound sample must fall in.
struct TickRange {
  Tick min = 0;
  Tick max = std::numeric_limits<std::uint32_t>::max();
  [[nodiscard]] static TickRange exactly(Tick t) { return {t, t}; }
};

/// What an outbound Observation/Decision is stamped with.
struct Outbound {
  const Roster& roster;
  std::uint16_t robot;     ///< the robot the sample is for (Observation) or from (Decision)
  std::uint64_t run_id;    ///< the run's tag (what goes on the wire, not the run's secret)
};

/// What an inbound Observation/Decision is checked against.
struct Inbound {
  const Roster& roster;
  GridSize grid;
  std::uint16_t robot;     ///< the sample must be about this robot (its key)
  std::uint64_t run_id;    ///< the sample must carry this run tag
  TickRange ticks;         ///< the sample's tick must fall in here
};

// ---- cells ----
[[nodiscard]] wire::Cell convert(const Cell& cell);
[[nodiscard]] Result<Cell> convert(const wire::Cell& wire, GridSize grid);

// ---- requests ----
/// Throws InvalidArgument for unknown origin/target or a formula over kMaxFormulaBytes.
[[nodiscard]] wire::Request convert(const Request& request, const Roster& roster);
[[nodiscard]] Result<Request> convert(const wire::Request& wire, const Roster& roster);

// ---- radio messages ----
/// Throws InvalidArgument for unknown robots or more than kMaxRequests/kMaxAccepted entries.
[[nodiscard]] wire::Radio convert(const RadioMessage& message, const Roster& roster);
/// Checks robots, kind (1 or 2), entry counts and every request.
[[nodiscard]] Result<RadioMessage> convert(const wire::Radio& wire, const Roster& roster);

// ---- request outcomes (inside reports) ----
/// Throws InvalidArgument for a reason outside RejectReason, `accepted` disagreeing with the
/// reason (None exactly when accepted), or a detail over kMaxDetailBytes or with a NUL byte
/// (fastcdr would cut the text there).
[[nodiscard]] wire::Outcome convert(const RequestOutcome& outcome);
/// Checks the reason byte (0..5), that it is 0 exactly when accepted, and the detail's length
/// and NUL bytes; keys "reason", "accepted", "detail".
[[nodiscard]] Result<RequestOutcome> convert(const wire::Outcome& wire);

// ---- agent reports (inside decisions) ----
/// Throws InvalidArgument for a mission over kMaxMissionBytes, more than kMaxRequests requests,
/// a request over kMaxFormulaBytes, not one outcome per request, or a bad outcome.
[[nodiscard]] wire::Report convert(const AgentReport& report);
/// Checks kind (1..3), mission length, request count and lengths, one outcome per request
/// (key "outcomes"), every outcome ("outcomes[i].reason" ...), and for a replan that
/// `accepted` is true exactly when some outcome is (key "accepted").
[[nodiscard]] Result<AgentReport> convert(const wire::Report& wire);

// ---- observations (world -> robot) ----
/// Status is Running. Throws InvalidArgument for a tick outside [0, 2^32), unknown linked
/// robots, more than kMaxLinked/kMaxMessages entries, or an inbox message not addressed to
/// out.robot (the agent would reject it).
[[nodiscard]] wire::Observation convert(const Observation& observation, const Outbound& out);
/// Checks: key == in.robot, run_id, status Running, tick in in.ticks, cell on the grid, linked
/// robots known, distinct and not the robot itself, every inbox message valid and addressed to
/// in.robot, and all counts (the proof at most kMaxProofBytes; whether it holds is the
/// caller's check). The proof is left empty outbound: the world adds its own.
[[nodiscard]] Result<Observation> convert(const wire::Observation& wire, const Inbound& in);

// ---- decisions (robot -> world) ----
/// Throws InvalidArgument for a tick outside [0, 2^32), more than kMaxMessages messages or
/// kMaxReports reports, an outbox message whose sender is not out.robot, or a bad report.
[[nodiscard]] wire::Decision convert(const Decision& decision, const Outbound& out);
/// Checks: key == in.robot, run_id, tick in in.ticks, next cell on the grid, every outbox
/// message valid and sent by in.robot (a robot cannot speak for another), every report, and
/// all counts.
[[nodiscard]] Result<Decision> convert(const wire::Decision& wire, const Inbound& in);

}  // namespace mitl::protocol
