#pragma once
/// \file campaign.hpp
/// An experiment campaign (docs/experiment.md): which scenarios to run, how (`mitl sim` or
/// `mitl launch`), which faults with which parameter values, which exchange policies and
/// seeds. The matrix of runs is the cartesian product of the swept values (run_matrix.hpp).
/// parse_campaign() reads the YAML text alone; load_campaign_file() also resolves and loads
/// the scenarios and checks the faults against their robots. Both return every problem as a
/// Diagnostic naming file, line, column and key, like load_scenario().
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/base/diagnostic.hpp"
#include "mitl/base/result.hpp"
#include "mitl/experiment/fault_spec.hpp"
#include "mitl/model/scenario.hpp"

namespace mitl {

/// One scenario of the campaign.
struct CampaignScenario {
  std::string written;   ///< the path as written in the campaign file
  std::string path;      ///< resolved against the campaign file's directory (load_campaign_file)
  std::string label;     ///< the file's stem ("paper_case_study"): its value in the results
  int line = 0;          ///< where it is written (1-based)
  int column = 0;        ///< (1-based)
  /// Filled by load_campaign_file(): the scenario's exchange policy and agile strategy, its
  /// heavy robots with a mission (verdict columns), every robot, and ticks per unit.
  std::string exchange;
  std::string agile_strategy;  ///< "partition" / "staggered"
  std::vector<std::string> mission_robots;
  std::vector<std::string> robots;
  int ticks_per_unit = 1;
  bool has_tasks = false;  ///< the scenario has online tasks of its own (the results then measure them)
};

/// One value of a swept fault kind: a set of faults applied together (`none` is the empty
/// set, a YAML list several at once, a scalar one).
struct FaultValue {
  std::vector<FaultSpec> faults;
  int line = 0;    ///< where the value is written (1-based)
  int column = 0;  ///< (1-based)
  /// "none", or the faults' texts joined by '+' ("R3@20+R0@5"): its value in ids and columns.
  [[nodiscard]] std::string text() const;
};

/// One swept fault kind: its values in file order.
struct FaultAxis {
  FaultKind kind = FaultKind::Loss;
  std::vector<FaultValue> values;
  int line = 0;  ///< where the key is written
};

/// A work-region size of a planning campaign: rows x columns ("3x2": 3 rows, 2 columns).
struct RegionSize {
  int rows = 0;
  int cols = 0;
  [[nodiscard]] std::string text() const;  ///< "3x2"
  friend bool operator==(const RegionSize&, const RegionSize&) = default;
};

/// `mode: planning`: the timing study of the paper's Fig. 6 (planning_study.hpp). Every
/// instance is `mitl generate --style paper` for one robot count, region size and seed,
/// planned decentralized (Alg. 1 per robot) and by the centralized baseline.
struct PlanningCampaign {
  std::vector<int> robots;               ///< `robots`: heavy robots per instance (1..64), file order
  std::vector<RegionSize> region_sizes;  ///< `region_sizes`: "RxC" or "N" (N x N), sides 2..256
  int instances = 0;                     ///< `instances`: per (robots, region size)
  std::uint64_t seed = 1;                ///< `seed`: instance i (1-based) is generated with seed + i - 1
  double central_deadline_s = 60;        ///< `central_deadline_s`: the baseline's budget; 0: not run
  int line = 0;                          ///< where `mode: planning` is written (1-based)
};

/// A parsed campaign. Every list is non-empty after parsing, in file order.
struct Campaign {
  std::string file;  ///< as given to the parser
  std::string name;  ///< `name`, default: the file's stem
  std::vector<CampaignScenario> scenarios;
  RunMode mode = RunMode::Sim;
  /// launch: DDS implementations (`transport`, default fastdds); sim: {"in-memory"}.
  std::vector<std::string> transports;
  /// `exchange` values; {""} when absent: each scenario's own policy (named in the results).
  std::vector<std::string> exchanges;
  /// `agile_strategy` values (partition | staggered); {""} when absent: each scenario's own,
  /// and the results then have no agile_strategy column (as before the key existed).
  std::vector<std::string> agile_strategies;
  /// `lookahead` values (on | off), default {"on"}.
  std::vector<std::string> lookaheads;
  /// `arrivals` values: online tasks drawn per run (task_arrivals.hpp, `--arrivals poisson:R`
  /// of sim and launch), R in tasks per time unit as written canonically ("0.05"; "0": none).
  /// Empty when absent: no column, and the run ids of a campaign without the key.
  std::vector<std::string> arrivals;
  int arrivals_line = 0;    ///< where the key is written (1-based; 0 when absent)
  int arrivals_column = 0;
  std::vector<FaultAxis> faults;     ///< `faults` entries in file order
  std::vector<std::uint64_t> seeds;  ///< `seeds: N` is 1..N
  std::optional<int> jobs;           ///< `jobs`: parallel runs (the command's --jobs wins)
  double timeout_s = 300;            ///< `timeout_s`: per-run wall limit
  int deadline_ms = 0;               ///< launch `deadline_ms`: the world's per-tick deadline, 0 = its default
  /// Set for `mode: planning` (planning_study.hpp expands it). `mode` is then RunMode::Sim and
  /// scenarios, transports, exchanges, lookaheads, faults and seeds are empty: expand() gives
  /// no runs.
  std::optional<PlanningCampaign> planning;
  /// launch `hosts`: a hosts file (hosts_file.hpp) as written, every run `mitl launch --hosts`;
  /// empty when absent. Network faults (partition, netloss, flap) need it.
  std::string hosts;
  std::string hosts_path;  ///< resolved against the campaign file's directory (load_campaign_file)
  int hosts_line = 0;      ///< where its value is written (1-based)
  int hosts_column = 0;
};

/// The largest matrix a campaign may expand to.
inline constexpr std::size_t kMaxCampaignRuns = 100000;

/// Reads a campaign from YAML text. `file` names it in diagnostics. Keys (docs/experiment.md):
/// name, scenarios (required), mode (required: sim | launch), transport (launch only: fastdds |
/// cyclone, or a list), exchange (paper | eager, or a list), lookahead (on | off, or a list),
/// faults (a mapping of fault kinds to a value or a list of values), seeds (required: a count N
/// meaning 1..N, or a list of distinct non-negative integers), jobs, timeout_s, deadline_ms,
/// hosts (launch only: a hosts file; required by the network faults partition, netloss, flap),
/// arrivals (a rate of online tasks per time unit, 0..100, or a list: swept).
/// `mode: planning` takes instead robots, region_sizes, instances (required), seed and
/// central_deadline_s (docs/experiment.md), besides name, jobs and timeout_s (default
/// max(300, 2 central_deadline_s + 60), at least central_deadline_s + 10).
/// Checks: known keys, types, ranges, fault grammar, faults the mode cannot realise (sim runs
/// realise only loss), duplicate values in a list, and a matrix of at most kMaxCampaignRuns.
/// Scenario paths are taken as written (not resolved, not loaded).
Result<Campaign> parse_campaign(std::string_view yaml_text, std::string_view file = "");

/// Reads the file and parses it, then resolves each scenario against the file's directory,
/// loads it (a scenario that does not load is a diagnostic at its line in the campaign, with
/// the scenario's own diagnostic in the message) and checks that every robot a fault names is
/// a robot of every scenario. With `hosts`, also loads the hosts file against every scenario's
/// roster and checks that every host a network fault names is one of its hosts. A missing or unreadable file is a Diagnostic too.
Result<Campaign> load_campaign_file(const std::string& path);

}  // namespace mitl
