// The world's participant over Cyclone DDS (C API): entities, QoS, listeners and sample copies
// only. Every rule (whom to follow, what to accept, rounds, drops, the end of the run) is
// WorldSession's. Endpoints, QoS and listener events are those of the Fast DDS adapter
// (transport/fastdds/fastdds_world_adapter.cpp), so that either vendor's agents can join.
#include <atomic>
#include <chrono>
#include <cstdint>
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
#include "mitl/protocol/log.hpp"

namespace mitl::transport::detail {
namespace {
using cyclone::CSample;
using cyclone::MatchedEndpoints;
using cyclone::Take;
using cyclone::TopicKind;

class CycloneWorldAdapter final : public WorldAdapter {
 public:
  CycloneWorldAdapter(const DdsConfig& config, const std::vector<std::string>& roster)
      : roster_(roster), lease_(config.lease), participant_(config, "mitl-world", DiscoveryRole::Hub) {}

  ~CycloneWorldAdapter() override { close(); }
  CycloneWorldAdapter(const CycloneWorldAdapter&) = delete;
  CycloneWorldAdapter& operator=(const CycloneWorldAdapter&) = delete;

  [[nodiscard]] protocol::ParticipantId self() const override { return participant_.id(); }

  void attach(protocol::WorldSession& session) override {
    for (const dds_topic_descriptor_t* t :
         {&mitl_wire_Observation_desc, &mitl_wire_Decision_desc, &mitl_wire_Status_desc, &mitl_wire_Control_desc}) {
      cyclone::require_scannable(*t);
    }
    session_.store(&session);
    const dds_entity_t pp = participant_.entity();
    const cyclone::QosPtr stream_w = cyclone::writer_qos(TopicKind::Stream, lease_);
    const cyclone::QosPtr stream_r = cyclone::reader_qos(TopicKind::Stream);
    const cyclone::QosPtr latched_r = cyclone::reader_qos(TopicKind::Latched);
    for (std::size_t i = 0; i < roster_.size(); ++i) {
      const auto robot = static_cast<std::uint16_t>(i);
      const std::string& name = roster_[i];

      Endpoint& obs = add_endpoint(Role::Observations, robot, cyclone::obs_topic(name));
      cyclone::ListenerPtr obs_l(dds_create_listener(&obs));
      dds_lset_publication_matched(obs_l.get(), &CycloneWorldAdapter::observation_reader_matched);
      obs.entity = cyclone::make_writer(pp, participant_.topic(obs.topic, mitl_wire_Observation_desc), stream_w.get(),
                                        obs_l.get(), "world");
      obs_writers_.push_back(obs.entity);

      Endpoint& dec = add_endpoint(Role::Decisions, robot, cyclone::dec_topic(name));
      cyclone::ListenerPtr dec_l(dds_create_listener(&dec));
      dds_lset_data_available(dec_l.get(), &CycloneWorldAdapter::decisions_available);
      dds_lset_subscription_matched(dec_l.get(), &CycloneWorldAdapter::decision_writer_matched);
      dds_lset_liveliness_changed(dec_l.get(), &CycloneWorldAdapter::decision_writer_liveliness);
      dec.entity = cyclone::make_reader(pp, participant_.topic(dec.topic, mitl_wire_Decision_desc), stream_r.get(),
                                        dec_l.get(), "world");

      Endpoint& status = add_endpoint(Role::Status, robot, cyclone::status_topic(name));
      cyclone::ListenerPtr status_l(dds_create_listener(&status));
      dds_lset_data_available(status_l.get(), &CycloneWorldAdapter::status_available);
      status.entity = cyclone::make_reader(pp, participant_.topic(status.topic, mitl_wire_Status_desc),
                                           latched_r.get(), status_l.get(), "world");
    }
    control_writer_ = cyclone::make_writer(pp, participant_.topic(cyclone::kControlTopic, mitl_wire_Control_desc),
                                           stream_w.get(), nullptr, "world");
    // Only now, with every entity in place (what the session may write to from a callback),
    // the callbacks are let in.
    for (const auto& e : endpoints_) arm(*e);
  }

  bool write_observation(std::uint16_t robot, const protocol::wire::Observation& sample) override {
    if (robot >= obs_writers_.size()) return false;
    CSample<mitl_wire_Observation> c;
    cyclone::to_cyclone(sample, c);
    return dds_write(obs_writers_[robot], &c.get()) == DDS_RETCODE_OK;
  }

  void attach_desk(protocol::TaskDesk& desk) override {
    cyclone::require_scannable(mitl_wire_TaskOrder_desc);
    desk_.store(&desk);
    const dds_entity_t pp = participant_.entity();
    const cyclone::QosPtr stream_w = cyclone::writer_qos(TopicKind::Stream, lease_);
    const cyclone::QosPtr stream_r = cyclone::reader_qos(TopicKind::Stream);
    Endpoint& orders = add_endpoint(Role::Tasks, 0, cyclone::kTaskTopic);
    cyclone::ListenerPtr l(dds_create_listener(&orders));
    dds_lset_data_available(l.get(), &CycloneWorldAdapter::orders_available);
    orders.entity = cyclone::make_reader(pp, participant_.topic(orders.topic, mitl_wire_TaskOrder_desc), stream_r.get(),
                                         l.get(), "world");
    task_reply_writer_ = cyclone::make_writer(pp, participant_.topic(cyclone::kTaskReplyTopic, mitl_wire_TaskReply_desc),
                                              stream_w.get(), nullptr, "world");
    arm(orders);
  }

  bool write_task_reply(const protocol::wire::TaskReply& sample) override {
    if (task_reply_writer_ <= 0) return false;
    CSample<mitl_wire_TaskReply> c;
    cyclone::to_cyclone(sample, c);
    return dds_write(task_reply_writer_, &c.get()) == DDS_RETCODE_OK;
  }

  bool write_control(const protocol::wire::Control& sample) override {
    if (control_writer_ <= 0) return false;
    CSample<mitl_wire_Control> c;
    cyclone::to_cyclone(sample, c);
    return dds_write(control_writer_, &c.get()) == DDS_RETCODE_OK;
  }

  void close() override {
    // Listeners first (each waits for its callbacks in progress), so that no callback runs
    // into the session from here on; then every entity with the participant.
    for (const auto& e : endpoints_) cyclone::detach_listener(e->entity);
    session_.store(nullptr);
    desk_.store(nullptr);
    obs_writers_.clear();
    control_writer_ = 0;
    task_reply_writer_ = 0;
    participant_.close();
  }

 private:
  enum class Role { Observations, Decisions, Status, Tasks };

  /// One listened-to endpoint; its address is the listener's `arg`.
  struct Endpoint : cyclone::CycloneEndpoint {
    CycloneWorldAdapter* owner = nullptr;
    Role role = Role::Observations;
    std::uint16_t robot = 0;
  };

  Endpoint& add_endpoint(Role role, std::uint16_t robot, std::string topic) {
    auto e = std::make_unique<Endpoint>();
    e->owner = this;
    e->role = role;
    e->robot = robot;
    e->topic = std::move(topic);
    endpoints_.push_back(std::move(e));
    return *endpoints_.back();
  }

  /// Lets the callbacks of `e` in, after catching up with what happened while it was being
  /// created (see CycloneEndpoint): its matches so far, then its waiting samples.
  void arm(Endpoint& e) {
    std::lock_guard lock(e.mutex);
    e.armed = true;
    switch (e.role) {
      case Role::Observations:
        for (const dds_instance_handle_t h : cyclone::matched_now(e.entity, false)) observation_reader(e, h, 1);
        break;
      case Role::Decisions:
        for (const dds_instance_handle_t h : cyclone::matched_now(e.entity, true)) {
          // A writer is alive when it matches; the callback that said so came too early.
          if (decision_writer(e, h, 1)) decision_liveliness(e, h, 1, 0);
        }
        take_decisions(e);
        break;
      case Role::Status:
        take_status(e);
        break;
      case Role::Tasks:
        take_orders(e);
        break;
    }
  }

  // ---- Cyclone's callbacks (C function pointers; `arg` is the Endpoint) ----

  static void decisions_available(dds_entity_t, void* arg) {
    cyclone::guarded("decisions", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->take_decisions(e);
    });
  }

  static void orders_available(dds_entity_t, void* arg) {
    cyclone::guarded("task orders", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->take_orders(e);
    });
  }

  static void status_available(dds_entity_t, void* arg) {
    cyclone::guarded("status", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->take_status(e);
    });
  }

  static void decision_writer_matched(dds_entity_t, const dds_subscription_matched_status_t s, void* arg) {
    cyclone::guarded("decision writer matched", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->decision_writer(e, s.last_publication_handle, s.current_count_change);
    });
  }

  static void decision_writer_liveliness(dds_entity_t, const dds_liveliness_changed_status_t s, void* arg) {
    cyclone::guarded("decision writer liveliness", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) {
        e.owner->decision_liveliness(e, s.last_publication_handle, s.alive_count_change, s.not_alive_count_change);
      }
    });
  }

  static void observation_reader_matched(dds_entity_t, const dds_publication_matched_status_t s, void* arg) {
    cyclone::guarded("observation reader matched", [&] {
      auto& e = *static_cast<Endpoint*>(arg);
      std::lock_guard lock(e.mutex);
      if (e.armed) e.owner->observation_reader(e, s.last_subscription_handle, s.current_count_change);
    });
  }

  // ---- events, with e.mutex held ----

  /// Reports a (un)match of a decision writer; whether it was reported.
  bool decision_writer(const Endpoint& e, dds_instance_handle_t remote, int change) {
    const auto guid = guids_.matched(e.entity, remote, MatchedEndpoints::Remote::Writer, change);
    auto* session = session_.load();
    if (!guid || !session) return false;
    session->on_decision_writer(e.robot, *guid, change);
    return true;
  }

  void decision_liveliness(const Endpoint& e, dds_instance_handle_t remote, int alive_change, int not_alive_change) {
    const auto guid = guids_.writer(e.entity, remote);
    if (!guid) return cyclone::log_unknown(e, "writer");
    if (auto* session = session_.load()) session->on_decision_writer_liveliness(e.robot, *guid, alive_change, not_alive_change);
  }

  void observation_reader(const Endpoint& e, dds_instance_handle_t remote, int change) {
    const auto guid = guids_.matched(e.entity, remote, MatchedEndpoints::Remote::Reader, change);
    auto* session = session_.load();
    if (guid && session) session->on_observation_reader(e.robot, *guid, change);
  }

  void take_decisions(const Endpoint& e) {
    CSample<mitl_wire_Decision> sample;
    dds_instance_handle_t writer = 0;
    // Only the pinned agent's decisions are decoded; a writer not known yet is left to
    // sender(), which logs it.
    const cyclone::Admit admit = [&](dds_instance_handle_t handle) {
      auto* session = session_.load();
      const auto guid = guids_.writer(e.entity, handle);
      return !session || !guid || session->hears_decision(e.robot, guid->participant());
    };
    for (Take t; (t = cyclone::take_next(e.entity, sample, writer, admit)) != Take::Empty;) {
      const auto from = cyclone::sender(guids_, e, writer, t);
      auto* session = session_.load();
      if (from && session) session->on_decision(e.robot, *from, cyclone::to_neutral(sample.get()));
    }
  }

  void take_orders(const Endpoint& e) {
    CSample<mitl_wire_TaskOrder> sample;
    dds_instance_handle_t writer = 0;
    for (Take t; (t = cyclone::take_next(e.entity, sample, writer)) != Take::Empty;) {
      const auto from = cyclone::sender(guids_, e, writer, t);
      auto* desk = desk_.load();
      if (from && desk) desk->on_order(*from, cyclone::to_neutral(sample.get()));
    }
  }

  void take_status(const Endpoint& e) {
    CSample<mitl_wire_Status> sample;
    dds_instance_handle_t writer = 0;
    for (Take t; (t = cyclone::take_next(e.entity, sample, writer)) != Take::Empty;) {
      const auto from = cyclone::sender(guids_, e, writer, t);
      auto* session = session_.load();
      if (from && session) session->on_status(e.robot, *from, cyclone::to_neutral(sample.get()));
    }
  }

  std::vector<std::string> roster_;
  std::chrono::milliseconds lease_;
  std::atomic<protocol::WorldSession*> session_{nullptr};  ///< set by attach(), before any endpoint exists
  MatchedEndpoints guids_;
  std::vector<std::unique_ptr<Endpoint>> endpoints_;  ///< stable addresses: listener arguments
  std::vector<dds_entity_t> obs_writers_;             ///< by robot id
  dds_entity_t control_writer_ = 0;
  std::atomic<protocol::TaskDesk*> desk_{nullptr};  ///< set by attach_desk()
  dds_entity_t task_reply_writer_ = 0;
  // Last member, so destroyed first: everything a listener callback touches outlives the
  // entities, also when attach() throws half-way.
  cyclone::CycloneParticipant participant_;
};

}  // namespace

std::unique_ptr<WorldAdapter> make_cyclone_world(const DdsConfig& config, const std::vector<std::string>& roster) {
  return std::make_unique<CycloneWorldAdapter>(config, roster);
}

}  // namespace mitl::transport::detail
