#pragma once
/// \file agent_proof.hpp
/// How an agent proves to the world that it was started for this run (private to transport/).
/// `mitl launch` gives the world and every agent one random run id on their command lines; it is
/// on no wire before the first tick. An agent's status carries HMAC-SHA256(key: run id, message:
/// its participant's GUID prefix and robot id): anyone on the domain can read the proof, but it
/// holds only for the participant that sent it, and making one for another participant needs
/// the run id. So a rogue participant cannot pass for a robot's agent (without DDS Security this
/// is the one thing that ties a participant to a process we started).
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <array>
#include <cstdint>
#include <vector>

#include "matched_peers.hpp"

namespace mitl::transport::detail {

/// The proof for `robot` on the participant `peer` in run `run_id` (32 bytes).
inline std::vector<std::uint8_t> agent_proof(std::uint64_t run_id, const GuidPrefix_t& peer, std::uint16_t robot) {
  std::array<unsigned char, 8> key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<unsigned char>(run_id >> (8 * i));
  std::array<unsigned char, GuidPrefix_t::size + 2> message{};
  for (std::size_t i = 0; i < GuidPrefix_t::size; ++i) message[i] = peer.value[i];
  message[GuidPrefix_t::size] = static_cast<unsigned char>(robot & 0xff);
  message[GuidPrefix_t::size + 1] = static_cast<unsigned char>(robot >> 8);
  std::vector<std::uint8_t> mac(EVP_MAX_MD_SIZE);
  unsigned int length = 0;
  if (!HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), message.data(), message.size(), mac.data(),
            &length)) {
    return {};  // no proof: the world then refuses the claim, which is the safe side
  }
  mac.resize(length);
  return mac;
}

/// Whether `proof` is the one agent_proof() makes for these (constant time in its content).
inline bool proof_holds(const std::vector<std::uint8_t>& proof, std::uint64_t run_id, const GuidPrefix_t& peer,
                        std::uint16_t robot) {
  const std::vector<std::uint8_t> expected = agent_proof(run_id, peer, robot);
  return !expected.empty() && proof.size() == expected.size() &&
         CRYPTO_memcmp(proof.data(), expected.data(), expected.size()) == 0;
}

}  // namespace mitl::transport::detail
