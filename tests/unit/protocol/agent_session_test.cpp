// AgentSession, one agent's side of the run protocol, driven in one process with no DDS: a
// recording AgentWire stands in for the adapter, and the tests call the on_*() event methods the
// way an adapter's listeners would (from listener threads of their own where the threading is
// part of the rule). The last tests wire a WorldSession and several AgentSessions together
// in-process, each side's events delivered on listener threads. Participants and endpoints are
// made-up GUIDs.
#include <gtest/gtest.h>

#include "support/listener_thread.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "mitl/base/error.hpp"
#include "mitl/protocol/agent_session.hpp"
#include "mitl/protocol/log.hpp"
#include "mitl/protocol/run_proof.hpp"
#include "mitl/protocol/world_session.hpp"

namespace mitl::protocol {
namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using Ms = std::chrono::milliseconds;

/// How long a test waits for something that must happen: only a failing test waits this long.
constexpr Ms kPatience = 5s;
/// "Well before kPatience": a wait that returned by then was woken, not timed out.
constexpr Ms kPromptly = 2s;
/// A timeout that is the behaviour under test.
constexpr Ms kShort = 50ms;

Ms since(Clock::time_point start) { return std::chrono::duration_cast<Ms>(Clock::now() - start); }

// The rejections these tests provoke on purpose would fill stderr.
[[maybe_unused]] const bool kQuiet = [] {
  set_log_sink([](std::string_view) {});
  return true;
}();

// ---------------------------------------------------------------------------------------------
// Identities and samples

const std::vector<std::string> kRoster{"R0", "R1", "R2"};
constexpr GridSize kGrid{4, 5};
/// The robot of the agent under test (not the first: ids 0 and 2 are "another robot").
constexpr std::uint16_t kRobot = 1;

RunSecret secret(std::uint8_t seed) {
  RunSecret::Bytes bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(seed + 7 * i);
  return RunSecret(bytes);
}
const RunSecret kSecret = secret(0x31);
const RunSecret kOtherSecret = secret(0x32);

ParticipantId participant(std::uint8_t n) {
  ParticipantId p;
  for (std::size_t i = 0; i < p.bytes.size(); ++i) p.bytes[i] = static_cast<std::uint8_t>(0x40 + i);
  p.bytes[11] = n;
  return p;
}
/// The nonce of the agent under test (AgentSessionOptions::nonce; a real one is fresh).
const std::vector<std::uint8_t> kAgentNonce(kNonceBytes, 0x3C);
const ParticipantId kWorld = participant(0xF0);
const ParticipantId kImpostor = participant(0xEE);
/// The participant of the agent of `robot` (kSelf for the one under test).
ParticipantId agent(std::uint16_t robot) { return participant(static_cast<std::uint8_t>(1 + robot)); }
const ParticipantId kSelf = agent(kRobot);
constexpr int kPid = 4321;

// Entity ids of the remote endpoints an agent matches.
constexpr std::uint8_t kObservationWriter = 0x02;  // the world's writer of mitl/obs/<robot>
constexpr std::uint8_t kDecisionReader = 0x07;     // the world's reader of mitl/dec/<robot>
constexpr std::uint8_t kControlWriter = 0x08;      // the world's writer of mitl/control
// Entity ids of an agent's own endpoints, as the world matches them.
constexpr std::uint8_t kDecisionWriter = 0x03;
constexpr std::uint8_t kObservationReader = 0x04;
EndpointId endpoint(const ParticipantId& p, std::uint8_t entity) {
  EndpointId e;
  std::copy(p.bytes.begin(), p.bytes.end(), e.bytes.begin());
  e.bytes[15] = entity;
  return e;
}

/// A running observation of the agent's robot as the world `prover` would send it in the run of
/// `s`: the run's tag and the world's proof over `prover`.
wire::Observation observation(std::uint32_t tick, wire::Cell cell = {1, 2}, const ParticipantId& prover = kWorld,
                              const RunSecret& s = kSecret) {
  wire::Observation o;
  o.robot = kRobot;
  o.tick = tick;
  o.cell = cell;
  o.status = static_cast<std::uint8_t>(ObservationStatus::Running);
  o.run_id = run_tag(s);
  o.proof = run_proof(s, ProofRole::World, prover, kRobot, kAgentNonce);
  return o;
}
/// A status-only observation (Ended, Dropped) from the world.
wire::Observation final_status(ObservationStatus status, std::uint32_t tick, const ParticipantId& prover = kWorld) {
  wire::Observation o = observation(tick, {0, 0}, prover);
  o.status = static_cast<std::uint8_t>(status);
  return o;
}
wire::Control control(ControlCommand command, std::uint64_t run = run_tag(kSecret)) {
  wire::Control c;
  c.command = static_cast<std::uint8_t>(command);
  c.run_id = run;
  return c;
}
Decision decision(Tick tick, Cell next = {1, 3}) {
  Decision d;
  d.tick = tick;
  d.next = next;
  return d;
}

AgentSessionOptions options(std::optional<RunSecret> s = kSecret, Ms startup = kPatience, Ms idle = kPatience) {
  AgentSessionOptions o;
  o.nonce = kAgentNonce;
  o.roster = kRoster;
  o.robot = kRoster[kRobot];
  o.grid = kGrid;
  o.secret = s;
  o.startup_timeout = startup;
  o.idle_timeout = idle;
  o.self = kSelf;
  o.pid = kPid;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Test doubles

using mitl::testing::Listener;

/// The adapter port: records every sample the session publishes.
class RecordingAgentWire final : public AgentWire {
 public:
  bool write_decision(const wire::Decision& sample) override {
    {
      std::lock_guard lock(mutex_);
      decisions_.push_back(sample);
    }
    cv_.notify_all();
    return true;
  }
  bool write_status(const wire::Status& sample) override {
    {
      std::lock_guard lock(mutex_);
      statuses_.push_back(sample);
    }
    cv_.notify_all();
    return true;
  }
  [[nodiscard]] std::vector<wire::Decision> decisions() const {
    std::lock_guard lock(mutex_);
    return decisions_;
  }
  [[nodiscard]] std::vector<wire::Status> statuses() const {
    std::lock_guard lock(mutex_);
    return statuses_;
  }
  /// The states of the statuses published, in order.
  [[nodiscard]] std::vector<AgentState> states() const {
    std::lock_guard lock(mutex_);
    std::vector<AgentState> out;
    for (const wire::Status& s : statuses_) out.push_back(static_cast<AgentState>(s.state));
    return out;
  }
  bool wait_statuses(std::size_t n, Ms timeout = kPatience) const {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return statuses_.size() >= n; });
  }
  bool wait_decisions(std::size_t n, Ms timeout = kPatience) const {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return decisions_.size() >= n; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::vector<wire::Decision> decisions_;
  std::vector<wire::Status> statuses_;
};

/// A session over a recording wire, with the adapter's events as one-liners.
struct Agent {
  explicit Agent(AgentSessionOptions o) : session(std::move(o), wire) {}

  void match_observation_writer(const ParticipantId& p = kWorld, int change = +1) {
    session.on_observation_writer(endpoint(p, kObservationWriter), change);
  }
  /// The three matches with the world's endpoints that make the agent Ready.
  void match_world(const ParticipantId& p = kWorld) {
    match_observation_writer(p);
    session.on_decision_reader(endpoint(p, kDecisionReader), +1);
    session.on_control_writer(endpoint(p, kControlWriter), +1);
  }
  void see(const wire::Observation& o, const ParticipantId& from = kWorld) { session.on_observation(from, o); }
  /// Matched, tick 0 delivered and returned by next(): the world is pinned.
  void start_run() {
    match_world();
    see(observation(0));
    auto o = session.next();
    ASSERT_TRUE(o);
    ASSERT_EQ(o->tick, 0);
  }

  RecordingAgentWire wire;
  AgentSession session;
};

using Match = std::function<void(Agent&)>;
const std::array<Match, 3> kMatches = {
    [](Agent& a) { a.match_observation_writer(); },
    [](Agent& a) { a.session.on_decision_reader(endpoint(kWorld, kDecisionReader), +1); },
    [](Agent& a) { a.session.on_control_writer(endpoint(kWorld, kControlWriter), +1); },
};
const std::array<const char*, 3> kMatchNames = {"observation writer", "decision reader", "control writer"};

// =============================================================================================
// Construction

// Rule: the options are checked up front (a robot not in the roster, a bad grid), and nothing is
// published before start(), which publishes Starting.
TEST(AgentSessionSetup, RejectsBadOptionsAndPublishesNothingBeforeStart) {
  RecordingAgentWire w;
  auto stranger = options();
  stranger.robot = "R9";
  EXPECT_THROW(AgentSession s(stranger, w), InvalidArgument);
  auto flat = options();
  flat.grid = {3, 0};
  EXPECT_THROW(AgentSession s(flat, w), InvalidArgument);

  Agent a(options());
  EXPECT_TRUE(a.wire.statuses().empty());
  a.session.start();
  const auto statuses = a.wire.statuses();
  ASSERT_EQ(statuses.size(), 1u);
  EXPECT_EQ(statuses[0].state, static_cast<std::uint8_t>(AgentState::Starting));
  EXPECT_EQ(statuses[0].robot, kRobot);
  EXPECT_EQ(statuses[0].pid, static_cast<std::uint32_t>(kPid));
  EXPECT_TRUE(run_proof_holds(statuses[0].proof, kSecret, ProofRole::Agent, kSelf, kRobot, kAgentNonce));
  EXPECT_EQ(a.session.end_reason(), LinkEnd::None);
  EXPECT_EQ(a.session.run_tag(), run_tag(kSecret));
  EXPECT_FALSE(a.session.world());
}

// =============================================================================================
// The Ready handshake

// Rule: Ready is not published while any one of the three matches (observation writer, decision
// reader, control writer) is missing.
TEST(AgentSessionReady, NotPublishedWhileAnyOfTheThreeMatchesIsMissing) {
  for (std::size_t missing = 0; missing < kMatches.size(); ++missing) {
    SCOPED_TRACE(std::string("missing: ") + kMatchNames[missing]);
    Agent a(options(kSecret, kShort));
    a.session.start();
    for (std::size_t i = 0; i < kMatches.size(); ++i)
      if (i != missing) kMatches[i](a);
    EXPECT_FALSE(a.session.next());
    EXPECT_EQ(a.session.end_reason(), LinkEnd::Timeout);
    EXPECT_EQ(a.wire.states(), std::vector<AgentState>{AgentState::Starting});
  }
}

// Rule: Ready is published once all three matches are present, whatever their order and even when
// they arrive on a listener thread while next() waits; it carries the robot, the pid and the
// agent's proof over its own participant; it is published once (a rematch does not repeat it),
// and Running follows the first decision, once.
TEST(AgentSessionReady, PublishedOnceAllThreeMatchesArePresentInAnyOrder) {
  std::array<std::size_t, 3> order{0, 1, 2};
  do {
    SCOPED_TRACE("order " + std::to_string(order[0]) + std::to_string(order[1]) + std::to_string(order[2]));
    Agent a(options());
    a.session.start();
    Listener listener;
    auto next = std::async(std::launch::async, [&] { return a.session.next(); });
    for (std::size_t i : order) listener.post([&a, i] { kMatches[i](a); });
    ASSERT_TRUE(a.wire.wait_statuses(2));
    const auto ready = a.wire.statuses()[1];
    EXPECT_EQ(ready.state, static_cast<std::uint8_t>(AgentState::Ready));
    EXPECT_EQ(ready.robot, kRobot);
    EXPECT_EQ(ready.pid, static_cast<std::uint32_t>(kPid));
    EXPECT_EQ(ready.tick, 0u);
    EXPECT_TRUE(run_proof_holds(ready.proof, kSecret, ProofRole::Agent, kSelf, kRobot, kAgentNonce));
    EXPECT_FALSE(run_proof_holds(ready.proof, kSecret, ProofRole::Agent, kImpostor, kRobot, kAgentNonce));

    // A rematch of the decision reader does not repeat Ready.
    listener.post([&a] {
      a.session.on_decision_reader(endpoint(kWorld, kDecisionReader), -1);
      a.session.on_decision_reader(endpoint(kWorld, kDecisionReader), +1);
    });
    listener.post([&a] { a.see(observation(0)); });
    ASSERT_EQ(next.wait_for(kPatience), std::future_status::ready);
    const auto first = next.get();
    ASSERT_TRUE(first);
    EXPECT_EQ(first->tick, 0);
    a.session.reply(decision(0));
    a.see(observation(1));
    ASSERT_TRUE(a.session.next());
    a.session.reply(decision(1));
    EXPECT_EQ(a.wire.states(), (std::vector<AgentState>{AgentState::Starting, AgentState::Ready, AgentState::Running}));
    EXPECT_EQ(a.wire.statuses()[2].tick, 0u);
  } while (std::next_permutation(order.begin(), order.end()));
}

// Rule: until its first observation the agent repeats Ready every 500 ms (the world's claim list
// is bounded; a flood of forged claims may have pushed ours out), and stops once it has one.
TEST(AgentSessionReady, RepeatedUntilTheFirstObservation) {
  Agent a(options(kSecret, Ms(1300), kShort));
  a.session.start();
  a.match_world();
  EXPECT_FALSE(a.session.next());  // no observation: Ready at 0, ~500 and ~1000 ms, then Timeout
  const auto states = a.wire.states();
  ASSERT_GE(states.size(), 3u);
  EXPECT_EQ(states[0], AgentState::Starting);
  for (std::size_t i = 1; i < states.size(); ++i) EXPECT_EQ(states[i], AgentState::Ready);
  EXPECT_GE(states.size(), 3u) << "Ready was not repeated";
  EXPECT_LE(states.size(), 5u) << "Ready was repeated more often than every 500 ms";

  Agent b(options(kSecret, Ms(1300), Ms(700)));
  b.session.start();
  b.match_world();
  b.see(observation(0));
  ASSERT_TRUE(b.session.next());
  b.session.reply(decision(0));
  EXPECT_FALSE(b.session.next());  // idle timeout: no Ready once an observation came
  EXPECT_EQ(b.wire.states(), (std::vector<AgentState>{AgentState::Starting, AgentState::Running}));
}

// Rule: an agent not told the secret proves nothing: its statuses carry no proof.
TEST(AgentSessionReady, WithoutASecretStatusesCarryNoProof) {
  Agent a(options(std::nullopt, kShort));
  a.session.start();
  a.match_world();
  EXPECT_FALSE(a.session.next());  // sends Ready, then times out
  const auto statuses = a.wire.statuses();
  ASSERT_EQ(statuses.size(), 2u);
  EXPECT_EQ(statuses[1].state, static_cast<std::uint8_t>(AgentState::Ready));
  for (const auto& s : statuses) EXPECT_TRUE(s.proof.empty());
}

// =============================================================================================
// Which participant is the world

// Rule: the first observation followed must be tick 0: a later tick, even with a valid world proof,
// is ignored and pins nobody.
TEST(AgentSessionWorld, FirstObservationMustBeTickZero) {
  Agent a(options());
  a.match_world();
  a.see(observation(1, {3, 3}));
  a.see(observation(7, {3, 3}));
  EXPECT_FALSE(a.session.world());
  a.see(observation(0));
  EXPECT_EQ(a.session.world(), kWorld);
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 0);
  EXPECT_EQ(o->cell, (Cell{1, 2}));
}

// Rule (agent told the secret): the first observation must carry the world's proof over its
// sender; with no proof, a proof over another participant (a replay of the real world's sample by
// someone else), for another robot, of another run, or of the agent role, it is ignored and pins
// nobody; the real world's observation then pins the real world, and from then on the replayed
// proof does not let anyone else in either.
TEST(AgentSessionWorld, FirstObservationMustCarryAValidWorldProof) {
  Agent a(options());
  a.match_world();
  a.match_world(kImpostor);
  auto none = observation(0, {3, 3}, kImpostor);
  none.proof.clear();
  a.see(none, kImpostor);
  a.see(observation(0, {3, 3}, kWorld), kImpostor);  // the real world's sample, replayed
  auto other_robot = observation(0, {3, 3}, kImpostor);
  other_robot.proof = run_proof(kSecret, ProofRole::World, kImpostor, 2, kAgentNonce);
  a.see(other_robot, kImpostor);
  auto other_run = observation(0, {3, 3}, kImpostor);
  other_run.proof = run_proof(kOtherSecret, ProofRole::World, kImpostor, kRobot, kAgentNonce);
  a.see(other_run, kImpostor);
  auto agent_role = observation(0, {3, 3}, kImpostor);
  agent_role.proof = run_proof(kSecret, ProofRole::Agent, kImpostor, kRobot, kAgentNonce);
  a.see(agent_role, kImpostor);
  EXPECT_FALSE(a.session.world());

  a.see(observation(0, {1, 2}));
  EXPECT_EQ(a.session.world(), kWorld);
  a.see(observation(1, {3, 3}, kWorld), kImpostor);
  a.see(observation(1, {2, 2}));
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->cell, (Cell{1, 2}));
  o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 1);
  EXPECT_EQ(o->cell, (Cell{2, 2}));
}

/// One kind of observation an agent must ignore once it follows a world, in place of tick 1.
struct IgnoredObservation {
  std::string name;
  std::function<void(Agent&)> send;
};

class AgentSessionIgnoredObservation : public ::testing::TestWithParam<IgnoredObservation> {};

// Rule: once the world is pinned, an observation from another participant (even with the world's
// proof copied), with another run tag, for an earlier tick (a replay), for another robot, or
// invalid (cell off the grid, linked to itself or to an unknown robot, an inbox message for
// someone else, an unknown status) is ignored: next() returns the next valid one.
TEST_P(AgentSessionIgnoredObservation, IsIgnoredAndTheNextValidOneIsReturned) {
  Agent a(options());
  a.start_run();
  GetParam().send(a);
  a.see(observation(1, {2, 3}));
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 1);
  EXPECT_EQ(o->cell, (Cell{2, 3}));
  EXPECT_TRUE(o->linked.empty());
  EXPECT_TRUE(o->inbox.empty());
  EXPECT_EQ(a.session.world(), kWorld);
  EXPECT_EQ(a.session.run_tag(), run_tag(kSecret));
  EXPECT_EQ(a.session.end_reason(), LinkEnd::None);
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, AgentSessionIgnoredObservation,
    ::testing::Values(
        IgnoredObservation{"FromAnotherParticipant",
                           [](Agent& a) { a.see(observation(1, {3, 3}), kImpostor); }},
        IgnoredObservation{"WithAnotherRunTag",
                           [](Agent& a) {
                             auto o = observation(1, {3, 3});
                             o.run_id = run_tag(kOtherSecret);
                             a.see(o);
                           }},
        IgnoredObservation{"ReplayOfTheFirstTick", [](Agent& a) { a.see(observation(0, {3, 3})); }},
        IgnoredObservation{"ForAnotherRobot",
                           [](Agent& a) {
                             auto o = observation(1, {3, 3});
                             o.robot = 2;
                             a.see(o);
                           }},
        IgnoredObservation{"WithCellOffTheGrid", [](Agent& a) { a.see(observation(1, {kGrid.rows, 0})); }},
        IgnoredObservation{"LinkedToItself",
                           [](Agent& a) {
                             auto o = observation(1, {3, 3});
                             o.linked = {kRobot};
                             a.see(o);
                           }},
        IgnoredObservation{"LinkedToAnUnknownRobot",
                           [](Agent& a) {
                             auto o = observation(1, {3, 3});
                             o.linked = {9};
                             a.see(o);
                           }},
        IgnoredObservation{"WithAnInboxMessageForAnotherRobot",
                           [](Agent& a) {
                             auto o = observation(1, {3, 3});
                             wire::Radio r;
                             r.sender = 2;
                             r.recipient = 0;
                             r.seq = 1;
                             r.kind = static_cast<std::uint8_t>(MessageKind::Ack);
                             o.inbox.push_back(r);
                             a.see(o);
                           }},
        IgnoredObservation{"WithAnUnknownStatus",
                           [](Agent& a) {
                             auto o = observation(1, {3, 3});
                             o.status = 7;
                             a.see(o);
                           }}),
    [](const ::testing::TestParamInfo<IgnoredObservation>& info) { return info.param.name; });

// Rule: an observation of a tick already queued (a duplicate) or older than the last one (stale)
// is ignored; only the first sample of each tick counts.
TEST(AgentSessionWorld, DuplicateAndStaleTicksAreIgnored) {
  Agent a(options());
  a.start_run();
  a.see(observation(1, {2, 3}));
  a.see(observation(1, {3, 3}));  // duplicate, queued behind the first
  a.see(observation(2, {2, 4}));
  a.see(observation(1, {3, 4}));  // stale
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 1);
  EXPECT_EQ(o->cell, (Cell{2, 3}));
  o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 2);
  EXPECT_EQ(o->cell, (Cell{2, 4}));
  a.see(observation(2, {3, 3}));  // duplicate of one already returned
  a.see(observation(3, {0, 0}));
  o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 3);
}

// Rule: the world repeating the observation of the tick we answered last (its answer did not
// reach it) gets the same decision again; a repeat from anyone else, or of an older tick, gets
// nothing.
TEST(AgentSessionWorld, ARepeatOfTheLastAnsweredTickIsAnsweredAgain) {
  Agent a(options());
  a.start_run();
  a.session.reply(decision(0));
  ASSERT_EQ(a.wire.decisions().size(), 1u);
  a.see(observation(0));
  ASSERT_EQ(a.wire.decisions().size(), 2u);
  EXPECT_EQ(a.wire.decisions()[1], a.wire.decisions()[0]);
  a.see(observation(0), kImpostor);
  EXPECT_EQ(a.wire.decisions().size(), 2u) << "a repeat from an impostor was answered";
  a.see(observation(1));
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 1);
  a.see(observation(0));
  EXPECT_EQ(a.wire.decisions().size(), 2u) << "an older tick was answered again";
}

// Rule (no secret): the run tag is adopted from the first observation that passes validation, and
// its sender becomes the world: garbage naming the robot (cell off the grid) or a final status
// sent before any running observation decides nothing; afterwards samples of the other tag, or
// from anyone else, are ignored, and decisions carry the adopted tag.
TEST(AgentSessionWorld, WithoutASecretTheRunTagIsAdoptedFromTheFirstValidObservation) {
  constexpr std::uint64_t kForeignTag = 0x1111;
  constexpr std::uint64_t kTag = 0x2222;
  Agent a(options(std::nullopt));
  a.match_world();
  a.match_world(kImpostor);
  auto garbage = observation(0, {9, 9});
  garbage.run_id = kForeignTag;
  garbage.proof.clear();
  a.see(garbage, kImpostor);
  auto early_end = final_status(ObservationStatus::Ended, 0);
  early_end.run_id = kForeignTag;
  early_end.proof.clear();
  a.see(early_end, kImpostor);
  EXPECT_FALSE(a.session.run_tag());
  EXPECT_FALSE(a.session.world());

  auto first = observation(0, {1, 2});
  first.run_id = kTag;
  first.proof.clear();
  a.see(first);
  EXPECT_EQ(a.session.run_tag(), kTag);
  EXPECT_EQ(a.session.world(), kWorld);
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 0);
  a.session.reply(decision(0, {1, 3}));
  const auto decisions = a.wire.decisions();
  ASSERT_EQ(decisions.size(), 1u);
  EXPECT_EQ(decisions[0].run_id, kTag);
  EXPECT_EQ(decisions[0].robot, kRobot);
  EXPECT_EQ(decisions[0].tick, 0u);
  EXPECT_EQ(decisions[0].next, (wire::Cell{1, 3}));

  auto other_tag = observation(1, {3, 3});
  other_tag.run_id = kForeignTag;
  a.see(other_tag);
  auto foreign = observation(1, {3, 3});
  foreign.run_id = kTag;
  a.see(foreign, kImpostor);
  auto foreign_end = final_status(ObservationStatus::Ended, 1);
  foreign_end.run_id = kTag;
  a.see(foreign_end, kImpostor);
  auto next = observation(1, {2, 2});
  next.run_id = kTag;
  a.see(next);
  o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->cell, (Cell{2, 2}));
  EXPECT_EQ(a.session.run_tag(), kTag);
}

// Rule: hears_observation() and hears_control() tell an adapter, from the writer alone and
// before it decodes a sample, what the session would decide about that writer. Before a world
// is followed anyone may be heard (a hello, a first observation decide by their content); once
// one is followed, only it is, unless the agent waits for successors (world timeout), whose
// proofs are in the sample. Control is heard only from the world followed.
TEST(AgentSessionWorld, OnlyTheWorldFollowedIsHeardOnceItIsFollowed) {
  Agent a(options());
  EXPECT_TRUE(a.session.hears_observation(kImpostor)) << "nobody is followed yet";
  EXPECT_FALSE(a.session.hears_control(kWorld)) << "control before a world is followed";
  a.start_run();
  EXPECT_TRUE(a.session.hears_observation(kWorld));
  EXPECT_FALSE(a.session.hears_observation(kImpostor));
  EXPECT_TRUE(a.session.hears_control(kWorld));
  EXPECT_FALSE(a.session.hears_control(kImpostor));

  auto waiting = options();
  waiting.world_timeout = 1000ms;
  Agent b(waiting);
  b.start_run();
  EXPECT_TRUE(b.session.hears_observation(kImpostor)) << "a successor is judged by its proof";
  EXPECT_FALSE(b.session.hears_control(kImpostor));
}

// Rule: an agent that rejects samples from others on its observation topic while it follows a
// world tells the world so (status Flooded, at most one per kFloodNoticeMs): the world cannot
// see that topic's other writers, and must not count a flood against the robot's deadline. A
// Flooded notice is not a state: a hello is answered with the state before it.
TEST(AgentSessionFlood, ForeignObservationsAreReportedAsFloodedAtMostEveryNoticePeriod) {
  Agent a(options());
  auto count = [&] {
    const auto st = a.wire.states();
    return std::count(st.begin(), st.end(), AgentState::Flooded);
  };
  (void)a.session.hears_observation(kImpostor);
  EXPECT_EQ(count(), 0) << "nobody is followed yet: nothing is foreign";
  a.start_run();
  for (int i = 0; i < 50; ++i) EXPECT_FALSE(a.session.hears_observation(kImpostor));
  EXPECT_EQ(count(), 1) << "one notice for a burst";
  std::this_thread::sleep_for(std::chrono::milliseconds(kFloodNoticeMs + 20));
  a.see(observation(1), kImpostor);  // decoded and rejected by the session itself
  EXPECT_EQ(count(), 2);
  const wire::Status last = a.wire.statuses().back();
  EXPECT_EQ(last.state, static_cast<std::uint8_t>(AgentState::Flooded));
  EXPECT_FALSE(last.proof.empty()) << "a notice proves the agent like every status";
  EXPECT_TRUE(a.session.hears_observation(kWorld));
  EXPECT_EQ(count(), 2) << "the world's own samples are no flood";
}

// =============================================================================================
// How the run ends for this robot

// Rule: status Ended from the pinned world ends next() (nullopt, end_reason Ended, and every later
// next() too); Ended from anyone else, or of another run, does not.
TEST(AgentSessionEnd, EndedFromThePinnedWorldEndsNext) {
  Agent a(options());
  a.start_run();
  a.see(final_status(ObservationStatus::Ended, 1, kWorld), kImpostor);  // replay by someone else
  auto other_run = final_status(ObservationStatus::Ended, 1);
  other_run.run_id = run_tag(kOtherSecret);
  a.see(other_run);
  a.see(observation(1));
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 1);
  a.see(final_status(ObservationStatus::Ended, 1));
  EXPECT_FALSE(a.session.next());
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Ended);
  a.see(observation(2));
  EXPECT_FALSE(a.session.next());
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Ended);
}

// Rule: status Dropped from the pinned world wakes a waiting next() and ends it with end_reason
// Dropped; Dropped from anyone else does not.
TEST(AgentSessionEnd, DroppedFromThePinnedWorldEndsNext) {
  Agent a(options());
  a.start_run();
  a.see(final_status(ObservationStatus::Dropped, 0, kWorld), kImpostor);
  a.see(observation(1));
  ASSERT_TRUE(a.session.next());
  Listener listener;
  const auto start = Clock::now();
  auto next = std::async(std::launch::async, [&] { return a.session.next(); });
  listener.post([&a] { a.see(final_status(ObservationStatus::Dropped, 1)); });
  ASSERT_EQ(next.wait_for(kPatience), std::future_status::ready);
  EXPECT_FALSE(next.get());
  EXPECT_LT(since(start), kPromptly);
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Dropped);
}

// Rule (agent told the secret): before any observation, an Ended that does not prove the world
// (a replay of the real world's by someone else) is ignored: it cannot end the run before it starts.
TEST(AgentSessionEnd, ForgedEndedBeforeTheFirstObservationIsIgnored) {
  Agent a(options());
  a.match_world();
  a.see(final_status(ObservationStatus::Ended, 0, kWorld), kImpostor);
  auto unproven = final_status(ObservationStatus::Dropped, 0, kImpostor);
  unproven.proof.clear();
  a.see(unproven, kImpostor);
  a.see(observation(0));
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 0);
  EXPECT_EQ(a.session.end_reason(), LinkEnd::None);
}

// Rule: Control{End} from the pinned world for this run ends next() with Ended; Control from any
// other participant, of another run, before a world is known, or any other command, does not.
TEST(AgentSessionEnd, ControlEndFromTheWorldEndsTheRunControlFromOthersDoesNot) {
  Agent a(options());
  a.match_world();
  a.session.on_control(kWorld, control(ControlCommand::End));  // no world known yet
  a.see(observation(0));
  ASSERT_TRUE(a.session.next());
  a.session.on_control(kImpostor, control(ControlCommand::End));
  a.session.on_control(kWorld, control(ControlCommand::End, run_tag(kOtherSecret)));
  a.session.on_control(kWorld, control(ControlCommand::Start));
  auto bogus = control(ControlCommand::End);
  bogus.command = 9;
  a.session.on_control(kWorld, bogus);
  a.see(observation(1));
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_EQ(o->tick, 1);

  Listener listener;
  auto next = std::async(std::launch::async, [&] { return a.session.next(); });
  listener.post([&a] { a.session.on_control(kWorld, control(ControlCommand::End)); });
  ASSERT_EQ(next.wait_for(kPatience), std::future_status::ready);
  EXPECT_FALSE(next.get());
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Ended);
}

// Rule: once the run started, the world's observation writer being unmatched ends a waiting
// next() with WorldLost at once (not at the idle timeout).
TEST(AgentSessionEnd, WorldLostWhenItsWriterIsUnmatchedAfterTheRunStarted) {
  Agent a(options());
  a.start_run();
  Listener listener;
  const auto start = Clock::now();
  auto next = std::async(std::launch::async, [&] { return a.session.next(); });
  listener.post([&a] { a.match_observation_writer(kWorld, -1); });
  ASSERT_EQ(next.wait_for(kPatience), std::future_status::ready);
  EXPECT_FALSE(next.get());
  EXPECT_LT(since(start), kPromptly);
  EXPECT_EQ(a.session.end_reason(), LinkEnd::WorldLost);
}

// Rule: once the run started, the world's observation writer losing its liveliness (not alive
// after alive) ends a waiting next() with WorldLost at once.
TEST(AgentSessionEnd, WorldLostWhenItsWriterLosesLiveliness) {
  Agent a(options());
  a.start_run();
  const EndpointId writer = endpoint(kWorld, kObservationWriter);
  a.session.on_observation_writer_liveliness(writer, 1, 0);
  a.see(observation(1));
  ASSERT_TRUE(a.session.next()) << "an alive world is not lost";
  Listener listener;
  const auto start = Clock::now();
  auto next = std::async(std::launch::async, [&] { return a.session.next(); });
  listener.post([&a, writer] { a.session.on_observation_writer_liveliness(writer, -1, 1); });
  ASSERT_EQ(next.wait_for(kPatience), std::future_status::ready);
  EXPECT_FALSE(next.get());
  EXPECT_LT(since(start), kPromptly);
  EXPECT_EQ(a.session.end_reason(), LinkEnd::WorldLost);
}

// Rule: before the first observation nobody is the world, so writers that come and go then (the
// world's own, restarted, or anyone's) do not end the run; after the world is pinned, another
// participant's writer leaving is not the world lost either.
TEST(AgentSessionEnd, WritersComingAndGoingBeforeTheFirstObservationAreNotWorldLost) {
  Agent a(options(kSecret, kPatience, kShort));
  a.session.start();
  Listener listener;
  auto next = std::async(std::launch::async, [&] { return a.session.next(); });
  listener.post([&a] {
    a.match_observation_writer(kImpostor, +1);
    a.match_observation_writer(kImpostor, -1);
    a.match_observation_writer(kWorld, +1);
    a.session.on_observation_writer_liveliness(endpoint(kWorld, kObservationWriter), 1, 0);
    a.session.on_observation_writer_liveliness(endpoint(kWorld, kObservationWriter), -1, 1);
    a.match_observation_writer(kWorld, -1);
    a.match_world(kImpostor);
    a.match_world(kWorld);  // the world's writer is back
    a.see(observation(0));
  });
  ASSERT_EQ(next.wait_for(kPatience), std::future_status::ready);
  const auto first = next.get();
  ASSERT_TRUE(first) << "ended with " << static_cast<int>(a.session.end_reason());
  EXPECT_EQ(first->tick, 0);
  a.match_observation_writer(kImpostor, -1);
  EXPECT_FALSE(a.session.next());
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Timeout) << "the world was reported lost";
}

// Rule: WorldLost means the world's writer went away (unmatched, or not alive after alive). A
// world whose first sample is taken before the adapter reported its writer matched (the match and
// the data callbacks of one reader may come from different middleware threads) has not gone away:
// the run goes on, and ends by the idle timeout here since nothing else arrives.
TEST(AgentSessionEnd, ObservationTakenBeforeItsWritersMatchIsNotWorldLost) {
  Agent a(options(kSecret, kPatience, kShort));
  a.session.on_decision_reader(endpoint(kWorld, kDecisionReader), +1);
  a.session.on_control_writer(endpoint(kWorld, kControlWriter), +1);
  a.see(observation(0));  // the match of the world's observation writer is still on its way
  auto o = a.session.next();
  ASSERT_TRUE(o);
  EXPECT_FALSE(a.session.next());
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Timeout) << "the world was reported lost before its writer ever matched";

  // Once its writer's match is reported, the world leaving is noticed as usual.
  Agent b(options());
  b.session.on_decision_reader(endpoint(kWorld, kDecisionReader), +1);
  b.session.on_control_writer(endpoint(kWorld, kControlWriter), +1);
  b.see(observation(0));
  ASSERT_TRUE(b.session.next());
  b.match_observation_writer(kWorld, +1);
  b.see(observation(1));
  ASSERT_TRUE(b.session.next());
  Listener listener;
  auto next = std::async(std::launch::async, [&] { return b.session.next(); });
  listener.post([&b] { b.match_observation_writer(kWorld, -1); });
  ASSERT_EQ(next.wait_for(kPatience), std::future_status::ready);
  EXPECT_FALSE(next.get());
  EXPECT_EQ(b.session.end_reason(), LinkEnd::WorldLost);
}

// Rule: next() gives up with Timeout after startup_timeout when no first observation arrives, and
// after idle_timeout when no later one does.
TEST(AgentSessionEnd, StartupAndIdleTimeoutsEndNextWithTimeout) {
  {
    Agent a(options(kSecret, kShort, kPatience));
    a.match_world();
    const auto start = Clock::now();
    EXPECT_FALSE(a.session.next());
    EXPECT_GE(since(start), kShort - 2ms);
    EXPECT_LT(since(start), kPromptly);
    EXPECT_EQ(a.session.end_reason(), LinkEnd::Timeout);
  }
  {
    Agent a(options(kSecret, kPatience, kShort));
    a.start_run();
    a.session.reply(decision(0));
    const auto start = Clock::now();
    EXPECT_FALSE(a.session.next());
    EXPECT_GE(since(start), kShort - 2ms);
    EXPECT_LT(since(start), kPromptly);
    EXPECT_EQ(a.session.end_reason(), LinkEnd::Timeout);
  }
}

// Rule: serve() times out like next(): after startup_timeout with no observation (0 served), and
// idle_timeout after the last observation, however long startup_timeout is.
TEST(AgentSessionEnd, ServeTimesOutLikeNext) {
  const WorldLink::Step step = [](const Observation& o) { return decision(o.tick); };
  {
    Agent a(options(kSecret, kShort, kPatience));
    a.match_world();
    const auto start = Clock::now();
    EXPECT_EQ(a.session.serve(step), 0);
    EXPECT_GE(since(start), kShort - 2ms);
    EXPECT_EQ(a.session.end_reason(), LinkEnd::Timeout);
  }
  {
    constexpr Ms kStartup = 1s;
    Agent a(options(kSecret, kStartup, kShort));
    a.match_world();
    Listener listener;
    Clock::time_point last{};
    auto serving = std::async(std::launch::async, [&] { return a.session.serve(step); });
    ASSERT_TRUE(a.wire.wait_statuses(1));  // Ready: serve() is waiting with its step installed
    listener.post([&a, &last] {
      last = Clock::now();
      a.see(observation(0));
    });
    ASSERT_EQ(serving.wait_for(kPatience), std::future_status::ready);
    EXPECT_EQ(serving.get(), 1);
    EXPECT_EQ(a.session.end_reason(), LinkEnd::Timeout);
    const Ms idle = since(last);  // `last` was written before the decision serve() counted
    EXPECT_GE(idle, kShort - 2ms);
    EXPECT_LT(idle, kStartup / 2) << "serve() timed out at startup_timeout, not idle_timeout after the last observation";
  }
}

// =============================================================================================
// serve(), reply(), close()

// Rule: under serve(), the step runs once per observation on the thread that delivered it, in
// tick order; each decision is published as it returns, with its tick, the robot's id and the
// run's tag; Running follows the first; serve() returns the count when the run ends.
TEST(AgentSessionServe, StepRunsOnTheDeliveringThreadAndEachDecisionIsPublished) {
  Agent a(options());
  a.session.start();
  a.match_world();
  Listener listener;
  std::mutex mutex;
  std::vector<std::thread::id> threads;
  std::vector<Tick> ticks;
  const WorldLink::Step step = [&](const Observation& o) {
    {
      std::lock_guard lock(mutex);
      threads.push_back(std::this_thread::get_id());
      ticks.push_back(o.tick);
    }
    return decision(o.tick, {o.cell.row, (o.cell.col + 1) % kGrid.cols});
  };
  auto serving = std::async(std::launch::async, [&] { return a.session.serve(step); });
  ASSERT_TRUE(a.wire.wait_statuses(2));  // Ready, from serve()
  constexpr std::uint32_t kTicks = 5;
  for (std::uint32_t t = 0; t < kTicks; ++t) {
    listener.post([&a, t] { a.see(observation(t, {static_cast<std::int32_t>(t % kGrid.rows), 0})); });
  }
  ASSERT_TRUE(a.wire.wait_decisions(kTicks));
  listener.post([&a] { a.see(final_status(ObservationStatus::Ended, kTicks)); });
  ASSERT_EQ(serving.wait_for(kPatience), std::future_status::ready);
  EXPECT_EQ(serving.get(), static_cast<std::int64_t>(kTicks));
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Ended);

  EXPECT_EQ(ticks, (std::vector<Tick>{0, 1, 2, 3, 4}));
  for (const auto& id : threads) EXPECT_EQ(id, listener.id());
  const auto decisions = a.wire.decisions();
  ASSERT_EQ(decisions.size(), kTicks);
  for (std::uint32_t t = 0; t < kTicks; ++t) {
    EXPECT_EQ(decisions[t].tick, t);
    EXPECT_EQ(decisions[t].robot, kRobot);
    EXPECT_EQ(decisions[t].run_id, run_tag(kSecret));
    EXPECT_EQ(decisions[t].next, (wire::Cell{static_cast<std::int32_t>(t % kGrid.rows), 1}));
  }
  EXPECT_EQ(a.wire.states(), (std::vector<AgentState>{AgentState::Starting, AgentState::Ready, AgentState::Running}));
}

// Rule: observations queued before serve() starts are served first, in order, by serve()'s own
// thread; later ones on the delivering thread; Control{End} from the world ends serve().
TEST(AgentSessionServe, ObservationsQueuedBeforeServeAreServedFirstInOrder) {
  Agent a(options());
  a.match_world();
  a.see(observation(0));
  a.see(observation(1));
  Listener listener;
  std::mutex mutex;
  std::vector<std::pair<Tick, std::thread::id>> calls;
  const WorldLink::Step step = [&](const Observation& o) {
    std::lock_guard lock(mutex);
    calls.emplace_back(o.tick, std::this_thread::get_id());
    return decision(o.tick);
  };
  std::thread::id serve_thread;
  auto serving = std::async(std::launch::async, [&] {
    serve_thread = std::this_thread::get_id();
    return a.session.serve(step);
  });
  ASSERT_TRUE(a.wire.wait_decisions(2));
  listener.post([&a] { a.see(observation(2)); });
  ASSERT_TRUE(a.wire.wait_decisions(3));
  listener.post([&a] { a.session.on_control(kWorld, control(ControlCommand::End)); });
  ASSERT_EQ(serving.wait_for(kPatience), std::future_status::ready);
  EXPECT_EQ(serving.get(), 3);
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Ended);
  ASSERT_EQ(calls.size(), 3u);
  EXPECT_EQ(calls[0], std::make_pair(Tick{0}, serve_thread));
  EXPECT_EQ(calls[1], std::make_pair(Tick{1}, serve_thread));
  EXPECT_EQ(calls[2], std::make_pair(Tick{2}, listener.id()));
}

// Rule: an exception thrown by the step (on the delivering thread) is rethrown from serve() with
// end_reason Failed; nothing is published for it and the step is not called again.
TEST(AgentSessionServe, ExceptionInTheStepIsRethrownWithEndReasonFailed) {
  Agent a(options());
  a.match_world();
  Listener listener;
  std::atomic<int> calls{0};
  const WorldLink::Step step = [&](const Observation&) -> Decision {
    ++calls;
    throw std::runtime_error("agent step failed");
  };
  auto serving = std::async(std::launch::async, [&] { return a.session.serve(step); });
  ASSERT_TRUE(a.wire.wait_statuses(1));  // Ready: serve() has installed the step
  listener.post([&a] { a.see(observation(0)); });
  ASSERT_EQ(serving.wait_for(kPatience), std::future_status::ready);
  try {
    serving.get();
    ADD_FAILURE() << "serve() returned";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "agent step failed");
  }
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Failed);
  a.see(observation(1));
  EXPECT_EQ(calls.load(), 1);
  EXPECT_TRUE(a.wire.decisions().empty());
}

// Rule: the same when the step throws on an observation that was queued before serve() began
// (served on serve()'s own thread): rethrown, end_reason Failed, and the step is uninstalled, so a
// later observation does not call it again (serve() has returned: its caller may destroy it).
TEST(AgentSessionServe, ExceptionInTheStepOnAQueuedObservationIsRethrownWithEndReasonFailed) {
  Agent a(options());
  a.match_world();
  a.see(observation(0));
  std::atomic<int> calls{0};
  const WorldLink::Step step = [&](const Observation&) -> Decision {
    ++calls;
    throw std::runtime_error("agent step failed");
  };
  EXPECT_THROW(a.session.serve(step), std::runtime_error);
  EXPECT_EQ(a.session.end_reason(), LinkEnd::Failed);
  a.see(observation(1));  // `step` is still alive here, so a stale call is defined (and counted)
  EXPECT_EQ(calls.load(), 1) << "the step was called after serve() had thrown";
  EXPECT_TRUE(a.wire.decisions().empty());
}

// Rule: reply() before any observation throws InvalidState; a decision for another tick than the
// last observation's, or one that does not fit the wire (radio sent as another robot), throws
// InvalidArgument; neither publishes anything; a correct reply does.
TEST(AgentSessionReply, MisuseThrowsAndPublishesNothing) {
  Agent a(options());
  EXPECT_THROW(a.session.reply(decision(0)), InvalidState);
  a.start_run();
  EXPECT_THROW(a.session.reply(decision(1)), InvalidArgument);
  auto forged = decision(0);
  RadioMessage m;
  m.sender = "R2";
  m.recipient = "R0";
  m.seq = 1;
  m.kind = MessageKind::Ack;
  forged.outbox.push_back(m);
  EXPECT_THROW(a.session.reply(forged), InvalidArgument);
  EXPECT_TRUE(a.wire.decisions().empty());
  a.session.reply(decision(0, {3, 4}));
  const auto decisions = a.wire.decisions();
  ASSERT_EQ(decisions.size(), 1u);
  EXPECT_EQ(decisions[0].tick, 0u);
  EXPECT_EQ(decisions[0].next, (wire::Cell{3, 4}));
  EXPECT_EQ(decisions[0].run_id, run_tag(kSecret));
}

// Rule: close() publishes Exiting (with the last tick and the agent's proof) exactly once.
TEST(AgentSessionClose, PublishesExitingOnce) {
  Agent a(options());
  a.start_run();
  a.session.reply(decision(0));
  a.see(observation(1));
  ASSERT_TRUE(a.session.next());
  a.session.reply(decision(1));
  a.session.close();
  a.session.close();
  const auto statuses = a.wire.statuses();
  ASSERT_EQ(std::count_if(statuses.begin(), statuses.end(),
                          [](const wire::Status& s) { return s.state == static_cast<std::uint8_t>(AgentState::Exiting); }),
            1);
  EXPECT_EQ(statuses.back().state, static_cast<std::uint8_t>(AgentState::Exiting));
  EXPECT_EQ(statuses.back().tick, 1u);
  EXPECT_EQ(statuses.back().robot, kRobot);
  EXPECT_TRUE(run_proof_holds(statuses.back().proof, kSecret, ProofRole::Agent, kSelf, kRobot, kAgentNonce));
}

// =============================================================================================
// A world and its agents in one process

/// A WorldSession and one AgentSession per robot, wired through in-process wires: whatever one
/// side publishes is delivered to the other on a listener thread of the receiving side (one per
/// robot on each side), as DDS would. discover() plays the matching of both sides' endpoints.
class Fabric {
 public:
  explicit Fabric(std::vector<std::string> roster) : roster_(std::move(roster)), world_wire_(*this) {
    WorldSessionOptions w;
    w.roster = roster_;
    w.grid = kGrid;
    w.secret = kSecret;
    w.tick_deadline = kPatience;  // never reached by a passing test
    w.require_agent_proof = true;
    w.self = kWorld;
    world_ = std::make_unique<WorldSession>(w, world_wire_);
    for (std::uint16_t r = 0; r < roster_.size(); ++r) {
      agent_wires_.push_back(std::make_unique<AgentEnd>(*this, r));
      AgentSessionOptions a;
      a.roster = roster_;
      a.robot = roster_[r];
      a.grid = kGrid;
      a.secret = kSecret;
      a.startup_timeout = kPatience;
      a.idle_timeout = kPatience;
      a.self = agent(r);
      a.pid = 5000 + r;
      agents_.push_back(std::make_unique<AgentSession>(a, *agent_wires_.back()));
      world_listeners_.push_back(std::make_unique<Listener>());
      agent_listeners_.push_back(std::make_unique<Listener>());
    }
  }
  ~Fabric() {
    {
      std::lock_guard lock(mutex_);
      closing_ = true;  // from now on nothing is delivered
    }
    world_listeners_.clear();
    agent_listeners_.clear();
  }
  Fabric(const Fabric&) = delete;
  Fabric& operator=(const Fabric&) = delete;

  WorldSession& world() { return *world_; }
  AgentSession& agent_session(std::uint16_t r) { return *agents_[r]; }

  /// The endpoints of robot `r`'s agent and of the world match, each side told on its listener.
  void discover(std::uint16_t r) {
    post(*world_listeners_[r], [this, r] {
      world_->on_decision_writer(r, endpoint(agent(r), kDecisionWriter), +1);
      world_->on_observation_reader(r, endpoint(agent(r), kObservationReader), +1);
    });
    post(*agent_listeners_[r], [this, r] {
      agents_[r]->on_observation_writer(endpoint(kWorld, kObservationWriter), +1);
      agents_[r]->on_decision_reader(endpoint(kWorld, kDecisionReader), +1);
      agents_[r]->on_control_writer(endpoint(kWorld, kControlWriter), +1);
    });
  }

 private:
  void post(Listener& to, std::function<void()> event) {
    std::lock_guard lock(mutex_);
    if (!closing_) to.post(std::move(event));
  }

  struct WorldEnd final : WorldWire {
    explicit WorldEnd(Fabric& f) : fabric(f) {}
    bool write_observation(std::uint16_t robot, const wire::Observation& sample) override {
      fabric.post(*fabric.agent_listeners_[robot],
                  [f = &fabric, robot, sample] { f->agents_[robot]->on_observation(kWorld, sample); });
      return true;
    }
    bool write_control(const wire::Control& sample) override {
      for (std::uint16_t r = 0; r < fabric.agents_.size(); ++r) {
        fabric.post(*fabric.agent_listeners_[r], [f = &fabric, r, sample] { f->agents_[r]->on_control(kWorld, sample); });
      }
      return true;
    }
    Fabric& fabric;
  };
  struct AgentEnd final : AgentWire {
    AgentEnd(Fabric& f, std::uint16_t r) : fabric(f), robot(r) {}
    bool write_decision(const wire::Decision& sample) override {
      fabric.post(*fabric.world_listeners_[robot],
                  [f = &fabric, r = robot, sample] { f->world_->on_decision(r, agent(r), sample); });
      return true;
    }
    bool write_status(const wire::Status& sample) override {  // latched: delivered whenever matched
      fabric.post(*fabric.world_listeners_[robot],
                  [f = &fabric, r = robot, sample] { f->world_->on_status(r, agent(r), sample); });
      return true;
    }
    Fabric& fabric;
    std::uint16_t robot;
  };

  std::vector<std::string> roster_;
  std::mutex mutex_;
  bool closing_ = false;
  WorldEnd world_wire_;
  std::vector<std::unique_ptr<AgentEnd>> agent_wires_;
  std::unique_ptr<WorldSession> world_;
  std::vector<std::unique_ptr<AgentSession>> agents_;
  // Last: destroyed (joined) first, while the sessions their events call still exist.
  std::vector<std::unique_ptr<Listener>> world_listeners_;
  std::vector<std::unique_ptr<Listener>> agent_listeners_;
};

std::map<std::string, Observation> observations(Tick tick, const std::vector<std::string>& names) {
  std::map<std::string, Observation> out;
  int i = 0;
  for (const std::string& name : names) {
    Observation o;
    o.tick = tick;
    o.cell = {i % kGrid.rows, static_cast<int>(tick % kGrid.cols)};
    out.emplace(name, o);
    ++i;
  }
  return out;
}

// Rule: agents whose endpoints match only after the world began waiting (late joiners) become
// Ready, are pinned by the world and the run starts (Control{Start}); a whole run then goes
// through: lockstep rounds served on the listener threads, each agent following the world, the
// end reaching every agent (end_reason Ended) and their Exiting letting finish() return early.
TEST(AgentSessionRun, LateJoiningAgentsArePinnedAndTheRunStarts) {
  const std::vector<std::string> roster{"R0", "R1", "R2"};
  Fabric f(roster);
  auto waiting = std::async(std::launch::async, [&] { return f.world().wait_for_agents(kPatience); });
  std::vector<std::future<std::int64_t>> serving;
  for (std::uint16_t r = 0; r < roster.size(); ++r) {
    f.agent_session(r).start();
    serving.push_back(std::async(std::launch::async, [&f, r] {
      const WorldLink::Step step = [r](const Observation& o) {
        return decision(o.tick, {r % kGrid.rows, static_cast<int>((o.tick + 1) % kGrid.cols)});
      };
      const std::int64_t served = f.agent_session(r).serve(step);
      f.agent_session(r).close();
      return served;
    }));
  }
  // Nothing marks "the world is waiting", so give wait_for_agents() a moment to block first: the
  // agents' endpoints are then discovered late, one robot after the other.
  std::this_thread::sleep_for(20ms);
  EXPECT_EQ(waiting.wait_for(0ms), std::future_status::timeout) << "the world stopped waiting before any agent";
  for (std::uint16_t r = 0; r < roster.size(); ++r) f.discover(r);
  ASSERT_EQ(waiting.wait_for(kPatience), std::future_status::ready);
  ASSERT_TRUE(waiting.get().empty());
  for (std::uint16_t r = 0; r < roster.size(); ++r) {
    EXPECT_EQ(f.world().agent_of(roster[r]), agent(r));
    EXPECT_EQ(f.world().agent_pid(roster[r]), 5000 + r);
  }

  constexpr Tick kLast = 4;
  std::mutex mutex;
  std::vector<Tick> ticks;
  const AgentBus::Advance advance = [&](const std::map<std::string, Decision>& decisions) -> std::optional<AgentBus::Round> {
    EXPECT_EQ(decisions.size(), roster.size());
    Tick tick = -1;
    for (std::uint16_t r = 0; r < roster.size(); ++r) {
      auto it = decisions.find(roster[r]);
      if (it == decisions.end()) continue;
      tick = it->second.tick;
      EXPECT_EQ(it->second.next, (Cell{r % kGrid.rows, static_cast<int>((tick + 1) % kGrid.cols)})) << roster[r];
    }
    {
      std::lock_guard lock(mutex);
      ticks.push_back(tick);
    }
    if (tick >= kLast) return std::nullopt;
    return AgentBus::Round{tick + 1, observations(tick + 1, roster)};
  };
  const auto start = Clock::now();
  f.world().drive(AgentBus::Round{0, observations(0, roster)}, advance);
  EXPECT_LT(since(start), kPromptly);
  EXPECT_EQ(ticks, (std::vector<Tick>{0, 1, 2, 3, 4}));
  EXPECT_TRUE(f.world().dropped().empty());

  const auto finishing = Clock::now();
  f.world().finish(kLast + 1);
  EXPECT_LT(since(finishing), 900ms) << "finish() did not see the agents' Exiting";
  for (std::uint16_t r = 0; r < roster.size(); ++r) {
    ASSERT_EQ(serving[r].wait_for(kPatience), std::future_status::ready);
    EXPECT_EQ(serving[r].get(), kLast + 1) << roster[r];
    EXPECT_EQ(f.agent_session(r).end_reason(), LinkEnd::Ended) << roster[r];
    EXPECT_EQ(f.agent_session(r).world(), kWorld);
    EXPECT_EQ(f.agent_session(r).run_tag(), f.world().run_tag());
  }
}

// Freshness (issue 20): one secret, two runs. The world's tick-0 observation to this robot as
// recorded in run A (its proof over run A's agent's nonce), replayed in run B from the world's
// GUID prefix, is not followed: run B's agent drew another nonce. Under the scheme before issue
// 20 (a proof over role, participant and robot only) it was the proof B's agent expected, so a
// session that ignored the nonce fails this test.
TEST(AgentSessionFreshness, AnObservationRecordedInAnotherRunOfTheSecretIsNotFollowed) {
  const std::vector<std::uint8_t> run_a(kNonceBytes, 0x11), run_b(kNonceBytes, 0x22);
  wire::Observation recorded = observation(0);
  recorded.proof = run_proof(kSecret, ProofRole::World, kWorld, kRobot, run_a);
  AgentSessionOptions o = options();
  o.nonce = run_b;
  Agent a(o);
  a.match_world();
  a.see(recorded);
  EXPECT_FALSE(a.session.world()) << "followed a world observation recorded in another run";
  // The world of run B proves the secret over this agent's nonce: followed.
  wire::Observation fresh = observation(0);
  fresh.proof = run_proof(kSecret, ProofRole::World, kWorld, kRobot, run_b);
  a.see(fresh);
  EXPECT_EQ(a.session.world(), kWorld);
}

// Rule: a hello that proves the secret is answered (the status is published again, its proof
// over this agent's nonce and the hello's); one that does not, or comes once a world is
// followed, changes nothing.
TEST(AgentSessionFreshness, AProvenHelloIsAnsweredAndAForgedOneIsNot) {
  Agent a(options());
  a.session.start();
  const std::vector<std::uint8_t> world_nonce(kNonceBytes, 0x77);
  wire::Observation hello;
  hello.robot = kRobot;
  hello.status = static_cast<std::uint8_t>(ObservationStatus::Hello);
  hello.run_id = run_tag(kSecret);
  hello.nonce = world_nonce;
  hello.proof = run_proof(kOtherSecret, ProofRole::Hello, kWorld, kRobot, world_nonce);
  a.see(hello);
  ASSERT_EQ(a.wire.statuses().size(), 1u) << "a hello of another secret was answered";
  hello.proof = run_proof(kSecret, ProofRole::Hello, kWorld, kRobot, world_nonce);
  a.see(hello);
  const auto statuses = a.wire.statuses();
  ASSERT_EQ(statuses.size(), 2u);
  EXPECT_EQ(statuses.back().answers, world_nonce);
  EXPECT_EQ(statuses.back().nonce, kAgentNonce);
  EXPECT_TRUE(run_proof_holds(statuses.back().proof, kSecret, ProofRole::Agent, kSelf, kRobot,
                              joined(kAgentNonce, world_nonce)));
  a.see(hello);  // the same nonce again: nothing new to answer
  EXPECT_EQ(a.wire.statuses().size(), 2u);
}

}  // namespace
}  // namespace mitl::protocol
