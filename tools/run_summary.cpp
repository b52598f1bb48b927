#include "run_summary.hpp"

#include <iomanip>
#include <set>
#include <sstream>
#include <tuple>

#include "mitl/sweep.hpp"
#include "sweep_report.hpp"

namespace mitl::cli {

int print_run_summary(std::ostream& out, const Scenario& sc, const Recording& rec, const std::string& trace_path,
                      double wall_s) {
  const double k = sc.ticks_per_unit;
  auto when = [&](Tick t) {
    std::ostringstream s;
    s << "t=" << std::setprecision(4) << static_cast<double>(t) / k << " (tick " << t << ")";
    return s.str();
  };
  Tick last_exchange = -1;
  std::set<std::tuple<std::string, std::string, std::uint32_t>> shown;  // retries repeat a message
  for (const TraceEvent& e : rec.events) {
    if ((e.type == "collect" || e.type == "deliver") && !shown.insert({e.type, e.from, e.seq}).second) continue;
    if (e.type == "collect" && !e.requests.empty()) {
      out << "collected " << e.requests.size() << " request(s) from " << e.from << " at " << when(e.tick) << "\n";
    } else if (e.type == "deliver" && !e.requests.empty()) {
      out << "delivered " << e.requests.size() << " request(s) to " << e.to << " at " << when(e.tick) << "\n";
    } else if (e.type == "replan") {
      out << e.robot << (e.ok ? " accepted" : " rejected") << " requests at " << when(e.tick);
      for (const auto& r : e.requests) out << "  [" << r << "]";
      out << "\n";
      last_exchange = std::max(last_exchange, e.tick);
    } else if (e.type == "drop") {
      out << e.robot << " dropped at " << when(e.tick) << ": " << e.reason << "\n";
    } else if (e.type == "no_solution") {
      out << e.robot << ": no solution (conflict: " << e.mission << ")\n";
    }
  }
  if (const RobotSpec* agile = sc.agile(); agile && last_exchange >= 0) {
    int heavy_step = 1;
    for (const RobotSpec& r : sc.robots)
      if (r.kind == RobotKind::Heavy) heavy_step = std::max(heavy_step, r.step_ticks);
    const SweepParams p{agile->sensing_radius, agile->hatch, agile->flies, sc.metric};
    const SweepBounds b = sweep_bounds(sc.grid, sc.regions, p, agile->step_ticks, heavy_step, agile->start);
    out << "exchange finished at " << when(last_exchange) << "; bound t_total = " << when(b.t_total)
        << (last_exchange <= b.t_total ? " (within)" : " (EXCEEDED)") << "\n";
  }
  bool all = true;
  for (const auto& [robot, v] : rec.verdict) {
    all = all && v.satisfied;
    out << robot << ": " << (v.satisfied ? "satisfied" : "VIOLATED");
    for (const auto& t : v.terms)
      if (!t.satisfied) out << "  [violated: " << t.term << "]";
    out << "\n";
  }
  out << "verdict: " << (all ? "all missions hold" : "some mission does not hold") << "\n";
  out << "trace: " << trace_path << "  (" << std::setprecision(3) << wall_s << " s wall)\n";
  return all ? 0 : 1;
}

}  // namespace mitl::cli
