// The operator's participant over Fast DDS (mitl/transport/dds_operator.hpp): entities and
// sample copies only; the rules are protocol::TaskOperator's.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>

#include "dds_util.hpp"
#include "fastdds_wire.hpp"
#include "mitl/protocol/run_proof.hpp"
#include "mitl/protocol/task_desk.hpp"
#include "mitl/transport/dds_operator.hpp"
#include "mitlPubSubTypes.h"
#include "participant_factory.hpp"
#include "run_entities.hpp"

namespace mitl::transport {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

struct DdsOperator::Impl final : protocol::OperatorWire, dds::DataReaderListener {
  Impl(const DdsConfig& config, std::vector<std::string> roster, protocol::RunSecret secret) : factory(config) {
    participant = factory.create("mitl-operator");
    const detail::RunEntities e = detail::create_run_entities(*participant, "operator");
    auto* orders = detail::make_topic(*participant, detail::kTaskTopic, e.task_order_type);
    auto* replies = detail::make_topic(*participant, detail::kTaskReplyTopic, e.task_reply_type);
    op = std::make_unique<protocol::TaskOperator>(
        protocol::TaskOperatorOptions{std::move(roster), secret, detail::participant_id(participant->guid().guidPrefix),
                                      protocol::fresh_nonce(), std::chrono::milliseconds(200)},
        *this);
    reader = e.subscriber->create_datareader(replies, factory.reader_qos(*e.subscriber, TopicKind::Stream), this,
                                             dds::StatusMask::data_available());
    writer = e.publisher->create_datawriter(orders, factory.writer_qos(*e.publisher, TopicKind::Stream), nullptr,
                                            dds::StatusMask::none());
    if (!reader || !writer) throw TransportError("operator: cannot create the live-task endpoints");
  }
  ~Impl() override {
    if (reader) reader->set_listener(nullptr);
  }

  bool write_task_order(const protocol::wire::TaskOrder& sample) override {
    mitl_wire::TaskOrder w = detail::to_fastdds(sample);
    return writer->write(&w);
  }

  void on_data_available(dds::DataReader* r) override {
    mitl_wire::TaskReply sample;
    dds::SampleInfo info;
    while (detail::take_one(*r, sample, info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data && op) op->on_reply(detail::participant_of(info.publication_handle), detail::to_neutral(sample));
    }
  }

  ParticipantFactory factory;
  std::unique_ptr<protocol::TaskOperator> op;
  dds::DataReader* reader = nullptr;
  dds::DataWriter* writer = nullptr;
  ParticipantPtr participant;  // last: destroyed first
};

DdsOperator::DdsOperator(const DdsConfig& config, std::vector<std::string> roster, protocol::RunSecret secret)
    : impl_(std::make_unique<Impl>(config, std::move(roster), secret)) {}
DdsOperator::~DdsOperator() = default;

Result<Tick, std::string> DdsOperator::give(const std::string& robot, const std::string& mission,
                                            std::chrono::milliseconds timeout) {
  return impl_->op->give(robot, mission, timeout);
}

}  // namespace mitl::transport
