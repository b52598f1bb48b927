// GuardedType: a payload that Fast-CDR refuses with an exception other than
// NotEnoughMemoryException (which fastddsgen's code alone catches) must come back as a failed
// deserialization, not as an exception unwinding through Fast DDS's receive thread.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <random>
#include <vector>

#include "dds_util.hpp"
#include "mitlPubSubTypes.h"

namespace mitl::transport {
namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

mitl_wire::Decision decision_with_ack(bool accepted) {
  mitl_wire::Decision d;
  d.robot(1);
  d.tick(5);
  d.run_id(42);
  mitl_wire::WireRadio r;
  r.sender(1);
  r.recipient(0);
  r.seq(3);
  r.kind(2);
  r.ack_seq(7);
  r.accepted({accepted});
  d.outbox({r});
  return d;
}

std::vector<unsigned char> serialize(mitl_wire::Decision d) {
  mitl_wire::DecisionPubSubType type;
  SerializedPayload_t payload(type.getSerializedSizeProvider(&d)());
  EXPECT_TRUE(type.serialize(&d, &payload));
  return {payload.data, payload.data + payload.length};
}

SerializedPayload_t payload_of(const std::vector<unsigned char>& bytes) {
  SerializedPayload_t p(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), p.data);
  p.length = static_cast<std::uint32_t>(bytes.size());
  return p;
}

/// A Decision whose one boolean byte is 2: the two encodings differ in exactly that byte.
std::vector<unsigned char> bad_bool_payload() {
  auto t = serialize(decision_with_ack(true));
  const auto f = serialize(decision_with_ack(false));
  EXPECT_EQ(t.size(), f.size());
  std::size_t differing = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] != f[i]) {
      ++differing;
      t[i] = 2;
    }
  }
  EXPECT_EQ(differing, 1u);
  return t;
}

TEST(TransportGuardedType, TheGeneratedTypeThrowsOnABadBooleanByte) {
  // Documents why GuardedType exists: if this stops throwing, the guard is merely redundant.
  SerializedPayload_t p = payload_of(bad_bool_payload());
  mitl_wire::DecisionPubSubType plain;
  mitl_wire::Decision out;
  EXPECT_ANY_THROW(plain.deserialize(&p, &out));
}

TEST(TransportGuardedType, ABadBooleanByteIsAFailedDeserializationNotAnException) {
  SerializedPayload_t p = payload_of(bad_bool_payload());
  detail::GuardedType<mitl_wire::DecisionPubSubType> guarded;
  mitl_wire::Decision out;
  detail::deserialize_failed() = false;
  bool ok = true;
  EXPECT_NO_THROW(ok = guarded.deserialize(&p, &out));
  EXPECT_FALSE(ok);
  EXPECT_TRUE(detail::deserialize_failed());
}

TEST(TransportGuardedType, AValidPayloadStillDeserializes) {
  SerializedPayload_t p = payload_of(serialize(decision_with_ack(true)));
  detail::GuardedType<mitl_wire::DecisionPubSubType> guarded;
  mitl_wire::Decision out;
  detail::deserialize_failed() = false;
  ASSERT_TRUE(guarded.deserialize(&p, &out));
  EXPECT_FALSE(detail::deserialize_failed());
  ASSERT_EQ(out.outbox().size(), 1u);
  EXPECT_EQ(out.outbox()[0].accepted(), std::vector<bool>{true});
}

TEST(TransportGuardedType, RandomBytesNeverThrowForAnyWireType) {
  std::mt19937 rng(7);
  const auto valid = serialize(decision_with_ack(true));
  detail::GuardedType<mitl_wire::DecisionPubSubType> decision;
  detail::GuardedType<mitl_wire::ObservationPubSubType> observation;
  detail::GuardedType<mitl_wire::StatusPubSubType> status;
  detail::GuardedType<mitl_wire::ControlPubSubType> control;
  for (int i = 0; i < 3000; ++i) {
    // Half mutations of a valid payload (past the 4-byte encapsulation), half pure noise.
    std::vector<unsigned char> bytes = valid;
    if (i % 2 == 0) {
      for (int k = 0; k < 1 + i % 5; ++k) bytes[4 + rng() % (bytes.size() - 4)] = static_cast<unsigned char>(rng());
    } else {
      bytes.resize(4 + rng() % 200);
      for (std::size_t k = 4; k < bytes.size(); ++k) bytes[k] = static_cast<unsigned char>(rng());
      bytes[0] = 0;
      bytes[1] = static_cast<unsigned char>(rng() % 3);  // CDR_BE, CDR_LE, or an unknown kind
    }
    SerializedPayload_t p = payload_of(bytes);
    mitl_wire::Decision d;
    mitl_wire::Observation o;
    mitl_wire::Status s;
    mitl_wire::Control c;
    EXPECT_NO_THROW((void)decision.deserialize(&p, &d));
    EXPECT_NO_THROW((void)observation.deserialize(&p, &o));
    EXPECT_NO_THROW((void)status.deserialize(&p, &s));
    EXPECT_NO_THROW((void)control.deserialize(&p, &c));
  }
}

}  // namespace
}  // namespace mitl::transport
