#pragma once
/// \file fault_spec.hpp
/// Faults of an experiment campaign, in the grammar `mitl launch --fault` accepts
/// (`kill:R3@20`, `stall:R1@10:5`, `loss:0.3`, `delay:R2:3`, and the network faults
/// `partition:c@10:4`, `netloss:b:0.05`, `flap:c@10:3:2` of a run on several hosts), and which run
/// mode can realise which kind. A new kind is a new FaultKind, one row of fault_kinds() and its case in
/// parse_fault(); the campaign parser, the run ids, the command lines and the result columns
/// take it from there.
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mitl/base/result.hpp"

namespace mitl {

/// What a fault does. Order is the canonical order of fault columns and run ids.
enum class FaultKind {
  Loss,   ///< `loss:P`: the world drops each radio message with probability P (seeded)
  Kill,   ///< `kill:R@T`: SIGKILL robot R's process at time T (time units)
  Stall,  ///< `stall:R@T:S`: SIGSTOP robot R's process at time T for S wall seconds
  Delay,  ///< `delay:R:K`: deliveries to R arrive K ticks late
  /// `partition:H@T:D`: host H (of the hosts file) cut off from all others at time T (units) for
  /// D wall seconds (nftables rules in its network namespace; needs `mitl launch --hosts`)
  Partition,
  NetLoss,  ///< `netloss:H:P`: packets to and from host H dropped with probability P, the whole run
  Flap,     ///< `flap:H@T:D:N`: N partitions of host H of D seconds each, D seconds apart, from time T
  /// `restart:R@T:S`: SIGKILL robot R's process at time T and start a new one for R S wall
  /// seconds later, which rejoins the run (the world waits for it: --rejoin-ms)
  Restart,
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
  bool network = false;  ///< it acts on a host's network (partition, netloss, flap): needs a hosts file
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
  std::string robot;    ///< kill, stall, delay, restart
  std::string host;     ///< partition, netloss, flap: a host of the hosts file
  double at = 0;        ///< kill, stall, partition, flap: time units
  double seconds = 0;   ///< stall, partition, flap, restart: wall seconds (restart: until the new process)
  double loss = 0;      ///< loss, netloss: probability in [0, 1]
  int ticks = 0;        ///< delay
  int count = 0;        ///< flap: how many partitions (1..1000); partition: 1
  std::string text;     ///< the value as written after "kind:" ("R3@20"), used in ids and columns
  friend bool operator==(const FaultSpec&, const FaultSpec&) = default;
};

/// Parses the part after "kind:" of a fault (`R3@20` for kill). Numbers are plain decimals
/// >= 0 (and <= 1e9); a loss is in [0, 1], a delay a whole number of ticks, the seconds of a
/// partition or flap positive, a flap's count a whole number 1..1000. Robot and host names are
/// checked only for shape here (a robot of the scenario, a host of the hosts file, is the
/// loader's business; host names as in hosts_file.hpp).
/// The failure is one sentence naming the expected grammar.
[[nodiscard]] Result<FaultSpec, std::string> parse_fault(FaultKind kind, std::string_view value);

/// The `--fault` argument of `mitl launch`: "kill:R3@20".
[[nodiscard]] std::string fault_argument(const FaultSpec& f);

/// The wall-time windows [begin, end) of a partition or flap, in seconds after it fires:
/// partition {[0, D)}; flap {[0, D), [2D, 3D), ..., [2(N-1)D, (2N-1)D)}. Empty for other kinds.
[[nodiscard]] std::vector<std::pair<double, double>> partition_windows(const FaultSpec& f);

/// The tick at which a fault acting at time `at` (units) fires, as `mitl launch` computes it:
/// the first tick at or after at * ticks_per_unit.
[[nodiscard]] long long fault_tick(double at, int ticks_per_unit);

}  // namespace mitl
