#pragma once
// Seeded random multi-robot scenarios for property tests: a grid of rectangular regions, one
// heavy robot per region (some regions may stay unowned), an agile robot, light obstacles, and
// missions mixing own, collab and meet terms. Emitted as YAML so the real loader validates them.
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <vector>

namespace mitl::testing {

struct RandomScenarioOptions {
  int min_heavy = 2;
  int max_heavy = 8;
  int min_side = 4;  // region side lengths
  int max_side = 6;
  double obstacles = 0.06;
  double p_collab = 0.5;  // per robot
  double p_meet = 0.4;    // per robot
  // The agile robot and the timing (exchange_bound_test varies them; the defaults are the
  // historical ones).
  double agile_radius = 2;
  int hatch = 2;
  int ticks_per_unit = 0;  // 0: left out, the loader derives it from Eq. 8
};

inline std::string random_scenario_yaml(std::uint64_t seed, const RandomScenarioOptions& o = {}) {
  std::mt19937_64 rng(seed);
  auto uni = [&](int lo, int hi) { return static_cast<int>(lo + rng() % static_cast<std::uint64_t>(hi - lo + 1)); };
  auto chance = [&](double p) { return static_cast<double>(rng() >> 11) * 0x1.0p-53 < p; };
  const int n = uni(o.min_heavy, o.max_heavy);
  const int region_rows = n > 3 ? 2 : 1;
  const int region_cols = (n + region_rows - 1) / region_rows;
  const int h = uni(o.min_side, o.max_side), w = uni(o.min_side, o.max_side);
  const int rows = region_rows * h, cols = region_cols * w;
  std::vector<std::string> map(static_cast<std::size_t>(rows), std::string(static_cast<std::size_t>(cols), '.'));
  for (auto& line : map)
    for (auto& ch : line)
      if (chance(o.obstacles)) ch = '#';
  struct Reg {
    int r0, c0;
  };
  std::vector<Reg> regs;
  for (int i = 0; i < region_rows; ++i)
    for (int j = 0; j < region_cols; ++j) regs.push_back({i * h, j * w});
  auto free_cell_in = [&](const Reg& g) {
    for (;;) {
      const int r = g.r0 + uni(0, h - 1), c = g.c0 + uni(0, w - 1);
      if (map[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] == '.') return std::pair{r, c};
    }
  };
  // Ticks per time unit: Eq. 8 (2 w + h_a) / (2 r0 - h_a) rounded up, as the loader derives
  // it (w + 1 for the default r0 = 2, h_a = 2), unless given.
  const double overlap = 2 * o.agile_radius - o.hatch;
  const int k = o.ticks_per_unit > 0 ? o.ticks_per_unit
                : overlap > 0       ? static_cast<int>(std::ceil((2.0 * w + o.hatch) / overlap - 1e-9))
                                    : 1;
  // Exchange takes about two sweeps of every region; late terms start after that.
  const int late = (2 * static_cast<int>(regs.size()) * (h * (w + 2) + h + w)) / k + 8;
  std::ostringstream y;
  y << "name: random-" << seed << "\n";
  if (o.ticks_per_unit > 0) y << "ticks_per_unit: " << o.ticks_per_unit << "\n";
  y << "map: |\n";
  for (const auto& line : map) y << "  " << line << "\n";
  y << "regions:\n";
  for (std::size_t i = 0; i < regs.size(); ++i)
    y << "  W" << i + 1 << ": {rows: [" << regs[i].r0 << ", " << regs[i].r0 + h - 1 << "], cols: [" << regs[i].c0
      << ", " << regs[i].c0 + w - 1 << "]}\n";
  y << "robots:\n";
  auto [ar, ac] = free_cell_in(regs[0]);
  y << "  R0: {kind: agile, start: [" << ar << ", " << ac << "], sensing_radius: " << o.agile_radius
    << ", hatch: " << o.hatch << "}\n";
  // Late (cross-robot) terms get disjoint time slots far enough apart to cross the grid, and
  // own terms start late enough to reach any cell of the region: most instances are feasible,
  // so the property tests exercise acceptance, not only rejection.
  const int slot = rows + cols + 12;
  int next_slot = 0;
  auto cell = [](std::pair<int, int> c) { return "(" + std::to_string(c.first) + "," + std::to_string(c.second) + ")"; };
  for (int i = 0; i < n; ++i) {
    const Reg& g = regs[static_cast<std::size_t>(i)];
    auto start = free_cell_in(g);
    std::vector<std::string> terms;
    const std::string me = "R" + std::to_string(i + 1);
    const int own = uni(1, 2);
    for (int t = 0; t < own; ++t) {
      const int a = (h + w + 2) * (t + 1) + uni(0, 4);
      const bool always = chance(0.5);
      const int len = always ? uni(0, 3) : uni(2, 10);
      terms.push_back(std::string(always ? "G[" : "F[") + std::to_string(a) + "," + std::to_string(a + len) + "] " +
                      me + "@" + cell(free_cell_in(g)));
    }
    const int other = (i + 1 + uni(0, n - 2)) % n;  // someone else
    const std::string them = "R" + std::to_string(other + 1);
    if (chance(o.p_collab)) {
      const int a = late + slot * next_slot++ + uni(0, 4);
      const bool always = chance(0.5);
      const Reg& where = chance(0.5) ? g : regs[static_cast<std::size_t>(other)];
      terms.push_back(std::string(always ? "G[" : "F[") + std::to_string(a) + "," +
                      std::to_string(a + (always ? uni(0, 3) : uni(3, 10))) + "] " + them + "@" + cell(free_cell_in(where)));
    }
    if (chance(o.p_meet)) {
      const int a = late + slot * next_slot++ + uni(0, 4);
      const bool always = chance(0.4);
      const std::string c = cell(free_cell_in(g));
      terms.push_back(std::string(always ? "G[" : "F[") + std::to_string(a) + "," +
                      std::to_string(a + (always ? uni(0, 3) : uni(3, 10))) + "] (" + me + "@" + c + " & " + them + "@" +
                      c + ")");
    }
    std::string mission;
    for (const auto& t : terms) mission += (mission.empty() ? "" : " & ") + t;
    y << "  " << me << ": {kind: heavy, start: [" << start.first << ", " << start.second << "], region: W" << i + 1
      << ", sensing_radius: 1, mission: \"" << mission << "\"}\n";
  }
  return y.str();
}

}  // namespace mitl::testing
