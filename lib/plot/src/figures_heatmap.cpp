// The heatmap figures: the sweep over zeta and omega, the cross-validation matrix (figures.hpp).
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

bool log_colour_for(const std::vector<double>& values, const std::string& colour_scale) {
  if (colour_scale == "log") return true;
  if (colour_scale == "lin") return false;
  if (colour_scale != "auto") throw UsageError("colour scale: auto, lin or log, got \"" + colour_scale + "\"");
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (double v : values)
    if (std::isfinite(v) && v > 0.0) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  return hi > 0.0 && hi > 100.0 * lo;
}

Figure sweep_heatmap_figure(const SweepGridData& d) {
  const std::size_t nx = d.omega.size(), ny = d.zeta.size();
  if (d.max_error.size() != nx * ny || d.rms_error.size() != nx * ny)
    throw DataError("sweep heatmap: " + std::to_string(nx * ny) + " cells (" + std::to_string(ny) + " ζ × " +
                    std::to_string(nx) + " ω) but " + std::to_string(d.max_error.size()) + " maximum and " +
                    std::to_string(d.rms_error.size()) + " RMS values");
  if (!d.saturated.empty() && d.saturated.size() != nx * ny)
    throw DataError("sweep heatmap: saturation flags for " + std::to_string(d.saturated.size()) + " cells, grid has " +
                    std::to_string(nx * ny));
  if (!d.best_lambda.empty() && d.best_lambda.size() != nx * ny)
    throw DataError("sweep heatmap: best λ for " + std::to_string(d.best_lambda.size()) + " cells, grid has " +
                    std::to_string(nx * ny));
  Figure f;
  f.panels.reserve(8);  // panels are filled through references: no reallocation
  f.title = d.title;
  f.caption = d.caption;
  const int maps = d.best_lambda.empty() ? 2 : 3;
  f.width_px = maps == 2 ? 1300 : 1900;
  f.height_px = 560;
  f.columns = maps;
  // The actuator-limit boundary: cell edges between saturated and unsaturated cells.
  // White under black dashes: visible on every viridis colour and in the legend.
  Series boundary{.x = {}, .y = {}, .label = "", .colour = {255, 255, 255}, .style = LineStyle::solid,
                  .width_pt = 3.0};
  if (!d.saturated.empty()) {
    auto edge = [](const std::vector<double>& c, std::size_t i, bool log) {  // between c[i-1] and c[i]
      return log ? std::sqrt(c[i - 1] * c[i]) : 0.5 * (c[i - 1] + c[i]);
    };
    auto outer = [](const std::vector<double>& c, bool hi_side, bool log) {
      if (c.size() == 1) return log ? c[0] * (hi_side ? 1.78 : 0.56) : c[0] + (hi_side ? 0.5 : -0.5);
      const std::size_t a = hi_side ? c.size() - 1 : 0, b = hi_side ? c.size() - 2 : 1;
      return log ? c[a] * std::sqrt(c[a] / c[b]) : c[a] + 0.5 * (c[a] - c[b]);
    };
    auto x_lo = [&](std::size_t i) { return i == 0 ? outer(d.omega, false, d.log_omega) : edge(d.omega, i, d.log_omega); };
    auto x_hi = [&](std::size_t i) { return i + 1 == nx ? outer(d.omega, true, d.log_omega) : edge(d.omega, i + 1, d.log_omega); };
    auto y_lo = [&](std::size_t j) { return j == 0 ? outer(d.zeta, false, d.log_zeta) : edge(d.zeta, j, d.log_zeta); };
    auto y_hi = [&](std::size_t j) { return j + 1 == ny ? outer(d.zeta, true, d.log_zeta) : edge(d.zeta, j + 1, d.log_zeta); };
    auto segment = [&](double x0, double y0, double x1, double y1) {
      boundary.x.insert(boundary.x.end(), {x0, x1, kNaN});
      boundary.y.insert(boundary.y.end(), {y0, y1, kNaN});
    };
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const bool s = d.saturated[j * nx + i] != 0;
        if (i + 1 < nx && s != (d.saturated[j * nx + i + 1] != 0)) segment(x_hi(i), y_lo(j), x_hi(i), y_hi(j));
        if (j + 1 < ny && s != (d.saturated[(j + 1) * nx + i] != 0)) segment(x_lo(i), y_hi(j), x_hi(i), y_hi(j));
      }
  }
  for (int which = 0; which < maps; ++which) {
    Panel& p = f.panels.emplace_back();
    p.title = which == 0 ? "maximum |error|" : which == 1 ? "RMS error" : "best forgetting factor λ";
    p.x.label = "ω [rad/s]";
    p.y.label = "ζ [-]";
    p.x.log = d.log_omega;
    p.y.log = d.log_zeta;
    Heatmap h{.x = d.omega, .y = d.zeta, .values = which == 0 ? d.max_error : which == 1 ? d.rms_error : d.best_lambda,
              .colour_label = which == 2 ? "λ [-] (smallest max |error|)"
                                         : unit_label(which == 0 ? "max |u_d − u|" : "RMS u_d − u", d.unit),
              .log_colour = which < 2 && log_colour_for(which == 0 ? d.max_error : d.rms_error, d.colour_scale),
              .lo = {}, .hi = {}, .cell_texts = {}};
    if (h.log_colour) h.colour_label += " (log scale)";
    p.heatmap = std::move(h);
    if (!boundary.x.empty()) {
      p.series.push_back(boundary);
      Series dashes = boundary;
      dashes.colour = palette(0);
      dashes.style = LineStyle::dashed;
      dashes.width_pt = 1.4;
      dashes.label = "actuator limit (torque)";
      p.series.push_back(std::move(dashes));
    }
    auto mark = [&](const std::optional<SweepPointMark>& q, const std::string& label, MarkerShape shape, Colour c) {
      if (!q) return;
      p.markers.push_back({.x = {q->omega}, .y = {q->zeta}, .texts = {}, .label = label, .shape = shape, .colour = c,
                           .size_pt = 9.0});
    };
    mark(d.best, "best on the grid", MarkerShape::circle, palette(4));
    mark(d.refined, "refined", MarkerShape::star, palette(1));
    mark(d.paper, "paper (ζ 1, ω 50)", MarkerShape::square, palette(6));
    p.legend = LegendPlace::automatic;
  }
  return f;
}
Figure cross_validation_figure(const CrossMatrixData& d) {
  const std::size_t rows = d.fitted_on.size(), cols = d.scored_on.size();
  if (rows == 0 || cols == 0 || d.rms.size() != rows * cols)
    throw DataError("cross-validation figure: " + std::to_string(rows) + " fitted-on rows × " + std::to_string(cols) +
                    " scored-on columns but " + std::to_string(d.rms.size()) + " rms values");
  Figure f;
  f.panels.reserve(2);
  f.title = d.title;
  f.caption = d.caption;
  // Wide enough for the names under the columns, square-ish cells.
  f.width_px = static_cast<int>(std::clamp<std::size_t>(260 + 110 * cols, 640, 1800));
  f.height_px = static_cast<int>(std::clamp<std::size_t>(200 + 70 * rows, 440, 1400));
  Panel& p = f.panels.emplace_back();
  p.x.label = "scored on (log)";
  p.y.label = "fitted on (log)";
  p.x.categories = d.scored_on;
  p.y.categories.assign(d.fitted_on.rbegin(), d.fitted_on.rend());  // the first row on top
  p.grid = false;
  p.legend = LegendPlace::below;
  Heatmap h;
  for (std::size_t j = 0; j < cols; ++j) h.x.push_back(static_cast<double>(j));
  for (std::size_t i = 0; i < rows; ++i) h.y.push_back(static_cast<double>(i));
  for (std::size_t k = 0; k < rows; ++k) {  // heatmap row k (from the bottom) is matrix row rows-1-k
    const std::size_t i = rows - 1 - k;
    for (std::size_t j = 0; j < cols; ++j) {
      const double v = d.rms[i * cols + j];
      h.values.push_back(v);
      char text[32] = "–";  // three significant digits, trailing zeros kept: 2.40, not 2.4
      if (std::isfinite(v)) std::snprintf(text, sizeof text, "%#.3g", v);
      h.cell_texts.emplace_back(text);
    }
  }
  h.log_colour = log_colour_for(d.rms, d.colour_scale);
  h.colour_label = unit_label("rms simulated − measured", d.unit) + (h.log_colour ? " (log scale)" : "");
  p.heatmap = std::move(h);
  // The diagonal (a log's own fit on itself: in-sample) framed where the names agree.
  Series diagonal{.x = {}, .y = {}, .label = "own log (in-sample)", .colour = palette(0), .style = LineStyle::solid,
                  .width_pt = 1.6};
  for (std::size_t i = 0; i < rows; ++i)
    for (std::size_t j = 0; j < cols; ++j)
      if (d.fitted_on[i] == d.scored_on[j]) {
        const double x = static_cast<double>(j), y = static_cast<double>(rows - 1 - i);
        diagonal.x.insert(diagonal.x.end(), {x - 0.46, x + 0.46, x + 0.46, x - 0.46, x - 0.46, kNaN});
        diagonal.y.insert(diagonal.y.end(), {y - 0.46, y - 0.46, y + 0.46, y + 0.46, y - 0.46, kNaN});
      }
  if (!diagonal.x.empty()) p.series.push_back(std::move(diagonal));
  return f;
}

}  // namespace cablelash::plot
