#pragma once
/// \file fault_spec.hpp
/// Faults of an experiment campaign, in the grammar `mitl launch --fault` accepts
/// (`kill:R3@20`, `stall:R1@10:5`, `loss:0.3`, `delay:R2:3`), and which run mode can realise
/// which kind. A new kind is a new FaultKind, one row of fault_kinds() and its case in
/// parse_fault(); the campaign parser, the run ids, the command lines and the result columns
/// take it from there.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/base/result.hpp"

namespace mitl {

/// What a fault does. Order is the canonical order of fault columns and run ids.
enum class FaultKind {
  Loss,   ///< `loss:P`: the world drops each radio message with probability P (seeded)
  Kill,   ///< `kill:R@T`: SIGKILL robot R's process at time T (time units)
  Stall,  ///< `stall:R@T:S`: SIGSTOP robot R's process at time T for S wall seconds
  Delay,  ///< `delay:R:K`: deliveries to R arrive K ticks late
};

/// How a campaign runs each of its runs: `mitl sim` (one process, in-memory bus) or
/// `mitl launch` (one OS process per robot over DDS).
enum class RunMode { Sim, Launch };

/// "sim" or "launch".
[[nodiscard]] const char* to_string(RunMode m);

/// One row of the fault table.
struct FaultKindInfo {
  FaultKind kind;
  std::string_view name;     ///< the campaign key and the --fault prefix: "kill"
  std::string_view grammar;  ///< for messages: "ROBOT@TIME"
  bool sim = false;          ///< `mitl sim` can realise it
  bool launch = false;       ///< `mitl launch` can realise it
  bool targets_process = false;  ///< it acts on a robot's process at a time (kill, stall): detection latency applies
};

/// Every fault kind, in FaultKind order.
[[nodiscard]] std::span<const FaultKindInfo> fault_kinds();
/// The row of `kind`.
[[nodiscard]] const FaultKindInfo& fault_kind_info(FaultKind kind);
/// The row named `name`; nullptr for an unknown name.
[[nodiscard]] const FaultKindInfo* find_fault_kind(std::string_view name);
/// Can runs of mode `m` realise faults of `kind`?
[[nodiscard]] bool mode_supports(RunMode m, FaultKind kind);

/// One parsed fault.
struct FaultSpec {
  FaultKind kind = FaultKind::Loss;
  std::string robot;    ///< kill, stall, delay
  double at = 0;        ///< kill, stall: time units
  double seconds = 0;   ///< stall: wall seconds
  double loss = 0;      ///< loss: probability in [0, 1]
  int ticks = 0;        ///< delay
  std::string text;     ///< the value as written after "kind:" ("R3@20"), used in ids and columns
  friend bool operator==(const FaultSpec&, const FaultSpec&) = default;
};

/// Parses the part after "kind:" of a fault (`R3@20` for kill). Numbers are plain decimals
/// >= 0 (and <= 1e9); a loss is in [0, 1], a delay a whole number of ticks. Robot names are
/// checked only for shape here (a robot of the scenario is the campaign loader's business).
/// The failure is one sentence naming the expected grammar.
[[nodiscard]] Result<FaultSpec, std::string> parse_fault(FaultKind kind, std::string_view value);

/// The `--fault` argument of `mitl launch`: "kill:R3@20".
[[nodiscard]] std::string fault_argument(const FaultSpec& f);

/// The tick at which a fault acting at time `at` (units) fires, as `mitl launch` computes it:
/// the first tick at or after at * ticks_per_unit.
[[nodiscard]] long long fault_tick(double at, int ticks_per_unit);

}  // namespace mitl
