// The scale-study scenario family of scenario_generator.hpp: layout, obstacles that keep every
// region connected, and missions whose collaborative windows follow the exchange bound.
#include "mitl/model/scenario_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <deque>
#include <iomanip>
#include <optional>
#include <random>
#include <sstream>
#include <vector>

#include "mitl/base/error.hpp"
#include "mitl/exchange/agile_plan.hpp"
#include "mitl/exchange/scenario_sweep.hpp"
#include "mitl/exchange/sweep.hpp"
#include "mitl/model/grid.hpp"

namespace mitl {
namespace {

constexpr int kMaxGridSide = 4096;  // the scenario loader's limit (docs/scenario.md)
constexpr double kAgileRadius = 2;  // the case study's R0
constexpr int kHatch = 2;
constexpr double kHeavyRadius = 1;
constexpr int kSlotWidth = 4;       // time units of a collaborative window

/// A draw in [0, n) from the raw generator: std::uniform_int_distribution is
/// implementation-defined, and the same seed must give the same file everywhere.
int draw_below(std::mt19937_64& rng, int n) {
  const std::uint64_t range = static_cast<std::uint64_t>(n);
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % range;  // reject the biased tail
  std::uint64_t x = rng();
  while (x >= limit) x = rng();
  return static_cast<int>(x % range);
}

template <class T>
void shuffle(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) std::swap(v[i - 1], v[static_cast<std::size_t>(draw_below(rng, static_cast<int>(i)))]);
}

std::string number_text(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

Diagnostic option_error(std::string key, std::string message) {
  Diagnostic d;
  d.key = std::move(key);
  d.message = std::move(message);
  return d;
}

/// The block grid of the file comment: br x bc blocks for n robots.
std::pair<int, int> block_layout(int n) {
  int br = static_cast<int>(std::sqrt(static_cast<double>(n)));
  while (br > 1 && static_cast<long long>(br) * br > n) --br;
  while (static_cast<long long>(br + 1) * (br + 1) <= n) ++br;
  for (int r = br; r >= 1; --r) {
    if (n % r != 0) continue;
    if (n / r <= 2 * r) return {r, n / r};
    break;  // smaller factors are only more elongated
  }
  const int bc = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(n))));
  return {(n + bc - 1) / bc, bc};
}

/// Mutable occupancy while obstacles are placed.
struct Canvas {
  int rows = 0, cols = 0;
  std::vector<char> blocked;  // row-major
  [[nodiscard]] bool free(Cell c) const { return !blocked[static_cast<std::size_t>(c.row * cols + c.col)]; }
  void set(Cell c, bool b) { blocked[static_cast<std::size_t>(c.row * cols + c.col)] = b ? 1 : 0; }
};

/// Breadth-first distances (in moves) from `from` over the free cells of the rectangle `area`
/// (a region, or two neighbouring ones); indexed like the rectangle's cells, -1 where unreachable.
/// Local to the rectangle so that the many searches of a large grid stay small.
struct Distances {
  Region area;
  std::vector<int> d;
  [[nodiscard]] int to(Cell c) const {
    return d[static_cast<std::size_t>((c.row - area.row_lo) * area.width() + (c.col - area.col_lo))];
  }
};

Distances distances(const Canvas& cv, Cell from, const Region& area) {
  Distances out{area, std::vector<int>(static_cast<std::size_t>(area.height() * area.width()), -1)};
  auto at = [&](Cell c) -> int& {
    return out.d[static_cast<std::size_t>((c.row - area.row_lo) * area.width() + (c.col - area.col_lo))];
  };
  std::deque<Cell> q{from};
  at(from) = 0;
  while (!q.empty()) {
    const Cell c = q.front();
    q.pop_front();
    const int dc = at(c);
    for (const Cell n : {Cell{c.row - 1, c.col}, Cell{c.row + 1, c.col}, Cell{c.row, c.col - 1}, Cell{c.row, c.col + 1}}) {
      if (!area.contains(n) || !cv.free(n) || at(n) >= 0) continue;
      at(n) = dc + 1;
      q.push_back(n);
    }
  }
  return out;
}

/// The rectangle covering two regions that share a whole side (consecutive blocks of the snake).
Region united(const Region& a, const Region& b) {
  Region u;
  u.row_lo = std::min(a.row_lo, b.row_lo);
  u.row_hi = std::max(a.row_hi, b.row_hi);
  u.col_lo = std::min(a.col_lo, b.col_lo);
  u.col_hi = std::max(a.col_hi, b.col_hi);
  return u;
}

/// Blocks `count` random cells of `reg` (never one of `keep`) such that its free cells stay
/// 4-connected; returns how many it could block.
int place_obstacles(Canvas& cv, const Region& reg, const std::vector<Cell>& keep, int count, std::mt19937_64& rng) {
  std::vector<Cell> candidates;
  for (int r = reg.row_lo; r <= reg.row_hi; ++r)
    for (int c = reg.col_lo; c <= reg.col_hi; ++c)
      if (std::find(keep.begin(), keep.end(), Cell{r, c}) == keep.end()) candidates.push_back({r, c});
  shuffle(candidates, rng);
  int free_cells = reg.height() * reg.width();
  int placed = 0;
  for (const Cell& c : candidates) {
    if (placed == count) break;
    cv.set(c, true);
    // `keep` is never empty (the start), so it anchors the connectivity check.
    const Distances d = distances(cv, keep.front(), reg);
    const auto reached = std::count_if(d.d.begin(), d.d.end(), [](int v) { return v >= 0; });
    if (reached == free_cells - 1) {
      ++placed;
      --free_cells;
    } else {
      cv.set(c, false);
    }
  }
  return placed;
}

/// `NAME.k` of cell c: its position among the region's free cells in row-major order.
long long free_index(const Canvas& cv, const Region& reg, Cell c) {
  long long k = 0;
  for (int r = reg.row_lo; r <= reg.row_hi; ++r)
    for (int col = reg.col_lo; col <= reg.col_hi; ++col) {
      if (Cell{r, col} == c) return k;
      if (cv.free({r, col})) ++k;
    }
  throw InvalidState("free_index: cell outside its region");  // a bug in this file
}

Cell random_free_cell(const Canvas& cv, const Region& reg, std::mt19937_64& rng) {
  std::vector<Cell> cells;
  for (int r = reg.row_lo; r <= reg.row_hi; ++r)
    for (int c = reg.col_lo; c <= reg.col_hi; ++c)
      if (cv.free({r, c})) cells.push_back({r, c});
  return cells[static_cast<std::size_t>(draw_below(rng, static_cast<int>(cells.size())))];
}

struct Window {
  long long lo = 0, hi = 0;
};

std::string window_text(Window w) { return "[" + std::to_string(w.lo) + "," + std::to_string(w.hi) + "]"; }

/// One heavy robot's part of the scenario.
struct HeavyPlan {
  Cell start;
  Cell g_cell, f_cell;
  Window g, f;
  std::optional<Cell> host_door;   // its door towards the next region (meet: the meeting cell)
  std::optional<Cell> guest_door;  // the previous region's door towards it (where it visits)
  Cell task_cell;                  // task variant: the cell the previous robot asks it to visit
};

/// A double-quoted YAML scalar (a plain one could read as a number, a boolean or null).
std::string yaml_quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') q += '\\';
    q += c;
  }
  return q + "\"";
}

std::string region_name(int k) { return "W" + std::to_string(k + 1); }
std::string robot_name(int k) { return "R" + std::to_string(k + 1); }

/// The most tasks --tasks adds (a rate that would give more is cut there).
constexpr int kMaxGeneratedTasks = 100000;

/// A task rate as the `# Generated by` line writes it (shortest round-trip form).
std::string rate_text(double rate) {
  for (int p = 1; p < 17; ++p) {
    std::ostringstream t;
    t << std::setprecision(p) << rate;
    if (std::stod(t.str()) == rate) return t.str();
  }
  std::ostringstream t;
  t << std::setprecision(17) << rate;
  return t.str();
}
/// Agile robot k in file order: R0, A1, A2, ...
std::string agile_name(std::size_t k) { return k == 0 ? "R0" : "A" + std::to_string(k); }

/// Where the agile robots start, in file order (file comment): R0 on (0,0); with K > 1 agile
/// robot k on the top-left cell of the first region of its chain, as agile_plan() cuts the
/// chains (the route starts from R0, so the others' starts do not change it). Computed on the
/// bare layout: the agile robots fly, so obstacles play no part.
std::vector<Cell> agile_starts(const GeneratorOptions& o, const std::vector<Region>& regions, int rows, int cols) {
  std::vector<Cell> starts{Cell{0, 0}};
  if (o.agiles <= 1) return starts;
  Scenario bare;
  bare.grid = Grid(rows, cols, std::vector<bool>(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), false));
  bare.regions = regions;
  bare.metric = o.metric;
  bare.agile_strategy = o.strategy.value_or(AgileStrategy::Partition);
  for (int k = 0; k < o.agiles; ++k) {
    RobotSpec a;
    a.name = agile_name(static_cast<std::size_t>(k));
    a.kind = RobotKind::Agile;
    a.sensing_radius = kAgileRadius;
    a.hatch = kHatch;
    a.step_ticks = 1;
    bare.robots.push_back(a);
  }
  for (int i = 0; i < o.robots; ++i) {
    const Region& reg = regions[static_cast<std::size_t>(i)];
    RobotSpec h;
    h.name = robot_name(i);
    h.region = reg.name;
    h.start = {reg.row_lo, reg.col_lo};
    bare.robots.push_back(h);
  }
  const AgilePlan plan = agile_plan(bare);
  for (std::size_t k = 1; k < plan.shares.size(); ++k) {
    const Region& first = regions[static_cast<std::size_t>(plan.shares[k].chain.front())];
    starts.push_back({first.row_lo, first.col_lo});
  }
  return starts;
}

/// Whether the file names its agile_strategy (file comment).
bool writes_strategy(const GeneratorOptions& o) { return o.agiles > 1 || o.strategy.has_value(); }

/// What the `# Generated by` line adds for the agile robots (nothing for the single one).
std::string agile_options_text(const GeneratorOptions& o) {
  std::string t;
  if (o.agiles > 1) t += " --agile " + std::to_string(o.agiles);
  if (writes_strategy(o)) t += " --strategy " + std::string(to_string(o.strategy.value_or(AgileStrategy::Partition)));
  return t;
}

/// The YAML text, missions given per heavy robot (empty: none).
std::string render(const GeneratorOptions& o, const std::string& name, const Canvas& cv,
                   const std::vector<Region>& regions, const std::vector<Cell>& agiles,
                   const std::vector<HeavyPlan>& heavy, const std::vector<std::string>& missions,
                   const std::string& comment) {
  std::ostringstream y;
  y << comment;
  y << "name: " << yaml_quoted(name) << "\n";
  y << "exchange: " << to_string(o.exchange) << "\n";
  if (writes_strategy(o))
    y << "agile_strategy: " << to_string(o.strategy.value_or(AgileStrategy::Partition)) << "\n";
  y << "map: |\n";
  for (int r = 0; r < cv.rows; ++r) {
    y << "  ";
    for (int c = 0; c < cv.cols; ++c) y << (cv.free({r, c}) ? '.' : '#');
    y << "\n";
  }
  y << "regions:\n";
  for (const Region& reg : regions)
    y << "  " << reg.name << ": {rows: [" << reg.row_lo << ", " << reg.row_hi << "], cols: [" << reg.col_lo << ", "
      << reg.col_hi << "]}\n";
  y << "sensing: {metric: " << (o.metric == SensingMetric::Chebyshev ? "chebyshev" : "euclidean") << "}\n";
  y << "robots:\n";
  for (std::size_t k = 0; k < agiles.size(); ++k)
    y << "  " << agile_name(k) << ": {kind: agile, start: [" << agiles[k].row << ", " << agiles[k].col
      << "], sensing_radius: " << kAgileRadius << ", hatch: " << kHatch << "}\n";
  for (std::size_t i = 0; i < heavy.size(); ++i) {
    y << "  " << robot_name(static_cast<int>(i)) << ": {kind: heavy, start: [" << heavy[i].start.row << ", "
      << heavy[i].start.col << "], region: " << regions[i].name << ", sensing_radius: " << kHeavyRadius;
    if (!missions[i].empty()) y << ",\n      mission: \"" << missions[i] << "\"";
    y << "}\n";
  }
  return y.str();
}

/// The regions in snake order: block row by block row, alternating direction; `block` gets
/// the (block row, block col) of each.
std::vector<Region> snake_regions(const GeneratorOptions& o, int br, int bc, std::vector<std::pair<int, int>>& block) {
  std::vector<Region> regions;
  for (int i = 0; i < br; ++i)
    for (int j = 0; j < bc; ++j) {
      const int col = i % 2 == 0 ? j : bc - 1 - j;
      Region reg;
      reg.name = region_name(static_cast<int>(regions.size()));
      reg.row_lo = i * o.region_rows;
      reg.row_hi = reg.row_lo + o.region_rows - 1;
      reg.col_lo = col * o.region_cols;
      reg.col_hi = reg.col_lo + o.region_cols - 1;
      regions.push_back(reg);
      block.emplace_back(i, col);
    }
  return regions;
}

/// The exchange bound of `bound` for the layout of `bare` (a scenario without missions), and
/// its ticks per unit.
std::pair<Tick, long long> layout_bound(const std::string& bare, GeneratedBound bound) {
  auto loaded = load_scenario(bare, "generated");
  if (!loaded) throw InvalidState("generate_scenario: the loader refuses the layout: " + loaded.error().format());
  const std::optional<ScenarioSweep> sweep = scenario_sweep(*loaded, false);
  if (!sweep) throw InvalidState("generate_scenario: no agile robot");  // render() always writes R0
  return {bound == GeneratedBound::PaperTotal ? sweep->t_total : sweep->t_worst, loaded->ticks_per_unit};
}

/// The paper style of the file comment: random missions like Table I's, no obstacles.
Result<GeneratedScenario> generate_paper_style(const GeneratorOptions& o, int br, int bc) {
  if (o.obstacles != 0)
    return Result<GeneratedScenario>::failure(
        option_error("obstacles", "the paper style has no obstacles (the work regions of Fig. 6 are free)"));
  std::vector<std::pair<int, int>> block;
  const std::vector<Region> regions = snake_regions(o, br, bc, block);
  const int rows = br * o.region_rows, cols = bc * o.region_cols;
  const Canvas cv{rows, cols, std::vector<char>(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0)};
  const std::vector<Cell> agiles = agile_starts(o, regions, rows, cols);
  std::mt19937_64 rng(o.seed);
  const int n = o.robots;
  std::vector<HeavyPlan> heavy(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Region& reg = regions[static_cast<std::size_t>(i)];
    heavy[static_cast<std::size_t>(i)].start = {reg.row_lo + draw_below(rng, o.region_rows),
                                                reg.col_lo + draw_below(rng, o.region_cols)};
  }
  auto walk = [](Cell a, Cell b) { return static_cast<long long>(std::abs(a.row - b.row) + std::abs(a.col - b.col)); };
  auto cell_text = [&](const Region& reg, Cell c) { return reg.name + "." + std::to_string(free_index(cv, reg, c)); };

  // Own terms, one after the other with room for the walk between them.
  std::vector<std::vector<std::string>> terms(static_cast<std::size_t>(n));
  long long own_end = 0;
  for (int i = 0; i < n; ++i) {
    const Region& reg = regions[static_cast<std::size_t>(i)];
    const std::string me = robot_name(i);
    Cell at = heavy[static_cast<std::size_t>(i)].start;
    long long t = 0;
    const int count = 1 + draw_below(rng, 3);
    for (int k = 0; k < count; ++k) {
      const bool always = draw_below(rng, 2) == 0;
      const Cell c = random_free_cell(cv, reg, rng);
      const long long d = walk(at, c);
      Window w;
      if (always) {
        w.lo = t + d + 1 + draw_below(rng, 4);
        w.hi = w.lo + 3 + draw_below(rng, 3);
      } else {
        w.lo = t + 1 + draw_below(rng, 6);
        w.hi = std::max(w.lo, t + d) + 4 + draw_below(rng, 12);
      }
      terms[static_cast<std::size_t>(i)].push_back(std::string(always ? "G" : "F") + window_text(w) + " " + me + "@" +
                                                   cell_text(reg, c));
      t = w.hi;
      at = c;
    }
    own_end = std::max(own_end, t);
  }
  // Collaborative terms: which robots have one, with whom, of which kind, on which cell.
  struct Collab {
    int owner = 0, partner = 0, kind = 0;  // kind: 0 collab G, 1 collab F, 2 meet G, 3 meet F
    Cell cell;
  };
  std::vector<Collab> collabs;
  for (int i = 0; i < n && n > 1; ++i) {
    if (draw_below(rng, 4) == 0) continue;
    Collab c;
    c.owner = i;
    c.partner = draw_below(rng, n - 1);
    if (c.partner >= i) ++c.partner;
    c.kind = draw_below(rng, 4);
    c.cell = random_free_cell(cv, regions[static_cast<std::size_t>(i)], rng);
    collabs.push_back(c);
  }

  const std::string name = o.name.empty() ? "paper-" + std::to_string(n) + "-" + std::to_string(o.region_rows) + "x" +
                                                std::to_string(o.region_cols) + "-s" + std::to_string(o.seed)
                                          : o.name;
  const std::vector<std::string> none(heavy.size());
  const auto [bound, k] = layout_bound(render(o, name, cv, regions, agiles, heavy, none, ""), o.bound);
  // The longest walk between two cells of the grid (no obstacles).
  const long long trip = rows + cols - 2;
  long long lo = std::max<long long>((bound + k - 1) / k + 1, own_end + trip + 1);
  long long last = own_end;
  for (const Collab& c : collabs) {
    const bool always = c.kind % 2 == 0;
    const Window w{lo, lo + (always ? 3 + draw_below(rng, 3) : 4 + draw_below(rng, 5))};
    const std::string cell = cell_text(regions[static_cast<std::size_t>(c.owner)], c.cell);
    const std::string partner = robot_name(c.partner) + "@" + cell;
    const std::string psi = c.kind < 2 ? partner : "(" + robot_name(c.owner) + "@" + cell + " & " + partner + ")";
    terms[static_cast<std::size_t>(c.owner)].push_back(std::string(always ? "G" : "F") + window_text(w) + " " + psi);
    last = w.hi;
    lo = w.hi + trip + 1;
  }
  std::vector<std::string> missions(heavy.size());
  for (std::size_t i = 0; i < heavy.size(); ++i)
    for (const std::string& t : terms[i]) missions[i] += (missions[i].empty() ? "" : " & ") + t;

  std::ostringstream comment;
  comment << "# Generated by `mitl generate --style paper --robots " << n << " --region-size " << o.region_rows << "x"
          << o.region_cols << " --seed " << o.seed << " --metric "
          << (o.metric == SensingMetric::Chebyshev ? "chebyshev" : "euclidean") << " --exchange "
          << to_string(o.exchange) << " --after "
          << (o.bound == GeneratedBound::WorstCase ? "worst" : "total") << agile_options_text(o) << "`.\n"
          << "# Random missions in the style of the case study (Fig. 6 of the paper): " << br << "x" << bc
          << " regions in snake order, ticks_per_unit " << k << " (Eq. 8); exchange bound " << bound << " ticks ("
          << (o.bound == GeneratedBound::WorstCase ? "worst case" : "t_total") << "); " << collabs.size()
          << (collabs.size() == 1 ? " collaborative term, window" : " collaborative terms, windows") << " from time " << std::max<long long>((bound + k - 1) / k + 1, own_end + trip + 1)
          << ".\n";

  GeneratedScenario out;
  out.yaml = render(o, name, cv, regions, agiles, heavy, missions, comment.str());
  out.grid_rows = rows;
  out.grid_cols = cols;
  out.regions = static_cast<int>(regions.size());
  out.ticks_per_unit = static_cast<int>(k);
  out.exchange_bound = bound;
  out.end_tick = last * k + k;  // default_end_tick(): the last window end plus one heavy step
  return out;
}

}  // namespace

Result<GeneratedScenario> generate_scenario(const GeneratorOptions& o) {
  if (o.robots < 1 || o.robots > 65535) throw InvalidArgument("generate_scenario: robots must be in 1..65535");
  if (o.region_rows < 2 || o.region_cols < 2 || o.region_rows > 1024 || o.region_cols > 1024)
    throw InvalidArgument("generate_scenario: region sides must be in 2..1024");
  if (!(o.obstacles >= 0 && o.obstacles < 1)) throw InvalidArgument("generate_scenario: obstacle density must be in [0, 1)");
  if (o.agiles < 1 || o.agiles > 64) throw InvalidArgument("generate_scenario: agile robots must be in 1..64");
  if (o.agiles > o.robots)
    return Result<GeneratedScenario>::failure(option_error(
        "agile", std::to_string(o.agiles) + " agile robots for " + std::to_string(o.robots) +
                     " heavy robots: every agile robot needs a chain of at least one region"));

  if (std::any_of(o.name.begin(), o.name.end(), [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; }))
    return Result<GeneratedScenario>::failure(option_error("name", "the name must be one line without control characters"));
  const auto [br, bc] = block_layout(o.robots);
  const long long rows = static_cast<long long>(br) * o.region_rows, cols = static_cast<long long>(bc) * o.region_cols;
  if (rows > kMaxGridSide || cols > kMaxGridSide)
    return Result<GeneratedScenario>::failure(option_error(
        "robots", std::to_string(o.robots) + " regions of " + std::to_string(o.region_rows) + "x" +
                      std::to_string(o.region_cols) + " need a " + std::to_string(rows) + "x" + std::to_string(cols) +
                      " grid, more than " + std::to_string(kMaxGridSide) + " cells on a side"));

  if (o.style == GeneratorStyle::Paper) return generate_paper_style(o, br, bc);

  std::vector<std::pair<int, int>> block;  // (block row, block col) of each region
  const std::vector<Region> regions = snake_regions(o, br, bc, block);
  const std::vector<Cell> agiles = agile_starts(o, regions, static_cast<int>(rows), static_cast<int>(cols));

  std::mt19937_64 rng(o.seed);
  Canvas cv{static_cast<int>(rows), static_cast<int>(cols), std::vector<char>(static_cast<std::size_t>(rows * cols), 0)};
  const int n = o.robots;
  std::vector<HeavyPlan> heavy(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const Region& reg = regions[static_cast<std::size_t>(i)];
    heavy[static_cast<std::size_t>(i)].start = {reg.row_lo + draw_below(rng, o.region_rows),
                                                reg.col_lo + draw_below(rng, o.region_cols)};
  }
  // Doors between consecutive robots' regions: the two cells facing each other across the
  // middle of the shared border (consecutive blocks of the snake always share one).
  std::vector<std::pair<Cell, Cell>> doors;  // doors[i]: (the cell in regions[i], the one in regions[i + 1])
  for (int i = 0; i + 1 < n; ++i) {
    const Region& a = regions[static_cast<std::size_t>(i)];
    const Region& b = regions[static_cast<std::size_t>(i + 1)];
    if (block[static_cast<std::size_t>(i)].first == block[static_cast<std::size_t>(i + 1)].first) {
      const int row = a.row_lo + o.region_rows / 2;
      const bool b_right = b.col_lo > a.col_lo;
      doors.emplace_back(Cell{row, b_right ? a.col_hi : a.col_lo}, Cell{row, b_right ? b.col_lo : b.col_hi});
    } else {
      const int col = a.col_lo + o.region_cols / 2;
      doors.emplace_back(Cell{a.row_hi, col}, Cell{b.row_lo, col});
    }
    heavy[static_cast<std::size_t>(i)].host_door = doors.back().first;
    heavy[static_cast<std::size_t>(i + 1)].guest_door = doors.back().first;
  }
  const int per_region = static_cast<int>(std::floor(o.obstacles * o.region_rows * o.region_cols + 0.5));
  for (std::size_t k = 0; k < regions.size(); ++k) {
    std::vector<Cell> keep;
    if (k < heavy.size()) keep.push_back(heavy[k].start);
    if (k == 0) keep.push_back({0, 0});  // R0's start: free, should it ever be made a ground robot
    for (std::size_t a = 1; a < agiles.size(); ++a)  // the other agile robots' starts likewise
      if (regions[k].contains(agiles[a])) keep.push_back(agiles[a]);
    if (k >= 1 && k - 1 < doors.size()) keep.push_back(doors[k - 1].second);
    if (k < doors.size()) keep.push_back(doors[k].first);
    if (keep.empty()) keep.push_back({regions[k].row_lo, regions[k].col_lo});
    const int placed = place_obstacles(cv, regions[k], keep, per_region, rng);
    if (placed < per_region)
      return Result<GeneratedScenario>::failure(option_error(
          "obstacles", "density " + number_text(o.obstacles) + " asks for " + std::to_string(per_region) +
                           " obstacles per region, but " + regions[k].name + " stays connected with only " +
                           std::to_string(placed)));
  }

  // Own terms, early: G on a random cell once the robot can be there, then F on another.
  long long own_end = 0;
  for (int i = 0; i < n; ++i) {
    HeavyPlan& h = heavy[static_cast<std::size_t>(i)];
    const Region& reg = regions[static_cast<std::size_t>(i)];
    h.g_cell = random_free_cell(cv, reg, rng);
    h.f_cell = random_free_cell(cv, reg, rng);
    const int to_g = distances(cv, h.start, reg).to(h.g_cell);
    const int g_to_f = distances(cv, h.g_cell, reg).to(h.f_cell);
    h.g.lo = to_g + 1 + draw_below(rng, 3);
    h.g.hi = h.g.lo + 2 + draw_below(rng, 3);
    h.f.lo = h.g.hi + 1 + draw_below(rng, 3);
    h.f.hi = h.f.lo + g_to_f + 2 + draw_below(rng, 3);
    own_end = std::max(own_end, h.f.hi);
  }

  // The trip margin: the longest walk a robot may need between its F cell and its two meeting
  // cells, inside the two regions involved (no shorter than over the whole grid).
  long long trip = 0;
  for (int i = 0; i < n; ++i) {
    HeavyPlan& h = heavy[static_cast<std::size_t>(i)];
    const Region& own = regions[static_cast<std::size_t>(i)];
    if (o.collab == GeneratedCollab::Task) {
      if (i > 0) h.task_cell = random_free_cell(cv, own, rng);
      if (i > 0) trip = std::max<long long>(trip, distances(cv, h.f_cell, own).to(h.task_cell));
      continue;
    }
    const Region area = i > 0 ? united(own, regions[static_cast<std::size_t>(i - 1)]) : own;
    const Distances from_f = distances(cv, h.f_cell, area);
    for (const auto& door : {h.host_door, h.guest_door})
      if (door) trip = std::max<long long>(trip, from_f.to(*door));
    if (h.host_door && h.guest_door) trip = std::max<long long>(trip, distances(cv, *h.guest_door, area).to(*h.host_door));
  }

  const std::string name = o.name.empty() ? "generated-" + std::to_string(n) + "-s" + std::to_string(o.seed) : o.name;
  std::vector<std::string> none(heavy.size());
  const std::string bare = render(o, name, cv, regions, agiles, heavy, none, "");
  auto loaded = load_scenario(bare, "generated");
  if (!loaded) throw InvalidState("generate_scenario: the loader refuses the layout: " + loaded.error().format());
  const std::optional<ScenarioSweep> sweep = scenario_sweep(*loaded, false);
  if (!sweep) throw InvalidState("generate_scenario: no agile robot");  // render() always writes R0
  const Tick bound = o.bound == GeneratedBound::PaperTotal ? sweep->t_total : sweep->t_worst;
  const long long k = loaded->ticks_per_unit;

  // Slot A opens once the bound has passed and every own term is over with a trip to spare;
  // slot B one trip after slot A closes.
  const long long a_lo = std::max<long long>((bound + k - 1) / k + 1, own_end + trip + 1);
  const Window slot_a{a_lo, a_lo + kSlotWidth};
  const Window slot_b{slot_a.hi + trip + 1, slot_a.hi + trip + 1 + kSlotWidth};
  long long last = own_end;
  std::vector<std::string> missions(heavy.size());
  for (int i = 0; i < n; ++i) {
    const HeavyPlan& h = heavy[static_cast<std::size_t>(i)];
    const Region& reg = regions[static_cast<std::size_t>(i)];
    const std::string me = robot_name(i);
    std::string m = "G" + window_text(h.g) + " " + me + "@" + reg.name + "." + std::to_string(free_index(cv, reg, h.g_cell)) +
                    " & F" + window_text(h.f) + " " + me + "@" + reg.name + "." +
                    std::to_string(free_index(cv, reg, h.f_cell));
    if (i + 1 < n) {
      const std::string next = robot_name(i + 1);
      if (o.collab == GeneratedCollab::Meet) {
        // Hosts alternate between the slots, so that nobody hosts and visits at once.
        const Window w = i % 2 == 0 ? slot_a : slot_b;
        const std::string cell = reg.name + "." + std::to_string(free_index(cv, reg, *h.host_door));
        m += " & F" + window_text(w) + " (" + me + "@" + cell + " & " + next + "@" + cell + ")";
        last = std::max(last, w.hi);
      } else {
        const Region& nreg = regions[static_cast<std::size_t>(i + 1)];
        const Cell c = heavy[static_cast<std::size_t>(i + 1)].task_cell;
        m += " & F" + window_text(slot_a) + " " + next + "@" + nreg.name + "." + std::to_string(free_index(cv, nreg, c));
        last = std::max(last, slot_a.hi);
      }
    }
    missions[static_cast<std::size_t>(i)] = m;
  }

  // Online tasks, from a stream of their own so that the rest of the file does not change.
  std::ostringstream online;
  int task_count = 0;
  if (o.task_rate > 0) {
    const long long latency = (2 * sweep->t_worst + k - 1) / k;  // ScenarioSweep::latency_bound
    const long long crossing = o.region_rows + o.region_cols;
    std::mt19937_64 trng(o.seed ^ 0x9e3779b97f4a7c15ULL);
    const long long span = last;
    long long horizon = 0;
    double t = 0;
    std::ostringstream list;
    while (task_count < kMaxGeneratedTasks) {
      // Exponential gaps; arrivals rounded up to whole time units (on every tick grid).
      t += -std::log1p(-static_cast<double>(trng() >> 11) * 0x1.0p-53) / o.task_rate;
      const long long at = static_cast<long long>(std::ceil(t));
      if (at > span) break;
      const int i = draw_below(trng, n);
      const Region& reg = regions[static_cast<std::size_t>(i)];
      const long long lo = at + crossing + draw_below(trng, 6);
      std::string m = "F" + window_text(Window{lo, lo + 6}) + " " + robot_name(i) + "@" + reg.name + "." +
                      std::to_string(free_index(cv, reg, random_free_cell(cv, reg, trng)));
      long long end = lo + 6;
      if (n > 1 && task_count % 2 == 1) {
        const int j = (i + 1) % n;
        const Region& jreg = regions[static_cast<std::size_t>(j)];
        const long long clo = at + latency + 1;
        m += " & F" + window_text(Window{clo, clo + 10}) + " " + robot_name(j) + "@" + jreg.name + "." +
             std::to_string(free_index(cv, jreg, random_free_cell(cv, jreg, trng)));
        end = clo + 10;
      }
      horizon = std::max(horizon, end);
      list << "  - {at: " << at << ", robot: " << robot_name(i) << ", mission: \"" << m << "\"}\n";
      ++task_count;
    }
    if (task_count > 0) {
      online << "horizon: " << horizon << "\ntasks:\n" << list.str();
      last = std::max(last, horizon);
    }
  }

  std::ostringstream comment;
  comment << "# Generated by `mitl generate --robots " << n << " --region-size " << o.region_rows << "x" << o.region_cols
          << " --obstacles " << o.obstacles << " --seed " << o.seed << " --metric "
          << (o.metric == SensingMetric::Chebyshev ? "chebyshev" : "euclidean") << " --exchange "
          << to_string(o.exchange) << " --collab "
          << (o.collab == GeneratedCollab::Task ? "task" : "meet") << " --after "
          << (o.bound == GeneratedBound::WorstCase ? "worst" : "total") << agile_options_text(o)
          << (o.task_rate > 0 ? " --tasks poisson:" + rate_text(o.task_rate) : std::string()) << "`.\n"
          << "# " << br << "x" << bc << " regions in snake order, ticks_per_unit " << k << " (Eq. 8); exchange bound "
          << bound << " ticks (" << (o.bound == GeneratedBound::WorstCase ? "worst case" : "t_total")
          << "); collaborative windows from time " << slot_a.lo << ".\n";

  GeneratedScenario out;
  out.yaml = render(o, name, cv, regions, agiles, heavy, missions, comment.str()) + online.str();
  out.tasks = task_count;
  out.grid_rows = cv.rows;
  out.grid_cols = cv.cols;
  out.regions = static_cast<int>(regions.size());
  out.ticks_per_unit = static_cast<int>(k);
  out.exchange_bound = bound;
  out.end_tick = last * k + k;  // default_end_tick(): the last window end plus one heavy step
  return out;
}

}  // namespace mitl
