#pragma once
// Campaign texts and the bad-input check shared by campaign_test and planning_campaign_test.
#include <gtest/gtest.h>

#include <ostream>
#include <string>

#include "mitl/experiment/campaign.hpp"

namespace mitl::testing {

/// parse_campaign() of `text` as "c.yaml", which must succeed (else a test failure and an empty
/// campaign).
inline Campaign parse_ok(const std::string& text) {
  auto c = parse_campaign(text, "c.yaml");
  if (!c) ADD_FAILURE() << c.error().format() << "\nfor\n" << text;
  return c ? std::move(c).value() : Campaign{};
}

/// A sim campaign using every key of modes sim and launch that needs no files.
inline const char* const kGood = R"(name: small
scenarios: [a/one.yaml, b/two.yaml]
mode: sim
exchange: [paper, eager]
faults:
  loss: [0, 0.25]
seeds: [7, 3]
jobs: 3
timeout_s: 12.5
)";

/// A campaign the parser must refuse: the diagnostic's line, key and part of its message.
struct BadCase {
  const char* name;
  std::string text;
  int line;
  std::string key;
  std::string message_part;
};

inline void PrintTo(const BadCase& b, std::ostream* os) { *os << b.name; }

/// The parse of b.text as "bad.yaml" fails with b's line, key and message part, and the
/// formatted diagnostic names file and line.
inline void expect_names_line_and_key(const BadCase& b) {
  auto c = parse_campaign(b.text, "bad.yaml");
  ASSERT_FALSE(c.ok()) << b.name;
  const Diagnostic& d = c.error();
  EXPECT_EQ(d.file, "bad.yaml");
  EXPECT_EQ(d.line, b.line) << d.format();
  EXPECT_EQ(d.key, b.key) << d.format();
  EXPECT_NE(d.message.find(b.message_part), std::string::npos) << d.format();
  const std::string shown = d.format();
  EXPECT_NE(shown.find("bad.yaml:" + std::to_string(b.line)), std::string::npos) << shown;
}

}  // namespace mitl::testing
