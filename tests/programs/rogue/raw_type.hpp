#pragma once
/// \file raw_type.hpp
/// A Fast DDS type that impersonates a real wire type but carries opaque bytes, so that
/// mitl-rogue can put any payload on a topic and the peer's generated deserializer has to
/// cope with it. Registered in a participant of its own: a participant knows a type name once.
#include <cstdint>
#include <cstring>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <functional>
#include <vector>

namespace mitl::rogue {

/// One payload as it goes on the wire: the 4-byte encapsulation header included.
struct RawSample {
  std::vector<std::uint8_t> bytes;
  std::uint16_t key = 0;  ///< the robot id the sample is published under (keyed types only)
};

/// Serializes `sample` exactly as the generated PubSub type does (header included). By value:
/// the generated serialize() takes a non-const pointer.
template <class PubSub>
std::vector<std::uint8_t> serialize_real(typename PubSub::type sample) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) return {};
  return {payload.data, payload.data + payload.length};
}

/// Decodes bytes with the generated PubSub type. Never throws: false for anything the
/// generated code rejects or throws on (the rogue reads its own peers' garbage too).
template <class PubSub>
bool deserialize_real(const std::vector<std::uint8_t>& bytes, typename PubSub::type& out) {
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  try {
    return type.deserialize(&payload, &out);
  } catch (...) {
    return false;
  }
}

/// Same name, size bound and key kind as PubSub; serialize() writes RawSample::bytes verbatim
/// and deserialize() copies the payload into a RawSample. Key hashes are computed by the real
/// type, so a raw sample lands in the same instance as a real sample of that robot.
template <class PubSub>
class RawType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  RawType() {
    setName(real_.getName());
    m_typeSize = real_.m_typeSize;
    m_isGetKeyDefined = real_.m_isGetKeyDefined;
  }

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    const auto& raw = *static_cast<const RawSample*>(data);
    if (raw.bytes.size() > payload->max_size) return false;
    if (!raw.bytes.empty()) std::memcpy(payload->data, raw.bytes.data(), raw.bytes.size());
    payload->length = static_cast<std::uint32_t>(raw.bytes.size());
    payload->encapsulation = CDR_LE;
    return true;
  }

  /// Copies the payload, or nothing when it is over kMaxReadBytes: the rogue reads only to sniff
  /// run ids and ticks, and copying its own 10 MB samples back would only cost CPU.
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    auto& raw = *static_cast<RawSample*>(data);
    if (payload->length > kMaxReadBytes) {
      raw.bytes.clear();
    } else {
      raw.bytes.assign(payload->data, payload->data + payload->length);
    }
    return true;
  }

  static constexpr std::uint32_t kMaxReadBytes = 64 * 1024;

  std::function<std::uint32_t()> getSerializedSizeProvider(void* data) override {
    return [data] { return static_cast<std::uint32_t>(static_cast<const RawSample*>(data)->bytes.size()); };
  }

  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }

  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override {
    if constexpr (requires(typename PubSub::type t) { t.robot(std::uint16_t{}); }) {
      typename PubSub::type keyed;
      keyed.robot(static_cast<const RawSample*>(data)->key);
      return real_.getKey(&keyed, handle, force_md5);
    } else {
      return false;
    }
  }

 private:
  PubSub real_;
};

}  // namespace mitl::rogue
