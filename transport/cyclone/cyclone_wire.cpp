#include "cyclone_wire.hpp"

#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

namespace mitl::transport::cyclone {
namespace wire = protocol::wire;

namespace {

// ---- inbound ----

/// A deserialized string; Cyclone never leaves one null, but a zeroed sample has them.
std::string text(const char* s) { return s ? std::string(s) : std::string(); }

template <class Seq>
auto elements(const Seq& s) {
  struct Range {
    decltype(s._buffer) b;
    std::uint32_t n;
    auto begin() const { return b; }
    auto end() const { return b + n; }
  };
  return Range{s._buffer, s._buffer ? s._length : 0u};
}

wire::Cell to_neutral(const mitl_wire_WireCell& c) { return {c.row, c.col}; }

wire::Radio to_neutral(const mitl_wire_WireRadio& r) {
  wire::Radio out;
  out.sender = r.sender;
  out.recipient = r.recipient;
  out.seq = r.seq;
  out.kind = r.kind;
  out.ack_seq = r.ack_seq;
  out.requests.reserve(r.requests._length);
  for (const mitl_wire_WireRequest& q : elements(r.requests)) out.requests.push_back({q.origin, q.target, text(q.formula)});
  for (const bool b : elements(r.accepted)) out.accepted.push_back(b);
  return out;
}

wire::Report to_neutral(const mitl_wire_WireReport& r) {
  wire::Report out;
  out.kind = r.kind;
  out.accepted = r.accepted;
  out.mission = text(r.mission);
  out.requests.reserve(r.requests._length);
  for (const char* q : elements(r.requests)) out.requests.push_back(text(q));
  out.outcomes.reserve(r.outcomes._length);
  for (const mitl_wire_WireOutcome& o : elements(r.outcomes)) out.outcomes.push_back({o.accepted, o.reason, text(o.detail)});
  return out;
}

template <class Seq>
std::vector<wire::Radio> radios(const Seq& s) {
  std::vector<wire::Radio> out;
  out.reserve(s._length);
  for (const mitl_wire_WireRadio& r : elements(s)) out.push_back(to_neutral(r));
  return out;
}

// ---- outbound ----

/// Gives sequence `s` a Cyclone-owned buffer of `n` zeroed elements (released by
/// dds_sample_free through the descriptor, because _release is set).
template <class Seq>
auto* allocate(Seq& s, std::size_t n) {
  using Elem = std::remove_pointer_t<decltype(s._buffer)>;
  s._length = s._maximum = static_cast<std::uint32_t>(n);
  s._release = true;
  s._buffer = n == 0 ? nullptr : static_cast<Elem*>(dds_alloc(n * sizeof(Elem)));
  return s._buffer;
}

char* dup(const std::string& s) { return dds_string_dup(s.c_str()); }

template <class Seq, class T>
void copy_plain(Seq& s, const std::vector<T>& v) {
  auto* b = allocate(s, v.size());
  for (std::size_t i = 0; i < v.size(); ++i) b[i] = v[i];
}

mitl_wire_WireCell to_cyclone(const wire::Cell& c) { return {c.row, c.col}; }

void to_cyclone(const wire::Radio& r, mitl_wire_WireRadio& out) {
  out.sender = r.sender;
  out.recipient = r.recipient;
  out.seq = r.seq;
  out.kind = r.kind;
  out.ack_seq = r.ack_seq;
  auto* q = allocate(out.requests, r.requests.size());
  for (std::size_t i = 0; i < r.requests.size(); ++i) {
    q[i].origin = r.requests[i].origin;
    q[i].target = r.requests[i].target;
    q[i].formula = dup(r.requests[i].formula);
  }
  copy_plain(out.accepted, r.accepted);
}

void to_cyclone(const wire::Report& r, mitl_wire_WireReport& out) {
  out.kind = r.kind;
  out.accepted = r.accepted;
  out.mission = dup(r.mission);
  auto* q = allocate(out.requests, r.requests.size());
  for (std::size_t i = 0; i < r.requests.size(); ++i) q[i] = dup(r.requests[i]);
  auto* o = allocate(out.outcomes, r.outcomes.size());
  for (std::size_t i = 0; i < r.outcomes.size(); ++i) {
    o[i].accepted = r.outcomes[i].accepted;
    o[i].reason = r.outcomes[i].reason;
    o[i].detail = dup(r.outcomes[i].detail);
  }
}

template <class Seq>
void copy_radios(Seq& s, const std::vector<wire::Radio>& v) {
  auto* b = allocate(s, v.size());
  for (std::size_t i = 0; i < v.size(); ++i) to_cyclone(v[i], b[i]);
}

}  // namespace

wire::Observation to_neutral(const mitl_wire_Observation& s) {
  wire::Observation out;
  out.robot = s.robot;
  out.tick = s.tick;
  out.cell = to_neutral(s.cell);
  for (const std::uint16_t l : elements(s.linked)) out.linked.push_back(l);
  out.inbox = radios(s.inbox);
  out.status = s.status;
  out.run_id = s.run_id;
  for (const std::uint8_t b : elements(s.proof)) out.proof.push_back(b);
  for (const std::uint8_t b : elements(s.nonce)) out.nonce.push_back(b);
  for (const char* t : elements(s.tasks)) out.tasks.push_back(text(t));
  return out;
}

wire::Decision to_neutral(const mitl_wire_Decision& s) {
  wire::Decision out;
  out.robot = s.robot;
  out.tick = s.tick;
  out.next = to_neutral(s.next);
  out.outbox = radios(s.outbox);
  out.run_id = s.run_id;
  out.reports.reserve(s.reports._length);
  for (const mitl_wire_WireReport& r : elements(s.reports)) out.reports.push_back(to_neutral(r));
  out.quiet_until = s.quiet_until;
  for (const mitl_wire_WireMove& m : elements(s.moves)) out.moves.push_back({m.tick, to_neutral(m.next)});
  return out;
}

wire::Status to_neutral(const mitl_wire_Status& s) {
  wire::Status out;
  out.robot = s.robot;
  out.pid = s.pid;
  out.state = s.state;
  out.tick = s.tick;
  for (const std::uint8_t b : elements(s.proof)) out.proof.push_back(b);
  out.vendor = s.vendor;
  for (const std::uint8_t b : elements(s.nonce)) out.nonce.push_back(b);
  for (const std::uint8_t b : elements(s.answers)) out.answers.push_back(b);
  return out;
}

wire::Control to_neutral(const mitl_wire_Control& s) { return {s.command, s.tick, s.run_id}; }

void to_cyclone(const wire::Observation& s, CSample<mitl_wire_Observation>& out) {
  mitl_wire_Observation& o = out.get();
  o.robot = s.robot;
  o.tick = s.tick;
  o.cell = to_cyclone(s.cell);
  copy_plain(o.linked, s.linked);
  copy_radios(o.inbox, s.inbox);
  o.status = s.status;
  o.run_id = s.run_id;
  copy_plain(o.proof, s.proof);
  copy_plain(o.nonce, s.nonce);
  auto* t = allocate(o.tasks, s.tasks.size());
  for (std::size_t i = 0; i < s.tasks.size(); ++i) t[i] = dup(s.tasks[i]);
}

void to_cyclone(const wire::Decision& s, CSample<mitl_wire_Decision>& out) {
  mitl_wire_Decision& d = out.get();
  d.robot = s.robot;
  d.tick = s.tick;
  d.next = to_cyclone(s.next);
  copy_radios(d.outbox, s.outbox);
  d.run_id = s.run_id;
  auto* r = allocate(d.reports, s.reports.size());
  for (std::size_t i = 0; i < s.reports.size(); ++i) to_cyclone(s.reports[i], r[i]);
  d.quiet_until = s.quiet_until;
  auto* m = allocate(d.moves, s.moves.size());
  for (std::size_t i = 0; i < s.moves.size(); ++i) m[i] = {s.moves[i].tick, to_cyclone(s.moves[i].next)};
}

void to_cyclone(const wire::Status& s, CSample<mitl_wire_Status>& out) {
  mitl_wire_Status& st = out.get();
  st.robot = s.robot;
  st.pid = s.pid;
  st.state = s.state;
  st.tick = s.tick;
  copy_plain(st.proof, s.proof);
  st.vendor = s.vendor;
  copy_plain(st.nonce, s.nonce);
  copy_plain(st.answers, s.answers);
}

void to_cyclone(const wire::Control& s, CSample<mitl_wire_Control>& out) {
  mitl_wire_Control& c = out.get();
  c.command = s.command;
  c.tick = s.tick;
  c.run_id = s.run_id;
}

wire::TaskOrder to_neutral(const mitl_wire_TaskOrder& s) {
  wire::TaskOrder out;
  out.run_id = s.run_id;
  out.robot = s.robot;
  out.seq = s.seq;
  out.mission = text(s.mission);
  for (const std::uint8_t b : elements(s.nonce)) out.nonce.push_back(b);
  for (const std::uint8_t b : elements(s.answers)) out.answers.push_back(b);
  for (const std::uint8_t b : elements(s.proof)) out.proof.push_back(b);
  return out;
}

wire::TaskReply to_neutral(const mitl_wire_TaskReply& s) {
  wire::TaskReply out;
  out.run_id = s.run_id;
  out.robot = s.robot;
  out.seq = s.seq;
  out.outcome = s.outcome;
  out.tick = s.tick;
  out.reason = text(s.reason);
  for (const std::uint8_t b : elements(s.nonce)) out.nonce.push_back(b);
  for (const std::uint8_t b : elements(s.answers)) out.answers.push_back(b);
  for (const std::uint8_t b : elements(s.proof)) out.proof.push_back(b);
  return out;
}

void to_cyclone(const wire::TaskOrder& s, CSample<mitl_wire_TaskOrder>& out) {
  mitl_wire_TaskOrder& o = out.get();
  o.run_id = s.run_id;
  o.robot = s.robot;
  o.seq = s.seq;
  o.mission = dup(s.mission);
  copy_plain(o.nonce, s.nonce);
  copy_plain(o.answers, s.answers);
  copy_plain(o.proof, s.proof);
}

void to_cyclone(const wire::TaskReply& s, CSample<mitl_wire_TaskReply>& out) {
  mitl_wire_TaskReply& r = out.get();
  r.run_id = s.run_id;
  r.robot = s.robot;
  r.seq = s.seq;
  r.outcome = s.outcome;
  r.tick = s.tick;
  r.reason = dup(s.reason);
  copy_plain(r.nonce, s.nonce);
  copy_plain(r.answers, s.answers);
  copy_plain(r.proof, s.proof);
}

}  // namespace mitl::transport::cyclone
