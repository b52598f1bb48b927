// WorldSession: whom the world follows. Claims (an agent's status answering this world's
// nonce), pinning (the first claimant matched both ways), the hellos that give agents the nonce,
// and the matches and liveliness that decide when an agent is gone (docs/design.md §3a).
#include "world_session_state.hpp"

namespace mitl::protocol {

void WorldSession::on_status(std::uint16_t robot, const ParticipantId& writer, const wire::Status& sample) {
  State& m = *state_;
  RobotSlot* sp = m.slot(robot);
  if (!sp) return;
  RobotSlot& s = *sp;
  if (sample.robot != s.id || sample.state > static_cast<std::uint8_t>(AgentState::Flooded) || sample.pid == 0 ||
      sample.pid > static_cast<std::uint32_t>(std::numeric_limits<int>::max()) ||
      sample.proof.size() > kMaxProofBytes || sample.nonce.size() > kNonceBytes || sample.answers.size() > kNonceBytes) {
    log_limited("status-invalid-" + s.name, "rejected status on " + status_topic(s.name) + " from participant " +
                                                writer.hex() + ": robot id " + std::to_string(sample.robot) +
                                                ", state " + std::to_string(sample.state) + ", pid " +
                                                std::to_string(sample.pid) + ", proof of " +
                                                std::to_string(sample.proof.size()) + " bytes");
    return;
  }
  const auto state = static_cast<AgentState>(sample.state);
  const bool proving = m.options.require_agent_proof || !sample.proof.empty();
  if (proving && !run_proof_holds(sample.proof, *m.options.secret, ProofRole::Agent, writer, s.id,
                                  joined(sample.nonce, sample.answers))) {
    log_limited("status-proof-" + s.name, "ignored status on " + status_topic(s.name) + " from participant " +
                                              writer.hex() + ": it does not prove it was started for this run");
    return;
  }
  // A valid proof over another world's nonce (none yet, a predecessor's, or one recorded in
  // another run of this secret) makes no claim here: the claimant is sent our hello instead.
  const bool answers_us = !proving || sample.answers == m.nonce;
  std::optional<wire::Observation> first;  // a replacement's first catch-up observation
  std::optional<wire::Observation> hello;
  {
  std::lock_guard lock(m.mutex);
  if (s.agent && writer == *s.agent && sample.nonce != s.agent_nonce) {
    // The pinned participant, but not the process pinned (a record of an earlier one).
    log_limited("status-nonce-" + s.name, "ignored status on " + status_topic(s.name) + " from participant " +
                                              writer.hex() + ": not the nonce of the agent followed");
    return;
  }
  const bool from_agent = s.agent && writer == *s.agent;
  if (!answers_us && !from_agent) {
    if (!sample.answers.empty()) {
      // A valid proof over a world nonce that is not ours: a predecessor's (the agent has not
      // seen our hello yet), or a claim recorded in another run of this secret.
      log_limited("status-nonce-" + s.name, "ignored claim on " + status_topic(s.name) + " from participant " +
                                                writer.hex() + ": it answers another world's nonce (sent ours)");
    }
    hello = m.hello_for(s);
  } else {
  if (s.agent) {
    if (from_agent) {
      s.pid = static_cast<int>(sample.pid);
      if (state == AgentState::Flooded) {
        // Its observation topic is flooded: the world cannot see that topic's other writers,
        // the agent can. Counted as a flood of its own decision topic (extend_for_floods).
        s.foreign_at = Clock::now();
        log_limited("flooded-" + s.name, s.name + "'s agent reports samples from others on mitl/obs/" + s.name +
                                             ": its deadline counts from the last report");
        return;
      }
      if (state == AgentState::Exiting) {
        s.exited = true;
        m.cv.notify_all();
      }
      return;
    }
    // With rejoin, once the agent is gone another participant may claim the robot.
    if (!(m.rejoin() && !s.dropped && s.lost())) {
      log_limited("status-foreign-" + s.name, "ignored status on " + status_topic(s.name) + " from participant " +
                                                  writer.hex() + ": " + s.name + "'s agent is " + s.agent->hex());
      return;
    }
  }
  if (state != AgentState::Ready && state != AgentState::Running) return;  // no claim
  const Claim claim{writer, static_cast<int>(sample.pid),
                    sample.vendor <= static_cast<std::uint8_t>(VendorCode::Cyclone) ? static_cast<VendorCode>(sample.vendor)
                                                                                     : VendorCode::Unknown,
                    sample.nonce};
  auto known = std::find_if(s.claims.begin(), s.claims.end(), [&](const Claim& c) { return c.peer == writer; });
  if (known != s.claims.end()) {
    *known = claim;
  } else if (s.claims.size() < kMaxClaims) {
    s.claims.push_back(claim);
  } else {
    // Full: a claimant that is not matched both ways cannot be pinned yet, so it gives way,
    // first one with no endpoint matched at all (a mere status writer). Otherwise a flood of
    // statuses from fresh participants (possible when no proof is required) would keep the
    // real agent, whose endpoints are matched, from ever being heard.
    auto idle = std::find_if(s.claims.begin(), s.claims.end(), [&](const Claim& c) {
      return !s.dec_writers.has(c.peer) && !s.obs_readers.has(c.peer);
    });
    if (idle == s.claims.end()) {
      idle = std::find_if(s.claims.begin(), s.claims.end(), [&](const Claim& c) {
        return !(s.dec_writers.has(c.peer) && s.obs_readers.has(c.peer));
      });
    }
    if (idle != s.claims.end()) {
      s.claims.erase(idle);
      s.claims.push_back(claim);
    }
  }
  if (s.try_pin(m.rejoin())) first = m.catch_up_next(s);
  m.cv.notify_all();
  }
  }
  m.send_hello(s, hello);
  m.send_catch_up(s, first);
}

void WorldSession::on_decision_writer(std::uint16_t robot, const EndpointId& remote, int change) {
  State& m = *state_;
  RobotSlot* s = m.slot(robot);
  if (!s) return;
  std::optional<wire::Observation> first;
  {
    std::lock_guard lock(m.mutex);
    s->dec_writers.matched(remote, change);
    if (s->try_pin(m.rejoin())) first = m.catch_up_next(*s);
    m.cv.notify_all();
  }
  m.send_catch_up(*s, first);
}

void WorldSession::on_decision_writer_liveliness(std::uint16_t robot, const EndpointId& remote, int alive_change,
                                                 int not_alive_change) {
  State& m = *state_;
  RobotSlot* s = m.slot(robot);
  if (!s) return;
  std::optional<wire::Observation> first;
  {
    std::lock_guard lock(m.mutex);
    s->dec_writers.liveliness(remote, alive_change, not_alive_change);
    if (s->try_pin(m.rejoin())) first = m.catch_up_next(*s);
    m.cv.notify_all();
  }
  m.send_catch_up(*s, first);
}

void WorldSession::on_observation_reader(std::uint16_t robot, const EndpointId& remote, int change) {
  State& m = *state_;
  RobotSlot* s = m.slot(robot);
  if (!s) return;
  bool tell_dropped = false;
  Tick tick = 0;
  std::optional<wire::Observation> first;
  std::optional<wire::Observation> hello;
  {
    std::lock_guard lock(m.mutex);
    s->obs_readers.matched(remote, change);
    if (s->try_pin(m.rejoin())) first = m.catch_up_next(*s);
    // A new reader of an open slot may be an agent whose status came before we could reach it.
    if (change > 0) hello = m.hello_for(*s);
    // A dropped agent that comes back (woken from a stall, or a healed partition: the lease
    // had expired and its reader was unmatched, so the Dropped sample never reached it) is
    // told again, so that it learns it is out and exits instead of waiting for the end.
    tell_dropped = change > 0 && s->dropped && s->agent && remote.participant() == *s->agent;
    tick = m.current_tick;
    m.cv.notify_all();
  }
  m.send_hello(*s, hello);
  m.send_catch_up(*s, first);
  if (tell_dropped) m.send_status(s->id, tick, ObservationStatus::Dropped);
}

}  // namespace mitl::protocol
