// mitl-rogue's cross-run replay (replay.hpp), with Fast DDS.
#include "replay.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "dds_util.hpp"
#include "mitl/base/error.hpp"
#include "mitl/protocol/wire_limits.hpp"
#include "mitlPubSubTypes.h"
#include "participant_factory.hpp"

namespace mitl::rogue {
namespace dds = eprosima::fastdds::dds;
namespace d = transport::detail;
using eprosima::fastrtps::rtps::SerializedPayload_t;
using eprosima::fastrtps::types::ReturnCode_t;
using Clock = std::chrono::steady_clock;

namespace {

/// One recorded sample: "status" or "obs", the robot, the writer's prefix, the CDR payload.
struct Recorded {
  std::string kind;
  std::size_t robot = 0;
  protocol::ParticipantId prefix;
  std::vector<unsigned char> payload;
};

std::string hex(const unsigned char* p, std::size_t n) {
  static const char* digits = "0123456789abcdef";
  std::string out;
  for (std::size_t i = 0; i < n; ++i) {
    out.push_back(digits[p[i] >> 4]);
    out.push_back(digits[p[i] & 15]);
  }
  return out;
}

std::vector<unsigned char> unhex(const std::string& s) {
  if (s.size() % 2 != 0) throw InvalidArgument("replay file: odd hex length");
  std::vector<unsigned char> out;
  for (std::size_t i = 0; i < s.size(); i += 2) out.push_back(static_cast<unsigned char>(std::stoi(s.substr(i, 2), nullptr, 16)));
  return out;
}

template <class PubSub, class Sample>
std::vector<unsigned char> serialize(Sample sample) {
  PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) throw InvalidArgument("rogue: a recorded sample does not serialize");
  return {payload.data, payload.data + payload.length};
}

template <class PubSub, class Sample>
Sample deserialize(const std::vector<unsigned char>& bytes) {
  PubSub type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  Sample s;
  if (!type.deserialize(&payload, &s)) throw InvalidArgument("replay file: a sample does not deserialize");
  return s;
}

/// Several participants in one process: as in rogue.cpp, no intraprocess delivery (Fast DDS
/// 2.9.1 deadlocks two participants' liveliness otherwise).
void no_intraprocess() {
  eprosima::fastrtps::LibrarySettingsAttributes library;
  library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);
}

}  // namespace

std::string record_run(const ReplayOptions& o, const std::atomic<bool>& stop) {
  no_intraprocess();
  transport::ParticipantFactory factory(o.dds);
  transport::ParticipantPtr p = factory.create("mitl-rogue-recorder");
  const std::string obs_t = d::register_type<mitl_wire::ObservationPubSubType>(*p);
  const std::string status_t = d::register_type<mitl_wire::StatusPubSubType>(*p);
  auto* sub = p->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (!sub) throw transport::TransportError("rogue: cannot create the recorder's subscriber");
  std::vector<dds::DataReader*> status_readers, obs_readers;
  for (const std::string& name : o.roster) {
    status_readers.push_back(sub->create_datareader(d::make_topic(*p, d::status_topic(name), status_t),
                                                    factory.reader_qos(*sub, transport::TopicKind::Latched)));
    obs_readers.push_back(sub->create_datareader(d::make_topic(*p, d::obs_topic(name), obs_t),
                                                 factory.reader_qos(*sub, transport::TopicKind::Stream)));
    if (!status_readers.back() || !obs_readers.back()) throw transport::TransportError("rogue: cannot create a recorder reader");
  }
  std::map<std::pair<std::string, std::size_t>, Recorded> kept;  // the first of each (kind, robot)
  const auto end = Clock::now() + o.duration;
  while (!stop.load() && Clock::now() < end) {
    for (std::size_t r = 0; r < o.roster.size(); ++r) {
      mitl_wire::Status st;
      dds::SampleInfo info;
      while (status_readers[r]->take_next_sample(&st, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || st.proof().empty() || st.answers().empty()) continue;  // no claim
        kept.try_emplace({"status", r}, Recorded{"status", r, d::participant_of(info.publication_handle),
                                                  serialize<mitl_wire::StatusPubSubType>(st)});
      }
      mitl_wire::Observation ob;
      while (obs_readers[r]->take_next_sample(&ob, &info) == ReturnCode_t::RETCODE_OK) {
        if (!info.valid_data || ob.status() != static_cast<std::uint8_t>(protocol::ObservationStatus::Running)) continue;
        kept.try_emplace({"obs", r}, Recorded{"obs", r, d::participant_of(info.publication_handle),
                                               serialize<mitl_wire::ObservationPubSubType>(ob)});
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::ofstream out(o.file);
  std::size_t statuses = 0, observations = 0;
  for (const auto& [key, rec] : kept) {
    out << rec.kind << ' ' << rec.robot << ' ' << rec.prefix.hex() << ' ' << hex(rec.payload.data(), rec.payload.size())
        << '\n';
    ++(rec.kind == "status" ? statuses : observations);
  }
  if (!out) throw InvalidArgument("rogue: cannot write " + o.file);
  return "mitl-rogue: recorded " + std::to_string(statuses) + " claims and " + std::to_string(observations) +
         " observations";
}

std::string replay_run(const ReplayOptions& o, const std::atomic<bool>& stop) {
  std::ifstream in(o.file);
  if (!in) throw InvalidArgument("rogue: cannot read " + o.file);
  std::vector<Recorded> records;
  for (std::string line; std::getline(in, line);) {
    std::istringstream fields(line);
    Recorded r;
    std::string prefix, payload;
    if (!(fields >> r.kind >> r.robot >> prefix >> payload) || (r.kind != "status" && r.kind != "obs") ||
        r.robot >= o.roster.size() || prefix.size() != 24) {
      throw InvalidArgument("replay file " + o.file + ": malformed line");
    }
    const auto bytes = unhex(prefix);
    std::copy(bytes.begin(), bytes.end(), r.prefix.bytes.begin());
    r.payload = unhex(payload);
    records.push_back(std::move(r));
  }
  no_intraprocess();
  transport::ParticipantFactory factory(o.dds);
  // One participant per recorded prefix, with that prefix.
  struct Impostor {
    transport::ParticipantPtr participant;
    dds::Publisher* pub = nullptr;
    dds::Subscriber* sub = nullptr;
  };
  std::map<std::string, Impostor> impostors;
  std::vector<std::pair<dds::DataWriter*, mitl_wire::Observation>> observations;
  std::size_t claims = 0;
  for (const Recorded& r : records) {
    Impostor& who = impostors[r.prefix.hex()];
    if (!who.participant) {
      who.participant = factory.create("mitl-rogue-replay", transport::DiscoveryRole::Member, r.prefix);
      d::register_type<mitl_wire::ObservationPubSubType>(*who.participant);
      d::register_type<mitl_wire::StatusPubSubType>(*who.participant);
      d::register_type<mitl_wire::DecisionPubSubType>(*who.participant);
      who.pub = who.participant->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
      who.sub = who.participant->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
      if (!who.pub || !who.sub) throw transport::TransportError("rogue: cannot create a replaying participant");
    }
    auto& part = *who.participant;
    const std::string& name = o.roster[r.robot];
    const std::string obs_t = mitl_wire::ObservationPubSubType().getName();
    if (r.kind == "status") {
      // As the robot's agent: the claim (latched), a decision writer and an observation reader,
      // so that the world sees the claimant matched both ways.
      auto* status = who.pub->create_datawriter(
          d::make_topic(part, d::status_topic(name), mitl_wire::StatusPubSubType().getName()),
          factory.writer_qos(*who.pub, transport::TopicKind::Latched));
      auto* dec = who.pub->create_datawriter(
          d::make_topic(part, d::dec_topic(name), mitl_wire::DecisionPubSubType().getName()),
          factory.writer_qos(*who.pub, transport::TopicKind::Stream));
      auto* obs = who.sub->create_datareader(d::make_topic(part, d::obs_topic(name), obs_t),
                                             factory.reader_qos(*who.sub, transport::TopicKind::Stream));
      if (!status || !dec || !obs) throw transport::TransportError("rogue: cannot create a replayed agent");
      auto sample = deserialize<mitl_wire::StatusPubSubType, mitl_wire::Status>(r.payload);
      if (status->write(&sample)) ++claims;
    } else {
      auto* w = who.pub->create_datawriter(d::make_topic(part, d::obs_topic(name), obs_t),
                                           factory.writer_qos(*who.pub, transport::TopicKind::Stream));
      if (!w) throw transport::TransportError("rogue: cannot create a replayed world writer");
      observations.emplace_back(w, deserialize<mitl_wire::ObservationPubSubType, mitl_wire::Observation>(r.payload));
    }
  }
  std::uint64_t sent = 0;
  const auto end = Clock::now() + o.duration;
  while (!stop.load() && Clock::now() < end) {
    for (auto& [w, sample] : observations) sent += w->write(&sample) ? 1 : 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Deleting these participants hung now and then (1 run in 2 after a run over Cyclone; not
  // analysed): give it 3 s, then leave without it. They are UDP-only (ParticipantFactory), so
  // nothing is left behind in /dev/shm.
  std::cout << "mitl-rogue: replayed " << claims << " claims and " << sent << " observations from "
            << impostors.size() << " participants with recorded prefixes" << std::endl;
  std::thread([] {
    std::this_thread::sleep_for(std::chrono::seconds(3));
    std::_Exit(0);
  }).detach();
  return "mitl-rogue: replayed " + std::to_string(claims) + " claims and " + std::to_string(sent) +
         " observations from " + std::to_string(impostors.size()) + " participants with recorded prefixes";
}

}  // namespace mitl::rogue
