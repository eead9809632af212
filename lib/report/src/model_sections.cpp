// The report's sections on a parameter file (backlash, PI, rate PI) and a trace (report_sections.hpp).
#include <algorithm>
#include <cmath>
#include <set>

#include "cablelash/core/format.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "json_at.hpp"
#include "report_sections.hpp"
#include "report_sources.hpp"
#if CABLELASH_REPORT_FIGURES
#include "cablelash/report/figures.hpp"
#endif

namespace cablelash::report::detail {

/// identify --model auto's record (model_selection): each candidate's rms on the fit part
/// and held out, the choice, and (with the log) every candidate's loop over the measured one.
void model_comparison(Markdown& md, Figures& figs, const ParamsInput& p, const LogInput* log) {
  const nlohmann::json& d = p.doc;
  const nlohmann::json* c = node_at(d, {"model_selection", "candidates"});
  const std::string unit = md_text(p.model.output_unit);
  if (c && c->is_array() && !c->empty()) {
    md.h3("Model comparison");
    const std::string chosen = str_at(d, {"model_selection", "chosen"});
    md.para("identify fitted each model on the first " + str_at(d, {"model_selection", "fit_samples"}) +
            " samples (to t = " + opt_num(num_at(d, {"model_selection", "split_time_s"})) + " s) and scored it on the " +
            str_at(d, {"model_selection", "held_out_samples"}) + " after them (held out, " +
            opt_num(num_at(d, {"model_selection", "holdout"})) + " of the time), each simulated from the log's first "
            "output; the choice: the " + md_text(str_at(d, {"model_selection", "rule"}, "lowest rms on the held-out part")) + ".");
    std::vector<std::vector<std::string>> rows;
    for (const nlohmann::json& e : *c) {
      const std::string model = str_at(e, {"model"});
      rows.push_back({md_text(str_at(e, {"label"}, model)), opt_num(num_at(e, {"rms_fit"})),
                      opt_num(num_at(e, {"rms_held_out"})), unit, model == chosen ? "**chosen**" : ""});
    }
    md.table({"model", "rms in-sample (fit part)", "rms held out", "unit", ""}, rows, {false, true, true, false, false});
  }
#if CABLELASH_REPORT_FIGURES
  if (log && (p.pi() || (c && c->is_array() && c->size() > 1)))
    figs.add(md, "fig-models.png",
             "Each model's loop (simulated over the log's input from its first output) over the measured loop; "
             "rms over the whole log in the legend",
             [&] { return model_loops_figure(*log, p); });
#else
  (void)figs;
  (void)log;
#endif
}

/// A Prandtl–Ishlinskii file: its operators, fit, model comparison and figures.
void pi_section(Markdown& md, Figures& figs, const ParamsInput& p, const LogInput* log) {
  const nlohmann::json& d = p.doc;
  const PiParams& pi = *p.pi_params();
  const RatePiParams* rate = p.model.rate_pi();
  const std::string iu = md_text(p.model.input_unit), ou = md_text(p.model.output_unit);
  md.h2(rate ? "Identified rate-dependent Prandtl–Ishlinskii model" : "Identified Prandtl–Ishlinskii model");
  md.para("From " + code(p.path) + ", method " + md_text(str_at(d, {"method"}, "nnls")) +
          (str_at(d, {"inputs", "file"}).empty() ? "" : ", on the log " + code(str_at(d, {"inputs", "file"}))) +
          ": u = g v + Σ w_i F_{r_i}[v] + d, " + std::to_string(pi.thresholds.size()) + " play operators" +
          (rate ? ", thresholds r_i (1 + β ρ / s) with ρ the input's speed over the last " +
                      num(rate->rate_window_s) + " s (before the sample)."
                : "."));
  const auto se = [&](const char* key) { return opt_num(num_at(d, {"standard_errors", key})); };
  std::vector<std::vector<std::string>> params = {
      {"linear gain g", num(pi.linear_gain), se("linear_gain"), ou + "/" + iu},
      {"offset d", num(pi.offset), se("offset"), ou},
      {"slope on a long stroke g + Σ w_i", num(p.model.at_zero_rate()->slope()), "", ou + "/" + iu}};
  if (rate) {
    params.push_back({"rate gain β", num(rate->rate_gain), se("rate_gain"), "1"});
    params.push_back({"rate scale s", num(rate->rate_scale), "", iu + "/s"});
    params.push_back({"rate window", num(rate->rate_window_s), "", "s"});
  }
  md.table({"parameter", "value", "standard error", "unit"}, params, {false, true, true, false});
  std::vector<std::vector<std::string>> ops;
  const nlohmann::json* wse = node_at(d, {"standard_errors", "weights"});
  for (std::size_t i = 0; i < pi.thresholds.size(); ++i) {
    std::string e = "–";
    if (wse && wse->is_array() && i < wse->size() && (*wse)[i].is_number()) e = num((*wse)[i].get<double>());
    ops.push_back({std::to_string(i + 1), num(pi.thresholds[i]), num(pi.weights[i]), e});
  }
  md.table({"operator", "threshold r_i [" + iu + "]", "weight w_i [" + ou + "/" + iu + "]", "standard error"}, ops,
           {true, true, true, true});
  if (d.contains("fit")) {
    md.h3("Fit");
    std::vector<std::vector<std::string>> rows = {
        {"RMS of u − PI(v) on the fit part (rms\\_simulation)", opt_num(num_at(d, {"fit", "rms_simulation"})), ou}};
    if (num_at(d, {"fit", "rms_held_out"}))
      rows.push_back({"RMS held out (rms\\_held\\_out)", opt_num(num_at(d, {"fit", "rms_held_out"})), ou});
    rows.push_back({"operators with weight > 0", str_at(d, {"fit", "active_operators"}), ""});
    md.table({"measure", "value", "unit"}, rows, {false, true, false});
  }
  model_comparison(md, figs, p, log);
#if CABLELASH_REPORT_FIGURES
  figs.add(md, "fig-pi-weights.png", "The PI's weights over its thresholds (± one standard error)",
           [&] { return pi_weights_figure(p); });
#endif
  command_block(md, "The parameter file", str_at(d, {"tool", "name"}), str_at(d, {"tool", "version"}), d,
                identify_command(d, p.path));
}

void params_section(Markdown& md, Figures& figs, const ParamsInput& p, const LogInput* log,
                    const std::vector<EvaluationInput>& runs) {
#if CABLELASH_REPORT_FIGURES
  // The inverses over the data's own range: the desired outputs', else the log's output.
  InverseShape shape;
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& r : runs)
    for (double x : r.u_d) lo = std::min(lo, x), hi = std::max(hi, x);
  shape.range_source = "the desired output's range";
  if (!(lo < hi) && log) {
    for (double x : log->u) lo = std::min(lo, x), hi = std::max(hi, x);
    shape.range_source = "the log's output range";
  }
  if (lo < hi && std::isfinite(lo) && std::isfinite(hi)) {
    shape.centre = 0.5 * (lo + hi);
    shape.amplitude = 0.5 * (hi - lo);
  } else {
    shape.range_source.clear();
  }
#else
  (void)runs;
#endif
  const nlohmann::json& d = p.doc;
  if (p.pi()) {
    pi_section(md, figs, p, log);
    return;
  }
  const std::string in_unit = p.params.input_unit, out_unit = p.params.output_unit;
  const std::string method = str_at(d, {"method"}).empty() ? "batch" : str_at(d, {"method"});
  md.h2("Identified backlash");
  md.para("From " + code(p.path) + ", method " + md_text(method) +
          (str_at(d, {"inputs", "file"}).empty() ? "" : ", on the log " + code(str_at(d, {"inputs", "file"}))) + ".");
  md.table({"parameter", "value", "standard error", "unit"},
           {{"m", num(p.params.params.m), opt_num(num_at(d, {"standard_errors", "m"})), md_text(out_unit + "/" + in_unit)},
            {"c_r", num(p.params.params.c_r), opt_num(num_at(d, {"standard_errors", "c_r"})), md_text(in_unit)},
            {"c_l", num(p.params.params.c_l), opt_num(num_at(d, {"standard_errors", "c_l"})), md_text(in_unit)},
            {"width c_r − c_l", num(p.params.params.width()), "", md_text(in_unit)}},
           {false, true, true, false});
  const bool windowed = d.contains("window") && d["window"].is_object();
  if (windowed)
    md.para("**These are the parameters of one window** (t " + opt_num(num_at(d, {"window", "t_from_s"})) + " to " +
            opt_num(num_at(d, {"window", "t_to_s"})) + " s, the last of " + str_at(d, {"window", "of"}) +
            "); the parameters change along the log where the windows differ (the window table: the parameter "
            "file's \"windows\", or its --trace CSV). Over the whole log these parameters give an RMS of " +
            opt_num(num_at(d, {"fit_whole_log", "rms_simulation"})) + " " + md_text(out_unit) + " against " +
            opt_num(num_at(d, {"fit_whole_log", "rms_linear"})) + " of the best straight line.");
  model_comparison(md, figs, p, log);
  const std::string over = windowed ? "over its window" : "over the whole log";
  if (d.contains("fit")) {
    md.h3("Fit");
    md.table({"measure", "value", "unit"},
             {{"RMS of u − B(v) " + over + " (rms\\_simulation)", opt_num(num_at(d, {"fit", "rms_simulation"})), md_text(out_unit)},
              {"RMS of the regression on moving samples (rms\\_regression)", opt_num(num_at(d, {"fit", "rms_regression"})), md_text(out_unit)},
              {"RMS of the best constant-gain line " + over + " (rms\\_linear)", opt_num(num_at(d, {"fit", "rms_linear"})), md_text(out_unit)}},
             {false, true, false});
  }
  if (d.contains("samples"))
    md.table({"samples", "total", "moving up", "moving down", "still"},
             {{"count", str_at(d, {"samples", "total"}), str_at(d, {"samples", "moving_up"}),
               str_at(d, {"samples", "moving_down"}), str_at(d, {"samples", "still"})}},
             {false, true, true, true, true});
  if (d.contains("solver") && d["solver"].is_object()) {
    md.h3("Solver");
    std::vector<std::vector<std::string>> rows;
    for (const char* k : {"solver", "version", "termination", "iterations", "initial_cost", "final_cost", "residuals",
                          "time_s", "message"})
      if (d["solver"].contains(k)) rows.push_back({md_text(k), md_text(str_at(d, {"solver", k}))});
    md.table({"item", "value"}, rows);
  }
#if CABLELASH_REPORT_FIGURES
  if (log) {
    figs.add(md, "fig-loop.png", "Backlash loop: measured output against motor angle, moving samples coloured, the identified B",
             [&] { return loop_figure(*log, &p); });
    figs.add(md, "fig-residuals.png", "Residuals of the identification over time and as a histogram",
             [&] { return residuals_figure(*log, p); });
  }
  figs.add(md, "fig-inverses.png", "Inverse characteristics on one triangle cycle over the data's range: exact, Zhou–Wen and smooth",
           [&] { return inverses_figure(p, shape); });
#else
  (void)figs;
  (void)log;
#endif
  command_block(md, "The parameter file", str_at(d, {"tool", "name"}), str_at(d, {"tool", "version"}), d,
                identify_command(d, p.path));
  if (log && log->meta)
    command_block(md, "The log " + code(log->path), str_at(*log->meta, {"tool"}), str_at(*log->meta, {"version"}),
                  *log->meta, simulate_command(*log->meta));
}

void trace_section(Markdown& md, Figures& figs, const TraceInput& tr, const ParamsInput* params) {
  const bool windowed = tr.method == "windowed";
  md.h2(windowed ? "Windowed re-fit" : "Recursive least squares");
  const std::size_t last = tr.t.size() - 1;
  md.para("From " + code(tr.path) + ": " + std::to_string(tr.t.size()) + " estimates from t = " + num(tr.t.front()) +
          " s to " + num(tr.t.back()) + " s.");
  std::vector<std::vector<std::string>> rows = {
      {"m", num(tr.m[last]), tr.sd_m.empty() ? "–" : num(tr.sd_m[last])},
      {"c_r", num(tr.c_r[last]), tr.sd_c_r.empty() ? "–" : num(tr.sd_c_r[last])},
      {"c_l", num(tr.c_l[last]), tr.sd_c_l.empty() ? "–" : num(tr.sd_c_l[last])},
      {"trace of P", num(tr.covariance_trace[last]), ""}};
  if (params && params->pi()) params = nullptr;  // a PI has no m, c_r, c_l to set beside the estimates
  if (params) {
    rows[0].push_back(num(params->params.params.m));
    rows[1].push_back(num(params->params.params.c_r));
    rows[2].push_back(num(params->params.params.c_l));
    rows[3].push_back("");
  }
  std::vector<std::string> head = {windowed ? "last window" : "final estimate", "value", "standard deviation"};
  if (params) head.push_back("identified (params)");
  md.table(head, rows, {false, true, true, true});
  if (windowed) {
    // The windows themselves (at most 20 rows, evenly picked, the last always).
    std::vector<std::vector<std::string>> w;
    const std::size_t n = tr.t.size(), shown = std::min<std::size_t>(n, 20);
    for (std::size_t k = 0; k < shown; ++k) {
      const std::size_t i = shown == 1 ? last : k * last / (shown - 1);
      w.push_back({num(tr.t_from[i]), num(tr.t[i]), num(tr.m[i]), num(tr.c_r[i]), num(tr.c_l[i])});
    }
    md.para(n > shown ? std::to_string(shown) + " of the " + std::to_string(n) + " windows (all in " + code(tr.path) + "):"
                      : "Every window:");
    md.table({"t_from [s]", "t_to [s]", "m", "c_r", "c_l"}, w, {true, true, true, true, true});
  }
#if CABLELASH_REPORT_FIGURES
  figs.add(md, "fig-rls.png",
           windowed ? "Windowed re-fit: m, c_r, c_l of each window at its end, and the trace of their covariance"
                    : "RLS estimates of m, c_r, c_l over time and the trace of the covariance",
           [&] { return rls_figure(tr, params); });
#else
  (void)figs;
#endif
}

}  // namespace cablelash::report::detail
