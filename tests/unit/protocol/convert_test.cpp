// convert() pairs between core messages and wire types: round trips for every type, and every
// kind of malformed wire data rejected with the offending field named.
#include <gtest/gtest.h>

#include <string>

#include "mitl/base/error.hpp"
#include "mitl/protocol/convert.hpp"
#include "mitl/protocol/wire_size.hpp"

namespace mitl::protocol {
namespace {

const Roster kRoster({"R0", "R1", "R2"});
constexpr GridSize kGrid{10, 12};
constexpr std::uint64_t kRun = 0xC0FFEE;

Inbound inbound(std::uint16_t robot, TickRange ticks = {}) { return Inbound{kRoster, kGrid, robot, kRun, ticks}; }

Request sample_request() { return {"R1", "R2", "F[0,5] R2@(3,4) & G[6,8] R2@(3,5)"}; }

RadioMessage sample_requests_message() {
  RadioMessage m;
  m.sender = "R0";
  m.recipient = "R1";
  m.seq = 7;
  m.kind = MessageKind::Requests;
  m.requests = {sample_request(), {"R2", "R1", "G[1,2] R1@(0,0)"}};
  return m;
}

RadioMessage sample_ack() {
  RadioMessage m;
  m.sender = "R1";
  m.recipient = "R0";
  m.seq = 3;
  m.kind = MessageKind::Ack;
  m.ack_seq = 7;
  m.accepted = {true, false, true};
  return m;
}

Observation sample_observation() {
  Observation o;
  o.tick = 42;
  o.cell = {9, 11};
  o.linked = {"R0", "R2"};
  o.inbox = {sample_requests_message()};
  return o;
}

AgentReport sample_report() {
  AgentReport r;
  r.kind = AgentReport::Kind::Replan;
  r.accepted = true;
  r.mission = "F[0,5] R1@(3,4) & G[6,8] R1@(3,5)";
  r.requests = {"F[0,5] R1@(3,4)", "G[6,8] R1@(3,5)"};
  r.outcomes = {{true, RejectReason::None, ""}, {false, RejectReason::Conflict, "G[6,8] R1@(3,5) & G[5,9] R1@(0,0)"}};
  return r;
}

Decision sample_decision() {
  Decision d;
  d.tick = 42;
  d.next = {8, 11};
  d.outbox = {sample_ack()};
  d.reports = {sample_report(), AgentReport{AgentReport::Kind::NoSolution, false, "G[0,3] R1@(0,0)", {}, {}}};
  return d;
}

/// Expects `r` to be a failure whose key is `key`.
template <class T>
void expect_rejected(const Result<T>& r, const std::string& key) {
  ASSERT_FALSE(r.ok()) << "accepted malformed data, expected rejection at '" << key << "'";
  EXPECT_EQ(r.error().key, key) << r.error().message;
  EXPECT_FALSE(r.error().message.empty());
}

// ---- round trips ----

TEST(TransportConvert, CellRoundTrip) {
  for (Cell c : {Cell{0, 0}, Cell{9, 11}, Cell{4, 7}}) {
    auto back = convert(convert(c), kGrid);
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back.value(), c);
  }
}

TEST(TransportConvert, RequestRoundTrip) {
  const Request r = sample_request();
  const wire::Request w = convert(r, kRoster);
  EXPECT_EQ(w.origin, 1);
  EXPECT_EQ(w.target, 2);
  auto back = convert(w, kRoster);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value(), r);
}

TEST(TransportConvert, RadioRoundTripBothKinds) {
  for (const RadioMessage& m : {sample_requests_message(), sample_ack()}) {
    auto back = convert(convert(m, kRoster), kRoster);
    ASSERT_TRUE(back.ok()) << back.error().key << ": " << back.error().message;
    EXPECT_EQ(back.value(), m);
  }
}

TEST(TransportConvert, ObservationRoundTrip) {
  const Observation o = sample_observation();
  const wire::Observation w = convert(o, Outbound{kRoster, 1, kRun});
  EXPECT_EQ(w.robot, 1);
  EXPECT_EQ(w.run_id, kRun);
  EXPECT_EQ(w.status, static_cast<std::uint8_t>(ObservationStatus::Running));
  auto back = convert(w, inbound(1));
  ASSERT_TRUE(back.ok()) << back.error().key << ": " << back.error().message;
  EXPECT_EQ(back.value(), o);
}

// Rule: an observation carries the live tasks of its tick (at most kMaxTasks formulas, each a
// non-empty formula of at most kMaxFormulaBytes without NUL); anything else is rejected on the
// way in and refused on the way out.
TEST(TransportConvert, ObservationTasksRoundTripAndAreBounded) {
  Observation o = sample_observation();
  o.tasks = {"F[20,22] R1@(1,1)", "G[30,31] R1@(0,1)"};
  wire::Observation w = convert(o, Outbound{kRoster, 1, kRun});
  EXPECT_EQ(w.tasks, o.tasks);
  auto back = convert(w, inbound(1));
  ASSERT_TRUE(back.ok()) << back.error().key << ": " << back.error().message;
  EXPECT_EQ(back.value(), o);
  for (const std::string& bad : {std::string(kMaxFormulaBytes + 1, 'F'), std::string(" \t"), std::string("F[1,2]\0 x", 10)}) {
    wire::Observation v = w;
    v.tasks = {bad};
    auto r = convert(v, inbound(1));
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().key, "tasks[0]");
  }
  wire::Observation many = w;
  many.tasks.assign(kMaxTasks + 1, "F[1,2] R1@(1,1)");
  auto r = convert(many, inbound(1));
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().key, "tasks");
  Observation out = o;
  out.tasks.assign(kMaxTasks + 1, "F[1,2] R1@(1,1)");
  EXPECT_THROW((void)convert(out, Outbound{kRoster, 1, kRun}), InvalidArgument);
}

TEST(TransportConvert, EmptyObservationRoundTrip) {
  Observation o;
  auto back = convert(convert(o, Outbound{kRoster, 0, kRun}), inbound(0));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value(), o);
}

TEST(TransportConvert, DecisionRoundTrip) {
  const Decision d = sample_decision();
  const wire::Decision w = convert(d, Outbound{kRoster, 1, kRun});
  auto back = convert(w, inbound(1, TickRange::exactly(42)));
  ASSERT_TRUE(back.ok()) << back.error().key << ": " << back.error().message;
  EXPECT_EQ(back.value(), d);
}

TEST(TransportConvert, PromiseRoundTrip) {
  Decision d = sample_decision();
  d.quiet_until = 90;
  d.moves = {{43, {1, 2}}, {60, {1, 3}}, {90, {2, 3}}};
  auto back = convert(convert(d, Outbound{kRoster, 1, kRun}), inbound(1, TickRange::exactly(42)));
  ASSERT_TRUE(back.ok()) << back.error().key << ": " << back.error().message;
  EXPECT_EQ(back.value(), d);
  EXPECT_EQ(back.value().promised_next(42), d.next);
  EXPECT_EQ(back.value().promised_next(59), (Cell{1, 2}));
  EXPECT_EQ(back.value().promised_next(75), (Cell{1, 3}));
  d.quiet_until = kPromiseForever;  // as long as the run lasts: the largest wire tick
  back = convert(convert(d, Outbound{kRoster, 1, kRun}), inbound(1, TickRange::exactly(42)));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back.value().quiet_until, kPromiseForever);
}

TEST(TransportConvert, MalformedPromisesRejected) {
  Decision d = sample_decision();
  d.quiet_until = 90;
  d.moves = {{43, {1, 2}}, {60, {1, 3}}};
  const wire::Decision good = convert(d, Outbound{kRoster, 1, kRun});
  auto in = inbound(1, TickRange::exactly(42));
  wire::Decision w = good;
  w.moves[1].tick = 43;  // not ascending
  expect_rejected(convert(w, in), "moves[1].tick");
  w = good;
  w.moves[0].tick = 42;  // not after the decision's tick
  expect_rejected(convert(w, in), "moves[0].tick");
  w = good;
  w.moves[1].tick = 91;  // beyond the promise
  expect_rejected(convert(w, in), "moves[1].tick");
  w = good;
  w.moves[1].next = {10, 0};  // off the grid
  expect_rejected(convert(w, in), "moves[1].next");
  w = good;
  w.quiet_until = 42;  // moves without a promise
  expect_rejected(convert(w, in), "moves");
  w = good;
  w.moves.assign(kMaxMoves + 1, {43, {0, 0}});
  expect_rejected(convert(w, in), "moves");
  w = good;
  w.moves.clear();
  w.quiet_until = 10;  // a promise that ends before the decision is no promise
  auto none = convert(w, in);
  ASSERT_TRUE(none.ok());
  EXPECT_LE(none.value().quiet_until, none.value().tick);
}

TEST(TransportConvert, ReportRoundTripEveryKind) {
  for (auto kind : {AgentReport::Kind::Plan, AgentReport::Kind::Replan, AgentReport::Kind::NoSolution}) {
    AgentReport r = sample_report();
    r.kind = kind;
    auto back = convert(convert(r));
    ASSERT_TRUE(back.ok()) << back.error().key << ": " << back.error().message;
    EXPECT_EQ(back.value(), r);
  }
}

// A task report (AgentReport::Kind::Task) names its task first, with its own part's outcome
// deciding `accepted`; what it produced for others is handed on, never refused.
TEST(TransportConvert, TaskReportsRoundTripAndMustNameTheirTaskFirst) {
  AgentReport r;
  r.kind = AgentReport::Kind::Task;
  r.accepted = false;
  r.mission = "G[7,10] R1@(1,3)";
  r.requests = {"G[60,62] R1@W1.30 & F[90,100] R3@W3.10", "F[90,100] R3@(11,12)"};
  r.outcomes = {{false, RejectReason::Conflict, "G[67,70] R1@(1,15) & G[60,62] R1@(3,2)"},
                {true, RejectReason::None, "handed on for R3"}};
  auto back = convert(convert(r));
  ASSERT_TRUE(back.ok()) << back.error().key << ": " << back.error().message;
  EXPECT_EQ(back.value(), r);

  wire::Report w = convert(r);
  w.accepted = true;
  EXPECT_FALSE(convert(w).ok()) << "accepted differs from the own part's outcome";
  w = convert(r);
  w.outcomes[1].accepted = false;
  w.outcomes[1].reason = static_cast<std::uint8_t>(RejectReason::Conflict);
  auto refused = convert(w);
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().key, "outcomes[1]");
  w = convert(r);
  w.requests.clear();
  w.outcomes.clear();
  EXPECT_FALSE(convert(w).ok()) << "a task report without its task";
}

TEST(TransportConvert, OutcomeRoundTripEveryReason) {
  for (auto reason : {RejectReason::None, RejectReason::Past, RejectReason::Conflict, RejectReason::Budget,
                      RejectReason::NotForMe, RejectReason::OutsideFragment}) {
    const RequestOutcome o{reason == RejectReason::None, reason, std::string("because ") + to_string(reason)};
    const wire::Outcome w = convert(o);
    EXPECT_EQ(w.reason, static_cast<std::uint8_t>(reason));
    auto back = convert(w);
    ASSERT_TRUE(back.ok()) << back.error().key << ": " << back.error().message;
    EXPECT_EQ(back.value(), o);
  }
  RequestOutcome big{false, RejectReason::Conflict, std::string(kMaxDetailBytes, 'G')};
  auto back = convert(convert(big));
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->detail.size(), kMaxDetailBytes);
}

TEST(TransportConvert, FormulaAtTheBoundIsAccepted) {
  Request r = sample_request();
  r.formula = std::string(kMaxFormulaBytes, 'x');
  auto back = convert(convert(r, kRoster), kRoster);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->formula.size(), kMaxFormulaBytes);
}

// ---- malformed wire data ----

TEST(TransportConvert, OffGridCellsRejected) {
  for (auto [row, col] : {std::pair{-1, 0}, {0, -1}, {10, 0}, {0, 12}, {1 << 30, 5}}) {
    wire::Cell w;
    w.row = row;
    w.col = col;
    EXPECT_FALSE(convert(w, kGrid).ok()) << row << "," << col;
  }
  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.cell.row = 10;
  expect_rejected(convert(o, inbound(1)), "cell");
  wire::Decision d = convert(sample_decision(), Outbound{kRoster, 1, kRun});
  d.next.col = -3;
  expect_rejected(convert(d, inbound(1, TickRange::exactly(42))), "next");
}

TEST(TransportConvert, UnknownRobotIdsRejected) {
  wire::Request r = convert(sample_request(), kRoster);
  r.origin = 3;
  expect_rejected(convert(r, kRoster), "origin");
  r = convert(sample_request(), kRoster);
  r.target = 65535;
  expect_rejected(convert(r, kRoster), "target");

  wire::Radio m = convert(sample_requests_message(), kRoster);
  m.sender = 9;
  expect_rejected(convert(m, kRoster), "sender");
  m = convert(sample_requests_message(), kRoster);
  m.recipient = 3;
  expect_rejected(convert(m, kRoster), "recipient");

  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.linked.push_back(17);
  expect_rejected(convert(o, inbound(1)), "linked[2]");
  o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.inbox[0].requests[1].target = 40;
  expect_rejected(convert(o, inbound(1)), "inbox[0].requests[1].target");
}

TEST(TransportConvert, OversizeFormulaRejected) {
  const std::string ten_mb(10u << 20, 'F');
  wire::Request r = convert(sample_request(), kRoster);
  r.formula = ten_mb;
  expect_rejected(convert(r, kRoster), "formula");
  r.formula = std::string(kMaxFormulaBytes + 1, 'x');
  expect_rejected(convert(r, kRoster), "formula");

  // Nested inside an observation, the key names the exact field.
  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.inbox[0].requests[0].formula = ten_mb;
  expect_rejected(convert(o, inbound(1)), "inbox[0].requests[0].formula");
  wire::Decision d = convert(sample_decision(), Outbound{kRoster, 1, kRun});
  d.outbox[0].requests.push_back(convert(sample_request(), kRoster));
  d.outbox[0].requests[0].formula = ten_mb;
  expect_rejected(convert(d, inbound(1, TickRange::exactly(42))), "outbox[0].requests[0].formula");
}

TEST(TransportConvert, NulInFormulaRejected) {
  wire::Request r = convert(sample_request(), kRoster);
  r.formula = std::string("F[0,1] R2@(0,0)\0 & junk", 24);
  expect_rejected(convert(r, kRoster), "formula");
}

TEST(TransportConvert, TooManyEntriesRejected) {
  wire::Radio m = convert(sample_requests_message(), kRoster);
  m.requests.assign(kMaxRequests + 1, convert(sample_request(), kRoster));
  expect_rejected(convert(m, kRoster), "requests");
  m = convert(sample_ack(), kRoster);
  m.accepted.assign(kMaxAccepted + 1, true);
  expect_rejected(convert(m, kRoster), "accepted");

  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.inbox.assign(kMaxMessages + 1, o.inbox[0]);
  expect_rejected(convert(o, inbound(1)), "inbox");
  o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.linked.assign(kMaxLinked + 1, 0);
  expect_rejected(convert(o, inbound(1)), "linked");
  o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.inbox[0].requests.assign(kMaxRequests + 1, o.inbox[0].requests[0]);
  expect_rejected(convert(o, inbound(1)), "inbox[0].requests");

  wire::Decision d = convert(sample_decision(), Outbound{kRoster, 1, kRun});
  d.outbox.assign(kMaxMessages + 1, d.outbox[0]);
  expect_rejected(convert(d, inbound(1, TickRange::exactly(42))), "outbox");
}

TEST(TransportConvert, WrongRunRejected) {
  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun + 1});
  expect_rejected(convert(o, inbound(1)), "run_id");
  wire::Decision d = convert(sample_decision(), Outbound{kRoster, 1, 0});
  expect_rejected(convert(d, inbound(1, TickRange::exactly(42))), "run_id");
}

TEST(TransportConvert, WrongTickRejected) {
  wire::Decision d = convert(sample_decision(), Outbound{kRoster, 1, kRun});
  expect_rejected(convert(d, inbound(1, TickRange::exactly(41))), "tick");
  expect_rejected(convert(d, inbound(1, TickRange::exactly(43))), "tick");
  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  expect_rejected(convert(o, inbound(1, TickRange{43, 100})), "tick");  // stale
}

TEST(TransportConvert, WrongRobotRejected) {
  // A sample keyed for another robot (e.g. a misconfigured topic) is not this robot's.
  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  expect_rejected(convert(o, inbound(2)), "robot");
  wire::Decision d = convert(sample_decision(), Outbound{kRoster, 1, kRun});
  expect_rejected(convert(d, inbound(0, TickRange::exactly(42))), "robot");
}

TEST(TransportConvert, SpoofedAndMisaddressedMessagesRejected) {
  // A robot may only send as itself...
  wire::Decision d = convert(sample_decision(), Outbound{kRoster, 1, kRun});
  d.outbox[0].sender = 2;
  expect_rejected(convert(d, inbound(1, TickRange::exactly(42))), "outbox[0].sender");
  // ...and only receives messages addressed to it.
  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.inbox[0].recipient = 2;
  expect_rejected(convert(o, inbound(1)), "inbox[0].recipient");
}

TEST(TransportConvert, BadLinkedListsRejected) {
  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.linked.push_back(0);
  expect_rejected(convert(o, inbound(1)), "linked[2]");  // duplicate
  o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  o.linked.push_back(1);
  expect_rejected(convert(o, inbound(1)), "linked[2]");  // itself
}

TEST(TransportConvert, BadKindAndStatusRejected) {
  wire::Radio m = convert(sample_ack(), kRoster);
  for (std::uint8_t kind : {0, 3, 255}) {
    m.kind = kind;
    expect_rejected(convert(m, kRoster), "kind");
  }
  wire::Observation o = convert(sample_observation(), Outbound{kRoster, 1, kRun});
  for (std::uint8_t status : {1, 2, 9}) {
    o.status = status;
    expect_rejected(convert(o, inbound(1)), "status");
  }
}

TEST(TransportConvert, MalformedReportsRejected) {
  const auto decision = [] { return convert(sample_decision(), Outbound{kRoster, 1, kRun}); };
  const Inbound in = inbound(1, TickRange::exactly(42));
  wire::Decision d = decision();
  for (std::uint8_t kind : {0, 5, 255}) {
    d.reports[1].kind = kind;
    expect_rejected(convert(d, in), "reports[1].kind");
  }
  d = decision();
  d.reports[0].mission = std::string(10u << 20, 'G');
  expect_rejected(convert(d, in), "reports[0].mission");
  d = decision();
  d.reports[0].requests[1] = std::string(kMaxFormulaBytes + 1, 'F');
  expect_rejected(convert(d, in), "reports[0].requests[1]");
  d = decision();
  d.reports[0].requests.assign(kMaxRequests + 1, "F[0,1] R1@(0,0)");
  expect_rejected(convert(d, in), "reports[0].requests");
  d = decision();
  d.reports.assign(kMaxReports + 1, d.reports[0]);
  expect_rejected(convert(d, in), "reports");
  // Found by wire_fuzz: CDR carries an embedded NUL, re-serializing would cut the text there.
  d = decision();
  d.reports[0].mission = std::string("G[7,10] R1@(", 12) + '\0' + ",4)";
  expect_rejected(convert(d, in), "reports[0].mission");
  d = decision();
  d.reports[0].requests[1] = std::string("F[0,1]") + '\0' + "R1@(0,0)";
  expect_rejected(convert(d, in), "reports[0].requests[1]");
}

TEST(TransportConvert, MalformedOutcomesRejected) {
  // sample_report(): requests[0] accepted, requests[1] rejected (conflict).
  const auto decision = [] { return convert(sample_decision(), Outbound{kRoster, 1, kRun}); };
  const Inbound in = inbound(1, TickRange::exactly(42));
  wire::Decision d = decision();
  for (std::uint8_t reason : {6, 77, 255}) {
    d.reports[0].outcomes[1].reason = reason;
    expect_rejected(convert(d, in), "reports[0].outcomes[1].reason");
  }
  // The reason is 0 exactly when the request was accepted.
  d = decision();
  d.reports[0].outcomes[1].accepted = true;
  expect_rejected(convert(d, in), "reports[0].outcomes[1].accepted");
  d = decision();
  d.reports[0].outcomes[0].accepted = false;
  expect_rejected(convert(d, in), "reports[0].outcomes[0].accepted");
  d = decision();
  d.reports[0].outcomes[1].reason = 0;
  expect_rejected(convert(d, in), "reports[0].outcomes[1].accepted");
  // One outcome per request, no more, no fewer.
  d = decision();
  d.reports[0].outcomes.pop_back();
  expect_rejected(convert(d, in), "reports[0].outcomes");
  d = decision();
  d.reports[0].outcomes.push_back(d.reports[0].outcomes[0]);
  expect_rejected(convert(d, in), "reports[0].outcomes");
  d = decision();
  d.reports[1].outcomes.push_back(d.reports[0].outcomes[0]);  // a report without requests
  expect_rejected(convert(d, in), "reports[1].outcomes");
  d = decision();
  d.reports[0].outcomes.assign(kMaxOutcomes + 1, d.reports[0].outcomes[0]);
  expect_rejected(convert(d, in), "reports[0].outcomes");
  // The detail is bounded and NUL-free like every other string.
  d = decision();
  d.reports[0].outcomes[1].detail = std::string(kMaxDetailBytes + 1, 'G');
  expect_rejected(convert(d, in), "reports[0].outcomes[1].detail");
  d = decision();
  d.reports[0].outcomes[1].detail = std::string(10u << 20, 'G');
  expect_rejected(convert(d, in), "reports[0].outcomes[1].detail");
  d = decision();
  d.reports[0].outcomes[1].detail = std::string("G[6,8] R1@(3,5)") + '\0' + " & junk";
  expect_rejected(convert(d, in), "reports[0].outcomes[1].detail");
  // A replan switched to a new run exactly when it accepted some request.
  d = decision();
  d.reports[0].accepted = false;
  expect_rejected(convert(d, in), "reports[0].accepted");
  d = decision();
  d.reports[0].outcomes[0].accepted = false;
  d.reports[0].outcomes[0].reason = static_cast<std::uint8_t>(RejectReason::Past);
  expect_rejected(convert(d, in), "reports[0].accepted");
  // ...which says nothing about other kinds (a plan's "accepted" is "feasible").
  d = decision();
  d.reports[0].kind = static_cast<std::uint8_t>(AgentReport::Kind::Plan);
  d.reports[0].accepted = false;
  EXPECT_TRUE(convert(d, in).ok());
  // A replan of an empty delivery accepts nothing.
  d = decision();
  d.reports[0].requests.clear();
  d.reports[0].outcomes.clear();
  expect_rejected(convert(d, in), "reports[0].accepted");
  d.reports[0].accepted = false;
  EXPECT_TRUE(convert(d, in).ok());
}

// ---- the readers' byte bound (wire_limits.hpp, kMaxStreamSampleBytes) ----

// Rule: a sample of ours that every reader would refuse is not sent as if it were fine: within
// every field bound, but over the byte bound in sum, outbound convert() throws; one byte of
// formula less per request and it fits.
TEST(TransportConvert, OutboundSamplesOverTheByteBoundThrow) {
  Observation o = sample_observation();
  RadioMessage big = o.inbox.front();
  big.requests.assign(kMaxRequests, Request{"R0", "R1", std::string(kMaxFormulaBytes, 'x')});
  o.inbox = {big};
  EXPECT_THROW((void)convert(o, Outbound{kRoster, 1, kRun}), InvalidArgument);
  big.requests.assign(4, Request{"R0", "R1", std::string(kMaxFormulaBytes, 'x')});
  o.inbox = {big};
  EXPECT_NO_THROW((void)convert(o, Outbound{kRoster, 1, kRun}));

  Decision d = sample_decision();
  d.reports.assign(kMaxReports, sample_report());
  for (AgentReport& r : d.reports) r.mission.assign(kMaxMissionBytes, 'x');
  EXPECT_THROW((void)convert(d, Outbound{kRoster, 1, kRun}), InvalidArgument);
  EXPECT_LE(serialized_size(convert(sample_decision(), Outbound{kRoster, 1, kRun})), kMaxStreamSampleBytes);
}

// ---- outbound misuse throws ----

TEST(TransportConvert, OutboundMisuseThrows) {
  Request r = sample_request();
  r.origin = "R9";
  EXPECT_THROW((void)convert(r, kRoster), InvalidArgument);
  r = sample_request();
  r.formula.assign(kMaxFormulaBytes + 1, 'x');
  EXPECT_THROW((void)convert(r, kRoster), InvalidArgument);

  RadioMessage m = sample_ack();
  m.accepted.assign(kMaxAccepted + 1, true);
  EXPECT_THROW((void)convert(m, kRoster), InvalidArgument);

  Observation o = sample_observation();
  o.tick = -1;
  EXPECT_THROW((void)convert(o, Outbound{kRoster, 1, kRun}), InvalidArgument);
  o.tick = Tick{1} << 32;
  EXPECT_THROW((void)convert(o, Outbound{kRoster, 1, kRun}), InvalidArgument);
  o = sample_observation();
  EXPECT_THROW((void)convert(o, Outbound{kRoster, 2, kRun}), InvalidArgument);  // inbox is for R1

  Decision d = sample_decision();
  EXPECT_THROW((void)convert(d, Outbound{kRoster, 0, kRun}), InvalidArgument);  // outbox is from R1
  d = sample_decision();
  d.reports.assign(kMaxReports + 1, sample_report());
  EXPECT_THROW((void)convert(d, Outbound{kRoster, 1, kRun}), InvalidArgument);

  AgentReport rep = sample_report();
  rep.mission.assign(kMaxMissionBytes + 1, 'x');
  EXPECT_THROW((void)convert(rep), InvalidArgument);
  rep = sample_report();
  rep.requests.assign(1, std::string(kMaxFormulaBytes + 1, 'x'));
  EXPECT_THROW((void)convert(rep), InvalidArgument);
  rep = sample_report();
  rep.outcomes.pop_back();  // not one outcome per request
  EXPECT_THROW((void)convert(rep), InvalidArgument);
  rep = sample_report();
  rep.outcomes[1].reason = static_cast<RejectReason>(9);
  EXPECT_THROW((void)convert(rep), InvalidArgument);
  rep = sample_report();
  rep.outcomes[1].accepted = true;  // accepted, reason conflict
  EXPECT_THROW((void)convert(rep), InvalidArgument);
  rep = sample_report();
  rep.outcomes[1].detail.assign(kMaxDetailBytes + 1, 'x');
  EXPECT_THROW((void)convert(rep), InvalidArgument);
  rep = sample_report();
  rep.outcomes[1].detail = std::string("a") + '\0' + "b";  // fastcdr would cut it
  EXPECT_THROW((void)convert(rep), InvalidArgument);
}

TEST(TransportRoster, MapsNamesAndIds) {
  EXPECT_EQ(kRoster.id("R2"), 2);
  EXPECT_EQ(kRoster.id("R3"), std::nullopt);
  ASSERT_NE(kRoster.name(0), nullptr);
  EXPECT_EQ(*kRoster.name(0), "R0");
  EXPECT_EQ(kRoster.name(3), nullptr);
  EXPECT_THROW(Roster({}), InvalidArgument);
  EXPECT_THROW(Roster({"A", "B", "A"}), InvalidArgument);
  EXPECT_THROW(Roster({"A", ""}), InvalidArgument);
}

}  // namespace
}  // namespace mitl::protocol
