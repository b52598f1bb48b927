#include "sweep_report.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "mitl/agents/agile_agent.hpp"
#include "mitl/exchange/agile_plan.hpp"
#include "mitl/exchange/scenario_sweep.hpp"
#include "mitl/exchange/sweep.hpp"

namespace mitl::cli {
namespace {

/// A ratio as people write it: integers without a fraction, others with up to 4 digits.
std::string ratio_text(double r) {
  if (std::isinf(r)) return "inf";
  std::ostringstream s;
  if (r == std::floor(r) && std::abs(r) < 1e15) {
    s << static_cast<long long>(r);
  } else {
    s << std::setprecision(4) << r;
  }
  return s.str();
}

std::string corner_text(SweepCorner c) {
  switch (c) {
    case SweepCorner::TopLeft: return "top-left";
    case SweepCorner::TopRight: return "top-right";
    case SweepCorner::BottomLeft: return "bottom-left";
    case SweepCorner::BottomRight: return "bottom-right";
  }
  return "?";
}

/// What the exact check proves for one region, in words.
std::string exact_text(const ExactRatio& e) {
  std::ostringstream s;
  if (e.min_ratio) {
    s << "exact check proves every ratio " << (e.unbounded ? ">= " + std::to_string(*e.min_ratio)
                                                             : "in [" + std::to_string(*e.min_ratio) + ", " +
                                                                   std::to_string(e.upper) + "]");
  } else if (e.undecided) {
    s << "exact check undecided (work budget spent)";
  } else if (e.unbounded) {
    s << "exact check: a heavy robot escapes at every ratio";
  } else {
    s << "exact check: a heavy robot escapes at the paper's ratio " << e.upper;
  }
  if (e.min_ratio && e.paper && *e.min_ratio > *e.paper) s << " (the paper's " << *e.paper << " is not enough)";
  if (e.undecided && e.min_ratio) s << " (budget spent below)";
  if (e.escape_above) s << ", yet a robot escapes at ratio " << *e.escape_above << " (not monotone)";
  return s.str();
}

/// One agile robot's Eq. 8 and exact check over the regions it sweeps.
std::string detection_text(const Scenario& sc, const ScenarioSweep& sw, const AgileDetection& d) {
  std::ostringstream s;
  if (d.regions.empty()) return "sweeps no region";
  s << "Eq. 8 over its regions: ";
  if (!d.eq8_possible) {
    s << "impossible (h_a >= 2 r0)";
  } else {
    s << "ratio " << ratio_text(d.eq8_actual_ratio) << ", needs >= " << ratio_text(d.eq8_required_ratio) << ": "
      << (d.eq8_holds ? "holds" : "VIOLATED");
  }
  if (d.at_actual.empty()) return s.str();
  std::string failing;
  for (std::size_t j = 0; j < d.regions.size(); ++j) {
    if (d.at_actual[j].verdict == Evasion::Detected) continue;
    failing += (failing.empty() ? "" : ", ") + sc.regions[static_cast<std::size_t>(d.regions[j])].name +
               (d.at_actual[j].verdict == Evasion::Undecided ? " undecided" : " escapes");
  }
  s << "; exact check at heavy step " << sw.heavy_step << ": "
    << (failing.empty() ? "detection proven" : "NOT proven: " + failing);
  return s.str();
}

/// The shares of several agile robots and their strategy's bounds (docs/design.md §3a).
void print_agile_plan(std::ostream& out, const Scenario& sc, const ScenarioSweep& sw) {
  const double k = sc.ticks_per_unit > 0 ? sc.ticks_per_unit : 1;
  const AgilePlan plan = agile_plan(sc);
  out << "  " << sw.agile_count << " agile robots, agile_strategy " << to_string(plan.strategy) << ", exchange "
      << to_string(sc.exchange) << " (the region lines above are " << sc.agile()->name << "'s)\n";
  for (std::size_t k = 0; k < plan.shares.size(); ++k) {
    const AgileShare& share = plan.shares[k];
    out << "    " << share.robot << " collects";
    if (share.chain.empty()) out << " nothing";
    for (int i : share.chain) out << " " << sc.regions[static_cast<std::size_t>(i)].name;
    out << (plan.meets() ? ", delivers there" : ", delivers in every region") << "\n";
    out << "      " << detection_text(sc, sw, sw.detection[k]) << "\n";
  }
  if (plan.meets())
    out << "    meeting cell " << to_string(*plan.meeting) << ": every robot there by tick " << plan.meet_by
        << ", relays handed over by tick " << plan.leave_by << "\n";
  out << "  t_total " << sw.t_total << " ticks = " << static_cast<double>(sw.t_total) / k
      << " time units (Lemma IV-5 generalised: one sweep per region, instant exchanges)\n";
  out << "  worst case " << sw.t_worst << " ticks = " << static_cast<double>(sw.t_worst) / k
      << " time units (the agile robots as implemented: up to " << AgileAgent::kMaxSweeps
      << " sweeps per region from anywhere, exchange waits up to " << AgileAgent::kExchangeTimeout + 1
      << " ticks each" << (plan.meets() ? ", the meeting included" : "") << ")\n";
}

}  // namespace

void print_sweep_report(std::ostream& out, const Scenario& sc) {
  const std::optional<ScenarioSweep> sw = scenario_sweep(sc);
  if (!sw) return;
  const SweepBounds& b = sw->bounds;
  const RobotSpec& agile = *sc.agile();
  const double k = sc.ticks_per_unit;
  out << "sweep bounds (ticks; time units = ticks / " << sc.ticks_per_unit << "):\n";
  for (std::size_t i = 0; i < sc.regions.size(); ++i) {
    out << "  " << sc.regions[i].name << ": t_pe " << b.t_pe[i] << " (Lemma IV-3), transfer <= " << b.t_transfer[i]
        << " (from anywhere <= " << b.t_reach[i] << "); Eq. 8 ";
    if (std::isinf(b.eq8_region_ratio[i])) {
      out << "impossible (h_a >= 2 r0)";
    } else {
      out << "needs ratio >= " << ratio_text(b.eq8_region_ratio[i]) << " = (2*" << sc.regions[i].width() << " + "
          << agile.hatch << ") / (2*" << ratio_text(agile.sensing_radius) << " - " << agile.hatch << ")";
    }
    out << "; " << exact_text(sw->exact[i]) << "\n";
  }
  out << "  speed: fastest heavy robot " << sw->heavy_step << " ticks per move, agile " << sw->agile_step
      << ": ratio " << ratio_text(b.eq8_actual_ratio) << "\n";
  out << "  Eq. 8 (paper, Lemma IV-4, sufficient): ";
  if (!b.eq8_possible) {
    out << "impossible (h_a >= 2 r0)\n";
  } else {
    out << "heavy/agile step ratio " << ratio_text(b.eq8_actual_ratio) << ", needs >= "
        << ratio_text(b.eq8_required_ratio) << ": " << (b.eq8_holds ? "holds" : "VIOLATED") << "\n";
  }
  out << "  exact evasion check at ratio " << ratio_text(b.eq8_actual_ratio) << " (heavy robot of step "
      << sw->heavy_step << ", sensing radius " << ratio_text(sw->heavy_radius) << ", in every region): ";
  std::string failing;
  for (std::size_t i = 0; i < sc.regions.size(); ++i) {
    const EvasionResult& r = sw->at_actual[i];
    if (r.verdict == Evasion::Detected) continue;
    failing += failing.empty() ? "" : ", ";
    failing += sc.regions[i].name;
    failing += r.verdict == Evasion::Undecided
                   ? " undecided (work budget)"
                   : " escapes (sweep from " + corner_text(r.corner) + ", heavy moves at ticks " +
                         std::to_string(r.phase) + " + m*" + std::to_string(sw->heavy_step) + ")";
  }
  out << (failing.empty() ? "detection proven" : "NOT proven: " + failing) << "\n";
  if (sw->agile_count == 1) {
    out << "  t_total " << b.t_total << " ticks = " << static_cast<double>(b.t_total) / k
        << " time units (Lemma IV-5, the paper's: 2 rounds, one sweep per region, instant exchanges)\n";
    out << "  worst case " << sw->t_worst << " ticks = " << static_cast<double>(sw->t_worst) / k
        << " time units (R0 as implemented: 2 rounds, up to " << AgileAgent::kMaxSweeps
        << " sweeps per region from anywhere, exchange waits up to " << AgileAgent::kExchangeTimeout + 1
        << " ticks each)\n";
  } else {
    print_agile_plan(out, sc, *sw);
  }
  // Each agile robot is judged over the regions it sweeps (detection_text()).
  for (std::size_t k = 0; k < sw->detection.size(); ++k) {
    const AgileDetection& d = sw->detection[k];
    const RobotSpec& a = *sc.agiles()[k];
    const bool one = sw->agile_count == 1;
    const std::string who = one ? "" : d.robot + ": ";
    if (!d.eq8_possible) {
      out << "error: " << who << "hatch h_a = " << a.hatch << " >= 2 r0 = " << ratio_text(2 * a.sensing_radius)
          << ": Eq. 8 cannot hold for any speed\n";
    } else if (!d.eq8_holds) {
      out << "warning: " << (one ? "the agile robot" : "agile robot " + d.robot)
          << " is too slow for Eq. 8; a heavy robot may slip through the sweep and the paper's bound t_total no "
             "longer holds\n";
    }
    if (!d.exact_holds) {
      out << "warning: " << who << "the exact check does not prove detection at ratio "
          << ratio_text(d.eq8_actual_ratio) << ": " << d.robot
          << " may sweep a region without finding its robot (it gives up after " << AgileAgent::kMaxSweeps
          << " sweeps)\n";
    } else if (!d.eq8_holds) {
      out << "note: " << who << "the exact check proves detection at this ratio all the same\n";
    }
  }
  if (sw->latency_bound) {
    out << "  delivery latency bound " << *sw->latency_bound << " ticks = " << static_cast<double>(*sw->latency_bound) / k
        << " time units (continual exchange until the horizon: 2 x worst case; a request a task produces at t is "
           "delivered by t + bound when detection holds and t + worst case is before the horizon)\n";
  } else if (sc.horizon) {
    out << "  no delivery latency bound: the partition meeting happens once, so these agile robots make two rounds "
           "(docs/design.md \"Online tasks\")\n";
  }
}

}  // namespace mitl::cli
