#pragma once
/// \file svg_writer.hpp
/// A minimal SVG 1.1 text builder for `mitl render`: shapes, text and groups appended in call
/// order, plus the grid-map layer every picture starts from. The output is a pure function of
/// the calls (numbers printed with at most two decimals in the C locale), so rendering the same
/// trace twice gives byte-identical files.
#include <cstdint>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mitl/model/grid.hpp"
#include "mitl/model/region.hpp"

namespace mitl::cli {

/// A point in SVG user units (pixels), y pointing down.
struct Point {
  double x = 0;
  double y = 0;
};

/// Paint of one shape. Empty strings leave the attribute out.
struct Style {
  std::string fill = "none";
  std::string stroke;
  double stroke_width = 1;
  std::string dash;   ///< stroke-dasharray, e.g. "6 4"; empty: solid
  double opacity = 1;  ///< applied to the whole shape
};

/// Text placement and look.
struct TextStyle {
  double size = 10;
  std::string fill = "#000";
  std::string anchor = "start";  ///< text-anchor: start, middle, end
  bool bold = false;
  bool halo = false;  ///< a white outline behind the glyphs, readable over paths and obstacles
};

/// `x` with at most two decimals and no trailing zeros ("12", "3.5", "-0.25").
std::string svg_num(double x);

/// `s` with & < > " ' replaced by entities, safe both as text content and inside attributes.
std::string xml_escape(std::string_view s);

/// Builds one SVG document. Usage: SvgWriter w(640, 480, "title"); w.rect(...); w.finish().
class SvgWriter {
 public:
  /// A width x height canvas with a white background; `title` becomes the <title> element.
  SvgWriter(double width, double height, std::string_view title);

  void rect(double x, double y, double w, double h, const Style& s);
  void line(Point a, Point b, const Style& s);
  void circle(Point c, double r, const Style& s);
  /// One <polyline>; `id` (when not empty) becomes its id attribute.
  void polyline(const std::vector<Point>& pts, const Style& s, std::string_view id = {});
  /// One <polygon> (closed outline).
  void polygon(const std::vector<Point>& pts, const Style& s);
  void text(Point at, std::string_view content, const TextStyle& t);
  /// Opens a <g> shifted by (dx, dy); every begin_group() needs a matching end_group().
  void begin_group(double dx, double dy);
  void end_group();

  /// The complete document: XML declaration, <svg ...>, the shapes, "</svg>\n".
  /// Precondition: every group is closed.
  [[nodiscard]] std::string finish() const;

 private:
  void shape_attrs(const Style& s);
  std::string body_;
  double width_;
  double height_;
  std::string title_;
  int open_groups_ = 0;
};

// Layout of a grid picture in pixels. Cells are large enough for a three-tick label in 7.5 px type.
inline constexpr double kCell = 30;
inline constexpr double kLeft = 34;  ///< room for the row numbers
inline constexpr double kTop = 52;   ///< room for the title and the column numbers
inline constexpr double kLegend = 210;  ///< width of a legend column right of the map

/// Colour of the i-th series (plots); ten distinct ones, then they repeat.
const std::string& robot_colour(std::size_t i);
/// Colour of the i-th robot (trace order) of a roster of n: the ten of robot_colour() while
/// n <= 10, else hues spread by the golden angle (hsl(i * 137.508, 65%, 42%)) as "#rrggbb".
/// `mitl render` and `mitl replay` (its page and legend) both colour robot i with it.
std::string robot_colour(std::size_t i, std::size_t n);
/// Centre of cell c on the canvas.
inline Point cell_centre(Cell c) { return {kLeft + (c.col + 0.5) * kCell, kTop + (c.row + 0.5) * kCell}; }
/// Canvas size of a map of g with its margins and a footer line.
inline double map_width(const Grid& g) { return kLeft + g.cols() * kCell + 12; }
inline double map_height(const Grid& g) { return kTop + g.rows() * kCell + 28; }

/// Title, region names (light watermarks), grid lines with row/column numbers, obstacles
/// (dark), region outlines, and named cells (diamonds with their names).
void draw_grid_map(SvgWriter& w, const Grid& g, const std::vector<Region>& regions,
                   const std::map<std::string, Cell>& cells, std::string_view title);
/// A robot as a disc of its colour with its name inside.
void draw_robot_disc(SvgWriter& w, Cell c, std::string_view name, const std::string& colour);
/// A hollow square in cell c, inset by `depth` steps so several can share a cell, with `label`
/// along the bottom of the cell (stacked upwards by `depth` too).
void draw_cell_marker(SvgWriter& w, Cell c, int depth, const std::string& colour, std::string_view label);

/// The indices k in [t0, t1] at which path[k] is a new cell (t0 always): the arrival ticks of a
/// dense path. Precondition: 0 <= t0 <= t1 < path.size().
std::vector<std::size_t> arrivals(const std::vector<Cell>& path, std::int64_t t0, std::int64_t t1);
/// Centres of the cells of path over [t0, t1] with consecutive repeats merged (a polyline).
std::vector<Point> path_points(const std::vector<Cell>& path, std::int64_t t0, std::int64_t t1);
/// A dot and a label in the top-left corner of each cell entered over [t0, t1], listing the
/// ticks it was entered at, and a ring around the cell at t0.
void draw_arrival_labels(SvgWriter& w, const std::vector<Cell>& path, std::int64_t t0, std::int64_t t1,
                         const std::string& colour);

/// One legend row: a symbol and its text.
struct LegendEntry {
  enum class Symbol { Line, Square, Disc } symbol = Symbol::Line;
  Style style;  ///< the line's stroke, the square's stroke or the disc's fill
  std::string text;
};
/// A heading at (x, y) and one row per entry below it, 18 px apart; returns the y below the last.
double draw_legend(SvgWriter& w, double x, double y, std::string_view heading, const std::vector<LegendEntry>& entries);

/// A logarithmic axis for plots: the values of [lo, hi] (whole decades, lo > 0) onto the pixels
/// [px_lo, px_hi] (either order: a y axis runs upwards), at equal distances per decade.
struct LogAxis {
  double lo = 1;
  double hi = 10;
  double px_lo = 0;
  double px_hi = 1;
  /// The smallest span of whole decades holding every positive finite value of `values` (one
  /// decade around 1 when there is none). Values <= 0 or not finite are ignored.
  static LogAxis covering(const std::vector<double>& values, double px_lo, double px_hi);
  /// The pixel of v, clamped into [lo, hi]; v <= 0 maps to lo.
  [[nodiscard]] double at(double v) const;
  /// lo, 10 lo, ..., hi: where the grid lines go.
  [[nodiscard]] std::vector<double> decades() const;
};

}  // namespace mitl::cli
