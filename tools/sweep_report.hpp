#pragma once
/// \file sweep_report.hpp
/// The sweep numbers of Lemma IV-3/4/5 for `mitl check` (and the sim summary).
#include <ostream>

#include "mitl/scenario.hpp"

namespace mitl::cli {

/// Prints t_pe per region, the Eq. (8) speed condition and whether it holds, and t_total;
/// prints nothing when the scenario has no agile robot. Warns when Eq. (8) is violated.
void print_sweep_report(std::ostream& out, const Scenario& sc);

}  // namespace mitl::cli
