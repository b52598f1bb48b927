// The MCAP writer and reader (core/include/mitl/journal/mcap_*.hpp): what is written reads
// back, every prefix of a file (a writer killed at any moment) reads as a truncated file with
// a prefix of its messages, and damage before the end is an error, not a truncation. The
// reference reader (@mcap/core) checks the same files in tests/integration/journal_node_test.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "mitl/base/error.hpp"
#include "mitl/journal/mcap_reader.hpp"
#include "mitl/journal/mcap_writer.hpp"
#include "support/journal_support.hpp"

namespace mitl::mcap {
namespace {

namespace fs = std::filesystem;

using mitl::testing::slurp;
struct TempDir : mitl::testing::TempDir {
  TempDir() : mitl::testing::TempDir("mitl_mcap_test") {}
};

/// Writes `flushes` chunks of messages on two channels and returns the messages written.
std::vector<Message> write_file(const fs::path& p, int flushes, bool close) {
  auto w = McapWriter::create(p.string(), "test", "mcap_test");
  EXPECT_TRUE(w.ok());
  McapWriter& m = *w.value();
  const auto s = m.add_schema("test.A", "jsonschema", R"({"type":"object"})");
  const auto a = m.add_channel("/a", "json", s, {{"k", "v"}});
  const auto b = m.add_channel("/b", "json", 0);
  std::vector<Message> out;
  std::uint32_t seq_a = 0, seq_b = 0;
  for (int f = 0; f < flushes; ++f) {
    for (int i = 0; i < 5; ++i) {
      const std::uint64_t t = static_cast<std::uint64_t>(f * 10 + i) * 1000;
      const std::string data = "{\"f\":" + std::to_string(f) + ",\"i\":" + std::to_string(i) + "}";
      const bool on_a = i % 2 == 0;
      m.write(on_a ? a : b, t, t + 1, data);
      out.push_back(Message{on_a ? a : b, on_a ? seq_a++ : seq_b++, t, t + 1, data});
    }
    EXPECT_TRUE(m.flush());
  }
  if (close) {
    EXPECT_TRUE(m.close());
  }
  return out;
}

TEST(Mcap, WhatIsWrittenReadsBack) {
  TempDir dir;
  const fs::path p = dir.path / "a.mcap";
  const auto written = write_file(p, 3, true);
  auto r = read_mcap_file(p.string());
  ASSERT_TRUE(r.ok()) << r.error().format();
  const McapFile& f = r.value();
  EXPECT_TRUE(f.complete);
  EXPECT_EQ(f.profile, "test");
  EXPECT_EQ(f.library, "mcap_test");
  ASSERT_EQ(f.schemas.size(), 1u);
  EXPECT_EQ(f.schemas[0].name, "test.A");
  ASSERT_EQ(f.channels.size(), 2u);
  EXPECT_EQ(f.channels[0].metadata.at("k"), "v");
  EXPECT_EQ(f.channels[1].schema_id, 0);
  EXPECT_EQ(f.messages, written);
  EXPECT_TRUE(f.truncation.empty());
}

TEST(Mcap, EveryPrefixReadsAsATruncatedFileWithAPrefixOfTheMessages) {
  TempDir dir;
  const fs::path p = dir.path / "a.mcap";
  const auto written = write_file(p, 4, true);
  const std::string bytes = slurp(p);
  std::size_t last_count = 0;
  for (std::size_t n = kMagic.size(); n <= bytes.size(); ++n) {
    auto r = read_mcap(std::string_view(bytes).substr(0, n), "cut");
    if (!r.ok()) {
      // Only a cut before the Header is complete is not an MCAP file at all.
      EXPECT_LT(n, kMagic.size() + 9 + 8 + 4 + 9) << "cut at " << n << ": " << r.error().format();
      continue;
    }
    const McapFile& f = r.value();
    EXPECT_EQ(f.complete, n == bytes.size()) << n;
    EXPECT_EQ(f.truncation.empty(), f.complete) << n;
    ASSERT_LE(f.messages.size(), written.size());
    EXPECT_TRUE(std::equal(f.messages.begin(), f.messages.end(), written.begin())) << n;
    EXPECT_GE(f.messages.size(), last_count) << "a longer prefix read fewer messages at " << n;
    last_count = f.messages.size();
  }
  EXPECT_EQ(last_count, written.size());
}

TEST(Mcap, AFileLeftWithoutCloseReadsEveryFlushedMessage) {
  TempDir dir;
  const fs::path p = dir.path / "a.mcap";
  {
    auto w = McapWriter::create(p.string(), "", "mcap_test");
    ASSERT_TRUE(w.ok());
    const auto c = w.value()->add_channel("/a", "json", 0);
    w.value()->write(c, 1, 1, "{}");
    ASSERT_TRUE(w.value()->flush());
    w.value()->write(c, 2, 2, "{\"not\":\"flushed\"}");
    // What a SIGKILL leaves: the file as of the last flush (the writer's buffer is lost).
    fs::copy_file(p, dir.path / "killed.mcap");
  }
  auto r = read_mcap_file((dir.path / "killed.mcap").string());
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r.value().complete);
  ASSERT_EQ(r.value().messages.size(), 1u);
  EXPECT_EQ(r.value().messages[0].data, "{}");
}

TEST(Mcap, DamageBeforeTheEndIsAnErrorNotATruncation) {
  TempDir dir;
  const fs::path p = dir.path / "a.mcap";
  write_file(p, 3, true);
  std::string bytes = slurp(p);
  // A byte inside the first chunk's records: its CRC no longer holds.
  const std::size_t chunk = bytes.find("{\"f\":0");
  ASSERT_NE(chunk, std::string::npos);
  bytes[chunk + 2] = 'g';
  auto r = read_mcap(bytes, "damaged");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("CRC"), std::string::npos) << r.error().message;
  EXPECT_EQ(r.error().file, "damaged");
}

TEST(Mcap, NotAnMcapFileIsAnError) {
  EXPECT_FALSE(read_mcap("", "empty").ok());
  EXPECT_FALSE(read_mcap("{\"format\": \"mitl-trace/1\"}", "json").ok());
  EXPECT_FALSE(read_mcap_file("/nonexistent/dir/x.mcap").ok());
  // The magic and then not a Header.
  std::string bytes(kMagic);
  bytes += std::string("\x05\x01\x00\x00\x00\x00\x00\x00\x00\x00", 10);
  EXPECT_FALSE(read_mcap(bytes, "x").ok());
}

TEST(Mcap, RandomBytesAfterTheMagicNeverCrashTheReader) {
  std::mt19937_64 rng(7);
  for (int i = 0; i < 2000; ++i) {
    std::string bytes(kMagic);
    const std::size_t n = rng() % 200;
    for (std::size_t k = 0; k < n; ++k) bytes.push_back(static_cast<char>(rng() & 0xFF));
    (void)read_mcap(bytes, "random");  // any answer but a crash or a hang
  }
}

TEST(Mcap, MisuseThrows) {
  TempDir dir;
  auto w = McapWriter::create((dir.path / "a.mcap").string(), "", "t");
  ASSERT_TRUE(w.ok());
  EXPECT_THROW((void)w.value()->add_channel("/a", "json", 7), InvalidArgument);
  EXPECT_THROW(w.value()->write(3, 0, 0, ""), InvalidArgument);
  EXPECT_TRUE(w.value()->close());
  EXPECT_THROW(w.value()->write(0, 0, 0, ""), InvalidState);
  EXPECT_FALSE(McapWriter::create((dir.path / "no" / "such" / "dir.mcap").string(), "", "t").ok());
}

}  // namespace
}  // namespace mitl::mcap
