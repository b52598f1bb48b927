#pragma once
/// \file message.hpp
/// What agents and the world exchange each tick (docs/design.md §3). These are the core types;
/// transport/ converts them to and from the IDL wire types.
#include <algorithm>
#include <cstdint>
#include <iterator>
#include <string>
#include <vector>

#include "mitl/model/cell.hpp"

namespace mitl {

/// One request ϕi,j for robot `target`, issued by robot `origin`. `formula` is a conjunction of
/// `F[a,b] target@(r,c)` / `G[a,b] target@(r,c)` terms in absolute time units, cells as (row,col).
struct Request {
  std::string origin;
  std::string target;
  std::string formula;
  friend bool operator==(const Request&, const Request&) = default;
};

enum class MessageKind : std::uint8_t {
  Requests = 1,  ///< carries `requests` (heavy → agile: collect; agile → heavy: deliver)
  Ack = 2,       ///< acknowledges message `ack_seq` of the recipient; `accepted` per request
};

/// A radio message. (sender, seq) identifies it: receivers ignore duplicates, senders retry
/// until acknowledged. The world delivers it only over a link at the tick it was sent.
struct RadioMessage {
  std::string sender;
  std::string recipient;
  std::uint32_t seq = 0;
  MessageKind kind = MessageKind::Requests;
  std::vector<Request> requests;   ///< Requests
  std::uint32_t ack_seq = 0;       ///< Ack: the acknowledged message's seq
  std::vector<bool> accepted;      ///< Ack of a delivery: per request, accepted by the replan
  friend bool operator==(const RadioMessage&, const RadioMessage&) = default;
};

/// The acknowledgement `acker` sends for message `msg` it received, numbered `seq`.
inline RadioMessage ack_for(const RadioMessage& msg, const std::string& acker, std::uint32_t seq) {
  RadioMessage ack;
  ack.sender = acker;
  ack.recipient = msg.sender;
  ack.seq = seq;
  ack.kind = MessageKind::Ack;
  ack.ack_seq = msg.seq;
  return ack;
}

/// What the world tells one robot at tick `tick`.
struct Observation {
  Tick tick = 0;
  Cell cell;                          ///< the robot's own cell at `tick`
  std::vector<std::string> linked;    ///< robots it can talk to at `tick` (sorted)
  std::vector<RadioMessage> inbox;    ///< messages delivered at `tick`
  /// Formulas of the tasks an operator gave the robot at `tick` (live injection, World::
  /// give_task), in arrival order. A scenario's own tasks are not sent: every agent reads them.
  std::vector<std::string> tasks;
  friend bool operator==(const Observation&, const Observation&) = default;
};

/// Why a delivered request was not taken (Replan reports, one per delivered request).
enum class RejectReason : std::uint8_t {
  None = 0,             ///< accepted
  Past = 1,             ///< its window is already lost on the robot's own recorded run
  Conflict = 2,         ///< no run meets it together with the terms already held
  Budget = 3,           ///< the planner ran out of budget before deciding
  NotForMe = 4,         ///< addressed to another robot
  OutsideFragment = 5,  ///< does not parse, or is not a conjunction of the recipient's own terms
};

/// Lower-case trace name: "accepted" for None, then "past", "conflict", "budget", "not-for-me",
/// "outside-fragment".
inline const char* to_string(RejectReason r) {
  switch (r) {
    case RejectReason::None: return "accepted";
    case RejectReason::Past: return "past";
    case RejectReason::Conflict: return "conflict";
    case RejectReason::Budget: return "budget";
    case RejectReason::NotForMe: return "not-for-me";
    case RejectReason::OutsideFragment: return "outside-fragment";
  }
  return "?";
}

/// What became of one delivered request.
struct RequestOutcome {
  bool accepted = false;
  RejectReason reason = RejectReason::None;  ///< None iff accepted
  /// For humans, may be empty. Conflict: the conflicting terms, " & "-joined (own obligations
  /// and requests already accepted, cells as (row,col)); Past: the term whose window is lost
  /// and why; Budget / OutsideFragment: the planner's or the parser's message.
  std::string detail;
  friend bool operator==(const RequestOutcome&, const RequestOutcome&) = default;
};

/// Something an agent did that the world records in the trace (it cannot see it otherwise).
struct AgentReport {
  enum class Kind : std::uint8_t {
    Plan = 1,        ///< initial synthesis of the independent task (accepted = feasible)
    Replan = 2,      ///< update after a delivery (accepted = switched to the new run)
    NoSolution = 3,  ///< the independent task is infeasible; `mission` lists the conflict
    /// An online task arrived (docs/design.md "Online tasks"): requests[0] is the task as
    /// given and outcomes[0] what became of its own part (accepted = switched to a run that
    /// includes it); requests[1..] are the requests it produced for others, each with outcome
    /// accepted (handed on to the agile robot); `mission` the formula now followed.
    Task = 4,
  };
  Kind kind = Kind::Plan;
  bool accepted = false;
  std::string mission;                ///< the formula now followed (or the conflicting terms)
  std::vector<std::string> requests;  ///< Replan: the delivered requests considered
  std::vector<RequestOutcome> outcomes;  ///< Replan: one per entry of `requests`, same order
  friend bool operator==(const AgentReport&, const AgentReport&) = default;
};

/// One promised move: from tick `tick` on, the robot decides `next` (docs/design.md §3.6).
struct PromisedMove {
  Tick tick = 0;
  Cell next;
  friend bool operator==(const PromisedMove&, const PromisedMove&) = default;
};

/// The largest tick a promise can reach: "as long as the run lasts".
inline constexpr Tick kPromiseForever = 0xFFFFFFFFLL;

/// A robot's answer for tick `tick`: where it is at tick + 1 and what it sends now.
///
/// Lookahead (docs/design.md §3.6): an agent may also promise what it will decide at the ticks
/// tick + 1 .. quiet_until as long as its observations stay *quiet*, i.e. the observation of
/// tick τ has an empty inbox, the same `linked` list as the observation this decision answers,
/// and the robot on the cell it chose for τ. Each promised decision moves to promised_next(τ),
/// sends nothing and reports nothing. The world then holds no round for the robot at those
/// ticks; the robot's next observation may skip them, and the robot must act as if it had
/// stepped through them. Agents are deterministic, so a promise is exactly what the agent would
/// have decided: a run with promises gives the trace of a run without.
struct Decision {
  Tick tick = 0;
  Cell next;                          ///< cell at tick + 1 (equal to the current cell to idle)
  std::vector<RadioMessage> outbox;   ///< sent at tick + 1, delivered over the links of tick + 1
  std::vector<AgentReport> reports;   ///< recorded by the world as events at `tick`
  Tick quiet_until = 0;               ///< last promised tick; <= tick: no promise
  std::vector<PromisedMove> moves;    ///< where the promised `next` changes: ticks ascending in (tick, quiet_until]
  friend bool operator==(const Decision&, const Decision&) = default;

  /// The `next` promised for tick τ in (tick, quiet_until]: that of the last move at or before
  /// τ, else `next`.
  [[nodiscard]] Cell promised_next(Tick tau) const {
    auto it = std::upper_bound(moves.begin(), moves.end(), tau, [](Tick t, const PromisedMove& m) { return t < m.tick; });
    return it == moves.begin() ? next : std::prev(it)->next;
  }
};

}  // namespace mitl
