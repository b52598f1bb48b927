#pragma once
/// \file wire.hpp
/// The wire samples of idl/mitl.idl as plain C++ values, free of any middleware. Each DDS
/// adapter (transport/fastdds, transport/cyclone) copies its generated types field by field to
/// and from these; everything that decides what a sample means (validation, conversion to the
/// core messages, the session rules) works on these, so it is written once for every vendor and
/// tested without DDS. Field names, types and order follow the IDL exactly; the IDL's sequence
/// bounds are not enforced by every vendor's generated code, so protocol/convert checks them
/// (mitl/protocol/wire_limits.hpp).
#include <cstdint>
#include <string>
#include <vector>

namespace mitl::protocol::wire {

struct Cell {
  std::int32_t row = 0;
  std::int32_t col = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

struct Request {
  std::uint16_t origin = 0;
  std::uint16_t target = 0;
  std::string formula;
  friend bool operator==(const Request&, const Request&) = default;
};

struct Radio {
  std::uint16_t sender = 0;
  std::uint16_t recipient = 0;
  std::uint32_t seq = 0;
  std::uint8_t kind = 0;  ///< 1 requests, 2 ack (mitl::MessageKind)
  std::uint32_t ack_seq = 0;
  std::vector<Request> requests;
  std::vector<bool> accepted;
  friend bool operator==(const Radio&, const Radio&) = default;
};

/// World -> one robot, topic "mitl/obs/<name>".
struct Observation {
  std::uint16_t robot = 0;
  std::uint32_t tick = 0;
  Cell cell;
  std::vector<std::uint16_t> linked;
  std::vector<Radio> inbox;
  std::uint8_t status = 0;  ///< ObservationStatus
  std::uint64_t run_id = 0; ///< the run's tag, not its secret
  std::vector<std::uint8_t> proof;
  std::vector<std::uint8_t> nonce;  ///< Hello: the world's nonce; otherwise empty
  std::vector<std::string> tasks;   ///< live tasks given to the robot at `tick`
  friend bool operator==(const Observation&, const Observation&) = default;
};

/// An operator -> the world, topic "mitl/task": a task for a heavy robot (task_desk.hpp).
struct TaskOrder {
  std::uint64_t run_id = 0;           ///< the run's tag
  std::uint16_t robot = 0;
  std::uint32_t seq = 0;              ///< the operator's number for this order, from 1
  std::string mission;                ///< at most kMaxFormulaBytes
  std::vector<std::uint8_t> nonce;    ///< the operator's (fresh per process)
  std::vector<std::uint8_t> answers;  ///< the world's nonce it answers; empty: asks for it
  std::vector<std::uint8_t> proof;    ///< ProofRole::Operator; empty when asking
  friend bool operator==(const TaskOrder&, const TaskOrder&) = default;
};

/// What the world says to an operator (TaskReply::outcome).
enum class TaskOutcome : std::uint8_t {
  Challenge = 0,  ///< here is my nonce: prove your order over it
  Taken = 1,      ///< the task arrives at `tick`
  Refused = 2,    ///< not taken, `reason` says why
};

/// The world -> operators, topic "mitl/task_reply".
struct TaskReply {
  std::uint64_t run_id = 0;
  std::uint16_t robot = 0;
  std::uint32_t seq = 0;
  std::uint8_t outcome = 0;           ///< TaskOutcome
  std::uint32_t tick = 0;             ///< Taken: the arrival
  std::string reason;                 ///< Refused: why (at most kMaxDetailBytes)
  std::vector<std::uint8_t> nonce;    ///< the world's
  std::vector<std::uint8_t> answers;  ///< the operator's nonce
  std::vector<std::uint8_t> proof;    ///< ProofRole::Desk over the world's participant
  friend bool operator==(const TaskReply&, const TaskReply&) = default;
};

struct Outcome {
  bool accepted = false;
  std::uint8_t reason = 0;  ///< mitl::RejectReason
  std::string detail;
  friend bool operator==(const Outcome&, const Outcome&) = default;
};

struct Report {
  std::uint8_t kind = 0;  ///< mitl::AgentReport::Kind
  bool accepted = false;
  std::string mission;
  std::vector<std::string> requests;
  std::vector<Outcome> outcomes;
  friend bool operator==(const Report&, const Report&) = default;
};

struct Move {
  std::uint32_t tick = 0;
  Cell next;
  friend bool operator==(const Move&, const Move&) = default;
};

/// One robot -> world, topic "mitl/dec/<name>".
struct Decision {
  std::uint16_t robot = 0;
  std::uint32_t tick = 0;
  Cell next;
  std::vector<Radio> outbox;
  std::uint64_t run_id = 0;
  std::vector<Report> reports;
  std::uint32_t quiet_until = 0;
  std::vector<Move> moves;
  friend bool operator==(const Decision&, const Decision&) = default;
};

/// One robot -> world, topic "mitl/status/<name>".
struct Status {
  std::uint16_t robot = 0;
  std::uint32_t pid = 0;
  std::uint8_t state = 0;  ///< AgentState
  std::uint32_t tick = 0;
  std::vector<std::uint8_t> proof;
  std::uint8_t vendor = 0;  ///< the agent's DDS implementation (VendorCode)
  std::vector<std::uint8_t> nonce;    ///< the agent's own, drawn once per process
  std::vector<std::uint8_t> answers;  ///< the world nonce the proof answers; empty before a hello
  friend bool operator==(const Status&, const Status&) = default;
};

/// World -> everyone, topic "mitl/control".
struct Control {
  std::uint8_t command = 0;  ///< ControlCommand
  std::uint32_t tick = 0;
  std::uint64_t run_id = 0;
  friend bool operator==(const Control&, const Control&) = default;
};

}  // namespace mitl::protocol::wire
