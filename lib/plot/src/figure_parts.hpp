#pragma once
// Internal to cablelash::plot: the preamble every figure builder shares (figures_*.cpp):
// legend numbers, a grey, the y ranges a figure shows, axis labels with units.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cablelash/core/format.hpp"
#include "cablelash/plot/figure.hpp"

namespace cablelash::plot::figure_detail {

/// `x` to 4 significant digits, trailing zeros kept ("1.000", "-1.916", "0.04210"): a
/// parameter's value in a legend, its precision visible.
inline std::string legend_number(double x) {
  if (!std::isfinite(x)) return message_number(x);
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%#.4g", x);
  return std::string(buf, static_cast<std::size_t>(n > 0 ? n : 0));
}

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

inline Colour grey(std::uint8_t v) { return {v, v, v}; }

/// Finite min and max of v[i] for x[i] in [x0, x1].
inline std::pair<double, double> range_in(const std::vector<double>& x, const std::vector<double>& v, double x0, double x1) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < x.size() && i < v.size(); ++i)
    if (x[i] >= x0 && x[i] <= x1 && std::isfinite(v[i])) {
      lo = std::min(lo, v[i]);
      hi = std::max(hi, v[i]);
    }
  return {lo, hi};
}

/// A y range that a start-up transient does not squash: when the whole range is more
/// than 5 times the 1st–99th percentile span, the percentiles (padded) are shown.
inline void robust_y(Axis& axis, std::vector<double> values) {
  values.erase(std::remove_if(values.begin(), values.end(), [](double v) { return !std::isfinite(v); }), values.end());
  if (values.size() < 20) return;
  std::sort(values.begin(), values.end());
  const double p1 = values[values.size() / 100], p99 = values[values.size() - 1 - values.size() / 100];
  const double span = p99 - p1, full = values.back() - values.front();
  if (!(full > 5.0 * span)) return;
  const double pad = span > 0 ? 0.15 * span : std::max(0.1 * std::fabs(p1), 1e-9);
  axis.lo = p1 - pad;
  axis.hi = p99 + pad;
}

/// The finite range of `values`, padded by 8 % (at least 1e-9) each side.
inline void fit_y(Axis& axis, const std::vector<double>& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (!(lo <= hi)) return;
  const double pad = std::max(0.08 * (hi - lo), std::max(1e-9, 0.01 * std::fabs(hi)));
  axis.lo = lo - pad;
  axis.hi = hi + pad;
}

inline std::string unit_label(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

}  // namespace cablelash::plot::figure_detail
