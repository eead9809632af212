// The adaptive figures: the RLS trace and the adaptive run with its estimates (figures.hpp).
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

}  // namespace cablelash::plot
