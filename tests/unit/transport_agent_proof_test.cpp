// The agents' proof of run (transport/src/agent_proof.hpp): it holds only for the participant,
// robot and run it was made for, so a rogue that reads it off the status topic cannot reuse it.
#include <gtest/gtest.h>

#include "../../transport/src/agent_proof.hpp"

namespace mitl::transport::detail {
namespace {

GuidPrefix_t prefix(unsigned char seed) {
  GuidPrefix_t p;
  for (std::size_t i = 0; i < GuidPrefix_t::size; ++i) p.value[i] = static_cast<unsigned char>(seed + i);
  return p;
}

TEST(TransportAgentProof, HoldsForWhatItWasMadeFor) {
  const auto proof = agent_proof(0x1234'5678'9abc'def1ULL, prefix(1), 3);
  EXPECT_EQ(proof.size(), 32u);
  EXPECT_TRUE(proof_holds(proof, 0x1234'5678'9abc'def1ULL, prefix(1), 3));
}

TEST(TransportAgentProof, ReplayedByAnotherParticipantFails) {
  const auto proof = agent_proof(77, prefix(1), 3);
  EXPECT_FALSE(proof_holds(proof, 77, prefix(2), 3));
}

TEST(TransportAgentProof, OtherRobotOrRunFails) {
  const auto proof = agent_proof(77, prefix(1), 3);
  EXPECT_FALSE(proof_holds(proof, 77, prefix(1), 4));
  EXPECT_FALSE(proof_holds(proof, 78, prefix(1), 3));
}

TEST(TransportAgentProof, EmptyTruncatedOrFlippedFails) {
  auto proof = agent_proof(77, prefix(1), 3);
  EXPECT_FALSE(proof_holds({}, 77, prefix(1), 3));
  EXPECT_FALSE(proof_holds({proof.begin(), proof.begin() + 16}, 77, prefix(1), 3));
  proof[31] ^= 1;
  EXPECT_FALSE(proof_holds(proof, 77, prefix(1), 3));
}

}  // namespace
}  // namespace mitl::transport::detail
