#pragma once
/// \file wire_limits.hpp
/// Bounds of the wire protocol (idl/mitl.idl). The generated code does not enforce them, so
/// convert() checks each one on the way in; data over a bound is rejected, never truncated.
#include <cstddef>
#include <cstdint>

namespace mitl::protocol {

inline constexpr std::size_t kMaxFormulaBytes = 4096;  ///< WireRequest::formula
inline constexpr std::size_t kMaxRequests = 64;        ///< WireRadio::requests
inline constexpr std::size_t kMaxAccepted = 64;        ///< WireRadio::accepted
inline constexpr std::size_t kMaxMessages = 64;        ///< Observation::inbox, Decision::outbox
inline constexpr std::size_t kMaxReports = 8;          ///< Decision::reports
inline constexpr std::size_t kMaxMoves = 256;          ///< Decision::moves (a promise's moves)
inline constexpr std::size_t kMaxMissionBytes = 16384; ///< WireReport::mission
inline constexpr std::size_t kMaxOutcomes = 64;        ///< WireReport::outcomes (one per request)
/// WireOutcome::detail. A conflict lists terms of the mission followed, so it gets the
/// mission's bound.
inline constexpr std::size_t kMaxDetailBytes = 16384;
inline constexpr std::size_t kMaxLinked = 64;          ///< Observation::linked
inline constexpr std::size_t kMaxTasks = 8;            ///< Observation::tasks (each at most kMaxFormulaBytes)
inline constexpr std::size_t kMaxRoster = 65535;       ///< robot ids are uint16
inline constexpr std::size_t kMaxProofBytes = 32;      ///< Observation::proof, Status::proof (HMAC-SHA256)

/// The largest serialized sample (XCDR1, encapsulation included) a reader takes in, per type:
/// the bound a receiver can check before it has decoded (or even reassembled) anything, so that
/// no writer on the domain can make it allocate more (docs/design.md, "Hostile domain").
/// Observations and decisions: below one UDP datagram, so a Fast DDS writer never fragments a
/// valid one. The field bounds above allow more in sum (64 messages of 64 requests of 4 KiB);
/// a radio message carries a handful of requests, and the samples of the shipped scenarios are
/// a few hundred bytes. Outbound convert() refuses a sample of ours over it (InvalidArgument,
/// wire_size.hpp), so an oversize sample on the wire is always someone else's.
inline constexpr std::size_t kMaxStreamSampleBytes = 60000;
/// Status: 16 bytes of fields, a 32-byte proof, two 16-byte nonces, lengths and CDR padding
/// (100 bytes at most).
inline constexpr std::size_t kMaxStatusSampleBytes = 160;
/// Control: three fields.
inline constexpr std::size_t kMaxControlSampleBytes = 64;
/// TaskOrder and TaskReply (a formula or a reason, nonces and a proof): the reply's reason bound
/// and the rest, with room.
inline constexpr std::size_t kMaxTaskSampleBytes = 16384 + 512;

/// Grid dimensions an inbound cell must lie in: 0 <= row < rows, 0 <= col < cols.
struct GridSize {
  int rows = 0;
  int cols = 0;
};

/// Observation::status values.
enum class ObservationStatus : std::uint8_t {
  Running = 0,  ///< a regular observation for `tick`
  Ended = 1,    ///< the run is over; no more observations follow
  Dropped = 2,  ///< the world declared this robot dropped; no more observations follow
  Hello = 3,    ///< no round: the world's nonce, for an agent to answer (run_proof.hpp)
};

/// Status::state values (agent life cycle, topic "mitl/status/<name>").
enum class AgentState : std::uint8_t {
  Starting = 0,  ///< participant up, world not matched yet
  Ready = 1,     ///< matched the world's observation writer: tick 0 will not be lost
  Running = 2,   ///< has replied to at least one observation
  Exiting = 3,   ///< leaving cleanly
  /// Still running, but others write on its observation topic (at most one every
  /// kFloodNoticeMs): its next decision may be late through no fault of its own, and the
  /// world does not count the flood against its deadline (docs/design.md "Hostile domain").
  Flooded = 4,
};

/// The least time between two Flooded statuses of one agent.
inline constexpr int kFloodNoticeMs = 100;

/// Control::command values (topic "mitl/control").
enum class ControlCommand : std::uint8_t {
  Start = 1,
  End = 2,
};

/// Status::vendor values: which DDS implementation an agent runs on (recorded in the trace).
enum class VendorCode : std::uint8_t {
  Unknown = 0,
  FastDds = 1,
  Cyclone = 2,
};

/// "fastdds", "cyclone" or "unknown".
[[nodiscard]] inline const char* to_string(VendorCode v) {
  switch (v) {
    case VendorCode::FastDds: return "fastdds";
    case VendorCode::Cyclone: return "cyclone";
    default: return "unknown";
  }
}

}  // namespace mitl::protocol
