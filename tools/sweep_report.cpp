#include "sweep_report.hpp"

#include <algorithm>

#include "mitl/sweep.hpp"

namespace mitl::cli {

void print_sweep_report(std::ostream& out, const Scenario& sc) {
  const RobotSpec* agile = sc.agile();
  if (!agile) return;
  int heavy_step = 1;
  for (const RobotSpec& r : sc.robots)
    if (r.kind == RobotKind::Heavy) heavy_step = std::max(heavy_step, r.step_ticks);
  const SweepParams p{agile->sensing_radius, agile->hatch, agile->flies, sc.metric};
  const SweepBounds b = sweep_bounds(sc.grid, sc.regions, p, agile->step_ticks, heavy_step, agile->start);
  const double k = sc.ticks_per_unit;
  out << "sweep bounds (ticks; time units = ticks / " << sc.ticks_per_unit << "):\n";
  for (std::size_t i = 0; i < sc.regions.size(); ++i)
    out << "  " << sc.regions[i].name << ": t_pe " << b.t_pe[i] << " (Lemma IV-3), transfer <= " << b.t_transfer[i]
        << "\n";
  out << "  Eq. 8: heavy/agile step ratio " << b.eq8_actual_ratio << ", needs >= " << b.eq8_required_ratio << ": "
      << (b.eq8_holds ? "holds" : "VIOLATED") << "\n";
  out << "  t_total " << b.t_total << " ticks = " << static_cast<double>(b.t_total) / k << " time units (Lemma IV-5, "
      << "2 rounds)\n";
  if (!b.eq8_holds)
    out << "warning: the agile robot is too slow for Eq. 8; a heavy robot may slip through the sweep and the "
           "exchange bound t_total no longer holds\n";
}

}  // namespace mitl::cli
