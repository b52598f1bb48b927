// The run journal (DIR/run.mcap) as the reference MCAP implementation reads it: `mitl sim` on the
// case study and on a generated scenario, then tests/node/check_journal.mjs reads the journal
// with @mcap/core (indexed and stream readers, CRCs on), validates every message against
// Foxglove's published JSON schemas and the schemas embedded in the file, and compares it with
// trace.json. Then copies cut off at points spread over the file (a writer killed half-way):
// `mitl trace CUT --check` rebuilds a trace from each, and the checker reads the cut with the
// stream reader and compares it with that trace. Without `node` the tests are skipped, unless
// MITL_REQUIRE_NODE is set (deploy/test.sh sets it), which makes them fail; tests/node/node_modules
// comes from `npm ci` in tests/node.
#include <gtest/gtest.h>
#include <stdlib.h>  // mkdtemp

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "support/shell.hpp"

namespace {

namespace fs = std::filesystem;
using mitl::testing::CommandResult;
using mitl::testing::run_shell;

const std::string kCli = MITL_CLI;
const std::string kRoot = MITL_SOURCE_DIR;
const fs::path kNodeDir = fs::path(kRoot) / "tests" / "node";
const fs::path kPaper = fs::path(kRoot) / "deploy" / "scenarios" / "paper_case_study.yaml";

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, std::string_view bytes) {
  std::ofstream(p, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Single-quoted for /bin/sh; the paths used here never contain a quote.
std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

std::uint64_t le(std::string_view b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= static_cast<std::uint64_t>(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}

/// Where the top-level records of an MCAP file lie, only to choose where to cut it (the
/// checking is @mcap/core's): the end of the first chunk, the end of the chunk that holds the
/// /mitl/run message (a cut before it leaves no run: `mitl trace` exits 2), the ends of the
/// chunks and around DataEnd.
struct Layout {
  std::size_t first_chunk_end = 0;
  std::size_t run_end = 0;
  std::vector<std::size_t> record_ends;
  std::vector<std::pair<std::size_t, std::size_t>> chunks;  ///< [begin, end) of each Chunk record
};

Layout layout_of(std::string_view b) {
  Layout l;
  const std::string_view magic("\x89MCAP0\r\n", 8);
  if (b.substr(0, 8) != magic) return l;
  long run_channel = -1;
  std::size_t at = 8;
  while (at + 9 <= b.size()) {
    const auto op = static_cast<unsigned char>(b[at]);
    const std::uint64_t len = le(b, at + 1, 8);
    if (len > b.size() - at - 9) break;
    const std::string_view body = b.substr(at + 9, len);
    const std::size_t end = at + 9 + len;
    if (op == 0x06) l.record_ends.push_back(end);  // a chunk, without its message indexes
    if (op == 0x0F) {                              // DataEnd: before it, every chunk is indexed
      l.record_ends.push_back(at);
      l.record_ends.push_back(end);
    }
    if (op == 0x04 && body.size() >= 8) {  // Channel: id, schema id, topic
      const auto n = le(body, 4, 4);
      if (body.substr(8, n) == "/mitl/run") run_channel = static_cast<long>(le(body, 0, 2));
    }
    if (op == 0x06) {  // Chunk: start, end, uncompressed size, crc, compression, records
      if (l.first_chunk_end == 0) l.first_chunk_end = end;
      l.chunks.emplace_back(at, end);
      if (body.size() < 32) break;
      const auto clen = le(body, 28, 4);
      const std::size_t records = 28 + 4 + clen + 8;
      if (clen == 0 && l.run_end == 0) {
        for (std::size_t r = records; r + 9 <= body.size();) {
          const std::uint64_t rl = le(body, r + 1, 8);
          if (rl > body.size() - r - 9) break;
          if (body[r] == 0x05 && static_cast<long>(le(body, r + 9, 2)) == run_channel) l.run_end = end;
          r += 9 + rl;
        }
      }
    }
    if (op == 0x05 && l.run_end == 0 && static_cast<long>(le(body, 0, 2)) == run_channel) l.run_end = end;
    if (op == 0x02) break;  // Footer
    at = end;
  }
  return l;
}

/// Each test works in its own mkdtemp directory, removed with everything in it afterwards.
class JournalNode : public ::testing::Test {
 protected:
  void SetUp() override {
    const CommandResult which = run_shell("command -v node");
    if (which.code == 0 && !which.output.empty()) {
      node_ = which.output.substr(0, which.output.find('\n'));
    } else {
      if (std::getenv("MITL_REQUIRE_NODE") != nullptr) FAIL() << "MITL_REQUIRE_NODE is set but node is not on PATH";
      GTEST_SKIP() << "node is not on PATH (apt-get install nodejs npm; MITL_REQUIRE_NODE=1 makes this a failure)";
    }
    ASSERT_TRUE(fs::is_directory(kNodeDir / "node_modules" / "@mcap" / "core") &&
                fs::is_directory(kNodeDir / "node_modules" / "@foxglove" / "schemas") &&
                fs::is_directory(kNodeDir / "node_modules" / "ajv"))
        << (kNodeDir / "node_modules").string() << " is missing or incomplete: run `npm ci` in " << kNodeDir.string();
    std::string tmpl = (fs::temp_directory_path() / "mitl_journal_node_XXXXXX").string();
    ASSERT_NE(::mkdtemp(tmpl.data()), nullptr);
    dir_ = tmpl;
  }
  void TearDown() override {
    std::error_code ec;
    if (!dir_.empty()) fs::remove_all(dir_, ec);
  }

  CommandResult mitl(const std::string& args) { return run_shell(q(kCli) + " " + args); }

  CommandResult check(const fs::path& journal, const fs::path& trace, bool truncated) {
    return run_shell(q(node_) + " " + q(kNodeDir / "check_journal.mjs") + " " + q(journal) + " " + q(trace) +
                     (truncated ? " --truncated" : ""));
  }

  /// `mitl sim SCENARIO --out DIR/NAME`: the directory with trace.json and run.mcap.
  fs::path simulate(const fs::path& scenario, const std::string& name) {
    const fs::path out = dir_ / name;
    const CommandResult r = mitl("sim " + q(scenario) + " --out " + q(out));
    EXPECT_TRUE(r.code == 0 || r.code == 1) << "mitl sim " << scenario << ": exit " << r.code << "\n" << r.output;
    EXPECT_TRUE(fs::is_regular_file(out / "trace.json")) << r.output;
    EXPECT_TRUE(fs::is_regular_file(out / "run.mcap")) << r.output;
    return out;
  }

  /// The complete journal, then cut copies of it, through the reference reader.
  void check_run(const fs::path& run) {
    const fs::path journal = run / "run.mcap";
    ASSERT_TRUE(fs::is_regular_file(journal) && fs::is_regular_file(run / "trace.json")) << "mitl sim wrote no journal and trace";
    {
      const CommandResult r = check(journal, run / "trace.json", false);
      ASSERT_EQ(r.code, 0) << "the complete journal " << journal << ":\n" << r.output;
      EXPECT_NE(r.output.find("check_journal: OK"), std::string::npos) << r.output;
    }
    const std::string bytes = slurp(journal);
    const Layout l = layout_of(bytes);
    ASSERT_GT(l.first_chunk_end, 0u) << "no chunk in " << journal;
    ASSERT_GT(l.run_end, 0u) << "no /mitl/run message found in " << journal;
    const std::size_t size = bytes.size();
    ASSERT_GT(size, l.first_chunk_end + 64);
    // From just after the first chunk to just before the end: record boundaries (the reader
    // stops between records), a byte into the next record, evenly spread points (mostly inside
    // a chunk), the summary, the footer, the trailing magic.
    std::vector<std::size_t> cuts{l.first_chunk_end, l.first_chunk_end + 1, size - 8 - 29, size - 8, size - 4, size - 1};
    for (int i = 1; i <= 6; ++i) cuts.push_back(l.first_chunk_end + (size - 1 - l.first_chunk_end) * i / 7);
    for (const std::size_t e : l.record_ends)
      if (e > l.first_chunk_end) cuts.push_back(e);
    std::sort(cuts.begin(), cuts.end());
    cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
    std::erase_if(cuts, [&](std::size_t c) { return c < l.first_chunk_end || c >= size; });
    int checked = 0;
    for (const std::size_t cut : cuts) {
      const std::string name = "cut_" + std::to_string(cut);
      const fs::path part = run / (name + ".mcap"), rebuilt = run / (name + ".json");
      spit(part, std::string_view(bytes).substr(0, cut));
      const CommandResult t = mitl("trace " + q(part) + " --out " + q(rebuilt) + " --check");
      if (t.code == 2 && cut < l.run_end) continue;  // no /mitl/run message yet: not a journal of a run
      EXPECT_TRUE(t.code == 0 || t.code == 1) << "mitl trace " << part << " (cut at " << cut << " of " << size << "): exit "
                                              << t.code << "\n" << t.output;
      if (!fs::is_regular_file(rebuilt)) {
        ADD_FAILURE() << "mitl trace wrote no trace for the cut at " << cut << "\n" << t.output;
        continue;
      }
      const CommandResult r = check(part, rebuilt, true);
      EXPECT_EQ(r.code, 0) << "the journal cut at byte " << cut << " of " << size << ":\n" << r.output;
      ++checked;
      fs::remove(part);
      fs::remove(rebuilt);
    }
    EXPECT_GE(checked, 5) << "too few cut points past the /mitl/run message";
  }

  std::string node_;
  fs::path dir_;
};

TEST_F(JournalNode, CaseStudyJournalReadsWithTheReferenceReader) { check_run(simulate(kPaper, "paper")); }

TEST_F(JournalNode, GeneratedScenarioJournalReadsWithTheReferenceReader) {
  const fs::path scenario = dir_ / "generated.yaml";
  const CommandResult g = mitl("generate --robots 4 --seed 3 --out " + q(scenario));
  ASSERT_EQ(g.code, 0) << g.output;
  check_run(simulate(scenario, "generated"));
}

// A longer run: the journal is flushed every 50 ms while the run goes (JournalPolicy), so this
// one has several chunks and tick batches (the two above usually have two chunks: the header's
// and the rest), and the cuts fall between and inside batches of a running journal.
TEST_F(JournalNode, LongerRunJournalOfSeveralChunks) {
  const fs::path scenario = dir_ / "generated32.yaml";
  const CommandResult g = mitl("generate --robots 32 --seed 3 --out " + q(scenario));
  ASSERT_EQ(g.code, 0) << g.output;
  check_run(simulate(scenario, "generated32"));
}

// The checker is not vacuous: it refuses a complete journal called truncated, a cut one called
// complete, a flipped byte in a chunk (CRC), and a trace that differs from the journal.
TEST_F(JournalNode, TheCheckerRefusesDamage) {
  const fs::path run = simulate(kPaper, "paper");
  const fs::path journal = run / "run.mcap", trace = run / "trace.json";
  ASSERT_TRUE(fs::is_regular_file(journal) && fs::is_regular_file(trace)) << "mitl sim wrote no journal and trace";
  const std::string bytes = slurp(journal);
  const Layout l = layout_of(bytes);
  ASSERT_FALSE(l.chunks.empty());

  CommandResult r = check(journal, trace, true);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("complete"), std::string::npos) << r.output;

  const fs::path cut = dir_ / "cut.mcap";
  spit(cut, std::string_view(bytes).substr(0, bytes.size() - 1));
  r = check(cut, trace, false);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("incomplete"), std::string::npos) << r.output;

  // A byte in the middle of the last chunk's records.
  std::string flipped = bytes;
  const std::size_t chunk_mid = (l.chunks.back().first + l.chunks.back().second) / 2;
  flipped[chunk_mid] = static_cast<char>(flipped[chunk_mid] ^ 0x20);
  const fs::path bad = dir_ / "flipped.mcap";
  spit(bad, flipped);
  r = check(bad, trace, false);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("CRC"), std::string::npos) << r.output;

  std::string text = slurp(trace);
  const auto at = text.find("\"satisfied\": true");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, 17, "\"satisfied\": false");
  const fs::path other = dir_ / "other.json";
  spit(other, text);
  r = check(journal, other, false);
  EXPECT_EQ(r.code, 1) << r.output;
  EXPECT_NE(r.output.find("verdict"), std::string::npos) << r.output;
}

}  // namespace
