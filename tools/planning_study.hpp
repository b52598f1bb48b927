#pragma once
/// \file planning_study.hpp
/// `mitl experiment` in mode planning (core/include/mitl/experiment/planning_study.hpp: the
/// paper's Fig. 6 redone): the campaign run on the experiment runner, its results files,
/// summary and plot, and the hidden subcommand `mitl planning-run` that performs one run:
///
///   mitl planning-run --robots N --region-size RxC --seed S --central-deadline-s D --out DIR
///
/// generates the instance (DIR/scenario.yaml, `mitl generate --style paper`), times the
/// decentralized planning of every robot in-process (plan_decentralized()), runs the
/// centralized baseline as a subprocess of its own (`mitl plan DIR/scenario.yaml --central
/// --deadline-s D --json`, stdout kept as DIR/central.json, stderr as DIR/central.log; killed
/// when it runs kCentralGraceS past its deadline, a crash is recorded as such), and writes
/// DIR/planning.json (atomically). Exit 0 once planning.json is written, whatever the planners
/// answered; 2 for bad options.
#include <string>
#include <vector>

#include "command.hpp"
#include "experiment_runner.hpp"
#include "mitl/experiment/campaign.hpp"
#include "mitl/experiment/planning_study.hpp"

namespace mitl::cli {

/// How long past its deadline the centralized baseline may run before it is killed: 5 s plus
/// a tenth of the deadline (its own clock is checked between layers of the search).
double central_kill_after_s(double deadline_s);

/// Runs a planning campaign with the runner (jobs, --resume, the per-run timeout, signals) and
/// writes DIR/results.csv, results.json, summary.md and planning_time.svg from the runs'
/// planning.json files. Returns the exit code of `mitl experiment`: 0 every run measured, 1
/// some run failed or timed out, 130 interrupted.
int run_planning_experiment(const Campaign& c, ExperimentOptions o);

/// The plot: planning time (log scale) against the region size, for every robot count: our
/// decentralized time per solution, per synthesis and the centralized baseline (means), with
/// the paper's published figures (bands and hollow markers) and the baseline's deadline.
std::string planning_plot(const Campaign& c, const std::vector<PlanningCellSummary>& cells);

/// Registers the hidden subcommand `planning-run`.
Runner add_planning_run(CLI::App& app);

}  // namespace mitl::cli
