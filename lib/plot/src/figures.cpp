#include "cablelash/plot/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash::plot {

namespace {

/// `x` to 4 significant digits, trailing zeros kept ("1.000", "-1.916", "0.04210"): a
/// parameter's value in a legend, its precision visible.
std::string legend_number(double x) {
  if (!std::isfinite(x)) return message_number(x);
  char buf[64];
  const int n = std::snprintf(buf, sizeof buf, "%#.4g", x);
  return std::string(buf, static_cast<std::size_t>(n > 0 ? n : 0));
}

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

Colour grey(std::uint8_t v) { return {v, v, v}; }

/// Finite min and max of v[i] for x[i] in [x0, x1].
std::pair<double, double> range_in(const std::vector<double>& x, const std::vector<double>& v, double x0, double x1) {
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
void robust_y(Axis& axis, std::vector<double> values) {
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
void fit_y(Axis& axis, const std::vector<double>& values) {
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

std::string unit_label(const std::string& name, const std::string& unit) {
  return unit.empty() ? name : name + " [" + unit + "]";
}

}  // namespace

void style_series_for_inverse(Series& s, const std::string& name) {
  s.width_pt = 1.4;
  if (name == "none") {
    s.colour = palette(0);
    s.style = LineStyle::solid;
  } else if (name == "exact") {
    s.colour = palette(4);
    s.style = LineStyle::dashed;
  } else if (name == "zhou" || name.rfind("zhou", 0) == 0) {
    s.colour = palette(2);
    s.style = LineStyle::dotted;
    s.width_pt = 1.8;
  } else if (name == "smooth" || name == "smooth (paper)") {
    s.colour = palette(5);
    s.style = LineStyle::dash_dot;
  } else {
    s.colour = palette(3);
    s.style = LineStyle::solid;
  }
}

Figure backlash_loop_figure(const LoopData& d) {
  if (d.v.size() != d.u.size()) throw DataError("backlash loop: v and u differ in length");
  if (!d.motion.empty() && d.motion.size() != d.v.size())
    throw DataError("backlash loop: motion has " + std::to_string(d.motion.size()) + " values for " +
                    std::to_string(d.v.size()) + " samples");
  Figure f;
  f.panels.reserve(8);  // panels are filled through references: no reallocation
  f.width_px = 900;
  f.height_px = 700;
  Panel& p = f.panels.emplace_back();
  p.title = d.title;
  p.x.label = unit_label("motor side v", d.input_unit);
  p.y.label = unit_label("output u", d.output_unit);
  p.x.padding = 0.04;
  Series all{.x = d.v, .y = d.u, .label = "measured", .colour = grey(170), .width_pt = 0.8};
  p.series.push_back(all);
  if (!d.motion.empty()) {
    Series up{.x = {}, .y = {}, .label = "moving up", .colour = palette(4), .style = LineStyle::none,
              .marker = MarkerShape::dot, .marker_pt = 1.6};
    Series down = up;
    down.label = "moving down";
    down.colour = palette(5);
    for (std::size_t i = 0; i < d.v.size(); ++i) {
      if (d.motion[i] > 0) {
        up.x.push_back(d.v[i]);
        up.y.push_back(d.u[i]);
      } else if (d.motion[i] < 0) {
        down.x.push_back(d.v[i]);
        down.y.push_back(d.u[i]);
      }
    }
    p.series.push_back(std::move(up));
    p.series.push_back(std::move(down));
  }
  if (d.params) {
    const BacklashParams& b = *d.params;
    double ulo = std::numeric_limits<double>::infinity(), uhi = -ulo;
    for (double u : d.u)
      if (std::isfinite(u)) {
        ulo = std::min(ulo, u);
        uhi = std::max(uhi, u);
      }
    if (ulo <= uhi) {
      // The band edges u = m (v − c_r) and u = m (v − c_l) over the output's range.
      Series right{.x = {ulo / b.m + b.c_r, uhi / b.m + b.c_r}, .y = {ulo, uhi},
                   .label = "identified B: m = " + legend_number(b.m) + " " + d.output_unit + "/" + d.input_unit +
                            ", c_r = " + legend_number(b.c_r) + " " + d.input_unit + ", c_l = " + legend_number(b.c_l) +
                            " " + d.input_unit,
                   .colour = palette(0), .style = LineStyle::dashed, .width_pt = 1.3};
      Series left = right;
      left.label.clear();
      left.x = {ulo / b.m + b.c_l, uhi / b.m + b.c_l};
      p.series.push_back(std::move(right));
      p.series.push_back(std::move(left));
    }
  }
  p.legend = LegendPlace::upper_left;
  return f;
}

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

Figure rls_trace_figure(const RlsTraceData& d) {
  const std::size_t n = d.t.size();
  if (d.m.size() != n || d.c_r.size() != n || d.c_l.size() != n || d.covariance_trace.size() != n)
    throw DataError("RLS trace: t, m, c_r, c_l, covariance_trace differ in length");
  const bool bands = d.sd_m.size() == n && d.sd_c_r.size() == n && d.sd_c_l.size() == n && n > 0;
  Figure f;
  f.panels.reserve(8);  // panels are filled through references: no reallocation
  f.title = d.title;
  f.width_px = 1000;
  f.height_px = 900;
  auto band = [&](const std::vector<double>& mean, const std::vector<double>& sd, Colour c, const std::string& label) {
    Band b{.x = d.t, .lo = mean, .hi = mean, .label = label, .colour = c, .opacity = 0.22};
    for (std::size_t i = 0; i < n; ++i) {
      b.lo[i] = mean[i] - 2 * sd[i];
      b.hi[i] = mean[i] + 2 * sd[i];
    }
    return b;
  };
  Panel& pm = f.panels.emplace_back();
  pm.title = "slope m";
  pm.y.label = unit_label("m", d.output_unit + "/" + d.input_unit);
  pm.x.label = d.time_label;
  if (bands) pm.bands.push_back(band(d.m, d.sd_m, palette(5), "±2σ"));
  pm.series.push_back({.x = d.t, .y = d.m, .label = "m (" + d.estimate_label + ")", .colour = palette(5), .width_pt = 1.6});
  robust_y(pm.y, d.m);
  Panel& pc = f.panels.emplace_back();
  pc.title = "offsets c_r, c_l";
  pc.y.label = unit_label("offset", d.input_unit);
  pc.x.label = d.time_label;
  if (bands) {
    pc.bands.push_back(band(d.c_r, d.sd_c_r, palette(4), "±2σ c_r"));
    pc.bands.push_back(band(d.c_l, d.sd_c_l, palette(3), "±2σ c_l"));
  }
  pc.series.push_back({.x = d.t, .y = d.c_r, .label = "c_r (" + d.estimate_label + ")", .colour = palette(4), .width_pt = 1.6});
  pc.series.push_back({.x = d.t, .y = d.c_l, .label = "c_l (" + d.estimate_label + ")", .colour = palette(3), .style = LineStyle::dashed,
                       .width_pt = 1.6});
  std::vector<double> both = d.c_r;
  both.insert(both.end(), d.c_l.begin(), d.c_l.end());
  robust_y(pc.y, both);
  if (d.reference) {
    pm.lines.push_back({.vertical = false, .value = d.reference->m, .colour = grey(90), .style = LineStyle::dotted,
                        .width_pt = 1.2, .label = d.reference_label + ": m " + legend_number(d.reference->m) + " " + d.output_unit + "/" +
                                 d.input_unit});
    pc.lines.push_back({.vertical = false, .value = d.reference->c_r, .colour = grey(90), .style = LineStyle::dotted,
                        .width_pt = 1.2, .label = d.reference_label + ": c_r " + legend_number(d.reference->c_r) + ", c_l " +
                                 legend_number(d.reference->c_l) + " " + d.input_unit});
    pc.lines.push_back({.vertical = false, .value = d.reference->c_l, .colour = grey(90), .style = LineStyle::dotted,
                        .width_pt = 1.2, .label = {}});
  }
  Panel& pt = f.panels.emplace_back();
  pt.title = "trace of the covariance P";
  pt.y.label = "trace P [-]";
  pt.y.log = true;
  pt.x.label = d.time_label;
  pt.series.push_back({.x = d.t, .y = d.covariance_trace, .label = "", .colour = palette(0), .width_pt = 1.4});
  pt.legend = LegendPlace::none;
  return f;
}

Figure adaptive_figure(const AdaptiveRunData& d) {
  if (d.errors.empty()) throw DataError("adaptive figure: no runs");
  for (const NamedSeries& e : d.errors)
    if (e.x.size() != e.y.size())
      throw DataError("adaptive figure: run \"" + e.label + "\" has " + std::to_string(e.x.size()) + " times and " +
                      std::to_string(e.y.size()) + " errors");
  const bool estimates = d.estimates.has_value();
  bool bands = false;
  if (estimates && d.estimates->pi()) {
    const AdaptiveEstimates& a = *d.estimates;
    const std::size_t n = a.t.size();
    if (a.thresholds.size() != a.w.size())
      throw DataError("adaptive figure: estimates: " + std::to_string(a.w.size()) + " weights for " +
                      std::to_string(a.thresholds.size()) + " thresholds");
    auto check = [&](const std::vector<double>& v, const std::string& name, bool optional) {
      if (v.size() != n && !(optional && v.empty()))
        throw DataError("adaptive figure: estimates: " + name + " has " + std::to_string(v.size()) + " values for " +
                        std::to_string(n) + " times");
    };
    for (std::size_t i = 0; i < a.w.size(); ++i) check(a.w[i], "w_" + std::to_string(i + 1), false);
    check(a.g, "g", false);
    check(a.d, "d", false);
    if (!a.w_2sigma.empty() && a.w_2sigma.size() != a.w.size())
      throw DataError("adaptive figure: estimates: " + std::to_string(a.w_2sigma.size()) + " weight 2σ series for " +
                      std::to_string(a.w.size()) + " weights");
    for (std::size_t i = 0; i < a.w_2sigma.size(); ++i) check(a.w_2sigma[i], "w_" + std::to_string(i + 1) + "_2sigma", false);
    check(a.g_2sigma, "g_2sigma", true);
    check(a.d_2sigma, "d_2sigma", true);
    bands = n > 0 && !a.g_2sigma.empty() && !a.d_2sigma.empty();
    if (!a.accepted.empty() && a.accepted.size() != n)
      throw DataError("adaptive figure: estimates: " + std::to_string(a.accepted.size()) + " accepted flags for " +
                      std::to_string(n) + " times");
  } else if (estimates) {
    const AdaptiveEstimates& a = *d.estimates;
    const std::size_t n = a.t.size();
    if (a.m.size() != n || a.c_r.size() != n || a.c_l.size() != n)
      throw DataError("adaptive figure: estimates: t, m, c_r, c_l have " + std::to_string(n) + ", " +
                      std::to_string(a.m.size()) + ", " + std::to_string(a.c_r.size()) + ", " +
                      std::to_string(a.c_l.size()) + " values");
    const bool any = !a.m_2sigma.empty() || !a.c_r_2sigma.empty() || !a.c_l_2sigma.empty();
    if (any && (a.m_2sigma.size() != n || a.c_r_2sigma.size() != n || a.c_l_2sigma.size() != n))
      throw DataError("adaptive figure: estimates: m_2sigma, c_r_2sigma, c_l_2sigma have " +
                      std::to_string(a.m_2sigma.size()) + ", " + std::to_string(a.c_r_2sigma.size()) + ", " +
                      std::to_string(a.c_l_2sigma.size()) + " values for " + std::to_string(n) + " times");
    bands = any && n > 0;
    if (!a.accepted.empty() && a.accepted.size() != n)
      throw DataError("adaptive figure: estimates: " + std::to_string(a.accepted.size()) + " accepted flags for " +
                      std::to_string(n) + " times");
  }
  Figure f;
  f.panels.reserve(8);  // panels are filled through references: no reallocation
  f.title = d.title;
  f.caption = d.caption;
  f.width_px = 1100;
  f.height_px = estimates ? 1100 : 480;
  Panel& pe = f.panels.emplace_back();
  pe.title = "tracking error";
  pe.x.label = "time [s]";
  pe.y.label = unit_label("error u_d − u", d.unit);
  pe.legend = LegendPlace::below;
  for (const NamedSeries& e : d.errors) {
    Series s{.x = e.x, .y = e.y, .label = e.label};
    if (e.label.rfind("none", 0) == 0) {
      style_series_for_inverse(s, "none");
      s.colour = grey(110);  // the largest error, drawn first: grey keeps the others readable over it
    } else if (e.label.find("RLS") != std::string::npos) {
      s.colour = palette(4);
      s.style = LineStyle::solid;
      s.width_pt = 1.3;
    } else {
      style_series_for_inverse(s, e.label);
      if (s.colour == palette(3)) s.colour = palette(5);  // a fixed inverse: blue
      s.style = LineStyle::solid;
      s.width_pt = 1.3;
    }
    pe.series.push_back(std::move(s));
  }
  pe.lines.push_back({.vertical = false, .value = 0.0, .colour = grey(150), .style = LineStyle::solid, .width_pt = 0.8, .label = {}});
  if (!estimates) return f;
  const AdaptiveEstimates& a = *d.estimates;
  auto band = [&](const std::vector<double>& mean, const std::vector<double>& two_sd, Colour c, const std::string& label) {
    Band b{.x = a.t, .lo = mean, .hi = mean, .label = label, .colour = c, .opacity = 0.25};
    for (std::size_t i = 0; i < a.t.size(); ++i) {
      const bool held = !a.accepted.empty() && a.accepted[i] == 0;
      b.lo[i] = held ? kNaN : mean[i] - two_sd[i];
      b.hi[i] = held ? kNaN : mean[i] + two_sd[i];
    }
    return b;
  };
  // Same time axis as the error panel.
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0;
  for (const NamedSeries& e : d.errors)
    for (double t : e.x)
      if (std::isfinite(t)) {
        t0 = std::min(t0, t);
        t1 = std::max(t1, t);
      }
  for (double t : a.t)
    if (std::isfinite(t)) {
      t0 = std::min(t0, t);
      t1 = std::max(t1, t);
    }
  if (t0 < t1) {
    pe.x.lo = t0;
    pe.x.hi = t1;
  }
  if (a.pi()) {
    // A PI inverse: its weights (one line each, by threshold), its linear gain, its offset.
    const std::string slope_unit = a.output_unit + "/" + a.input_unit;
    Panel& pw = f.panels.emplace_back();
    pw.title = "the inverse PI's weights w_i (thresholds r_i kept)";
    pw.x = pe.x;
    pw.y.label = "weight [" + slope_unit + "]";
    std::vector<double> all;
    for (std::size_t i = 0; i < a.w.size(); ++i) {
      pw.series.push_back({.x = a.t, .y = a.w[i],
                           .label = "w_" + std::to_string(i + 1) + " (r_" + std::to_string(i + 1) + " " +
                                    message_number(a.thresholds[i]) + " " + a.input_unit + ")",
                           .colour = palette(i % 8),
                           .style = i < 8 ? LineStyle::solid : LineStyle::dashed,
                           .width_pt = 1.5});
      all.insert(all.end(), a.w[i].begin(), a.w[i].end());
    }
    fit_y(pw.y, all);
    Panel& pg = f.panels.emplace_back();
    pg.title = "the inverse PI's linear gain g";
    pg.x = pe.x;
    pg.y.label = "g [" + slope_unit + "]";
    if (bands) pg.bands.push_back(band(a.g, a.g_2sigma, palette(3), "±2σ (while RLS drives the inverse)"));
    pg.series.push_back({.x = a.t, .y = a.g, .label = "g", .colour = palette(3), .width_pt = 1.6});
    fit_y(pg.y, a.g);
    Panel& pd = f.panels.emplace_back();
    pd.title = "the inverse PI's offset d";
    pd.x = pe.x;
    pd.y.label = unit_label("d", a.output_unit);
    if (bands) pd.bands.push_back(band(a.d, a.d_2sigma, palette(4), "±2σ (while RLS drives the inverse)"));
    pd.series.push_back({.x = a.t, .y = a.d, .label = "d", .colour = palette(4), .width_pt = 1.6});
    fit_y(pd.y, a.d);
    pe.place = std::array<double, 4>{0.0, 0.0, 1.0, 0.40};
    pw.place = std::array<double, 4>{0.0, 0.40, 1.0, 0.28};
    pg.place = std::array<double, 4>{0.0, 0.68, 1.0, 0.16};
    pd.place = std::array<double, 4>{0.0, 0.84, 1.0, 0.16};
    pw.legend = LegendPlace::below;
    pg.legend = LegendPlace::none;  // one line each: the panel's title names it
    pd.legend = LegendPlace::none;
    return f;
  }
  Panel& pc = f.panels.emplace_back();
  pc.title = "the inverse's offsets c_r, c_l";
  pc.x = pe.x;
  pc.y.label = unit_label("offset", d.unit);
  if (bands) {
    pc.bands.push_back(band(a.c_r, a.c_r_2sigma, palette(4), "±2σ (while RLS drives the inverse)"));
    pc.bands.push_back(band(a.c_l, a.c_l_2sigma, palette(5), ""));
  }
  pc.series.push_back({.x = a.t, .y = a.c_r, .label = "c_r", .colour = palette(4), .width_pt = 1.6});
  pc.series.push_back({.x = a.t, .y = a.c_l, .label = "c_l", .colour = palette(5), .style = LineStyle::dashed, .width_pt = 1.6});
  Panel& pm = f.panels.emplace_back();
  pm.title = "the inverse's slope m";
  pm.x = pe.x;
  pm.y.label = "m [-]";
  if (bands) pm.bands.push_back(band(a.m, a.m_2sigma, palette(3), "±2σ (while RLS drives the inverse)"));
  pm.series.push_back({.x = a.t, .y = a.m, .label = "m", .colour = palette(3), .width_pt = 1.6});
  // The y ranges come from the estimates (and the reference), not from the bands: the 2σ of
  // an RLS that has seen little is orders of magnitude wider than the estimate moves.
  std::vector<double> offsets = a.c_r, slope = a.m;
  offsets.insert(offsets.end(), a.c_l.begin(), a.c_l.end());
  if (d.reference) {
    offsets.insert(offsets.end(), {d.reference->c_r, d.reference->c_l});
    slope.push_back(d.reference->m);
  }
  fit_y(pc.y, offsets);
  fit_y(pm.y, slope);
  if (d.reference) {
    const std::string lbl = d.reference_label.empty() ? std::string("reference") : d.reference_label;
    pc.lines.push_back({.vertical = false, .value = d.reference->c_r, .colour = grey(90), .style = LineStyle::dotted,
                        .width_pt = 1.3, .label = lbl + ": c_r " + legend_number(d.reference->c_r) + ", c_l " +
                                                  legend_number(d.reference->c_l) + " " + d.unit});
    pc.lines.push_back({.vertical = false, .value = d.reference->c_l, .colour = grey(90), .style = LineStyle::dotted,
                        .width_pt = 1.3, .label = {}});
    pm.lines.push_back({.vertical = false, .value = d.reference->m, .colour = grey(90), .style = LineStyle::dotted,
                        .width_pt = 1.3, .label = lbl + ": m " + legend_number(d.reference->m) + " " + d.unit + "/" + d.unit});
  }
  // The error panel is the figure's point: half the height; the estimates share the rest.
  pe.place = std::array<double, 4>{0.0, 0.0, 1.0, 0.46};
  pc.place = std::array<double, 4>{0.0, 0.46, 1.0, 0.32};
  pm.place = std::array<double, 4>{0.0, 0.78, 1.0, 0.22};
  pc.legend = LegendPlace::below;  // inside, every corner covers an estimate
  pm.legend = LegendPlace::below;
  return f;
}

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

Figure model_loops_figure(const ModelLoopsData& d) {
  if (d.v.size() != d.u.size()) throw DataError("model loops: v and u differ in length");
  for (const NamedSeries& m : d.models)
    if (m.x.size() != d.v.size() || m.y.size() != d.v.size())
      throw DataError("model loops: \"" + m.label + "\" has " + std::to_string(m.y.size()) + " values for " +
                      std::to_string(d.v.size()) + " samples");
  Figure f;
  f.panels.reserve(2);
  f.width_px = 900;
  f.height_px = 700;
  Panel& p = f.panels.emplace_back();
  p.title = d.title;
  p.x.label = unit_label("input v", d.input_unit);
  p.y.label = unit_label("output u", d.output_unit);
  p.x.padding = 0.04;
  p.series.push_back({.x = d.v, .y = d.u, .label = "measured", .colour = grey(150), .width_pt = 2.4});
  const std::size_t colours[] = {4, 5, 3, 1, 6, 2};
  for (std::size_t k = 0; k < d.models.size(); ++k)
    p.series.push_back({.x = d.models[k].x, .y = d.models[k].y, .label = d.models[k].label,
                        .colour = palette(colours[k % 6]), .style = k == 0 ? LineStyle::solid : LineStyle::dashed,
                        .width_pt = 1.2});
  p.legend = LegendPlace::below;
  return f;
}

Figure pi_weights_figure(const PiWeightsData& d) {
  const std::size_t n = d.thresholds.size();
  if (d.weights.size() != n || (!d.weight_errors.empty() && d.weight_errors.size() != n))
    throw DataError("PI weights: " + std::to_string(n) + " thresholds but " + std::to_string(d.weights.size()) +
                    " weights and " + std::to_string(d.weight_errors.size()) + " standard errors");
  Figure f;
  f.panels.reserve(2);
  f.width_px = 900;
  f.height_px = 520;
  f.title = d.title;
  double sum = d.linear_gain;
  for (double w : d.weights) sum += w;
  f.caption = "linear gain g = " + legend_number(d.linear_gain) + " " + d.output_unit + "/" + d.input_unit +
              "; slope on a long stroke g + Σ w_i = " + legend_number(sum) + " " + d.output_unit + "/" + d.input_unit;
  Panel& p = f.panels.emplace_back();
  p.x.label = unit_label("threshold r_i", d.input_unit);
  p.y.label = unit_label("weight w_i", d.output_unit + "/" + d.input_unit);
  p.x.padding = 0.06;
  Series stems{.x = {}, .y = {}, .label = "", .colour = palette(5), .width_pt = 2.0};
  Series tops{.x = d.thresholds, .y = d.weights, .label = "w_i (NNLS, ≥ 0)", .colour = palette(5),
              .style = LineStyle::none, .marker = MarkerShape::circle, .marker_pt = 6.0};
  Series errors{.x = {}, .y = {}, .label = "± 1 standard error", .colour = palette(4), .width_pt = 1.6};
  for (std::size_t i = 0; i < n; ++i) {
    stems.x.insert(stems.x.end(), {d.thresholds[i], d.thresholds[i], kNaN});
    stems.y.insert(stems.y.end(), {0.0, d.weights[i], kNaN});
    if (!d.weight_errors.empty() && std::isfinite(d.weight_errors[i])) {
      errors.x.insert(errors.x.end(), {d.thresholds[i], d.thresholds[i], kNaN});
      errors.y.insert(errors.y.end(), {d.weights[i] - d.weight_errors[i], d.weights[i] + d.weight_errors[i], kNaN});
    }
  }
  p.series.push_back(std::move(stems));
  p.series.push_back(std::move(tops));
  if (!errors.x.empty()) p.series.push_back(std::move(errors));  // over the stems, in another colour
  p.lines.push_back({.vertical = false, .value = 0.0, .colour = {120, 120, 120}, .style = LineStyle::solid,
                     .width_pt = 0.8, .label = ""});
  p.legend = LegendPlace::automatic;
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

Figure inverse_characteristics_figure(const InverseCurvesData& d) {
  Figure f;
  f.panels.reserve(8);  // panels are filled through references: no reallocation
  f.width_px = 800;
  f.height_px = 700;
  Panel& p = f.panels.emplace_back();
  p.title = d.title;
  p.x.label = unit_label("desired output u_d", d.output_unit);
  p.y.label = unit_label("motor command v", d.input_unit);
  p.x.padding = 0.04;
  for (const NamedSeries& c : d.commands) {
    if (c.y.size() != d.u_d.size())
      throw DataError("inverse figure: \"" + c.label + "\" has " + std::to_string(c.y.size()) + " values for " +
                      std::to_string(d.u_d.size()) + " samples of u_d");
    Series s{.x = d.u_d, .y = c.y, .label = c.label};
    style_series_for_inverse(s, c.label);
    s.width_pt = 1.8;
    p.series.push_back(std::move(s));
  }
  p.legend = LegendPlace::upper_left;
  return f;
}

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
