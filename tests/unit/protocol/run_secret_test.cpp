// The run's secret: RunSecret's text form (mitl/transport/run_secret.hpp), and what it keys
// (mitl/protocol/run_proof.hpp): a proof holds only for the role, participant, robot and run it
// was made for, so a rogue that reads it off the wire cannot reuse it; the tag on the wire tells
// runs apart without being the secret.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <set>
#include <string>

#include "mitl/protocol/run_proof.hpp"
#include "mitl/protocol/run_secret.hpp"

namespace mitl::protocol {
namespace {

ParticipantId prefix(unsigned char seed) {
  ParticipantId p;
  for (std::size_t i = 0; i < p.bytes.size(); ++i) p.bytes[i] = static_cast<unsigned char>(seed + i);
  return p;
}

/// A fixed secret whose bytes are seed, seed+1, ...
RunSecret secret(std::uint8_t seed) {
  RunSecret::Bytes bytes{};
  for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<std::uint8_t>(seed + i);
  return RunSecret(bytes);
}

const RunSecret kRun = secret(77);
const RunSecret kOtherRun = secret(78);

TEST(TransportRunSecret, HexRoundTrips) {
  const RunSecret s = secret(0xf0);
  EXPECT_EQ(s.hex(), "f0f1f2f3f4f5f6f7f8f9fafbfcfdfeff");
  ASSERT_TRUE(RunSecret::parse(s.hex()));
  EXPECT_EQ(*RunSecret::parse(s.hex()), s);
  const std::string text = "0123456789abcdef00000000000000a1";
  ASSERT_TRUE(RunSecret::parse(text));
  EXPECT_EQ(RunSecret::parse(text)->hex(), text);
  EXPECT_EQ(RunSecret::parse(text)->bytes()[0], 0x01);
  EXPECT_EQ(RunSecret::parse(text)->bytes()[15], 0xa1);
  for (int i = 0; i < 20; ++i) {
    const RunSecret g = RunSecret::generate();
    EXPECT_EQ(g.hex().size(), RunSecret::kHexDigits);
    EXPECT_EQ(RunSecret::parse(g.hex()), std::optional<RunSecret>(g));
  }
}

TEST(TransportRunSecret, MalformedTextIsRejected) {
  const std::string good = "0123456789abcdef0123456789abcdef";
  ASSERT_TRUE(RunSecret::parse(good));
  for (const std::string& bad : {
           std::string(),
           good.substr(1),                           // 31 digits
           good + "0",                               // 33
           good.substr(16),                          // the old 64-bit size
           std::string("0123456789ABCDEF0123456789ABCDEF"),  // upper case: one spelling per secret
           std::string("0123456789abcdeg0123456789abcdef"),  // not hex
           std::string(" 123456789abcdef0123456789abcdef"),
           std::string("0123456789abcdef0123456789abcde\n"),
           std::string("-123456789abcdef0123456789abcdef"),
           std::string("0x23456789abcdef0123456789abcdef"),
           std::string("12345678901234567890"),  // a decimal run id of old
           std::string(32, '0'),                 // all zero: a placeholder, not a secret
       }) {
    EXPECT_FALSE(RunSecret::parse(bad)) << "accepted '" << bad << "'";
  }
  std::string with_nul = good;  // a C string cut short inside would be another secret
  with_nul[16] = '\0';
  EXPECT_FALSE(RunSecret::parse(with_nul));
}

TEST(TransportRunSecret, GeneratedSecretsAreDistinct) {
  std::set<std::string> seen;
  for (int i = 0; i < 1000; ++i) seen.insert(RunSecret::generate().hex());
  EXPECT_EQ(seen.size(), 1000u);
  // Not one byte stuck: over 1000 draws every position takes many values.
  for (std::size_t byte = 0; byte < RunSecret::kBytes; ++byte) {
    std::set<char> digits;
    for (const std::string& s : seen) digits.insert(s[2 * byte]);
    EXPECT_GT(digits.size(), 8u) << "byte " << byte;
  }
}

TEST(TransportRunSecret, ReadRunSecretPrefersTheFlagAndNeverEchoesTheValue) {
  ::unsetenv("MITL_RUN_ID");
  EXPECT_FALSE(read_run_secret(std::nullopt).secret);
  EXPECT_TRUE(read_run_secret(std::nullopt).error.empty());
  ::setenv("MITL_RUN_ID", "", 1);  // empty counts as unset
  EXPECT_FALSE(read_run_secret(std::nullopt).secret);
  EXPECT_TRUE(read_run_secret(std::nullopt).error.empty());

  ::setenv("MITL_RUN_ID", kRun.hex().c_str(), 1);
  EXPECT_EQ(read_run_secret(std::nullopt).secret, std::optional<RunSecret>(kRun));
  EXPECT_EQ(read_run_secret(kOtherRun.hex()).secret, std::optional<RunSecret>(kOtherRun));

  const std::string typo = "4d9f1c0e77a2b35e8c6d1f0a9b2e3c4" "Z";
  const RunSecretInput from_flag = read_run_secret(typo);
  EXPECT_FALSE(from_flag.secret);
  EXPECT_NE(from_flag.error.find("--run-id"), std::string::npos) << from_flag.error;
  EXPECT_EQ(from_flag.error.find("4d9f1c0e"), std::string::npos) << from_flag.error;

  ::setenv("MITL_RUN_ID", typo.c_str(), 1);
  const RunSecretInput from_env = read_run_secret(std::nullopt);
  EXPECT_FALSE(from_env.secret);
  EXPECT_NE(from_env.error.find("$MITL_RUN_ID"), std::string::npos) << from_env.error;
  EXPECT_EQ(from_env.error.find("4d9f1c0e"), std::string::npos) << from_env.error;
  ::unsetenv("MITL_RUN_ID");
}

TEST(TransportRunSecret, ProofHoldsForWhatItWasMadeFor) {
  for (ProofRole role : {ProofRole::Agent, ProofRole::World}) {
    const auto proof = run_proof(kRun, role, prefix(1), 3);
    EXPECT_EQ(proof.size(), 32u);
    EXPECT_TRUE(run_proof_holds(proof, kRun, role, prefix(1), 3));
  }
}

TEST(TransportRunSecret, ProofReplayedByAnotherParticipantFails) {
  const auto proof = run_proof(kRun, ProofRole::Agent, prefix(1), 3);
  EXPECT_FALSE(run_proof_holds(proof, kRun, ProofRole::Agent, prefix(2), 3));
}

TEST(TransportRunSecret, ProofForAnotherRobotRunOrRoleFails) {
  const auto proof = run_proof(kRun, ProofRole::Agent, prefix(1), 3);
  EXPECT_FALSE(run_proof_holds(proof, kRun, ProofRole::Agent, prefix(1), 4));
  EXPECT_FALSE(run_proof_holds(proof, kOtherRun, ProofRole::Agent, prefix(1), 3));
  // An agent's proof does not make its participant the world, nor the other way round.
  EXPECT_FALSE(run_proof_holds(proof, kRun, ProofRole::World, prefix(1), 3));
  EXPECT_FALSE(run_proof_holds(run_proof(kRun, ProofRole::World, prefix(1), 3), kRun, ProofRole::Agent, prefix(1), 3));
}

// The whole secret keys the HMAC: a secret that differs from the run's in any one bit of any
// one byte (the upper 8 bytes included, which a 64-bit key would have dropped) proves nothing
// for it, and tags it differently.
TEST(TransportRunSecret, EveryByteOfTheSecretKeysTheProof) {
  const auto proof = run_proof(kRun, ProofRole::World, prefix(1), 3);
  for (std::size_t byte = 0; byte < RunSecret::kBytes; ++byte) {
    for (int bit = 0; bit < 8; ++bit) {
      RunSecret::Bytes bytes = kRun.bytes();
      bytes[byte] = static_cast<std::uint8_t>(bytes[byte] ^ (1u << bit));
      const RunSecret near(bytes);
      EXPECT_NE(run_proof(near, ProofRole::World, prefix(1), 3), proof) << "byte " << byte << " bit " << bit;
      EXPECT_FALSE(run_proof_holds(proof, near, ProofRole::World, prefix(1), 3)) << "byte " << byte;
      EXPECT_NE(run_tag(near), run_tag(kRun)) << "byte " << byte << " bit " << bit;
    }
  }
}

TEST(TransportRunSecret, EmptyTruncatedOrFlippedProofFails) {
  auto proof = run_proof(kRun, ProofRole::World, prefix(1), 3);
  EXPECT_FALSE(run_proof_holds({}, kRun, ProofRole::World, prefix(1), 3));
  EXPECT_FALSE(run_proof_holds({proof.begin(), proof.begin() + 16}, kRun, ProofRole::World, prefix(1), 3));
  proof[31] ^= 1;
  EXPECT_FALSE(run_proof_holds(proof, kRun, ProofRole::World, prefix(1), 3));
}

TEST(TransportRunSecret, TagTellsRunsApartAndIsNotTheSecret) {
  EXPECT_EQ(run_tag(kRun), run_tag(secret(77)));
  EXPECT_NE(run_tag(kRun), run_tag(kOtherRun));
  for (const RunSecret& s : {secret(1), kRun, secret(0xf0), RunSecret::generate()}) {
    const std::uint64_t tag = run_tag(s);
    EXPECT_NE(tag, 0u);
    // Neither half of the secret is the tag.
    std::uint64_t low = 0, high = 0;
    for (std::size_t i = 0; i < 8; ++i) {
      low |= static_cast<std::uint64_t>(s.bytes()[i]) << (8 * i);
      high |= static_cast<std::uint64_t>(s.bytes()[8 + i]) << (8 * i);
    }
    EXPECT_NE(tag, low);
    EXPECT_NE(tag, high);
  }
}

}  // namespace
}  // namespace mitl::protocol
