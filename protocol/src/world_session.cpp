// WorldSession: the rounds, the drive of a whole run, rejoin catch-up and the end of the run.
// Whom to follow is world_claims.cpp's; the state both share is world_session_state.hpp.
#include "world_session_state.hpp"

namespace mitl::protocol {

WorldSession::WorldSession(WorldSessionOptions options, WorldWire& wire)
    : state_(std::make_unique<State>(std::move(options), wire)) {}

WorldSession::~WorldSession() = default;

// ---- events ----

bool WorldSession::hears_decision(std::uint16_t robot, const ParticipantId& writer) const {
  State& m = *state_;
  const RobotSlot* s = m.slot(robot);
  if (!s) return false;
  std::lock_guard lock(m.mutex);
  return m.hears_decision(*s, writer);
}

void WorldSession::on_decision(std::uint16_t robot, const ParticipantId& writer, const wire::Decision& sample) {
  State& m = *state_;
  RobotSlot* sp = m.slot(robot);
  if (!sp) return;
  RobotSlot& s = *sp;
  bool close = false;
  Tick tick = 0;
  std::optional<wire::Observation> next;  // a replacement's next catch-up observation
  bool tell_dropped = false;
  {
    std::lock_guard lock(m.mutex);
    if (!m.hears_decision(s, writer)) return;
    if (s.catching()) {
      // A replacement catching up answers its predecessor's observations, one at a time.
      const auto& [obs, want] = s.history[s.catching_up];
      if (sample.tick != obs.tick) {
        log_limited("decision-tick-" + s.name, "ignored decision of " + s.name + " for tick " + std::to_string(sample.tick) +
                                                   " while it catches up at tick " + std::to_string(obs.tick));
        return;
      }
      auto d = convert(sample, Inbound{m.roster, m.options.grid, s.id, m.tag, TickRange::exactly(obs.tick)});
      if (!d) {
        log_limited("decision-invalid-" + s.name,
                    "rejected decision of " + s.name + ": " + d.error().key + ": " + d.error().message);
        return;
      }
      if (d.value() != want) {
        s.dropped = true;
        s.catching_up = RobotSlot::kNotCatchingUp;
        tell_dropped = true;
        tick = m.current_tick;
        log_line("dropped " + s.name + ": its new agent decided otherwise at tick " + std::to_string(obs.tick) +
                 " than the one it replaces (not the same agent)");
      } else {
        ++s.catching_up;
        next = m.catch_up_next(s);
      }
      if (m.round_complete()) {
        if (m.advance) {
          close = true;
          tick = m.current_tick;
        } else {
          m.cv.notify_all();
        }
      }
    }
  }
  m.send_catch_up(s, next);
  if (tell_dropped) m.send_status(s.id, tick, ObservationStatus::Dropped);
  if (close) m.advance_from(tick);
  if (next || tell_dropped || close) return;
  {
    std::lock_guard lock(m.mutex);
    if (s.dropped || !s.agent || writer != *s.agent || s.catching()) return;
    if (!m.round_open || sample.tick != m.current_tick) {
      log_limited("decision-tick-" + s.name,
                  "ignored decision of " + s.name + " for tick " + std::to_string(sample.tick) +
                      (m.round_open ? " during tick " + std::to_string(m.current_tick) : std::string(" between rounds")));
      return;
    }
    auto d = convert(sample, Inbound{m.roster, m.options.grid, s.id, m.tag, TickRange::exactly(m.current_tick)});
    if (!d) {
      log_limited("decision-invalid-" + s.name,
                  "rejected decision of " + s.name + ": " + d.error().key + ": " + d.error().message);
      return;
    }
    if (s.decision) {
      log_limited("decision-dup-" + s.name,
                  "ignored duplicate decision of " + s.name + " for tick " + std::to_string(m.current_tick));
      return;
    }
    s.decision = std::move(d.value());
    if (m.rejoin() && s.pending) s.history.emplace_back(*s.pending, *s.decision);
    if (!m.round_complete()) return;
    // Wake the driver once per round, not once per robot: on two cores every needless wake-up
    // is a context switch on the critical path of the next decision. Under drive() nobody is
    // woken: this thread closes the round and publishes the next one itself.
    if (m.advance) {
      close = true;
      tick = m.current_tick;
    } else {
      m.cv.notify_all();
    }
  }
  if (close) m.advance_from(tick);
}

// ---- driver ----

std::vector<std::string> WorldSession::wait_for_agents(std::chrono::milliseconds timeout) {
  State& m = *state_;
  std::vector<std::string> missing;
  {
    std::unique_lock lock(m.mutex);
    auto all_ready = [&] {
      return std::all_of(m.slots.begin(), m.slots.end(), [](const RobotSlot& s) { return s.ready() || s.dropped; });
    };
    const auto end = Clock::now() + timeout;
    while (!all_ready() && Clock::now() < end) {
      m.cv.wait_until(lock, m.wake_by(end), all_ready);
      m.send_due_hellos(lock);
    }
    for (const RobotSlot& s : m.slots) {
      if (!s.ready() && !s.dropped) missing.push_back(s.name);
    }
  }
  if (missing.empty() && !m.started) {
    m.send_control(ControlCommand::Start, 0);
    m.started = true;
  }
  return missing;
}

void WorldSession::replayed(Tick tick, const std::map<std::string, Observation>& observations,
                            const std::map<std::string, Decision>& decisions) {
  State& m = *state_;
  if (!m.rejoin()) return;
  std::lock_guard lock(m.mutex);
  for (const auto& [name, obs] : observations) {
    auto d = decisions.find(name);
    if (d == decisions.end() || obs.tick != tick) continue;
    const std::uint16_t id = m.roster.require_id(name);
    wire::Observation w = convert(obs, Outbound{m.roster, id, m.tag});
    w.proof = m.proof_of(m.slots[id]);
    m.slots[id].history.emplace_back(std::move(w), d->second);
  }
}

void WorldSession::drop_before_start(const std::string& robot) {
  const std::uint16_t id = state_->roster.require_id(robot);
  std::lock_guard lock(state_->mutex);
  state_->slots[id].dropped = true;
}

std::map<std::string, Decision> WorldSession::round(Tick tick, const std::map<std::string, Observation>& observations) {
  State& m = *state_;
  if (m.finished) throw InvalidState("WorldSession::round after finish()");
  m.open_round(tick, observations);
  std::unique_lock lock(m.mutex);
  for (;;) {
    if (m.cv.wait_until(lock, m.wake_by(m.round_deadline), [&] { return m.round_complete(); })) break;
    m.send_due_hellos(lock);
    m.resend_due(lock);
    if (m.round_complete()) break;
    const auto now = Clock::now();
    m.extend_for_rejoins(now);
    m.extend_for_floods(now);
    if (now >= m.round_deadline) break;
  }
  return m.close_round(lock);
}

void WorldSession::drive(Round first, const Advance& advance) {
  State& m = *state_;
  if (m.finished) throw InvalidState("WorldSession::drive after finish()");
  {
    // Install before the first round opens: its last decision may arrive before open_round returns.
    std::lock_guard serving(m.step_mutex);
    const State::StepOwner owner(m);
    {
      std::lock_guard lock(m.mutex);
      m.advance = &advance;
      m.drive_done = false;
      m.drive_failure = nullptr;
    }
    try {
      m.open_round(first.tick, first.observations);  // throws before anything is published
    } catch (...) {
      std::lock_guard lock(m.mutex);
      m.advance = nullptr;
      throw;
    }
    // A first round completed inside open_round() is closed by the loop below (round_complete).
    std::lock_guard lock(m.mutex);
    m.deferred_close.reset();
  }
  std::unique_lock lock(m.mutex);
  // Woken only by the end of the drive, an agent lost, or the deadline of the open round: the
  // thread that takes a round's last decision closes the round itself.
  while (!m.drive_done) {
    const Tick tick = m.current_tick;
    const bool complete =
        m.cv.wait_until(lock, m.wake_by(m.round_deadline), [&] { return m.drive_done || m.round_complete(); });
    if (m.drive_done) break;
    if (!complete) {
      m.send_due_hellos(lock);
      if (m.current_tick == tick) m.resend_due(lock);
      if (m.drive_done || m.round_complete()) continue;
    }
    if (!complete && m.current_tick == tick) {
      m.extend_for_rejoins(Clock::now());
      m.extend_for_floods(Clock::now());
    }
    if (!complete && (m.current_tick != tick || !m.round_open || Clock::now() < m.round_deadline)) continue;
    lock.unlock();
    m.advance_from(tick);
    lock.lock();
  }
  lock.unlock();
  // Uninstall: once we hold step_mutex no advance is running, and none starts afterwards.
  std::lock_guard serving(m.step_mutex);
  lock.lock();
  m.advance = nullptr;
  if (m.drive_failure) std::rethrow_exception(std::exchange(m.drive_failure, nullptr));
}

void WorldSession::finish(Tick final_tick) {
  State& m = *state_;
  if (m.finished) return;
  m.finished = true;
  std::vector<std::uint16_t> live;
  {
    std::lock_guard lock(m.mutex);
    for (const RobotSlot& s : m.slots) {
      if (!s.dropped) live.push_back(s.id);
    }
  }
  for (std::uint16_t id : live) m.send_status(id, final_tick, ObservationStatus::Ended);
  m.send_control(ControlCommand::End, final_tick);
  // A clean exit right after the last write could cut it off, so wait until every live agent
  // has seen the end: its Exiting status (from the participant we follow) says so, as does its
  // leaving. Not DDS acknowledgements: every matched reader must acknowledge those, so an
  // unrelated reader that stalls would delay the end and have the robot blamed for it.
  const auto deadline = Clock::now() + std::chrono::seconds(1);
  std::unique_lock lock(m.mutex);
  auto seen_end = [&](std::uint16_t id) {
    const RobotSlot& s = m.slots[id];
    return s.exited || s.lost() || !s.agent;
  };
  m.cv.wait_until(lock, deadline, [&] { return std::all_of(live.begin(), live.end(), seen_end); });
  for (std::uint16_t id : live)
    if (!seen_end(id)) log_line("end of run not acknowledged by " + m.slots[id].name + " (no exit status within 1 s)");
}

std::vector<std::string> WorldSession::due(std::chrono::milliseconds quiet) const {
  std::lock_guard lock(state_->mutex);
  const auto now = Clock::now();
  std::vector<std::string> names;
  for (const RobotSlot& s : state_->slots) {
    if (!s.dropped && (s.lost() || now - s.last_sent >= quiet)) names.push_back(s.name);
  }
  return names;
}

std::vector<std::string> WorldSession::dropped() const {
  std::lock_guard lock(state_->mutex);
  std::vector<std::string> names;
  for (const RobotSlot& s : state_->slots) {
    if (s.dropped) names.push_back(s.name);
  }
  return names;
}

std::uint64_t WorldSession::run_tag() const { return state_->tag; }

std::optional<int> WorldSession::agent_pid(const std::string& robot) const {
  const std::uint16_t id = state_->roster.require_id(robot);
  std::lock_guard lock(state_->mutex);
  return state_->slots[id].pid;
}

VendorCode WorldSession::agent_vendor(const std::string& robot) const {
  const std::uint16_t id = state_->roster.require_id(robot);
  std::lock_guard lock(state_->mutex);
  return state_->slots[id].agent ? state_->slots[id].vendor : VendorCode::Unknown;
}

std::vector<Rejoin> WorldSession::rejoins() const {
  std::lock_guard lock(state_->mutex);
  return state_->rejoins;
}

std::optional<ParticipantId> WorldSession::agent_of(const std::string& robot) const {
  const std::uint16_t id = state_->roster.require_id(robot);
  std::lock_guard lock(state_->mutex);
  return state_->slots[id].agent;
}

}  // namespace mitl::protocol
