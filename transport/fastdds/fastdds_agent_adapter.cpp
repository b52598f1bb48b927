// One agent's participant over Fast DDS: entities, QoS, listeners and sample copies only. Every
// rule (which world to follow, which observations count, Ready, the end) is AgentSession's.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "adapter.hpp"
#include "dds_util.hpp"
#include "fastdds_wire.hpp"
#include "mitl/base/error.hpp"
#include "mitlPubSubTypes.h"
#include "participant_factory.hpp"
#include "run_entities.hpp"

namespace mitl::transport::detail {
namespace {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

class FastDdsAgentAdapter final : public AgentAdapter {
 public:
  /// The world's observations for us. A listener per endpoint, so no callback compares
  /// pointers: Fast DDS may report a match from inside create_datareader(), before it returns.
  class ObsListener final : public dds::DataReaderListener {
   public:
    explicit ObsListener(FastDdsAgentAdapter& owner) : owner_(owner) {}
    void on_data_available(dds::DataReader* reader) override { owner_.take_observations(*reader); }
    void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
      if (owner_.session_) owner_.session_->on_observation_writer(endpoint_of(s.last_publication_handle), s.current_count_change);
    }
    void on_liveliness_changed(dds::DataReader*, const dds::LivelinessChangedStatus& s) override {
      if (owner_.session_) {
        owner_.session_->on_observation_writer_liveliness(endpoint_of(s.last_publication_handle), s.alive_count_change,
                                                          s.not_alive_count_change);
      }
    }

   private:
    FastDdsAgentAdapter& owner_;
  };

  class ControlListener final : public dds::DataReaderListener {
   public:
    explicit ControlListener(FastDdsAgentAdapter& owner) : owner_(owner) {}
    void on_data_available(dds::DataReader* reader) override { owner_.take_control(*reader); }
    void on_subscription_matched(dds::DataReader*, const dds::SubscriptionMatchedStatus& s) override {
      if (owner_.session_) owner_.session_->on_control_writer(endpoint_of(s.last_publication_handle), s.current_count_change);
    }

   private:
    FastDdsAgentAdapter& owner_;
  };

  class DecisionListener final : public dds::DataWriterListener {
   public:
    explicit DecisionListener(FastDdsAgentAdapter& owner) : owner_(owner) {}
    void on_publication_matched(dds::DataWriter*, const dds::PublicationMatchedStatus& s) override {
      if (owner_.session_) owner_.session_->on_decision_reader(endpoint_of(s.last_subscription_handle), s.current_count_change);
    }

   private:
    FastDdsAgentAdapter& owner_;
  };

  FastDdsAgentAdapter(const DdsConfig& config, const std::vector<std::string>& roster, const std::string& robot)
      : robot_(robot), factory_(config), obs_listener_(*this), control_listener_(*this), dec_listener_(*this) {
    bool known = false;
    for (const std::string& r : roster) known = known || r == robot;
    if (!known) throw InvalidArgument("agent: robot '" + robot + "' is not in the roster");
    participant_ = factory_.create("mitl-agent-" + robot);
  }

  ~FastDdsAgentAdapter() override { close(); }

  [[nodiscard]] protocol::ParticipantId self() const override { return participant_id(participant_->guid().guidPrefix); }

  void attach(protocol::AgentSession& session) override {
    session_ = &session;
    const RunEntities e = create_run_entities(*participant_, "agent");
    const dds::StatusMask mask = dds::StatusMask::data_available() << dds::StatusMask::subscription_matched()
                                 << dds::StatusMask::liveliness_changed();
    auto* obs = make_topic(*participant_, obs_topic(robot_), e.obs_type);
    auto* dec = make_topic(*participant_, dec_topic(robot_), e.dec_type);
    auto* status = make_topic(*participant_, status_topic(robot_), e.status_type);
    auto* control = make_topic(*participant_, kControlTopic, e.control_type);
    dec_writer_ = e.publisher->create_datawriter(dec, factory_.writer_qos(*e.publisher, TopicKind::Stream), &dec_listener_,
                                                 dds::StatusMask::publication_matched());
    status_writer_ = e.publisher->create_datawriter(status, factory_.writer_qos(*e.publisher, TopicKind::Latched),
                                                    nullptr, dds::StatusMask::none());
    obs_reader_ =
        e.subscriber->create_datareader(obs, factory_.reader_qos(*e.subscriber, TopicKind::Stream), &obs_listener_, mask);
    control_reader_ = e.subscriber->create_datareader(
        control, factory_.reader_qos(*e.subscriber, TopicKind::Stream), &control_listener_,
        dds::StatusMask::data_available() << dds::StatusMask::subscription_matched());
    if (!obs_reader_ || !control_reader_ || !dec_writer_ || !status_writer_) {
      throw TransportError("agent: cannot create the endpoints of robot " + robot_);
    }
  }

  bool write_decision(const protocol::wire::Decision& sample) override {
    if (!dec_writer_) return false;
    mitl_wire::Decision w = to_fastdds(sample);
    return dec_writer_->write(&w);
  }

  bool write_status(const protocol::wire::Status& sample) override {
    if (!status_writer_) return false;
    mitl_wire::Status w = to_fastdds(sample);
    return status_writer_->write(&w);
  }

  void flush(std::chrono::milliseconds timeout) override {
    for (dds::DataWriter* w : {dec_writer_, status_writer_}) {
      if (w) (void)w->wait_for_acknowledgments(to_dds(timeout));
    }
  }

  void close() override {
    if (obs_reader_) obs_reader_->set_listener(nullptr);
    if (control_reader_) control_reader_->set_listener(nullptr);
    if (dec_writer_) dec_writer_->set_listener(nullptr);
    obs_reader_ = control_reader_ = nullptr;
    dec_writer_ = status_writer_ = nullptr;
    participant_.reset();
    session_ = nullptr;
  }

 private:
  void take_observations(dds::DataReader& reader) {
    mitl_wire::Observation sample;
    dds::SampleInfo info;
    // Garbage on our topic is a flood like any foreign sample: hears_observation() tells the
    // world (a Flooded status) when it is not the world's.
    const auto malformed = [&](const dds::SampleInfo& bad) {
      if (session_) (void)session_->hears_observation(participant_of(bad.publication_handle));
    };
    while (take_one(reader, sample, info, malformed) == ReturnCode_t::RETCODE_OK) {
      // As in the world's adapter: Fast DDS decodes in take, so the writer is checked before
      // conversion.
      if (!info.valid_data || !session_) continue;
      const auto from = participant_of(info.publication_handle);
      if (session_->hears_observation(from)) session_->on_observation(from, to_neutral(sample));
    }
  }

  void take_control(dds::DataReader& reader) {
    mitl_wire::Control sample;
    dds::SampleInfo info;
    while (take_one(reader, sample, info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || !session_) continue;
      const auto from = participant_of(info.publication_handle);
      if (session_->hears_control(from)) session_->on_control(from, to_neutral(sample));
    }
  }

  std::string robot_;
  ParticipantFactory factory_;
  protocol::AgentSession* session_ = nullptr;
  ObsListener obs_listener_;
  ControlListener control_listener_;
  DecisionListener dec_listener_;
  dds::DataReader* obs_reader_ = nullptr;
  dds::DataReader* control_reader_ = nullptr;
  dds::DataWriter* dec_writer_ = nullptr;
  dds::DataWriter* status_writer_ = nullptr;
  // Last member, so destroyed first (see the world adapter).
  ParticipantPtr participant_;
};

}  // namespace

std::unique_ptr<AgentAdapter> make_fastdds_agent(const DdsConfig& config, const std::vector<std::string>& roster,
                                                 const std::string& robot) {
  return std::make_unique<FastDdsAgentAdapter>(config, roster, robot);
}

}  // namespace mitl::transport::detail
