// The MCAP writer (mcap_writer.hpp), record layouts as in mcap.dev/spec.
#include "mitl/journal/mcap_writer.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "mcap_bytes.hpp"
#include "mitl/base/error.hpp"

namespace mitl::mcap {
namespace {

using namespace detail;

void put_schema(std::string& out, const Schema& s) {
  const std::size_t at = begin_record(out, static_cast<std::uint8_t>(Opcode::Schema));
  put_u16(out, s.id);
  put_str(out, s.name);
  put_str(out, s.encoding);
  put_str(out, s.data);
  end_record(out, at);
}

void put_channel(std::string& out, const Channel& c) {
  const std::size_t at = begin_record(out, static_cast<std::uint8_t>(Opcode::Channel));
  put_u16(out, c.id);
  put_u16(out, c.schema_id);
  put_str(out, c.topic);
  put_str(out, c.message_encoding);
  std::string map;
  for (const auto& [k, v] : c.metadata) {
    put_str(map, k);
    put_str(map, v);
  }
  put_str(out, map);
  end_record(out, at);
}

}  // namespace

Result<std::unique_ptr<McapWriter>, Diagnostic> McapWriter::create(const std::string& path, std::string_view profile,
                                                                   std::string_view library) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) {
    Diagnostic d;
    d.file = path;
    d.message = std::string("cannot create the journal: ") + std::strerror(errno);
    return Result<std::unique_ptr<McapWriter>, Diagnostic>::failure(d);
  }
  std::unique_ptr<McapWriter> w(new McapWriter(fd, path));
  w->out_.append(kMagic);
  const std::size_t at = begin_record(w->out_, static_cast<std::uint8_t>(Opcode::Header));
  put_str(w->out_, profile);
  put_str(w->out_, library);
  end_record(w->out_, at);
  if (!w->flush()) {
    Diagnostic d;
    d.file = path;
    d.message = std::string("cannot write the journal: ") + std::strerror(errno);
    return Result<std::unique_ptr<McapWriter>, Diagnostic>::failure(d);
  }
  return w;
}

McapWriter::McapWriter(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}

McapWriter::~McapWriter() { (void)close(); }

void McapWriter::check_open(const char* what) const {
  if (closed_) throw InvalidState(std::string("McapWriter::") + what + ": the file is closed");
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding, std::string_view data) {
  check_open("add_schema");
  if (schemas_.size() >= 0xFFFE) throw InvalidState("McapWriter::add_schema: too many schemas");
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), std::string(name), std::string(encoding), std::string(data)};
  put_schema(out_, s);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t McapWriter::add_channel(std::string_view topic, std::string_view message_encoding, std::uint16_t schema_id,
                                      const std::map<std::string, std::string>& metadata) {
  check_open("add_channel");
  if (schema_id > schemas_.size()) throw InvalidArgument("McapWriter::add_channel: unknown schema id " + std::to_string(schema_id));
  if (channels_.size() >= 0xFFFF) throw InvalidState("McapWriter::add_channel: too many channels");
  Channel c{static_cast<std::uint16_t>(channels_.size()), schema_id, std::string(topic), std::string(message_encoding), metadata};
  put_channel(out_, c);
  channels_.push_back(std::move(c));
  counts_.push_back(0);
  return channels_.back().id;
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_time, std::uint64_t publish_time, std::string_view data) {
  check_open("write");
  if (channel >= channels_.size()) throw InvalidArgument("McapWriter::write: unknown channel id " + std::to_string(channel));
  if (chunk_.empty() && chunk_index_.empty()) chunk_start_ = chunk_end_ = log_time;
  chunk_index_[channel].emplace_back(log_time, chunk_.size());
  const std::size_t at = begin_record(chunk_, static_cast<std::uint8_t>(Opcode::Message));
  put_u16(chunk_, channel);
  put_u32(chunk_, static_cast<std::uint32_t>(counts_[channel]++));
  put_u64(chunk_, log_time);
  put_u64(chunk_, publish_time);
  chunk_.append(data);
  end_record(chunk_, at);
  chunk_start_ = std::min(chunk_start_, log_time);
  chunk_end_ = std::max(chunk_end_, log_time);
  if (message_count_ == 0) first_time_ = last_time_ = log_time;
  first_time_ = std::min(first_time_, log_time);
  last_time_ = std::max(last_time_, log_time);
  ++message_count_;
}

void McapWriter::close_chunk() {
  if (chunk_.empty()) return;
  ChunkIndexEntry e;
  e.start_time = chunk_start_;
  e.end_time = chunk_end_;
  e.offset = written_ + out_.size();
  e.size = chunk_.size();
  const std::size_t at = begin_record(out_, static_cast<std::uint8_t>(Opcode::Chunk));
  put_u64(out_, chunk_start_);
  put_u64(out_, chunk_end_);
  put_u64(out_, chunk_.size());
  put_u32(out_, crc32_of(chunk_));
  put_str(out_, "");  // no compression
  put_u64(out_, chunk_.size());
  out_.append(chunk_);
  end_record(out_, at);
  e.length = written_ + out_.size() - e.offset;
  // One MessageIndex per channel, entries by log time (the chunk keeps the order written).
  const std::uint64_t index_start = written_ + out_.size();
  for (auto& [channel, entries] : chunk_index_) {
    std::stable_sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    e.index_offsets[channel] = written_ + out_.size();
    const std::size_t r = begin_record(out_, static_cast<std::uint8_t>(Opcode::MessageIndex));
    put_u16(out_, channel);
    put_u32(out_, static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [time, offset] : entries) {
      put_u64(out_, time);
      put_u64(out_, offset);
    }
    end_record(out_, r);
  }
  e.index_length = written_ + out_.size() - index_start;
  chunks_.push_back(std::move(e));
  chunk_.clear();
  chunk_index_.clear();
}

bool McapWriter::write_out() {
  std::size_t done = 0;
  while (done < out_.size()) {
    const ssize_t n = ::write(fd_, out_.data() + done, out_.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      failed_ = true;
      return false;
    }
    done += static_cast<std::size_t>(n);
  }
  written_ += out_.size();
  out_.clear();
  return true;
}

bool McapWriter::flush(bool sync) {
  if (closed_ || failed_) return false;
  close_chunk();
  if (!write_out()) return false;
  if (sync && ::fdatasync(fd_) != 0) failed_ = true;
  return !failed_;
}

bool McapWriter::close(bool sync) {
  if (closed_) return !failed_;
  bool ok = flush(false);
  closed_ = true;
  if (ok) {
    const std::size_t at = begin_record(out_, static_cast<std::uint8_t>(Opcode::DataEnd));
    put_u32(out_, 0);
    end_record(out_, at);
    const std::uint64_t summary_start = written_ + out_.size();
    const std::size_t summary_at = out_.size();
    struct Group {
      Opcode opcode;
      std::uint64_t start, length;
    };
    std::vector<Group> groups;
    auto group = [&](Opcode op, const auto& put) {
      const std::uint64_t start = written_ + out_.size();
      put();
      if (written_ + out_.size() > start) groups.push_back({op, start, written_ + out_.size() - start});
    };
    group(Opcode::Schema, [&] {
      for (const Schema& s : schemas_) put_schema(out_, s);
    });
    group(Opcode::Channel, [&] {
      for (const Channel& c : channels_) put_channel(out_, c);
    });
    group(Opcode::Statistics, [&] {
      const std::size_t r = begin_record(out_, static_cast<std::uint8_t>(Opcode::Statistics));
      put_u64(out_, message_count_);
      put_u16(out_, static_cast<std::uint16_t>(schemas_.size()));
      put_u32(out_, static_cast<std::uint32_t>(channels_.size()));
      put_u32(out_, 0);  // attachments
      put_u32(out_, 0);  // metadata
      put_u32(out_, static_cast<std::uint32_t>(chunks_.size()));
      put_u64(out_, first_time_);
      put_u64(out_, last_time_);
      std::string counts;
      for (std::size_t c = 0; c < counts_.size(); ++c) {
        put_u16(counts, static_cast<std::uint16_t>(c));
        put_u64(counts, counts_[c]);
      }
      put_str(out_, counts);
      end_record(out_, r);
    });
    group(Opcode::ChunkIndex, [&] {
      for (const ChunkIndexEntry& e : chunks_) {
        const std::size_t r = begin_record(out_, static_cast<std::uint8_t>(Opcode::ChunkIndex));
        put_u64(out_, e.start_time);
        put_u64(out_, e.end_time);
        put_u64(out_, e.offset);
        put_u64(out_, e.length);
        std::string offsets;
        for (const auto& [channel, offset] : e.index_offsets) {
          put_u16(offsets, channel);
          put_u64(offsets, offset);
        }
        put_str(out_, offsets);
        put_u64(out_, e.index_length);
        put_str(out_, "");
        put_u64(out_, e.size);  // compressed size = uncompressed: no compression
        put_u64(out_, e.size);
        end_record(out_, r);
      }
    });
    const std::uint64_t offsets_start = written_ + out_.size();
    for (const Group& g : groups) {
      const std::size_t r = begin_record(out_, static_cast<std::uint8_t>(Opcode::SummaryOffset));
      put_u8(out_, static_cast<std::uint8_t>(g.opcode));
      put_u64(out_, g.start);
      put_u64(out_, g.length);
      end_record(out_, r);
    }
    // The summary CRC covers the summary and summary offset sections and the footer up to and
    // including summary_offset_start, its length field included: written first, not patched.
    put_u8(out_, static_cast<std::uint8_t>(Opcode::Footer));
    put_u64(out_, 8 + 8 + 4);
    put_u64(out_, summary_start);
    put_u64(out_, offsets_start);
    put_u32(out_, crc32_of(std::string_view(out_).substr(summary_at)));
    out_.append(kMagic);
    ok = write_out();
    if (ok && sync && ::fdatasync(fd_) != 0) ok = false;
  }
  if (fd_ >= 0 && ::close(fd_) != 0) ok = false;
  fd_ = -1;
  if (!ok) failed_ = true;
  return ok;
}

}  // namespace mitl::mcap
