#include "mitl/model/scenario.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <tuple>

#include "mitl/base/error.hpp"
#include "mitl/exchange/agile_plan.hpp"
#include "mitl/exchange/sweep.hpp"
#include "yaml_reader.hpp"

namespace mitl {

const RobotSpec* Scenario::robot(std::string_view name) const {
  for (const RobotSpec& r : robots)
    if (r.name == name) return &r;
  return nullptr;
}

const Region* Scenario::region(std::string_view name) const {
  for (const Region& r : regions)
    if (r.name == name) return &r;
  return nullptr;
}

std::string_view to_string(ExchangeMode mode) {
  switch (mode) {
    case ExchangeMode::Eager: return "eager";
    case ExchangeMode::Direct: return "direct";
    case ExchangeMode::Paper: break;
  }
  return "paper";
}

std::optional<ExchangeMode> exchange_mode_from(std::string_view text) {
  for (ExchangeMode m : {ExchangeMode::Paper, ExchangeMode::Eager, ExchangeMode::Direct})
    if (to_string(m) == text) return m;
  return std::nullopt;
}

std::string_view to_string(AgileStrategy strategy) {
  return strategy == AgileStrategy::Staggered ? "staggered" : "partition";
}

std::optional<AgileStrategy> agile_strategy_from(std::string_view text) {
  for (AgileStrategy s : {AgileStrategy::Partition, AgileStrategy::Staggered})
    if (to_string(s) == text) return s;
  return std::nullopt;
}

std::vector<const RobotSpec*> Scenario::agiles() const {
  std::vector<const RobotSpec*> out;
  for (const RobotSpec& r : robots)
    if (r.kind == RobotKind::Agile) out.push_back(&r);
  return out;
}

const RobotSpec* Scenario::agile() const {
  for (const RobotSpec& r : robots)
    if (r.kind == RobotKind::Agile) return &r;
  return nullptr;
}

namespace {

/// Relative slack of the Eq. (8) comparisons (see eq8_paper_min_ratio()).
constexpr double kEq8Slack = 1e-9;

}  // namespace

double eq8_paper_ratio(const Region& region, double sensing_radius, int hatch) {
  if (hatch < 1) throw InvalidArgument("eq8_paper_ratio: hatch must be >= 1, got " + std::to_string(hatch));
  if (!std::isfinite(sensing_radius) || sensing_radius < 0)
    throw InvalidArgument("eq8_paper_ratio: sensing radius must be finite and >= 0");
  if (region.row_lo > region.row_hi || region.col_lo > region.col_hi)
    throw InvalidArgument("eq8_paper_ratio: region " + region.name + " is empty");
  // Two consecutive lanes h_a apart sense bands 2 r0 wide; unless they overlap a heavy robot
  // can sit between them whatever the speeds (Lemma IV-4 needs 2 r0 - h_a > 0).
  const double overlap = 2 * sensing_radius - hatch;
  if (!(overlap > 0)) return std::numeric_limits<double>::infinity();
  // N_x: the lanes span the region's columns (sweep.hpp), so the lane length is its width.
  const double n_x = region.width();
  return (2 * n_x + hatch) / overlap;
}

std::optional<long long> eq8_paper_min_ratio(const std::vector<Region>& regions, double sensing_radius, int hatch) {
  double worst = 1;  // no region: nothing to sweep, any ratio will do
  for (const Region& r : regions) worst = std::max(worst, eq8_paper_ratio(r, sensing_radius, hatch));
  if (std::isinf(worst)) return std::nullopt;
  const double k = std::ceil(worst * (1 - kEq8Slack));
  if (!(k < 9.0e18)) throw InvalidArgument("eq8_paper_min_ratio: the ratio does not fit a long long");
  return std::max(1LL, static_cast<long long>(k));
}

bool eq8_paper_holds(const std::vector<Region>& regions, double sensing_radius, int hatch, double ratio) {
  for (const Region& r : regions) {
    const double need = eq8_paper_ratio(r, sensing_radius, hatch);
    if (std::isinf(need) || ratio < need * (1 - kEq8Slack)) return false;
  }
  return true;
}

namespace {

using detail::Field;
using detail::LoadFailure;
using detail::YamlSource;

constexpr long long kMaxTicks = 1'000'000;
/// The latest tick a task or the horizon may name (the formula layer's windows fit far more; a
/// run this long is already hours of simulation).
constexpr long long kMaxTimeTicks = 1'000'000'000;
constexpr double kMaxRadius = 1000;
// Flow collections nested deeper than this are never a scenario; refusing them before yaml-cpp
// sees them keeps its recursive parser far from the stack limit.
constexpr int kMaxFlowNesting = 64;

bool is_identifier(std::string_view s) {
  if (s.empty()) return false;
  auto alpha = [](char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_'; };
  auto digit = [](char c) { return c >= '0' && c <= '9'; };
  if (!alpha(s.front())) return false;
  return std::all_of(s.begin() + 1, s.end(), [&](char c) { return alpha(c) || digit(c); });
}

// Words of the formula syntax (docs/design.md §4): a robot, region or cell with one of these names
// could not be written in a mission.
bool is_reserved(std::string_view s) { return s == "F" || s == "G" || s == "U" || s == "true" || s == "false"; }

std::string range_text(int lo, int hi) { return "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]"; }

std::string grid_text(const Grid& g) { return std::to_string(g.rows()) + "x" + std::to_string(g.cols()) + " grid"; }

/// One pass over the document: reads each section in a fixed order, so a file with several
/// problems always reports the same one first.
class Loader {
 public:
  explicit Loader(const YamlSource& src) : src_(src) {}

  Scenario load() {
    const YAML::Node root_node = parse();
    const Field root{root_node, "", "", root_node.Mark().line >= 0 ? root_node.Mark() : YAML::Mark{}};
    if (!root_node.IsMap())
      src_.fail_at(root.mark(), "", "a scenario must be a mapping with keys name, map, robots, ...");
    const std::vector<Field> top = detail::read_map(
        src_, root,
        {"name", "ticks_per_unit", "exchange", "agile_strategy", "map", "regions", "cells", "sensing", "robots", "tasks",
         "horizon"});

    s_.file = src_.file();
    const Field& name = detail::require_entry(src_, top, "name", root);
    s_.name = detail::read_string(src_, name);
    if (s_.name.empty() || s_.name.find('\n') != std::string::npos) src_.fail(name, "must be a non-empty single line");

    read_grid(detail::require_entry(src_, top, "map", root));
    const Field* ticks = detail::find_entry(top, "ticks_per_unit");
    if (ticks != nullptr) {
      s_.ticks_per_unit = static_cast<int>(detail::read_int(src_, *ticks, 1, kMaxTicks));
      s_.ticks_per_unit_given = true;
    }
    if (const Field* ex = detail::find_entry(top, "exchange"); ex != nullptr)
      s_.exchange = *exchange_mode_from(detail::read_choice(src_, *ex, {"paper", "eager", "direct"}));
    if (const Field* st = detail::find_entry(top, "agile_strategy"); st != nullptr)
      s_.agile_strategy = *agile_strategy_from(detail::read_choice(src_, *st, {"partition", "staggered"}));
    if (const Field* sensing = detail::find_entry(top, "sensing"); sensing != nullptr) {
      const std::vector<Field> keys = detail::read_map(src_, *sensing, {"metric"});
      if (const Field* metric = detail::find_entry(keys, "metric"); metric != nullptr)
        s_.metric = detail::read_choice(src_, *metric, {"euclidean", "chebyshev"}) == "chebyshev"
                        ? SensingMetric::Chebyshev
                        : SensingMetric::Euclidean;
    }
    regions_field_ = detail::find_entry(top, "regions");
    if (regions_field_ != nullptr) read_regions(*regions_field_);
    if (const Field* cells = detail::find_entry(top, "cells"); cells != nullptr) read_cells(*cells);
    read_robots(detail::require_entry(src_, top, "robots", root));
    check_agile_regions(detail::require_entry(src_, top, "robots", root));
    finish_timing();
    read_online(top);
    return std::move(s_);
  }

 private:
  YAML::Node parse() { return detail::load_single_document(src_, "scenario", kMaxFlowNesting); }

  // Robots, regions and named cells share one namespace because a formula refers to all of
  // them by bare name.
  void claim_name(const Field& entry, std::string_view what) {
    if (!is_identifier(entry.name))
      src_.fail_key(entry, "'" + entry.name + "' is not a valid " + std::string(what) +
                               " name (letters, digits and '_', not starting with a digit)");
    if (is_reserved(entry.name))
      src_.fail_key(entry, "'" + entry.name + "' is a formula keyword and cannot name a " + std::string(what));
    for (const auto& [name, owner] : names_) {
      if (name == entry.name)
        src_.fail_key(entry, "name '" + entry.name + "' is already used by " + owner.first + " (line " +
                                 std::to_string(owner.second) + "); robot, region and cell names must be unique");
    }
    names_.push_back({entry.name, {"the " + std::string(what) + " '" + entry.name + "'", entry.key_mark.line + 1}});
  }

  void read_grid(const Field& f) {
    if (!f.is_null() && f.node.IsSequence()) {
      read_grid_rows(f);
      return;
    }
    const std::string text = f.is_null() ? std::string() : detail::read_string(src_, f);
    if (text.find_first_not_of(" \t\r\n") == std::string::npos) src_.fail(f, "map is empty");
    Result<Grid> g = Grid::from_ascii(text);
    if (g.ok()) {
      s_.grid = std::move(g).value();
      return;
    }
    const Diagnostic& d = g.error();
    const YAML::Mark m = f.mark();
    const std::string_view header = src_.line(m.line);
    const bool literal = m.column >= 0 && static_cast<std::size_t>(m.column) < header.size() &&
                         header[static_cast<std::size_t>(m.column)] == '|';
    if (!literal)  // folded or flow scalars do not keep the row/line correspondence
      src_.fail(f, d.message + " (write the map as a literal block: 'map: |')");
    // Row k of a literal block scalar is file line (header line + 1 + k); its text starts
    // after the block indentation.
    const int file_line0 = m.line + d.line;
    const int indent = block_indent(m, f.key_mark);
    const int column = d.column > 0 ? indent + d.column : indent + 1;
    throw LoadFailure{src_.diagnostic_at(file_line0 + 1, column, f.path, d.message, 1)};
  }

  /// Indentation of a literal block scalar whose header is at `m`: the explicit indicator
  /// (relative to the parent key's column) or, as YAML auto-detects it, the indentation of the
  /// first non-empty content line.
  int block_indent(const YAML::Mark& m, const YAML::Mark& key_mark) const {
    const std::string_view header = src_.line(m.line);
    for (std::size_t i = static_cast<std::size_t>(m.column) + 1; i < header.size() && i < static_cast<std::size_t>(m.column) + 3; ++i)
      if (header[i] >= '1' && header[i] <= '9') return std::max(0, key_mark.column) + (header[i] - '0');
    for (int ln = m.line + 1; ln < src_.line_count(); ++ln) {
      const std::string_view body = src_.line(ln);
      const std::size_t first = body.find_first_not_of(' ');
      if (first != std::string_view::npos) return static_cast<int>(first);
    }
    return 0;
  }

  /// The map as a sequence of row strings (the trace's form); errors point at the row's item.
  void read_grid_rows(const Field& f) {
    if (f.node.size() == 0) src_.fail(f, "map is empty");
    std::string text;
    std::vector<Field> rows;
    const YAML::Node& seq = f.node;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const YAML::Node item = seq[i];
      rows.push_back(Field{item, f.path, f.name, item.Mark().line >= 0 ? item.Mark() : f.mark()});
      text += detail::read_string(src_, rows.back());
      text += '\n';
    }
    Result<Grid> g = Grid::from_ascii(text);
    if (!g.ok()) {
      const Diagnostic& d = g.error();
      const std::size_t row = std::min(rows.size() - 1, static_cast<std::size_t>(std::max(1, d.line) - 1));
      src_.fail(rows[row], d.message);
    }
    s_.grid = std::move(g).value();
  }

  void read_regions(const Field& f) {
    const Grid& g = s_.grid;
    std::vector<Field> entries = detail::read_map(src_, f, {});
    for (const Field& e : entries) {
      claim_name(e, "region");
      const std::vector<Field> keys = detail::read_map(src_, e, {"rows", "cols"});
      const Field& rows = detail::require_entry(src_, keys, "rows", e);
      const Field& cols = detail::require_entry(src_, keys, "cols", e);
      Region r;
      r.name = e.name;
      std::tie(r.row_lo, r.row_hi) = read_range(rows, g.rows(), "rows");
      std::tie(r.col_lo, r.col_hi) = read_range(cols, g.cols(), "cols");
      s_.regions.push_back(r);
    }
    // Fill an owner map region by region: the first cell claimed twice names an overlap, the
    // first cell never claimed names a gap. Each cell is visited at most once before failing.
    std::vector<int> owner(static_cast<std::size_t>(g.size()), -1);
    for (std::size_t i = 0; i < s_.regions.size(); ++i) {
      const Region& r = s_.regions[i];
      for (int row = r.row_lo; row <= r.row_hi; ++row)
        for (int col = r.col_lo; col <= r.col_hi; ++col) {
          int& o = owner[static_cast<std::size_t>(g.index({row, col}))];
          if (o >= 0)
            src_.fail_key(entries[i], "region " + r.name + " overlaps region " + s_.regions[static_cast<std::size_t>(o)].name +
                                          " at cell " + to_string(Cell{row, col}) + "; regions must not overlap");
          o = static_cast<int>(i);
        }
    }
    for (int idx = 0; idx < g.size(); ++idx)
      if (owner[static_cast<std::size_t>(idx)] < 0)
        src_.fail_key(f, "cell " + to_string(g.cell(idx)) + " is not in any region; regions must cover the whole " +
                             grid_text(g));
  }

  std::pair<int, int> read_range(const Field& f, int extent, std::string_view axis) {
    const auto [lo, hi] = detail::read_int_pair(src_, f, "[lo, hi]");
    if (lo > hi)
      src_.fail(f, std::string(axis) + " range " + range_text(lo, hi) + " is reversed; write [lo, hi] with lo <= hi");
    if (lo < 0 || hi >= extent)
      src_.fail(f, std::string(axis) + " range " + range_text(lo, hi) + " leaves the " + grid_text(s_.grid) + " (valid " +
                       std::string(axis) + ": " + range_text(0, extent - 1) + ")");
    return {lo, hi};
  }

  Cell read_cell(const Field& f) {
    const auto [row, col] = detail::read_int_pair(src_, f, "[row, col]");
    const Cell c{row, col};
    if (!s_.grid.in_bounds(c)) src_.fail(f, "cell " + to_string(c) + " is outside the " + grid_text(s_.grid));
    return c;
  }

  void read_cells(const Field& f) {
    for (const Field& e : detail::read_map(src_, f, {})) {
      claim_name(e, "cell");
      const Cell c = read_cell(e);
      if (!s_.grid.is_free(c)) src_.fail(e, "named cell " + e.name + " " + to_string(c) + " is an obstacle");
      s_.cells.emplace(e.name, c);
    }
  }

  void read_robots(const Field& f) {
    const std::vector<Field> entries = detail::read_map(src_, f, {});
    if (entries.empty()) src_.fail(f, "at least one robot is required");
    for (const Field& e : entries) read_robot(e);
  }

  void read_robot(const Field& e) {
    claim_name(e, "robot");
    const std::vector<Field> keys = detail::read_map(
        src_, e, {"kind", "start", "sensing_radius", "step_ticks", "region", "mission", "hatch", "flies", "regions"});
    RobotSpec r;
    r.name = e.name;
    r.kind = detail::read_choice(src_, detail::require_entry(src_, keys, "kind", e), {"heavy", "agile"}) == "agile"
                 ? RobotKind::Agile
                 : RobotKind::Heavy;
    const bool heavy = r.kind == RobotKind::Heavy;
    for (const Field& k : keys) {
      const bool heavy_only = k.name == "region" || k.name == "mission";
      const bool agile_only = k.name == "hatch" || k.name == "flies" || k.name == "regions";
      if ((heavy && agile_only) || (!heavy && heavy_only))
        src_.fail_key(k, "key '" + k.name + "' is not allowed for " + (heavy ? "a heavy" : "an agile") + " robot");
    }
    const Field& start = detail::require_entry(src_, keys, "start", e);
    r.start = read_cell(start);
    r.sensing_radius = detail::read_number(src_, detail::require_entry(src_, keys, "sensing_radius", e), 0, kMaxRadius);
    const Field* step = detail::find_entry(keys, "step_ticks");
    if (step != nullptr) r.step_ticks = static_cast<int>(detail::read_int(src_, *step, 1, kMaxTicks));
    if (heavy) {
      read_heavy(r, e, keys, start);
    } else {
      const Field& hatch = detail::require_entry(src_, keys, "hatch", e);
      r.hatch = static_cast<int>(detail::read_int(src_, hatch, 1, kMaxTicks));
      if (agile_hatch_.name.empty()) agile_hatch_ = hatch;
      if (const Field* regs = detail::find_entry(keys, "regions"); regs != nullptr) read_agile_regions(r, *regs);
      if (const Field* flies = detail::find_entry(keys, "flies"); flies != nullptr) r.flies = detail::read_bool(src_, *flies);
      if (step == nullptr) r.step_ticks = 1;
      if (!r.flies && !s_.grid.is_free(r.start))
        src_.fail(start, "start " + to_string(r.start) + " is an obstacle (and " + r.name + " does not fly)");
    }
    s_.robots.push_back(std::move(r));
  }

  /// An agile robot's `regions:` list: names of regions, each once; across agile robots a
  /// region is listed at most once (checked in check_agile_regions once all robots are read).
  void read_agile_regions(RobotSpec& r, const Field& f) {
    if (f.is_null() || !f.node.IsSequence() || f.node.size() == 0)
      src_.fail(f, "must be a non-empty list of region names, e.g. [W1, W2]");
    const YAML::Node& seq = f.node;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const YAML::Node item = seq[i];
      const Field it{item, f.path + "[" + std::to_string(i) + "]", f.name, item.Mark().line >= 0 ? item.Mark() : f.mark()};
      const std::string name = detail::read_string(src_, it);
      if (s_.region(name) == nullptr) src_.fail(it, "unknown region '" + name + "'");
      if (std::find(r.regions.begin(), r.regions.end(), name) != r.regions.end())
        src_.fail(it, "region " + name + " is listed twice");
      for (const RobotSpec& other : s_.robots)
        if (std::find(other.regions.begin(), other.regions.end(), name) != other.regions.end())
          src_.fail(it, "region " + name + " is already in agile robot " + other.name + "'s regions");
      r.regions.push_back(name);
    }
  }

  /// When every agile robot lists its regions, nobody would collect from a region left out.
  void check_agile_regions(const Field& robots) {
    const std::vector<const RobotSpec*> agiles = s_.agiles();
    if (agiles.empty() || std::any_of(agiles.begin(), agiles.end(), [](const RobotSpec* a) { return a->regions.empty(); }))
      return;
    for (const RobotSpec& r : s_.robots) {
      if (r.kind != RobotKind::Heavy) continue;
      const bool listed = std::any_of(agiles.begin(), agiles.end(), [&](const RobotSpec* a) {
        return std::find(a->regions.begin(), a->regions.end(), r.region) != a->regions.end();
      });
      if (listed) continue;
      for (const Field& e : detail::read_map(src_, robots, {}))
        if (e.name == agiles.back()->name)
          for (const Field& k : detail::read_map(src_, e, {}))
            if (k.name == "regions")
              src_.fail(k, "region " + r.region + " has a heavy robot but is in no agile robot's regions");
    }
  }

  void read_heavy(RobotSpec& r, const Field& e, const std::vector<Field>& keys, const Field& start) {
    const Field& region = detail::require_entry(src_, keys, "region", e);
    r.region = detail::read_string(src_, region);
    if (regions_field_ == nullptr)
      src_.fail_at(region.mark(), "regions",
                   "missing key 'regions': it is required when there are heavy robots (" + r.name + " names region '" +
                       r.region + "')");
    const Region* w = s_.region(r.region);
    if (w == nullptr) src_.fail(region, "unknown region '" + r.region + "'");
    for (const RobotSpec& other : s_.robots)
      if (other.kind == RobotKind::Heavy && other.region == r.region)
        src_.fail(region, "region " + r.region + " is already the work region of heavy robot " + other.name +
                              "; each region has at most one heavy robot");
    if (!s_.grid.is_free(r.start)) src_.fail(start, "start " + to_string(r.start) + " is an obstacle");
    if (!w->contains(r.start))
      src_.fail(start, "start " + to_string(r.start) + " is outside " + r.name + "'s region " + w->name + " (rows " +
                           range_text(w->row_lo, w->row_hi) + ", cols " + range_text(w->col_lo, w->col_hi) + ")");
    if (const Field* mission = detail::find_entry(keys, "mission"); mission != nullptr && !mission->is_null()) {
      r.mission = detail::read_string(src_, *mission);
      const auto [line, col] = src_.content_start(mission->mark());
      r.mission_location = SourceLocation{line, col};
    }
  }

  /// A time in time units as written (a non-negative decimal, e.g. 200 or 13.5) in ticks: it
  /// must fall on the tick grid (ticks_per_unit is final by now), as mission windows must.
  Tick read_time_ticks(const Field& f) const {
    const std::string what = "must be a non-negative number of time units, e.g. 200 or 13.5";
    if (f.is_null() || !f.node.IsScalar()) src_.fail(f, what);
    const std::string text = f.node.Scalar();
    std::size_t digits = 0, dot = std::string::npos;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '.' && dot == std::string::npos && i > 0) dot = i;
      else if (text[i] >= '0' && text[i] <= '9') ++digits;
      else src_.fail(f, what + " (got '" + text + "')");
    }
    const std::size_t decimals = dot == std::string::npos ? 0 : text.size() - dot - 1;
    if (digits == 0 || dot + 1 == text.size()) src_.fail(f, what + " (got '" + text + "')");
    if (decimals > 6) src_.fail(f, "at most 6 decimals (got '" + text + "')");
    const long long tpu = s_.ticks_per_unit;
    long long whole = 0, fraction = 0, unit = 1;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (text[i] == '.') continue;
      const bool after = dot != std::string::npos && i > dot;
      if (!after && whole > kMaxTimeTicks / tpu)
        src_.fail(f, "is too large: at most " + std::to_string(kMaxTimeTicks / tpu) + " time units");
      (after ? fraction : whole) = (after ? fraction : whole) * 10 + (text[i] - '0');
      if (after) unit *= 10;
    }
    // whole <= 10^9 / tpu + 9 and unit <= 10^6: every product below fits in 64 bits.
    if ((fraction * tpu) % unit != 0)
      src_.fail(f, text + " time units is not on the tick grid (" + std::to_string(tpu) + " ticks per time unit)");
    const long long ticks = whole * tpu + fraction * tpu / unit;
    if (ticks > kMaxTimeTicks)
      src_.fail(f, "is too large: at most " + std::to_string(kMaxTimeTicks / tpu) + " time units");
    return ticks;
  }

  /// `tasks:` and `horizon:` (docs/scenario.md, "Online tasks"), read once the timing is final.
  void read_online(const std::vector<Field>& top) {
    const Field* horizon = detail::find_entry(top, "horizon");
    if (horizon != nullptr) {
      s_.horizon = read_time_ticks(*horizon);
      s_.horizon_text = detail::read_string(src_, *horizon);
      if (*s_.horizon == 0) src_.fail(*horizon, "must be positive");
    }
    const Field* tasks = detail::find_entry(top, "tasks");
    if (tasks == nullptr) return;
    if (tasks->is_null() || !tasks->node.IsSequence())
      src_.fail(*tasks, "must be a list of tasks, each {at: T, robot: R, mission: \"...\"}");
    if (horizon == nullptr)
      src_.fail_at(tasks->key_mark, "horizon", "missing key 'horizon': it is required with tasks (the run's end, in time units)");
    const YAML::Node& seq = tasks->node;
    for (std::size_t i = 0; i < seq.size(); ++i) {
      const YAML::Node item = seq[i];
      const Field it{item, tasks->path + "[" + std::to_string(i) + "]", tasks->name,
                     item.Mark().line >= 0 ? item.Mark() : tasks->mark()};
      if (!item.IsMap()) src_.fail(it, "a task must be a mapping {at: T, robot: R, mission: \"...\"}");
      const std::vector<Field> keys = detail::read_map(src_, it, {"at", "robot", "mission"});
      TaskSpec t;
      t.index = i;
      const Field& at = detail::require_entry(src_, keys, "at", it);
      t.at = read_time_ticks(at);
      t.at_text = detail::read_string(src_, at);
      if (t.at > *s_.horizon)
        src_.fail(at, "task arrives at " + t.at_text + ", after the horizon " + s_.horizon_text);
      const Field& robot = detail::require_entry(src_, keys, "robot", it);
      t.robot = detail::read_string(src_, robot);
      const RobotSpec* r = s_.robot(t.robot);
      if (r == nullptr) src_.fail(robot, "unknown robot '" + t.robot + "'");
      if (r->kind != RobotKind::Heavy) src_.fail(robot, t.robot + " is an agile robot; tasks go to heavy robots");
      const Field& mission = detail::require_entry(src_, keys, "mission", it);
      t.mission = detail::read_string(src_, mission);
      if (t.mission.empty()) src_.fail(mission, "must be a non-empty formula");
      const auto [line, col] = src_.content_start(mission.mark());
      t.mission_location = SourceLocation{line, col};
      s_.tasks.push_back(std::move(t));
    }
    std::stable_sort(s_.tasks.begin(), s_.tasks.end(), [](const TaskSpec& a, const TaskSpec& b) { return a.at < b.at; });
  }

  /// ticks_per_unit, when not given and an agile robot exists, is the paper's Eq. (8) ratio
  /// (eq8_paper_min_ratio(): the widest region decides) times the agile robot's step, 11 for
  /// the case study. When h_a >= 2 r0 the paper has no value; then it is the smallest ratio
  /// the exact evasion check (sweep.hpp) proves in every region, if it proves one, else 1 and
  /// `mitl check` reports the error. Heavy robots then default to one move per time unit.
  void finish_timing() {
    if (!s_.ticks_per_unit_given) {
      // With several agile robots the most demanding one decides: every one must find the
      // heavy robots of the regions it sweeps (AgilePlan::swept(): a lone one every region; the
      // plan does not depend on ticks_per_unit).
      const std::vector<const RobotSpec*> agiles = s_.agiles();
      const std::optional<AgilePlan> plan = agiles.empty() ? std::nullopt : std::optional(agile_plan(s_));
      for (std::size_t k = 0; k < agiles.size(); ++k) {
        const RobotSpec* a = agiles[k];
        std::vector<Region> swept;
        for (int i : plan->swept(k, s_.regions.size())) swept.push_back(s_.regions[static_cast<std::size_t>(i)]);
        std::optional<long long> ratio = eq8_paper_min_ratio(swept, a->sensing_radius, a->hatch);
        const bool paper = ratio.has_value();
        if (!paper) ratio = exact_ratio(*a, swept);
        // Both factors are at most kMaxTicks, so the product fits; the ratio alone may not.
        const long long derived = std::min(ratio.value_or(1), kMaxTicks + 1) * a->step_ticks;
        if (derived > kMaxTicks)
          src_.fail_at(agile_hatch_.mark(), "ticks_per_unit",
                       std::string("ticks_per_unit derived from ") + (paper ? "Eq. (8)" : "the exact evasion check") +
                           " would be " + (ratio.value_or(1) > kMaxTicks ? "above " : std::to_string(derived) + ", above ") +
                           std::to_string(kMaxTicks) + "; set ticks_per_unit explicitly");
        s_.ticks_per_unit = std::max(a == s_.agile() ? 1 : s_.ticks_per_unit, static_cast<int>(derived));
      }
    }
    for (RobotSpec& r : s_.robots)
      if (r.kind == RobotKind::Heavy && r.step_ticks == 0) r.step_ticks = s_.ticks_per_unit;
  }

  /// The smallest heavy/agile ratio the exact evasion check proves in every region for the
  /// weakest heavy sensor (radius 0 without heavy robots), std::nullopt when some region has
  /// none. Region i is proven on [K_i, upper_i] and detection need not be monotone, so the
  /// largest K_i is checked again where that range is bounded and ends below it.
  std::optional<long long> exact_ratio(const RobotSpec& agile, const std::vector<Region>& regions) const {
    RobotSpec heavy;
    heavy.kind = RobotKind::Heavy;
    heavy.sensing_radius = 0;
    bool first = true;
    for (const RobotSpec& r : s_.robots)
      if (r.kind == RobotKind::Heavy) {
        heavy.sensing_radius = first ? r.sensing_radius : std::min(heavy.sensing_radius, r.sensing_radius);
        first = false;
      }
    const SweepParams p{agile.sensing_radius, agile.hatch, agile.flies, s_.metric};
    std::vector<ExactRatio> per_region;
    long long k = 1;
    for (const Region& reg : regions) {
      per_region.push_back(exact_min_ratio(s_.grid, reg, p, heavy, agile.start, false));
      if (!per_region.back().min_ratio) return std::nullopt;
      k = std::max<long long>(k, *per_region.back().min_ratio);
    }
    for (std::size_t i = 0; i < regions.size(); ++i)
      if (!per_region[i].unbounded && per_region[i].upper < k &&
          find_evasion(s_.grid, regions[i], p, heavy, 1, static_cast<int>(k), agile.start).verdict != Evasion::Detected)
        return std::nullopt;
    return k;
  }

  const YamlSource& src_;
  Scenario s_;
  const Field* regions_field_ = nullptr;
  Field agile_hatch_;
  std::vector<std::pair<std::string, std::pair<std::string, int>>> names_;  // name -> (what, line)
};

}  // namespace

Result<Scenario> load_scenario(std::string_view yaml_text, std::string_view file) {
  const YamlSource src(yaml_text, std::string(file));
  try {
    return Loader(src).load();
  } catch (const LoadFailure& f) {
    return Result<Scenario>::failure(f.diagnostic);
  } catch (const YAML::Exception& e) {
    // Accessors of a well-formed document should not throw; if one does, it is still bad input.
    return Result<Scenario>::failure(src.diagnostic(e.mark, "", std::string("cannot read YAML: ") + e.what()));
  }
}

Result<Scenario> load_scenario_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    // An ifstream opens a directory and reads nothing: it would be "the scenario is empty".
    Diagnostic d;
    d.file = path;
    d.message = "is a directory, not a scenario file (the shipped ones are in deploy/scenarios/)";
    return Result<Scenario>::failure(std::move(d));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    Diagnostic d;
    d.file = path;
    d.message = std::string("cannot open scenario file: ") + std::strerror(errno);
    return Result<Scenario>::failure(std::move(d));
  }
  std::ostringstream buf;
  buf << in.rdbuf();
  if (in.bad()) {
    Diagnostic d;
    d.file = path;
    d.message = "cannot read scenario file";
    return Result<Scenario>::failure(std::move(d));
  }
  return load_scenario(buf.str(), path);
}

int effective_step_ticks(const Scenario& scenario, const RobotSpec& r) {
  if (r.step_ticks > 0) return r.step_ticks;
  return r.kind == RobotKind::Heavy ? std::max(1, scenario.ticks_per_unit) : 1;
}

}  // namespace mitl
