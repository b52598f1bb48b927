// The flood written with Cyclone DDS (flood.hpp): what an outsider with only idl/mitl.idl and
// idlc would write. Endpoint QoS from transport/cyclone (the run's own), so that they match.
#ifdef MITL_ROGUE_WITH_CYCLONE
#include <dds/dds.h>

#include <thread>
#include <unistd.h>

#include "cyclone_participant.hpp"
#include "cyclone_qos.hpp"
#include "flood.hpp"
// By its directory: the Fast DDS generated mitl.h is on this target's include path too.
#include "cyclone/mitl.h"
#include "mitl/transport/transport_error.hpp"

namespace mitl::rogue {
namespace cy = transport::cyclone;
using Clock = std::chrono::steady_clock;

namespace {

std::string topic_name(const FloodTarget& t, const std::string& robot) {
  switch (t.kind) {
    case FloodTarget::Kind::Decision: return "mitl/dec/" + robot;
    case FloodTarget::Kind::Observation: return "mitl/obs/" + robot;
    case FloodTarget::Kind::Status: return "mitl/status/" + robot;
    case FloodTarget::Kind::Control: return "mitl/control";
  }
  return {};
}

const dds_topic_descriptor_t& descriptor(FloodTarget::Kind k) {
  switch (k) {
    case FloodTarget::Kind::Decision: return mitl_wire_Decision_desc;
    case FloodTarget::Kind::Observation: return mitl_wire_Observation_desc;
    case FloodTarget::Kind::Status: return mitl_wire_Status_desc;
    case FloodTarget::Kind::Control: return mitl_wire_Control_desc;
  }
  return mitl_wire_Control_desc;
}

/// A one-request radio from `sender` to `recipient`; its buffers point into `formula` and
/// `request`, which must outlive every write (nothing here is released by Cyclone).
void one_request(mitl_wire_WireRadio& r, mitl_wire_WireRequest& request, bool& accepted, std::uint16_t sender,
                 std::uint16_t recipient, char* formula) {
  r = {};
  r.sender = sender;
  r.recipient = recipient;
  r.seq = 4242;
  r.kind = 1;
  request = {sender, recipient, formula};
  r.requests._length = r.requests._maximum = 1;
  r.requests._buffer = &request;
  accepted = true;
  r.accepted._length = r.accepted._maximum = 1;
  r.accepted._buffer = &accepted;
}

void check(dds_entity_t e, const char* what) {
  if (e < 0) throw transport::TransportError(std::string("rogue: cyclone refused the flood's ") + what + ": " +
                                             dds_strretcode(e));
}

}  // namespace

FloodReport flood_cyclone(const FloodOptions& o, const std::atomic<bool>& stop) {
  // Not CycloneParticipant: it sets the protocol's MaxSampleSize, under which Cyclone would
  // refuse to send the flood at all. An outsider's Cyclone has no such limit.
  const auto domain_id = static_cast<dds_domainid_t>(o.dds.domain_id);
  const std::string config = cy::CycloneParticipant::built_in_config();
  const dds_entity_t domain = dds_create_domain(domain_id, config.c_str());
  check(domain, "domain");
  struct Deleter {
    dds_entity_t e;
    ~Deleter() { dds_delete(e); }
  } domain_guard{domain};
  const dds_entity_t participant = dds_create_participant(domain_id, nullptr, nullptr);
  check(participant, "participant");
  const auto topic_of = [&](const std::string& topic_name, const dds_topic_descriptor_t& type) {
    const dds_entity_t t = dds_create_topic(participant, &type, topic_name.c_str(), nullptr, nullptr);
    check(t, "topic");
    return t;
  };
  const std::uint16_t robot = o.target.robot;
  const std::string& name = o.roster.at(robot);
  const dds_entity_t obs_topic = topic_of("mitl/obs/" + name, mitl_wire_Observation_desc);
  cy::QosPtr rq = cy::reader_qos(cy::TopicKind::Stream);
  dds_qset_ignorelocal(rq.get(), DDS_IGNORELOCAL_PARTICIPANT);  // not our own flood
  const dds_entity_t sniffer = dds_create_reader(participant, obs_topic, rq.get(), nullptr);
  check(sniffer, "sniffer");
  const bool latched = o.target.kind == FloodTarget::Kind::Status;
  const dds_entity_t topic = o.target.kind == FloodTarget::Kind::Observation
                                 ? obs_topic
                                 : topic_of(topic_name(o.target, name), descriptor(o.target.kind));
  cy::QosPtr wq = cy::writer_qos(latched ? cy::TopicKind::Latched : cy::TopicKind::Stream, o.dds.lease);
  const dds_entity_t writer = dds_create_writer(participant, topic, wq.get(), nullptr);
  check(writer, "writer");

  FloodReport report;
  std::uint64_t tag = 0;
  std::uint32_t tick = 0;
  const auto deadline = Clock::now() + o.wait;
  while (!stop.load() && !report.run_seen && Clock::now() < deadline) {
    void* samples[1] = {nullptr};
    dds_sample_info_t info[1];
    const dds_return_t n = dds_take(sniffer, samples, info, 1, 1);
    if (n > 0 && info[0].valid_data) {
      const auto* seen = static_cast<const mitl_wire_Observation*>(samples[0]);
      tag = seen->run_id;
      tick = seen->tick;
      report.run_seen = true;
    }
    if (n > 0) dds_return_loan(sniffer, samples, n);
    if (!report.run_seen) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  report.run_tag = tag;

  const auto other = static_cast<std::uint16_t>((robot + 1) % o.roster.size());
  std::string formula(o.bytes, 'F');
  mitl_wire_WireRadio radio;
  mitl_wire_WireRequest request;
  bool accepted = true;
  mitl_wire_Decision dec{};
  mitl_wire_Observation obs{};
  std::uint8_t proof[protocol::kMaxProofBytes] = {};
  mitl_wire_Status status{};
  mitl_wire_Control control{};
  const void* sample = nullptr;
  switch (o.target.kind) {
    case FloodTarget::Kind::Decision:
      one_request(radio, request, accepted, robot, other, formula.data());
      dec.robot = robot;
      dec.tick = tick;
      dec.next = {o.grid.rows / 2, o.grid.cols / 2};
      dec.run_id = tag;
      dec.outbox = {1, 1, &radio, false};
      sample = &dec;
      break;
    case FloodTarget::Kind::Observation:
      one_request(radio, request, accepted, other, robot, formula.data());
      obs.robot = robot;
      obs.tick = tick + 1;
      obs.cell = {o.grid.rows / 2, o.grid.cols / 2};
      obs.run_id = tag;
      obs.inbox = {1, 1, &radio, false};
      sample = &obs;
      break;
    case FloodTarget::Kind::Status:
      status.robot = robot;
      status.pid = static_cast<std::uint32_t>(::getpid());
      status.state = static_cast<std::uint8_t>(protocol::AgentState::Running);
      status.tick = tick;
      status.proof = {protocol::kMaxProofBytes, protocol::kMaxProofBytes, proof, false};
      status.vendor = static_cast<std::uint8_t>(protocol::VendorCode::Cyclone);
      sample = &status;
      break;
    case FloodTarget::Kind::Control:
      control.command = static_cast<std::uint8_t>(protocol::ControlCommand::End);
      control.tick = tick;
      control.run_id = tag;
      sample = &control;
      break;
  }
  const auto start = Clock::now();
  for (std::size_t i = 0; i < o.count && !stop.load(); ++i) {
    if (o.target.kind == FloodTarget::Kind::Status) proof[0] = static_cast<std::uint8_t>(i);
    ++(dds_write(writer, sample) == DDS_RETCODE_OK ? report.written : report.refused);
  }
  report.elapsed = std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start);
  dds_wait_for_acks(writer, DDS_SECS(2));
  return report;
}

}  // namespace mitl::rogue

#else  // no Cyclone in this build
#include "flood.hpp"
#include "mitl/transport/transport_error.hpp"

namespace mitl::rogue {
FloodReport flood_cyclone(const FloodOptions&, const std::atomic<bool>&) {
  throw transport::TransportError("rogue: this build has no Cyclone DDS (MITL_WITH_CYCLONE is OFF)");
}
}  // namespace mitl::rogue
#endif
