// The residuals figure and its histogram (figures.hpp).
#include "cablelash/plot/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "figure_parts.hpp"

namespace cablelash::plot {

using namespace figure_detail;

Histogram histogram(const std::vector<double>& values, std::size_t bins) {
  std::vector<double> v;
  v.reserve(values.size());
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  Histogram h;
  if (v.empty()) return h;
  std::sort(v.begin(), v.end());
  double lo = v.front(), hi = v.back();
  if (lo == hi) {
    lo -= 0.5;
    hi += 0.5;
  }
  if (bins == 0) {
    const double iqr = v[v.size() * 3 / 4] - v[v.size() / 4];
    const double width = 2.0 * iqr / std::cbrt(static_cast<double>(v.size()));
    bins = width > 0 ? static_cast<std::size_t>(std::ceil((hi - lo) / width)) : 10;
    bins = std::clamp<std::size_t>(bins, 10, 80);
  }
  h.edges.resize(bins + 1);
  for (std::size_t i = 0; i <= bins; ++i) h.edges[i] = lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(bins);
  h.counts.assign(bins, 0.0);
  for (double x : v) {
    auto k = static_cast<std::size_t>((x - lo) / (hi - lo) * static_cast<double>(bins));
    h.counts[std::min(k, bins - 1)] += 1.0;
  }
  return h;
}

Figure residuals_figure(const ResidualData& d) {
  if (d.t.size() != d.residual.size()) throw DataError("residuals figure: t and residual differ in length");
  Figure f;
  f.panels.reserve(8);  // panels are filled through references: no reallocation
  f.title = d.title;
  f.width_px = 1200;
  f.height_px = 480;
  Panel& pt = f.panels.emplace_back();
  pt.title = "over time";
  pt.x.label = "time [s]";
  pt.y.label = unit_label("residual", d.unit);
  pt.series.push_back({.x = d.t, .y = d.residual, .label = "", .colour = palette(5), .width_pt = 1.0});
  pt.lines.push_back({.vertical = false, .value = 0.0, .colour = grey(120), .style = LineStyle::solid, .width_pt = 0.8, .label = {}});
  pt.legend = LegendPlace::none;
  pt.place = std::array<double, 4>{0.0, 0.0, 0.62, 1.0};
  Panel& ph = f.panels.emplace_back();
  ph.title = "distribution";
  ph.x.label = unit_label("residual", d.unit);
  ph.y.label = "samples [-]";
  const Histogram h = histogram(d.residual);
  ph.bars.push_back({.edges = h.edges, .heights = h.counts, .label = "", .colour = palette(5)});
  ph.place = std::array<double, 4>{0.62, 0.0, 0.38, 1.0};
  ph.legend = LegendPlace::none;
  ph.x.padding = 0.02;
  return f;
}

}  // namespace cablelash::plot
