#pragma once
// What a figure shows, as plain values: panels of line series, bands, bars, markers,
// reference lines and heatmaps, with their axes. Nothing here draws; render.hpp turns a
// Figure into pixels (PNG) or SVG. The layer knows nothing of solvers or files.
//
//   Figure f;
//   Panel& p = f.panels.emplace_back();
//   p.title = "Tracking error"; p.x.label = "time [s]"; p.y.label = "error [deg]";
//   p.series.push_back({.x = t, .y = e, .label = "smooth", .colour = palette(1)});
//   out.add("error.png", encode_figure(f, "png"));
//
// Non-finite values (and values <= 0 on a log axis) leave gaps in lines.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace cablelash::plot {

/// 8-bit sRGB colour.
struct Colour {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Colour&, const Colour&) = default;
};

/// The Okabe–Ito colour-blind-safe palette, cycled: 0 black, 1 orange, 2 sky blue,
/// 3 bluish green, 4 vermillion, 5 blue, 6 reddish purple, 7 yellow.
[[nodiscard]] Colour palette(std::size_t index);

enum class LineStyle { solid, dashed, dotted, dash_dot, none };
enum class MarkerShape { none, dot, circle, square, diamond, triangle, cross, star };

/// A line (and/or markers) through points (x[i], y[i]).
struct Series {
  std::vector<double> x;
  std::vector<double> y;
  std::string label;                 //!< legend text; empty: not in the legend
  Colour colour = palette(0);
  LineStyle style = LineStyle::solid;
  double width_pt = 1.5;             //!< [pt] line width
  MarkerShape marker = MarkerShape::none;
  double marker_pt = 4.0;            //!< [pt] marker size
  bool secondary_y = false;          //!< plotted against the panel's right axis (y2)
};

/// A filled band between lo[i] and hi[i] over x[i] (±2σ, say), drawn translucent.
struct Band {
  std::vector<double> x, lo, hi;
  std::string label;
  Colour colour = palette(2);
  double opacity = 0.25;             //!< [-] 0..1
  bool secondary_y = false;
};

/// Bars on bins [edges[i], edges[i+1]) of height heights[i] (a histogram).
struct Bars {
  std::vector<double> edges;         //!< n + 1 increasing bin edges
  std::vector<double> heights;       //!< n
  std::string label;
  Colour colour = palette(5);
};

/// Highlighted points: the best setting, a refined one.
struct Markers {
  std::vector<double> x, y;
  std::vector<std::string> texts;    //!< optional annotation beside each point
  std::string label;
  MarkerShape shape = MarkerShape::circle;
  Colour colour = palette(4);
  double size_pt = 7.0;              //!< [pt]
};

/// A horizontal or vertical line across the plot (zero error, a direction change).
struct RefLine {
  bool vertical = false;
  double value = 0.0;
  Colour colour{120, 120, 120};
  LineStyle style = LineStyle::dashed;
  double width_pt = 1.0;
  std::string label;
};

/// A rectangle in data coordinates (the region a zoomed panel shows).
struct Region {
  double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  Colour colour{90, 90, 90};
};

/// A cell grid coloured through viridis, with a colour bar. Cells are centred on x[i],
/// y[j]; their edges lie half-way between centres (geometrically on a log axis).
/// Non-finite values are drawn grey (a failed run).
struct Heatmap {
  std::vector<double> x;             //!< nx increasing cell centres
  std::vector<double> y;             //!< ny increasing cell centres
  std::vector<double> values;        //!< ny * nx, row j = y[j]: values[j * nx + i]
  std::string colour_label;          //!< colour bar label with unit
  bool log_colour = false;           //!< colour on log10(value)
  std::optional<double> lo, hi;      //!< colour range; default: finite min / max
  std::vector<std::string> cell_texts;  //!< ny * nx texts written centred in the cells (may be empty)
};

/// One axis. lo/hi unset: from the data (padded by `padding` of the span).
struct Axis {
  std::string label;                 //!< with its unit: "time [s]"
  bool log = false;
  std::optional<double> lo, hi;
  double padding = 0.04;             //!< [-] fraction of the span added each side when automatic
  /// Non-empty: a categorical axis, one tick at 0, 1, ..., n - 1 labelled by each name (a
  /// matrix's rows or columns) in place of the numeric ticks.
  std::vector<std::string> categories;
};

/// automatic: the inside corner that covers the fewest drawn points; below: a row under
/// the x-axis label, covering nothing.
enum class LegendPlace { automatic, upper_right, upper_left, lower_right, lower_left, below, none };

/// One set of axes placed in the figure.
struct Panel {
  std::string title;
  Axis x{.label = "", .log = false, .lo = {}, .hi = {}, .padding = 0.0, .categories = {}};
  Axis y;
  Axis y2;                           //!< used when a series or band has secondary_y
  std::vector<Band> bands;
  std::vector<Bars> bars;
  std::vector<Series> series;
  std::vector<Markers> markers;
  std::vector<RefLine> lines;
  std::vector<Region> regions;
  std::optional<Heatmap> heatmap;
  LegendPlace legend = LegendPlace::automatic;
  bool grid = true;                  //!< light grid lines at the major ticks
  /// Where the panel sits, as fractions of the figure area below the title:
  /// {left, top, width, height}. Unset: panels are stacked in `Figure::columns` columns.
  std::optional<std::array<double, 4>> place;
  bool inset = false;                //!< drawn over earlier panels with a white background and frame
};

/// A whole figure.
struct Figure {
  std::string title;
  std::string caption;               //!< one line under the panels (baselines' values, say)
  std::vector<Panel> panels;
  int columns = 1;                   //!< grid columns for panels without `place`
  int width_px = 1000;
  int height_px = 600;
  double dpi = 100.0;                //!< scales text and lines: 1 pt = dpi / 72 px
  std::string font_dir = "/usr/share/fonts/truetype/dejavu";  //!< DejaVuSans.ttf there, else Hershey

  /// Throws DataError naming panel and series for mismatched lengths, sizes < 64 px,
  /// dpi outside [30, 1200], heatmaps whose value count is not nx * ny.
  void validate() const;
};

}  // namespace cablelash::plot
