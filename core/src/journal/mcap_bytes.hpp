#pragma once
// Little-endian primitives of the MCAP record format (mcap.dev/spec: "Serialization"), shared by
// the writer and the reader. Every integer is little-endian; a string or byte array is a uint32
// length followed by its bytes; a map is a uint32 byte length followed by its entries.
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mitl::mcap::detail {

inline void put_u8(std::string& out, std::uint8_t v) { out.push_back(static_cast<char>(v)); }
inline void put_u16(std::string& out, std::uint16_t v) {
  for (int i = 0; i < 2; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
inline void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
inline void put_u64(std::string& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}
/// A string (or bytes) with its uint32 length prefix.
inline void put_str(std::string& out, std::string_view s) {
  put_u32(out, static_cast<std::uint32_t>(s.size()));
  out.append(s);
}
/// Starts a record: writes the opcode and a zero length that end_record() fills in; returns the
/// offset of that length.
inline std::size_t begin_record(std::string& out, std::uint8_t opcode) {
  put_u8(out, opcode);
  const std::size_t at = out.size();
  put_u64(out, 0);
  return at;
}
/// Fills in the length of the record begun at `at` (everything after the length field).
inline void end_record(std::string& out, std::size_t at) {
  const std::uint64_t len = out.size() - at - 8;
  for (int i = 0; i < 8; ++i) out[at + static_cast<std::size_t>(i)] = static_cast<char>((len >> (8 * i)) & 0xFF);
}

/// The CRC-32 of `bytes` (zlib's, the one MCAP uses). zlib takes uInt lengths: large buffers
/// are fed in pieces.
inline std::uint32_t crc32_of(std::string_view bytes, std::uint32_t crc = 0) {
  while (!bytes.empty()) {
    const std::size_t n = std::min<std::size_t>(bytes.size(), 1u << 30);
    crc = static_cast<std::uint32_t>(::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()), static_cast<uInt>(n)));
    bytes.remove_prefix(n);
  }
  return crc;
}

/// Reads primitives from a byte range; every read fails (nullopt) rather than run past the end.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes) : b_(bytes) {}
  [[nodiscard]] std::size_t left() const { return b_.size() - at_; }
  [[nodiscard]] std::size_t at() const { return at_; }
  template <class T>
  std::optional<T> uint() {
    if (left() < sizeof(T)) return std::nullopt;
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v = static_cast<T>(v | (static_cast<T>(static_cast<unsigned char>(b_[at_ + i])) << (8 * i)));
    at_ += sizeof(T);
    return v;
  }
  std::optional<std::string_view> bytes(std::size_t n) {
    if (left() < n) return std::nullopt;
    std::string_view v = b_.substr(at_, n);
    at_ += n;
    return v;
  }
  /// A uint32-prefixed string.
  std::optional<std::string_view> str() {
    auto n = uint<std::uint32_t>();
    if (!n) return std::nullopt;
    return bytes(*n);
  }
  /// Everything left.
  std::string_view rest() {
    std::string_view v = b_.substr(at_);
    at_ = b_.size();
    return v;
  }

 private:
  std::string_view b_;
  std::size_t at_ = 0;
};

}  // namespace mitl::mcap::detail
