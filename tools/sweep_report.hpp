#pragma once
/// \file sweep_report.hpp
/// The sweep numbers of Lemma IV-3/4/5 and the exact evasion check for `mitl check`.
#include <ostream>

#include "mitl/model/scenario.hpp"

namespace mitl::cli {

/// Prints, per region, t_pe, the transfer bounds, the ratio the paper's Eq. (8) requires and
/// the smallest ratio the exact evasion check (sweep.hpp) proves; then the scenario's actual
/// ratio (fastest heavy robot over agile step) against both, the paper's t_total (Lemma IV-5)
/// and the worst-case exchange bound of exchange_worst_case(). Prints nothing when the scenario
/// has no agile robot. A warning when Eq. (8) or the exact check fails at the actual ratio; an
/// "error:" line when h_a >= 2 r0 (Eq. (8) cannot hold for any speed). Callers decide the exit
/// code; this only reports.
void print_sweep_report(std::ostream& out, const Scenario& sc);

}  // namespace mitl::cli
