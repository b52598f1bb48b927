#pragma once
// Seeded random scenarios built to stress the soundness of the decentralized method
// (Theorem IV-1): request windows before, around and after the time the agile robot can
// deliver them, steps of 1 to 11 ticks (so deliveries land inside heavy steps), requests on
// the cell the recipient already stands on, and now and then a robot with more than 20 F
// terms (beyond the exact planner's limit). Emitted as YAML so the real loader validates them.
#include <algorithm>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace mitl::testing {

struct SoundnessOptions {
  int min_heavy = 2;
  int max_heavy = 4;
  double p_many_f = 0.015;  ///< per heavy robot: a robot gets 21-24 wide F terms
  /// Tight: windows short and close together, few slack (for completeness comparisons).
  bool tight = false;
  /// Agile robots: R0 plus agiles - 1 more named A1, A2, ... at random cells (drawn after
  /// everything else, so that agiles = 1 gives the same file as before for every seed), each
  /// with r0 1.5 or 2, h_a 1 or 2, and now and then a move every 2 ticks.
  int agiles = 1;
  /// Written as the scenario's `agile_strategy` / `exchange` when not empty.
  std::string strategy;
  std::string exchange;
};

inline std::string soundness_scenario_yaml(std::uint64_t seed, const SoundnessOptions& o = {}) {
  std::mt19937_64 rng(seed);
  auto uni = [&](int lo, int hi) { return static_cast<int>(lo + rng() % static_cast<std::uint64_t>(hi - lo + 1)); };
  auto chance = [&](double p) { return static_cast<double>(rng() >> 11) * 0x1.0p-53 < p; };
  const int n = uni(o.min_heavy, o.max_heavy);
  const bool many_f = chance(o.p_many_f * n);
  const int h = many_f ? 5 : uni(3, 5), w = many_f ? 5 : uni(3, 5);
  const int rows = h, cols = n * w;
  const int ks[] = {1, 2, 3, 5, 7, 11};
  const int k = ks[uni(0, 5)];
  std::vector<std::string> map(static_cast<std::size_t>(rows), std::string(static_cast<std::size_t>(cols), '.'));
  if (!many_f)
    for (auto& line : map)
      for (auto& ch : line)
        if (chance(0.05)) ch = '#';
  auto free_in = [&](int region) {
    for (;;) {
      const int r = uni(0, h - 1), c = region * w + uni(0, w - 1);
      if (map[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] == '.') return std::pair{r, c};
    }
  };
  auto cell = [](std::pair<int, int> c) { return "(" + std::to_string(c.first) + "," + std::to_string(c.second) + ")"; };
  // The agile robot needs about two sweeps of every region (1 tick per cell) to deliver: the
  // windows spread over that span and beyond, in time units of k ticks.
  const int exchange_ticks = 2 * n * (h * w + h + w + 6);
  const int span = std::max(6, (3 * exchange_ticks) / (2 * k) + 6);
  std::vector<std::pair<int, int>> starts;
  for (int i = 0; i < n; ++i) starts.push_back(free_in(i));
  auto window = [&](bool always) {
    const int a = uni(0, span);
    const int len = o.tight ? uni(1, 3) : always ? uni(0, 4) : uni(0, 8);
    return "[" + std::to_string(a) + "," + std::to_string(a + len) + "]";
  };

  std::ostringstream y;
  y << "name: soundness-" << seed << "\nticks_per_unit: " << k << "\n";
  if (!o.strategy.empty()) y << "agile_strategy: " << o.strategy << "\n";
  if (!o.exchange.empty()) y << "exchange: " << o.exchange << "\n";
  y << "map: |\n";
  for (const auto& line : map) y << "  " << line << "\n";
  y << "regions:\n";
  for (int i = 0; i < n; ++i)
    y << "  W" << i + 1 << ": {rows: [0, " << h - 1 << "], cols: [" << i * w << ", " << i * w + w - 1 << "]}\n";
  y << "robots:\n";
  const auto a0 = free_in(uni(0, n - 1));
  y << "  R0: {kind: agile, start: [" << a0.first << ", " << a0.second << "], sensing_radius: " << (chance(0.5) ? 2 : 1.5)
    << ", hatch: " << uni(1, 2) << "}\n";
  for (int i = 0; i < n; ++i) {
    const std::string me = "R" + std::to_string(i + 1);
    std::vector<std::string> terms;
    const int own = uni(0, 2);
    for (int t = 0; t < own; ++t) {
      const bool always = chance(0.5);
      terms.push_back(std::string(always ? "G" : "F") + window(always) + " " + me + "@" + cell(free_in(i)));
    }
    if (many_f && i == 0) {
      const int count = uni(21, 24);
      for (int t = 0; t < count; ++t) {
        const int r = t % h, c = i * w + t / h;  // distinct cells of the region
        terms.push_back("F[0," + std::to_string(span + 4 * count) + "] " + me + "@(" + std::to_string(r) + "," +
                        std::to_string(c) + ")");
      }
    }
    const int requests = uni(0, 2);
    for (int q = 0; q < requests; ++q) {
      const int other = (i + 1 + uni(0, n - 2)) % n;
      const std::string them = "R" + std::to_string(other + 1);
      const bool always = chance(0.5);
      // Now and then the cell the recipient already stands on, with a window open from the start.
      const bool on_it = chance(0.3);
      const auto c = on_it ? starts[static_cast<std::size_t>(other)] : free_in(chance(0.5) ? i : other);
      const std::string win = on_it && chance(0.5) ? "[0," + std::to_string(uni(0, span)) + "]" : window(always);
      if (chance(0.6)) {
        terms.push_back(std::string(always ? "G" : "F") + win + " " + them + "@" + cell(c));
      } else {  // a meet on one of my cells
        const auto m = free_in(i);
        terms.push_back(std::string(always ? "G" : "F") + win + " (" + me + "@" + cell(m) + " & " + them + "@" +
                        cell(m) + ")");
      }
    }
    std::string mission;
    for (const auto& t : terms) mission += (mission.empty() ? "" : " & ") + t;
    y << "  " << me << ": {kind: heavy, start: [" << starts[static_cast<std::size_t>(i)].first << ", "
      << starts[static_cast<std::size_t>(i)].second << "], region: W" << i + 1 << ", sensing_radius: 1, mission: \""
      << mission << "\"}\n";
  }
  for (int a = 1; a < o.agiles; ++a) {
    const auto at = free_in(uni(0, n - 1));
    y << "  A" << a << ": {kind: agile, start: [" << at.first << ", " << at.second
      << "], sensing_radius: " << (chance(0.5) ? 2 : 1.5) << ", hatch: " << uni(1, 2)
      << (chance(0.3) ? ", step_ticks: 2" : "") << "}\n";  // now and then slower than R0
  }
  return y.str();
}

}  // namespace mitl::testing
