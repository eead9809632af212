// The time-series figures of a closed-loop run: tracking error, motor effort, trajectory (figures.hpp).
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

Figure tracking_error_figure(const TrackingData& d) {
  Figure f;
  f.panels.reserve(8);  // panels are filled through references: no reallocation
  f.width_px = 1000;
  f.height_px = d.zoom_centre ? 760 : 480;
  f.title = d.title;
  Panel& main = f.panels.emplace_back();
  main.x.label = "time [s]";
  main.y.label = unit_label("error u_d − u", d.unit);
  main.legend = LegendPlace::below;
  for (const NamedSeries& e : d.errors) {
    Series s{.x = e.x, .y = e.y, .label = e.label};
    style_series_for_inverse(s, e.label);
    main.series.push_back(std::move(s));
  }
  main.lines.push_back({.vertical = false, .value = 0.0, .colour = grey(150), .style = LineStyle::solid, .width_pt = 0.8, .label = {}});
  if (!d.zoom_centre) return f;
  const double t0 = *d.zoom_centre - d.zoom_half_width, t1 = *d.zoom_centre + d.zoom_half_width;
  Panel zoom = main;
  zoom.title = "zoom at the direction change, t = " + message_number(*d.zoom_centre) + " s";
  zoom.x.lo = t0;
  zoom.x.hi = t1;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  // The zoom is for the compensated errors (the paper's Fig. 5(c)): the uncompensated
  // run's may run off its top when there are others.
  const bool others = std::any_of(d.errors.begin(), d.errors.end(), [](const NamedSeries& e) { return e.label != "none"; });
  for (const NamedSeries& e : d.errors) {
    if (others && e.label == "none") continue;
    const auto [a, b] = range_in(e.x, e.y, t0, t1);
    lo = std::min(lo, a);
    hi = std::max(hi, b);
  }
  if (lo <= hi) {
    const double pad = std::max((hi - lo) * 0.08, 1e-9);
    zoom.y.lo = lo - pad;
    zoom.y.hi = hi + pad;
    main.regions.push_back({t0, t1, lo - pad, hi + pad, grey(80)});
  }
  main.place = std::array<double, 4>{0.0, 0.0, 1.0, 0.5};
  zoom.place = std::array<double, 4>{0.0, 0.5, 1.0, 0.5};
  main.legend = LegendPlace::below;
  zoom.legend = LegendPlace::none;
  f.panels.push_back(std::move(zoom));
  return f;
}

Figure motor_effort_figure(const MotorData& d) {
  Figure f;
  f.panels.reserve(8);  // panels are filled through references: no reallocation
  f.title = d.title;
  f.width_px = 1000;
  f.height_px = static_cast<int>(180 + 260 * std::max<std::size_t>(1, d.runs.size()));
  for (const MotorRun& r : d.runs) {
    if (r.t.size() != r.command.size() || r.t.size() != r.motor.size())
      throw DataError("motor figure: run \"" + r.label + "\" has t, command, motor of different lengths");
    Panel& p = f.panels.emplace_back();
    p.title = r.label;
    p.x.label = "time [s]";
    p.y.label = unit_label("angle", d.unit);
    p.x.lo = d.t0;
    p.x.hi = d.t1;
    Series cmd{.x = r.t, .y = r.command, .label = "command v", .colour = palette(0), .style = LineStyle::dashed,
               .width_pt = 1.3};
    Series mot{.x = r.t, .y = r.motor, .label = "motor angle θm", .colour = palette(1), .width_pt = 1.6};
    p.series.push_back(std::move(mot));
    p.series.push_back(std::move(cmd));
    if (d.t0 && d.t1) {
      double lo = std::numeric_limits<double>::infinity(), hi = -lo;
      for (const auto* v : {&r.command, &r.motor}) {
        const auto [a, b] = range_in(r.t, *v, *d.t0, *d.t1);
        lo = std::min(lo, a);
        hi = std::max(hi, b);
      }
      if (lo <= hi) {
        const double pad = std::max((hi - lo) * 0.06, 1e-9);
        p.y.lo = lo - pad;
        p.y.hi = hi + pad;
      }
    }
  }
  return f;
}
Figure trajectory_figure(const TrajectoryData& d) {
  const std::size_t n = d.t.size();
  if (d.desired.size() != n || d.output.size() != n) throw DataError("trajectory figure: t, desired, output differ in length");
  Figure f;
  f.panels.reserve(8);  // panels are filled through references: no reallocation
  f.width_px = 1000;
  f.height_px = 520;
  Panel& p = f.panels.emplace_back();
  p.title = d.title;
  p.x.label = "time [s]";
  p.y.label = unit_label("angle", d.unit);
  p.y2.label = unit_label("error u_d − u", d.unit);
  std::vector<double> err(n);
  for (std::size_t i = 0; i < n; ++i) err[i] = d.desired[i] - d.output[i];
  p.series.push_back({.x = d.t, .y = d.desired, .label = "desired u_d", .colour = palette(0), .style = LineStyle::dashed,
                      .width_pt = 1.4});
  p.series.push_back({.x = d.t, .y = d.output, .label = "output u", .colour = palette(5), .width_pt = 1.6});
  p.series.push_back({.x = d.t, .y = err, .label = "error u_d − u (right axis)", .colour = palette(4), .width_pt = 1.0,
                      .secondary_y = true});
  p.legend = LegendPlace::below;
  return f;
}

}  // namespace cablelash::plot
