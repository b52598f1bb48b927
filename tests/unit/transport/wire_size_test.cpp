// protocol::serialized_size() against Fast DDS's own serialization: the readers' byte bounds
// (wire_limits.hpp) are compared with what Fast DDS puts on the wire, so the two must agree to
// the byte, for every shape of sample (random ones here, with every string and sequence length
// and the alignment they cause).
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <random>
#include <string>

#include "fastdds_wire.hpp"
#include "mitl/protocol/wire_limits.hpp"
#include "mitl/protocol/wire_size.hpp"
#include "mitlPubSubTypes.h"

namespace mitl::transport {
namespace {
namespace wire = protocol::wire;
using eprosima::fastrtps::rtps::SerializedPayload_t;

template <class PubSub, class Sample>
std::size_t fastdds_size(Sample sample) {
  PubSub type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  EXPECT_TRUE(type.serialize(&sample, &payload));
  return payload.length;
}

std::string text(std::mt19937& rng, std::size_t max) { return std::string(rng() % (max + 1), 'x'); }

wire::Radio radio(std::mt19937& rng) {
  wire::Radio r;
  r.sender = static_cast<std::uint16_t>(rng());
  r.kind = static_cast<std::uint8_t>(1 + rng() % 2);
  const std::size_t n = rng() % 4;
  for (std::size_t i = 0; i < n; ++i) r.requests.push_back({1, 2, text(rng, 300)});
  for (std::size_t i = 0; i < rng() % 5; ++i) r.accepted.push_back(rng() % 2 == 0);
  return r;
}

TEST(WireSize, EqualsWhatFastDdsSerializesForRandomSamples) {
  std::mt19937 rng(20);
  for (int trial = 0; trial < 300; ++trial) {
    SCOPED_TRACE(trial);
    wire::Observation o;
    o.tick = rng();
    for (std::size_t i = 0; i < rng() % 5; ++i) o.linked.push_back(static_cast<std::uint16_t>(i));
    for (std::size_t i = 0; i < rng() % 4; ++i) o.inbox.push_back(radio(rng));
    o.proof.resize(rng() % 2 == 0 ? 0 : 32);
    o.nonce.resize(rng() % 2 == 0 ? 0 : 16);
    EXPECT_EQ(protocol::serialized_size(o), fastdds_size<mitl_wire::ObservationPubSubType>(detail::to_fastdds(o)));

    wire::Decision d;
    for (std::size_t i = 0; i < rng() % 4; ++i) d.outbox.push_back(radio(rng));
    for (std::size_t i = 0; i < rng() % 3; ++i) {
      wire::Report rep;
      rep.mission = text(rng, 200);
      for (std::size_t j = 0; j < rng() % 3; ++j) rep.requests.push_back(text(rng, 50));
      for (std::size_t j = 0; j < rng() % 3; ++j) rep.outcomes.push_back({false, 2, text(rng, 80)});
      d.reports.push_back(rep);
    }
    for (std::size_t i = 0; i < rng() % 6; ++i) d.moves.push_back({static_cast<std::uint32_t>(i), {1, 1}});
    EXPECT_EQ(protocol::serialized_size(d), fastdds_size<mitl_wire::DecisionPubSubType>(detail::to_fastdds(d)));

    wire::Status st;
    st.proof.resize(rng() % 2 == 0 ? 0 : 32);
    st.nonce.resize(16);
    st.answers.resize(rng() % 2 == 0 ? 0 : 16);
    EXPECT_EQ(protocol::serialized_size(st), fastdds_size<mitl_wire::StatusPubSubType>(detail::to_fastdds(st)));
    EXPECT_LE(protocol::serialized_size(st), protocol::kMaxStatusSampleBytes);
  }
}

}  // namespace
}  // namespace mitl::transport
