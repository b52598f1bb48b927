#include "fastdds_wire.hpp"

namespace mitl::transport::detail {
namespace wire = protocol::wire;

namespace {

wire::Cell to_neutral(const mitl_wire::WireCell& c) { return {c.row(), c.col()}; }

wire::Radio to_neutral(const mitl_wire::WireRadio& r) {
  wire::Radio out;
  out.sender = r.sender();
  out.recipient = r.recipient();
  out.seq = r.seq();
  out.kind = r.kind();
  out.ack_seq = r.ack_seq();
  out.requests.reserve(r.requests().size());
  for (const mitl_wire::WireRequest& q : r.requests()) out.requests.push_back({q.origin(), q.target(), q.formula()});
  out.accepted = r.accepted();
  return out;
}

wire::Report to_neutral(const mitl_wire::WireReport& r) {
  wire::Report out;
  out.kind = r.kind();
  out.accepted = r.accepted();
  out.mission = r.mission();
  out.requests = r.requests();
  out.outcomes.reserve(r.outcomes().size());
  for (const mitl_wire::WireOutcome& o : r.outcomes()) out.outcomes.push_back({o.accepted(), o.reason(), o.detail()});
  return out;
}

mitl_wire::WireCell to_fastdds(const wire::Cell& c) {
  mitl_wire::WireCell out;
  out.row(c.row);
  out.col(c.col);
  return out;
}

mitl_wire::WireRadio to_fastdds(const wire::Radio& r) {
  mitl_wire::WireRadio out;
  out.sender(r.sender);
  out.recipient(r.recipient);
  out.seq(r.seq);
  out.kind(r.kind);
  out.ack_seq(r.ack_seq);
  out.requests().reserve(r.requests.size());
  for (const wire::Request& q : r.requests) {
    mitl_wire::WireRequest w;
    w.origin(q.origin);
    w.target(q.target);
    w.formula(q.formula);
    out.requests().push_back(std::move(w));
  }
  out.accepted(r.accepted);
  return out;
}

mitl_wire::WireReport to_fastdds(const wire::Report& r) {
  mitl_wire::WireReport out;
  out.kind(r.kind);
  out.accepted(r.accepted);
  out.mission(r.mission);
  out.requests(r.requests);
  out.outcomes().reserve(r.outcomes.size());
  for (const wire::Outcome& o : r.outcomes) {
    mitl_wire::WireOutcome w;
    w.accepted(o.accepted);
    w.reason(o.reason);
    w.detail(o.detail);
    out.outcomes().push_back(std::move(w));
  }
  return out;
}

}  // namespace

wire::Observation to_neutral(const mitl_wire::Observation& s) {
  wire::Observation out;
  out.robot = s.robot();
  out.tick = s.tick();
  out.cell = to_neutral(s.cell());
  out.linked = s.linked();
  out.inbox.reserve(s.inbox().size());
  for (const mitl_wire::WireRadio& r : s.inbox()) out.inbox.push_back(to_neutral(r));
  out.status = s.status();
  out.run_id = s.run_id();
  out.proof = s.proof();
  out.nonce = s.nonce();
  out.tasks = s.tasks();
  return out;
}

wire::Decision to_neutral(const mitl_wire::Decision& s) {
  wire::Decision out;
  out.robot = s.robot();
  out.tick = s.tick();
  out.next = to_neutral(s.next());
  out.outbox.reserve(s.outbox().size());
  for (const mitl_wire::WireRadio& r : s.outbox()) out.outbox.push_back(to_neutral(r));
  out.run_id = s.run_id();
  out.reports.reserve(s.reports().size());
  for (const mitl_wire::WireReport& r : s.reports()) out.reports.push_back(to_neutral(r));
  out.quiet_until = s.quiet_until();
  out.moves.reserve(s.moves().size());
  for (const mitl_wire::WireMove& m : s.moves()) out.moves.push_back({m.tick(), to_neutral(m.next())});
  return out;
}

wire::Status to_neutral(const mitl_wire::Status& s) {
  return {s.robot(), s.pid(), s.state(), s.tick(), s.proof(), s.vendor(), s.nonce(), s.answers()};
}

wire::Control to_neutral(const mitl_wire::Control& s) { return {s.command(), s.tick(), s.run_id()}; }

mitl_wire::Observation to_fastdds(const wire::Observation& s) {
  mitl_wire::Observation out;
  out.robot(s.robot);
  out.tick(s.tick);
  out.cell(to_fastdds(s.cell));
  out.linked(s.linked);
  out.inbox().reserve(s.inbox.size());
  for (const wire::Radio& r : s.inbox) out.inbox().push_back(to_fastdds(r));
  out.status(s.status);
  out.run_id(s.run_id);
  out.proof(s.proof);
  out.nonce(s.nonce);
  out.tasks(s.tasks);
  return out;
}

mitl_wire::Decision to_fastdds(const wire::Decision& s) {
  mitl_wire::Decision out;
  out.robot(s.robot);
  out.tick(s.tick);
  out.next(to_fastdds(s.next));
  out.outbox().reserve(s.outbox.size());
  for (const wire::Radio& r : s.outbox) out.outbox().push_back(to_fastdds(r));
  out.run_id(s.run_id);
  out.reports().reserve(s.reports.size());
  for (const wire::Report& r : s.reports) out.reports().push_back(to_fastdds(r));
  out.quiet_until(s.quiet_until);
  out.moves().reserve(s.moves.size());
  for (const wire::Move& m : s.moves) {
    mitl_wire::WireMove w;
    w.tick(m.tick);
    w.next(to_fastdds(m.next));
    out.moves().push_back(w);
  }
  return out;
}

mitl_wire::Status to_fastdds(const wire::Status& s) {
  mitl_wire::Status out;
  out.robot(s.robot);
  out.pid(s.pid);
  out.state(s.state);
  out.tick(s.tick);
  out.proof(s.proof);
  out.vendor(s.vendor);
  out.nonce(s.nonce);
  out.answers(s.answers);
  return out;
}

mitl_wire::Control to_fastdds(const wire::Control& s) {
  mitl_wire::Control out;
  out.command(s.command);
  out.tick(s.tick);
  out.run_id(s.run_id);
  return out;
}

wire::TaskOrder to_neutral(const mitl_wire::TaskOrder& s) {
  return {s.run_id(), s.robot(), s.seq(), s.mission(), s.nonce(), s.answers(), s.proof()};
}

wire::TaskReply to_neutral(const mitl_wire::TaskReply& s) {
  return {s.run_id(), s.robot(), s.seq(), s.outcome(), s.tick(), s.reason(), s.nonce(), s.answers(), s.proof()};
}

mitl_wire::TaskOrder to_fastdds(const wire::TaskOrder& s) {
  mitl_wire::TaskOrder out;
  out.run_id(s.run_id);
  out.robot(s.robot);
  out.seq(s.seq);
  out.mission(s.mission);
  out.nonce(s.nonce);
  out.answers(s.answers);
  out.proof(s.proof);
  return out;
}

mitl_wire::TaskReply to_fastdds(const wire::TaskReply& s) {
  mitl_wire::TaskReply out;
  out.run_id(s.run_id);
  out.robot(s.robot);
  out.seq(s.seq);
  out.outcome(s.outcome);
  out.tick(s.tick);
  out.reason(s.reason);
  out.nonce(s.nonce);
  out.answers(s.answers);
  out.proof(s.proof);
  return out;
}

}  // namespace mitl::transport::detail
