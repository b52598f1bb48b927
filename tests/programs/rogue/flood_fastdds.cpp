// The flood written with Fast DDS (flood.hpp): one participant, one writer on the target
// topic with the run's own stream QoS, and a sniffer of one robot's observations for the run
// tag and the tick.
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <thread>
#include <unistd.h>

#include "bad_common.hpp"
#include "dds_util.hpp"
#include "flood.hpp"
#include "mitlPubSubTypes.h"
#include "participant_factory.hpp"

namespace mitl::rogue {
namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;
namespace d = transport::detail;

namespace {

/// What the flood writes, given the sniffed tag and tick.
struct Payload {
  std::uint16_t robot = 0, other = 0;
  protocol::GridSize grid;
  std::uint64_t tag = 0;
  std::uint32_t tick = 0;
  std::string formula;
};

mitl_wire::Decision decision(const Payload& p) {
  mitl_wire::Decision s;
  s.robot(p.robot);
  s.tick(p.tick);
  s.next(detail::cell(p.grid.rows / 2, p.grid.cols / 2));
  s.run_id(p.tag);
  s.outbox().push_back(detail::radio(p.robot, p.other, p.formula));
  return s;
}

mitl_wire::Observation observation(const Payload& p) {
  mitl_wire::Observation s;
  s.robot(p.robot);
  s.tick(p.tick + 1);
  s.cell(detail::cell(p.grid.rows / 2, p.grid.cols / 2));
  s.run_id(p.tag);
  s.inbox().push_back(detail::radio(p.other, p.robot, p.formula));
  return s;
}

mitl_wire::Status status(const Payload& p, std::uint32_t i) {
  mitl_wire::Status s;
  s.robot(p.robot);
  s.pid(static_cast<std::uint32_t>(::getpid()));
  s.state(static_cast<std::uint8_t>(i % 2 == 0 ? protocol::AgentState::Ready : protocol::AgentState::Running));
  s.tick(p.tick);
  s.proof(std::vector<std::uint8_t>(protocol::kMaxProofBytes, static_cast<std::uint8_t>(i)));
  s.vendor(static_cast<std::uint8_t>(protocol::VendorCode::FastDds));
  return s;
}

mitl_wire::Control control(const Payload& p, std::uint32_t i) {
  mitl_wire::Control s;
  s.command(static_cast<std::uint8_t>(i % 2 == 0 ? protocol::ControlCommand::End : protocol::ControlCommand::Start));
  s.tick(p.tick);
  s.run_id(p.tag);
  return s;
}

}  // namespace

FloodReport flood_fastdds(const FloodOptions& o, const std::atomic<bool>& stop) {
  transport::ParticipantFactory factory(o.dds);
  transport::ParticipantPtr participant = factory.create("mitl-rogue-flood");
  const std::string dec_t = d::register_type<mitl_wire::DecisionPubSubType>(*participant);
  const std::string obs_t = d::register_type<mitl_wire::ObservationPubSubType>(*participant);
  const std::string status_t = d::register_type<mitl_wire::StatusPubSubType>(*participant);
  const std::string control_t = d::register_type<mitl_wire::ControlPubSubType>(*participant);
  auto* pub = participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  auto* sub = participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!pub || !sub) throw transport::TransportError("rogue: cannot create the flood's publisher/subscriber");

  const std::uint16_t robot = o.target.robot;
  const std::string& name = o.roster.at(robot);
  // Sniff the observations of the target's robot (robot 0 for control): the tag and tick.
  auto sniff_qos = factory.reader_qos(*sub, transport::TopicKind::Stream);
  dds::Topic* obs_topic = d::make_topic(*participant, d::obs_topic(name), obs_t);
  dds::DataReader* sniffer = sub->create_datareader(obs_topic, sniff_qos);
  const bool latched = o.target.kind == FloodTarget::Kind::Status;
  auto wq = factory.writer_qos(*pub, latched ? transport::TopicKind::Latched : transport::TopicKind::Stream);
  dds::Topic* topic = nullptr;
  switch (o.target.kind) {
    case FloodTarget::Kind::Decision: topic = d::make_topic(*participant, d::dec_topic(name), dec_t); break;
    case FloodTarget::Kind::Observation: topic = obs_topic; break;
    case FloodTarget::Kind::Status: topic = d::make_topic(*participant, d::status_topic(name), status_t); break;
    case FloodTarget::Kind::Control: topic = d::make_topic(*participant, d::kControlTopic, control_t); break;
  }
  dds::DataWriter* writer = pub->create_datawriter(topic, wq);
  if (!sniffer || !writer) throw transport::TransportError("rogue: cannot create the flood's endpoints");

  Payload p;
  p.robot = robot;
  p.other = static_cast<std::uint16_t>((robot + 1) % o.roster.size());
  p.grid = o.grid;
  p.formula = std::string(o.bytes, 'F');
  FloodReport report;
  const auto own = participant->guid().guidPrefix;
  const auto deadline = Clock::now() + o.wait;
  while (!stop.load() && !report.run_seen && Clock::now() < deadline) {
    mitl_wire::Observation seen;
    dds::SampleInfo info;
    while (sniffer->take_next_sample(&seen, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data || info.sample_identity.writer_guid().guidPrefix == own) continue;
      p.tag = seen.run_id();
      p.tick = seen.tick();
      report.run_seen = true;
    }
    if (!report.run_seen) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  report.run_tag = p.tag;

  const auto start = Clock::now();
  for (std::uint32_t i = 0; i < o.count && !stop.load(); ++i) {
    bool ok = false;
    switch (o.target.kind) {
      case FloodTarget::Kind::Decision: {
        auto s = decision(p);
        ok = writer->write(&s);
        break;
      }
      case FloodTarget::Kind::Observation: {
        auto s = observation(p);
        ok = writer->write(&s);
        break;
      }
      case FloodTarget::Kind::Status: {
        auto s = status(p, i);
        ok = writer->write(&s);
        break;
      }
      case FloodTarget::Kind::Control: {
        auto s = control(p, i);
        ok = writer->write(&s);
        break;
      }
    }
    ++(ok ? report.written : report.refused);
  }
  report.elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  // Let the writer's last samples go out before the participant (and its history) goes.
  writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  return report;
}

}  // namespace mitl::rogue
