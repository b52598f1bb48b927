#pragma once
/// \file run_summary.hpp
/// The summary `mitl sim` and `mitl launch` print after a run.
#include <ostream>
#include <string>

#include "mitl/scenario.hpp"
#include "mitl/world.hpp"

namespace mitl::cli {

/// Prints per-robot verdicts, when each request was collected, delivered and accepted, the
/// measured exchange time against the t_total bound, and where the trace is. Returns the exit
/// code of the run: 0 when every mission holds, 1 otherwise.
int print_run_summary(std::ostream& out, const Scenario& sc, const Recording& rec, const std::string& trace_path,
                      double wall_s);

}  // namespace mitl::cli
