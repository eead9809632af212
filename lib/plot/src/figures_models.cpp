// The model figures: the backlash loop, the models' loops, the PI's weights, the inverses' characteristics (figures.hpp).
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

}  // namespace cablelash::plot
