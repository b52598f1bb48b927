#include "mitl/protocol/convert.hpp"

#include "mitl/protocol/wire_size.hpp"

#include <algorithm>
#include <string>
#include <unordered_set>

#include "mitl/base/error.hpp"

namespace mitl::protocol {
namespace {

template <class T>
Result<T> reject(std::string key, std::string message) {
  Diagnostic d;
  d.key = std::move(key);
  d.message = std::move(message);
  return Result<T>::failure(std::move(d));
}

/// Re-raises a nested failure with its key prefixed by the enclosing field ("inbox[2]").
template <class T, class U>
Result<T> nest(const std::string& prefix, const Result<U>& inner) {
  Diagnostic d = inner.error();
  d.key = d.key.empty() ? prefix : prefix + "." + d.key;
  return Result<T>::failure(std::move(d));
}

std::string indexed(const char* field, std::size_t i) { return std::string(field) + "[" + std::to_string(i) + "]"; }

std::uint32_t outbound_tick(Tick tick) {
  if (tick < 0 || tick > static_cast<Tick>(std::numeric_limits<std::uint32_t>::max())) {
    throw InvalidArgument("tick " + std::to_string(tick) + " does not fit the wire (uint32)");
  }
  return static_cast<std::uint32_t>(tick);
}

void outbound_count(std::size_t n, std::size_t max, const char* what) {
  if (n > max) {
    throw InvalidArgument(std::string(what) + ": " + std::to_string(n) + " entries, the wire allows " +
                          std::to_string(max));
  }
}

/// Throws InvalidArgument when a sample of ours is over the readers' byte bound: every reader
/// would refuse it (wire_limits.hpp, kMaxStreamSampleBytes), so it must not go out as if sent.
void outbound_size(std::size_t bytes, const char* what) {
  if (bytes > kMaxStreamSampleBytes) {
    throw InvalidArgument(std::string(what) + " of " + std::to_string(bytes) + " bytes on the wire, at most " +
                          std::to_string(kMaxStreamSampleBytes) + " allowed");
  }
}

/// Resolves an inbound robot id; nullptr when unknown.
const std::string* robot_name(const Roster& roster, std::uint16_t id) { return roster.name(id); }

std::string unknown_robot(std::uint16_t id, const Roster& roster) {
  return "unknown robot id " + std::to_string(id) + " (roster has " + std::to_string(roster.size()) + ")";
}

/// Common header checks of Observation and Decision: key, run and tick.
template <class T>
std::optional<Result<T>> check_header(std::uint16_t robot, std::uint64_t run_id, std::uint32_t tick,
                                      const Inbound& in) {
  if (robot != in.robot) {
    return reject<T>("robot", "sample is keyed for robot id " + std::to_string(robot) + ", expected " +
                                  std::to_string(in.robot));
  }
  if (run_id != in.run_id) {
    return reject<T>("run_id", "run id " + std::to_string(run_id) + " is not this run's (" +
                                   std::to_string(in.run_id) + ")");
  }
  if (static_cast<Tick>(tick) < in.ticks.min || static_cast<Tick>(tick) > in.ticks.max) {
    return reject<T>("tick", "tick " + std::to_string(tick) + " outside the expected [" +
                                 std::to_string(in.ticks.min) + ", " + std::to_string(in.ticks.max) + "]");
  }
  return std::nullopt;
}

}  // namespace

// ---- cells ----

wire::Cell convert(const Cell& cell) {
  wire::Cell w;
  w.row = cell.row;
  w.col = cell.col;
  return w;
}

Result<Cell> convert(const wire::Cell& wire, GridSize grid) {
  if (wire.row < 0 || wire.row >= grid.rows || wire.col < 0 || wire.col >= grid.cols) {
    return reject<Cell>("", "cell (" + std::to_string(wire.row) + "," + std::to_string(wire.col) +
                                ") is off the " + std::to_string(grid.rows) + "x" + std::to_string(grid.cols) +
                                " grid");
  }
  return Cell{wire.row, wire.col};
}

// ---- requests ----

wire::Request convert(const Request& request, const Roster& roster) {
  if (request.formula.size() > kMaxFormulaBytes) {
    throw InvalidArgument("request formula of " + std::to_string(request.formula.size()) +
                          " bytes, the wire allows " + std::to_string(kMaxFormulaBytes));
  }
  wire::Request w;
  w.origin = roster.require_id(request.origin);
  w.target = roster.require_id(request.target);
  w.formula = request.formula;
  return w;
}

Result<Request> convert(const wire::Request& wire, const Roster& roster) {
  const std::string* origin = robot_name(roster, wire.origin);
  if (!origin) return reject<Request>("origin", unknown_robot(wire.origin, roster));
  const std::string* target = robot_name(roster, wire.target);
  if (!target) return reject<Request>("target", unknown_robot(wire.target, roster));
  if (wire.formula.size() > kMaxFormulaBytes) {
    return reject<Request>("formula", "formula of " + std::to_string(wire.formula.size()) +
                                          " bytes, at most " + std::to_string(kMaxFormulaBytes) + " allowed");
  }
  // The formula's syntax is the receiving agent's business (it parses and may reject it); an
  // embedded NUL, though, would be cut silently by C-string APIs downstream.
  if (wire.formula.find('\0') != std::string::npos) {
    return reject<Request>("formula", "formula contains a NUL byte");
  }
  return Request{*origin, *target, wire.formula};
}

// ---- radio messages ----

wire::Radio convert(const RadioMessage& message, const Roster& roster) {
  outbound_count(message.requests.size(), kMaxRequests, "radio message requests");
  outbound_count(message.accepted.size(), kMaxAccepted, "radio message accepted flags");
  wire::Radio w;
  w.sender = roster.require_id(message.sender);
  w.recipient = roster.require_id(message.recipient);
  w.seq = message.seq;
  w.kind = static_cast<std::uint8_t>(message.kind);
  w.ack_seq = message.ack_seq;
  w.requests.reserve(message.requests.size());
  for (const Request& r : message.requests) w.requests.push_back(convert(r, roster));
  w.accepted = message.accepted;
  return w;
}

Result<RadioMessage> convert(const wire::Radio& wire, const Roster& roster) {
  RadioMessage m;
  const std::string* sender = robot_name(roster, wire.sender);
  if (!sender) return reject<RadioMessage>("sender", unknown_robot(wire.sender, roster));
  const std::string* recipient = robot_name(roster, wire.recipient);
  if (!recipient) return reject<RadioMessage>("recipient", unknown_robot(wire.recipient, roster));
  if (wire.kind != static_cast<std::uint8_t>(MessageKind::Requests) &&
      wire.kind != static_cast<std::uint8_t>(MessageKind::Ack)) {
    return reject<RadioMessage>("kind", "unknown message kind " + std::to_string(wire.kind));
  }
  if (wire.requests.size() > kMaxRequests) {
    return reject<RadioMessage>("requests", std::to_string(wire.requests.size()) + " requests, at most " +
                                                std::to_string(kMaxRequests) + " allowed");
  }
  if (wire.accepted.size() > kMaxAccepted) {
    return reject<RadioMessage>("accepted", std::to_string(wire.accepted.size()) + " flags, at most " +
                                                std::to_string(kMaxAccepted) + " allowed");
  }
  m.sender = *sender;
  m.recipient = *recipient;
  m.seq = wire.seq;
  m.kind = static_cast<MessageKind>(wire.kind);
  m.ack_seq = wire.ack_seq;
  m.requests.reserve(wire.requests.size());
  for (std::size_t i = 0; i < wire.requests.size(); ++i) {
    auto r = convert(wire.requests[i], roster);
    if (!r) return nest<RadioMessage>(indexed("requests", i), r);
    m.requests.push_back(std::move(r.value()));
  }
  m.accepted = wire.accepted;
  return m;
}

// ---- request outcomes ----

namespace {

/// The RejectReason named by a wire byte; nullopt for a byte no reason has.
std::optional<RejectReason> reject_reason(std::uint8_t byte) {
  if (byte > static_cast<std::uint8_t>(RejectReason::OutsideFragment)) return std::nullopt;
  return static_cast<RejectReason>(byte);
}

std::string reason_text(std::uint8_t byte) {
  auto r = reject_reason(byte);
  return std::to_string(byte) + " (" + (r ? to_string(*r) : "unknown") + ")";
}

}  // namespace

wire::Outcome convert(const RequestOutcome& outcome) {
  const auto byte = static_cast<std::uint8_t>(outcome.reason);
  if (!reject_reason(byte)) throw InvalidArgument("request outcome with unknown reason " + std::to_string(byte));
  if (outcome.accepted != (outcome.reason == RejectReason::None)) {
    throw InvalidArgument(std::string("request outcome ") + (outcome.accepted ? "accepted" : "rejected") +
                          " with reason " + reason_text(byte));
  }
  if (outcome.detail.size() > kMaxDetailBytes) {
    throw InvalidArgument("request outcome detail of " + std::to_string(outcome.detail.size()) +
                          " bytes, the wire allows " + std::to_string(kMaxDetailBytes));
  }
  if (outcome.detail.find('\0') != std::string::npos) {
    throw InvalidArgument("request outcome detail contains a NUL byte, the wire would cut it there");
  }
  wire::Outcome w;
  w.accepted = outcome.accepted;
  w.reason = byte;
  w.detail = outcome.detail;
  return w;
}

Result<RequestOutcome> convert(const wire::Outcome& wire) {
  auto reason = reject_reason(wire.reason);
  if (!reason) return reject<RequestOutcome>("reason", "unknown reject reason " + std::to_string(wire.reason));
  // An outcome that contradicts itself cannot be recorded as either: the trace would claim a
  // request was taken for a reason it was refused, or the other way round.
  if (wire.accepted != (*reason == RejectReason::None)) {
    return reject<RequestOutcome>("accepted", std::string(wire.accepted ? "accepted" : "rejected") +
                                                  " outcome with reason " + reason_text(wire.reason));
  }
  if (wire.detail.size() > kMaxDetailBytes) {
    return reject<RequestOutcome>("detail", "detail of " + std::to_string(wire.detail.size()) + " bytes, at most " +
                                                std::to_string(kMaxDetailBytes) + " allowed");
  }
  if (wire.detail.find('\0') != std::string::npos) {
    return reject<RequestOutcome>("detail", "detail contains a NUL byte");
  }
  return RequestOutcome{wire.accepted, *reason, wire.detail};
}

// ---- agent reports ----

wire::Report convert(const AgentReport& report) {
  if (report.mission.size() > kMaxMissionBytes) {
    throw InvalidArgument("report mission of " + std::to_string(report.mission.size()) + " bytes, the wire allows " +
                          std::to_string(kMaxMissionBytes));
  }
  outbound_count(report.requests.size(), kMaxRequests, "report requests");
  wire::Report w;
  w.kind = static_cast<std::uint8_t>(report.kind);
  w.accepted = report.accepted;
  w.mission = report.mission;
  for (const std::string& q : report.requests) {
    if (q.size() > kMaxFormulaBytes) {
      throw InvalidArgument("report request of " + std::to_string(q.size()) + " bytes, the wire allows " +
                            std::to_string(kMaxFormulaBytes));
    }
    w.requests.push_back(q);
  }
  if (report.outcomes.size() != report.requests.size()) {
    throw InvalidArgument("report with " + std::to_string(report.outcomes.size()) + " outcomes for " +
                          std::to_string(report.requests.size()) + " requests (one per request)");
  }
  w.outcomes.reserve(report.outcomes.size());
  for (const RequestOutcome& o : report.outcomes) w.outcomes.push_back(convert(o));
  return w;
}

Result<AgentReport> convert(const wire::Report& wire) {
  if (wire.kind < static_cast<std::uint8_t>(AgentReport::Kind::Plan) ||
      wire.kind > static_cast<std::uint8_t>(AgentReport::Kind::Task)) {
    return reject<AgentReport>("kind", "unknown report kind " + std::to_string(wire.kind));
  }
  if (wire.mission.size() > kMaxMissionBytes) {
    return reject<AgentReport>("mission", "mission of " + std::to_string(wire.mission.size()) + " bytes, at most " +
                                              std::to_string(kMaxMissionBytes) + " allowed");
  }
  if (wire.mission.find('\0') != std::string::npos) {
    return reject<AgentReport>("mission", "mission contains a NUL byte");
  }
  if (wire.requests.size() > kMaxRequests) {
    return reject<AgentReport>("requests", std::to_string(wire.requests.size()) + " requests, at most " +
                                               std::to_string(kMaxRequests) + " allowed");
  }
  AgentReport r;
  r.kind = static_cast<AgentReport::Kind>(wire.kind);
  r.accepted = wire.accepted;
  r.mission = wire.mission;
  for (std::size_t i = 0; i < wire.requests.size(); ++i) {
    if (wire.requests[i].size() > kMaxFormulaBytes) {
      return reject<AgentReport>(indexed("requests", i), "request of " + std::to_string(wire.requests[i].size()) +
                                                             " bytes, at most " + std::to_string(kMaxFormulaBytes));
    }
    if (wire.requests[i].find('\0') != std::string::npos) {
      return reject<AgentReport>(indexed("requests", i), "request contains a NUL byte");
    }
    r.requests.push_back(wire.requests[i]);
  }
  if (wire.outcomes.size() > kMaxOutcomes) {
    return reject<AgentReport>("outcomes", std::to_string(wire.outcomes.size()) + " outcomes, at most " +
                                               std::to_string(kMaxOutcomes) + " allowed");
  }
  if (wire.outcomes.size() != wire.requests.size()) {
    return reject<AgentReport>("outcomes", std::to_string(wire.outcomes.size()) + " outcomes for " +
                                               std::to_string(wire.requests.size()) +
                                               " requests, expected one per request");
  }
  bool any = false;
  r.outcomes.reserve(wire.outcomes.size());
  for (std::size_t i = 0; i < wire.outcomes.size(); ++i) {
    auto o = convert(wire.outcomes[i]);
    if (!o) return nest<AgentReport>(indexed("outcomes", i), o);
    any = any || o->accepted;
    r.outcomes.push_back(std::move(o.value()));
  }
  // A replan's `accepted` says it switched to a new run, which it does exactly when it took
  // some request.
  if (r.kind == AgentReport::Kind::Replan && r.accepted != any) {
    return reject<AgentReport>("accepted", r.accepted
                                               ? "replan says accepted (switched to a new run), but no outcome is accepted"
                                               : "replan says not accepted, but some outcome is accepted");
  }
  // A task's `accepted` says its own part was taken (outcomes[0]); what it produced for
  // others (outcomes[1..]) is handed on, never refused.
  if (r.kind == AgentReport::Kind::Task) {
    if (r.outcomes.empty()) return reject<AgentReport>("requests", "a task report names its task first");
    if (r.accepted != r.outcomes[0].accepted)
      return reject<AgentReport>("accepted", "task report's accepted differs from its own part's outcome");
    for (std::size_t i = 1; i < r.outcomes.size(); ++i)
      if (!r.outcomes[i].accepted)
        return reject<AgentReport>(indexed("outcomes", i), "a request a task produced is handed on, not refused");
  }
  return r;
}

// ---- observations ----

wire::Observation convert(const Observation& observation, const Outbound& out) {
  outbound_count(observation.linked.size(), kMaxLinked, "observation linked robots");
  outbound_count(observation.inbox.size(), kMaxMessages, "observation inbox");
  outbound_count(observation.tasks.size(), kMaxTasks, "observation tasks");
  for (const std::string& t : observation.tasks)
    if (t.size() > kMaxFormulaBytes) throw InvalidArgument("a task of " + std::to_string(t.size()) + " bytes, at most " + std::to_string(kMaxFormulaBytes));
  wire::Observation w;
  w.robot = out.robot;
  w.tick = outbound_tick(observation.tick);
  w.cell = convert(observation.cell);
  w.linked.reserve(observation.linked.size());
  for (const std::string& name : observation.linked) w.linked.push_back(out.roster.require_id(name));
  w.inbox.reserve(observation.inbox.size());
  for (const RadioMessage& m : observation.inbox) {
    if (out.roster.require_id(m.recipient) != out.robot) {
      throw InvalidArgument("inbox message for '" + m.recipient + "' in the observation of '" +
                            *out.roster.name(out.robot) + "'");
    }
    w.inbox.push_back(convert(m, out.roster));
  }
  w.status = static_cast<std::uint8_t>(ObservationStatus::Running);
  w.run_id = out.run_id;
  w.tasks = observation.tasks;
  // The world adds its proof afterwards: count it now.
  outbound_size(serialized_size(w) + kMaxProofBytes, "observation");
  return w;
}

Result<Observation> convert(const wire::Observation& wire, const Inbound& in) {
  if (auto bad = check_header<Observation>(wire.robot, wire.run_id, wire.tick, in)) return *bad;
  if (wire.status != static_cast<std::uint8_t>(ObservationStatus::Running)) {
    return reject<Observation>("status", "status " + std::to_string(wire.status) + " is not a running observation");
  }
  auto cell = convert(wire.cell, in.grid);
  if (!cell) return nest<Observation>("cell", cell);
  if (wire.linked.size() > kMaxLinked) {
    return reject<Observation>("linked", std::to_string(wire.linked.size()) + " linked robots, at most " +
                                             std::to_string(kMaxLinked) + " allowed");
  }
  if (wire.inbox.size() > kMaxMessages) {
    return reject<Observation>("inbox", std::to_string(wire.inbox.size()) + " messages, at most " +
                                            std::to_string(kMaxMessages) + " allowed");
  }
  if (wire.tasks.size() > kMaxTasks) {
    return reject<Observation>("tasks", std::to_string(wire.tasks.size()) + " tasks, at most " +
                                            std::to_string(kMaxTasks) + " allowed");
  }
  for (std::size_t i = 0; i < wire.tasks.size(); ++i) {
    if (wire.tasks[i].size() > kMaxFormulaBytes || wire.tasks[i].find('\0') != std::string::npos ||
        wire.tasks[i].find_first_not_of(" \t\r\n") == std::string::npos)
      return reject<Observation>(indexed("tasks", i), "not a formula of at most " + std::to_string(kMaxFormulaBytes) + " bytes");
  }
  // Whether the proof holds is the link's business (it knows the secret and the writer); its
  // size is checked here like every other bound.
  if (wire.proof.size() > kMaxProofBytes) {
    return reject<Observation>("proof", std::to_string(wire.proof.size()) + " bytes, at most " +
                                            std::to_string(kMaxProofBytes) + " allowed");
  }
  Observation o;
  o.tick = wire.tick;
  o.cell = cell.value();
  std::unordered_set<std::uint16_t> seen;
  for (std::size_t i = 0; i < wire.linked.size(); ++i) {
    const std::uint16_t id = wire.linked[i];
    const std::string* name = robot_name(in.roster, id);
    if (!name) return reject<Observation>(indexed("linked", i), unknown_robot(id, in.roster));
    if (id == in.robot) return reject<Observation>(indexed("linked", i), "a robot is not linked to itself");
    if (!seen.insert(id).second) return reject<Observation>(indexed("linked", i), "robot '" + *name + "' listed twice");
    o.linked.push_back(*name);
  }
  o.inbox.reserve(wire.inbox.size());
  for (std::size_t i = 0; i < wire.inbox.size(); ++i) {
    if (wire.inbox[i].recipient != in.robot) {
      return reject<Observation>(indexed("inbox", i) + ".recipient", "message is not addressed to this robot");
    }
    auto m = convert(wire.inbox[i], in.roster);
    if (!m) return nest<Observation>(indexed("inbox", i), m);
    o.inbox.push_back(std::move(m.value()));
  }
  o.tasks = wire.tasks;
  return o;
}

// ---- decisions ----

wire::Decision convert(const Decision& decision, const Outbound& out) {
  outbound_count(decision.outbox.size(), kMaxMessages, "decision outbox");
  wire::Decision w;
  w.robot = out.robot;
  w.tick = outbound_tick(decision.tick);
  w.next = convert(decision.next);
  w.outbox.reserve(decision.outbox.size());
  for (const RadioMessage& m : decision.outbox) {
    if (out.roster.require_id(m.sender) != out.robot) {
      throw InvalidArgument("outbox message from '" + m.sender + "' in the decision of '" +
                            *out.roster.name(out.robot) + "'");
    }
    w.outbox.push_back(convert(m, out.roster));
  }
  w.run_id = out.run_id;
  outbound_count(decision.reports.size(), kMaxReports, "decision reports");
  w.reports.reserve(decision.reports.size());
  for (const AgentReport& r : decision.reports) w.reports.push_back(convert(r));
  if (decision.quiet_until > decision.tick) {
    outbound_count(decision.moves.size(), kMaxMoves, "decision moves");
    w.quiet_until = static_cast<std::uint32_t>(std::min<Tick>(decision.quiet_until, kPromiseForever));
    w.moves.reserve(decision.moves.size());
    for (const PromisedMove& m : decision.moves) w.moves.push_back({outbound_tick(m.tick), convert(m.next)});
  }
  outbound_size(serialized_size(w), "decision");
  return w;
}

Result<Decision> convert(const wire::Decision& wire, const Inbound& in) {
  if (auto bad = check_header<Decision>(wire.robot, wire.run_id, wire.tick, in)) return *bad;
  auto next = convert(wire.next, in.grid);
  if (!next) return nest<Decision>("next", next);
  if (wire.outbox.size() > kMaxMessages) {
    return reject<Decision>("outbox", std::to_string(wire.outbox.size()) + " messages, at most " +
                                          std::to_string(kMaxMessages) + " allowed");
  }
  Decision d;
  d.tick = wire.tick;
  d.next = next.value();
  d.outbox.reserve(wire.outbox.size());
  for (std::size_t i = 0; i < wire.outbox.size(); ++i) {
    if (wire.outbox[i].sender != in.robot) {
      return reject<Decision>(indexed("outbox", i) + ".sender", "a robot may send only as itself");
    }
    auto m = convert(wire.outbox[i], in.roster);
    if (!m) return nest<Decision>(indexed("outbox", i), m);
    d.outbox.push_back(std::move(m.value()));
  }
  if (wire.reports.size() > kMaxReports) {
    return reject<Decision>("reports", std::to_string(wire.reports.size()) + " reports, at most " +
                                           std::to_string(kMaxReports) + " allowed");
  }
  d.reports.reserve(wire.reports.size());
  for (std::size_t i = 0; i < wire.reports.size(); ++i) {
    auto r = convert(wire.reports[i]);
    if (!r) return nest<Decision>(indexed("reports", i), r);
    d.reports.push_back(std::move(r.value()));
  }
  // A promise: every move inside (tick, quiet_until], ascending, on the grid. A robot that
  // promises nothing sends quiet_until <= tick and no moves.
  if (wire.quiet_until > wire.tick) {
    if (wire.moves.size() > kMaxMoves) {
      return reject<Decision>("moves", std::to_string(wire.moves.size()) + " moves, at most " +
                                           std::to_string(kMaxMoves) + " allowed");
    }
    d.quiet_until = wire.quiet_until;
    Tick after = d.tick;
    for (std::size_t i = 0; i < wire.moves.size(); ++i) {
      const Tick t = wire.moves[i].tick;
      if (t <= after || t > d.quiet_until) {
        return reject<Decision>(indexed("moves", i) + ".tick", "tick " + std::to_string(t) + " is not after " +
                                                                   std::to_string(after) + " and at most quiet_until " +
                                                                   std::to_string(d.quiet_until));
      }
      auto c = convert(wire.moves[i].next, in.grid);
      if (!c) return nest<Decision>(indexed("moves", i) + ".next", c);
      d.moves.push_back({t, c.value()});
      after = t;
    }
  } else if (!wire.moves.empty()) {
    return reject<Decision>("moves", "moves without a promise (quiet_until is not after tick)");
  }
  return d;
}

}  // namespace mitl::protocol
