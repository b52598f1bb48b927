#include "mitl/experiment/fault_spec.hpp"

#include <array>
#include <charconv>
#include <cmath>

#include "mitl/base/error.hpp"

namespace mitl {
namespace {

constexpr std::array<FaultKindInfo, 4> kKinds = {{
    {FaultKind::Loss, "loss", "PROBABILITY", true, true, false},
    {FaultKind::Kill, "kill", "ROBOT@TIME", false, true, true},
    {FaultKind::Stall, "stall", "ROBOT@TIME:SECONDS", false, true, true},
    {FaultKind::Delay, "delay", "ROBOT:TICKS", false, true, false},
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
      char buf[32];
      const auto [e, ec] = std::to_chars(buf, buf + sizeof buf, f.loss);
      if (ec == std::errc()) f.text.assign(buf, e);
      return f;
    }
    case FaultKind::Kill:
    case FaultKind::Stall: {
      const auto at = value.find('@');
      if (at == std::string_view::npos || !robot_name(value.substr(0, at))) return R::failure(expected);
      f.robot = std::string(value.substr(0, at));
      std::string_view when = value.substr(at + 1);
      if (kind == FaultKind::Stall) {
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

long long fault_tick(double at, int ticks_per_unit) {
  return static_cast<long long>(std::ceil(at * ticks_per_unit - 1e-9));
}

}  // namespace mitl
