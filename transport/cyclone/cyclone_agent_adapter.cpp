// One agent's participant over Cyclone DDS (C API): entities, QoS, listeners and sample copies
// only. Every rule (which world to follow, which observations count, Ready, the end) is
// AgentSession's. Endpoints, QoS and listener events are those of the Fast DDS adapter
// (transport/fastdds/fastdds_agent_adapter.cpp), so that either vendor's world can run it.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "adapter.hpp"
#include "cyclone_endpoint.hpp"
#include "cyclone_matched_endpoints.hpp"
#include "cyclone_participant.hpp"
#include "cyclone_qos.hpp"
#include "cyclone_reader.hpp"
#include "cyclone_topics.hpp"
#include "cyclone_wire.hpp"
#include "mitl/base/error.hpp"
#include "mitl/protocol/log.hpp"

namespace mitl::transport::detail {
namespace {
using cyclone::CSample;
using cyclone::MatchedEndpoints;
using cyclone::Take;
using cyclone::TopicKind;

/// `robot`, after checking that it is in `roster`.
const std::string& robot_in(const std::vector<std::string>& roster, const std::string& robot) {
  if (std::find(roster.begin(), roster.end(), robot) == roster.end()) {
    throw InvalidArgument("agent: robot '" + robot + "' is not in the roster");
  }
  return robot;
}

class CycloneAgentAdapter final : public AgentAdapter {
 public:
  CycloneAgentAdapter(const DdsConfig& config, const std::vector<std::string>& roster, const std::string& robot)
      : robot_(robot_in(roster, robot)), lease_(config.lease), participant_(config, "mitl-agent-" + robot) {
    obs_.owner = control_.owner = dec_.owner = this;
    obs_.topic = cyclone::obs_topic(robot_);
    control_.topic = cyclone::kControlTopic;
    dec_.topic = cyclone::dec_topic(robot_);
  }

  ~CycloneAgentAdapter() override { close(); }
  CycloneAgentAdapter(const CycloneAgentAdapter&) = delete;
  CycloneAgentAdapter& operator=(const CycloneAgentAdapter&) = delete;

  [[nodiscard]] protocol::ParticipantId self() const override { return participant_.id(); }

  void attach(protocol::AgentSession& session) override {
    for (const dds_topic_descriptor_t* t :
         {&mitl_wire_Observation_desc, &mitl_wire_Decision_desc, &mitl_wire_Status_desc, &mitl_wire_Control_desc}) {
      cyclone::require_scannable(*t);
    }
    session_.store(&session);
    const dds_entity_t pp = participant_.entity();
    const cyclone::QosPtr stream_w = cyclone::writer_qos(TopicKind::Stream, lease_);
    const cyclone::QosPtr latched_w = cyclone::writer_qos(TopicKind::Latched, lease_);
    const cyclone::QosPtr stream_r = cyclone::reader_qos(TopicKind::Stream);

    // Writers first, so that the world sees them matched no later than our readers.
    cyclone::ListenerPtr dec_l(dds_create_listener(&dec_));
    dds_lset_publication_matched(dec_l.get(), &CycloneAgentAdapter::decision_reader_matched);
    dec_.entity = cyclone::make_writer(pp, participant_.topic(dec_.topic, mitl_wire_Decision_desc), stream_w.get(),
                                       dec_l.get(), "agent");
    status_writer_ = cyclone::make_writer(pp, participant_.topic(cyclone::status_topic(robot_), mitl_wire_Status_desc),
                                          latched_w.get(), nullptr, "agent");

    cyclone::ListenerPtr obs_l(dds_create_listener(&obs_));
    dds_lset_data_available(obs_l.get(), &CycloneAgentAdapter::observations_available);
    dds_lset_subscription_matched(obs_l.get(), &CycloneAgentAdapter::observation_writer_matched);
    dds_lset_liveliness_changed(obs_l.get(), &CycloneAgentAdapter::observation_writer_liveliness);
    obs_.entity = cyclone::make_reader(pp, participant_.topic(obs_.topic, mitl_wire_Observation_desc), stream_r.get(),
                                       obs_l.get(), "agent");

    cyclone::ListenerPtr control_l(dds_create_listener(&control_));
    dds_lset_data_available(control_l.get(), &CycloneAgentAdapter::control_available);
    dds_lset_subscription_matched(control_l.get(), &CycloneAgentAdapter::control_writer_matched);
    control_.entity = cyclone::make_reader(pp, participant_.topic(control_.topic, mitl_wire_Control_desc),
                                           stream_r.get(), control_l.get(), "agent");
    // Only now, with every entity in place (what the session may write to from a callback),
    // the callbacks are let in.
    for (Endpoint* e : {&dec_, &obs_, &control_}) arm(*e);
  }

  bool write_decision(const protocol::wire::Decision& sample) override {
    if (dec_.entity <= 0) return false;
    CSample<mitl_wire_Decision> c;
    cyclone::to_cyclone(sample, c);
    return dds_write(dec_.entity, &c.get()) == DDS_RETCODE_OK;
  }

  bool write_status(const protocol::wire::Status& sample) override {
    if (status_writer_ <= 0) return false;
    CSample<mitl_wire_Status> c;
    cyclone::to_cyclone(sample, c);
    return dds_write(status_writer_, &c.get()) == DDS_RETCODE_OK;
  }

  void flush(std::chrono::milliseconds timeout) override {
    // One deadline for both writers: the caller's bound is on the whole flush.
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    for (const dds_entity_t w : {dec_.entity, status_writer_}) {
      if (w <= 0) continue;
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      (void)dds_wait_for_acks(w, cyclone::to_duration(std::max(left, std::chrono::milliseconds(0))));
    }
  }

  void close() override {
    // Listeners first (each waits for its callbacks in progress), then every entity.
    for (const dds_entity_t e : {obs_.entity, control_.entity, dec_.entity}) cyclone::detach_listener(e);
    session_.store(nullptr);
    obs_.entity = control_.entity = dec_.entity = 0;
    status_writer_ = 0;
    participant_.close();
  }

 private:
  enum class Role { Observations, Control, Decisions };

  /// One listened-to endpoint; its address is the listener's `arg`.
  struct Endpoint : cyclone::CycloneEndpoint {
    explicit Endpoint(Role r) : role(r) {}
    CycloneAgentAdapter* owner = nullptr;
    Role role;
  };

  /// Lets the callbacks of `e` in, after catching up with what happened while it was being
  /// created (see CycloneEndpoint): its matches so far, then its waiting samples.
  void arm(Endpoint& e) {
    std::lock_guard lock(e.mutex);
    e.armed = true;
    switch (e.role) {
      case Role::Observations:
        for (const dds_instance_handle_t h : cyclone::matched_now(e.entity, true)) {
          // A writer is alive when it matches; the callback that said so came too early.
          if (writer_matched(e, h, 1)) observation_liveliness(h, 1, 0);
        }
        take_observations();
        break;
      case Role::Control:
        for (const dds_instance_handle_t h : cyclone::matched_now(e.entity, true)) writer_matched(e, h, 1);
        take_control();
        break;
      case Role::Decisions:
        for (const dds_instance_handle_t h : cyclone::matched_now(e.entity, false)) decision_reader(h, 1);
        break;
    }
  }

  // ---- Cyclone's callbacks (C function pointers; `arg` is the Endpoint) ----

  static void observations_available(dds_entity_t, void* arg) {
    cyclone::guarded("observations", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->take_observations();
    });
  }

  static void control_available(dds_entity_t, void* arg) {
    cyclone::guarded("control", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->take_control();
    });
  }

  static void observation_writer_matched(dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
    cyclone::guarded("observation writer matched", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->writer_matched(e, s.last_publication_handle, s.current_count_change);
    });
  }

  static void observation_writer_liveliness(dds_entity_t, const dds_liveliness_changed_status_t s, void* arg) {
    cyclone::guarded("observation writer liveliness", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->observation_liveliness(s.last_publication_handle, s.alive_count_change, s.not_alive_count_change);
    });
  }

  static void control_writer_matched(dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
    cyclone::guarded("control writer matched", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->writer_matched(e, s.last_publication_handle, s.current_count_change);
    });
  }

  static void decision_reader_matched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
    cyclone::guarded("decision reader matched", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->decision_reader(s.last_subscription_handle, s.current_count_change);
    });
  }

  // ---- events, with the endpoint's mutex held ----

  /// Reports a (un)match of a writer of observations or control; whether it was reported.
  bool writer_matched(const Endpoint& e, dds_instance_handle_t remote, int change) {
    const auto guid = guids_.matched(e.entity, remote, MatchedEndpoints::Remote::Writer, change);
    auto* session = session_.load();
    if (!guid || !session) return false;
    if (e.role == Role::Observations) {
      session->on_observation_writer(*guid, change);
    } else {
      session->on_control_writer(*guid, change);
    }
    return true;
  }

  void observation_liveliness(dds_instance_handle_t remote, int alive_change, int not_alive_change) {
    const auto guid = guids_.writer(obs_.entity, remote);
    if (!guid) return cyclone::log_unknown(obs_, "writer");
    if (auto* session = session_.load()) session->on_observation_writer_liveliness(*guid, alive_change, not_alive_change);
  }

  void decision_reader(dds_instance_handle_t remote, int change) {
    const auto guid = guids_.matched(dec_.entity, remote, MatchedEndpoints::Remote::Reader, change);
    auto* session = session_.load();
    if (guid && session) session->on_decision_reader(*guid, change);
  }

  void take_observations() {
    CSample<mitl_wire_Observation> sample;
    dds_instance_handle_t writer = 0;
    const cyclone::Admit admit = [&](dds_instance_handle_t handle) {
      auto* session = session_.load();
      const auto guid = guids_.writer(obs_.entity, handle);
      return !session || !guid || session->hears_observation(guid->participant());
    };
    for (Take t; (t = cyclone::take_next(obs_.entity, sample, writer, admit)) != Take::Empty;) {
      const auto from = cyclone::sender(guids_, obs_, writer, t);
      auto* session = session_.load();
      if (from && session) session->on_observation(*from, cyclone::to_neutral(sample.get()));
    }
  }

  void take_control() {
    CSample<mitl_wire_Control> sample;
    dds_instance_handle_t writer = 0;
    const cyclone::Admit admit = [&](dds_instance_handle_t handle) {
      auto* session = session_.load();
      const auto guid = guids_.writer(control_.entity, handle);
      return !session || !guid || session->hears_control(guid->participant());
    };
    for (Take t; (t = cyclone::take_next(control_.entity, sample, writer, admit)) != Take::Empty;) {
      const auto from = cyclone::sender(guids_, control_, writer, t);
      auto* session = session_.load();
      if (from && session) session->on_control(*from, cyclone::to_neutral(sample.get()));
    }
  }

  std::string robot_;
  std::chrono::milliseconds lease_;
  std::atomic<protocol::AgentSession*> session_{nullptr};  ///< set by attach(), before any endpoint exists
  MatchedEndpoints guids_;
  Endpoint obs_{Role::Observations};
  Endpoint control_{Role::Control};
  Endpoint dec_{Role::Decisions};
  dds_entity_t status_writer_ = 0;
  // Last member, so destroyed first (see the world adapter).
  cyclone::CycloneParticipant participant_;
};

}  // namespace

std::unique_ptr<AgentAdapter> make_cyclone_agent(const DdsConfig& config, const std::vector<std::string>& roster,
                                                 const std::string& robot) {
  return std::make_unique<CycloneAgentAdapter>(config, roster, robot);
}

}  // namespace mitl::transport::detail
