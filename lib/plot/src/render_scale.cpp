// Axis scaling: a value to its place on an axis (linear, log), axis ranges from the data, ticks, heatmap cells.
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

namespace render_detail {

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

}  // namespace render_detail

}  // namespace cablelash::plot
