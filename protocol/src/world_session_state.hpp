#pragma once
/// \file world_session_state.hpp
/// WorldSession's state, private to protocol/src: shared by world_session.cpp (rounds, the
/// drive, the end) and world_claims.cpp (whom to follow: claims, proofs, pinning, hellos).
#include <algorithm>
#include <limits>
#include <thread>

#include "mitl/base/error.hpp"
#include "mitl/protocol/convert.hpp"
#include "mitl/protocol/log.hpp"
#include "mitl/protocol/matched_peers.hpp"
#include "mitl/protocol/run_proof.hpp"
#include "mitl/protocol/world_session.hpp"

namespace mitl::protocol {
using Clock = std::chrono::steady_clock;

namespace world_detail {

/// Claimants remembered per robot before one is pinned: bounds what a flood of forged statuses
/// from fresh participants can make the world store.
constexpr std::size_t kMaxClaims = 16;
/// Hellos to one robot's topic at most this often: a status flood costs one hello per gap,
/// and every hello serves whichever agent of the robot is waiting for one.
constexpr std::chrono::milliseconds kHelloGap{20};
/// While a robot has no live agent, its hello is repeated this often.
constexpr std::chrono::milliseconds kHelloRepeat{100};
/// How long a round waits for a robot's decision before it publishes the robot's observation
/// again (resend_due()).
constexpr std::chrono::milliseconds kObservationRepeat{250};

inline std::string dec_topic(const std::string& robot) { return "mitl/dec/" + robot; }
inline std::string status_topic(const std::string& robot) { return "mitl/status/" + robot; }

inline std::uint32_t wire_tick(Tick tick) {
  return static_cast<std::uint32_t>(std::clamp<Tick>(tick, 0, std::numeric_limits<std::uint32_t>::max()));
}

/// Everything the world knows about one robot (guarded by State::mutex but for id and name).
/// A participant that claimed a robot: who, and what its status said.
struct Claim {
  ParticipantId peer;
  int pid = 0;
  VendorCode vendor = VendorCode::Unknown;
  std::vector<std::uint8_t> nonce;  ///< the claimant's own (Status::nonce)
};

struct RobotSlot {
  std::uint16_t id = 0;
  std::string name;
  MatchedPeers dec_writers;  ///< remote writers on its decision topic, anyone's
  MatchedPeers obs_readers;  ///< remote readers of its observation topic, anyone's
  /// Participants whose status claimed to be this robot's agent (Ready or Running), in order of
  /// arrival, with the pid they gave.
  std::vector<Claim> claims;
  /// The participant followed as this robot's agent: the first claimant that also has a decision
  /// writer and an observation reader matched. Decisions from anyone else are rejected.
  std::optional<ParticipantId> agent;
  std::optional<int> pid;
  VendorCode vendor = VendorCode::Unknown;
  std::optional<Decision> decision;  ///< the valid decision of the open round, if any
  /// The pinned agent's nonce, and the proof over it that every observation to it carries
  /// (WorldSession::State::proof_of(); empty until computed for the agent pinned now).
  std::vector<std::uint8_t> agent_nonce;
  std::vector<std::uint8_t> world_proof;
  std::vector<std::uint8_t> hello_proof;  ///< of this world's hello to the robot's topic
  std::chrono::steady_clock::time_point last_hello{};  ///< when the last hello went out
  bool dropped = false;
  /// When its last observation was published (lookahead: a quiet robot may not get one for long).
  std::chrono::steady_clock::time_point last_sent = std::chrono::steady_clock::now();
  /// Its agent said it is exiting (a status from the pinned participant): it has seen the end.
  bool exited = false;
  /// When a sample from anyone but its pinned agent last came on its decision topic. Set by
  /// hears_decision(), which is a query for the adapters and therefore const: bookkeeping only.
  mutable std::chrono::steady_clock::time_point foreign_at{};

  // Rejoin (WorldSessionOptions::rejoin_window > 0).
  static constexpr std::size_t kNotCatchingUp = static_cast<std::size_t>(-1);
  /// Every observation its agents answered, with the answer, in order: what a replacement is
  /// caught up with.
  std::vector<std::pair<wire::Observation, Decision>> history;
  /// The open round's observation to it (sent, or held back while a replacement catches up).
  std::optional<wire::Observation> pending;
  /// Until when the open round waits for it (set when it first holds the round up).
  std::optional<Clock::time_point> rejoin_until;
  /// While a replacement catches up: the index in `history` of the observation it was sent.
  std::size_t catching_up = kNotCatchingUp;
  Clock::time_point pinned_at{};
  /// Agents it had: never pinned again.
  std::vector<ParticipantId> retired;

  [[nodiscard]] bool ready() const { return agent.has_value(); }
  /// Its agent was there and is no more: its decision writer left or lost liveliness.
  [[nodiscard]] bool lost() const { return agent && dec_writers.gone(*agent); }
  [[nodiscard]] bool catching() const { return catching_up != kNotCatchingUp; }
  /// Pins the agent once a claimant is matched in both directions (claims and matches arrive in
  /// any order). With `rejoin`, a lost agent gives way to another claimant the same way (never
  /// to one it had before). Returns true when it pinned such a replacement: it must be caught up.
  bool try_pin(bool rejoin) {
    const bool replacing = agent.has_value();
    if (replacing && !(rejoin && !dropped && lost())) return false;
    for (const Claim& c : claims) {
      if (agent && c.peer == *agent) continue;
      if (std::find(retired.begin(), retired.end(), c.peer) != retired.end()) continue;
      if (dec_writers.has(c.peer) && obs_readers.has(c.peer)) {
        if (replacing) retired.push_back(*agent);
        agent = c.peer;
        pid = c.pid;
        vendor = c.vendor;
        agent_nonce = c.nonce;
        world_proof.clear();
        if (replacing) {
          catching_up = 0;
          decision.reset();
          pinned_at = Clock::now();
        }
        return replacing;
      }
    }
    return false;
  }
};

/// `o` with its secret: the one given, or a fresh one when no agent needs to know it.
inline WorldSessionOptions with_secret(WorldSessionOptions o) {
  if (!o.secret) {
    if (o.require_agent_proof) throw InvalidArgument("world session: agents must prove a secret, but none was given");
    o.secret = RunSecret::generate();
  }
  return o;
}

}  // namespace world_detail
using namespace world_detail;  // NOLINT: this header is private to the two files of WorldSession

struct WorldSession::State {
  State(WorldSessionOptions o, WorldWire& w)
      : options(with_secret(std::move(o))), roster(options.roster), wire(w), tag(protocol::run_tag(*options.secret)) {
    if (options.grid.rows <= 0 || options.grid.cols <= 0) throw InvalidArgument("world session: grid must be at least 1x1");
    if (options.tick_deadline.count() <= 0) throw InvalidArgument("world session: tick deadline must be positive");
    slots.resize(roster.size());
    for (std::size_t i = 0; i < roster.size(); ++i) {
      slots[i].id = static_cast<std::uint16_t>(i);
      slots[i].name = roster.names()[i];
      slots[i].hello_proof = run_proof(*options.secret, ProofRole::Hello, options.self, slots[i].id, nonce);
    }
  }

  /// The proof every observation to `s` carries: over its pinned agent's nonce, so that no
  /// observation recorded in another run, or sent to an earlier agent of the robot, proves
  /// anything to this one. Needs `mutex` (or the round's own thread before agents run).
  const std::vector<std::uint8_t>& proof_of(RobotSlot& s) {
    if (s.world_proof.empty() && s.agent) {
      s.world_proof = run_proof(*options.secret, ProofRole::World, options.self, s.id, s.agent_nonce);
    }
    return s.world_proof;
  }

  /// Whether `s` takes a new agent now: none pinned yet, or (rejoin) the pinned one is gone.
  [[nodiscard]] bool open(const RobotSlot& s) const { return !s.agent || (rejoin() && !s.dropped && s.lost()); }

  /// This world's hello to `s`'s topic if the slot is open and none went out in the last
  /// kHelloGap (a flood of statuses must not turn into a flood of hellos). Needs `mutex`.
  std::optional<wire::Observation> hello_for(RobotSlot& s) {
    const auto now = Clock::now();
    if (!open(s) || now < s.last_hello + kHelloGap) return std::nullopt;
    s.last_hello = now;
    wire::Observation w;
    w.robot = s.id;
    w.tick = wire_tick(current_tick < 0 ? 0 : current_tick);
    w.status = static_cast<std::uint8_t>(ObservationStatus::Hello);
    w.run_id = tag;
    w.proof = s.hello_proof;
    w.nonce = nonce;
    return w;
  }

  /// Publishes `hello` (from hello_for()), if any. Not with `mutex` held. One that could not be
  /// written (the robot's writer does not exist yet) does not count against the rate limit.
  void send_hello(RobotSlot& s, const std::optional<wire::Observation>& hello) {
    if (!hello || wire.write_observation(s.id, *hello)) return;
    std::lock_guard lock(mutex);
    s.last_hello = {};
  }

  /// Whether some slot waits for an agent (hellos are then repeated, kHelloRepeat). Needs `mutex`.
  [[nodiscard]] bool any_open() const {
    return std::any_of(slots.begin(), slots.end(), [&](const RobotSlot& s) { return !s.dropped && open(s); });
  }

  /// `deadline`, or sooner when a hello is due again. Needs `mutex`.
  [[nodiscard]] Clock::time_point wake_by(Clock::time_point deadline) const {
    if (any_open()) deadline = std::min(deadline, Clock::now() + kHelloRepeat);
    if (round_open) deadline = std::min(deadline, Clock::now() + kObservationRepeat);
    return deadline;
  }

  /// Publishes again the open round's observation to every robot it still waits for whose
  /// last observation is kObservationRepeat old; the agent answers a repeat of the tick it
  /// answered by publishing its decision again (AgentSession). Why: a decision can be lost
  /// without the agent's writer knowing. Under a flood of its decision topic on a starved
  /// machine (issue 20, session 13: 6 of 10 runs), R1's decision never reached the world even
  /// after the flood had ended; a world that asks again gets it. Needs `mutex`; unlocks to write.
  void resend_due(std::unique_lock<std::mutex>& lock) {
    if (!round_open) return;
    const auto now = Clock::now();
    std::vector<std::pair<std::uint16_t, wire::Observation>> due;
    for (const std::size_t i : expected) {
      RobotSlot& s = slots[i];
      if (s.decision || s.dropped || s.lost() || s.catching() || !s.pending || now - s.last_sent < kObservationRepeat) continue;
      s.last_sent = now;
      due.emplace_back(s.id, *s.pending);
    }
    if (due.empty()) return;
    lock.unlock();
    for (const auto& [id, sample] : due) (void)wire.write_observation(id, sample);
    lock.lock();
  }

  /// Sends the hellos due to open slots: an agent may have missed the one its status earned
  /// (statuses are latched, so it need not send another). Unlocks `lock` while writing.
  void send_due_hellos(std::unique_lock<std::mutex>& lock) {
    std::vector<std::pair<RobotSlot*, wire::Observation>> due;
    for (RobotSlot& s : slots) {
      if (s.dropped) continue;
      if (auto h = hello_for(s)) due.emplace_back(&s, std::move(*h));
    }
    if (due.empty()) return;
    lock.unlock();
    for (auto& [s, h] : due) send_hello(*s, h);
    lock.lock();
  }

  /// The slot of wire id `robot`; nullptr (never expected from an adapter) when out of range.
  RobotSlot* slot(std::uint16_t robot) { return robot < slots.size() ? &slots[robot] : nullptr; }

  [[nodiscard]] bool rejoin() const { return options.rejoin_window.count() > 0; }

  /// Whether `writer`'s decisions for `s` can count: not once `s` was dropped (it was told it
  /// is out; whatever it still sends is moot), and only from its pinned agent (logged,
  /// rate-limited). Needs `mutex`.
  [[nodiscard]] bool hears_decision(const RobotSlot& s, const ParticipantId& writer) const {
    if (s.dropped) return false;
    if (!s.agent || writer != *s.agent) {
      s.foreign_at = Clock::now();
      log_limited("decision-foreign-" + s.name, "rejected decision on " + dec_topic(s.name) + " from participant " +
                                                    writer.hex() + ", which is not " + s.name + "'s agent");
      return false;
    }
    return true;
  }

  /// Every robot the open round waits for has a decision, was dropped, or is lost (with rejoin:
  /// lost and past its rejoin window). Needs `mutex`.
  [[nodiscard]] bool round_complete() const {
    if (!round_open) return false;
    const auto now = Clock::now();
    for (const std::size_t i : expected) {
      const RobotSlot& s = slots[i];
      if (s.decision || s.dropped) continue;
      if (!s.lost()) return false;
      if (rejoin() && (!s.rejoin_until || now < *s.rejoin_until)) return false;
    }
    return true;
  }

  /// With rejoin, at the round's deadline: every robot it still waits for gets its window (once
  /// per round), and the deadline moves to the end of the latest. Needs `mutex`.
  void extend_for_rejoins(Clock::time_point now) {
    if (!rejoin() || !round_open || now < round_deadline) return;
    for (const std::size_t i : expected) {
      RobotSlot& s = slots[i];
      if (s.decision || s.dropped || s.rejoin_until) continue;
      s.rejoin_until = now + options.rejoin_window;
      round_deadline = std::max(round_deadline, *s.rejoin_until);
      log_line("waiting up to " + std::to_string(options.rejoin_window.count()) + " ms for " + s.name + " to rejoin at tick " +
               std::to_string(current_tick));
    }
  }

  /// At the round's deadline: the deadline counts no time in which others flood a robot's
  /// decision topic. A flood fills the world's reader of that topic (KEEP_ALL, bounded by
  /// wire_limits.hpp) faster than it is taken on a starved machine, and the robot's own
  /// reliable writer then waits for room: its decision is late through no fault of its own.
  /// Each robot still awaited that was flooded during the round gets tick_deadline from the
  /// latest foreign sample, up to kFloodHold deadlines per round in all, so a flood that never
  /// stops slows the run but cannot stop it. Needs `mutex`.
  static constexpr int kFloodHold = 5;
  void extend_for_floods(Clock::time_point now) {
    if (!round_open || now < round_deadline) return;
    const Clock::time_point cap = round_opened + kFloodHold * options.tick_deadline;
    for (const std::size_t i : expected) {
      const RobotSlot& s = slots[i];
      if (s.decision || s.dropped || s.lost() || s.foreign_at < round_opened) continue;
      const Clock::time_point until = std::min(cap, s.foreign_at + options.tick_deadline);
      if (until <= round_deadline) continue;
      round_deadline = until;
      log_limited("flood-wait-" + s.name, "waiting longer for " + s.name + "'s decision at tick " +
                                              std::to_string(current_tick) + ": others write on " + dec_topic(s.name) +
                                              " (the deadline counts from their last sample, up to " +
                                              std::to_string(kFloodHold * options.tick_deadline.count()) + " ms a round)");
    }
  }

  /// The next observation a replacement catching up must be sent: its predecessor's next one,
  /// or, once through them, the open round's (the catch-up is then over and recorded). Needs
  /// `mutex`; the caller writes it after unlocking.
  std::optional<wire::Observation> catch_up_next(RobotSlot& s) {
    if (!s.catching()) return std::nullopt;
    if (s.catching_up < s.history.size()) {
      wire::Observation o = s.history[s.catching_up].first;
      o.proof = proof_of(s);  // recorded with the proof for the agent it went to then
      return o;
    }
    const std::size_t steps = s.history.size();
    s.catching_up = RobotSlot::kNotCatchingUp;
    Rejoin r;
    r.robot = s.name;
    r.tick = current_tick;
    r.steps = steps;
    r.catch_up_ms = std::chrono::duration<double, std::milli>(Clock::now() - s.pinned_at).count();
    r.pid = s.pid.value_or(0);
    rejoins.push_back(r);
    log_line(s.name + " rejoined: a new agent (pid " + std::to_string(r.pid) + ") caught up with " + std::to_string(steps) +
             " observations in " + std::to_string(static_cast<long>(r.catch_up_ms)) + " ms");
    const bool waited = round_open && std::find(expected.begin(), expected.end(), s.id) != expected.end();
    if (!waited || s.decision || !s.pending) return std::nullopt;
    // It answers the open round now: give it a deadline of its own from here.
    round_deadline = std::max(round_deadline, Clock::now() + options.tick_deadline);
    return s.pending;
  }

  /// Opens the round of `tick` and publishes its observations. Everything is validated and
  /// converted before anything is published: misuse must not leave half a round on the wire.
  void open_round(Tick tick, const std::map<std::string, Observation>& observations) {
    std::vector<std::pair<std::uint16_t, wire::Observation>> out;
    {
      std::lock_guard lock(mutex);
      for (const auto& [name, obs] : observations) {
        const std::uint16_t id = roster.require_id(name);
        if (obs.tick != tick) {
          throw InvalidArgument("observation of " + name + " is for tick " + std::to_string(obs.tick) +
                                ", the round is " + std::to_string(tick));
        }
        if (slots[id].dropped) continue;
        out.emplace_back(id, convert(obs, Outbound{roster, id, tag}));
        out.back().second.proof = proof_of(slots[id]);
        slots[id].last_sent = Clock::now();
      }
      current_tick = tick;
      round_open = true;
      expected.clear();
      for (const auto& [id, sample] : out) expected.push_back(id);
      for (RobotSlot& s : slots) {
        s.decision.reset();
        s.rejoin_until.reset();
      }
      // Kept for resend_due() and, with rejoin, for a replacement's catch-up.
      for (const auto& [id, sample] : out) slots[id].pending = sample;
      if (rejoin()) {
        // A replacement still catching up gets the round's observation after its catch-up.
        std::erase_if(out, [&](const auto& o) { return slots[o.first].catching(); });
      }
      round_opened = Clock::now();
      round_deadline = round_opened + options.tick_deadline;
    }
    // Written outside the lock: a write may deliver synchronously to a reader in this process,
    // whose callback takes the lock.
    for (const auto& [id, sample] : out) {
      if (!wire.write_observation(id, sample)) {
        log_line("could not publish the observation of " + slots[id].name + " for tick " + std::to_string(tick));
      }
    }
  }

  /// Closes the open round: takes its decisions and drops every robot it waited for in vain.
  /// With `lock` (on `mutex`) held; released on return.
  std::map<std::string, Decision> close_round(std::unique_lock<std::mutex>& lock) {
    std::map<std::string, Decision> result;
    std::vector<std::uint16_t> newly_dropped;
    for (const std::size_t i : expected) {
      RobotSlot& s = slots[i];
      if (s.decision) {
        result.emplace(s.name, std::move(*s.decision));
        s.decision.reset();
        continue;
      }
      if (s.dropped) continue;  // a replacement that diverged: dropped and told already
      s.dropped = true;
      s.catching_up = RobotSlot::kNotCatchingUp;
      newly_dropped.push_back(s.id);
      log_line("dropped " + s.name + " at tick " + std::to_string(current_tick) +
               (s.lost() ? ": its decision writer is gone or lost liveliness"
                         : ": no valid decision within " + std::to_string(options.tick_deadline.count()) + " ms"));
    }
    round_open = false;
    expected.clear();
    const Tick tick = current_tick;
    lock.unlock();
    for (std::uint16_t id : newly_dropped) send_status(id, tick, ObservationStatus::Dropped);
    return result;
  }

  /// Under drive(): closes the round of `tick` if it is still open, hands its decisions to the
  /// installed Advance and opens the round that returns. Whoever gets here first for a tick
  /// (the thread that took the last decision, or the driver at the deadline or on a lost agent)
  /// does it; step_mutex keeps the world's steps one at a time and in order.
  void advance_from(Tick tick) {
    {
      // A wire that delivers synchronously can hand us the round's last decision from inside
      // open_round(), on the thread that holds step_mutex: note it and let that thread close
      // the round once open_round() returned, instead of locking step_mutex twice.
      std::lock_guard lock(mutex);
      if (step_owner == std::this_thread::get_id()) {
        deferred_close = tick;
        return;
      }
    }
    std::lock_guard serving(step_mutex);
    const StepOwner owner(*this);
    for (;;) {
      std::unique_lock lock(mutex);
      if (!advance || drive_done || !round_open || current_tick != tick) return;
      const AgentBus::Advance& step = *advance;
      std::map<std::string, Decision> decisions = close_round(lock);
      try {
        std::optional<AgentBus::Round> next = step(decisions);
        if (next) {
          open_round(next->tick, next->observations);
          lock.lock();
          if (!deferred_close) return;
          tick = *std::exchange(deferred_close, std::nullopt);  // completed while it opened
          continue;
        }
        lock.lock();
      } catch (...) {
        if (!lock.owns_lock()) lock.lock();
        drive_failure = std::current_exception();
      }
      drive_done = true;
      cv.notify_all();
      return;
    }
  }

  /// Marks the calling thread as the one holding step_mutex for as long as it lives.
  class StepOwner {
   public:
    explicit StepOwner(State& s) : s_(s) {
      std::lock_guard lock(s_.mutex);
      s_.step_owner = std::this_thread::get_id();
    }
    ~StepOwner() {
      std::lock_guard lock(s_.mutex);
      s_.step_owner = std::thread::id{};
    }
    StepOwner(const StepOwner&) = delete;
    StepOwner& operator=(const StepOwner&) = delete;

   private:
    State& s_;
  };

  /// Publishes a catch-up observation for a replacement agent, if there is one (catch_up_next()).
  /// Not with `mutex` held.
  void send_catch_up(const RobotSlot& s, const std::optional<wire::Observation>& o) {
    if (o && !wire.write_observation(s.id, *o)) log_line("could not publish a catch-up observation of " + s.name);
  }

  /// Writes a status-only observation (ended/dropped) to one robot; best effort.
  void send_status(std::uint16_t id, Tick tick, ObservationStatus status) {
    wire::Observation w;
    w.robot = id;
    w.tick = wire_tick(tick);
    w.status = static_cast<std::uint8_t>(status);
    w.run_id = tag;
    w.proof = proof_of(slots[id]);
    if (!wire.write_observation(id, w)) {
      log_line("could not tell " + slots[id].name + " its status " + std::to_string(static_cast<int>(status)));
    }
  }

  void send_control(ControlCommand command, Tick tick) {
    wire::Control c;
    c.command = static_cast<std::uint8_t>(command);
    c.tick = wire_tick(tick);
    c.run_id = tag;
    if (!wire.write_control(c)) log_line("could not write control");
  }

  WorldSessionOptions options;
  Roster roster;
  WorldWire& wire;
  std::uint64_t tag;  ///< the run's tag on the wire; options.secret is its secret
  /// Drawn once per world process: an agent's claim must answer it (Status::answers), so no
  /// status recorded in another run, or sent to another world of this run, makes a claim here.
  const std::vector<std::uint8_t> nonce = options.nonce.empty() ? fresh_nonce() : options.nonce;
  std::vector<RobotSlot> slots;

  mutable std::mutex mutex;
  std::condition_variable cv;
  // The open round, guarded by mutex.
  bool round_open = false;
  Tick current_tick = -1;
  std::vector<std::size_t> expected;   ///< slots the open round waits for
  Clock::time_point round_deadline{};  ///< when the open round gives up on missing decisions
  Clock::time_point round_opened{};    ///< when the open round was opened
  // drive(), guarded by mutex.
  const AgentBus::Advance* advance = nullptr;  ///< installed while drive() runs
  bool drive_done = false;                     ///< advance returned nullopt or threw
  std::exception_ptr drive_failure;            ///< what advance (or opening its round) threw
  std::mutex step_mutex;                       ///< held while a round is closed and the next opened; before `mutex`
  std::thread::id step_owner;                  ///< the thread holding step_mutex (guarded by mutex)
  std::optional<Tick> deferred_close;          ///< a round completed on step_owner's own thread
  std::vector<Rejoin> rejoins;                 ///< guarded by mutex
  // driver thread only
  bool started = false;
  bool finished = false;
};

}  // namespace mitl::protocol
