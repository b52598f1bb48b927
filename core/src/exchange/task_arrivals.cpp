#include "mitl/exchange/task_arrivals.hpp"

#include <algorithm>
#include <charconv>
#include <limits>
#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "mitl/exchange/scenario_sweep.hpp"
#include "mitl/formula/mission.hpp"

namespace mitl {
namespace {

constexpr int kMaxTasks = 100000;

/// Uniform in [0, n) (n > 0): rejection sampling, so every value is as likely on every platform.
int draw_below(std::mt19937_64& rng, int n) {
  const std::uint64_t bound = static_cast<std::uint64_t>(n);
  const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() - std::numeric_limits<std::uint64_t>::max() % bound;
  for (;;) {
    const std::uint64_t x = rng();
    if (x < limit) return static_cast<int>(x % bound);
  }
}

std::string cell_term(char op, long long lo, long long hi, const std::string& robot, Cell c) {
  return std::string(1, op) + "[" + std::to_string(lo) + "," + std::to_string(hi) + "] " + robot + "@(" +
         std::to_string(c.row) + "," + std::to_string(c.col) + ")";
}

}  // namespace

Result<double, std::string> parse_arrivals(std::string_view text) {
  using R = Result<double, std::string>;
  constexpr std::string_view kPrefix = "poisson:";
  const std::string why = "'" + std::string(text) + "' is not poisson:RATE (tasks per time unit, 0 < RATE <= 100, e.g. poisson:0.05)";
  if (text.substr(0, kPrefix.size()) != kPrefix) return R::failure(why);
  const std::string_view number = text.substr(kPrefix.size());
  // A plain decimal: digits with at most one point, nothing else (no sign, exponent, inf, nan).
  if (number.empty() || number.find_first_not_of("0123456789.") != std::string_view::npos ||
      std::count(number.begin(), number.end(), '.') > 1 || number.front() == '.' || number.back() == '.')
    return R::failure(why);
  double rate = 0;
  const auto [end, ec] = std::from_chars(number.data(), number.data() + number.size(), rate);
  if (ec != std::errc() || end != number.data() + number.size() || !(rate > 0) || rate > kMaxArrivalRate)
    return R::failure(why);
  return rate;
}

Result<std::string, std::string> arrival_tasks_yaml(const Scenario& sc, double rate, std::uint64_t seed) {
  using R = Result<std::string, std::string>;
  if (!(rate > 0) || rate > kMaxArrivalRate) return R::failure("the arrival rate must be in (0, 100] tasks per time unit");
  if (!sc.tasks.empty() || sc.horizon)
    return R::failure(sc.file + " has tasks or a horizon of its own: arrivals are drawn only for a scenario without");
  const auto sweep = scenario_sweep(sc, false);
  if (!sweep) return R::failure(sc.file + " has no agile robot: nobody would carry the tasks' requests");
  struct Heavy {
    std::string name;
    std::vector<Cell> cells;  // its region's free cells
    long long crossing = 0;   // the region's height + width, time units
  };
  std::vector<Heavy> heavy;
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy || r.region.empty()) continue;
    const Region* reg = sc.region(r.region);
    if (!reg) continue;
    Heavy h{r.name, reg->free_cells(sc.grid), reg->height() + reg->width()};
    if (h.cells.empty()) return R::failure("region " + reg->name + " of " + r.name + " has no free cell");
    heavy.push_back(std::move(h));
  }
  if (heavy.empty()) return R::failure(sc.file + " has no heavy robot with a region");
  const long long k = std::max(1, sc.ticks_per_unit);
  // The missions' span: their largest window end, in time units.
  long long span = 0;
  for (const RobotSpec& r : sc.robots) {
    if (r.kind != RobotKind::Heavy || r.mission.empty()) continue;
    auto m = analyze_mission(sc, r.name, r.mission);
    if (!m) return R::failure(m.error().message);
    for (const MissionTerm& term : m.value().terms) span = std::max<long long>(span, (term.hi + k - 1) / k);
  }
  const long long latency = (2 * sweep->t_worst + k - 1) / k;
  // A stream of its own per seed, apart from the loss fault's (which the run's seed also draws).
  std::mt19937_64 rng(seed ^ 0xa0761d6478bd642fULL);
  std::ostringstream list;
  long long horizon = 0;
  int count = 0;
  double t = 0;
  while (count < kMaxTasks) {
    // Exponential gaps; arrivals rounded up to whole time units (on every tick grid).
    t += -std::log1p(-static_cast<double>(rng() >> 11) * 0x1.0p-53) / rate;
    const long long at = static_cast<long long>(std::ceil(t));
    if (at > span) break;
    const int i = draw_below(rng, static_cast<int>(heavy.size()));
    const Heavy& h = heavy[static_cast<std::size_t>(i)];
    const long long lo = at + h.crossing + draw_below(rng, 6);
    std::string m = cell_term('F', lo, lo + 6, h.name, h.cells[static_cast<std::size_t>(draw_below(rng, static_cast<int>(h.cells.size())))]);
    long long end = lo + 6;
    if (heavy.size() > 1 && count % 2 == 1) {
      const Heavy& next = heavy[(static_cast<std::size_t>(i) + 1) % heavy.size()];
      const long long c = at + latency + 1;
      m += " & " + cell_term('F', c, c + 10, next.name,
                             next.cells[static_cast<std::size_t>(draw_below(rng, static_cast<int>(next.cells.size())))]);
      end = c + 10;
    }
    horizon = std::max(horizon, end);
    list << "  - {at: " << at << ", robot: " << h.name << ", mission: \"" << m << "\"}\n";
    ++count;
  }
  std::ostringstream out;
  out << "\n# Online tasks drawn by --arrivals poisson:" << rate << " with seed " << seed << " (" << count
      << " tasks over the missions' span of " << span << " time units).\n";
  if (count == 0) return out.str();  // none arrived within the span: the scenario as it was
  out << "horizon: " << horizon << "\ntasks:\n" << list.str();
  return out.str();
}

}  // namespace mitl
