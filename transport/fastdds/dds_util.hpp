#pragma once
/// \file dds_util.hpp
/// Small helpers shared by the bus, the link and the benchmark (private to transport/).
#include <chrono>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <string>

#include <fastdds/rtps/common/Guid.h>
#include <fastdds/rtps/common/InstanceHandle.h>

#include "mitl/protocol/participant_id.hpp"
#include "mitl/protocol/log.hpp"
#include "mitlPubSubTypes.h"
#include "mitl/protocol/wire_limits.hpp"
#include "participant_factory.hpp"
#include <type_traits>

namespace mitl::transport::detail {

/// Topic names of the relay pattern (docs/design.md §3a): per robot, only the world writes "obs" and
/// only that robot reads it; only that robot writes "dec" and "status" and only the world reads.
inline std::string obs_topic(const std::string& robot) { return "mitl/obs/" + robot; }
inline std::string dec_topic(const std::string& robot) { return "mitl/dec/" + robot; }
inline std::string status_topic(const std::string& robot) { return "mitl/status/" + robot; }
inline const std::string kControlTopic = "mitl/control";
/// Live tasks (protocol/task_desk.hpp): operators write orders, the world replies.
inline const std::string kTaskTopic = "mitl/task";
inline const std::string kTaskReplyTopic = "mitl/task_reply";

using protocol::log_limited;
using protocol::log_line;

/// The vendor-neutral id of the remote endpoint behind `handle` (its GUID).
inline protocol::EndpointId endpoint_of(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  const eprosima::fastrtps::rtps::GUID_t guid = eprosima::fastrtps::rtps::iHandle2GUID(handle);
  protocol::EndpointId id;
  for (std::size_t i = 0; i < 12; ++i) id.bytes[i] = guid.guidPrefix.value[i];
  for (std::size_t i = 0; i < 4; ++i) id.bytes[12 + i] = guid.entityId.value[i];
  return id;
}

/// The participant (GUID prefix) of a remote endpoint or sample writer.
inline protocol::ParticipantId participant_of(const eprosima::fastrtps::rtps::InstanceHandle_t& handle) {
  return endpoint_of(handle).participant();
}

/// The vendor-neutral id of a local participant's GUID prefix.
inline protocol::ParticipantId participant_id(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  protocol::ParticipantId id;
  for (std::size_t i = 0; i < 12; ++i) id.bytes[i] = prefix.value[i];
  return id;
}

/// Set by GuardedType::deserialize when a payload does not deserialize; per thread, because
/// Fast DDS deserializes inside take_next_sample() on the caller's thread.
inline bool& deserialize_failed() {
  thread_local bool failed = false;
  return failed;
}

/// A generated PubSubType whose deserialize() never throws. fastddsgen's catches only
/// NotEnoughMemoryException, but Fast-CDR also throws BadParamException (a boolean byte other
/// than 0 or 1, an unknown encapsulation): a rogue participant's payload would unwind through
/// Fast DDS's receive thread into std::terminate. Fast DDS 2.9 also ignores deserialize()'s
/// result and hands the half-filled sample out as valid data, hence deserialize_failed().
/// The largest payload a reader of `PubSubType` takes in (wire_limits.hpp); the generated bound
/// for types without one of ours (the benchmark's Ping).
template <class PubSubType>
std::uint32_t payload_cap(std::uint32_t generated) {
  if constexpr (std::is_same_v<PubSubType, mitl_wire::DecisionPubSubType> ||
                std::is_same_v<PubSubType, mitl_wire::ObservationPubSubType>) {
    return static_cast<std::uint32_t>(protocol::kMaxStreamSampleBytes);
  } else if constexpr (std::is_same_v<PubSubType, mitl_wire::StatusPubSubType>) {
    return static_cast<std::uint32_t>(protocol::kMaxStatusSampleBytes);
  } else if constexpr (std::is_same_v<PubSubType, mitl_wire::ControlPubSubType>) {
    return static_cast<std::uint32_t>(protocol::kMaxControlSampleBytes);
  } else if constexpr (std::is_same_v<PubSubType, mitl_wire::TaskOrderPubSubType> ||
                       std::is_same_v<PubSubType, mitl_wire::TaskReplyPubSubType>) {
    return static_cast<std::uint32_t>(protocol::kMaxTaskSampleBytes);
  } else {
    return generated;
  }
}

/// Also carries the protocol's payload bound as the type size (payload_cap): readers keep
/// their samples in a preallocated pool of that size (participant_factory.cpp), and Fast DDS
/// refuses a larger sample, or the first fragment of one, before it reserves anything for it.
template <class PubSubType>
class GuardedType final : public PubSubType {
 public:
  GuardedType() { this->m_typeSize = payload_cap<PubSubType>(this->m_typeSize); }
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    bool ok = false;
    try {
      ok = PubSubType::deserialize(payload, data);
    } catch (const std::exception&) {
      ok = false;
    } catch (...) {
      ok = false;
    }
    if (!ok) deserialize_failed() = true;
    return ok;
  }
};

/// The log line for a sample whose payload did not deserialize (rate-limited per topic).
inline void log_malformed(eprosima::fastdds::dds::DataReader& reader, const eprosima::fastdds::dds::SampleInfo& info) {
  const std::string topic = reader.get_topicdescription()->get_name();
  log_limited("malformed-" + topic, "rejected a sample on " + topic + " from participant " +
                                        participant_of(info.publication_handle).hex() +
                                        ": its payload does not deserialize");
}

/// take_next_sample() into a fresh `sample` (no field of an earlier sample survives a failed
/// deserialization), skipping and logging samples whose payload did not deserialize; each of
/// those is also shown to `malformed` (with its sample info), when given.
template <class Sample, class OnMalformed = std::nullptr_t>
eprosima::fastrtps::types::ReturnCode_t take_one(eprosima::fastdds::dds::DataReader& reader, Sample& sample,
                                                 eprosima::fastdds::dds::SampleInfo& info,
                                                 const OnMalformed& malformed = nullptr) {
  for (;;) {
    sample = Sample{};
    deserialize_failed() = false;
    const auto rc = reader.take_next_sample(&sample, &info);
    if (rc != eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK || !deserialize_failed()) return rc;
    log_malformed(reader, info);
    if constexpr (!std::is_same_v<OnMalformed, std::nullptr_t>) malformed(info);
  }
}

/// Registers PubSubType T (guarded, see GuardedType) with `participant` (idempotent) and returns
/// its type name.
template <class PubSubType>
std::string register_type(eprosima::fastdds::dds::DomainParticipant& participant) {
  eprosima::fastdds::dds::TypeSupport type(new GuardedType<PubSubType>());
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
