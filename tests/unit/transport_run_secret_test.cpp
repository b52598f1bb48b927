// The run's secret (transport/src/run_secret.hpp): a proof holds only for the role, participant,
// robot and run it was made for, so a rogue that reads it off the wire cannot reuse it; the tag
// on the wire tells runs apart without being the secret.
#include <gtest/gtest.h>

#include "../../transport/src/run_secret.hpp"

namespace mitl::transport::detail {
namespace {

GuidPrefix_t prefix(unsigned char seed) {
  GuidPrefix_t p;
  for (std::size_t i = 0; i < GuidPrefix_t::size; ++i) p.value[i] = static_cast<unsigned char>(seed + i);
  return p;
}

TEST(TransportRunSecret, ProofHoldsForWhatItWasMadeFor) {
  for (ProofRole role : {ProofRole::Agent, ProofRole::World}) {
    const auto proof = run_proof(0x1234'5678'9abc'def1ULL, role, prefix(1), 3);
    EXPECT_EQ(proof.size(), 32u);
    EXPECT_TRUE(run_proof_holds(proof, 0x1234'5678'9abc'def1ULL, role, prefix(1), 3));
  }
}

TEST(TransportRunSecret, ProofReplayedByAnotherParticipantFails) {
  const auto proof = run_proof(77, ProofRole::Agent, prefix(1), 3);
  EXPECT_FALSE(run_proof_holds(proof, 77, ProofRole::Agent, prefix(2), 3));
}

TEST(TransportRunSecret, ProofForAnotherRobotRunOrRoleFails) {
  const auto proof = run_proof(77, ProofRole::Agent, prefix(1), 3);
  EXPECT_FALSE(run_proof_holds(proof, 77, ProofRole::Agent, prefix(1), 4));
  EXPECT_FALSE(run_proof_holds(proof, 78, ProofRole::Agent, prefix(1), 3));
  // An agent's proof does not make its participant the world, nor the other way round.
  EXPECT_FALSE(run_proof_holds(proof, 77, ProofRole::World, prefix(1), 3));
  EXPECT_FALSE(run_proof_holds(run_proof(77, ProofRole::World, prefix(1), 3), 77, ProofRole::Agent, prefix(1), 3));
}

TEST(TransportRunSecret, EmptyTruncatedOrFlippedProofFails) {
  auto proof = run_proof(77, ProofRole::World, prefix(1), 3);
  EXPECT_FALSE(run_proof_holds({}, 77, ProofRole::World, prefix(1), 3));
  EXPECT_FALSE(run_proof_holds({proof.begin(), proof.begin() + 16}, 77, ProofRole::World, prefix(1), 3));
  proof[31] ^= 1;
  EXPECT_FALSE(run_proof_holds(proof, 77, ProofRole::World, prefix(1), 3));
}

TEST(TransportRunSecret, TagTellsRunsApartAndIsNotTheSecret) {
  EXPECT_EQ(run_tag(77), run_tag(77));
  EXPECT_NE(run_tag(77), run_tag(78));
  for (std::uint64_t secret : {1ULL, 77ULL, 0x1234'5678'9abc'def1ULL, ~0ULL}) {
    EXPECT_NE(run_tag(secret), secret);
    EXPECT_NE(run_tag(secret), 0u);
  }
}

}  // namespace
}  // namespace mitl::transport::detail
