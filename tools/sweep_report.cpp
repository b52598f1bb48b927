#include "sweep_report.hpp"

namespace mitl::cli {

void print_sweep_report(std::ostream& out, const Scenario& sc) {
  const RobotSpec* agile = sc.agile();
  if (!agile) return;
  const int required = eq8_min_ratio(sc.regions, agile->hatch);
  out << "agile speed (Eq. 8): needs heavy/agile step ratio >= " << required << "\n";
}

}  // namespace mitl::cli
