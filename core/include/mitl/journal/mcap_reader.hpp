#pragma once
/// \file mcap_reader.hpp
/// A sequential reader of MCAP files (mcap.dev/spec), complete or cut off: it walks the data
/// section record by record (into chunks, whose CRC-32 it checks when present), skips the
/// opcodes it does not need as the specification asks, and stops at DataEnd, then checks the
/// Footer and the closing magic. A file whose end is missing (a writer killed mid-run) reads
/// up to its last complete record: `complete` is false and `truncation` says where it stopped.
/// A damaged record followed by more data is not a truncation but a failure.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/base/diagnostic.hpp"
#include "mitl/base/result.hpp"
#include "mitl/journal/mcap_writer.hpp"

namespace mitl::mcap {

/// What a file holds, in file order.
struct McapFile {
  std::string profile;
  std::string library;
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::vector<Message> messages;
  /// DataEnd, a Footer and the closing magic were read.
  bool complete = false;
  /// Empty when complete; else one sentence on where the file ends ("cut inside a Chunk record
  /// at byte 1234").
  std::string truncation;
  /// Bytes up to the end of the last complete data record read.
  std::uint64_t valid_bytes = 0;

  /// The channel with `id`, or nullptr.
  [[nodiscard]] const Channel* channel(std::uint16_t id) const;
  /// The channel on `topic`, or nullptr.
  [[nodiscard]] const Channel* channel(std::string_view topic) const;
  /// The schema with `id`, or nullptr.
  [[nodiscard]] const Schema* schema(std::uint16_t id) const;
};

/// Reads `bytes` as an MCAP file. Failure (a Diagnostic with `file` = `file_name` and the byte
/// offset in the message): not an MCAP file (no magic), no Header first, a record that is
/// malformed or fails its CRC while more of the file follows, a message on an unknown channel,
/// a channel with an unknown schema, or a record too long for the file anywhere but at its end.
/// Never throws.
Result<McapFile, Diagnostic> read_mcap(std::string_view bytes, std::string_view file_name = "");
/// read_mcap() of a file's contents; a file that cannot be read is a failure naming it.
Result<McapFile, Diagnostic> read_mcap_file(const std::string& path);

}  // namespace mitl::mcap
