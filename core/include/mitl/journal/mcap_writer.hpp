#pragma once
/// \file mcap_writer.hpp
/// A writer of MCAP files (mcap.dev/spec, format version 0), written from the specification:
/// no maintained C++ MCAP library is packaged for Debian. It writes what a recording that may
/// be cut off at any moment needs:
///   magic, Header, then per flush the Schema and Channel records added since the last flush
///   (outside any chunk, so a streaming reader knows them before any message), one Chunk
///   (uncompressed, with its CRC-32) holding the messages written since, and one MessageIndex
///   per channel of that chunk; at close DataEnd (data section CRC 0: "not computed", which the
///   specification allows), the summary (Schemas, Channels, Statistics, ChunkIndexes), the
///   summary offsets, Footer (with the summary's CRC-32) and magic.
/// Every byte reaches the file only in flush() or close(), as whole records, with write(2): a
/// process killed at any moment leaves a file whose records up to the last flush are complete
/// (at most the one being written is cut), which mcap_reader.hpp reads as a truncated file.
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/base/diagnostic.hpp"
#include "mitl/base/result.hpp"

namespace mitl::mcap {

/// The 8 bytes at both ends of every MCAP file.
inline constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

/// Record opcodes of the specification.
enum class Opcode : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

/// A Schema record: how a channel's messages are described ("jsonschema", "omgidl", ...).
struct Schema {
  std::uint16_t id = 0;  ///< > 0; 0 means "no schema" in a channel
  std::string name;      ///< e.g. "foxglove.SceneUpdate"
  std::string encoding;  ///< e.g. "jsonschema"
  std::string data;      ///< the schema text
  friend bool operator==(const Schema&, const Schema&) = default;
};

/// A Channel record: a topic with its message encoding and schema.
struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  ///< e.g. "json"
  std::map<std::string, std::string> metadata;
  friend bool operator==(const Channel&, const Channel&) = default;
};

/// A Message record.
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;      ///< nanoseconds
  std::uint64_t publish_time = 0;  ///< nanoseconds
  std::string data;
  friend bool operator==(const Message&, const Message&) = default;
};

/// Appends MCAP records to a file. Not thread-safe. Usage: create(), add_schema(),
/// add_channel(), write() ..., flush() now and then, close().
class McapWriter {
 public:
  /// Creates (or truncates) `path` and writes the magic and the Header (`profile` may be
  /// empty; `library` names the writer). Failure (the file cannot be created or written) as a
  /// Diagnostic naming the file.
  static Result<std::unique_ptr<McapWriter>, Diagnostic> create(const std::string& path, std::string_view profile,
                                                                std::string_view library);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;
  /// close()s if still open (errors are then lost: call close() to see them).
  ~McapWriter();

  /// Registers a schema and returns its id (1, 2, ...). Throws InvalidState after close().
  std::uint16_t add_schema(std::string_view name, std::string_view encoding, std::string_view data);
  /// Registers a channel and returns its id (0, 1, ...). `schema_id` 0 or one add_schema()
  /// returned, else InvalidArgument. Throws InvalidState after close().
  std::uint16_t add_channel(std::string_view topic, std::string_view message_encoding, std::uint16_t schema_id,
                            const std::map<std::string, std::string>& metadata = {});
  /// Adds a message to the open chunk (its sequence number is the channel's count so far).
  /// `channel` must be one add_channel() returned, else InvalidArgument. Nothing reaches the
  /// file before flush().
  void write(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time, std::string_view data);

  /// Closes the open chunk and hands every pending record to the kernel (write(2)); with
  /// `sync` also fdatasync(2). False once a write failed (the file is then left as it is and
  /// every later call is a no-op returning false).
  bool flush(bool sync = false);
  /// flush(), then DataEnd, the summary section, the summary offsets, Footer and magic, and
  /// closes the file. Idempotent; false when anything failed now or before.
  bool close(bool sync = false);

  /// Bytes written and pending so far (the file's size after a flush()).
  [[nodiscard]] std::uint64_t size() const { return written_ + out_.size() + chunk_.size(); }
  /// Whether messages wait in the open chunk.
  [[nodiscard]] bool pending() const { return !chunk_.empty() || !out_.empty(); }
  /// Messages written so far, over all channels.
  [[nodiscard]] std::uint64_t message_count() const { return message_count_; }
  /// The file's path.
  [[nodiscard]] const std::string& path() const { return path_; }

 private:
  McapWriter(int fd, std::string path);
  struct ChunkIndexEntry {
    std::uint64_t start_time = 0, end_time = 0, offset = 0, length = 0;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length = 0, size = 0;
  };
  void close_chunk();
  bool write_out();
  void check_open(const char* what) const;

  int fd_ = -1;
  std::string path_;
  bool failed_ = false;
  std::string out_;            // complete records not yet written
  std::uint64_t written_ = 0;  // bytes in the file
  bool closed_ = false;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::vector<std::uint64_t> counts_;  // messages per channel
  // The open chunk: its records, the (log_time, offset) of each message per channel.
  std::string chunk_;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  std::vector<ChunkIndexEntry> chunks_;
  std::uint64_t message_count_ = 0, first_time_ = 0, last_time_ = 0;
};

}  // namespace mitl::mcap
