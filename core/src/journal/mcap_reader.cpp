// The MCAP reader (mcap_reader.hpp).
#include "mitl/journal/mcap_reader.hpp"

#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <sstream>

#include "mcap_bytes.hpp"

namespace mitl::mcap {
namespace {

using namespace detail;

const char* opcode_name(std::uint8_t op) {
  switch (static_cast<Opcode>(op)) {
    case Opcode::Header: return "Header";
    case Opcode::Footer: return "Footer";
    case Opcode::Schema: return "Schema";
    case Opcode::Channel: return "Channel";
    case Opcode::Message: return "Message";
    case Opcode::Chunk: return "Chunk";
    case Opcode::MessageIndex: return "MessageIndex";
    case Opcode::ChunkIndex: return "ChunkIndex";
    case Opcode::Attachment: return "Attachment";
    case Opcode::AttachmentIndex: return "AttachmentIndex";
    case Opcode::Statistics: return "Statistics";
    case Opcode::Metadata: return "Metadata";
    case Opcode::MetadataIndex: return "MetadataIndex";
    case Opcode::SummaryOffset: return "SummaryOffset";
    case Opcode::DataEnd: return "DataEnd";
  }
  return "unknown";
}

class Reader {
 public:
  Reader(std::string_view bytes, std::string_view file) : bytes_(bytes), file_(file) {}

  Result<McapFile, Diagnostic> run() {
    if (bytes_.size() < kMagic.size() || bytes_.substr(0, kMagic.size()) != kMagic)
      return fail(0, "not an MCAP file (the magic bytes are missing)");
    std::size_t at = kMagic.size();
    bool header = false;
    while (true) {
      if (at == bytes_.size()) return truncated(at, "ends after byte " + std::to_string(at) + ", before DataEnd");
      if (bytes_.size() - at < 9) return truncated(at, "cut inside a record header at byte " + std::to_string(at));
      Cursor head(bytes_.substr(at, 9));
      const std::uint8_t op = *head.uint<std::uint8_t>();
      const std::uint64_t len = *head.uint<std::uint64_t>();
      if (len > bytes_.size() - at - 9)
        return truncated(at, std::string("cut inside a ") + opcode_name(op) + " record at byte " + std::to_string(at));
      const std::string_view body = bytes_.substr(at + 9, static_cast<std::size_t>(len));
      const std::size_t next = at + 9 + static_cast<std::size_t>(len);
      const bool last = next == bytes_.size();
      if (!header) {
        if (op != static_cast<std::uint8_t>(Opcode::Header)) return fail(at, "the first record is not a Header");
        Cursor c(body);
        auto profile = c.str();
        auto library = c.str();
        if (!profile || !library) return damaged(at, last, "a malformed Header");
        file_out_.profile = std::string(*profile);
        file_out_.library = std::string(*library);
        header = true;
      } else if (op == static_cast<std::uint8_t>(Opcode::DataEnd)) {
        file_out_.valid_bytes = next;
        return finish(next);
      } else if (std::string why = record(op, body); !why.empty()) {
        return damaged(at, last, why);
      }
      at = next;
      file_out_.valid_bytes = at;
    }
  }

 private:
  /// Reads one data-section record; returns what is wrong with it, or "".
  std::string record(std::uint8_t op, std::string_view body) {
    Cursor c(body);
    switch (static_cast<Opcode>(op)) {
      case Opcode::Schema: {
        auto id = c.uint<std::uint16_t>();
        auto name = c.str();
        auto enc = c.str();
        auto data = c.str();
        if (!id || !name || !enc || !data || *id == 0) return "a malformed Schema record";
        add_schema(Schema{*id, std::string(*name), std::string(*enc), std::string(*data)});
        return "";
      }
      case Opcode::Channel: {
        auto id = c.uint<std::uint16_t>();
        auto schema = c.uint<std::uint16_t>();
        auto topic = c.str();
        auto enc = c.str();
        auto map = c.str();
        if (!id || !schema || !topic || !enc || !map) return "a malformed Channel record";
        Channel ch{*id, *schema, std::string(*topic), std::string(*enc), {}};
        Cursor m(*map);
        while (m.left() > 0) {
          auto k = m.str();
          auto v = m.str();
          if (!k || !v) return "a malformed Channel record (metadata)";
          ch.metadata[std::string(*k)] = std::string(*v);
        }
        if (ch.schema_id != 0 && file_out_.schema(ch.schema_id) == nullptr)
          return "a Channel record naming the unknown schema " + std::to_string(ch.schema_id);
        add_channel(std::move(ch));
        return "";
      }
      case Opcode::Message: {
        auto ch = c.uint<std::uint16_t>();
        auto seq = c.uint<std::uint32_t>();
        auto log = c.uint<std::uint64_t>();
        auto pub = c.uint<std::uint64_t>();
        if (!ch || !seq || !log || !pub) return "a malformed Message record";
        if (file_out_.channel(*ch) == nullptr) return "a Message on the unknown channel " + std::to_string(*ch);
        file_out_.messages.push_back(Message{*ch, *seq, *log, *pub, std::string(c.rest())});
        return "";
      }
      case Opcode::Chunk: {
        auto start = c.uint<std::uint64_t>();
        auto end = c.uint<std::uint64_t>();
        auto size = c.uint<std::uint64_t>();
        auto crc = c.uint<std::uint32_t>();
        auto compression = c.str();
        auto records_len = c.uint<std::uint64_t>();
        if (!start || !end || !size || !crc || !compression || !records_len || *records_len != c.left())
          return "a malformed Chunk record";
        if (!compression->empty()) return "a Chunk compressed with '" + std::string(*compression) + "' (not supported)";
        const std::string_view records = c.rest();
        if (*size != records.size()) return "a Chunk whose uncompressed_size is not its length";
        if (*crc != 0 && crc32_of(records) != *crc) return "a Chunk that fails its CRC-32";
        // Inner records: only Schema, Channel and Message are allowed in a chunk.
        const std::size_t before = file_out_.messages.size();
        std::size_t at = 0;
        while (at < records.size()) {
          if (records.size() - at < 9) return "a Chunk with a cut record inside";
          Cursor h(records.substr(at, 9));
          const std::uint8_t op_in = *h.uint<std::uint8_t>();
          const std::uint64_t len = *h.uint<std::uint64_t>();
          if (len > records.size() - at - 9) return "a Chunk with a cut record inside";
          if (op_in != static_cast<std::uint8_t>(Opcode::Schema) && op_in != static_cast<std::uint8_t>(Opcode::Channel) &&
              op_in != static_cast<std::uint8_t>(Opcode::Message))
            return std::string("a Chunk holding a ") + opcode_name(op_in) + " record";
          if (std::string why = record(op_in, records.substr(at + 9, static_cast<std::size_t>(len))); !why.empty()) {
            file_out_.messages.resize(before);
            return why + " inside a Chunk";
          }
          at += 9 + static_cast<std::size_t>(len);
        }
        return "";
      }
      default:
        return "";  // indexes, attachments, metadata, statistics, unknown opcodes: skipped
    }
  }

  void add_schema(Schema s) {
    for (Schema& old : file_out_.schemas)
      if (old.id == s.id) {
        old = std::move(s);
        return;
      }
    file_out_.schemas.push_back(std::move(s));
  }
  void add_channel(Channel ch) {
    for (Channel& old : file_out_.channels)
      if (old.id == ch.id) {
        old = std::move(ch);
        return;
      }
    file_out_.channels.push_back(std::move(ch));
  }

  Result<McapFile, Diagnostic> finish(std::size_t at) {
    // After DataEnd: summary records, then Footer and the magic at the very end.
    if (bytes_.size() - at < kMagic.size() + 29 || bytes_.substr(bytes_.size() - kMagic.size()) != kMagic)
      return truncated(at, "cut after DataEnd (no Footer)");
    const std::size_t footer = bytes_.size() - kMagic.size() - 29;
    Cursor f(bytes_.substr(footer, 29));
    if (*f.uint<std::uint8_t>() != static_cast<std::uint8_t>(Opcode::Footer) || *f.uint<std::uint64_t>() != 20)
      return fail(footer, "no Footer before the closing magic");
    file_out_.complete = true;
    return std::move(file_out_);
  }

  Result<McapFile, Diagnostic> truncated(std::size_t at, std::string why) {
    (void)at;
    file_out_.truncation = std::move(why);
    return std::move(file_out_);
  }
  Result<McapFile, Diagnostic> damaged(std::size_t at, bool last, const std::string& what) {
    // A bad last record is where a killed writer stopped; anywhere else the file is damaged.
    if (last) return truncated(at, what + " at byte " + std::to_string(at) + " ends the file");
    return fail(at, what + " at byte " + std::to_string(at));
  }
  Result<McapFile, Diagnostic> fail(std::size_t at, const std::string& message) {
    (void)at;
    Diagnostic d;
    d.file = std::string(file_);
    d.message = message;
    return Result<McapFile, Diagnostic>::failure(d);
  }

  std::string_view bytes_;
  std::string_view file_;
  McapFile file_out_;
};

}  // namespace

const Channel* McapFile::channel(std::uint16_t id) const {
  for (const Channel& c : channels)
    if (c.id == id) return &c;
  return nullptr;
}
const Channel* McapFile::channel(std::string_view topic) const {
  for (const Channel& c : channels)
    if (c.topic == topic) return &c;
  return nullptr;
}
const Schema* McapFile::schema(std::uint16_t id) const {
  for (const Schema& s : schemas)
    if (s.id == id) return &s;
  return nullptr;
}

Result<McapFile, Diagnostic> read_mcap(std::string_view bytes, std::string_view file_name) {
  return Reader(bytes, file_name).run();
}

Result<McapFile, Diagnostic> read_mcap_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  if (!in) {
    Diagnostic d;
    d.file = path;
    d.message = std::string("cannot read the file: ") + std::strerror(errno);
    return Result<McapFile, Diagnostic>::failure(d);
  }
  text << in.rdbuf();
  const std::string bytes = text.str();
  return read_mcap(bytes, path);
}

}  // namespace mitl::mcap
