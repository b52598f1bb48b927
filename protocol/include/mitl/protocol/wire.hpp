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
