#pragma once
/// \file planning_study.hpp
/// `mode: planning` of `mitl experiment` (docs/experiment.md): the timing study of the paper's
/// Fig. 6 redone. Every run is one random instance (`mitl generate --style paper`, for one
/// robot count, work-region size and seed), planned
///  - decentralized: Alg. 1 (decompose(), with all its syntheses) for every heavy robot, timed
///    per robot (the paper's "time per solution") and per synthesize() call, each plan checked
///    by the Monitor against the robot's independent task (run_satisfies, not the planner's
///    bookkeeping); and
///  - centralized: the joint baseline (central.hpp) with a deadline, in a subprocess of its own
///    (`mitl plan --central --json`), its plan checked by the Monitor against every mission.
/// The run writes what it measured as planning.json (write_planning_measurement()); the results
/// files and the summary are made from those files alone, like the other modes' from
/// result.json. Everything here is pure: the processes are tools/planning_study.cpp's
/// (planning_study_run.cpp holds the planning and the Monitor checks, planning_study.cpp the
/// rest).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "mitl/base/result.hpp"
#include "mitl/experiment/campaign.hpp"
#include "mitl/experiment/run_matrix.hpp"
#include "mitl/experiment/run_result.hpp"
#include "mitl/model/scenario.hpp"
#include "mitl/model/scenario_generator.hpp"

namespace mitl {

/// One run of a planning campaign: one generated instance.
struct PlanningRun {
  /// index (matrix order), id, cell_key, config_key and seed (the generator's); the other
  /// fields are unused.
  RunConfig run;
  int robots = 0;
  RegionSize size;
  int instance = 0;  ///< 1-based within its cell
};

/// The runs in matrix order: robot counts (outermost), region sizes, instances (innermost),
/// each list in file order. Instance i of every cell has generator seed `seed + i - 1`. A cell
/// is (robots, size); its key holds the central deadline too, so that a run is redone on
/// --resume when the deadline changed. Ids: "paper-r2-3x2-s7-1f2e3d4c" (robots, size, seed and
/// 8 hex digits of fnv1a64(config_key)). Precondition: c.planning.
[[nodiscard]] std::vector<PlanningRun> expand_planning(const Campaign& c);

/// The generator options of an instance: the paper style, no obstacles, the rest defaults.
[[nodiscard]] GeneratorOptions planning_generator_options(int robots, RegionSize size, std::uint64_t seed);

/// The arguments (without the program) of the hidden subcommand that performs a run:
/// {"planning-run", "--robots", N, "--region-size", "RxC", "--seed", S, "--central-deadline-s",
/// D, "--out", out_dir}.
[[nodiscard]] std::vector<std::string> planning_run_arguments(const Campaign& c, const PlanningRun& r,
                                                              const std::string& out_dir);

/// How one robot's decomposition ended.
enum class DecentralStatus {
  Solved,       ///< a plan of its independent task
  NoSolution,   ///< proved: the independent task is infeasible
  OutOfBudget,  ///< the synthesizer gave up within its limits (nothing proved)
};
/// "solved", "no_solution", "out_of_budget".
[[nodiscard]] const char* to_string(DecentralStatus s);

/// How the centralized baseline ended.
enum class CentralOutcome {
  Found,        ///< a joint plan (exit 0)
  Infeasible,   ///< proved infeasible (exit 1)
  TimedOut,     ///< its deadline passed (exit 3, or killed by the run past the deadline)
  OutOfMemory,  ///< its state or path limits (exit 3)
  Crashed,      ///< any other end (a signal, an unreadable answer)
  NotRun,       ///< central_deadline_s is 0
};
/// "found", "infeasible", "timeout", "out_of_memory", "crashed", "not_run".
[[nodiscard]] const char* to_string(CentralOutcome s);

/// One robot's decentralized planning.
struct RobotPlanning {
  std::string robot;
  DecentralStatus status = DecentralStatus::NoSolution;
  double decompose_s = 0;           ///< wall time of the decompose() call: Alg. 1 with all its syntheses
  std::vector<double> synthesis_s;  ///< each synthesize() call it made (DecomposeStats), same repetition
  std::string independent_task;     ///< ϕi, cells as (row,col); empty unless solved
  /// The plan as its changes: (tick, cell) where the robot is on a new cell, from (0, start);
  /// it stays on the last one. Empty unless solved.
  std::vector<std::pair<Tick, Cell>> path;
  bool validated = false;  ///< solved, and the Monitor says the path satisfies ϕi
};

/// The centralized baseline on the instance.
struct CentralPlanning {
  CentralOutcome status = CentralOutcome::NotRun;
  /// Its own synthesis time (CentralResult::synthesis_us) when it answered, else the wall time
  /// until it was killed; nullopt when not run.
  std::optional<double> time_s;
  std::uint64_t states = 0;  ///< joint states it stored
  int exit_code = 0;         ///< of `mitl plan --central` (128 + signal when killed)
  long peak_rss_kb = 0;      ///< the peak resident memory of its process (getrusage)
  bool validated = false;    ///< found, and the Monitor says every mission holds on the joint plan
};

/// What one run measured (DIR/runs/<id>/planning.json).
struct PlanningMeasurement {
  int robots = 0;
  RegionSize size;
  std::uint64_t seed = 0;
  double central_deadline_s = 0;
  int grid_rows = 0;
  int grid_cols = 0;
  int ticks_per_unit = 0;
  std::vector<RobotPlanning> decentralized;  ///< heavy robots with a mission, roster order
  CentralPlanning central;
};

/// Alg. 1 for every heavy robot with a mission, each decompose() call timed (steady clock)
/// with its syntheses (DecomposeStats), each plan checked with run_satisfies() against the
/// robot's independent task. With `warm_up`, every robot is decomposed once untimed first: the
/// first calls of a fresh process pay for page faults and lazy initialisation, which would
/// otherwise land on the first robot. Each robot is then decomposed `repeats` times (>= 1) and
/// its figures are those of the repetition with the median time: a call of microseconds that
/// the scheduler preempts once on a busy machine would otherwise dominate a mean. The results
/// are the same every time (decompose() is deterministic). Throws InvalidArgument when a
/// mission does not analyze or repeats < 1.
[[nodiscard]] std::vector<RobotPlanning> plan_decentralized(const Scenario& scenario, bool warm_up = true,
                                                            int repeats = 5);

/// Whether the joint plan `paths` (robot -> cell per tick, parked after its end) satisfies
/// every heavy robot's mission, by the Monitor on the missions as formulas.
[[nodiscard]] bool joint_plan_satisfies(const Scenario& scenario, const std::map<std::string, std::vector<Cell>>& paths);

/// planning.json: {"format": "mitl-planning-run/1", ...}, 2-space indent, trailing newline;
/// doubles read back exactly.
[[nodiscard]] std::string write_planning_measurement(const PlanningMeasurement& m);
/// Reads planning.json; a sentence when it is not one.
[[nodiscard]] Result<PlanningMeasurement, std::string> read_planning_measurement(std::string_view json_text);

/// The figures of one instance, derived from its measurement.
struct PlanningRow {
  /// "solved" (every robot), "no_solution" (some robot proved it has none), "unknown" (some
  /// robot out of budget, none proved).
  std::string decentral;
  bool decentral_complete = false;  ///< solved or no_solution: the method decided
  std::map<std::string, double> decompose_ms;  ///< per robot
  double decompose_mean_ms = 0;
  std::optional<double> synthesis_mean_ms;  ///< over every synthesis of every robot
  int syntheses = 0;
  bool decentral_validated = false;  ///< every robot solved and validated
  std::string central;               ///< to_string(CentralOutcome)
  bool central_complete = false;     ///< found or infeasible
  std::optional<double> central_ms;
};
[[nodiscard]] PlanningRow planning_row(const PlanningMeasurement& m);

/// The columns: run, instance, robots, region_size, seed, status (done | failed | timeout),
/// decentral, decentral_complete, decompose_ms_R1 .. decompose_ms_R<max robots>,
/// decompose_mean_ms, synthesis_mean_ms, syntheses, decentral_validated, central,
/// central_complete, central_ms, central_states, central_peak_mb, central_validated, wall_s.
[[nodiscard]] std::vector<std::string> planning_columns(const Campaign& c);

/// results.csv / results.json of a planning campaign: one row per finished run in matrix order
/// (the layout of results_table.hpp). `results[i]` and `measurements[i]` belong to `runs[i]`
/// (nullopt: not finished / nothing measured). Precondition: the three have the same size.
[[nodiscard]] std::string planning_results_csv(const Campaign& c, const std::vector<PlanningRun>& runs,
                                               const std::vector<std::optional<RunResult>>& results,
                                               const std::vector<std::optional<PlanningMeasurement>>& measurements);
[[nodiscard]] std::string planning_results_json(const Campaign& c, const std::vector<PlanningRun>& runs,
                                                const std::vector<std::optional<RunResult>>& results,
                                                const std::vector<std::optional<PlanningMeasurement>>& measurements);

/// The paper's published figures for a cell (Fig. 6; Python + UPPAAL on the authors' machine).
struct PaperFigures {
  std::optional<std::pair<double, double>> per_solution_s;  ///< the range of the means over the sizes
  std::pair<double, double> synthesis_ms{5.2, 46.5};        ///< the range of one synthesis
  std::optional<double> central_s;                          ///< the mean, when published
  bool central_unfinished = false;                          ///< the paper's centralized planner did not finish
};
/// 2 robots: 12.0-12.8 s per solution, centralized 7.4 / 26.9 / 114.3 / 612.3 s for 3x2 / 3x3 /
/// 4x3 / 4x4 and not finished for 5x5 and 10x10; 4 robots: 24.5-30.1 s per solution.
[[nodiscard]] PaperFigures paper_figures(int robots, RegionSize size);

/// A 95% interval of a share, [lo, hi] (experiment_stats.hpp's wilson_interval; its own type
/// here, because mitl::Interval of experiment_stats.hpp and of formula.hpp cannot meet in one
/// translation unit).
struct ShareInterval {
  double lo = 0;
  double hi = 1;
};

/// One (robots, region size) cell.
struct PlanningCellSummary {
  int robots = 0;
  RegionSize size;
  std::size_t runs = 0;      ///< in the matrix
  std::size_t finished = 0;  ///< with a measurement
  std::size_t failed = 0;    ///< finished without one (failed, timed out)
  std::size_t decentral_solved = 0;
  std::size_t decentral_complete = 0;  ///< solved or proved infeasible
  ShareInterval decentral_ci;             ///< wilson_interval(decentral_complete, finished)
  std::size_t validated = 0;           ///< instances whose every robot's plan the Monitor validated
  std::vector<double> decompose_ms;    ///< every robot's decomposition, matrix order
  std::vector<double> synthesis_ms;    ///< every synthesis
  std::size_t central_run = 0;         ///< finished runs where the baseline ran
  std::size_t central_found = 0, central_infeasible = 0, central_timeout = 0, central_memory = 0, central_crashed = 0;
  std::size_t central_validated = 0;
  ShareInterval central_ci;               ///< wilson_interval(found + infeasible, central_run)
  std::vector<double> central_ms;      ///< of the runs where it decided
  PaperFigures paper;
};

/// The cells in matrix order. Preconditions as for planning_results_csv().
[[nodiscard]] std::vector<PlanningCellSummary> summarize_planning(
    const Campaign& c, const std::vector<PlanningRun>& runs, const std::vector<std::optional<RunResult>>& results,
    const std::vector<std::optional<PlanningMeasurement>>& measurements);

/// The mean of `v` (nullopt when empty).
[[nodiscard]] std::optional<double> mean_of(const std::vector<double>& v);

/// summary.md: what was run, one table row per cell next to the paper's figures, the plots.
[[nodiscard]] std::string planning_summary_markdown(const Campaign& c, const std::vector<PlanningCellSummary>& cells,
                                                    const std::vector<std::string>& plots);

}  // namespace mitl
