#include "malformed.hpp"

#include <algorithm>
#include <string>

#include "mitlPubSubTypes.h"

namespace mitl::rogue {
namespace {

using Bytes = std::vector<std::uint8_t>;

// Marker values. A sequence of one element whose first field is a uint16 marker M serializes as
// 01 00 00 00 <M little-endian>: the 4 bytes before the marker are that sequence's length.
constexpr std::uint16_t kOutboxSender = 0xA001;    // Decision.outbox[0].sender
constexpr std::uint16_t kRequestOrigin = 0xA002;   // ...requests[0].origin
constexpr std::uint16_t kLinked = 0xA003;          // Observation.linked[0]
constexpr std::uint16_t kInboxSender = 0xA004;     // Observation.inbox[0].sender
constexpr std::uint8_t kReportKind = 0xEE;         // Decision.reports[0].kind, followed by .accepted
const std::string kFormula = "@@rogue-formula@@";  // requests[0].formula, followed by .accepted
const std::string kMission = "@@rogue-mission@@";  // reports[0].mission

/// CDR encapsulation header: CDR, little endian, no options.
const Bytes kHeader = {0x00, 0x01, 0x00, 0x00};

Bytes one_then(std::uint16_t marker) {
  return {0x01, 0x00, 0x00, 0x00, static_cast<std::uint8_t>(marker & 0xff), static_cast<std::uint8_t>(marker >> 8)};
}

Bytes text(const std::string& s) { return {s.begin(), s.end()}; }

mitl_wire::WireRadio carrier_radio(std::uint16_t sender, std::uint16_t recipient) {
  mitl_wire::WireRadio r;
  r.sender(sender);
  r.recipient(recipient);
  r.seq(1);
  r.kind(1);
  mitl_wire::WireRequest q;
  q.origin(kRequestOrigin);
  q.target(recipient);
  q.formula(kFormula);
  r.requests().push_back(q);
  r.accepted().push_back(true);
  return r;
}

Bytes carrier(WireKind kind, std::uint16_t robot) {
  switch (kind) {
    case WireKind::Decision: {
      mitl_wire::Decision d;
      d.robot(robot);
      d.outbox().push_back(carrier_radio(kOutboxSender, 0));
      mitl_wire::WireReport rep;
      rep.kind(kReportKind);
      rep.accepted(true);
      rep.mission(kMission);
      d.reports().push_back(rep);
      return serialize_real<mitl_wire::DecisionPubSubType>(d);
    }
    case WireKind::Observation: {
      mitl_wire::Observation o;
      o.robot(robot);
      o.linked().push_back(kLinked);
      o.inbox().push_back(carrier_radio(kInboxSender, robot));
      return serialize_real<mitl_wire::ObservationPubSubType>(o);
    }
    case WireKind::Status: {
      mitl_wire::Status s;
      s.robot(robot);
      s.pid(0xA0A0A0A0);
      s.state(1);
      return serialize_real<mitl_wire::StatusPubSubType>(s);
    }
    case WireKind::Control: {
      mitl_wire::Control c;
      c.command(1);
      c.run_id(0xA0A0A0A0A0A0A0A0ULL);
      return serialize_real<mitl_wire::ControlPubSubType>(c);
    }
  }
  return {};
}

/// Offset of the CDR uint32 that follows the NUL-terminated string `marker` (the length of
/// the next sequence); CDR aligns it to 4 relative to the end of the encapsulation header.
std::optional<std::size_t> u32_after_string(const Bytes& bytes, const std::string& marker) {
  auto at = find(bytes, text(marker));
  if (!at) return std::nullopt;
  const std::size_t end = *at + marker.size() + 1;  // past the NUL
  return kHeader.size() + ((end - kHeader.size() + 3) & ~std::size_t{3});
}

/// Sets one length field of the carrier to 0x7fffffff: a sequence count or a string length.
bool huge_length(WireKind kind, Bytes& bytes, std::mt19937_64& rng) {
  std::vector<std::optional<std::size_t>> sites;
  auto before = [&](const Bytes& pattern) {
    auto at = find(bytes, pattern);
    return at ? std::optional<std::size_t>(*at) : std::nullopt;
  };
  auto string_length = [&](const std::string& marker) {
    auto at = find(bytes, text(marker));
    return at && *at >= 4 ? std::optional<std::size_t>(*at - 4) : std::nullopt;
  };
  if (kind == WireKind::Decision) {
    sites = {before(one_then(kOutboxSender)), before(one_then(kRequestOrigin)), string_length(kFormula),
             string_length(kMission), before({0x01, 0x00, 0x00, 0x00, kReportKind, 0x01})};
  } else {
    sites = {before(one_then(kLinked)), before(one_then(kInboxSender)), before(one_then(kRequestOrigin)),
             string_length(kFormula), u32_after_string(bytes, kFormula)};
  }
  const auto& site = sites[std::uniform_int_distribution<std::size_t>(0, sites.size() - 1)(rng)];
  return site && put_u32(bytes, *site, 0x7fffffff);
}

/// Sets one boolean of the carrier to a byte that is neither 0 nor 1.
bool bad_bool(WireKind kind, Bytes& bytes, std::mt19937_64& rng) {
  const std::uint8_t value = static_cast<std::uint8_t>(std::uniform_int_distribution<int>(2, 255)(rng));
  std::optional<std::size_t> site;
  if (kind == WireKind::Decision && rng() % 2 == 0) {
    auto at = find(bytes, {0x01, 0x00, 0x00, 0x00, kReportKind, 0x01});
    if (at) site = *at + 5;  // WireReport.accepted right after .kind
  } else if (auto len = u32_after_string(bytes, kFormula)) {
    site = *len + 4;  // WireRadio.accepted[0], after the sequence length
  }
  if (!site || *site >= bytes.size() || bytes[*site] != 0x01) return false;
  bytes[*site] = value;
  return true;
}

constexpr std::uint64_t kRunMark = 0xA8A7A6A5A4A3A2A1ULL;  // run_id where the cut goes

Bytes u64_bytes(std::uint64_t v) {
  Bytes b;
  for (int i = 0; i < 8; ++i) b.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  return b;
}

/// The NUL carrier of bad_samples.hpp with its mark turned into a NUL byte.
std::optional<Bytes> nul_formula(WireKind kind, const Context& c) {
  Bytes bytes = kind == WireKind::Decision
                    ? serialize_real<mitl_wire::DecisionPubSubType>(nul_carrier_decision(c).sample)
                    : serialize_real<mitl_wire::ObservationPubSubType>(nul_carrier_observation(c).sample);
  const std::string marked = "R1@(1,1)" + std::string(1, kNulMark);
  auto at = find(bytes, text(marked));
  if (!at) return std::nullopt;
  bytes[*at + marked.size() - 1] = 0;
  return bytes;
}

}  // namespace

std::optional<RawSample> truncated_before_run(WireKind kind, const Context& c) {
  Bytes bytes;
  mitl_wire::WireCell cell;
  cell.row(c.grid.rows / 2);
  cell.col(c.grid.cols / 2);
  if (kind == WireKind::Decision) {
    mitl_wire::Decision d;
    d.robot(c.robot);
    d.tick(c.tick);
    d.next(cell);
    d.run_id(kRunMark);
    bytes = serialize_real<mitl_wire::DecisionPubSubType>(d);
  } else if (kind == WireKind::Observation) {
    mitl_wire::Observation o;
    o.robot(c.robot);
    o.tick(c.tick + 1);
    o.cell(cell);
    o.run_id(kRunMark);
    bytes = serialize_real<mitl_wire::ObservationPubSubType>(o);
  } else {
    return std::nullopt;
  }
  auto at = find(bytes, u64_bytes(kRunMark));
  if (!at) return std::nullopt;
  bytes.resize(*at);
  return RawSample{std::move(bytes), c.robot};
}

bool put_u32(Bytes& bytes, std::size_t at, std::uint32_t value) {
  if (at + 4 > bytes.size()) return false;
  for (int i = 0; i < 4; ++i) bytes[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(value >> (8 * i));
  return true;
}

std::optional<std::size_t> find(const Bytes& bytes, const Bytes& pattern) {
  if (bytes.size() < kHeader.size()) return std::nullopt;
  auto it = std::search(bytes.begin() + static_cast<std::ptrdiff_t>(kHeader.size()), bytes.end(), pattern.begin(),
                        pattern.end());
  if (it == bytes.end()) return std::nullopt;
  return static_cast<std::size_t>(it - bytes.begin());
}

std::vector<Category> raw_categories(WireKind kind) {
  std::vector<Category> c = {Category::RawRandom, Category::RawTruncated, Category::RawBadHeader, Category::RawEmpty};
  if (kind == WireKind::Decision || kind == WireKind::Observation) {
    c.insert(c.begin() + 2, {Category::RawHugeLength, Category::RawBadBool, Category::BadString});
  }
  return c;
}

std::optional<RawSample> make_raw(WireKind kind, Category category, const Context& c) {
  std::mt19937_64& rng = *c.rng;
  RawSample raw;
  raw.key = c.robot;
  Bytes bytes = carrier(kind, c.robot);
  if (bytes.size() <= kHeader.size()) return std::nullopt;
  switch (category) {
    case Category::RawRandom: {
      bytes = kHeader;
      const std::size_t n = std::uniform_int_distribution<std::size_t>(1, 512)(rng);
      for (std::size_t i = 0; i < n; ++i) bytes.push_back(static_cast<std::uint8_t>(rng()));
      break;
    }
    case Category::RawTruncated:
      // Half of them stop exactly before the run id: valid but for the missing field.
      if ((kind == WireKind::Decision || kind == WireKind::Observation) && rng() % 2 == 0) {
        return truncated_before_run(kind, c);
      }
      bytes.resize(std::uniform_int_distribution<std::size_t>(kHeader.size() + 1, bytes.size() - 1)(rng));
      break;
    case Category::RawHugeLength:
      if (!huge_length(kind, bytes, rng)) return std::nullopt;
      break;
    case Category::RawBadBool:
      if (!bad_bool(kind, bytes, rng)) return std::nullopt;
      break;
    case Category::RawBadHeader:
      // Byte 1 is the representation id: 0..3 are (PL_)CDR_BE/LE; anything else is unknown.
      bytes[1] = static_cast<std::uint8_t>(std::uniform_int_distribution<int>(4, 255)(rng));
      break;
    case Category::RawEmpty:
      bytes = kHeader;
      break;
    case Category::BadString: {
      auto nul = nul_formula(kind, c);
      if (!nul) return std::nullopt;
      bytes = std::move(*nul);
      break;
    }
    default:
      return std::nullopt;
  }
  raw.bytes = std::move(bytes);
  return raw;
}

}  // namespace mitl::rogue
