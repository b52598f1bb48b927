#pragma once
/// \file dds_util.hpp
/// Small helpers shared by the bus, the link and the benchmark (private to transport/).
#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <string>

#include "mitl/transport/participant_factory.hpp"

namespace mitl::transport::detail {

/// Topic names of the relay pattern (DESIGN.md §3): per robot, only the world writes "obs" and
/// only that robot reads it; only that robot writes "dec" and "status" and only the world reads.
inline std::string obs_topic(const std::string& robot) { return "mitl/obs/" + robot; }
inline std::string dec_topic(const std::string& robot) { return "mitl/dec/" + robot; }
inline std::string status_topic(const std::string& robot) { return "mitl/status/" + robot; }
inline const std::string kControlTopic = "mitl/control";

/// Registers PubSubType T with `participant` (idempotent) and returns its type name.
template <class PubSubType>
std::string register_type(eprosima::fastdds::dds::DomainParticipant& participant) {
  eprosima::fastdds::dds::TypeSupport type(new PubSubType());
  // No type information on the wire: Cyclone 0.10 refuses it and then matches nothing
  // (shared/notes/dds.md). It also keeps discovery traffic small.
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(false);
  const std::string name = type.get_type_name();
  if (type.register_type(&participant) != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK &&
      participant.find_type(name).empty()) {
    throw TransportError("cannot register DDS type " + name);
  }
  return name;
}

/// Finds or creates topic `name` of type `type` (a participant may create a topic once).
inline eprosima::fastdds::dds::Topic* make_topic(eprosima::fastdds::dds::DomainParticipant& participant,
                                                 const std::string& name, const std::string& type) {
  auto* topic = participant.create_topic(name, type, eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (!topic) throw TransportError("cannot create DDS topic " + name);
  return topic;
}

/// Converts a millisecond count to DDS Duration_t.
inline eprosima::fastrtps::Duration_t to_dds(std::chrono::milliseconds ms) {
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ms.count() / 1000),
                                        static_cast<std::uint32_t>((ms.count() % 1000) * 1'000'000));
}

}  // namespace mitl::transport::detail
