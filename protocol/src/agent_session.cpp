#include "mitl/protocol/agent_session.hpp"

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <vector>

#include "mitl/base/error.hpp"
#include "mitl/protocol/convert.hpp"
#include "mitl/protocol/log.hpp"
#include "mitl/protocol/matched_peers.hpp"
#include "mitl/protocol/roster.hpp"
#include "mitl/protocol/run_proof.hpp"

namespace mitl::protocol {
using Clock = std::chrono::steady_clock;

namespace {
/// How often Ready is published again while no observation has come: the world keeps a bounded
/// list of claimants, and a flood of forged claims may push ours out before our endpoints are
/// matched on its side; a repeated claim gets us back in (the status topic keeps only the last
/// sample, so this costs one small sample per period during start-up only).
constexpr std::chrono::milliseconds kReadyRepeat{500};
}  // namespace

struct AgentSession::State {
  State(AgentSessionOptions o, AgentWire& w)
      : options(std::move(o)), roster(options.roster), wire(w), id(roster.require_id(options.robot)),
        obs_topic("mitl/obs/" + options.robot),
        run(options.secret ? std::optional<std::uint64_t>(protocol::run_tag(*options.secret)) : std::nullopt) {
    if (options.grid.rows <= 0 || options.grid.cols <= 0) throw InvalidArgument("agent session: grid must be at least 1x1");
    if (options.secret) proof = run_proof(*options.secret, ProofRole::Agent, options.self, id, joined(nonce, answers));
  }

  /// `state` is remembered as the one to publish again on a hello, except Flooded (a notice,
  /// not a state).
  void write_status(AgentState state, Tick tick) {
    wire::Status s;
    s.robot = id;
    s.pid = static_cast<std::uint32_t>(std::max(options.pid, 0));
    s.state = static_cast<std::uint8_t>(state);
    s.tick = static_cast<std::uint32_t>(std::clamp<Tick>(tick, 0, std::numeric_limits<std::uint32_t>::max()));
    s.vendor = static_cast<std::uint8_t>(options.vendor);
    s.nonce = nonce;
    {
      std::lock_guard lock(proof_mutex);
      s.proof = proof;  // vouches for us to the world; empty when we were not told the run
      s.answers = answers;
      if (state != AgentState::Flooded) {
        last_state = state;
        last_tick = tick;
      } else {
        s.tick = static_cast<std::uint32_t>(std::clamp<Tick>(last_tick, 0, std::numeric_limits<std::uint32_t>::max()));
      }
    }
    if (!wire.write_status(s)) log_line("could not publish the status of " + options.robot);
  }

  /// A hello (ObservationStatus::Hello) from participant `writer`: if it proves the run's
  /// secret and we are not following a live world (or, with world restarts, it comes from
  /// another participant than the one we follow), answer its nonce. Needs `mutex`; returns
  /// whether the status must be published again (by the caller, without `mutex`).
  bool hello(const ParticipantId& writer, const wire::Observation& sample) {
    if (sample.robot != id || sample.nonce.size() != kNonceBytes || sample.run_id != (run ? *run : sample.run_id)) {
      log_limited("hello-invalid", "rejected hello on " + obs_topic + " from participant " + writer.hex() +
                                       ": robot id " + std::to_string(sample.robot) + ", nonce of " +
                                       std::to_string(sample.nonce.size()) + " bytes");
      return false;
    }
    if (options.secret && !run_proof_holds(sample.proof, *options.secret, ProofRole::Hello, writer, id, sample.nonce)) {
      log_limited("hello-proof", "rejected hello on " + obs_topic + " from participant " + writer.hex() +
                                     ": it does not prove it is this run's world");
      return false;
    }
    const bool following = world && !world_lost();
    if (following && !(options.world_timeout.count() > 0 && writer != *world)) return false;  // nothing to answer
    std::lock_guard lock(proof_mutex);
    if (sample.nonce == answers) return false;
    answers = sample.nonce;
    if (options.secret) proof = run_proof(*options.secret, ProofRole::Agent, options.self, id, joined(nonce, answers));
    return true;
  }

  /// A world followed before: never heard again. Needs `mutex`.
  [[nodiscard]] bool old_world(const ParticipantId& writer) const {
    return std::find(old_worlds.begin(), old_worlds.end(), writer) != old_worlds.end();
  }

  /// Whether an observation from `writer` can count, from the writer alone (see
  /// AgentSession::hears_observation; hellos and successors are judged by their content).
  /// Logs the rejection. Needs `mutex`.
  [[nodiscard]] bool hears_observation(const ParticipantId& writer) const {
    if (!world || writer == *world || world_lost() || options.world_timeout.count() > 0) return true;
    log_limited("obs-foreign", "rejected observation on " + obs_topic + " from participant " + writer.hex() +
                                   ", which is not the world");
    return false;
  }

  /// After a foreign sample on our observation topic: whether to tell the world now (a
  /// Flooded status at most every kFloodNoticeMs, only while we follow a world). Needs `mutex`.
  bool flood_notice_due() {
    if (!world || world_lost()) return false;
    const auto now = Clock::now();
    if (now - last_flood_notice < std::chrono::milliseconds(kFloodNoticeMs)) return false;
    last_flood_notice = now;
    return true;
  }
  Clock::time_point last_flood_notice{};

  /// Whether control from `writer` can count: only from the world followed. Logged like every
  /// other rejection (rate-limited): a forged End is an attack to notice. `command` names the
  /// sample in the log when it was decoded. Needs `mutex`.
  [[nodiscard]] bool hears_control(const ParticipantId& writer, std::optional<std::uint8_t> command) const {
    if (world && writer == *world) return true;
    log_limited("control-foreign", "ignored control" + (command ? " " + std::to_string(*command) : std::string()) +
                                       " on mitl/control from participant " + writer.hex() + ": not the world followed");
    return false;
  }

  /// The world was there and is no more (clean exit: unmatched; kill -9: liveliness lost).
  /// Only the world we follow counts: before its first observation nobody does (a writer that
  /// came and went may have been anyone's), and the startup timeout bounds the wait.
  /// A world whose first sample was taken before its writer's match was reported (the two come
  /// from different middleware threads) has not gone: it must have been seen matched first.
  [[nodiscard]] bool world_lost() const { return world && world_seen_matched && obs_writers.gone(*world); }

  /// With world_timeout: waiting for a new world since then.
  std::optional<Clock::time_point> world_gone_at;
  /// Worlds followed before, never followed again.
  std::vector<ParticipantId> old_worlds;
  /// Every observation served and the decision published for it, by tick: what a resumed world
  /// asking a round again is answered from.
  std::map<Tick, std::pair<Observation, std::optional<wire::Decision>>> answered;
  /// The last decision published: what a repeat of its tick's observation is answered with.
  std::optional<wire::Decision> last_published;

  /// Both directions of every topic of ours are matched: the world's first round can reach us
  /// and our answer can reach it. Needs `mutex`.
  [[nodiscard]] bool matched_both_ways() const {
    return obs_writers.count() > 0 && dec_readers.count() > 0 && control_writers.count() > 0;
  }

  /// Whether a waiting driver has something to do besides taking observations. Needs `mutex`.
  [[nodiscard]] bool must_wake() const {
    return pending_end != LinkEnd::None || world_lost() || (matched_both_ways() && !ready_sent && last_queued < 0) ||
           (world_gone_at && Clock::now() >= *world_gone_at + options.world_timeout);
  }

  /// Handles what must_wake() reported, with `lock` (on `mutex`) held: the end of the run for us
  /// (sets `end`, returns true) or the Ready handshake (returns false).
  bool settle(std::unique_lock<std::mutex>& lock) {
    if (pending_end != LinkEnd::None) {
      end = pending_end;
      return true;
    }
    if (world_lost()) {
      if (options.world_timeout.count() <= 0) {
        end = LinkEnd::WorldLost;
        log_line(options.robot + ": the world went away");
        return true;
      }
      // Wait for a new world (one resumed from the journal), and follow it if it proves itself.
      log_line(options.robot + ": the world went away; waiting up to " + std::to_string(options.world_timeout.count()) +
               " ms for a new one");
      old_worlds.push_back(*world);
      world.reset();
      world_seen_matched = false;
      world_gone_at = Clock::now();
    }
    if (world_gone_at && Clock::now() >= *world_gone_at + options.world_timeout) {
      end = LinkEnd::WorldLost;
      log_line(options.robot + ": no new world within " + std::to_string(options.world_timeout.count()) + " ms");
      return true;
    }
    const bool repeat = ready_sent && last_queued < 0 && Clock::now() >= ready_at + kReadyRepeat;
    // Once an observation came, the world has us: Ready would say nothing (and come after Running).
    if (matched_both_ways() && last_queued < 0 && (!ready_sent || repeat)) {
      ready_sent = true;
      ready_at = Clock::now();
      lock.unlock();
      write_status(AgentState::Ready, 0);
      lock.lock();
    }
    return false;
  }

  /// `deadline`, or earlier when Ready is due again. Needs `mutex`.
  [[nodiscard]] Clock::time_point wake_by(Clock::time_point deadline) const {
    if (world_gone_at) deadline = std::min(deadline, *world_gone_at + options.world_timeout);
    if (!ready_sent || last_queued >= 0) return deadline;
    return std::min(deadline, ready_at + kReadyRepeat);
  }

  void time_out(std::chrono::milliseconds waited) {
    end = LinkEnd::Timeout;
    log_line(options.robot + ": no observation within " + std::to_string(waited.count()) + " ms");
  }

  /// Runs the installed step on `o` and publishes its decision. Serialized by step_mutex, so a
  /// step never runs twice at once nor after serve() uninstalled it.
  void serve_one(const Observation& o) {
    std::lock_guard serving(step_mutex);
    const WorldLink::Step* s = nullptr;
    {
      std::lock_guard lock(mutex);
      if (pending_end != LinkEnd::None) return;
      s = step;
    }
    if (!s) return;
    try {
      publish((*s)(o));
    } catch (...) {
      std::lock_guard lock(mutex);
      failure = std::current_exception();
      pending_end = LinkEnd::Failed;
      cv.notify_all();
      return;
    }
    std::lock_guard lock(mutex);
    ++served;
  }

  /// Publishes `decision` (the answer to the observation of its tick) and, after the first one,
  /// status Running. Throws mitl::InvalidArgument when it does not fit the wire.
  void publish(const Decision& decision) {
    std::uint64_t run_id = 0;
    {
      std::lock_guard lock(mutex);
      run_id = *run;  // set: an observation was accepted, which needs a run
    }
    const wire::Decision sample = convert(decision, Outbound{roster, id, run_id});
    if (options.world_timeout.count() > 0) {
      std::lock_guard lock(mutex);
      auto it = answered.find(decision.tick);
      if (it != answered.end()) it->second.second = sample;
    }
    {
      std::lock_guard lock(mutex);
      last_published = sample;
    }
    if (!wire.write_decision(sample)) {
      log_line("could not publish the decision of " + options.robot + " for tick " + std::to_string(decision.tick));
    }
    last_returned = decision.tick;
    if (!running_sent) {
      running_sent = true;
      write_status(AgentState::Running, decision.tick);
    }
  }

  AgentSessionOptions options;
  Roster roster;
  AgentWire& wire;
  std::uint16_t id;
  std::string obs_topic;
  std::optional<std::uint64_t> run;  ///< the run's tag; guarded by mutex once events flow
  /// Drawn once per process: the world's observations prove the secret over it, so none
  /// recorded in another run (or sent to another agent) passes here.
  const std::vector<std::uint8_t> nonce = options.nonce.empty() ? fresh_nonce() : options.nonce;
  std::mutex proof_mutex;            ///< guards the four below; taken alone, or after `mutex`
  std::vector<std::uint8_t> answers; ///< the world nonce answered (from its hello); empty before
  std::vector<std::uint8_t> proof;   ///< over (nonce, answers), see run_proof.hpp
  AgentState last_state = AgentState::Starting;  ///< what write_status() published last
  Tick last_tick = 0;

  mutable std::mutex mutex;
  std::condition_variable cv;
  // guarded by mutex
  MatchedPeers obs_writers;      ///< remote writers of our observation topic, anyone's
  MatchedPeers dec_readers;      ///< remote readers of our decision topic
  MatchedPeers control_writers;  ///< remote writers of the control topic
  std::optional<ParticipantId> world;  ///< the world's participant, once it sent a valid observation
  bool world_seen_matched = false;     ///< some observation writer of `world` has been matched
  std::deque<Observation> queue;
  Tick last_queued = -1;
  LinkEnd pending_end = LinkEnd::None;
  Clock::time_point last_activity{};      ///< when the last valid observation arrived
  const WorldLink::Step* step = nullptr;  ///< installed by serve()
  std::int64_t served = 0;
  std::exception_ptr failure;  ///< what the step threw
  std::mutex step_mutex;       ///< held while a step runs; taken before `mutex`
  bool closed = false;
  // driver thread only (with serve(): the thread running the step, under step_mutex)
  LinkEnd end = LinkEnd::None;
  std::optional<Tick> last_returned;
  bool ready_sent = false;
  Clock::time_point ready_at{};  ///< when Ready was last published
  bool running_sent = false;
};

AgentSession::AgentSession(AgentSessionOptions options, AgentWire& wire)
    : state_(std::make_unique<State>(std::move(options), wire)) {}

AgentSession::~AgentSession() = default;

void AgentSession::start() { state_->write_status(AgentState::Starting, 0); }

void AgentSession::close() {
  State& m = *state_;
  {
    std::lock_guard lock(m.mutex);
    if (m.closed) return;
    m.closed = true;
  }
  m.write_status(AgentState::Exiting, m.last_returned.value_or(0));
}

// ---- events ----

void AgentSession::on_observation(const ParticipantId& writer, const wire::Observation& sample) {
  State& m = *state_;
  std::optional<Observation> to_serve;
  std::optional<wire::Decision> again;  // a resumed world's repeated round, answered as before
  {
    std::unique_lock lock(m.mutex);
    if (m.pending_end != LinkEnd::None) return;
    if (m.old_world(writer)) return;
    if (sample.status == static_cast<std::uint8_t>(ObservationStatus::Hello)) {
      if (!m.hello(writer, sample)) return;
      AgentState state = AgentState::Starting;
      Tick tick = 0;
      {
        std::lock_guard proof_lock(m.proof_mutex);
        state = m.last_state;
        tick = m.last_tick;
      }
      lock.unlock();
      m.write_status(state, tick);  // the same status, now answering this world's nonce
      return;
    }
    if (m.world && writer != *m.world) {
      // With world restarts, a participant that proves the run's secret as the world is its
      // successor (resumed from the journal once the old one died), even before this agent has
      // noticed the old one is gone (its lease may not have run out yet).
      const bool successor = m.options.world_timeout.count() > 0 && m.options.secret &&
                             run_proof_holds(sample.proof, *m.options.secret, ProofRole::World, writer, m.id, m.nonce);
      if (!successor) {
        log_limited("obs-foreign", "rejected observation on " + m.obs_topic + " from participant " + writer.hex() +
                                       ", which is not the world");
        const bool notice = m.flood_notice_due();
        lock.unlock();
        if (notice) m.write_status(AgentState::Flooded, 0);
        return;
      }
      log_line(m.options.robot + ": following a new world (participant " + writer.hex() + ")");
      m.old_worlds.push_back(*m.world);
      m.world.reset();
      m.world_seen_matched = false;
    }
    // A run tag is adopted only from an observation that passes validation: garbage that merely
    // names our robot must not decide which run we follow.
    const std::uint64_t expected_run = m.run ? *m.run : sample.run_id;
    if (sample.robot != m.id || sample.run_id != expected_run) {
      log_limited("obs-id", "rejected observation on " + m.obs_topic + ": robot id " + std::to_string(sample.robot) +
                                ", run " + std::to_string(sample.run_id));
      return;
    }
    // Told the secret, we follow only a world that proves it knows it; one check suffices,
    // afterwards only that participant is heard. This is what keeps a rogue that read the run
    // tag off the wire from winning the race to our first observation (or from ending our run
    // with a forged "ended" before it starts).
    if (!m.world && m.options.secret &&
        !run_proof_holds(sample.proof, *m.options.secret, ProofRole::World, writer, m.id, m.nonce)) {
      log_limited("obs-proof", "rejected observation on " + m.obs_topic + " from participant " + writer.hex() +
                                   ": it does not prove it is this run's world");
      return;
    }
    if (!m.run && sample.status != static_cast<std::uint8_t>(ObservationStatus::Running)) {
      log_limited("obs-status", "rejected observation on " + m.obs_topic + ": status " +
                                    std::to_string(sample.status) + " before any running observation");
      return;
    }
    if (sample.status == static_cast<std::uint8_t>(ObservationStatus::Ended)) {
      m.pending_end = LinkEnd::Ended;
    } else if (sample.status == static_cast<std::uint8_t>(ObservationStatus::Dropped)) {
      m.pending_end = LinkEnd::Dropped;
    } else if (static_cast<Tick>(sample.tick) <= m.last_queued) {
      // A world resumed from its predecessor's journal asks again the rounds the journal had not
      // kept: answer each with the decision given then, if it is the same observation.
      const auto known = m.answered.find(static_cast<Tick>(sample.tick));
      const bool resumed = m.options.world_timeout.count() > 0 && (!m.world || !m.old_worlds.empty());
      if (resumed && known != m.answered.end() && known->second.second) {
        auto o = convert(sample, Inbound{m.roster, m.options.grid, m.id, expected_run, TickRange::exactly(sample.tick)});
        if (o && o.value() == known->second.first) {
          m.world = writer;
          m.world_seen_matched = m.world_seen_matched || m.obs_writers.has(writer);
          m.world_gone_at.reset();
          m.last_activity = Clock::now();
          again = *known->second.second;
        } else {
          log_limited("obs-resumed", "rejected observation of " + m.options.robot + " for tick " + std::to_string(sample.tick) +
                                         ": not the one this agent answered then");
          return;
        }
      } else if (m.world && writer == *m.world && m.last_published && m.last_published->tick == sample.tick &&
                 static_cast<Tick>(sample.tick) == m.last_queued &&
                 convert(sample, Inbound{m.roster, m.options.grid, m.id, expected_run, TickRange::exactly(sample.tick)})) {
        // The world asks again for the tick we answered last (WorldSession::State::resend_due):
        // our decision did not reach it. The same decision again; the world keeps the first.
        again = *m.last_published;
      } else {
        log_limited("obs-stale", "ignored stale observation of " + m.options.robot + " for tick " +
                                     std::to_string(sample.tick) + " (have " + std::to_string(m.last_queued) + ")");
        return;
      }
    } else {
      // A run starts at tick 0 once every agent is ready, so the real world's first observation
      // is tick 0: a forged later tick cannot make us follow whoever sent it. convert() rejects
      // any status other than the three.
      const TickRange ticks =
          m.world || m.last_queued >= 0 ? TickRange{m.last_queued + 1, TickRange{}.max} : TickRange::exactly(0);
      auto o = convert(sample, Inbound{m.roster, m.options.grid, m.id, expected_run, ticks});
      if (!o) {
        log_limited("obs-invalid",
                    "rejected observation of " + m.options.robot + ": " + o.error().key + ": " + o.error().message);
        return;
      }
      m.run = expected_run;
      m.world = writer;  // from now on only this participant speaks for the world
      m.world_seen_matched = m.world_seen_matched || m.obs_writers.has(writer);
      m.world_gone_at.reset();
      if (m.options.world_timeout.count() > 0) m.answered[o->tick] = {o.value(), std::nullopt};
      // serve() waits with the startup deadline until the first observation: wake it once so
      // that it waits by the idle deadline from now on (later ones only move that deadline).
      if (m.last_queued < 0 && m.step) m.cv.notify_all();
      m.last_queued = o->tick;
      m.last_activity = Clock::now();
      if (m.step) {
        to_serve = std::move(o.value());
      } else {
        m.queue.push_back(std::move(o.value()));
      }
    }
    // serve() needs no wake-up per observation (it is not the one that answers).
    if (!to_serve) m.cv.notify_all();
  }
  if (again && !m.wire.write_decision(*again)) log_line("could not publish the decision of " + m.options.robot + " again");
  if (to_serve) m.serve_one(*to_serve);
}

bool AgentSession::hears_observation(const ParticipantId& writer) const {
  State& m = *state_;
  bool heard = false, notice = false;
  {
    std::lock_guard lock(m.mutex);
    heard = m.pending_end == LinkEnd::None && !m.old_world(writer) && m.hears_observation(writer);
    notice = !heard && m.pending_end == LinkEnd::None && m.flood_notice_due();
  }
  // Published without the lock, as every write (an in-process reader may call back into us).
  if (notice) m.write_status(AgentState::Flooded, 0);
  return heard;
}

bool AgentSession::hears_control(const ParticipantId& writer) const {
  State& m = *state_;
  std::lock_guard lock(m.mutex);
  return m.hears_control(writer, std::nullopt);
}

void AgentSession::on_control(const ParticipantId& writer, const wire::Control& sample) {
  State& m = *state_;
  std::lock_guard lock(m.mutex);
  // Only a validated observation makes a world and a run known; Control has nothing to
  // validate, so it is heeded only from that world, for that run.
  if (!m.hears_control(writer, sample.command)) return;
  if (!m.run || sample.run_id != *m.run) {
    log_limited("control-foreign", "ignored control " + std::to_string(sample.command) + " on mitl/control from participant " +
                                       writer.hex() + ": not this run's tag");
    return;
  }
  if (sample.command == static_cast<std::uint8_t>(ControlCommand::End) && m.pending_end == LinkEnd::None) {
    m.pending_end = LinkEnd::Ended;
    m.cv.notify_all();
  }
}

void AgentSession::on_observation_writer(const EndpointId& remote, int change) {
  std::lock_guard lock(state_->mutex);
  state_->obs_writers.matched(remote, change);
  if (state_->world && state_->obs_writers.has(*state_->world)) state_->world_seen_matched = true;
  state_->cv.notify_all();
}

void AgentSession::on_observation_writer_liveliness(const EndpointId& remote, int alive_change, int not_alive_change) {
  std::lock_guard lock(state_->mutex);
  state_->obs_writers.liveliness(remote, alive_change, not_alive_change);
  state_->cv.notify_all();
}

void AgentSession::on_decision_reader(const EndpointId& remote, int change) {
  std::lock_guard lock(state_->mutex);
  state_->dec_readers.matched(remote, change);
  state_->cv.notify_all();
}

void AgentSession::on_control_writer(const EndpointId& remote, int change) {
  std::lock_guard lock(state_->mutex);
  state_->control_writers.matched(remote, change);
  state_->cv.notify_all();
}

// ---- driver ----

std::optional<Observation> AgentSession::next() {
  State& m = *state_;
  if (m.end != LinkEnd::None) return std::nullopt;
  const auto wait = m.last_returned ? m.options.idle_timeout : m.options.startup_timeout;
  const auto deadline = Clock::now() + wait;
  std::unique_lock lock(m.mutex);
  for (;;) {
    const bool woke = m.cv.wait_until(lock, m.wake_by(deadline), [&] { return !m.queue.empty() || m.must_wake(); });
    if (!m.queue.empty()) {
      Observation o = std::move(m.queue.front());
      m.queue.pop_front();
      m.last_returned = o.tick;
      return o;
    }
    if (m.settle(lock)) return std::nullopt;
    if (!woke && Clock::now() >= deadline) {
      m.time_out(wait);
      return std::nullopt;
    }
  }
}

void AgentSession::reply(const Decision& decision) {
  State& m = *state_;
  if (!m.last_returned) throw InvalidState("AgentSession::reply before any observation");
  if (decision.tick != *m.last_returned) {
    throw InvalidArgument("decision for tick " + std::to_string(decision.tick) + ", the last observation was tick " +
                          std::to_string(*m.last_returned));
  }
  m.publish(decision);
}

std::int64_t AgentSession::serve(const Step& step) {
  State& m = *state_;
  if (m.end != LinkEnd::None) return 0;
  {
    // Install the step and serve what is queued, in order, before the event thread may serve
    // newer ticks: it waits on step_mutex.
    std::lock_guard serving(m.step_mutex);
    std::deque<Observation> backlog;
    {
      std::lock_guard lock(m.mutex);
      m.step = &step;
      backlog.swap(m.queue);
    }
    try {
      for (const Observation& o : backlog) {
        m.publish(step(o));
        std::lock_guard lock(m.mutex);
        ++m.served;
      }
    } catch (...) {
      // Like a failure on the event thread: the run ends for us, the step is uninstalled below
      // before the exception leaves, so it is never called after serve() returned.
      std::lock_guard lock(m.mutex);
      m.failure = std::current_exception();
      m.pending_end = LinkEnd::Failed;
    }
  }
  const auto begin = Clock::now();
  std::unique_lock lock(m.mutex);
  // No wake-up per observation: the deadline is recomputed from the last one when it passes.
  auto deadline = [&] {
    return m.last_queued >= 0 ? m.last_activity + m.options.idle_timeout : begin + m.options.startup_timeout;
  };
  for (;;) {
    const bool first_pending = m.last_queued < 0;
    const bool woke = m.cv.wait_until(
        lock, m.wake_by(deadline()), [&] { return m.must_wake() || (first_pending && m.last_queued >= 0); });
    if (m.settle(lock)) break;
    if (!woke && Clock::now() >= deadline()) {
      m.time_out(m.last_queued >= 0 ? m.options.idle_timeout : m.options.startup_timeout);
      break;
    }
  }
  lock.unlock();
  // Uninstall: once we hold step_mutex no step is running, and none starts afterwards.
  std::lock_guard serving(m.step_mutex);
  lock.lock();
  m.step = nullptr;
  const std::int64_t served = m.served;
  if (m.failure) {
    m.end = LinkEnd::Failed;
    std::rethrow_exception(m.failure);
  }
  return served;
}

LinkEnd AgentSession::end_reason() const { return state_->end; }

std::optional<std::uint64_t> AgentSession::run_tag() const {
  std::lock_guard lock(state_->mutex);
  return state_->run;
}

std::optional<ParticipantId> AgentSession::world() const {
  std::lock_guard lock(state_->mutex);
  return state_->world;
}

}  // namespace mitl::protocol
