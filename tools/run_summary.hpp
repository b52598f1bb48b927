#pragma once
/// \file run_summary.hpp
/// The summary `mitl sim` and `mitl launch` print after a run.
#include <ostream>
#include <string>

#include "mitl/model/scenario.hpp"
#include "mitl/world/world.hpp"

namespace mitl::cli {

/// Prints per-robot verdicts, when each request was collected, delivered, accepted or refused
/// (with the reason), the measured exchange time against the worst-case bound of the agile
/// robot as implemented (and the paper's t_total for reference), and where the trace is. Returns the exit
/// code of the run: 0 when every mission holds, 1 otherwise.
int print_run_summary(std::ostream& out, const Scenario& sc, const Recording& rec, const std::string& trace_path,
                      double wall_s);

}  // namespace mitl::cli
