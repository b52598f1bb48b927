#pragma once
/// \file participant_id.hpp
/// Who is on the other end, in the terms every DDS vendor shares: the RTPS GUID. A participant
/// is named by its 12-byte GUID prefix, an endpoint by its full 16-byte GUID (prefix + entity
/// id). Both are what goes on the wire in discovery, so a Fast DDS process and a Cyclone
/// process name one participant with the same bytes; proofs (run_proof.hpp) are computed over
/// the prefix for that reason.
#include <array>
#include <cstdint>
#include <string>

namespace mitl::protocol {

/// The GUID prefix of a DDS participant.
struct ParticipantId {
  std::array<std::uint8_t, 12> bytes{};
  friend auto operator<=>(const ParticipantId&, const ParticipantId&) = default;
  /// 24 lowercase hex digits, for log lines.
  [[nodiscard]] std::string hex() const {
    static constexpr char kDigits[] = "0123456789abcdef";
    std::string out;
    for (std::uint8_t b : bytes) {
      out.push_back(kDigits[b >> 4]);
      out.push_back(kDigits[b & 15]);
    }
    return out;
  }
};

/// The GUID of a remote endpoint (a reader or a writer).
struct EndpointId {
  std::array<std::uint8_t, 16> bytes{};
  friend auto operator<=>(const EndpointId&, const EndpointId&) = default;
  /// The participant the endpoint belongs to (the first 12 bytes).
  [[nodiscard]] ParticipantId participant() const {
    ParticipantId p;
    for (std::size_t i = 0; i < p.bytes.size(); ++i) p.bytes[i] = bytes[i];
    return p;
  }
};

}  // namespace mitl::protocol
