// Strokes: dash patterns, lines in pixels (clipped, far points pulled in), bands.
#include "cablelash/plot/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/plot/ticks.hpp"
#include "canvas.hpp"
#include "render_parts.hpp"

namespace cablelash::plot {

using namespace render_detail;

namespace render_detail {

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

}  // namespace render_detail

void Renderer::draw_band(const Band& b, const PanelLayout& L) {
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

}  // namespace cablelash::plot
