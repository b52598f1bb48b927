// The world's participant over Fast DDS: entities, QoS, listeners and sample copies only. Every
// rule (whom to follow, what to accept, rounds, drops, the end of the run) is WorldSession's.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "adapter.hpp"
#include "dds_util.hpp"
#include "fastdds_wire.hpp"
#include "mitlPubSubTypes.h"
#include "participant_factory.hpp"
#include "run_entities.hpp"

namespace mitl::transport::detail {
namespace {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class FastDdsWorldAdapter final : public WorldAdapter {
 public:
  /// Routes the callbacks of one robot's reader to the session. One listener per endpoint, so a
  /// callback never compares reader pointers: Fast DDS may call on_subscription_matched from
  /// inside create_datareader(), before the pointer is even returned to us.
  class ReaderListener final : public dds::DataReaderListener {
   public:
    enum class Role { Decisions, Status };
    ReaderListener(FastDdsWorldAdapter& owner, std::uint16_t robot, Role role)
        : owner_(owner), robot_(robot), role_(role) {}
    void on_data_available(dds::DataReader* reader) override {
      if (role_ == Role::Decisions) {
        owner_.take_decisions(robot_, *reader);
      } else {
        owner_.take_status(robot_, *reader);
      }
    }
    void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
      if (role_ == Role::Decisions && owner_.session_) {
        owner_.session_->on_decision_writer(robot_, endpoint_of(s.last_publication_handle), s.current_count_change);
      }
    }
    void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
      if (role_ == Role::Decisions && owner_.session_) {
        owner_.session_->on_decision_writer_liveliness(robot_, endpoint_of(s.last_publication_handle),
                                                      s.alive_count_change, s.not_alive_count_change);
      }
    }

   private:
    FastDdsWorldAdapter& owner_;
    std::uint16_t robot_;
    Role role_;
  };

  /// Reports the robot's observation readers the world's writer matched.
  class WriterListener final : public dds::DataWriterListener {
   public:
    WriterListener(FastDdsWorldAdapter& owner, std::uint16_t robot) : owner_(owner), robot_(robot) {}
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
      if (owner_.session_) {
        owner_.session_->on_observation_reader(robot_, endpoint_of(s.last_subscription_handle), s.current_count_change);
      }
    }

   private:
    FastDdsWorldAdapter& owner_;
    std::uint16_t robot_;
  };

  FastDdsWorldAdapter(const DdsConfig& config, const std::vector<std::string>& roster)
      : roster_(roster), factory_(config) {
    participant_ = factory_.create("mitl-world", DiscoveryRole::Hub);
  }

  ~FastDdsWorldAdapter() override { close(); }

  [[nodiscard]] protocol::ParticipantId self() const override { return participant_id(participant_->guid().guidPrefix); }

  void attach(protocol::WorldSession& session) override {
    session_ = &session;
    const RunEntities e = create_run_entities(*participant_, "world");
    publisher_ = e.publisher;
    subscriber_ = e.subscriber;
    const auto stream_w = factory_.writer_qos(*publisher_, TopicKind::Stream);
    const auto stream_r = factory_.reader_qos(*subscriber_, TopicKind::Stream);
    const auto latched_r = factory_.reader_qos(*subscriber_, TopicKind::Latched);
    const dds::StatusMask reader_mask = dds::StatusMask::data_available() << dds::StatusMask::subscription_matched()
                                        << dds::StatusMask::liveliness_changed();
    for (std::size_t i = 0; i < roster_.size(); ++i) {
      const auto id = static_cast<std::uint16_t>(i);
      dec_listeners_.push_back(std::make_unique<ReaderListener>(*this, id, ReaderListener::Role::Decisions));
      status_listeners_.push_back(std::make_unique<ReaderListener>(*this, id, ReaderListener::Role::Status));
      obs_listeners_.push_back(std::make_unique<WriterListener>(*this, id));
    }
    for (std::size_t i = 0; i < roster_.size(); ++i) {
      const std::string& name = roster_[i];
      auto* obs = make_topic(*participant_, obs_topic(name), e.obs_type);
      auto* dec = make_topic(*participant_, dec_topic(name), e.dec_type);
      auto* status = make_topic(*participant_, status_topic(name), e.status_type);
      dds::DataWriter* w =
          publisher_->create_datawriter(obs, stream_w, obs_listeners_[i].get(), dds::StatusMask::publication_matched());
      dds::DataReader* d = subscriber_->create_datareader(dec, stream_r, dec_listeners_[i].get(), reader_mask);
      dds::DataReader* s =
          subscriber_->create_datareader(status, latched_r, status_listeners_[i].get(), dds::StatusMask::data_available());
      if (!w || !d || !s) throw TransportError("world: cannot create the endpoints of robot " + name);
      obs_writers_.push_back(w);
      readers_.push_back(d);
      readers_.push_back(s);
    }
    auto* control = make_topic(*participant_, kControlTopic, e.control_type);
    control_writer_ = publisher_->create_datawriter(control, stream_w, nullptr, dds::StatusMask::none());
    if (!control_writer_) throw TransportError("world: cannot create the control writer");
  }

  bool write_observation(std::uint16_t robot, const protocol::wire::Observation& sample) override {
    if (robot >= obs_writers_.size()) return false;
    mitl_wire::Observation w = to_fastdds(sample);
    return obs_writers_[robot]->write(&w);
  }

  void attach_desk(protocol::TaskDesk& desk) override {
    desk_ = &desk;
    auto* orders = make_topic(*participant_, kTaskTopic, register_type<mitl_wire::TaskOrderPubSubType>(*participant_));
    auto* replies = make_topic(*participant_, kTaskReplyTopic, register_type<mitl_wire::TaskReplyPubSubType>(*participant_));
    // Operators come and go: their orders are a stream (no history for late joiners), the
    // replies too (an operator repeats its order until it hears one).
    task_listener_ = std::make_unique<TaskListener>(*this);
    dds::DataReader* r = subscriber_->create_datareader(orders, factory_.reader_qos(*subscriber_, TopicKind::Stream),
                                                        task_listener_.get(), dds::StatusMask::data_available());
    task_reply_writer_ =
        publisher_->create_datawriter(replies, factory_.writer_qos(*publisher_, TopicKind::Stream), nullptr, dds::StatusMask::none());
    if (!r || !task_reply_writer_) throw TransportError("world: cannot create the live-task endpoints");
    readers_.push_back(r);
  }

  bool write_task_reply(const protocol::wire::TaskReply& sample) override {
    if (!task_reply_writer_) return false;
    mitl_wire::TaskReply w = to_fastdds(sample);
    return task_reply_writer_->write(&w);
  }

  bool write_control(const protocol::wire::Control& sample) override {
    if (!control_writer_) return false;
    mitl_wire::Control c = to_fastdds(sample);
    return control_writer_->write(&c);
  }

  void close() override {
    // Detach listeners before deleting: no callback may run into a half-destroyed adapter.
    for (dds::DataWriter* w : obs_writers_) w->set_listener(nullptr);
    for (dds::DataReader* r : readers_) r->set_listener(nullptr);
    obs_writers_.clear();
    readers_.clear();
    control_writer_ = nullptr;
    task_reply_writer_ = nullptr;
    participant_.reset();
    session_ = nullptr;
    desk_ = nullptr;
  }

 private:
  void take_decisions(std::uint16_t robot, dds::DataReader& reader) {
    mitl_wire::Decision sample;
    dds::SampleInfo info;
    // A sample that does not decode is garbage on the robot's topic: it counts as a flood of
    // it (WorldSession::hears_decision marks it), so that it does not spend the robot's deadline.
    const auto malformed = [&](const dds::SampleInfo& bad) {
      if (session_) (void)session_->hears_decision(robot, participant_of(bad.publication_handle));
    };
    while (take_one(reader, sample, info, malformed) == ReturnCode_t::RETCODE_OK) {
      // Fast DDS 2.9 decodes in take (it has no serialized take, and ignore_participant is
      // unsupported), so the sample info is first seen here: a writer that is not the pinned
      // agent is dropped before conversion.
      if (!info.valid_data || !session_) continue;
      const auto from = participant_of(info.publication_handle);
      if (session_->hears_decision(robot, from)) session_->on_decision(robot, from, to_neutral(sample));
    }
  }

  class TaskListener final : public dds::DataReaderListener {
   public:
    explicit TaskListener(FastDdsWorldAdapter& owner) : owner_(owner) {}
    void on_data_available(dds::DataReader* reader) override { owner_.take_orders(*reader); }

   private:
    FastDdsWorldAdapter& owner_;
  };

  void take_orders(dds::DataReader& reader) {
    mitl_wire::TaskOrder sample;
    dds::SampleInfo info;
    while (take_one(reader, sample, info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && desk_) desk_->on_order(participant_of(info.publication_handle), to_neutral(sample));
    }
  }

  void take_status(std::uint16_t robot, dds::DataReader& reader) {
    mitl_wire::Status sample;
    dds::SampleInfo info;
    while (take_one(reader, sample, info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && session_) session_->on_status(robot, participant_of(info.publication_handle), to_neutral(sample));
    }
  }

  std::vector<std::string> roster_;
  ParticipantFactory factory_;
  protocol::WorldSession* session_ = nullptr;  ///< set by attach(), before any endpoint exists
  std::vector<std::unique_ptr<ReaderListener>> dec_listeners_;
  std::vector<std::unique_ptr<ReaderListener>> status_listeners_;
  std::vector<std::unique_ptr<WriterListener>> obs_listeners_;
  dds::Publisher* publisher_ = nullptr;
  dds::Subscriber* subscriber_ = nullptr;
  std::vector<dds::DataWriter*> obs_writers_;  ///< by robot id
  std::vector<dds::DataReader*> readers_;
  dds::DataWriter* control_writer_ = nullptr;
  protocol::TaskDesk* desk_ = nullptr;  ///< set by attach_desk()
  std::unique_ptr<TaskListener> task_listener_;
  dds::DataWriter* task_reply_writer_ = nullptr;
  // Last member, so destroyed first: everything a listener callback touches outlives the
  // entities even when attach() throws half-way.
  ParticipantPtr participant_;
};

}  // namespace

std::unique_ptr<WorldAdapter> make_fastdds_world(const DdsConfig& config, const std::vector<std::string>& roster) {
  return std::make_unique<FastDdsWorldAdapter>(config, roster);
}

}  // namespace mitl::transport::detail
