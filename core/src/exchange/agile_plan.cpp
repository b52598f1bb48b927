#include "mitl/exchange/agile_plan.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>

#include "mitl/base/error.hpp"

namespace mitl {
namespace {

SweepParams params_of(const Scenario& sc, const RobotSpec& a) {
  return SweepParams{a.sensing_radius, a.hatch, a.flies, sc.metric};
}

int region_index(const Scenario& sc, const std::string& name) {
  for (std::size_t i = 0; i < sc.regions.size(); ++i)
    if (sc.regions[i].name == name) return static_cast<int>(i);
  return -1;
}

/// The single robot's visiting order from the first agile robot's start (file comment).
std::vector<int> route_of(const Scenario& sc, const RobotSpec& first) {
  std::vector<int> route;
  std::vector<bool> visited(sc.regions.size(), false);
  const SweepParams p = params_of(sc, first);
  Cell from = first.start;
  for (;;) {
    const int next = closest_region(sc.regions, visited, from, p);
    if (next < 0) break;
    visited[static_cast<std::size_t>(next)] = true;
    route.push_back(next);
    // Where a flying sweep of it from the corner nearest `from` ends: the far lane end.
    const std::vector<Cell> sweep = serpentine(sc.grid, sc.regions[static_cast<std::size_t>(next)], p, from);
    if (!sweep.empty()) from = sweep.back();
  }
  return route;
}

/// The cell nearest the grid's centre that every agile robot can stand on: any cell when all
/// fly, else a free cell the first walking robot reaches (ties: lowest row, then column).
Cell meeting_cell(const Scenario& sc, const std::vector<const RobotSpec*>& agiles) {
  const Cell centre{(sc.grid.rows() - 1) / 2, (sc.grid.cols() - 1) / 2};
  const RobotSpec* walker = nullptr;
  for (const RobotSpec* a : agiles)
    if (!a->flies && walker == nullptr) walker = a;
  if (walker == nullptr) return centre;
  const std::vector<int> dist = free_distances(sc.grid, walker->start);
  Cell best = walker->start;
  int best_d = std::numeric_limits<int>::max();
  for (int r = 0; r < sc.grid.rows(); ++r)
    for (int c = 0; c < sc.grid.cols(); ++c) {
      const Cell x{r, c};
      if (dist[static_cast<std::size_t>(sc.grid.index(x))] < 0) continue;
      const int d = manhattan(x, centre);
      if (d < best_d) {
        best_d = d;
        best = x;
      }
    }
  return best;
}

/// Longest flight of `a` to `to` from anywhere it can be, in ticks.
Tick reach_ticks(const Scenario& sc, const RobotSpec& a, Cell to) {
  Tick longest = 0;
  if (a.flies) {
    for (const Cell& gc : {Cell{0, 0}, Cell{0, sc.grid.cols() - 1}, Cell{sc.grid.rows() - 1, 0},
                           Cell{sc.grid.rows() - 1, sc.grid.cols() - 1}})
      longest = std::max<Tick>(longest, manhattan(gc, to));
  } else {
    const std::vector<int> dist = free_distances(sc.grid, to);
    for (int d : dist) longest = std::max<Tick>(longest, d);
  }
  return longest * effective_step_ticks(sc, a);
}

}  // namespace

const AgileShare* AgilePlan::share(const std::string& robot) const {
  for (const AgileShare& s : shares)
    if (s.robot == robot) return &s;
  return nullptr;
}

std::vector<int> AgilePlan::swept(std::size_t k, std::size_t region_count) const {
  std::vector<bool> in(region_count, shares.size() == 1);
  for (int i : shares.at(k).chain) in.at(static_cast<std::size_t>(i)) = true;
  for (int i : shares.at(k).deliver) in.at(static_cast<std::size_t>(i)) = true;
  std::vector<int> out;
  for (std::size_t i = 0; i < in.size(); ++i)
    if (in[i]) out.push_back(static_cast<int>(i));
  return out;
}

AgilePlan agile_plan(const Scenario& sc) {
  const std::vector<const RobotSpec*> agiles = sc.agiles();
  if (agiles.empty()) throw InvalidArgument("agile_plan: the scenario has no agile robot");
  AgilePlan plan;
  plan.strategy = sc.agile_strategy;
  plan.route = route_of(sc, *agiles.front());
  plan.collector.assign(sc.regions.size(), "");
  std::vector<bool> owned(sc.regions.size(), false);
  for (const RobotSpec& r : sc.robots)
    if (r.kind == RobotKind::Heavy) {
      const int i = region_index(sc, r.region);
      if (i >= 0) owned[static_cast<std::size_t>(i)] = true;
    }

  // Listed regions first; the rest, in route order, cut into contiguous chains of nearly equal
  // length among the robots without a list (earlier robots take the longer ones).
  std::vector<bool> taken(sc.regions.size(), false);
  for (const RobotSpec* a : agiles) {
    AgileShare s;
    s.robot = a->name;
    for (const std::string& name : a->regions) {
      const int i = region_index(sc, name);
      if (i < 0 || taken[static_cast<std::size_t>(i)]) continue;  // the loader refuses both
      taken[static_cast<std::size_t>(i)] = true;
      if (owned[static_cast<std::size_t>(i)]) s.chain.push_back(i);
    }
    plan.shares.push_back(std::move(s));
  }
  std::vector<int> rest;
  for (int i : plan.route)
    if (owned[static_cast<std::size_t>(i)] && !taken[static_cast<std::size_t>(i)]) rest.push_back(i);
  std::vector<std::size_t> free_robots;
  for (std::size_t k = 0; k < agiles.size(); ++k)
    if (agiles[k]->regions.empty()) free_robots.push_back(k);
  if (!free_robots.empty()) {
    const std::size_t n = rest.size(), m = free_robots.size();
    std::size_t at = 0;
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t len = n / m + (j < n % m ? 1 : 0);
      auto& chain = plan.shares[free_robots[j]].chain;
      chain.insert(chain.end(), rest.begin() + static_cast<std::ptrdiff_t>(at),
                   rest.begin() + static_cast<std::ptrdiff_t>(at + len));
      at += len;
    }
  }
  for (AgileShare& s : plan.shares) {
    for (int i : s.chain) plan.collector[static_cast<std::size_t>(i)] = s.robot;
    if (agiles.size() > 1 && plan.strategy == AgileStrategy::Partition) {
      s.deliver = s.chain;
    } else {
      s.deliver = plan.route;
    }
  }

  if (agiles.size() > 1 && plan.strategy == AgileStrategy::Partition) {
    plan.meeting = meeting_cell(sc, agiles);
    // Every robot collects its chain within its worst case, then flies to the meeting cell
    // from wherever it is.
    Tick deliver_worst = 0, flight = 0;
    for (std::size_t k = 0; k < agiles.size(); ++k) {
      const RobotSpec& a = *agiles[k];
      const SweepBounds b = sweep_bounds(sc.grid, sc.regions, params_of(sc, a), effective_step_ticks(sc, a),
                                         std::max(1, sc.ticks_per_unit), a.start, 1);
      std::vector<bool> mine(sc.regions.size(), false);
      for (int i : plan.shares[k].chain) mine[static_cast<std::size_t>(i)] = true;
      const Tick collect = exchange_worst_case(b, mine, kMaxSweeps, kExchangeTimeout, 1);
      const Tick reach = reach_ticks(sc, a, *plan.meeting);
      plan.meet_by = std::max(plan.meet_by, collect + reach);
      // Its chain is where it delivers, visited at most twice (as exchange_bounds() counts it).
      deliver_worst = std::max(deliver_worst, exchange_worst_case(b, mine, kMaxSweeps, kExchangeTimeout, 2));
      flight = std::max(flight, reach);
    }
    plan.leave_by = plan.meet_by + kRelayWindow;
    plan.period = plan.leave_by + deliver_worst + 2 * flight;
  }
  return plan;
}

ExchangeBounds exchange_bounds(const Scenario& sc, const AgilePlan& plan, int heavy_step_ticks) {
  const std::vector<const RobotSpec*> agiles = sc.agiles();
  ExchangeBounds out;
  std::vector<bool> owned(sc.regions.size(), false);
  for (std::size_t i = 0; i < plan.collector.size(); ++i) owned[i] = !plan.collector[i].empty();
  for (const RobotSpec* a : agiles)
    out.per_robot.push_back(sweep_bounds(sc.grid, sc.regions, params_of(sc, *a), effective_step_ticks(sc, *a),
                                         heavy_step_ticks, a->start));
  if (agiles.size() == 1) {
    // The single robot's own bounds, exactly as before (two rounds over every owned region).
    out.t_total = out.per_robot.front().t_total;
    out.t_worst = exchange_worst_case(out.per_robot.front(), owned, kMaxSweeps, kExchangeTimeout);
    return out;
  }
  auto mask = [&](const std::vector<int>& regions) {
    std::vector<bool> m(sc.regions.size(), false);
    for (int i : regions) m[static_cast<std::size_t>(i)] = owned[static_cast<std::size_t>(i)];
    return m;
  };
  // One sweep per region and instant exchanges (Lemma IV-5's assumptions) over some regions.
  auto paper_sum = [&](const SweepBounds& b, const std::vector<int>& regions) {
    Tick sum = 0;
    for (int i : regions)
      if (owned[static_cast<std::size_t>(i)])
        sum += b.t_transfer[static_cast<std::size_t>(i)] + b.t_pe[static_cast<std::size_t>(i)];
    return sum;
  };
  Tick collect_paper = 0, deliver_paper = 0, flight = 0, deliver_worst = 0;
  for (std::size_t k = 0; k < agiles.size(); ++k) {
    const SweepBounds& b = out.per_robot[k];
    const AgileShare& s = plan.shares[k];
    const Tick collect_worst = exchange_worst_case(b, mask(s.chain), kMaxSweeps, kExchangeTimeout, 1);
    // Round 2 visits a region at most twice: once in order, once more when a bundle collected
    // late (its robot missed in round 1) has requests for it (AgileAgent::reopen_for).
    const Tick deliver = exchange_worst_case(b, mask(s.deliver), kMaxSweeps, kExchangeTimeout, 2);
    if (plan.meets()) {
      collect_paper = std::max(collect_paper, paper_sum(b, s.chain));
      deliver_paper = std::max(deliver_paper, paper_sum(b, s.deliver));
      flight = std::max(flight, reach_ticks(sc, *agiles[k], *plan.meeting));
      deliver_worst = std::max(deliver_worst, deliver);
    } else {
      // Staggered: nobody waits for anybody; each robot's two phases follow one another.
      out.t_total = std::max(out.t_total, paper_sum(b, s.chain) + paper_sum(b, s.deliver));
      out.t_worst = std::max(out.t_worst, collect_worst + deliver);
    }
  }
  if (plan.meets()) {
    out.t_total = collect_paper + flight + deliver_paper;
    // leave_by already holds every collection and flight; the relays end there at the latest.
    out.t_worst = plan.leave_by + deliver_worst;
  }
  return out;
}

}  // namespace mitl
