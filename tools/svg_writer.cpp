// SvgWriter: plain-text SVG with deterministic number formatting, and the grid-map layer.
#include "svg_writer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace mitl::cli {

std::string svg_num(double x) {
  if (!std::isfinite(x)) return "0";  // never produced by the renderer; keeps the XML valid anyway
  char buf[64];
  // snprintf with "%.2f" follows the C locale, which `mitl` never changes: "." as separator.
  std::snprintf(buf, sizeof buf, "%.2f", x);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

std::string xml_escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // Control characters other than tab/newline are not allowed in XML 1.0 at all.
        if (static_cast<unsigned char>(ch) < 0x20 && ch != '\t' && ch != '\n') out += '?';
        else out += ch;
    }
  }
  return out;
}

SvgWriter::SvgWriter(double width, double height, std::string_view title)
    : width_(width), height_(height), title_(title) {
  rect(0, 0, width, height, Style{"#fff", "", 0, "", 1});
}

void SvgWriter::shape_attrs(const Style& s) {
  body_ += " fill=\"" + (s.fill.empty() ? std::string("none") : xml_escape(s.fill)) + "\"";
  if (!s.stroke.empty()) {
    body_ += " stroke=\"" + xml_escape(s.stroke) + "\" stroke-width=\"" + svg_num(s.stroke_width) + "\"";
    if (!s.dash.empty()) body_ += " stroke-dasharray=\"" + xml_escape(s.dash) + "\"";
  }
  if (s.opacity < 1) body_ += " opacity=\"" + svg_num(s.opacity) + "\"";
}

void SvgWriter::rect(double x, double y, double w, double h, const Style& s) {
  body_ += "<rect x=\"" + svg_num(x) + "\" y=\"" + svg_num(y) + "\" width=\"" + svg_num(w) + "\" height=\"" +
           svg_num(h) + "\"";
  shape_attrs(s);
  body_ += "/>\n";
}

void SvgWriter::line(Point a, Point b, const Style& s) {
  body_ += "<line x1=\"" + svg_num(a.x) + "\" y1=\"" + svg_num(a.y) + "\" x2=\"" + svg_num(b.x) + "\" y2=\"" +
           svg_num(b.y) + "\"";
  shape_attrs(s);
  body_ += "/>\n";
}

void SvgWriter::circle(Point c, double r, const Style& s) {
  body_ += "<circle cx=\"" + svg_num(c.x) + "\" cy=\"" + svg_num(c.y) + "\" r=\"" + svg_num(r) + "\"";
  shape_attrs(s);
  body_ += "/>\n";
}

namespace {
std::string points_attr(const std::vector<Point>& pts) {
  std::string out;
  for (const Point& p : pts) out += (out.empty() ? "" : " ") + svg_num(p.x) + "," + svg_num(p.y);
  return out;
}
}  // namespace

void SvgWriter::polyline(const std::vector<Point>& pts, const Style& s, std::string_view id) {
  body_ += "<polyline";
  if (!id.empty()) body_ += " id=\"" + xml_escape(id) + "\"";
  body_ += " points=\"" + points_attr(pts) + "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"";
  shape_attrs(s);
  body_ += "/>\n";
}

void SvgWriter::polygon(const std::vector<Point>& pts, const Style& s) {
  body_ += "<polygon points=\"" + points_attr(pts) + "\"";
  shape_attrs(s);
  body_ += "/>\n";
}

void SvgWriter::text(Point at, std::string_view content, const TextStyle& t) {
  body_ += "<text x=\"" + svg_num(at.x) + "\" y=\"" + svg_num(at.y) + "\" font-size=\"" + svg_num(t.size) +
           "\" fill=\"" + xml_escape(t.fill) + "\"";
  if (t.anchor != "start") body_ += " text-anchor=\"" + xml_escape(t.anchor) + "\"";
  if (t.bold) body_ += " font-weight=\"bold\"";
  if (t.halo) body_ += " stroke=\"#fff\" stroke-width=\"2.5\" stroke-linejoin=\"round\" paint-order=\"stroke\"";
  body_ += ">" + xml_escape(content) + "</text>\n";
}

void SvgWriter::begin_group(double dx, double dy) {
  body_ += "<g transform=\"translate(" + svg_num(dx) + "," + svg_num(dy) + ")\">\n";
  ++open_groups_;
}

void SvgWriter::end_group() {
  if (open_groups_ == 0) throw std::logic_error("SvgWriter::end_group without begin_group");
  body_ += "</g>\n";
  --open_groups_;
}

std::string SvgWriter::finish() const {
  if (open_groups_ != 0) throw std::logic_error("SvgWriter::finish with an open group");
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" +
         svg_num(width_) + "\" height=\"" + svg_num(height_) + "\" viewBox=\"0 0 " + svg_num(width_) + " " +
         svg_num(height_) + "\" font-family=\"sans-serif\">\n<title>" + xml_escape(title_) + "</title>\n" + body_ +
         "</svg>\n";
}

const std::string& robot_colour(std::size_t i) {
  static const std::vector<std::string> palette = {"#d62728", "#1f77b4", "#2ca02c", "#9467bd", "#ff7f0e",
                                                   "#8c564b", "#e377c2", "#17becf", "#bcbd22", "#7f7f7f"};
  return palette[i % palette.size()];
}

std::string robot_colour(std::size_t i, std::size_t n) {
  if (n <= 10) return robot_colour(i);
  // hsl(h, 65%, 42%) to RGB (CSS Color 3, "hsl-to-rgb").
  const double h = std::fmod(static_cast<double>(i) * 137.508, 360.0) / 360.0;
  const double l = 0.42, s = 0.65;
  const double m2 = l <= 0.5 ? l * (s + 1) : l + s - l * s;
  const double m1 = 2 * l - m2;
  const auto hue = [&](double x) {
    if (x < 0) x += 1;
    if (x > 1) x -= 1;
    if (x * 6 < 1) return m1 + (m2 - m1) * x * 6;
    if (x * 2 < 1) return m2;
    if (x * 3 < 2) return m1 + (m2 - m1) * (2.0 / 3 - x) * 6;
    return m1;
  };
  char buf[8];
  const auto byte = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255)); };
  std::snprintf(buf, sizeof buf, "#%02x%02x%02x", byte(hue(h + 1.0 / 3)), byte(hue(h)), byte(hue(h - 1.0 / 3)));
  return buf;
}

void draw_grid_map(SvgWriter& w, const Grid& g, const std::vector<Region>& regions,
                   const std::map<std::string, Cell>& cells, std::string_view title) {
  w.text({kLeft, 20}, title, {14, "#000", "start", true});
  // Region names as light watermarks under everything else: a corner label would collide with
  // robots, which the scenarios like to start in corners.
  for (const Region& reg : regions) {
    const double size = std::min(48.0, 0.4 * kCell * std::min(reg.width(), reg.height()));
    w.text({kLeft + (reg.col_lo + reg.width() / 2.0) * kCell, kTop + (reg.row_lo + reg.height() / 2.0) * kCell + size / 3},
           reg.name, {size, "#d3dbea", "middle", true});
  }
  for (int r = 0; r < g.rows(); ++r) {
    // One rect per horizontal run of obstacles keeps big maps small.
    for (int c = 0; c < g.cols();) {
      if (g.is_free({r, c})) {
        ++c;
        continue;
      }
      int end = c;
      while (end < g.cols() && !g.is_free({r, end})) ++end;
      w.rect(kLeft + c * kCell, kTop + r * kCell, (end - c) * kCell, kCell, {"#3a3a3a", "", 1, "", 1});
      c = end;
    }
    w.text({kLeft - 4, kTop + (r + 0.5) * kCell + 3}, std::to_string(r), {8, "#666", "end", false});
  }
  const Style grid_line{"none", "#c8c8c8", 0.5, "", 1};
  for (int r = 0; r <= g.rows(); ++r) w.line({kLeft, kTop + r * kCell}, {kLeft + g.cols() * kCell, kTop + r * kCell}, grid_line);
  for (int c = 0; c <= g.cols(); ++c) {
    w.line({kLeft + c * kCell, kTop}, {kLeft + c * kCell, kTop + g.rows() * kCell}, grid_line);
    if (c < g.cols()) w.text({kLeft + (c + 0.5) * kCell, kTop - 5}, std::to_string(c), {8, "#666", "middle", false});
  }
  for (const Region& reg : regions)
    w.rect(kLeft + reg.col_lo * kCell + 1, kTop + reg.row_lo * kCell + 1, reg.width() * kCell - 2,
           reg.height() * kCell - 2, {"none", "#3b5b92", 2, "", 1});
  for (const auto& [name, c] : cells) {
    const Point p = cell_centre(c);
    w.polygon({{p.x, p.y - 6}, {p.x + 6, p.y}, {p.x, p.y + 6}, {p.x - 6, p.y}}, {"#e0b000", "#7a5c00", 1, "", 1});
    w.text({p.x, p.y + 14}, name, {8, "#7a5c00", "middle", true, true});
  }
}

void draw_robot_disc(SvgWriter& w, Cell c, std::string_view name, const std::string& colour) {
  const Point p = cell_centre(c);
  w.circle(p, kCell * 0.32, {colour, "#000", 1, "", 1});
  w.text({p.x, p.y + 3}, name, {8, "#fff", "middle", true});
}

void draw_cell_marker(SvgWriter& w, Cell c, int depth, const std::string& colour, std::string_view label) {
  const Point p = cell_centre(c);
  const double half = kCell / 2 - 2 - 3 * depth;
  w.rect(p.x - half, p.y - half, 2 * half, 2 * half, {"none", colour, 2, "", 1});
  // Inside the bottom of the cell: below it would cover the tick label of the next row.
  w.text({p.x, p.y + kCell / 2 - 3 - 8 * depth}, label, {7, colour, "middle", true, true});
}

std::vector<std::size_t> arrivals(const std::vector<Cell>& path, std::int64_t t0, std::int64_t t1) {
  std::vector<std::size_t> out{static_cast<std::size_t>(t0)};
  for (auto k = static_cast<std::size_t>(t0) + 1; k <= static_cast<std::size_t>(t1); ++k)
    if (path[k] != path[k - 1]) out.push_back(k);
  return out;
}

std::vector<Point> path_points(const std::vector<Cell>& path, std::int64_t t0, std::int64_t t1) {
  std::vector<Point> pts;
  for (std::size_t k : arrivals(path, t0, t1)) pts.push_back(cell_centre(path[k]));
  return pts;
}

void draw_arrival_labels(SvgWriter& w, const std::vector<Cell>& path, std::int64_t t0, std::int64_t t1,
                         const std::string& colour) {
  std::map<Cell, std::vector<std::size_t>> by_cell;
  for (std::size_t k : arrivals(path, t0, t1)) by_cell[path[k]].push_back(k);
  for (const auto& [c, ticks] : by_cell) {
    // Past three visits the middle ones are elided so the label stays inside its cell.
    std::string label = std::to_string(ticks.front());
    if (ticks.size() > 3) label += ",…";
    for (std::size_t k = ticks.size() > 3 ? ticks.size() - 1 : 1; k < ticks.size(); ++k) label += "," + std::to_string(ticks[k]);
    const Point p = cell_centre(c);
    w.circle(p, 2.5, {colour, "", 0, "", 1});
    w.text({p.x - kCell / 2 + 2, p.y - kCell / 2 + 9}, label, {7.5, "#000", "start", false, true});
  }
  w.circle(cell_centre(path[static_cast<std::size_t>(t0)]), 6, {"none", colour, 2, "", 1});
}

double draw_legend(SvgWriter& w, double x, double y, std::string_view heading, const std::vector<LegendEntry>& entries) {
  w.text({x, y}, heading, {11, "#000", "start", true});
  for (const LegendEntry& e : entries) {
    y += 18;
    switch (e.symbol) {
      case LegendEntry::Symbol::Line: w.line({x, y - 3}, {x + 30, y - 3}, e.style); break;
      case LegendEntry::Symbol::Square: w.rect(x + 9, y - 9, 12, 12, e.style); break;
      case LegendEntry::Symbol::Disc: w.circle({x + 15, y - 3}, 6, e.style); break;
    }
    w.text({x + 36, y}, e.text, {10, "#000", "start", false});
  }
  return y + 18;
}

LogAxis LogAxis::covering(const std::vector<double>& values, double px_lo, double px_hi) {
  double lo = 0, hi = 0;
  for (double v : values) {
    if (!(v > 0) || !std::isfinite(v)) continue;
    lo = lo == 0 ? v : std::min(lo, v);
    hi = std::max(hi, v);
  }
  LogAxis a;
  a.px_lo = px_lo;
  a.px_hi = px_hi;
  if (lo == 0) return a;  // nothing to show: the decade [1, 10]
  a.lo = std::pow(10.0, std::floor(std::log10(lo) + 1e-9));
  a.hi = std::pow(10.0, std::ceil(std::log10(hi) - 1e-9));
  if (a.hi <= a.lo) a.hi = a.lo * 10;
  return a;
}

double LogAxis::at(double v) const {
  const double x = v > 0 ? std::clamp(v, lo, hi) : lo;
  return px_lo + (std::log10(x) - std::log10(lo)) / (std::log10(hi) - std::log10(lo)) * (px_hi - px_lo);
}

std::vector<double> LogAxis::decades() const {
  std::vector<double> out;
  const int n = static_cast<int>(std::lround(std::log10(hi) - std::log10(lo)));
  for (int k = 0; k <= n; ++k) out.push_back(lo * std::pow(10.0, k));
  return out;
}

}  // namespace mitl::cli
