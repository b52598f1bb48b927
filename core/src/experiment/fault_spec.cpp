#include "mitl/experiment/fault_spec.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "mitl/base/error.hpp"
#include "mitl/experiment/hosts_file.hpp"

namespace mitl {
namespace {

constexpr std::array<FaultKindInfo, 8> kKinds = {{
    {FaultKind::Loss, "loss", "PROBABILITY", true, true, false, false},
    {FaultKind::Kill, "kill", "ROBOT@TIME", false, true, true, false},
    {FaultKind::Stall, "stall", "ROBOT@TIME:SECONDS", false, true, true, false},
    {FaultKind::Delay, "delay", "ROBOT:TICKS", false, true, false, false},
    {FaultKind::Partition, "partition", "HOST@TIME:SECONDS", false, true, false, true},
    {FaultKind::NetLoss, "netloss", "HOST:PROBABILITY", false, true, false, true},
    {FaultKind::Flap, "flap", "HOST@TIME:SECONDS:COUNT", false, true, false, true},
    {FaultKind::Restart, "restart", "ROBOT@TIME:SECONDS", false, true, true, false},
}};

// A plain non-negative decimal (digits, one optional '.', digits), at most 1e9.
std::optional<double> plain_number(std::string_view s) {
  if (s.empty() || s.size() > 32) return std::nullopt;
  bool dot = false, digit = false;
  for (char c : s) {
    if (c == '.' && !dot) dot = true;
    else if (c >= '0' && c <= '9') digit = true;
    else return std::nullopt;
  }
  if (!digit) return std::nullopt;
  double v = 0;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, std::chars_format::fixed);
  if (ec != std::errc() || end != s.data() + s.size() || !(v >= 0) || v > 1e9) return std::nullopt;
  return v;
}

// Letters, digits and '_', not starting with a digit (the scenario's robot names).
bool robot_name(std::string_view s) {
  if (s.empty() || s.size() > 64 || (s.front() >= '0' && s.front() <= '9')) return false;
  for (char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

// The shortest decimal that reads back as `v` (one spelling per value: "0.10" is "0.1").
std::string shortest(double v) {
  char buf[32];
  const auto [e, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, e) : std::string();
}

}  // namespace

const char* to_string(RunMode m) { return m == RunMode::Sim ? "sim" : "launch"; }

std::span<const FaultKindInfo> fault_kinds() { return kKinds; }

const FaultKindInfo& fault_kind_info(FaultKind kind) {
  for (const auto& k : kKinds)
    if (k.kind == kind) return k;
  throw InvalidArgument("unknown fault kind");
}

const FaultKindInfo* find_fault_kind(std::string_view name) {
  for (const auto& k : kKinds)
    if (k.name == name) return &k;
  return nullptr;
}

bool mode_supports(RunMode m, FaultKind kind) {
  const FaultKindInfo& k = fault_kind_info(kind);
  return m == RunMode::Sim ? k.sim : k.launch;
}

Result<FaultSpec, std::string> parse_fault(FaultKind kind, std::string_view value) {
  using R = Result<FaultSpec, std::string>;
  const FaultKindInfo& info = fault_kind_info(kind);
  const std::string expected = "expected " + std::string(info.name) + " " + std::string(info.grammar) + ", got '" +
                               std::string(value.substr(0, 80)) + "'";
  FaultSpec f;
  f.kind = kind;
  f.text = std::string(value);
  switch (kind) {
    case FaultKind::Loss: {
      const auto p = plain_number(value);
      if (!p) return R::failure(expected + " (a number between 0 and 1)");
      if (*p > 1) return R::failure("a loss probability must be between 0 and 1, got " + std::string(value));
      f.loss = *p;
      // One spelling per value ("0.10" and "0.1" are the same run): the shortest round trip.
      if (const std::string t = shortest(f.loss); !t.empty()) f.text = t;
      return f;
    }
    case FaultKind::NetLoss: {
      const auto c = value.rfind(':');
      if (c == std::string_view::npos || !is_host_name(value.substr(0, c)))
        return R::failure(expected + " (HOST: a host of the hosts file)");
      f.host = std::string(value.substr(0, c));
      const auto p = plain_number(value.substr(c + 1));
      if (!p || *p > 1) return R::failure(expected + " (PROBABILITY: a number between 0 and 1)");
      f.loss = *p;
      if (const std::string t = shortest(f.loss); !t.empty()) f.text = f.host + ":" + t;
      return f;
    }
    case FaultKind::Partition:
    case FaultKind::Flap: {
      const auto at = value.find('@');
      if (at == std::string_view::npos || !is_host_name(value.substr(0, at)))
        return R::failure(expected + " (HOST: a host of the hosts file)");
      f.host = std::string(value.substr(0, at));
      std::string_view rest = value.substr(at + 1);
      f.count = 1;
      if (kind == FaultKind::Flap) {
        const auto c = rest.rfind(':');
        if (c == std::string_view::npos) return R::failure(expected);
        const auto n = plain_number(rest.substr(c + 1));
        if (!n || *n != std::floor(*n) || *n < 1 || *n > 1000)
          return R::failure(expected + " (COUNT: a whole number of partitions, 1 to 1000)");
        f.count = static_cast<int>(*n);
        rest = rest.substr(0, c);
      }
      const auto c = rest.find(':');
      if (c == std::string_view::npos) return R::failure(expected);
      const auto s = plain_number(rest.substr(c + 1));
      if (!s || *s <= 0 || *s > 1e6) return R::failure(expected + " (SECONDS: a positive number of wall seconds)");
      f.seconds = *s;
      const auto t = plain_number(rest.substr(0, c));
      if (!t) return R::failure(expected + " (TIME: a non-negative number of time units)");
      f.at = *t;
      return f;
    }
    case FaultKind::Kill:
    case FaultKind::Stall:
    case FaultKind::Restart: {
      const auto at = value.find('@');
      if (at == std::string_view::npos || !robot_name(value.substr(0, at))) return R::failure(expected);
      f.robot = std::string(value.substr(0, at));
      std::string_view when = value.substr(at + 1);
      if (kind == FaultKind::Stall || kind == FaultKind::Restart) {
        const auto c = when.find(':');
        if (c == std::string_view::npos) return R::failure(expected);
        const auto s = plain_number(when.substr(c + 1));
        if (!s) return R::failure(expected + " (SECONDS: a non-negative number)");
        f.seconds = *s;
        when = when.substr(0, c);
      }
      const auto t = plain_number(when);
      if (!t) return R::failure(expected + " (TIME: a non-negative number of time units)");
      f.at = *t;
      return f;
    }
    case FaultKind::Delay: {
      const auto c = value.rfind(':');
      if (c == std::string_view::npos || !robot_name(value.substr(0, c))) return R::failure(expected);
      f.robot = std::string(value.substr(0, c));
      const auto t = plain_number(value.substr(c + 1));
      if (!t || *t != std::floor(*t) || *t > 1e6) return R::failure(expected + " (TICKS: a whole number of ticks)");
      f.ticks = static_cast<int>(*t);
      return f;
    }
  }
  return R::failure(expected);
}

std::string fault_argument(const FaultSpec& f) { return std::string(fault_kind_info(f.kind).name) + ":" + f.text; }

std::vector<std::pair<double, double>> partition_windows(const FaultSpec& f) {
  std::vector<std::pair<double, double>> out;
  if (f.kind != FaultKind::Partition && f.kind != FaultKind::Flap) return out;
  const int n = f.kind == FaultKind::Flap ? f.count : 1;
  for (int k = 0; k < n; ++k) out.emplace_back(2.0 * k * f.seconds, (2.0 * k + 1) * f.seconds);
  return out;
}

long long fault_tick(double at, int ticks_per_unit) {
  return static_cast<long long>(std::ceil(at * ticks_per_unit - 1e-9));
}

}  // namespace mitl
