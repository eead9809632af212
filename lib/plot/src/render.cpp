// Layout and drawing of a Figure onto a Canvas (raster or SVG).
#include "cablelash/plot/render.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/plot/ticks.hpp"
#include "canvas.hpp"

namespace cablelash::plot {

using detail::Canvas;
using detail::HAlign;
using detail::Pt;
using detail::TextStyle;
using detail::VAlign;

double AxisScale::fraction(double v) const noexcept {
  if (!std::isfinite(v)) return std::numeric_limits<double>::quiet_NaN();
  if (log) {
    if (!(v > 0.0)) return std::numeric_limits<double>::quiet_NaN();
    return (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo));
  }
  return (v - lo) / (hi - lo);
}

double PanelLayout::px(double x_value) const noexcept { return plot.x + x.fraction(x_value) * plot.w; }

double PanelLayout::py(double y_value, bool secondary) const noexcept {
  return plot.y + (1.0 - (secondary ? y2 : y).fraction(y_value)) * plot.h;
}

Colour Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}

namespace {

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

/// The viridis colour for f in [0, 1], from OpenCV's own map.
const std::array<Colour, 256>& viridis() {
  static const std::array<Colour, 256> lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::Mat coloured;
    cv::applyColorMap(ramp, coloured, cv::COLORMAP_VIRIDIS);
    std::array<Colour, 256> out{};
    for (int i = 0; i < 256; ++i) {
      const auto p = coloured.at<cv::Vec3b>(0, i);
      out[static_cast<std::size_t>(i)] = {p[2], p[1], p[0]};
    }
    return out;
  }();
  return lut;
}

Colour colour_of(double f) {
  if (!std::isfinite(f)) return kMissing;
  const double c = std::clamp(f, 0.0, 1.0);
  return viridis()[static_cast<std::size_t>(std::lround(c * 255.0))];
}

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

/// Cell edges for centres c (in the axis's space: log10 on a log axis).
std::vector<double> cell_edges(const std::vector<double>& c, bool log) {
  std::vector<double> s(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) s[i] = log ? std::log10(c[i]) : c[i];
  std::vector<double> e(c.size() + 1);
  if (c.size() == 1) {
    const double half = log ? 0.25 : (s[0] == 0.0 ? 0.5 : std::fabs(s[0]) * 0.1);
    e[0] = s[0] - half;
    e[1] = s[0] + half;
  } else {
    for (std::size_t i = 1; i < c.size(); ++i) e[i] = 0.5 * (s[i - 1] + s[i]);
    e[0] = s[0] - (e[1] - s[0]);
    e[c.size()] = s.back() + (s.back() - e[c.size() - 1]);
  }
  if (log)
    for (double& v : e) v = std::pow(10.0, v);
  return e;
}

AxisScale resolve_axis(const Axis& axis, Extent data, bool bars_from_zero) {
  AxisScale s;
  s.log = axis.log;
  const Range r = auto_range(data.empty() ? 1.0 : data.lo, data.empty() ? 0.0 : data.hi, axis.log, axis.padding);
  s.lo = axis.lo.value_or(r.lo);
  s.hi = axis.hi.value_or(r.hi);
  if (bars_from_zero && !axis.lo && !axis.log && !data.empty() && data.lo >= 0.0) s.lo = 0.0;
  if (s.log && !(s.lo > 0.0)) s.lo = s.hi > 0.0 ? s.hi / 10.0 : 1.0;
  if (!(s.hi > s.lo)) {
    const Range c = auto_range(s.lo, s.lo, s.log, 0.0);
    s.lo = c.lo;
    s.hi = c.hi;
  }
  return s;
}

std::vector<Tick> ticks_for(const AxisScale& s, int target) {
  return s.log ? log_ticks(s.lo, s.hi) : linear_ticks(s.lo, s.hi, target);
}

/// A categorical axis's ticks: one per name at 0, 1, ..., n - 1.
std::vector<Tick> category_ticks(const Axis& a) {
  std::vector<Tick> t;
  for (std::size_t i = 0; i < a.categories.size(); ++i) t.push_back({static_cast<double>(i), a.categories[i], true});
  return t;
}

/// Dash pattern (on, off, on, off ...) in units of the line width, or empty for solid.
std::vector<double> dash_pattern(LineStyle style) {
  switch (style) {
    case LineStyle::dashed: return {5.0, 3.0};
    case LineStyle::dotted: return {1.0, 2.0};
    case LineStyle::dash_dot: return {5.0, 2.5, 1.0, 2.5};
    default: return {};
  }
}

/// Strokes a path with a dash pattern (lengths scaled by `unit` px).
void stroke(Canvas& canvas, const std::vector<Pt>& path, Colour c, double width_px, LineStyle style, double unit) {
  if (style == LineStyle::none || path.size() < 2) return;
  const std::vector<double> pattern = dash_pattern(style);
  if (pattern.empty()) {
    canvas.polyline(path, c, width_px);
    return;
  }
  std::vector<double> scaled;
  for (double d : pattern) scaled.push_back(d * unit);
  if (canvas.dashed_polyline(path, c, width_px, scaled)) return;
  std::size_t k = 0;                 // current pattern element
  double left = pattern[0] * unit;   // length left in it
  std::vector<Pt> piece{path[0]};
  for (std::size_t i = 1; i < path.size(); ++i) {
    Pt a = path[i - 1];
    const Pt b = path[i];
    double seg = std::hypot(b.x - a.x, b.y - a.y);
    while (seg > left) {
      const double t = left / seg;
      const Pt mid{a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
      if (k % 2 == 0) {
        piece.push_back(mid);
        canvas.polyline(piece, c, width_px);
      }
      piece.assign(1, mid);
      seg -= left;
      a = mid;
      k = (k + 1) % pattern.size();
      left = pattern[k] * unit;
    }
    left -= seg;
    if (k % 2 == 0) piece.push_back(b);
    else piece.assign(1, b);
  }
  if (k % 2 == 0 && piece.size() >= 2) canvas.polyline(piece, c, width_px);
}

constexpr double kFar = 1e5;  // [px] points further out are pulled in (fixed-point range)

Pt clamp_far(Pt p) { return {std::clamp(p.x, -kFar, kFar), std::clamp(p.y, -kFar, kFar)}; }

/// The drawable runs of a series in pixels: a break at every non-finite point, and
/// decimation (see render.hpp) so that 10^7 points cost O(n) + O(width).
std::vector<std::vector<Pt>> pixel_paths(const std::vector<double>& xs, const std::vector<double>& ys,
                                         const PanelLayout& L, bool secondary) {
  std::vector<std::vector<Pt>> runs;
  const std::size_t n = xs.size();
  std::size_t i = 0;
  const double columns = std::max(1.0, L.plot.w);
  while (i < n) {
    // A run of drawable points [i, j).
    while (i < n && !(std::isfinite(L.px(xs[i])) && std::isfinite(L.py(ys[i], secondary)))) ++i;
    std::size_t j = i;
    bool increasing = true;
    while (j < n && std::isfinite(L.px(xs[j])) && std::isfinite(L.py(ys[j], secondary))) {
      if (j > i && xs[j] < xs[j - 1]) increasing = false;
      ++j;
    }
    if (j <= i) break;
    std::size_t i_visible = i, j_visible = j;
    std::vector<Pt> run;
    if (increasing) {
      // Only the part inside the x range (and one point beyond each end) can show.
      const auto first = std::lower_bound(xs.begin() + static_cast<std::ptrdiff_t>(i),
                                          xs.begin() + static_cast<std::ptrdiff_t>(j), L.x.lo);
      const auto last = std::upper_bound(first, xs.begin() + static_cast<std::ptrdiff_t>(j), L.x.hi);
      const auto a = static_cast<std::size_t>(first - xs.begin()), b = static_cast<std::size_t>(last - xs.begin());
      const std::size_t from = a > i ? a - 1 : i, to = b < j ? b + 1 : j;
      i_visible = from;
      j_visible = to;
    } else {
      i_visible = i;
      j_visible = j;
    }
    if (increasing && static_cast<double>(j_visible - i_visible) > 4.0 * columns) {
      // Per pixel column: the first point, the min and max on the column's centre line,
      // the last point (first and last at their own x, so the joins between columns stay
      // where the data has them).
      long column = std::numeric_limits<long>::min();
      Pt first{}, last{};
      double lo = 0, hi = 0;
      auto flush = [&] {
        if (column == std::numeric_limits<long>::min()) return;
        const double cx = static_cast<double>(column) + 0.5;
        run.push_back(clamp_far(first));
        run.push_back(clamp_far({cx, lo}));
        run.push_back(clamp_far({cx, hi}));
        run.push_back(clamp_far(last));
      };
      for (std::size_t k = i_visible; k < j_visible; ++k) {
        const Pt p{L.px(xs[k]), L.py(ys[k], secondary)};
        const long c = static_cast<long>(std::floor(p.x));
        if (c != column) {
          flush();
          column = c;
          first = last = p;
          lo = hi = p.y;
        } else {
          last = p;
          lo = std::min(lo, p.y);
          hi = std::max(hi, p.y);
        }
      }
      flush();
    } else {
      // Points closer than a quarter pixel to the last one kept add nothing visible.
      for (std::size_t k = i_visible; k < j_visible; ++k) {
        const Pt p = clamp_far({L.px(xs[k]), L.py(ys[k], secondary)});
        if (!run.empty() && k + 1 < j_visible && std::fabs(p.x - run.back().x) < 0.25 && std::fabs(p.y - run.back().y) < 0.25)
          continue;
        run.push_back(p);
      }
    }
    runs.push_back(std::move(run));
    i = j;
  }
  return runs;
}

struct LegendEntry {
  enum Kind { line, patch, marker } kind = line;
  std::string label;
  Colour colour;
  LineStyle style = LineStyle::solid;
  double width_pt = 1.5;
  MarkerShape shape = MarkerShape::none;
  double opacity = 1.0;
};

std::vector<LegendEntry> legend_entries(const Panel& p) {
  std::vector<LegendEntry> out;
  for (const Series& s : p.series)
    if (!s.label.empty()) out.push_back({LegendEntry::line, s.label, s.colour, s.style, s.width_pt, s.marker, 1.0});
  for (const Band& b : p.bands)
    if (!b.label.empty()) out.push_back({LegendEntry::patch, b.label, b.colour, LineStyle::solid, 0, MarkerShape::none, b.opacity});
  for (const Bars& b : p.bars)
    if (!b.label.empty()) out.push_back({LegendEntry::patch, b.label, b.colour, LineStyle::solid, 0, MarkerShape::none, 1.0});
  for (const Markers& m : p.markers)
    if (!m.label.empty()) out.push_back({LegendEntry::marker, m.label, m.colour, LineStyle::none, 1.5, m.shape, 1.0});
  for (const RefLine& r : p.lines)
    if (!r.label.empty()) out.push_back({LegendEntry::line, r.label, r.colour, r.style, r.width_pt, MarkerShape::none, 1.0});
  return out;
}

/// Word-wraps `text` to `width` px.
std::vector<std::string> wrap(const Canvas& canvas, const std::string& text, double size, double width) {
  std::vector<std::string> lines;
  std::string line, word;
  auto push_word = [&] {
    if (word.empty()) return;
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && canvas.text_width(candidate, size) > width) {
      lines.push_back(line);
      line = word;
    } else {
      line = candidate;
    }
    word.clear();
  };
  for (char ch : text) {
    if (ch == ' ') push_word();
    else word += ch;
  }
  push_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

class Renderer {
 public:
  Renderer(const Figure& f, Canvas& c) : fig_(f), canvas_(c), m_(f.dpi) {}

  std::vector<PanelLayout> draw() {
    const double W = fig_.width_px, H = fig_.height_px;
    double top = 0.0, bottom = H;
    if (!fig_.title.empty()) {
      canvas_.text(fig_.title, {W / 2, m_.pad * 0.8}, {m_.title, kInk, true, HAlign::centre, VAlign::top, false});
      top = m_.pad * 0.8 + m_.title * 1.35;
    }
    if (!fig_.caption.empty()) {
      const auto lines = wrap(canvas_, fig_.caption, m_.caption, W - 2 * m_.pad);
      const double line_h = m_.caption * 1.35;
      bottom = H - m_.pad * 0.6 - line_h * static_cast<double>(lines.size());
      for (std::size_t i = 0; i < lines.size(); ++i)
        canvas_.text(lines[i], {m_.pad, bottom + line_h * static_cast<double>(i) + m_.caption * 0.2},
                     {m_.caption, Colour{60, 60, 60}, false, HAlign::left, VAlign::top, false});
    }
    const PixelRect body{0, top, W, bottom - top};
    std::vector<PanelLayout> layouts;
    std::size_t grid_count = 0;
    for (const Panel& p : fig_.panels)
      if (!p.place) ++grid_count;
    const std::size_t cols = std::min<std::size_t>(static_cast<std::size_t>(fig_.columns), std::max<std::size_t>(grid_count, 1));
    const std::size_t rows = (grid_count + cols - 1) / std::max<std::size_t>(cols, 1);
    std::size_t grid_index = 0;
    for (const Panel& p : fig_.panels) {
      PixelRect area;
      if (p.place) {
        const auto& q = *p.place;
        area = {body.x + q[0] * body.w, body.y + q[1] * body.h, q[2] * body.w, q[3] * body.h};
      } else {
        const std::size_t r = grid_index / cols, c = grid_index % cols;
        ++grid_index;
        area = {body.x + body.w * static_cast<double>(c) / static_cast<double>(cols),
                body.y + body.h * static_cast<double>(r) / static_cast<double>(rows),
                body.w / static_cast<double>(cols), body.h / static_cast<double>(rows)};
      }
      layouts.push_back(draw_panel(p, area));
    }
    return layouts;
  }

 private:
  PanelLayout draw_panel(const Panel& p, const PixelRect& area) {
    PanelLayout L;
    // --- ranges
    Extent ex, ey, ey2;
    ex.log = p.x.log;
    ey.log = p.y.log;
    ey2.log = p.y2.log;
    bool has_bars = false;
    for (const Series& s : p.series) {
      (s.secondary_y ? ey2 : ey).add_all(s.y);
      for (std::size_t i = 0; i < s.x.size(); ++i)
        if (std::isfinite(s.y[i])) ex.add(s.x[i]);
      if (s.secondary_y) L.has_y2 = true;
    }
    for (const Band& b : p.bands) {
      ex.add_all(b.x);
      (b.secondary_y ? ey2 : ey).add_all(b.lo);
      (b.secondary_y ? ey2 : ey).add_all(b.hi);
      if (b.secondary_y) L.has_y2 = true;
    }
    for (const Bars& b : p.bars) {
      ex.add_all(b.edges);
      ey.add_all(b.heights);
      ey.add(0.0);
      has_bars = true;
    }
    for (const Markers& mk : p.markers) {
      ex.add_all(mk.x);
      ey.add_all(mk.y);
    }
    Axis xa = p.x, ya = p.y;
    if (p.heatmap) {
      for (double e : cell_edges(p.heatmap->x, p.x.log)) ex.add(e);
      for (double e : cell_edges(p.heatmap->y, p.y.log)) ey.add(e);
      xa.padding = 0.0;
      ya.padding = 0.0;
    }
    if (has_bars) ya.padding = std::max(ya.padding, 0.04);
    L.x = resolve_axis(xa, ex, false);
    L.y = resolve_axis(ya, ey, has_bars);
    if (L.has_y2) L.y2 = resolve_axis(p.y2, ey2, false);
    if (p.heatmap) {
      Extent ec;
      ec.log = p.heatmap->log_colour;
      ec.add_all(p.heatmap->values);
      Axis ca;
      ca.log = p.heatmap->log_colour;
      ca.padding = 0.0;
      ca.lo = p.heatmap->lo;
      ca.hi = p.heatmap->hi;
      L.colour = resolve_axis(ca, ec, false);
    }

    // --- margins (tick labels are measured for the actual ticks)
    const double est_h = area.h * 0.7, est_w = area.w * 0.75;
    const auto yt = !p.y.categories.empty() ? category_ticks(p.y)
                                            : ticks_for(L.y, std::max(2, static_cast<int>(est_h / (28 * m_.pt))));
    std::vector<Tick> y2t, ct;
    double yw = 0, y2w = 0, cw = 0;
    for (const Tick& t : yt) yw = std::max(yw, canvas_.text_width(t.label, m_.tick));
    if (L.has_y2) {
      y2t = ticks_for(L.y2, std::max(2, static_cast<int>(est_h / (28 * m_.pt))));
      for (const Tick& t : y2t) y2w = std::max(y2w, canvas_.text_width(t.label, m_.tick));
    }
    if (p.heatmap) {
      ct = ticks_for(L.colour, std::max(2, static_cast<int>(est_h / (28 * m_.pt))));
      for (const Tick& t : ct) cw = std::max(cw, canvas_.text_width(t.label, m_.tick));
    }
    const double left = m_.pad + (p.y.label.empty() ? 0 : m_.label * 1.35) + yw + m_.tick_len + m_.gap;
    const double bottom = m_.tick_len + m_.gap + m_.tick * 1.25 + (p.x.label.empty() ? 0 : m_.label * 1.4) + m_.pad * 0.6;
    const double top = p.title.empty() ? m_.pad : m_.panel_title * 1.7;
    const double legend_below = p.legend == LegendPlace::below && !legend_entries(p).empty() ? m_.legend * 2.2 : 0.0;
    double right = m_.pad * 1.5;
    if (L.has_y2) right = m_.pad + (p.y2.label.empty() ? 0 : m_.label * 1.35) + y2w + m_.tick_len + m_.gap;
    const double bar_w = 12 * m_.pt, bar_gap = 10 * m_.pt;
    if (p.heatmap)
      right = bar_gap + bar_w + m_.tick_len + m_.gap + cw + m_.gap +
              (p.heatmap->colour_label.empty() ? 0 : m_.label * 1.35) + m_.pad;
    L.plot.x = std::floor(area.x + left) + 0.5;
    L.plot.y = std::floor(area.y + top) + 0.5;
    L.plot.w = std::max(10.0, std::round(area.w - left - right));
    L.plot.h = std::max(10.0, std::round(area.h - top - bottom - legend_below));
    (void)est_w;

    if (p.inset) {
      canvas_.fill_rect({area.x, area.y, area.w, area.h}, kWhite);
      canvas_.stroke_rect({area.x + 0.5, area.y + 0.5, area.w - 1, area.h - 1}, Colour{150, 150, 150}, 1.0);
    }

    // x ticks: fewer until their labels do not touch.
    std::vector<Tick> xt = category_ticks(p.x);
    for (int target = std::max(2, static_cast<int>(L.plot.w / (60 * m_.pt))); target >= 1; --target) {
      xt = ticks_for(L.x, target);
      double prev_end = -1e9;
      bool fits = true;
      for (const Tick& t : xt) {
        if (t.label.empty()) continue;
        const double w = canvas_.text_width(t.label, m_.tick);
        const double c = L.px(t.value);
        if (c - w / 2 < prev_end + 2 * m_.gap) fits = false;
        prev_end = c + w / 2;
      }
      if (fits || L.x.log) break;
    }
    if (!p.x.categories.empty()) xt = category_ticks(p.x);

    const PixelRect& R = L.plot;
    // --- contents, clipped to the plot area
    canvas_.clip(R);
    if (p.heatmap) draw_heatmap(*p.heatmap, L);
    if (p.heatmap && !p.heatmap->cell_texts.empty()) draw_cell_texts(*p.heatmap, L);
    if (p.grid && !p.heatmap) {
      for (const Tick& t : xt)
        if (t.major) canvas_.polyline({{L.px(t.value), R.y}, {L.px(t.value), R.y + R.h}}, kGrid, 1.0);
      for (const Tick& t : yt)
        if (t.major) canvas_.polyline({{R.x, L.py(t.value)}, {R.x + R.w, L.py(t.value)}}, kGrid, 1.0);
    }
    for (const Band& b : p.bands) draw_band(b, L);
    for (const Bars& b : p.bars)
      for (std::size_t i = 0; i < b.heights.size(); ++i) {
        const double x0 = L.px(b.edges[i]), x1 = L.px(b.edges[i + 1]);
        const double y0 = L.py(std::max(L.y.lo, 0.0)), y1 = L.py(b.heights[i]);
        if (!std::isfinite(x0 + x1 + y0 + y1) || b.heights[i] == 0.0) continue;
        const PixelRect bar{x0, std::min(y0, y1), x1 - x0, std::fabs(y1 - y0)};
        canvas_.fill_rect(bar, b.colour);
        canvas_.stroke_rect(bar, kWhite, 1.0);
      }
    for (const RefLine& r : p.lines) {
      const std::vector<Pt> path = r.vertical ? std::vector<Pt>{{L.px(r.value), R.y}, {L.px(r.value), R.y + R.h}}
                                              : std::vector<Pt>{{R.x, L.py(r.value)}, {R.x + R.w, L.py(r.value)}};
      if (std::isfinite(path[0].x + path[0].y + path[1].x + path[1].y))
        stroke(canvas_, path, r.colour, r.width_pt * m_.pt, r.style, r.width_pt * m_.pt);
    }
    std::vector<Pt> sample;  // where data is drawn, for the legend's placement
    for (const Series& s : p.series) {
      const double w = s.width_pt * m_.pt;
      for (const auto& run : pixel_paths(s.x, s.y, L, s.secondary_y)) {
        stroke(canvas_, run, s.colour, w, s.style, std::max(w, m_.pt));
        if (s.marker != MarkerShape::none)
          for (const Pt& q : run) canvas_.marker(q, s.marker, s.marker_pt * m_.pt, s.colour, std::max(1.0, m_.pt));
        const std::size_t step = std::max<std::size_t>(1, run.size() / 400);
        for (std::size_t k = 0; k < run.size(); k += step) sample.push_back(run[k]);
      }
    }
    for (const Region& g : p.regions) {
      const double x0 = L.px(g.x0), x1 = L.px(g.x1), y0 = L.py(g.y0), y1 = L.py(g.y1);
      stroke(canvas_, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}}, g.colour, m_.pt, LineStyle::dashed, m_.pt);
    }
    for (const Markers& mk : p.markers)
      for (std::size_t i = 0; i < mk.x.size(); ++i) {
        const Pt q{L.px(mk.x[i]), L.py(mk.y[i])};
        if (!std::isfinite(q.x + q.y)) continue;
        const double size = mk.size_pt * m_.pt;
        canvas_.marker(q, MarkerShape::dot, size + 3 * m_.pt, kWhite, 1.0);  // halo on busy backgrounds
        canvas_.marker(q, mk.shape, size, mk.colour, 1.6 * m_.pt);
        sample.push_back(q);
      }
    canvas_.unclip();
    // Marker annotations may leave the plot area a little.
    for (const Markers& mk : p.markers)
      if (!mk.texts.empty())
        for (std::size_t i = 0; i < mk.x.size(); ++i) {
          const Pt q{L.px(mk.x[i]), L.py(mk.y[i])};
          if (!std::isfinite(q.x + q.y) || mk.texts[i].empty()) continue;
          const double off = mk.size_pt * m_.pt * 0.8;
          const bool flip = q.x + canvas_.text_width(mk.texts[i], m_.tick) + off > R.x + R.w;
          canvas_.text(mk.texts[i], {flip ? q.x - off : q.x + off, q.y - off},
                       {m_.tick, mk.colour == kWhite ? kInk : kInk, true, flip ? HAlign::right : HAlign::left,
                        VAlign::bottom, false});
        }

    // --- frame, ticks, labels
    canvas_.stroke_rect(R, kAxis, 1.0);
    auto tick_text = [&](const std::string& s, Pt at, HAlign h, VAlign v) {
      const PixelRect box = canvas_.text(s, at, {m_.tick, kInk, false, h, v, false});
      L.tick_labels.push_back(box);
      L.tick_texts.push_back(s);
    };
    for (const Tick& t : xt) {
      const double x = L.px(t.value);
      const double len = t.major ? m_.tick_len : m_.tick_len * 0.6;
      canvas_.polyline({{x, R.y + R.h}, {x, R.y + R.h + len}}, kAxis, 1.0);
      if (!t.label.empty()) tick_text(t.label, {x, R.y + R.h + m_.tick_len + m_.gap}, HAlign::centre, VAlign::top);
    }
    for (const Tick& t : yt) {
      const double y = L.py(t.value);
      const double len = t.major ? m_.tick_len : m_.tick_len * 0.6;
      canvas_.polyline({{R.x - len, y}, {R.x, y}}, kAxis, 1.0);
      if (!t.label.empty()) tick_text(t.label, {R.x - m_.tick_len - m_.gap, y}, HAlign::right, VAlign::middle);
    }
    for (const Tick& t : y2t) {
      const double y = L.py(t.value, true);
      const double len = t.major ? m_.tick_len : m_.tick_len * 0.6;
      canvas_.polyline({{R.x + R.w, y}, {R.x + R.w + len, y}}, kAxis, 1.0);
      if (!t.label.empty()) tick_text(t.label, {R.x + R.w + m_.tick_len + m_.gap, y}, HAlign::left, VAlign::middle);
    }
    if (!p.x.label.empty())
      canvas_.text(p.x.label, {R.x + R.w / 2, R.y + R.h + m_.tick_len + m_.gap + m_.tick * 1.25 + m_.gap},
                   {m_.label, kInk, false, HAlign::centre, VAlign::top, false});
    if (!p.y.label.empty())
      canvas_.text(p.y.label, {area.x + m_.pad, R.y + R.h / 2}, {m_.label, kInk, false, HAlign::left, VAlign::middle, true});
    if (L.has_y2 && !p.y2.label.empty())
      canvas_.text(p.y2.label, {R.x + R.w + m_.tick_len + m_.gap + y2w + m_.gap * 1.5, R.y + R.h / 2},
                   {m_.label, kInk, false, HAlign::left, VAlign::middle, true});
    if (!p.title.empty())
      canvas_.text(p.title, {R.x + R.w / 2, area.y + m_.panel_title * 0.35},
                   {m_.panel_title, kInk, true, HAlign::centre, VAlign::top, false});
    if (p.heatmap) draw_colour_bar(*p.heatmap, L, ct, bar_gap, bar_w);
    draw_legend(p, L, sample);
    return L;
  }

  void draw_band(const Band& b, const PanelLayout& L) {
    // One polygon per finite run: lo forwards, hi backwards.
    std::size_t i = 0;
    const std::size_t n = b.x.size();
    auto ok = [&](std::size_t k) {
      return std::isfinite(L.px(b.x[k]) + L.py(b.lo[k], b.secondary_y) + L.py(b.hi[k], b.secondary_y));
    };
    while (i < n) {
      while (i < n && !ok(i)) ++i;
      std::size_t j = i;
      while (j < n && ok(j)) ++j;
      if (j - i >= 2) {
        const std::size_t step = std::max<std::size_t>(1, (j - i) / static_cast<std::size_t>(std::max(2.0, L.plot.w * 2)));
        std::vector<Pt> poly;
        for (std::size_t k = i; k < j; k += step) poly.push_back(clamp_far({L.px(b.x[k]), L.py(b.lo[k], b.secondary_y)}));
        poly.push_back(clamp_far({L.px(b.x[j - 1]), L.py(b.lo[j - 1], b.secondary_y)}));
        poly.push_back(clamp_far({L.px(b.x[j - 1]), L.py(b.hi[j - 1], b.secondary_y)}));
        for (std::size_t k = j; k-- > i;)
          if ((j - 1 - k) % step == 0 || k == i) poly.push_back(clamp_far({L.px(b.x[k]), L.py(b.hi[k], b.secondary_y)}));
        canvas_.fill_polygon(poly, b.colour, b.opacity);
      }
      i = j;
    }
  }

  void draw_heatmap(const Heatmap& h, const PanelLayout& L) {
    const auto ex = cell_edges(h.x, L.x.log), ey = cell_edges(h.y, L.y.log);
    const std::size_t nx = h.x.size();
    for (std::size_t j = 0; j < h.y.size(); ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const double x0 = L.px(ex[i]), x1 = L.px(ex[i + 1]);
        const double y0 = L.py(ey[j + 1]), y1 = L.py(ey[j]);
        canvas_.fill_rect({x0, y0, x1 - x0, y1 - y0}, colour_of(L.colour.fraction(h.values[j * nx + i])));
      }
  }

  /// Each cell's text at its centre: white on the dark end of viridis, ink on the light end.
  void draw_cell_texts(const Heatmap& h, PanelLayout& L) {
    const auto ex = cell_edges(h.x, L.x.log), ey = cell_edges(h.y, L.y.log);
    const std::size_t nx = h.x.size();
    for (std::size_t j = 0; j < h.y.size(); ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::string& text = h.cell_texts[j * nx + i];
        if (text.empty()) continue;
        const double f = L.colour.fraction(h.values[j * nx + i]);
        const Colour c = std::isfinite(f) && f < 0.55 ? kWhite : kInk;
        const Pt at{0.5 * (L.px(ex[i]) + L.px(ex[i + 1])), 0.5 * (L.py(ey[j]) + L.py(ey[j + 1]))};
        canvas_.text(text, at, {m_.tick, c, false, HAlign::centre, VAlign::middle, false});
        L.cell_texts.push_back(text);
      }
  }

  void draw_colour_bar(const Heatmap& h, PanelLayout& L, const std::vector<Tick>& ticks, double gap, double width) {
    const PixelRect& R = L.plot;
    L.colour_bar = {std::floor(R.x + R.w + gap) + 0.5, R.y, std::round(width), R.h};
    const PixelRect& B = L.colour_bar;
    const int strips = std::max(2, static_cast<int>(B.h));
    for (int k = 0; k < strips; ++k) {
      const double f0 = static_cast<double>(k) / strips, f1 = static_cast<double>(k + 1) / strips;
      canvas_.fill_rect({B.x, B.y + B.h * (1 - f1), B.w, B.h * (f1 - f0) + 0.5}, colour_of(0.5 * (f0 + f1)));
    }
    canvas_.stroke_rect(B, kAxis, 1.0);
    for (const Tick& t : ticks) {
      const double y = B.y + (1 - L.colour.fraction(t.value)) * B.h;
      const double len = t.major ? m_.tick_len : m_.tick_len * 0.6;
      canvas_.polyline({{B.x + B.w, y}, {B.x + B.w + len, y}}, kAxis, 1.0);
      if (t.label.empty()) continue;
      const PixelRect box = canvas_.text(t.label, {B.x + B.w + m_.tick_len + m_.gap, y},
                                         {m_.tick, kInk, false, HAlign::left, VAlign::middle, false});
      L.tick_labels.push_back(box);
      L.tick_texts.push_back(t.label);
    }
    double cw = 0;
    for (const Tick& t : ticks) cw = std::max(cw, canvas_.text_width(t.label, m_.tick));
    if (!h.colour_label.empty())
      canvas_.text(h.colour_label, {B.x + B.w + m_.tick_len + m_.gap + cw + m_.gap * 1.5, B.y + B.h / 2},
                   {m_.label, kInk, false, HAlign::left, VAlign::middle, true});
  }

  /// `scale` shrinks the swatch with a legend scaled to fit its panel.
  void draw_legend_swatch(const LegendEntry& e, double x0, double x1, double mid, double scale = 1.0) {
    const double pt = m_.pt * scale, size = m_.legend * scale;
    if (e.kind == LegendEntry::line) {
      const double wpx = e.width_pt * pt;
      stroke(canvas_, {{x0, mid}, {x1, mid}}, e.colour, wpx, e.style, std::max(wpx, pt));
      if (e.shape != MarkerShape::none) canvas_.marker({(x0 + x1) / 2, mid}, e.shape, 5 * pt, e.colour, pt);
    } else if (e.kind == LegendEntry::patch) {
      canvas_.fill_rect({x0, mid - size * 0.35, x1 - x0, size * 0.7}, e.colour, std::min(1.0, e.opacity * 2));
    } else {
      canvas_.marker({(x0 + x1) / 2, mid}, e.shape, 7 * pt, e.colour, 1.6 * pt);
    }
  }

  /// A legend label cut into lines after its commas so that each line fits `width` px at
  /// `size` px ("identified B: m = 1.000 deg/deg," / "c_r = 1.916 deg, c_l = ..."); a part
  /// longer than `width` keeps a line of its own.
  [[nodiscard]] std::vector<std::string> wrap_label(const std::string& label, double size, double width) const {
    std::vector<std::string> lines;
    std::string line;
    for (std::size_t start = 0; start < label.size();) {
      const std::size_t comma = label.find(", ", start);
      const std::string part = label.substr(start, comma == std::string::npos ? std::string::npos : comma + 1 - start);
      start = comma == std::string::npos ? label.size() : comma + 2;
      const std::string joined = line.empty() ? part : line + " " + part;
      if (!line.empty() && canvas_.text_width(joined, size) > width) {
        lines.push_back(line);
        line = part;
      } else {
        line = joined;
      }
    }
    if (!line.empty() || lines.empty()) lines.push_back(line);
    return lines;
  }

  void draw_legend(const Panel& p, PanelLayout& L, const std::vector<Pt>& sample) {
    const auto entries = legend_entries(p);
    if (entries.empty() || p.legend == LegendPlace::none) return;
    const PixelRect& R = L.plot;
    const double margin = 6 * m_.pt;
    if (p.legend == LegendPlace::below) {
      // One row under the x-axis label, centred on the plot; scaled down to the plot's
      // width where its labels are wider (a high dpi in few pixels).
      auto row_width = [&](double scale) {
        double w = 0;
        for (const auto& e : entries)
          w += (22 * m_.pt + 5 * m_.pt + 3 * 5 * m_.pt) * scale + canvas_.text_width(e.label, m_.legend * scale);
        return w;
      };
      double scale = 1.0;
      for (int i = 0; i < 4 && row_width(scale) > R.w; ++i) scale *= R.w / row_width(scale) * 0.999;
      const double size = m_.legend * scale, swatch = 22 * m_.pt * scale, inner = 5 * m_.pt * scale;
      const double row_w = row_width(scale);
      const double y = R.y + R.h + m_.tick_len + m_.gap + m_.tick * 1.25 + (p.x.label.empty() ? 0 : m_.label * 1.4) + m_.gap;
      double x = R.x + std::max(0.0, (R.w - row_w) / 2);
      L.legend = {x, y, row_w, size * 1.4};
      for (const auto& e : entries) {
        draw_legend_swatch(e, x, x + swatch, y + size * 0.7, scale);
        canvas_.text(e.label, {x + swatch + inner, y + size * 0.7}, {size, kInk, false, HAlign::left, VAlign::middle, false});
        x += swatch + inner + canvas_.text_width(e.label, size) + 3 * inner;
      }
      return;
    }
    // A box in a corner of the plot: labels wrapped after their commas to the plot's
    // width, then the whole box scaled down where it is still wider or taller than the
    // plot, so that it stays inside the frame at any dpi and size.
    const double avail_w = std::max(1.0, R.w - 2 * margin), avail_h = std::max(1.0, R.h - 2 * margin);
    std::vector<std::vector<std::string>> lines;
    lines.reserve(entries.size());
    for (const auto& e : entries) lines.push_back(wrap_label(e.label, m_.legend, avail_w - 3 * 5 * m_.pt - 22 * m_.pt));
    auto box_size = [&](double scale) {
      const double size = m_.legend * scale, inner = 5 * m_.pt * scale;
      double text_w = 0, h = inner * 2;
      for (std::size_t k = 0; k < lines.size(); ++k) {
        for (const std::string& l : lines[k]) text_w = std::max(text_w, canvas_.text_width(l, size));
        h += size + size * 1.2 * static_cast<double>(lines[k].size() - 1) + (k + 1 < lines.size() ? size * 0.45 : 0.0);
      }
      return std::pair<double, double>{inner * 3 + 22 * m_.pt * scale + text_w, h};
    };
    double scale = 1.0;
    for (int i = 0; i < 4; ++i) {
      const auto [bw, bh] = box_size(scale);
      if (bw <= avail_w && bh <= avail_h) break;
      scale *= std::min(avail_w / bw, avail_h / bh) * 0.999;
    }
    const auto [w, h] = box_size(scale);
    const double size = m_.legend * scale, swatch = 22 * m_.pt * scale, inner = 5 * m_.pt * scale;
    const std::array<PixelRect, 4> corners = {{{R.x + R.w - w - margin, R.y + margin, w, h},
                                               {R.x + margin, R.y + margin, w, h},
                                               {R.x + R.w - w - margin, R.y + R.h - h - margin, w, h},
                                               {R.x + margin, R.y + R.h - h - margin, w, h}}};
    std::size_t choice = 0;
    switch (p.legend) {
      case LegendPlace::upper_left: choice = 1; break;
      case LegendPlace::lower_right: choice = 2; break;
      case LegendPlace::lower_left: choice = 3; break;
      case LegendPlace::automatic: {
        std::size_t best = std::numeric_limits<std::size_t>::max();
        for (std::size_t c = 0; c < corners.size(); ++c) {
          std::size_t hits = 0;
          for (const Pt& q : sample) hits += corners[c].contains(q.x, q.y) ? 1 : 0;
          if (hits < best) {
            best = hits;
            choice = c;
          }
        }
        break;
      }
      default: break;
    }
    const PixelRect box = corners[choice];
    L.legend = box;
    canvas_.fill_rect(box, kWhite, 0.9);
    canvas_.stroke_rect({std::floor(box.x) + 0.5, std::floor(box.y) + 0.5, std::round(box.w), std::round(box.h)},
                        Colour{190, 190, 190}, 1.0);
    double top = box.y + inner;
    for (std::size_t k = 0; k < entries.size(); ++k) {
      const double mid = top + size * 0.5;
      const double x0 = box.x + inner, x1 = x0 + swatch;
      draw_legend_swatch(entries[k], x0, x1, mid, scale);
      for (std::size_t i = 0; i < lines[k].size(); ++i)
        canvas_.text(lines[k][i], {x1 + inner, mid + size * 1.2 * static_cast<double>(i)},
                     {size, kInk, false, HAlign::left, VAlign::middle, false});
      top += size + size * 1.2 * static_cast<double>(lines[k].size() - 1) + size * 0.45;
    }
  }

  const Figure& fig_;
  Canvas& canvas_;
  Metrics m_;
};

}  // namespace

Image render(const Figure& figure) {
  figure.validate();
  auto fonts = detail::Fonts::load(figure.font_dir);
  detail::RasterCanvas canvas(figure.width_px, figure.height_px, fonts);
  Image out;
  out.panels = Renderer(figure, canvas).draw();
  out.width = figure.width_px;
  out.height = figure.height_px;
  out.freetype = fonts->freetype();
  cv::Mat rgb;
  cv::cvtColor(canvas.image(), rgb, cv::COLOR_BGR2RGB);
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return out;
}

std::string render_svg(const Figure& figure) {
  figure.validate();
  auto fonts = detail::Fonts::load(figure.font_dir);
  detail::SvgCanvas canvas(figure.width_px, figure.height_px, fonts);
  Renderer(figure, canvas).draw();
  return canvas.document();
}

std::string figure_format_for(const std::string& path, const std::string& flag) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".png" || ext == ".svg") return ext.substr(1);
  if (path == "-" || path.rfind("/dev/", 0) == 0)
    throw UsageError(flag + " " + quote_for_message(path, 200) +
                     ": the format comes from the file name's ending (.png or .svg); give a file name");
  throw UsageError(flag + " " + quote_for_message(path, 200) + ": cablelash draws PNG (.png) and SVG (.svg), not " +
                   (ext.empty() ? std::string("a file without an ending") : quote_for_message(ext, 20)));
}

std::string encode_figure(const Figure& figure, const std::string& format) {
  if (format == "svg") return render_svg(figure);
  const auto png = encode_png(render(figure));
  return std::string(reinterpret_cast<const char*>(png.data()), png.size());
}

}  // namespace cablelash::plot
