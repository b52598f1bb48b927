// libFuzzer target for what a rogue participant can put on the wire: the first byte picks a wire
// type (Observation, Decision, Status, Control), the rest is the CDR payload as Fast DDS would
// hand it to the reader. Deserializing through GuardedType never throws, and whatever
// deserializes and passes convert() re-encodes (convert back, serialize, deserialize, convert) to
// an equal core message: validation accepts nothing it cannot represent.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "dds_util.hpp"
#include "fastdds_wire.hpp"
#include "mitl/protocol/convert.hpp"
#include "mitlPubSubTypes.h"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;
using namespace mitl::transport;
using namespace mitl::protocol;

const Roster kRoster({"R0", "R1", "R2", "R3"});
constexpr GridSize kGrid{20, 20};
constexpr std::uint64_t kRun = 0x5eed;

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "wire_fuzz: %s\n", what);
  std::abort();
}

template <class PubSubType>
bool deserialize(const std::uint8_t* data, std::size_t size, typename PubSubType::type& out) {
  static detail::GuardedType<PubSubType> type;
  SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  std::copy(data, data + size, payload.data);
  payload.length = static_cast<std::uint32_t>(size);
  return type.deserialize(&payload, &out);
}

template <class PubSubType>
typename PubSubType::type reencode(typename PubSubType::type wire) {
  PubSubType type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&wire)());
  if (!type.serialize(&wire, &payload)) fail("an accepted sample does not serialize");
  typename PubSubType::type back;
  if (!deserialize<PubSubType>(payload.data, payload.length, back)) fail("a serialized sample does not deserialize");
  return back;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t kind = data[0] % 4;
  ++data;
  --size;
  const std::uint16_t robot = 1;
  const Inbound in{kRoster, kGrid, robot, kRun, TickRange{}};
  const Outbound out{kRoster, robot, kRun};
  if (kind == 0) {
    mitl_wire::Observation w;
    if (!deserialize<mitl_wire::ObservationPubSubType>(data, size, w)) return 0;
    auto o = convert(detail::to_neutral(w), in);
    if (!o) return 0;
    auto again = convert(detail::to_neutral(reencode<mitl_wire::ObservationPubSubType>(detail::to_fastdds(convert(*o, out)))), in);
    if (!again || !(*again == *o)) {
      fail("an accepted observation does not survive a round trip");
    }
  } else if (kind == 1) {
    mitl_wire::Decision w;
    if (!deserialize<mitl_wire::DecisionPubSubType>(data, size, w)) return 0;
    auto d = convert(detail::to_neutral(w), in);
    if (!d) return 0;
    auto again = convert(detail::to_neutral(reencode<mitl_wire::DecisionPubSubType>(detail::to_fastdds(convert(*d, out)))), in);
    if (!again || !(*again == *d)) {
      fail("an accepted decision does not survive a round trip");
    }
  } else if (kind == 2) {
    mitl_wire::Status w;
    (void)deserialize<mitl_wire::StatusPubSubType>(data, size, w);
  } else {
    mitl_wire::Control w;
    (void)deserialize<mitl_wire::ControlPubSubType>(data, size, w);
  }
  return 0;
}
