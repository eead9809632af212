#pragma once
// Internal to cablelash::plot: what the renderer's source files share (render_scale,
// _colour, _stroke, _legend, _layout, _encode .cpp): the palette of the frame, sizes for a
// dpi, data extents, and the Renderer that draws a Figure onto a Canvas.
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "cablelash/plot/figure.hpp"
#include "cablelash/plot/render.hpp"
#include "cablelash/plot/ticks.hpp"
#include "canvas.hpp"

namespace cablelash::plot::render_detail {

using detail::Canvas;
using detail::HAlign;
using detail::Pt;
using detail::TextStyle;
using detail::VAlign;

constexpr Colour kInk{30, 30, 30};
constexpr Colour kAxis{70, 70, 70};
constexpr Colour kGrid{228, 228, 228};
constexpr Colour kMissing{205, 205, 205};
constexpr Colour kWhite{255, 255, 255};

/// Sizes in pixels for the figure's dpi.
struct Metrics {
  double pt;  // px per point
  double title, panel_title, label, tick, legend, caption;
  double tick_len, gap, pad;
  explicit Metrics(double dpi)
      : pt(dpi / 72.0),
        title(13 * pt),
        panel_title(11 * pt),
        label(10 * pt),
        tick(9 * pt),
        legend(9 * pt),
        caption(9 * pt),
        tick_len(4 * pt),
        gap(3 * pt),
        pad(8 * pt) {}
};

/// The viridis colour for f in [0, 1], from OpenCV's own map (render_colour.cpp).
const std::array<Colour, 256>& viridis();
Colour colour_of(double f);

struct Extent {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  bool log = false;
  void add(double v) {
    if (!std::isfinite(v) || (log && !(v > 0.0))) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void add_all(const std::vector<double>& vs) {
    for (double v : vs) add(v);
  }
  [[nodiscard]] bool empty() const { return lo > hi; }
};

/// Cell edges for centres c (in the axis's space: log10 on a log axis) (render_scale.cpp).
std::vector<double> cell_edges(const std::vector<double>& c, bool log);
AxisScale resolve_axis(const Axis& axis, Extent data, bool bars_from_zero);
std::vector<Tick> ticks_for(const AxisScale& s, int target);
std::vector<Tick> category_ticks(const Axis& a);

// Strokes (render_stroke.cpp).
std::vector<double> dash_pattern(LineStyle style);
void stroke(Canvas& canvas, const std::vector<Pt>& path, Colour c, double width_px, LineStyle style, double unit);
inline constexpr double kFar = 1e5;  // [px] points further out are pulled in (fixed-point range)
Pt clamp_far(Pt p);
/// The drawable runs of a series in pixels: a break at every non-finite point, and
/// decimation (see render.hpp) so that 10^7 points cost O(n) + O(width).
std::vector<std::vector<Pt>> pixel_paths(const std::vector<double>& xs, const std::vector<double>& ys,
                                         const PanelLayout& L, bool secondary);

struct LegendEntry {
  enum Kind { line, patch, marker } kind = line;
  std::string label;
  Colour colour;
  LineStyle style = LineStyle::solid;
  double width_pt = 1.5;
  MarkerShape shape = MarkerShape::none;
  double opacity = 1.0;
};
std::vector<LegendEntry> legend_entries(const Panel& p);

/// Word-wraps `text` to `width` px (render_layout.cpp).
std::vector<std::string> wrap(const Canvas& canvas, const std::string& text, double size, double width);

/// Draws a Figure onto a Canvas: the panels laid out (render_layout.cpp), each panel's
/// axes, data, colour bar and legend (render_stroke, _colour, _legend .cpp).
class Renderer {
 public:
  Renderer(const Figure& f, Canvas& c) : fig_(f), canvas_(c), m_(f.dpi) {}

  std::vector<PanelLayout> draw();

 private:
  PanelLayout draw_panel(const Panel& p, const PixelRect& area);
  void draw_band(const Band& b, const PanelLayout& L);
  void draw_heatmap(const Heatmap& h, const PanelLayout& L);
  /// Each cell's text at its centre: white on the dark end of viridis, ink on the light end.
  void draw_cell_texts(const Heatmap& h, PanelLayout& L);
  void draw_colour_bar(const Heatmap& h, PanelLayout& L, const std::vector<Tick>& ticks, double gap, double width);
  /// `scale` shrinks the swatch with a legend scaled to fit its panel.
  void draw_legend_swatch(const LegendEntry& e, double x0, double x1, double mid, double scale = 1.0);
  /// A legend label cut into lines after its commas so that each line fits `width` px at
  /// `size` px ("identified B: m = 1.000 deg/deg," / "c_r = 1.916 deg, c_l = ..."); a part
  /// longer than `width` keeps a line of its own.
  [[nodiscard]] std::vector<std::string> wrap_label(const std::string& label, double size, double width) const;
  void draw_legend(const Panel& p, PanelLayout& L, const std::vector<Pt>& sample);

  const Figure& fig_;
  Canvas& canvas_;
  Metrics m_;
};

}  // namespace cablelash::plot::render_detail
