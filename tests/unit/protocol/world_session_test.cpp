// WorldSession, the world's side of the run protocol, driven in one process with no DDS: a
// recording WorldWire stands in for the adapter (it keeps what the session published and can
// hand it to scripted agents), and the tests call the on_*() event methods the way an adapter's
// listeners would, from the test thread or from listener threads of their own where the
// threading is part of the rule. Participants and endpoints are made-up GUIDs.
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
#include <mutex>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "mitl/base/error.hpp"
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
/// A deadline no passing test reaches: a round that returns well before it did not wait for it.
constexpr Ms kLongDeadline = 5s;
/// "Well before kLongDeadline".
constexpr Ms kPromptly = 2s;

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
const ParticipantId kWorld = participant(0xF0);
const ParticipantId kImpostor = participant(0xEE);
/// The participant of the real agent of `robot`.
ParticipantId agent(std::uint16_t robot) { return participant(static_cast<std::uint8_t>(1 + robot)); }
std::uint32_t pid_of(std::uint16_t robot) { return 4000u + robot; }

constexpr std::uint8_t kDecisionWriter = 0x03;
constexpr std::uint8_t kObservationReader = 0x04;
EndpointId endpoint(const ParticipantId& p, std::uint8_t entity) {
  EndpointId e;
  std::copy(p.bytes.begin(), p.bytes.end(), e.bytes.begin());
  e.bytes[15] = entity;
  return e;
}

/// The world's nonce in these tests (WorldSessionOptions::nonce), and the one every test agent
/// draws (a real agent's is fresh per process).
const std::vector<std::uint8_t> kWorldNonce(kNonceBytes, 0xA5);
const std::vector<std::uint8_t> kAgentNonce(kNonceBytes, 0x3C);

/// The proof the agent on participant `p` gives for `robot`, answering `world_nonce`.
std::vector<std::uint8_t> agent_proof(const ParticipantId& p, std::uint16_t robot, const RunSecret& s = kSecret,
                                      const std::vector<std::uint8_t>& world_nonce = kWorldNonce) {
  return run_proof(s, ProofRole::Agent, p, robot, joined(kAgentNonce, world_nonce));
}

/// A status with kAgentNonce, answering `answers` (the test world's nonce by default).
wire::Status status(std::uint16_t robot, AgentState state, std::vector<std::uint8_t> proof, std::uint32_t pid,
                    const std::vector<std::uint8_t>& answers = kWorldNonce) {
  wire::Status s;
  s.robot = robot;
  s.pid = pid;
  s.state = static_cast<std::uint8_t>(state);
  s.proof = std::move(proof);
  s.nonce = kAgentNonce;
  s.answers = answers;
  return s;
}

/// The cell a robot's decision for `tick` goes to in these tests: tells decisions apart.
wire::Cell cell_for(std::uint16_t robot, Tick tick) {
  return {static_cast<std::int32_t>(robot % kGrid.rows), static_cast<std::int32_t>(tick % kGrid.cols)};
}

wire::Decision decision(std::uint16_t robot, Tick tick, wire::Cell next, std::uint64_t run = run_tag(kSecret)) {
  wire::Decision d;
  d.robot = robot;
  d.tick = static_cast<std::uint32_t>(tick);
  d.next = next;
  d.run_id = run;
  return d;
}
wire::Decision decision(std::uint16_t robot, Tick tick) { return decision(robot, tick, cell_for(robot, tick)); }

/// Every robot of `names` observed at `tick`.
std::map<std::string, Observation> observations(Tick tick, const std::vector<std::string>& names = kRoster) {
  std::map<std::string, Observation> out;
  int i = 0;
  for (const std::string& name : names) {
    Observation o;
    o.tick = tick;
    o.cell = {i % kGrid.rows, (i + 1) % kGrid.cols};
    out.emplace(name, o);
    ++i;
  }
  return out;
}

WorldSessionOptions options(Ms deadline = kLongDeadline, bool require_proof = true,
                            std::vector<std::string> roster = kRoster) {
  WorldSessionOptions o;
  o.roster = std::move(roster);
  o.grid = kGrid;
  o.secret = kSecret;
  o.tick_deadline = deadline;
  o.require_agent_proof = require_proof;
  o.self = kWorld;
  o.nonce = kWorldNonce;
  return o;
}

// ---------------------------------------------------------------------------------------------
// Test doubles

using mitl::testing::Listener;

/// The adapter port: records every sample the session publishes. A hook, when set, sees each
/// observation right after it was recorded, on the publishing thread (as a synchronous
/// in-process DDS delivery would).
class RecordingWorldWire final : public WorldWire {
 public:
  struct Sent {
    std::uint16_t robot;
    wire::Observation sample;
  };
  using Hook = std::function<void(std::uint16_t robot, const wire::Observation&)>;
  using ControlHook = std::function<void(const wire::Control&)>;

  bool write_observation(std::uint16_t robot, const wire::Observation& sample) override {
    Hook hook;
    {
      std::lock_guard lock(mutex_);
      // Hellos are the claim handshake (tested on their own, hellos()), not a round's traffic.
      if (sample.status == static_cast<std::uint8_t>(ObservationStatus::Hello)) {
        hellos_.push_back({robot, sample});
        return true;
      }
      observations_.push_back({robot, sample});
      hook = hook_;
    }
    cv_.notify_all();
    if (hook) hook(robot, sample);
    return true;
  }
  bool write_control(const wire::Control& sample) override {
    ControlHook hook;
    {
      std::lock_guard lock(mutex_);
      controls_.push_back(sample);
      hook = control_hook_;
    }
    cv_.notify_all();
    if (hook) hook(sample);
    return true;
  }

  void set_hook(Hook hook) {
    std::lock_guard lock(mutex_);
    hook_ = std::move(hook);
  }
  void set_control_hook(ControlHook hook) {
    std::lock_guard lock(mutex_);
    control_hook_ = std::move(hook);
  }

  [[nodiscard]] std::vector<Sent> observations() const {
    std::lock_guard lock(mutex_);
    return observations_;
  }
  /// The hellos written so far (not in observations()).
  [[nodiscard]] std::vector<Sent> hellos() const {
    std::lock_guard lock(mutex_);
    return hellos_;
  }
  /// What `robot` was sent, in order.
  [[nodiscard]] std::vector<wire::Observation> sent_to(std::uint16_t robot) const {
    std::lock_guard lock(mutex_);
    std::vector<wire::Observation> out;
    for (const Sent& s : observations_)
      if (s.robot == robot) out.push_back(s.sample);
    return out;
  }
  [[nodiscard]] std::vector<wire::Control> controls() const {
    std::lock_guard lock(mutex_);
    return controls_;
  }
  /// How many running observations of `tick` were published.
  [[nodiscard]] std::size_t running(Tick tick) const {
    std::lock_guard lock(mutex_);
    return count_running(tick);
  }
  /// Waits until `n` running observations of `tick` were published.
  bool wait_running(Tick tick, std::size_t n, Ms timeout = kPatience) const {
    std::unique_lock lock(mutex_);
    return cv_.wait_for(lock, timeout, [&] { return count_running(tick) >= n; });
  }

 private:
  std::size_t count_running(Tick tick) const {
    return static_cast<std::size_t>(std::count_if(observations_.begin(), observations_.end(), [&](const Sent& s) {
      return s.sample.status == static_cast<std::uint8_t>(ObservationStatus::Running) &&
             s.sample.tick == static_cast<std::uint32_t>(tick);
    }));
  }

  mutable std::mutex mutex_;
  mutable std::condition_variable cv_;
  std::vector<Sent> observations_;
  std::vector<Sent> hellos_;
  std::vector<wire::Control> controls_;
  Hook hook_;
  ControlHook control_hook_;
};

/// A session over a recording wire, with the adapter's events as one-liners.
struct World {
  explicit World(WorldSessionOptions o) : session(std::move(o), wire) {}

  /// The world's decision reader and observation writer of `robot` matched `p`'s endpoints.
  void match(std::uint16_t robot, const ParticipantId& p) {
    session.on_decision_writer(robot, endpoint(p, kDecisionWriter), +1);
    session.on_observation_reader(robot, endpoint(p, kObservationReader), +1);
  }
  /// `p` claims `robot` with a proof over itself (the real agent's status).
  void claim(std::uint16_t robot, const ParticipantId& p, AgentState state = AgentState::Ready) {
    session.on_status(robot, p, status(robot, state, agent_proof(p, robot), pid_of(robot)));
  }
  /// The real agent of `robot` appears: matched both ways and claiming.
  void join(std::uint16_t robot) {
    match(robot, agent(robot));
    claim(robot, agent(robot));
  }
  void join_all() {
    for (std::uint16_t r = 0; r < kRoster.size(); ++r) join(r);
  }
  /// Every robot but R0 answers its running observations at once; on R0's first one, `r0(tick)`
  /// runs on `thread` (the caller joins it). Repeats of R0's observation (the world asks a late
  /// robot again) start nothing.
  void others_answer_and_r0_runs(std::thread& thread, std::function<void(Tick)> r0) {
    wire.set_hook([this, &thread, r0 = std::move(r0)](std::uint16_t robot, const wire::Observation& o) {
      if (o.status != static_cast<std::uint8_t>(ObservationStatus::Running)) return;
      if (robot != 0) return decide(robot, o.tick);
      if (!thread.joinable()) thread = std::thread(r0, static_cast<Tick>(o.tick));
    });
  }
  /// The real agent of `robot` decides for `tick`.
  void decide(std::uint16_t robot, Tick tick) { session.on_decision(robot, agent(robot), decision(robot, tick)); }
  /// From now on, the real agents of `robots` answer each running observation at once, on the
  /// publishing thread. Only under round(): it publishes with no lock of the session held.
  void answer_synchronously(std::set<std::uint16_t> robots) {
    wire.set_hook([this, robots](std::uint16_t robot, const wire::Observation& o) {
      if (o.status == static_cast<std::uint8_t>(ObservationStatus::Running) && robots.count(robot)) {
        decide(robot, o.tick);
      }
    });
  }
  /// From now on, the real agents of `robots` answer each running observation from a listener
  /// thread of their own (one per robot, as a DDS reader's listener would).
  void answer_on(std::map<std::uint16_t, Listener*> listeners) {
    wire.set_hook([this, listeners](std::uint16_t robot, const wire::Observation& o) {
      auto it = listeners.find(robot);
      if (o.status != static_cast<std::uint8_t>(ObservationStatus::Running) || it == listeners.end()) return;
      const std::uint32_t tick = o.tick;
      it->second->post([this, robot, tick] { decide(robot, tick); });
    });
  }

  RecordingWorldWire wire;
  WorldSession session;
};

std::vector<std::string> keys(const std::map<std::string, Decision>& decisions) {
  std::vector<std::string> out;
  for (const auto& [name, d] : decisions) out.push_back(name);
  return out;
}

bool world_proof_holds(const wire::Observation& o, std::uint16_t robot) {
  return run_proof_holds(o.proof, kSecret, ProofRole::World, kWorld, robot, kAgentNonce);
}

// =============================================================================================
// Construction and misuse

// Rule: the options are checked up front (bad grid, non-positive deadline, a required proof
// without a secret to check it against, a bad roster) and misuse of round() throws before
// anything is published.
TEST(WorldSessionSetup, RejectsBadOptionsAndMisuseBeforePublishingAnything) {
  RecordingWorldWire w;
  auto bad_grid = options();
  bad_grid.grid = {0, 3};
  EXPECT_THROW(WorldSession s(bad_grid, w), InvalidArgument);
  auto bad_deadline = options(0ms);
  EXPECT_THROW(WorldSession s(bad_deadline, w), InvalidArgument);
  auto no_secret = options();
  no_secret.secret.reset();
  EXPECT_THROW(WorldSession s(no_secret, w), InvalidArgument);
  auto duplicate = options(kLongDeadline, true, {"R0", "R0"});
  EXPECT_THROW(WorldSession s(duplicate, w), InvalidArgument);
  // Without a required proof a missing secret is replaced by a fresh one (nobody can prove it).
  auto insecure = options(kLongDeadline, false);
  insecure.secret.reset();
  WorldSession fresh(insecure, w);
  EXPECT_NE(fresh.run_tag(), run_tag(kSecret));
  EXPECT_NE(fresh.run_tag(), 0u);

  World world(options());
  world.join_all();
  EXPECT_THROW(world.session.round(0, observations(0, {"R0", "R9"})), InvalidArgument);
  auto wrong_tick = observations(0);
  wrong_tick["R1"].tick = 1;
  EXPECT_THROW(world.session.round(0, wrong_tick), InvalidArgument);
  EXPECT_TRUE(world.wire.observations().empty());
  EXPECT_THROW((void)world.session.agent_of("R9"), InvalidArgument);
  EXPECT_EQ(world.session.run_tag(), run_tag(kSecret));
}

// =============================================================================================
// Who is pinned as a robot's agent

// Rule: a robot is pinned only once one participant's claim (status Ready) AND both of that
// participant's matches (its decision writer, its observation reader) are present; the three
// events may arrive in any order, and before the last one nobody is pinned.
TEST(WorldSessionPinning, PinsOnlyWhenClaimAndBothMatchesArePresentInAnyOrder) {
  std::array<int, 3> order{0, 1, 2};
  do {
    World w(options());
    const ParticipantId p = agent(0);
    const std::array<std::function<void()>, 3> events = {
        [&] { w.session.on_status(0, p, status(0, AgentState::Ready, agent_proof(p, 0), 4242)); },
        [&] { w.session.on_decision_writer(0, endpoint(p, kDecisionWriter), +1); },
        [&] { w.session.on_observation_reader(0, endpoint(p, kObservationReader), +1); },
    };
    const std::string label = "order " + std::to_string(order[0]) + std::to_string(order[1]) + std::to_string(order[2]);
    for (int i : order) {
      EXPECT_FALSE(w.session.agent_of("R0")) << label;
      EXPECT_FALSE(w.session.agent_pid("R0")) << label;
      events[static_cast<std::size_t>(i)]();
    }
    EXPECT_EQ(w.session.agent_of("R0"), p) << label;
    EXPECT_EQ(w.session.agent_pid("R0"), 4242) << label;
    EXPECT_FALSE(w.session.agent_of("R1")) << label;
  } while (std::next_permutation(order.begin(), order.end()));
}

// Rule: only Ready and Running are claims: a participant that says Starting (or Exiting) is not
// pinned however well matched; Running is a claim like Ready.
TEST(WorldSessionPinning, OnlyReadyOrRunningStatusIsAClaim) {
  World w(options());
  w.match(0, agent(0));
  w.claim(0, agent(0), AgentState::Starting);
  EXPECT_FALSE(w.session.agent_of("R0"));
  w.claim(0, agent(0), AgentState::Exiting);
  EXPECT_FALSE(w.session.agent_of("R0"));
  w.claim(0, agent(0), AgentState::Running);
  EXPECT_EQ(w.session.agent_of("R0"), agent(0));
  // A status of an undefined state is no claim either.
  w.match(1, agent(1));
  auto odd = status(1, AgentState::Ready, agent_proof(agent(1), 1), pid_of(1));
  odd.state = 9;
  w.session.on_status(1, agent(1), odd);
  EXPECT_FALSE(w.session.agent_of("R1"));
}

// Rule: the claim and both matches must be one participant's: a claimant matched on one topic
// only, or matched through someone else's endpoint, or whose decision writer left again before
// the pin, is not pinned.
TEST(WorldSessionPinning, TheClaimAndBothMatchesMustBeOneParticipants) {
  World w(options());
  const ParticipantId a = agent(0);
  w.claim(0, a);
  w.session.on_decision_writer(0, endpoint(a, kDecisionWriter), +1);
  w.session.on_observation_reader(0, endpoint(kImpostor, kObservationReader), +1);
  EXPECT_FALSE(w.session.agent_of("R0")) << "observation reader of another participant";
  w.session.on_decision_writer(0, endpoint(a, kDecisionWriter), -1);
  w.session.on_observation_reader(0, endpoint(a, kObservationReader), +1);
  EXPECT_FALSE(w.session.agent_of("R0")) << "its decision writer left before the pin";
  w.session.on_decision_writer(0, endpoint(a, kDecisionWriter), +1);
  EXPECT_EQ(w.session.agent_of("R0"), a);
  // Matches on another robot's topics do not count for this one.
  w.claim(1, agent(1));
  w.match(2, agent(1));
  EXPECT_FALSE(w.session.agent_of("R1"));
}

// Rule: once pinned, the agent is fixed: a later claimant, however complete, does not replace
// it, and only the pinned participant's later statuses update the pid.
TEST(WorldSessionPinning, ThePinnedAgentIsNotReplacedByALaterClaimant) {
  World w(options(kLongDeadline, false));
  w.join(0);
  const ParticipantId other = participant(0x55);
  w.match(0, other);
  w.session.on_status(0, other, status(0, AgentState::Ready, {}, 777));
  EXPECT_EQ(w.session.agent_of("R0"), agent(0));
  EXPECT_EQ(w.session.agent_pid("R0"), static_cast<int>(pid_of(0)));
  w.session.on_status(0, agent(0), status(0, AgentState::Running, agent_proof(agent(0), 0), 4711));
  EXPECT_EQ(w.session.agent_pid("R0"), 4711);
}

// =============================================================================================
// wait_for_agents and Control{Start}

// Rule: wait_for_agents returns the robots not ready, in roster order, and publishes
// Control{Start} (tick 0, the run's tag) only when every robot is ready.
TEST(WorldSessionStart, WaitForAgentsReturnsMissingRobotsAndStartsOnlyWhenAllAreReady) {
  World w(options());
  EXPECT_EQ(w.session.wait_for_agents(20ms), kRoster);
  w.join(2);
  w.join(0);
  EXPECT_EQ(w.session.wait_for_agents(20ms), std::vector<std::string>{"R1"});
  w.claim(1, agent(1));
  w.session.on_decision_writer(1, endpoint(agent(1), kDecisionWriter), +1);
  EXPECT_EQ(w.session.wait_for_agents(20ms), std::vector<std::string>{"R1"}) << "R1 lacks its observation reader";
  EXPECT_TRUE(w.wire.controls().empty()) << "Start sent before every robot was ready";

  w.session.on_observation_reader(1, endpoint(agent(1), kObservationReader), +1);
  const auto start = Clock::now();
  EXPECT_TRUE(w.session.wait_for_agents(kLongDeadline).empty());
  EXPECT_LT(since(start), kPromptly);
  const auto controls = w.wire.controls();
  ASSERT_EQ(controls.size(), 1u);
  EXPECT_EQ(controls[0].command, static_cast<std::uint8_t>(ControlCommand::Start));
  EXPECT_EQ(controls[0].tick, 0u);
  EXPECT_EQ(controls[0].run_id, run_tag(kSecret));
}

// Rule: wait_for_agents wakes as soon as the last robot becomes ready through events delivered
// on other (listener) threads, not at its timeout.
TEST(WorldSessionStart, WaitForAgentsWakesWhenTheLastAgentJoinsFromAListenerThread) {
  World w(options());
  Listener listener;
  w.join(0);
  const auto start = Clock::now();
  auto waiting = std::async(std::launch::async, [&] { return w.session.wait_for_agents(kLongDeadline); });
  listener.post([&] { w.join(1); });
  listener.post([&] { w.match(2, agent(2)); });
  listener.post([&] { w.claim(2, agent(2), AgentState::Running); });
  ASSERT_EQ(waiting.wait_for(kPatience), std::future_status::ready);
  EXPECT_TRUE(waiting.get().empty());
  EXPECT_LT(since(start), kPromptly);
  ASSERT_EQ(w.wire.controls().size(), 1u);
  EXPECT_EQ(w.wire.controls()[0].command, static_cast<std::uint8_t>(ControlCommand::Start));
}

// =============================================================================================
// Impostors

// Rule (require_agent_proof on): a participant whose status carries no proof is never pinned,
// even fully matched and first; the real agent arriving later is; the impostor's decisions on
// the robot's topic are ignored.
TEST(WorldSessionImpostor, StatusWithoutProofIsNeverPinnedWhenProofIsRequired) {
  World w(options());
  w.match(0, kImpostor);
  w.session.on_status(0, kImpostor, status(0, AgentState::Ready, {}, 666));
  w.session.on_status(0, kImpostor, status(0, AgentState::Running, {}, 666));
  EXPECT_FALSE(w.session.agent_of("R0"));
  EXPECT_EQ(w.session.wait_for_agents(20ms), kRoster);

  w.join(0);
  EXPECT_EQ(w.session.agent_of("R0"), agent(0));
  EXPECT_EQ(w.session.agent_pid("R0"), static_cast<int>(pid_of(0)));

  // In the round, the impostor answers first with a valid-looking decision: it is not taken.
  w.wire.set_hook([&](std::uint16_t robot, const wire::Observation& o) {
    if (robot != 0) return;
    w.session.on_decision(0, kImpostor, decision(0, o.tick, {3, 3}));
    w.decide(0, o.tick);
  });
  const auto result = w.session.round(0, observations(0, {"R0"}));
  ASSERT_EQ(keys(result), std::vector<std::string>{"R0"});
  EXPECT_EQ(result.at("R0").next, (Cell{cell_for(0, 0).row, cell_for(0, 0).col}));
}

// Rule: a status with a proof that does not hold for its sender is never pinned: a replay of the
// real agent's status (proof over the real agent's participant) by someone else, a proof made for
// another robot, a proof of another run.
TEST(WorldSessionImpostor, StatusWithAWrongProofIsNeverPinned) {
  for (const bool required : {true, false}) {
    SCOPED_TRACE(required ? "proof required" : "proof not required");
    World w(options(kLongDeadline, required));
    w.match(0, kImpostor);
    // The real agent's status, as it went over the wire, replayed by the impostor.
    w.session.on_status(0, kImpostor, status(0, AgentState::Ready, agent_proof(agent(0), 0), pid_of(0)));
    EXPECT_FALSE(w.session.agent_of("R0")) << "replayed status";
    // A proof for another robot's topic.
    w.session.on_status(0, kImpostor, status(0, AgentState::Ready, agent_proof(kImpostor, 1), 666));
    EXPECT_FALSE(w.session.agent_of("R0")) << "proof for R1";
    // A proof of another run (or one the world side would make: wrong role).
    w.session.on_status(0, kImpostor, status(0, AgentState::Ready, agent_proof(kImpostor, 0, kOtherSecret), 666));
    EXPECT_FALSE(w.session.agent_of("R0")) << "proof of another run";
    w.session.on_status(0, kImpostor,
                        status(0, AgentState::Ready, run_proof(kSecret, ProofRole::World, kImpostor, 0), 666));
    EXPECT_FALSE(w.session.agent_of("R0")) << "world-role proof";
    // A truncated real proof.
    auto cut = agent_proof(kImpostor, 0);
    cut.pop_back();
    w.session.on_status(0, kImpostor, status(0, AgentState::Ready, cut, 666));
    EXPECT_FALSE(w.session.agent_of("R0")) << "truncated proof";
    EXPECT_EQ(w.session.wait_for_agents(10ms), kRoster);

    // None of this kept the real agent out.
    w.join(0);
    EXPECT_EQ(w.session.agent_of("R0"), agent(0));
  }
}

// Rule (require_agent_proof off): a status carrying no proof is accepted as a claim (the
// documented insecure mode), but a status with a wrong proof still never is.
TEST(WorldSessionImpostor, WithoutRequiredProofANoProofClaimCountsButAWrongProofNever) {
  World w(options(kLongDeadline, false));
  w.match(0, kImpostor);
  w.session.on_status(0, kImpostor, status(0, AgentState::Ready, agent_proof(agent(0), 0), 666));
  EXPECT_FALSE(w.session.agent_of("R0"));
  const ParticipantId plain = participant(0x66);
  w.match(0, plain);
  w.session.on_status(0, plain, status(0, AgentState::Ready, {}, 321));
  EXPECT_EQ(w.session.agent_of("R0"), plain);
  EXPECT_EQ(w.session.agent_pid("R0"), 321);
}

// =============================================================================================
// Which decisions count

/// One kind of decision the world must ignore, sent by R0's side in place of R0's real one.
struct IgnoredDecision {
  std::string name;
  std::function<void(WorldSession&, Tick)> send;
};

class WorldSessionIgnoredDecision : public ::testing::TestWithParam<IgnoredDecision> {};

// Rule: a decision from a participant other than the pinned agent, for another tick, with another
// run tag, or invalid (cell off the grid, keyed for another robot, radio sent in another robot's
// name) is ignored: it does not count for the robot, so it does not complete the round, and the
// robot is dropped at the deadline as if it had sent nothing.
TEST_P(WorldSessionIgnoredDecision, DoesNotCountAndDoesNotCompleteTheRound) {
  constexpr Ms kDeadline = 100ms;
  World w(options(kDeadline));
  w.join_all();
  w.wire.set_hook([&](std::uint16_t robot, const wire::Observation& o) {
    if (o.status != static_cast<std::uint8_t>(ObservationStatus::Running)) return;
    if (robot == 0) {
      GetParam().send(w.session, o.tick);
    } else {
      w.decide(robot, o.tick);
    }
  });
  const auto start = Clock::now();
  const auto result = w.session.round(3, observations(3));
  EXPECT_GE(since(start), kDeadline - 5ms) << "the round completed without R0's decision";
  EXPECT_EQ(keys(result), (std::vector<std::string>{"R1", "R2"}));
  EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R0"});
}

INSTANTIATE_TEST_SUITE_P(
    Kinds, WorldSessionIgnoredDecision,
    ::testing::Values(
        IgnoredDecision{"FromAParticipantThatIsNotItsAgent",
                        [](WorldSession& s, Tick t) { s.on_decision(0, kImpostor, decision(0, t)); }},
        IgnoredDecision{"FromTheAgentOfAnotherRobot",
                        [](WorldSession& s, Tick t) { s.on_decision(0, agent(1), decision(0, t)); }},
        IgnoredDecision{"ForThePreviousTick",
                        [](WorldSession& s, Tick t) { s.on_decision(0, agent(0), decision(0, t - 1)); }},
        IgnoredDecision{"ForTheNextTick",
                        [](WorldSession& s, Tick t) { s.on_decision(0, agent(0), decision(0, t + 1)); }},
        IgnoredDecision{"WithAnotherRunTag",
                        [](WorldSession& s, Tick t) {
                          s.on_decision(0, agent(0), decision(0, t, {1, 1}, run_tag(kOtherSecret)));
                        }},
        IgnoredDecision{"WithCellBelowTheGrid",
                        [](WorldSession& s, Tick t) { s.on_decision(0, agent(0), decision(0, t, {kGrid.rows, 0})); }},
        IgnoredDecision{"WithCellLeftOfTheGrid",
                        [](WorldSession& s, Tick t) { s.on_decision(0, agent(0), decision(0, t, {0, -1})); }},
        IgnoredDecision{"KeyedForAnotherRobot",
                        [](WorldSession& s, Tick t) {
                          auto d = decision(0, t);
                          d.robot = 1;
                          s.on_decision(0, agent(0), d);
                        }},
        IgnoredDecision{"SendingRadioAsAnotherRobot",
                        [](WorldSession& s, Tick t) {
                          auto d = decision(0, t);
                          wire::Radio r;
                          r.sender = 1;
                          r.recipient = 2;
                          r.seq = 1;
                          r.kind = static_cast<std::uint8_t>(MessageKind::Ack);
                          d.outbox.push_back(r);
                          s.on_decision(0, agent(0), d);
                        }}),
    [](const ::testing::TestParamInfo<IgnoredDecision>& info) { return info.param.name; });

// Rule: the deadline counts no time in which others flood a robot's decision topic. A robot
// whose topic gets foreign samples during the round is waited for tick_deadline from the last
// of them, so its decision, held back behind the flood, still counts; a flood that never stops
// holds a round at most kFloodHold (5) deadlines, and the robot is then dropped.
TEST(WorldSessionFlood, ARobotFloodedByOthersIsWaitedForUntilTheFloodEnds) {
  constexpr Ms kDeadline = 100ms;
  World w(options(kDeadline));
  w.join_all();
  std::thread flood;
  // 250 ms of foreign samples, then R0's own decision: 2.5 deadlines after the round opened.
  w.others_answer_and_r0_runs(flood, [&w](Tick tick) {
    const auto start = Clock::now();
    while (since(start) < 250ms) {
      w.session.on_decision(0, kImpostor, decision(0, tick));
      std::this_thread::sleep_for(10ms);
    }
    w.decide(0, tick);
  });
  const auto start = Clock::now();
  const auto result = w.session.round(3, observations(3));
  flood.join();
  EXPECT_GE(since(start), 240ms);
  EXPECT_EQ(keys(result), (std::vector<std::string>{"R0", "R1", "R2"})) << "R0 was dropped for another's flood";
  EXPECT_TRUE(w.session.dropped().empty());
}

// Rule: a flood of a robot's observation topic, which the world cannot see, counts the same
// once the robot's pinned agent reports it (status Flooded); a Flooded status from anyone else
// holds nothing up.
TEST(WorldSessionFlood, AFloodedReportFromThePinnedAgentHoldsItsDeadlineAnImpostorsDoesNot) {
  constexpr Ms kDeadline = 100ms;
  for (const bool real : {true, false}) {
    World w(options(kDeadline));
    w.join_all();
    std::thread notices;
    // Notices for 250 ms (every 50 ms), then R0's decision.
    w.others_answer_and_r0_runs(notices, [&w, real](Tick tick) {
      const auto start = Clock::now();
      while (since(start) < 250ms) {
        w.claim(0, real ? agent(0) : kImpostor, AgentState::Flooded);
        std::this_thread::sleep_for(50ms);
      }
      w.decide(0, tick);
    });
    const auto result = w.session.round(3, observations(3));
    notices.join();
    if (real) {
      EXPECT_EQ(keys(result), (std::vector<std::string>{"R0", "R1", "R2"}));
      EXPECT_TRUE(w.session.dropped().empty());
    } else {
      EXPECT_EQ(keys(result), (std::vector<std::string>{"R1", "R2"})) << "an impostor's notice held the round up";
      EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R0"});
    }
  }
}

TEST(WorldSessionFlood, AFloodThatNeverStopsHoldsTheRoundAtMostFiveDeadlines) {
  constexpr Ms kDeadline = 60ms;
  World w(options(kDeadline));
  w.join_all();
  std::atomic<bool> stop{false};
  std::thread flood;
  w.others_answer_and_r0_runs(flood, [&w, &stop](Tick tick) {
    while (!stop) {
      w.session.on_decision(0, kImpostor, decision(0, tick));
      std::this_thread::sleep_for(5ms);
    }
  });
  const auto start = Clock::now();
  const auto result = w.session.round(3, observations(3));
  const auto took = since(start);
  stop = true;
  flood.join();
  EXPECT_GE(took, 5 * kDeadline - 5ms);
  EXPECT_LT(took, 5 * kDeadline + 200ms);
  EXPECT_EQ(keys(result), (std::vector<std::string>{"R1", "R2"}));
  EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R0"});
}

// Rule: a robot whose decision has not come kObservationRepeat (250 ms) after its observation
// is sent that observation again, every 250 ms, until it answers or the deadline passes: a
// decision lost on the way is asked for again (the agent answers a repeat with the same one).
TEST(WorldSessionRound, ALateRobotIsAskedAgainAndItsAnswerToTheRepeatCounts) {
  constexpr Ms kDeadline = 2000ms;
  World w(options(kDeadline));
  w.join_all();
  std::atomic<int> seen_by_r0{0};
  w.wire.set_hook([&](std::uint16_t robot, const wire::Observation& o) {
    if (o.status != static_cast<std::uint8_t>(ObservationStatus::Running)) return;
    if (robot != 0) {
      w.decide(robot, o.tick);
      return;
    }
    // R0's first answer is lost; it answers the second sending of the same observation.
    if (++seen_by_r0 == 2) w.decide(0, o.tick);
  });
  const auto start = Clock::now();
  const auto result = w.session.round(3, observations(3));
  EXPECT_GE(since(start), 240ms);
  EXPECT_LT(since(start), 1500ms) << "the round waited for the deadline";
  EXPECT_EQ(keys(result), (std::vector<std::string>{"R0", "R1", "R2"}));
  EXPECT_EQ(seen_by_r0.load(), 2);
  EXPECT_TRUE(w.session.dropped().empty());
}

// Rule: hears_decision() tells an adapter, from the writer alone and before it decodes a sample,
// what on_decision() would decide about that writer: only the pinned agent of a robot that was
// not dropped is heard; anyone else, before a pin, after a drop, or on a robot id out of range
// is not.
TEST(WorldSessionDecisions, OnlyThePinnedAgentOfARobotStillInTheRunIsHeard) {
  constexpr Ms kDeadline = 100ms;
  World w(options(kDeadline));
  EXPECT_FALSE(w.session.hears_decision(0, agent(0))) << "heard before it was pinned";
  w.join_all();
  for (std::uint16_t r = 0; r < 3; ++r) {
    EXPECT_TRUE(w.session.hears_decision(r, agent(r)));
    EXPECT_FALSE(w.session.hears_decision(r, kImpostor));
    EXPECT_FALSE(w.session.hears_decision(r, agent((r + 1) % 3))) << "another robot's agent";
  }
  EXPECT_FALSE(w.session.hears_decision(3, agent(0))) << "a robot id out of range";
  w.answer_synchronously({0, 2});
  (void)w.session.round(0, observations(0));
  ASSERT_EQ(w.session.dropped(), std::vector<std::string>{"R1"});
  EXPECT_FALSE(w.session.hears_decision(1, agent(1))) << "a dropped robot's agent";
  EXPECT_TRUE(w.session.hears_decision(0, agent(0)));
}

// Rule: a decision that arrives while no round is open (here: the agent answers tick 0 before
// the world opened it) is ignored; the round still waits for a decision of its own.
TEST(WorldSessionDecisions, DecisionBeforeTheRoundOpensIsIgnored) {
  constexpr Ms kDeadline = 100ms;
  World w(options(kDeadline));
  w.join_all();
  w.decide(0, 0);
  w.answer_synchronously({1, 2});
  const auto result = w.session.round(0, observations(0));
  EXPECT_EQ(keys(result), (std::vector<std::string>{"R1", "R2"}));
  EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R0"});
}

// Rule: of two valid decisions of the pinned agent for one round only the first counts; the
// duplicate neither replaces it nor completes the round on another robot's behalf.
TEST(WorldSessionDecisions, DuplicateDecisionIsIgnoredAndTheFirstCounts) {
  World w(options());
  w.join_all();
  Listener r1;
  w.wire.set_hook([&](std::uint16_t robot, const wire::Observation& o) {
    if (o.status != static_cast<std::uint8_t>(ObservationStatus::Running)) return;
    if (robot == 0) {
      w.session.on_decision(0, agent(0), decision(0, o.tick, {1, 1}));
      w.session.on_decision(0, agent(0), decision(0, o.tick, {2, 2}));
      w.session.on_decision(0, agent(0), decision(0, o.tick, {3, 3}));
    } else if (robot == 1) {
      // R1 answers late, from its listener, after R0's duplicates.
      const std::uint32_t tick = o.tick;
      r1.post([&w, tick] { w.decide(1, tick); });
    }
  });
  auto round = std::async(std::launch::async, [&] { return w.session.round(0, observations(0, {"R0", "R1"})); });
  ASSERT_EQ(round.wait_for(kPatience), std::future_status::ready);
  const auto result = round.get();
  ASSERT_EQ(keys(result), (std::vector<std::string>{"R0", "R1"}));
  EXPECT_EQ(result.at("R0").next, (Cell{1, 1}));
  EXPECT_TRUE(w.session.dropped().empty());
}

// =============================================================================================
// Rounds

// Rule: a round completes as soon as every robot it observed has a valid decision (delivered
// from listener threads), long before the deadline; robots the round did not observe are not
// waited for; the decisions are returned converted.
TEST(WorldSessionRound, CompletesAsSoonAsEveryPinnedRobotDecided) {
  World w(options(kLongDeadline));
  w.join_all();
  Listener l0, l1, l2;
  w.answer_on({{0, &l0}, {1, &l1}, {2, &l2}});
  auto start = Clock::now();
  const auto result = w.session.round(0, observations(0));
  EXPECT_LT(since(start), kPromptly);
  ASSERT_EQ(keys(result), kRoster);
  for (std::uint16_t r = 0; r < 3; ++r) {
    const Decision& d = result.at(kRoster[r]);
    EXPECT_EQ(d.tick, 0);
    EXPECT_EQ(d.next, (Cell{cell_for(r, 0).row, cell_for(r, 0).col}));
  }
  // A round of two robots does not wait for the third.
  start = Clock::now();
  const auto partial = w.session.round(1, observations(1, {"R0", "R2"}));
  EXPECT_LT(since(start), kPromptly);
  EXPECT_EQ(keys(partial), (std::vector<std::string>{"R0", "R2"}));
  EXPECT_EQ(w.wire.sent_to(1).size(), 1u) << "R1 was sent an observation of a round it was not in";
  EXPECT_TRUE(w.session.dropped().empty());
}

// Rule: a robot without a valid decision by tick_deadline is dropped: the round returns without
// it at the deadline, it is told (observation status Dropped, with the run tag and the world's
// proof), later rounds neither observe it nor wait for it, and its later decisions are ignored.
// Rule: a dropped agent whose observation reader comes back (its process was stopped past its
// lease, so the world unmatched it and the Dropped sample never reached it) is told Dropped
// again; a reader of anyone else coming back is not.
TEST(WorldSessionRound, ADroppedAgentWhoseReaderReturnsIsToldAgain) {
  World w(options(50ms));
  w.join_all();
  w.answer_synchronously({0, 2});
  (void)w.session.round(0, observations(0));
  ASSERT_EQ(w.session.dropped(), std::vector<std::string>{"R1"});
  ASSERT_EQ(w.wire.sent_to(1).size(), 2u);  // tick 0, Dropped
  w.session.on_observation_reader(1, endpoint(agent(1), kObservationReader), -1);
  w.session.on_observation_reader(1, endpoint(participant(0x77), kObservationReader), +1);
  EXPECT_EQ(w.wire.sent_to(1).size(), 2u) << "a stranger's reader was told R1 is dropped";
  w.session.on_observation_reader(1, endpoint(agent(1), kObservationReader), +1);
  const auto to_r1 = w.wire.sent_to(1);
  ASSERT_EQ(to_r1.size(), 3u);
  EXPECT_EQ(to_r1[2].status, static_cast<std::uint8_t>(ObservationStatus::Dropped));
  EXPECT_TRUE(world_proof_holds(to_r1[2], 1));
  w.session.on_observation_reader(0, endpoint(agent(0), kObservationReader), +1);
  EXPECT_EQ(w.wire.sent_to(0).size(), 1u) << "a robot still in the run was told it is dropped";
}

TEST(WorldSessionRound, RobotWithoutDecisionByTheDeadlineIsDropped) {
  constexpr Ms kDeadline = 200ms;
  World w(options(kDeadline));
  w.join_all();
  w.answer_synchronously({0, 2});
  auto start = Clock::now();
  const auto first = w.session.round(0, observations(0));
  EXPECT_GE(since(start), kDeadline - 5ms);
  EXPECT_EQ(keys(first), (std::vector<std::string>{"R0", "R2"}));
  EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R1"});
  auto to_r1 = w.wire.sent_to(1);
  ASSERT_EQ(to_r1.size(), 2u);
  EXPECT_EQ(to_r1[1].status, static_cast<std::uint8_t>(ObservationStatus::Dropped));
  EXPECT_EQ(to_r1[1].tick, 0u);
  EXPECT_EQ(to_r1[1].robot, 1u);
  EXPECT_EQ(to_r1[1].run_id, run_tag(kSecret));
  EXPECT_TRUE(world_proof_holds(to_r1[1], 1));

  // Its late answer to tick 0 and its answer to tick 1 (sent while R0 answers) are ignored, and
  // the round of tick 1 does not wait for it: it completes long before the deadline.
  w.decide(1, 0);
  w.wire.set_hook([&](std::uint16_t robot, const wire::Observation& o) {
    if (o.status != static_cast<std::uint8_t>(ObservationStatus::Running)) return;
    if (robot == 0) w.decide(1, o.tick);
    w.decide(robot, o.tick);
  });
  start = Clock::now();
  const auto second = w.session.round(1, observations(1));
  EXPECT_LT(since(start), kDeadline / 2) << "the round of tick 1 waited for the dropped robot";
  EXPECT_EQ(keys(second), (std::vector<std::string>{"R0", "R2"}));
  EXPECT_EQ(w.wire.sent_to(1).size(), 2u) << "the dropped robot was observed again";
  EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R1"});
}

// Rule: a lost agent (its pinned decision writer unmatched) completes the round without waiting
// for the deadline: the round returns at once without it and it is dropped and told so.
TEST(WorldSessionRound, AgentWhoseDecisionWriterIsUnmatchedCompletesTheRoundAndIsDropped) {
  World w(options(kLongDeadline));
  w.join_all();
  Listener listener;
  w.wire.set_hook([&](std::uint16_t robot, const wire::Observation& o) {
    if (o.status != static_cast<std::uint8_t>(ObservationStatus::Running)) return;
    if (robot == 1) {
      listener.post([&] { w.session.on_decision_writer(1, endpoint(agent(1), kDecisionWriter), -1); });
    } else {
      w.decide(robot, o.tick);
    }
  });
  const auto start = Clock::now();
  const auto result = w.session.round(0, observations(0));
  EXPECT_LT(since(start), kPromptly) << "waited for the deadline";
  EXPECT_EQ(keys(result), (std::vector<std::string>{"R0", "R2"}));
  EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R1"});
  const auto to_r1 = w.wire.sent_to(1);
  ASSERT_FALSE(to_r1.empty());
  EXPECT_EQ(to_r1.back().status, static_cast<std::uint8_t>(ObservationStatus::Dropped));
}

// Rule: a lost agent (its pinned decision writer reported not alive after having been alive)
// completes the round without waiting for the deadline and is dropped.
TEST(WorldSessionRound, AgentWhoseWriterLosesLivelinessCompletesTheRoundAndIsDropped) {
  World w(options(kLongDeadline));
  w.join_all();
  const EndpointId writer = endpoint(agent(2), kDecisionWriter);
  w.session.on_decision_writer_liveliness(2, writer, 1, 0);
  Listener listener;
  w.wire.set_hook([&](std::uint16_t robot, const wire::Observation& o) {
    if (o.status != static_cast<std::uint8_t>(ObservationStatus::Running)) return;
    if (robot == 2) {
      listener.post([&w, writer] { w.session.on_decision_writer_liveliness(2, writer, -1, 1); });
    } else {
      w.decide(robot, o.tick);
    }
  });
  const auto start = Clock::now();
  const auto result = w.session.round(0, observations(0));
  EXPECT_LT(since(start), kPromptly) << "waited for the deadline";
  EXPECT_EQ(keys(result), (std::vector<std::string>{"R0", "R1"}));
  EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R2"});
  // Even if it comes back, it stays out.
  w.session.on_decision_writer_liveliness(2, writer, 1, -1);
  w.answer_synchronously({0, 1, 2});
  EXPECT_EQ(keys(w.session.round(1, observations(1))), (std::vector<std::string>{"R0", "R1"}));
}

// Rule: "not alive" counts as lost only after the writer was alive (MatchedPeers); a not-alive
// report of a writer never seen alive does not drop the robot nor complete the round without it.
TEST(WorldSessionRound, NotAliveWithoutHavingBeenAliveIsNotLost) {
  World w(options(kLongDeadline));
  w.join_all();
  w.session.on_decision_writer_liveliness(1, endpoint(agent(1), kDecisionWriter), 0, 1);
  w.answer_synchronously({0, 2});
  auto round = std::async(std::launch::async, [&] { return w.session.round(0, observations(0)); });
  ASSERT_TRUE(w.wire.wait_running(0, 3));
  // The round must still be waiting for R1: a prompt return here means it counted R1 as lost.
  EXPECT_EQ(round.wait_for(100ms), std::future_status::timeout);
  w.decide(1, 0);
  ASSERT_EQ(round.wait_for(kPatience), std::future_status::ready);
  EXPECT_EQ(keys(round.get()), kRoster);
  EXPECT_TRUE(w.session.dropped().empty());
}

// =============================================================================================
// drive()

// Rule: under drive() the thread whose on_decision() delivers a round's last decision runs
// `advance` and publishes the next round before on_decision() returns; rounds follow in tick
// order. (Tick 0 is checked for "before on_decision() returns" only: the driver, which opened
// that round itself, may find it complete before it goes to sleep and then advances it itself;
// from tick 1 on the driver is asleep and the delivering thread must do it.)
TEST(WorldSessionDrive, AdvanceRunsOnTheThreadThatDeliveredTheLastDecision) {
  World w(options(kLongDeadline));
  w.join_all();
  constexpr Tick kLast = 3;
  std::mutex mutex;
  std::vector<std::thread::id> threads;
  std::vector<Tick> ticks;
  const AgentBus::Advance advance = [&](const std::map<std::string, Decision>& decisions) -> std::optional<AgentBus::Round> {
    EXPECT_EQ(keys(decisions), kRoster);
    const Tick tick = decisions.empty() ? -1 : decisions.begin()->second.tick;
    {
      std::lock_guard lock(mutex);
      threads.push_back(std::this_thread::get_id());
      ticks.push_back(tick);
    }
    if (tick >= kLast) return std::nullopt;
    return AgentBus::Round{tick + 1, observations(tick + 1)};
  };
  auto driver = std::async(std::launch::async, [&] { w.session.drive(AgentBus::Round{0, observations(0)}, advance); });
  for (Tick t = 0; t <= kLast; ++t) {
    ASSERT_TRUE(w.wire.wait_running(t, 3)) << "tick " << t;
    for (std::uint16_t r = 0; r < 3; ++r) w.decide(r, t);
    {
      std::lock_guard lock(mutex);
      ASSERT_EQ(ticks.size(), static_cast<std::size_t>(t + 1)) << "advance did not run within on_decision()";
      EXPECT_EQ(ticks.back(), t);
      if (t > 0) {
        EXPECT_EQ(threads.back(), std::this_thread::get_id()) << "tick " << t;
      }
    }
    if (t < kLast) {
      EXPECT_EQ(w.wire.running(t + 1), 3u) << "the next round was not yet published";
    }
  }
  ASSERT_EQ(driver.wait_for(kPatience), std::future_status::ready);
  driver.get();
  EXPECT_EQ(ticks, (std::vector<Tick>{0, 1, 2, 3}));
}

// Rule: with decisions arriving concurrently on several listener threads, drive() runs one
// advance at a time, in tick order, each with the full decisions of its round, and never waits
// for a deadline when everybody answered. (Which thread runs a given advance is not pinned here:
// when the driver opened a round itself, it may find it complete before it sleeps.)
TEST(WorldSessionDrive, RoundsFollowInTickOrderWithDecisionsFromManyThreads) {
  World w(options(kLongDeadline));
  w.join_all();
  Listener l0, l1, l2;
  w.answer_on({{0, &l0}, {1, &l1}, {2, &l2}});
  constexpr Tick kRounds = 60;
  std::atomic<int> inside{0};
  std::mutex mutex;
  std::vector<Tick> ticks;
  const AgentBus::Advance advance = [&](const std::map<std::string, Decision>& decisions) -> std::optional<AgentBus::Round> {
    EXPECT_EQ(inside.fetch_add(1), 0) << "two advances at once";
    EXPECT_EQ(keys(decisions), kRoster);
    const Tick tick = decisions.empty() ? -1 : decisions.begin()->second.tick;
    for (const auto& [name, d] : decisions) EXPECT_EQ(d.tick, tick) << name;
    {
      std::lock_guard lock(mutex);
      ticks.push_back(tick);
    }
    inside.fetch_sub(1);
    if (tick + 1 >= kRounds) return std::nullopt;
    return AgentBus::Round{tick + 1, observations(tick + 1)};
  };
  const auto start = Clock::now();
  w.session.drive(AgentBus::Round{0, observations(0)}, advance);
  EXPECT_LT(since(start), kPromptly);
  std::vector<Tick> expected(kRounds);
  for (Tick t = 0; t < kRounds; ++t) expected[static_cast<std::size_t>(t)] = t;
  EXPECT_EQ(ticks, expected);
  EXPECT_TRUE(w.session.dropped().empty());
}

// Rule: under drive(), a round with a silent robot is advanced by the driver at the deadline,
// without it; it is dropped and the following rounds neither observe nor wait for it.
TEST(WorldSessionDrive, TheDriverAdvancesAtTheDeadlineAndDropsTheSilentRobot) {
  constexpr Ms kDeadline = 100ms;
  World w(options(kDeadline));
  w.join_all();
  Listener l0, l2;
  w.answer_on({{0, &l0}, {2, &l2}});
  std::vector<std::thread::id> threads;
  std::vector<std::vector<std::string>> seen;
  const AgentBus::Advance advance = [&](const std::map<std::string, Decision>& decisions) -> std::optional<AgentBus::Round> {
    threads.push_back(std::this_thread::get_id());  // one at a time: no lock needed
    seen.push_back(keys(decisions));
    if (seen.size() == 3) return std::nullopt;
    return AgentBus::Round{static_cast<Tick>(seen.size()), observations(static_cast<Tick>(seen.size()))};
  };
  const auto start = Clock::now();
  w.session.drive(AgentBus::Round{0, observations(0)}, advance);
  const auto elapsed = since(start);
  EXPECT_GE(elapsed, kDeadline - 5ms);
  EXPECT_LT(elapsed, 2 * kDeadline + 150ms) << "later rounds waited for the dropped robot";
  ASSERT_EQ(seen.size(), 3u);
  for (const auto& round : seen) EXPECT_EQ(round, (std::vector<std::string>{"R0", "R2"}));
  EXPECT_EQ(threads[0], std::this_thread::get_id()) << "the deadline is the driver's";
  EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R1"});
  const auto to_r1 = w.wire.sent_to(1);
  ASSERT_EQ(to_r1.size(), 2u);
  EXPECT_EQ(to_r1[1].status, static_cast<std::uint8_t>(ObservationStatus::Dropped));
}

// Rule: under drive(), a lost agent (decision writer unmatched) makes the driver advance at once,
// without the deadline, and the robot is dropped.
TEST(WorldSessionDrive, LostAgentAdvancesWithoutWaitingForTheDeadline) {
  World w(options(kLongDeadline));
  w.join_all();
  Listener l0, l1, l2;
  w.wire.set_hook([&](std::uint16_t robot, const wire::Observation& o) {
    if (o.status != static_cast<std::uint8_t>(ObservationStatus::Running)) return;
    const std::uint32_t tick = o.tick;
    if (robot == 1 && tick == 1) {
      l1.post([&] { w.session.on_decision_writer(1, endpoint(agent(1), kDecisionWriter), -1); });
    } else {
      (robot == 0 ? l0 : robot == 1 ? l1 : l2).post([&w, robot, tick] { w.decide(robot, tick); });
    }
  });
  std::vector<std::vector<std::string>> seen;
  const AgentBus::Advance advance = [&](const std::map<std::string, Decision>& decisions) -> std::optional<AgentBus::Round> {
    seen.push_back(keys(decisions));
    if (seen.size() == 3) return std::nullopt;
    return AgentBus::Round{static_cast<Tick>(seen.size()), observations(static_cast<Tick>(seen.size()))};
  };
  const auto start = Clock::now();
  w.session.drive(AgentBus::Round{0, observations(0)}, advance);
  EXPECT_LT(since(start), kPromptly);
  ASSERT_EQ(seen.size(), 3u);
  EXPECT_EQ(seen[0], kRoster);
  EXPECT_EQ(seen[1], (std::vector<std::string>{"R0", "R2"}));
  EXPECT_EQ(seen[2], (std::vector<std::string>{"R0", "R2"}));
  EXPECT_EQ(w.session.dropped(), std::vector<std::string>{"R1"});
}

// Rule: an exception thrown by `advance` (on whichever thread runs it) propagates from drive();
// nothing runs after it; so does misuse in the first round, before anything is published.
TEST(WorldSessionDrive, ExceptionsFromAdvancePropagateFromDrive) {
  World w(options(kLongDeadline));
  w.join_all();
  Listener l0, l1, l2;
  w.answer_on({{0, &l0}, {1, &l1}, {2, &l2}});
  std::atomic<int> calls{0};
  const AgentBus::Advance advance = [&](const std::map<std::string, Decision>& decisions) -> std::optional<AgentBus::Round> {
    ++calls;
    const Tick tick = decisions.empty() ? -1 : decisions.begin()->second.tick;
    if (tick == 1) throw std::runtime_error("world step failed at tick 1");
    return AgentBus::Round{tick + 1, observations(tick + 1)};
  };
  try {
    w.session.drive(AgentBus::Round{0, observations(0)}, advance);
    ADD_FAILURE() << "drive() returned";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "world step failed at tick 1");
  }
  EXPECT_EQ(calls.load(), 2);
  EXPECT_EQ(w.wire.running(2), 0u);
  // Late decisions after the failure start nothing.
  w.decide(0, 1);
  EXPECT_EQ(calls.load(), 2);

  World fresh(options(kLongDeadline));
  fresh.join_all();
  const AgentBus::Advance never = [](const std::map<std::string, Decision>&) -> std::optional<AgentBus::Round> {
    ADD_FAILURE() << "advance ran";
    return std::nullopt;
  };
  EXPECT_THROW(fresh.session.drive(AgentBus::Round{0, observations(0, {"R0", "nobody"})}, never), InvalidArgument);
  EXPECT_TRUE(fresh.wire.observations().empty());
}

// =============================================================================================
// finish()

// Rule: finish() sends status Ended (final tick, run tag, world proof) to every robot still in
// the run and not to dropped ones, then Control{End}; it returns as soon as every live agent
// said Exiting (or its writer left, or it never had an agent), well before its 1 s bound; after
// it round() and drive() are misuse.
TEST(WorldSessionFinish, SendsEndedAndEndAndReturnsOnceEveryLiveAgentSaidExiting) {
  World w(options(kLongDeadline, true, {"R0", "R1", "R2", "R3"}));
  for (std::uint16_t r = 0; r < 3; ++r) w.join(r);  // R3 never gets an agent
  // R2 is lost in the first round, so dropped.
  w.session.on_decision_writer(2, endpoint(agent(2), kDecisionWriter), -1);
  w.answer_synchronously({0, 1});
  EXPECT_EQ(keys(w.session.round(0, observations(0, {"R0", "R1", "R2"}))), (std::vector<std::string>{"R0", "R1"}));
  ASSERT_EQ(w.session.dropped(), std::vector<std::string>{"R2"});
  const std::size_t before_r2 = w.wire.sent_to(2).size();

  Listener listener;
  w.wire.set_control_hook([&](const wire::Control& c) {
    if (c.command != static_cast<std::uint8_t>(ControlCommand::End)) return;
    listener.post([&] {
      w.session.on_status(0, agent(0), status(0, AgentState::Exiting, agent_proof(agent(0), 0), pid_of(0)));
      w.session.on_decision_writer(1, endpoint(agent(1), kDecisionWriter), -1);  // R1 just leaves
    });
  });
  const auto start = Clock::now();
  w.session.finish(7);
  EXPECT_LT(since(start), 700ms) << "finish() waited although every agent had seen the end";

  for (std::uint16_t r : {0, 1, 3}) {
    const auto sent = w.wire.sent_to(r);
    ASSERT_FALSE(sent.empty()) << r;
    EXPECT_EQ(sent.back().status, static_cast<std::uint8_t>(ObservationStatus::Ended)) << r;
    EXPECT_EQ(sent.back().tick, 7u) << r;
    EXPECT_EQ(sent.back().run_id, run_tag(kSecret)) << r;
    // The proof is over the pinned agent's nonce; a robot nobody claimed gets none.
    if (w.session.agent_of("R" + std::to_string(r))) {
      EXPECT_TRUE(world_proof_holds(sent.back(), r)) << r;
    } else {
      EXPECT_TRUE(sent.back().proof.empty()) << r;
    }
  }
  EXPECT_EQ(w.wire.sent_to(2).size(), before_r2) << "a dropped robot was told the run ended";
  const auto controls = w.wire.controls();
  ASSERT_FALSE(controls.empty());
  EXPECT_EQ(controls.back().command, static_cast<std::uint8_t>(ControlCommand::End));
  EXPECT_EQ(controls.back().tick, 7u);
  EXPECT_EQ(controls.back().run_id, run_tag(kSecret));

  EXPECT_THROW(w.session.round(8, observations(8)), InvalidState);
  const AgentBus::Advance none = [](const std::map<std::string, Decision>&) { return std::optional<AgentBus::Round>{}; };
  EXPECT_THROW(w.session.drive(AgentBus::Round{8, observations(8)}, none), InvalidState);
}

// Rule: finish() waits about one second for a live agent that never says Exiting; an Exiting
// status from someone else on its topic does not count for it.
TEST(WorldSessionFinish, WaitsAboutOneSecondForAnAgentThatNeverSaysExiting) {
  World w(options(kLongDeadline, false));
  w.join_all();
  w.wire.set_control_hook([&](const wire::Control&) {
    for (std::uint16_t r : {0, 2}) {
      w.session.on_status(r, agent(r), status(r, AgentState::Exiting, agent_proof(agent(r), r), pid_of(r)));
    }
    w.session.on_status(1, kImpostor, status(1, AgentState::Exiting, {}, 666));
  });
  const auto start = Clock::now();
  w.session.finish(3);
  const auto elapsed = since(start);
  EXPECT_GE(elapsed, 950ms);
  EXPECT_LT(elapsed, 3s);
}

// =============================================================================================
// The world's proof

// Rule: every observation the world publishes (running, dropped, ended) carries the run's tag and
// the proof run_proof(secret, World, the world's own participant, the robot), which holds for
// nothing else (another participant, another robot, the agent role, another run).
TEST(WorldSessionProof, ObservationsCarryTheWorldsProofForItsOwnParticipant) {
  World w(options(100ms));
  w.join_all();
  w.answer_synchronously({0, 2});
  (void)w.session.round(0, observations(0));  // R1 is dropped
  w.wire.set_control_hook([&](const wire::Control&) {
    for (std::uint16_t r : {0, 2}) {
      w.session.on_status(r, agent(r), status(r, AgentState::Exiting, agent_proof(agent(r), r), pid_of(r)));
    }
  });
  w.session.finish(1);
  const auto sent = w.wire.observations();
  ASSERT_EQ(sent.size(), 6u);  // 3 running, 1 dropped, 2 ended
  std::set<std::uint8_t> statuses;
  for (const auto& [robot, o] : sent) {
    statuses.insert(o.status);
    EXPECT_EQ(o.robot, robot);
    EXPECT_EQ(o.run_id, run_tag(kSecret));
    EXPECT_EQ(o.run_id, w.session.run_tag());
    EXPECT_TRUE(world_proof_holds(o, robot));
    EXPECT_FALSE(run_proof_holds(o.proof, kSecret, ProofRole::World, kImpostor, robot, kAgentNonce));
    EXPECT_FALSE(
        run_proof_holds(o.proof, kSecret, ProofRole::World, kWorld, static_cast<std::uint16_t>(robot + 1), kAgentNonce));
    EXPECT_FALSE(run_proof_holds(o.proof, kSecret, ProofRole::Agent, kWorld, robot, kAgentNonce));
    EXPECT_FALSE(run_proof_holds(o.proof, kOtherSecret, ProofRole::World, kWorld, robot, kAgentNonce));
    // Fresh per agent: the same proof without the agent's nonce (the scheme before issue 20,
    // the same in every run of the secret) is another one.
    EXPECT_FALSE(run_proof_holds(o.proof, kSecret, ProofRole::World, kWorld, robot));
  }
  EXPECT_EQ(statuses.size(), 3u);
  // The observation's content is the core observation's.
  const auto to_r0 = w.wire.sent_to(0);
  EXPECT_EQ(to_r0[0].tick, 0u);
  EXPECT_EQ(to_r0[0].cell, (wire::Cell{0, 1}));
}

// =============================================================================================
// Bounded claims (kMaxClaims = 16 claimants remembered per robot before one is pinned)

// Rule (require_agent_proof on): forged claims are rejected before they are stored, so a flood
// of them (many more than the bound, some fully matched, some replaying the real agent's proof)
// does not keep the real agent, arriving last, from being pinned.
TEST(WorldSessionClaims, AFloodOfForgedClaimsDoesNotLockOutTheProvenAgent) {
  World w(options());
  for (int i = 0; i < 100; ++i) {
    const ParticipantId fake = participant(static_cast<std::uint8_t>(0x80 + i));
    if (i % 2 == 0) w.match(0, fake);
    const auto proof = i % 3 == 0 ? std::vector<std::uint8_t>{} : agent_proof(agent(0), 0);
    w.session.on_status(0, fake, status(0, AgentState::Ready, proof, 1000u + static_cast<std::uint32_t>(i)));
  }
  EXPECT_FALSE(w.session.agent_of("R0"));
  w.join(0);
  EXPECT_EQ(w.session.agent_of("R0"), agent(0));
  EXPECT_EQ(w.session.agent_pid("R0"), static_cast<int>(pid_of(0)));
}

// Rule (require_agent_proof off): claims are accepted without proof, and fewer claimants than the
// bound do not delay the real agent.
TEST(WorldSessionClaims, ClaimantsBelowTheBoundDoNotDelayTheRealAgent) {
  World w(options(kLongDeadline, false));
  for (int i = 0; i < 15; ++i) {
    const ParticipantId fake = participant(static_cast<std::uint8_t>(0x80 + i));
    w.session.on_status(0, fake, status(0, AgentState::Ready, {}, 1000u + static_cast<std::uint32_t>(i)));
  }
  w.join(0);
  EXPECT_EQ(w.session.agent_of("R0"), agent(0));
}

// Rule (the header's readiness contract, with require_agent_proof off): a participant that
// claimed the robot and is matched both ways is pinned. Claims are bounded at 16 per robot, but
// the bound must not let a flood of status-only claims from fresh participants that never match
// anything (cheap: one status writer each) lock the real agent out for the whole run.
TEST(WorldSessionClaims, AFloodOfUnmatchedClaimsWithoutRequiredProofDoesNotLockOutTheRealAgent) {
  World w(options(kLongDeadline, false));
  for (int i = 0; i < 16; ++i) {
    const ParticipantId fake = participant(static_cast<std::uint8_t>(0x80 + i));
    w.session.on_status(0, fake, status(0, AgentState::Ready, {}, 1000u + static_cast<std::uint32_t>(i)));
  }
  w.join(0);  // matched both ways, with a valid proof even
  EXPECT_EQ(w.session.agent_of("R0"), agent(0))
      << "16 status-only claimants filled the claim list (kMaxClaims) and the real agent's claim was dropped";
  w.join(1);
  w.join(2);
  EXPECT_TRUE(w.session.wait_for_agents(20ms).empty());
}

// Rule (with require_agent_proof off): the claim list is bounded, so a flood of status-only claims
// from fresh participants may push out the real agent's claim while its matches are still on
// their way. It is not locked out: an agent repeats Ready until its first observation
// (AgentSession, every 500 ms; see AgentSessionReady.RepeatedUntilTheFirstObservation), and a
// repeated claim from a participant matched both ways is pinned at once, whatever the flood.
TEST(WorldSessionClaims, AFloodOfUnmatchedClaimsCannotKeepOutTheRealAgentsRepeatedClaim) {
  World w(options(kLongDeadline, false));
  w.claim(0, agent(0));  // its matches are still on their way
  for (int i = 0; i < 40; ++i) {
    const ParticipantId fake = participant(static_cast<std::uint8_t>(0x80 + i));
    w.session.on_status(0, fake, status(0, AgentState::Ready, {}, 1000u + static_cast<std::uint32_t>(i)));
  }
  w.match(0, agent(0));
  w.claim(0, agent(0));  // the agent's next Ready
  EXPECT_EQ(w.session.agent_of("R0"), agent(0)) << "a repeated claim, matched both ways, was not pinned";
}

// =============================================================================================
// Freshness (issue 20): one secret, two runs. What the agent of R0 said to run A's world, replayed
// in run B by a participant that took the agent's GUID prefix, makes no claim in B, because B's
// world drew another nonce; under the scheme before issue 20 (a proof over role, participant and
// robot only) the recorded proof was the one B expected, so this test fails on that scheme.
TEST(WorldSessionFreshness, AClaimRecordedInAnotherRunOfTheSecretIsNoClaim) {
  const std::vector<std::uint8_t> run_a(kNonceBytes, 0x11), run_b(kNonceBytes, 0x22);
  // Run A: the real agent's claim, as recorded off the wire.
  const wire::Status recorded =
      status(0, AgentState::Ready, agent_proof(agent(0), 0, kSecret, run_a), pid_of(0), run_a);
  {
    WorldSessionOptions a = options();
    a.nonce = run_a;
    World w(a);
    w.match(0, agent(0));
    w.session.on_status(0, agent(0), recorded);
    ASSERT_EQ(w.session.agent_of("R0"), agent(0)) << "the recorded claim is valid in its own run";
  }
  // Run B, same secret: the replayer (GUID prefix chosen equal to the agent's of run A).
  WorldSessionOptions b = options();
  b.nonce = run_b;
  World w(b);
  w.match(0, agent(0));
  w.session.on_status(0, agent(0), recorded);
  EXPECT_FALSE(w.session.agent_of("R0")) << "a claim recorded in run A pinned the replayer in run B";
  // It is sent B's hello instead (what a real agent answers), over B's nonce.
  const auto hellos = w.wire.hellos();
  ASSERT_FALSE(hellos.empty());
  EXPECT_EQ(hellos.back().sample.nonce, run_b);
  EXPECT_TRUE(run_proof_holds(hellos.back().sample.proof, kSecret, ProofRole::Hello, kWorld, 0, run_b));
  // Answering B's nonce needs the secret: the agent that knows it is pinned.
  w.session.on_status(0, agent(0), status(0, AgentState::Ready, agent_proof(agent(0), 0, kSecret, run_b), pid_of(0), run_b));
  EXPECT_EQ(w.session.agent_of("R0"), agent(0));
}

// Rule: hellos to one robot's topic are rate-limited, so a status flood is not turned into an
// observation flood; a claim answering the world's nonce still gets through at once.
TEST(WorldSessionFreshness, AStatusFloodCostsOneHelloPerGap) {
  World w(options());
  w.match(0, kImpostor);
  for (int i = 0; i < 1000; ++i) {
    w.session.on_status(0, kImpostor, status(0, AgentState::Ready, agent_proof(kImpostor, 0, kSecret, {}), 666, {}));
  }
  EXPECT_LE(w.wire.hellos().size(), 5u);
  w.join(0);
  EXPECT_EQ(w.session.agent_of("R0"), agent(0));
}

}  // namespace
}  // namespace mitl::protocol
