#pragma once
/// \file run_matrix.hpp
/// The runs of a campaign: the cartesian product of its swept values and seeds, in a fixed
/// order, each with a stable id and the `mitl` command line that performs it.
#include <cstdint>
#include <string>
#include <vector>

#include "mitl/experiment/campaign.hpp"

namespace mitl {

/// One run of the matrix.
struct RunConfig {
  std::size_t index = 0;           ///< position in matrix order (0-based)
  std::size_t scenario = 0;        ///< index into Campaign::scenarios
  std::string transport;           ///< "in-memory" (sim), "fastdds", "cyclone"
  std::string exchange;            ///< "paper" / "eager" / "direct": the campaign's, else the scenario's own
  /// "partition" / "staggered" from the campaign's `agile_strategy`; "" when it has none (the
  /// scenario's own strategy is then used, and the value is in neither the id nor the results).
  std::string agile_strategy;
  std::string lookahead;           ///< "on" / "off"
  /// The campaign's `arrivals` value ("0.05"; "0": none); "" when it has no such key.
  std::string arrivals;
  std::vector<FaultValue> faults;  ///< one value per Campaign::faults axis, in axis order
  std::uint64_t seed = 1;
  /// Every configuration value but the seed, canonically ("scenario=...;mode=...;...", fault
  /// kinds in FaultKind order): runs with the same key form one cell of the summary.
  std::string cell_key;
  /// cell_key + ";seed=N": the configuration, stored with each result and checked on resume.
  std::string config_key;
  /// A file-name-safe id made of the values and a hash of config_key
  /// ("paper_case_study-paper-loss0.1-s7-1f2e3d4c"): the same configuration always gets the
  /// same id, whatever else the campaign holds and in whatever order it lists it.
  std::string id;

  /// Every fault of the run, all axes together.
  [[nodiscard]] std::vector<FaultSpec> all_faults() const;
};

/// The runs in matrix order: scenarios (outermost), transports, exchange policies, agile
/// strategies, lookahead,
/// the fault axes in file order, seeds (innermost), each list in file order.
std::vector<RunConfig> expand(const Campaign& c);

/// The arguments of the `mitl` subcommand that performs `run` (without the program name):
/// {"sim", SCENARIO, "--out", out_dir, "--exchange", E, "--lookahead", L, "--seed", S,
/// "--loss", P} or {"launch", SCENARIO, "--out", out_dir, "--transport", T, ..., "--fault",
/// "kill:R3@20", ...}. Launch runs get no --domain: the runner chooses it.
std::vector<std::string> run_arguments(const Campaign& c, const RunConfig& run, const std::string& out_dir);

/// 64-bit FNV-1a of `text` (run ids; stable across platforms and builds).
std::uint64_t fnv1a64(std::string_view text);

}  // namespace mitl
