#include "cablelash/report/figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/inverse.hpp"
#include "json_at.hpp"

namespace cablelash::report {

namespace {

std::string unit_of(const ParamsInput* p, bool input) {
  if (!p) return "deg";
  return input ? p->params.input_unit : p->params.output_unit;
}

/// A label for a run: its inverse and settings ("smooth ζ 1, ω 50 rad/s").
std::string run_label(const EvaluationInput& r) {
  return r.settings.empty() ? r.label : r.label + " (" + r.settings + ")";
}

/// Runs ordered none, exact, zhou, smooth, others (as the paper draws them).
std::vector<const EvaluationInput*> ordered(const std::vector<EvaluationInput>& runs) {
  auto rank = [](const std::string& k) {
    if (k == "none") return 0;
    if (k == "exact") return 1;
    if (k == "zhou") return 2;
    if (k == "smooth") return 3;
    return 4;
  };
  std::vector<const EvaluationInput*> out;
  for (const auto& r : runs) out.push_back(&r);
  std::stable_sort(out.begin(), out.end(), [&](auto* a, auto* b) { return rank(a->label) < rank(b->label); });
  return out;
}

double settle_of(const EvaluationInput& r) {
  if (r.meta && r.meta->contains("settle_s") && (*r.meta)["settle_s"].is_number()) return (*r.meta)["settle_s"].get<double>();
  return 0.0;
}

/// The samples of `x` whose time `t` is >= from (t increasing).
std::vector<double> from_time(const std::vector<double>& t, const std::vector<double>& x, double from) {
  const auto first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), from) - t.begin());
  return first < x.size() ? std::vector<double>(x.begin() + static_cast<long>(first), x.end()) : std::vector<double>{};
}

}  // namespace

plot::Figure loop_figure(const LogInput& log, const ParamsInput* params) {
  plot::LoopData d;
  d.v = log.v;
  d.u = log.u;
  const MovingDetection moving = moving_for(log, params);
  d.motion.resize(moving.motion.size());
  for (std::size_t i = 0; i < moving.motion.size(); ++i) d.motion[i] = static_cast<std::int8_t>(moving.motion[i]);
  // A PI file has no B to draw (its backlash fields are empty, not m 1, c 0); its window is
  // checked against the log as every command checks it (issue 28).
  if (params && !params->pi()) d.params = params->params.params;
  if (params && params->pi()) (void)params->model.model_over(log.t, log.path);
  d.input_unit = unit_of(params, true);
  d.output_unit = unit_of(params, false);
  d.title = "Backlash loop of " + std::filesystem::path(log.path).filename().string();
  return plot::backlash_loop_figure(d);
}

plot::Figure residuals_figure(const LogInput& log, const ParamsInput& params, double* rms) {
  plot::ResidualData d;
  d.t = log.t;
  // The file's own model: a PI's residuals were those of an empty backlash (issue 28).
  const std::vector<double> b = params.pi() ? params.model.model_over(log.t, log.path)->apply_from(log.v, log.u.front())
                                            : apply_backlash(params.params.params, log.v, log.u.front());
  d.residual.resize(b.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    d.residual[i] = log.u[i] - b[i];
    sum += d.residual[i] * d.residual[i];
  }
  if (rms) *rms = std::sqrt(sum / static_cast<double>(b.size()));
  d.unit = params.params.output_unit;
  d.title = std::string(params.pi() ? "Residuals u − PI(v): RMS " : "Residuals u − B(v): RMS ") +
            message_number(std::sqrt(sum / static_cast<double>(b.size()))) + " " + d.unit;
  return plot::residuals_figure(d);
}

plot::Figure rls_figure(const TraceInput& tr, const ParamsInput* params) {
  plot::RlsTraceData d;
  d.t = tr.t;
  d.m = tr.m;
  d.c_r = tr.c_r;
  d.c_l = tr.c_l;
  d.covariance_trace = tr.covariance_trace;
  d.sd_m = tr.sd_m;
  d.sd_c_r = tr.sd_c_r;
  d.sd_c_l = tr.sd_c_l;
  const std::string params_method = params ? params->doc.value("method", std::string("batch")) : "";
  if (tr.method == "windowed") {
    // Each point is one window, drawn at its end; a windowed params file is the last window.
    d.title = "Windowed re-fit: the estimate of each window (" + std::to_string(tr.t.size()) + " windows of " +
              message_number(tr.t.back() - tr.t_from.back()) + " s)";
    d.estimate_label = "window";
    d.time_label = "window end [s]";
    if (params && params_method == "windowed") {
      d.reference_label = "params file (last window, " + message_number(detail::num_at(params->doc, {"window", "t_from_s"}).value_or(tr.t_from.back())) +
                          "–" + message_number(detail::num_at(params->doc, {"window", "t_to_s"}).value_or(tr.t.back())) + " s)";
    } else if (params) {
      d.reference_label = params_method;
    }
    if (params) d.reference = params->params.params;
  } else if (params && params_method != "rls") {
    // The batch reference only when params is not the RLS result itself.
    d.reference = params->params.params;
    d.reference_label = params_method;
  }
  d.input_unit = unit_of(params, true);
  d.output_unit = unit_of(params, false);
  return plot::rls_trace_figure(d);
}

std::optional<double> direction_change(const EvaluationInput& run, double settle_s) {
  const std::size_t n = run.t.size();
  if (n < 3) return std::nullopt;
  const double from = std::max(settle_s, run.t.front() + 0.25 * (run.t.back() - run.t.front()));
  int last_sign = 0;
  for (std::size_t i = 1; i < n; ++i) {
    const double d = run.u_d[i] - run.u_d[i - 1];
    const int sign = d > 0 ? 1 : (d < 0 ? -1 : 0);
    if (sign == 0) continue;
    if (last_sign != 0 && sign != last_sign && run.t[i] >= from) return run.t[i - 1];
    last_sign = sign;
  }
  return std::nullopt;
}

plot::Figure tracking_figure(const std::vector<EvaluationInput>& runs, std::optional<double> from_s) {
  if (runs.empty()) throw DataError("tracking figure: no runs");
  plot::TrackingData d;
  const double from = from_s.value_or(settle_of(runs.front()));
  // Styles key on the name: a smooth run at another setting than the paper's gets its own.
  for (const auto* r : ordered(runs))
    d.errors.push_back({r->label == "smooth" && r->zeta && !is_papers_smooth(*r) ? "smooth (other)" : r->label,
                        from_time(r->t, r->t, from), from_time(r->t, r->error, from)});
  // Labels: the inverse (styles key on it); settings go in the title when unique.
  d.zoom_centre = direction_change(runs.front(), settle_of(runs.front()));
  const double span = runs.front().t.back() - runs.front().t.front();
  d.zoom_half_width = std::max(0.5, 0.015 * span);
  plot::Figure f = plot::tracking_error_figure(d);
  if (from > runs.front().t.front())
    f.caption += std::string(f.caption.empty() ? "" : " ") + "From t = " + format_significant(from, 4) +
                 " s (the settle time; --from 0 shows the start-up).";
  for (auto& p : f.panels)
    for (std::size_t i = 0; i < p.series.size() && i < d.errors.size(); ++i) {
      const auto* r = ordered(runs)[i];
      if (!r->settings.empty() && !p.series[i].label.empty()) p.series[i].label = run_label(*r);
    }
  return f;
}

namespace {

/// What an adaptive run ran behind, from its metrics, for its label: the model and the
/// drive (", PI behind servo bandwidth=20,zeta=1"), when it is not the scenario's motor or
/// the model a rate PI; nothing for the others (their labels as before).
std::string adaptive_drive_of(const EvaluationInput& r) {
  if (!r.meta || !r.meta->is_object()) return {};
  const nlohmann::json& m = *r.meta;
  std::string drive;
  if (m.contains("servo") && m["servo"].is_object() && m["servo"].contains("spec") && m["servo"]["spec"].is_string())
    drive = "servo " + m["servo"]["spec"].get<std::string>();
  else if (m.contains("actuator_model"))
    drive = "identified actuator";
  std::string model = "backlash";
  if (m.contains("pi") && m["pi"].is_object())
    model = m["pi"].contains("variant") && m["pi"]["variant"] == "rate" ? "rate PI" : "PI";
  if (drive.empty()) return model == "rate PI" ? ", " + model : std::string();
  return ", " + model + " behind " + drive;
}

}  // namespace

plot::Figure adaptive_figure(const std::vector<EvaluationInput>& runs, const std::optional<EstimatesInput>& estimates) {
  if (runs.empty()) throw DataError("adaptive figure: no runs");
  plot::AdaptiveRunData d;
  std::optional<EstimatesInput> est = estimates;
  for (const auto* r : ordered(runs)) {
    const std::string mode = adaptive_mode_of(*r);
    std::string label;
    if (mode == "rls") {
      label = "online RLS, " + run_label(*r);
      if (auto lam = detail::num_at(*r->meta, {"adaptive", "forgetting"})) label += ", λ " + message_number(*lam);
      label += adaptive_drive_of(*r);
      if (!est)
        if (const std::string p = estimates_path_of(*r); !p.empty()) est = read_estimates_input(p);
    } else if (r->label == "none") {
      label = "none";
    } else {
      label = "fixed " + run_label(*r) + adaptive_drive_of(*r);
      if (!d.reference) {
        // The fixed inverse's B: the adaptive loop's initial estimate, else the backlash of --params.
        auto at = [&](const char* name) -> std::optional<double> {
          if (!r->meta) return std::nullopt;
          if (r->meta->contains("adaptive")) return detail::num_at(*r->meta, {"adaptive", "initial_deg", name});
          // "backlash" (with its units) since issue 15; "backlash_deg" in older metrics.
          if (auto v = detail::num_at(*r->meta, {"backlash", name})) return v;
          return detail::num_at(*r->meta, {"backlash_deg", name});
        };
        if (auto m = at("m"), cr = at("c_r"), cl = at("c_l"); m && cr && cl) {
          d.reference = BacklashParams{*m, *cr, *cl};
          d.reference_label = "fixed inverse";
        }
      }
    }
    d.errors.push_back({label, r->t, r->error});
  }
  if (!est)
    throw DataError("adaptive figure: none of the runs has estimates (run `cablelash evaluate --adaptive rls`, "
                    "which writes RUN.csv.estimates.csv, or name the estimates file)");
  // The file's series as the figure takes them (plot's own struct: report builds without
  // plot, so inputs.hpp cannot use it): a backlash's m, c_r, c_l or a PI's w, g, d.
  d.estimates = plot::AdaptiveEstimates{.t = est->t, .m = est->m, .c_r = est->c_r, .c_l = est->c_l,
                                        .m_2sigma = est->m_2sigma, .c_r_2sigma = est->c_r_2sigma,
                                        .c_l_2sigma = est->c_l_2sigma, .accepted = est->accepted,
                                        .thresholds = est->thresholds, .w = est->w, .g = est->g, .d = est->d,
                                        .w_2sigma = est->w_2sigma, .g_2sigma = est->g_2sigma,
                                        .d_2sigma = est->d_2sigma, .input_unit = est->input_unit,
                                        .output_unit = est->output_unit};
  d.caption = "Estimates: " + std::filesystem::path(est->path).filename().string();
  auto two_digits = [](double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.2g", v);
    return std::string(buf);
  };
  if (est->pi()) {
    // A PI inverse: its weights, gain and offset (thresholds kept by RLS).
    d.reference.reset();  // a backlash's B has no place among a PI's parameters
    if (!est->g_2sigma.empty()) {
      double slope = 0.0, offset = 0.0;
      for (std::size_t i = 0; i < est->t.size(); ++i)
        if (est->accepted.empty() || est->accepted[i]) {
          slope = std::max(slope, est->g_2sigma[i]);
          for (const auto& w : est->w_2sigma) slope = std::max(slope, w[i]);
          offset = std::max(offset, est->d_2sigma[i]);
        }
      d.caption += "; ±2σ of the RLS estimate while it drives the inverse: at most " + two_digits(slope) + " " +
                   est->output_unit + "/" + est->input_unit + " for the weights and g, " + two_digits(offset) + " " +
                   est->output_unit + " for d (bands on g and d)";
    }
    d.caption += ".";
    return plot::adaptive_figure(d);
  }
  if (!est->m_2sigma.empty()) {
    // The bands can be thinner than the line: their widest, where they are drawn, in words.
    double offset = 0.0, slope = 0.0;
    for (std::size_t i = 0; i < est->t.size(); ++i)
      if (est->accepted.empty() || est->accepted[i]) {
        offset = std::max({offset, est->c_r_2sigma[i], est->c_l_2sigma[i]});
        slope = std::max(slope, est->m_2sigma[i]);
      }
    d.caption += "; ±2σ of the RLS estimate while it drives the inverse: at most " + two_digits(offset) +
                 " deg for c_r, c_l and " + two_digits(slope) + " for m";
  }
  d.caption += ".";
  return plot::adaptive_figure(d);
}

plot::Figure motor_figure(const std::vector<EvaluationInput>& runs) {
  if (runs.empty()) throw DataError("motor figure: no runs");
  plot::MotorData d;
  std::vector<const EvaluationInput*> chosen;
  for (const auto* r : ordered(runs))
    if (r->label == "exact" || r->label == "smooth") chosen.push_back(r);
  if (chosen.empty())
    for (const auto* r : ordered(runs))
      if (chosen.size() < 3) chosen.push_back(r);
  for (const auto* r : chosen) d.runs.push_back({run_label(*r), r->t, r->v, r->motor});
  if (const auto c = direction_change(runs.front(), settle_of(runs.front()))) {
    const double span = runs.front().t.back() - runs.front().t.front();
    const double half = std::max(0.5, 0.015 * span);
    d.t0 = *c - half;
    d.t1 = *c + half;
  }
  return plot::motor_effort_figure(d);
}

plot::Figure trajectory_figure(const EvaluationInput& run, std::optional<double> from_s) {
  plot::TrajectoryData d;
  const double from = from_s.value_or(settle_of(run));
  d.t = from_time(run.t, run.t, from);
  d.desired = from_time(run.t, run.u_d, from);
  d.output = from_time(run.t, run.u, from);
  if (d.t.size() < 2) throw DataError("trajectory figure: no samples from t = " + message_number(from) + " s");
  d.title = "Desired and measured output: " + run_label(run);
  plot::Figure f = plot::trajectory_figure(d);
  if (from > run.t.front())
    f.caption += std::string(f.caption.empty() ? "" : " ") + "From t = " + format_significant(from, 4) +
                 " s (the settle time; --from 0 shows the start-up).";
  return f;
}

plot::Figure inverses_figure(const ParamsInput& params, const InverseShape& shape) {
  const BacklashParams& b = params.params.params;
  const double amp = shape.amplitude > 0 ? shape.amplitude : std::max(1.0, 3.0 * b.m * b.width());
  const double period = shape.period_s;
  if (!(period > 0) || !(shape.rate_hz > 0)) throw UsageError("inverse figure: period and rate must be > 0");
  // One triangle cycle 0 → amp → −amp → 0, starting and ending at rest for a quarter period.
  const double quarter = period / 4.0;
  std::vector<double> t, u;
  const std::size_t n = static_cast<std::size_t>(std::ceil(1.5 * period * shape.rate_hz)) + 1;
  for (std::size_t i = 0; i < n; ++i) {
    const double ti = static_cast<double>(i) / shape.rate_hz;
    double s = ti - quarter;  // motion from t = quarter to quarter + period
    double ui = 0.0;
    if (s > 0 && s < period) {
      if (s < quarter) ui = amp * s / quarter;
      else if (s < 3 * quarter) ui = amp * (1.0 - 2.0 * (s - quarter) / (2 * quarter));
      else ui = -amp * (1.0 - (s - 3 * quarter) / quarter);
    }
    t.push_back(ti);
    u.push_back(shape.centre + ui);
  }
  const double rate = amp / quarter;  // [output unit/s]
  plot::InverseCurvesData d;
  d.u_d = u;
  d.input_unit = params.params.input_unit;
  d.output_unit = params.params.output_unit;
  InverseOptions o;
  o.kind = InverseKind::exact;
  d.commands.push_back({"exact", {}, compute_inverse(b, t, u, o).v});
  o.kind = InverseKind::zhou;
  o.k = shape.k > 0 ? shape.k : 1.0 / rate;
  d.commands.push_back({"zhou", {}, compute_inverse(b, t, u, o).v});
  o.kind = InverseKind::smooth;
  o.zeta = shape.zeta;
  o.omega = shape.omega;
  d.commands.push_back({"smooth", {}, compute_inverse(b, t, u, o).v});
  d.commands[1].label = "zhou (k " + message_number(o.k) + " s/" + d.output_unit + ")";
  d.commands[2].label = "smooth (ζ " + message_number(o.zeta) + ", ω " + message_number(o.omega) + " rad/s)";
  plot::Figure f = plot::inverse_characteristics_figure(d);
  // Styles key on the kind, not the label.
  plot::style_series_for_inverse(f.panels[0].series[0], "exact");
  plot::style_series_for_inverse(f.panels[0].series[1], "zhou");
  plot::style_series_for_inverse(f.panels[0].series[2], "smooth");
  for (auto& s : f.panels[0].series) s.width_pt = 1.8;
  const std::string range =
      shape.range_source.empty()
          ? "±" + format_significant(amp, 4) + " " + d.output_unit
          : format_significant(shape.centre - amp, 4) + " to " + format_significant(shape.centre + amp, 4) + " " +
                d.output_unit + " (" + shape.range_source + ")";
  f.caption = "Triangle over " + range + " in " + format_significant(period, 4) + " s (|u̇_d| = " +
              format_significant(rate, 4) + " " + d.output_unit + "/s), identified m = " + format_significant(b.m, 4) +
              " " + d.output_unit + "/" + d.input_unit + ", c_r = " + format_significant(b.c_r, 4) + " " + d.input_unit +
              ", c_l = " + format_significant(b.c_l, 4) + " " + d.input_unit +
              ". Zhou–Wen's command crosses the band through tanh(k u̇_d): it jumps where u̇_d changes sign or "
              "starts from rest (the spikes), and sits mid-band while u_d rests.";
  return f;
}

namespace {

/// The models a params file records: its model_selection's candidates with their numbers,
/// else the file's own model. Labels as identify printed them.
std::vector<std::pair<std::string, ModelFile>> recorded_models(const ParamsInput& p) {
  std::vector<std::pair<std::string, ModelFile>> out;
  if (const nlohmann::json* c = detail::node_at(p.doc, {"model_selection", "candidates"}); c && c->is_array())
    for (const nlohmann::json& e : *c) {
      const nlohmann::json* numbers = detail::node_at(e, {"parameters"});
      if (numbers == nullptr || !numbers->is_object()) continue;
      nlohmann::json doc = *numbers;
      doc["units"] = {{"input", p.model.input_unit}, {"output", p.model.output_unit}};
      const std::string label = detail::str_at(e, {"label"}, detail::str_at(e, {"model"}));
      out.emplace_back(label, model_from_json(doc, p.path + ": model_selection: " + label, PiVariants::rate));
    }
  if (out.empty()) out.emplace_back(std::string(p.model.kind()) + " (this file)", p.model);
  return out;
}

}  // namespace

plot::Figure model_loops_figure(const LogInput& log, const ParamsInput& p,
                                std::vector<std::pair<std::string, double>>* rms) {
  plot::ModelLoopsData d;
  d.v = log.v;
  d.u = log.u;
  d.input_unit = p.model.input_unit;
  d.output_unit = p.model.output_unit;
  d.title = "Models over the measured loop of " + std::filesystem::path(log.path).filename().string();
  const std::string chosen = detail::str_at(p.doc, {"model_selection", "chosen"});
  // A rate PI runs at the log's mean sample period (as identify fitted it).
  for (const auto& [label, file] : recorded_models(p)) {
    const std::vector<double> u = file.model_over(log.t, log.path)->apply_from(log.v, log.u.front());
    double ss = 0.0;
    for (std::size_t i = 0; i < u.size(); ++i) ss += (u[i] - log.u[i]) * (u[i] - log.u[i]);
    const double r = std::sqrt(ss / static_cast<double>(u.size()));
    if (rms) rms->emplace_back(label, r);
    std::string name = label + ": rms " + format_significant(r, 3) + " " + d.output_unit;
    if (!chosen.empty() && (file.rate_pi() ? std::string("pi:rate") : std::string(file.kind())) == chosen)
      name += " (chosen)";
    d.models.push_back({name, log.v, u});
  }
  // The chosen model first: drawn solid, the others dashed.
  std::stable_partition(d.models.begin(), d.models.end(),
                        [](const plot::NamedSeries& m) { return m.label.find("(chosen)") != std::string::npos; });
  return plot::model_loops_figure(d);
}

plot::Figure pi_weights_figure(const ParamsInput& p) {
  const PiParams* pi = p.pi_params();
  if (pi == nullptr) throw DataError(p.path + ": not a PI file (\"model\": \"pi\"): no weights to draw");
  plot::PiWeightsData d;
  d.thresholds = pi->thresholds;
  d.weights = pi->weights;
  d.linear_gain = pi->linear_gain;
  d.input_unit = p.model.input_unit;
  d.output_unit = p.model.output_unit;
  if (const nlohmann::json* se = detail::node_at(p.doc, {"standard_errors", "weights"});
      se && se->is_array() && se->size() == d.weights.size())
    for (const nlohmann::json& x : *se) d.weight_errors.push_back(x.is_number() ? x.get<double>() : std::nan(""));
  d.title = "PI weights over the thresholds (" + std::filesystem::path(p.path).filename().string() + ")";
  return plot::pi_weights_figure(d);
}

plot::Figure cross_figure(const CrossInput& c, const std::string& colour_scale) {
  plot::CrossMatrixData d;
  d.fitted_on = c.fitted_on;
  d.scored_on = c.scored_on;
  d.rms = c.rms;
  d.unit = c.unit;
  d.colour_scale = colour_scale;
  if (!c.method.empty()) d.title = "Cross validation: each log's " + c.method + " fit scored on every log";
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (std::size_t i = 0; i < c.fitted_on.size(); ++i)
    for (std::size_t j = 0; j < c.scored_on.size(); ++j) {
      const double v = c.rms.at(i * c.scored_on.size() + j);
      if (c.fitted_on[i] == c.scored_on[j] || !std::isfinite(v)) continue;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  d.caption = "rms of simulated − measured output [" + c.unit + "], each log simulated from its own first output";
  if (hi >= lo)
    d.caption += "; on another log: " + format_significant(lo, 3) + " to " + format_significant(hi, 3) + " " + c.unit;
  return plot::cross_validation_figure(d);
}

plot::Figure sweep_figure(const SweepInput& s, const std::string& colour_scale) {
  plot::SweepGridData d;
  d.colour_scale = colour_scale;
  d.zeta = s.zeta;
  d.omega = s.omega;
  d.max_error = s.max_error;
  d.rms_error = s.rms_error;
  d.log_zeta = d.log_omega = s.log_spacing;
  d.best_lambda = s.cell_lambda;
  d.saturated.resize(s.saturation.size());
  for (std::size_t i = 0; i < s.saturation.size(); ++i) d.saturated[i] = s.saturation[i] > 0.0 ? 1 : 0;
  if (s.best) d.best = plot::SweepPointMark{s.best->zeta, s.best->omega};
  if (s.refined) d.refined = plot::SweepPointMark{s.refined->zeta, s.refined->omega};
  // The paper's setting (Section III.A: ζ 1, ω 50 rad/s) where the grid covers it.
  if (!s.zeta.empty() && !s.omega.empty() && s.zeta.front() <= 1.0 && s.zeta.back() >= 1.0 && s.omega.front() <= 50.0 &&
      s.omega.back() >= 50.0)
    d.paper = plot::SweepPointMark{1.0, 50.0};
  std::vector<std::string> parts;
  for (const auto& b : s.baselines)
    parts.push_back(b.name + " " + message_number(b.max_error) + " / " + message_number(b.rms_error));
  std::string caption;
  if (!parts.empty()) {
    caption = "Baselines (max / RMS error, deg): ";
    for (std::size_t i = 0; i < parts.size(); ++i) caption += (i ? ", " : "") + parts[i];
    caption += ".";
  }
  if (!s.lambda.empty()) {
    // Three axes on a two-axis map: each cell is its best λ (the summary lists each λ's best).
    std::string values;
    for (std::size_t i = 0; i < s.lambda.size(); ++i) values += (i ? ", " : "") + message_number(s.lambda[i]);
    caption += " Online RLS: each cell shows the smallest max error over the " + std::to_string(s.lambda.size()) +
               " forgetting factors λ ∈ {" + values + "} (and its RMS error), the right map the λ that gave it; the baselines are the fixed inverse.";
  }
  if (!s.plants.empty())
    caption += " Every run on " + std::to_string(s.plants.size()) +
               " plants: each cell and baseline is its worst plant (the summary lists each plant's error).";
  if (s.failed > 0) caption += " Grey cells: " + std::to_string(s.failed) + " failed runs.";
  // The boundary is drawn between saturated and unsaturated cells: said only where there is one.
  const auto some = [&](std::uint8_t v) { return std::find(d.saturated.begin(), d.saturated.end(), v) != d.saturated.end(); };
  if (some(1) && some(0))
    caption += " Dashed line: the actuator-limit boundary (the runs on its far side hit the torque limit).";
  else if (some(1))
    caption += " Every run hit the torque limit.";
  d.caption = caption;
  return plot::sweep_heatmap_figure(d);
}

}  // namespace cablelash::report
