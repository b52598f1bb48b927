#include "mitl/protocol/run_proof.hpp"

#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <algorithm>
#include <array>

namespace mitl::protocol {

std::vector<std::uint8_t> fresh_nonce() {
  const RunSecret::Bytes bytes = RunSecret::generate().bytes();
  static_assert(RunSecret::kBytes == kNonceBytes);
  return {bytes.begin(), bytes.end()};
}

std::vector<std::uint8_t> joined(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::vector<std::uint8_t> out(a);
  out.insert(out.end(), b.begin(), b.end());
  return out;
}

std::vector<std::uint8_t> run_proof(const RunSecret& secret, ProofRole role, const ParticipantId& peer,
                                    std::uint16_t robot, const std::vector<std::uint8_t>& context) {
  const RunSecret::Bytes& key = secret.bytes();
  constexpr std::size_t kPrefix = sizeof(ParticipantId::bytes);
  // Fixed-length head, then the context: with the role first, no two (role, peer, robot,
  // context) give the same message, and contexts of one role always have the same length.
  std::vector<unsigned char> message(1 + kPrefix + 2 + context.size());
  message[0] = static_cast<unsigned char>(role);
  for (std::size_t i = 0; i < kPrefix; ++i) message[1 + i] = peer.bytes[i];
  message[1 + kPrefix] = static_cast<unsigned char>(robot & 0xff);
  message[2 + kPrefix] = static_cast<unsigned char>(robot >> 8);
  std::copy(context.begin(), context.end(), message.begin() + 3 + kPrefix);
  std::vector<std::uint8_t> mac(EVP_MAX_MD_SIZE);
  unsigned int length = 0;
  if (!HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), message.data(), message.size(), mac.data(),
            &length)) {
    return {};
  }
  mac.resize(length);
  return mac;
}

bool run_proof_holds(const std::vector<std::uint8_t>& proof, const RunSecret& secret, ProofRole role,
                     const ParticipantId& peer, std::uint16_t robot, const std::vector<std::uint8_t>& context) {
  const std::vector<std::uint8_t> expected = run_proof(secret, role, peer, robot, context);
  return !expected.empty() && proof.size() == expected.size() &&
         CRYPTO_memcmp(proof.data(), expected.data(), expected.size()) == 0;
}

std::uint64_t run_tag(const RunSecret& secret) {
  const std::vector<std::uint8_t> mac = run_proof(secret, ProofRole::Tag, ParticipantId{}, 0);
  std::uint64_t tag = 0;
  for (std::size_t i = 0; i < 8 && i < mac.size(); ++i) tag |= static_cast<std::uint64_t>(mac[i]) << (8 * i);
  return tag == 0 ? 1 : tag;
}

}  // namespace mitl::protocol
