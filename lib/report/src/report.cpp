#include "cablelash/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/io/output_set.hpp"
#include "json_at.hpp"
#include "cablelash/report/html.hpp"
#include "cablelash/report/inputs.hpp"
#if CABLELASH_REPORT_SWEEP
#include "cablelash/report/sweep_input.hpp"
#endif
#if CABLELASH_REPORT_FIGURES
#include "cablelash/plot/render.hpp"
#include "cablelash/report/figures.hpp"
#endif

namespace cablelash::report {

namespace fs = std::filesystem;

bool report_has_figures() noexcept { return CABLELASH_REPORT_FIGURES != 0; }

void ReportRequest::validate() const {
  if (!params && !trace && !sweep && evaluations.empty() && !log)
    throw FieldError(Problem{"inputs", "", "give at least one"});
  if (output_dir.empty()) throw FieldError(Problem{"output_dir", "", "is required"});
  if (colour_scale != "auto" && colour_scale != "lin" && colour_scale != "log")
    throw FieldError(Problem{"colour_scale", colour_scale, "must be auto, lin or log"});
  if (dpi != 0.0 && !(dpi >= 20.0 && dpi <= 1200.0))
    throw FieldError(Problem{"dpi", message_number(dpi), "must be in [20, 1200]"});
  if ((width_px != 0 || height_px != 0) && !(width_px >= 100 && height_px >= 100 && width_px <= 20000 && height_px <= 20000))
    throw FieldError(Problem{"size", std::to_string(width_px) + "x" + std::to_string(height_px),
                             "must be WIDTHxHEIGHT, each in [100, 20000] px"});
  if (!(settle_s >= 0.0) || !std::isfinite(settle_s))
    throw UsageError("report: settle_s must be a finite number >= 0, got " + message_number(settle_s));
#if !CABLELASH_REPORT_SWEEP
  if (sweep) throw FieldError(Problem{"sweep", "", "needs a build with the eval module"});
#endif
}

namespace {

using detail::error_unit_at;
using detail::metric_at;
using detail::node_at;
using detail::num_at;
using detail::str_at;

// ---- Markdown pieces. Text from files goes into code spans or is backslash-escaped
// (Markdown escaping, not HTML: cmark escapes for HTML).

std::string md_text(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string_view("\\`*_[]{}<>#|!~").find(c) != std::string_view::npos) out += '\\';
    out += c;
  }
  return out;
}

std::string code(const std::string& s) {
  std::size_t run = 0, longest = 0;
  for (char c : s) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  const std::string fence(longest + 1, '`');
  const bool pad = !s.empty() && (s.front() == '`' || s.back() == '`');
  return fence + (pad ? " " : "") + s + (pad ? " " : "") + fence;
}

std::string code_block(const std::string& s, const std::string& lang = "sh") {
  std::size_t run = 0, longest = 2;
  for (char c : s) {
    run = c == '`' ? run + 1 : 0;
    longest = std::max(longest, run);
  }
  const std::string fence(longest + 1, '`');
  return fence + lang + "\n" + s + "\n" + fence + "\n";
}

std::string num(double v) { return message_number(v); }


std::string opt_num(const std::optional<double>& v, double scale = 1.0) { return v ? num(*v * scale) : "–"; }

class Markdown {
 public:
  void h1(const std::string& s) { out_ << "# " << s << "\n\n"; }
  void h2(const std::string& s) {
    out_ << "## " << s << "\n\n";
    sections.push_back(s);
  }
  void h3(const std::string& s) { out_ << "### " << s << "\n\n"; }
  void para(const std::string& s) { out_ << s << "\n\n"; }
  void raw(const std::string& s) { out_ << s; }
  /// A table; `numeric` marks right-aligned columns.
  void table(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows,
             const std::vector<bool>& numeric = {}) {
    out_ << "|";
    for (const auto& h : head) out_ << " " << h << " |";
    out_ << "\n|";
    for (std::size_t i = 0; i < head.size(); ++i) out_ << (i < numeric.size() && numeric[i] ? "---:|" : "---|");
    out_ << "\n";
    for (const auto& r : rows) {
      out_ << "|";
      for (const auto& c : r) out_ << " " << (c.empty() ? " " : c) << " |";
      out_ << "\n";
    }
    out_ << "\n";
  }
  void image(const std::string& alt, const std::string& file) { out_ << "![" << md_text(alt) << "](" << file << ")\n\n"; }
  [[nodiscard]] std::string str() const { return out_.str(); }
  std::vector<std::string> sections;

 private:
  std::ostringstream out_;
};

struct PendingFigure {
  std::string file;     // name inside the output dir
  std::string alt;
  std::vector<std::uint8_t> png;
};

/// Draws a figure now (so a failure happens before anything is written).
class Figures {
 public:
  Figures(bool on, double dpi, int width_px, int height_px) : on_(on), dpi_(dpi), width_(width_px), height_(height_px) {}
#if CABLELASH_REPORT_FIGURES
  void add(Markdown& md, const std::string& file, const std::string& alt, const std::function<plot::Figure()>& make) {
    if (!on_) return;
    plot::Figure f = make();
    if (width_ > 0 && height_ > 0) {
      f.width_px = width_;
      f.height_px = height_;
    }
    if (dpi_ > 0) {
      // The same physical size at another resolution, unless the size is given.
      if (width_ <= 0) {
        f.width_px = static_cast<int>(f.width_px * dpi_ / f.dpi);
        f.height_px = static_cast<int>(f.height_px * dpi_ / f.dpi);
      }
      f.dpi = dpi_;
    }
    list.push_back({file, alt, plot::encode_png(plot::render(f))});
    md.image(alt, file);
  }
#endif
  std::vector<PendingFigure> list;

 private:
  bool on_;
  double dpi_;
  int width_, height_;
};

std::string plant_model_of(const nlohmann::json& meta);

std::string paper_max_error(const EvaluationInput& run) {
  // The paper's Laprotek experiment, Section III.A (Fig. 5): about 2°, 1° and 0.2°
  // (smooth at ζ 1, ω 50 rad/s), only for a run on the bundled scenario as bundled.
  if (!run.meta || provenance_from_json(*run.meta).bundled_scenario != "laprotek") return "";
  // The paper's experiment is the backlash behind the scenario's motor, in degrees: not a
  // PI's model plant, an ideal servo (--servo) or an identified actuator (issue 28).
  const nlohmann::json& m = *run.meta;
  const std::string model = plant_model_of(m);
  if ((!model.empty() && model != "backlash") || m.contains("servo") || m.contains("actuator_model") ||
      str_at(m, {"units", "output"}, "deg") != "deg")
    return "";
  if (run.label == "none") return "≈ 2";
  if (run.label == "exact") return "≈ 1";
  if (is_papers_smooth(run)) return "≈ 0.2";
  return "";
}

/// The command that made a file: as it recorded it (argv and folder), else reconstructed.
void command_block(Markdown& md, const std::string& what, const std::string& tool, const std::string& version,
                   const nlohmann::json& doc, const std::string& reconstructed) {
  const std::string recorded = recorded_command(doc);
  if (recorded.empty() && reconstructed.empty()) return;
  md.para(what + " was made by " + md_text(tool.empty() ? "cablelash" : tool) +
          (version.empty() ? "" : " " + md_text(version)) +
          (recorded.empty() ? "; the command, reconstructed from its metadata (the file records no command line):"
                            : "; the command as it ran, in its folder:"));
  md.raw(code_block(recorded.empty() ? reconstructed : recorded));
  md.raw("\n");
}

/// What each input was made from (its recorded hashes), for the mixed-inputs check and
/// the source labels.
struct Source {
  std::string path;
  Provenance p;
};

std::string short_hash(const std::string& h) { return h.substr(0, 8); }

/// DataError when two sources name different parameters (or scenarios), unless allowed.
/// Returns whether the inputs are mixed.
bool check_mixed(const std::vector<Source>& sources, bool allow) {
  bool mixed = false;
  auto check = [&](const char* what, std::string Provenance::*key) {
    const Source* first = nullptr;
    for (const Source& s : sources) {
      if ((s.p.*key).empty()) continue;
      if (!first) {
        first = &s;
      } else if (s.p.*key != first->p.*key) {
        mixed = true;
        if (!allow)
          throw DataError("report: " + first->path + " and " + s.path + " were made from different " + what + " (" +
                          std::string(what == std::string("parameters") ? "params_hash " : "scenario_hash ") +
                          first->p.*key + " and " + s.p.*key +
                          "); give --allow-mixed to report them side by side, each row labelled with its source");
      }
    }
  };
  check("parameters", &Provenance::params_hash);
  check("scenarios", &Provenance::scenario_hash);
  return mixed;
}

/// "params 1a2b3c4d, scenario laprotek (5e6f7a8b)": a row's source where inputs are mixed.
std::string source_label(const nlohmann::json* doc) {
  if (!doc) return "–";
  const Provenance p = provenance_from_json(*doc);
  std::string scenario = str_at(*doc, {"scenario", "name"});
  std::string out = p.params_hash.empty() ? "params –" : "params " + short_hash(p.params_hash);
  out += ", scenario " + (scenario.empty() ? std::string("–") : scenario);
  if (!p.scenario_hash.empty()) out += " " + short_hash(p.scenario_hash);
  if (!p.bundled_scenario.empty()) out += " (bundled)";
  return out;
}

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

struct RunRow {
  const EvaluationInput* run;
  double max_error, rms_error, max_tracking;
  std::optional<double> peak_torque, saturation;
};

void evaluation_section(Markdown& md, Figures& figs, const std::vector<EvaluationInput>& runs, double settle_s,
                        const std::optional<EstimatesInput>& estimates, bool mixed, std::optional<double> from_s) {
  md.h2("Inverses compared");
  std::vector<RunRow> rows;
  bool computed = false;
  for (const auto& r : runs) {
    RunRow row{&r, 0, 0, 0, std::nullopt, std::nullopt};
    if (r.metrics) {
      // A metric's key names its unit: "_deg" only in degrees ("max_tracking" in mm).
      auto metric = [&](const char* deg, const char* other) {
        return num_at(*r.metrics, {deg}).value_or(num_at(*r.metrics, {other}).value_or(NAN));
      };
      row.max_error = metric("max_error_deg", "max_error");
      row.rms_error = metric("rms_error_deg", "rms_error");
      row.max_tracking = metric("max_tracking_deg", "max_tracking");
      row.peak_torque = num_at(*r.metrics, {"peak_torque_Nm"});
      row.saturation = num_at(*r.metrics, {"saturation_fraction"});
    } else {
      const RunMetrics m = metrics_of(r, settle_s);
      row.max_error = m.max_error;
      row.rms_error = m.rms_error;
      row.max_tracking = m.max_tracking;
      computed = true;
    }
    rows.push_back(row);
  }
  // The paper's numbers only beside runs on its bundled Laprotek scenario, unmodified.
  bool papers = false;
  for (const auto& row : rows) papers = papers || !paper_max_error(*row.run).empty();
  // The columns' units: the runs' own (evaluate's metrics record them); a run in other
  // units than the first one's carries its unit in its cells.
  auto unit_of = [](const EvaluationInput& r, const char* key) {
    const std::string u = r.meta ? str_at(*r.meta, {"units", key}) : "";
    return u.empty() ? std::string("deg") : u;
  };
  const std::string out_unit = rows.empty() ? "deg" : unit_of(*rows.front().run, "output");
  const std::string in_unit = rows.empty() ? "deg" : unit_of(*rows.front().run, "input");
  std::vector<std::vector<std::string>> table;
  for (const auto& row : rows) {
    const std::string ou = unit_of(*row.run, "output"), iu = unit_of(*row.run, "input");
    const std::string out_suffix = ou == out_unit ? "" : " " + md_text(ou), in_suffix = iu == in_unit ? "" : " " + md_text(iu);
    std::vector<std::string> cells = {md_text(row.run->label), md_text(row.run->settings), num(row.max_error) + out_suffix,
                                      num(row.rms_error) + out_suffix, num(row.max_tracking) + in_suffix,
                                      opt_num(row.peak_torque), opt_num(row.saturation, 100.0)};
    if (papers) cells.push_back(paper_max_error(*row.run));
    if (mixed) cells.push_back(md_text(source_label(row.run->meta ? &*row.run->meta : nullptr)));
    table.push_back(cells);
  }
  std::vector<std::string> columns = {"inverse", "settings", "max error [" + md_text(out_unit) + "]",
                                      "RMS error [" + md_text(out_unit) + "]", "max \\|v − θm\\| [" + md_text(in_unit) + "]",
                                      "peak torque [N m]", "saturated [%]"};
  std::vector<bool> right = {false, false, true, true, true, true, true};
  if (papers) {
    columns.push_back("paper max error [deg]");
    right.push_back(true);
  }
  if (mixed) {
    columns.push_back("source (--allow-mixed)");
    right.push_back(false);
  }
  md.table(columns, table, right);
  if (computed)
    md.para("Runs without a metrics file: metrics from their series for t ≥ " + num(settle_s) + " s.");
  md.para(std::string("Error = u_d − u (desired minus measured output).") +
          (papers ? " The paper's column is Section III.A (Fig. 5), shown for runs on the bundled Laprotek scenario "
                    "as bundled."
                  : ""));
  if (mixed)
    md.para("**These runs were made from different parameters or scenarios** (the report was asked to show them "
            "together with --allow-mixed): compare rows only within one source.");
  // Solver statistics, every key any run recorded.
  std::set<std::string> keys;
  auto stats_of = [](const EvaluationInput& r) -> const nlohmann::json* {
    if (r.metrics && r.metrics->contains("solver") && (*r.metrics)["solver"].is_object()) return &(*r.metrics)["solver"];
    if (r.meta && r.meta->contains("solver") && (*r.meta)["solver"].contains("statistics"))
      return &(*r.meta)["solver"]["statistics"];
    return nullptr;
  };
  for (const auto& r : runs)
    if (const auto* s = stats_of(r))
      for (const auto& [k, v] : s->items())
        if (v.is_number()) keys.insert(k);
  if (!keys.empty()) {
    md.h3("Solver statistics (CVODE)");
    std::vector<std::string> head = {"inverse"};
    for (const auto& k : keys) head.push_back(md_text(k));
    std::vector<std::vector<std::string>> t;
    for (const auto& r : runs) {
      std::vector<std::string> row = {md_text(r.label)};
      const auto* s = stats_of(r);
      for (const auto& k : keys) row.push_back(s && s->contains(k) ? num((*s)[k].get<double>()) : "–");
      t.push_back(row);
    }
    std::vector<bool> numeric(head.size(), true);
    numeric[0] = false;
    md.table(head, t, numeric);
  }
#if CABLELASH_REPORT_FIGURES
  figs.add(md, "fig-tracking.png", "Tracking error of each inverse over time, zoomed at a direction change",
           [&] { return tracking_figure(runs, from_s); });
  figs.add(md, "fig-motor.png", "Motor command and motor angle around the direction change",
           [&] { return motor_figure(runs); });
  const auto best = std::min_element(rows.begin(), rows.end(),
                                     [](const RunRow& a, const RunRow& b) { return a.max_error < b.max_error; });
  figs.add(md, "fig-trajectory.png", "Desired and measured output of the best run, error on the right axis",
           [&] { return trajectory_figure(*best->run, from_s); });
  if (estimates)
    figs.add(md, "fig-adaptive.png", "Tracking error of each run and the online RLS estimates of the inverse over time",
             [&] { return adaptive_figure(runs, estimates); });
#else
  (void)figs;
  (void)estimates;
  (void)from_s;
#endif
  for (const auto& r : runs) {
    if (!r.meta) continue;
    std::string cmd = evaluate_command(*r.meta);
    if (cmd.empty()) cmd = simulate_command(*r.meta);
    command_block(md, "The run " + code(r.path), str_at(*r.meta, {"tool"}), str_at(*r.meta, {"version"}), *r.meta, cmd);
  }
}

#if CABLELASH_REPORT_SWEEP
/// `cablelash sweep` as its table's settings record it.
std::string sweep_command(const SweepInput& s) {
  const nlohmann::json& st = s.settings;
  const std::string scenario = str_at(st, {"scenario", "name"});
  if (scenario.empty()) return "";
  std::string c = "cablelash sweep";
  if (s.summary) {
    const std::string params = str_at(*s.summary, {"params_file"});
    if (!params.empty()) c += " --params " + params;
  }
  c += " --scenario " + scenario;
  if (const std::string tr = str_at(st, {"desired", "source", "trajectory"}); !tr.empty()) {
    c += " --trajectory '" + tr + "'";
    if (const std::string d = str_at(st, {"desired", "source", "duration_s"}); !d.empty()) c += " --duration " + d;
  } else if (const std::string f = str_at(st, {"desired", "source", "file"}); !f.empty()) {
    c += " --desired " + f;
  }
  auto axis = [&](const char* key) {
    return str_at(st, {"grid", key, "lo"}) + ":" + str_at(st, {"grid", key, "hi"}) + ":" + str_at(st, {"grid", key, "n"});
  };
  c += " --zeta " + axis("zeta") + " --omega " + axis("omega_rad_s");
  if (!s.lambda.empty()) {
    c += " --adaptive rls --forgetting ";
    for (std::size_t i = 0; i < s.lambda.size(); ++i) c += (i ? "," : "") + message_number(s.lambda[i]);
    if (const std::string m = str_at(st, {"adaptive", "initial_deg", "m"}); !m.empty())
      c += " --initial-guess " + m + "," + str_at(st, {"adaptive", "initial_deg", "c_r"}) + "," +
           str_at(st, {"adaptive", "initial_deg", "c_l"});
    if (const std::string r = str_at(st, {"adaptive", "update_rate_hz"}); !r.empty() && r != "10") c += " --update-rate " + r;
  }
  if (str_at(st, {"grid", "spacing"}) == "log") c += " --spacing log";
  if (const std::string plant = str_at(st, {"plant"}); !plant.empty() && plant != "backlash") c += " --plant " + plant;
  if (st.contains("plants") && st.at("plants").is_array()) {
    std::string list;
    for (const auto& p : st.at("plants")) list += (list.empty() ? "params:" : ",params:") + str_at(p, {"file"});
    c += " --plant " + list;
  }
  c += " -o " + s.table_path;
  if (!s.summary_path.empty()) c += " --summary " + s.summary_path;
  if (s.refined) c += " --refine";
  return c;
}

void sweep_section(Markdown& md, Figures& figs, const SweepInput& s, bool mixed, const std::string& colour_scale) {
  md.h2(s.lambda.empty() ? "Sweep of the smooth inverse over ζ and ω"
                         : "Sweep of the smooth inverse with online RLS over ζ, ω and λ");
  md.para("From " + code(s.table_path) + (s.summary_path.empty() ? "" : " and " + code(s.summary_path)) + ": " +
          std::to_string(s.zeta.size()) + " ζ × " + std::to_string(s.omega.size()) + " ω (" +
          (s.log_spacing ? "log" : "linear") + " spacing)" +
          (s.lambda.empty() ? std::string()
                            : ", online RLS with " + std::to_string(s.lambda.size()) +
                                  " forgetting factors λ (each ζ/ω cell of the figure: its best λ)") +
          ", " + std::to_string(s.failed) + " failed runs; objective " + code(s.metric) +
          (s.plants.empty() ? std::string()
                            : "; every run on " + std::to_string(s.plants.size()) +
                                  " plants, each cell and baseline showing its worst plant") +
          ".");
  // The errors' unit: the settings' output unit (a sweep of a drive in mm), else deg.
  const std::string eu = "[" + md_text(str_at(s.settings, {"units", "output"}, "deg")) + "]";
  const auto metric = [](const nlohmann::json& row, const char* name) -> std::optional<double> {
    const nlohmann::json* m = node_at(row, {"metrics"});
    return m ? metric_at(*m, name) : std::nullopt;
  };
  std::vector<std::vector<std::string>> rows;
  auto add = [&](const std::string& what, const SweepRunValue& v) {
    rows.push_back({md_text(what), md_text(v.name), v.zeta > 0 ? num(v.zeta) : "", v.omega > 0 ? num(v.omega) : "",
                    num(v.max_error), num(v.rms_error), num(100.0 * v.saturation), md_text(v.status)});
  };
  if (s.best) add("best on the grid", *s.best);
  if (s.refined) add("refined", *s.refined);
  for (const auto& b : s.baselines) add("baseline", b);
  md.table({"", "run", "ζ [-]", "ω [rad/s]", "max error " + eu, "RMS error " + eu, "saturated [%]", "status"}, rows,
           {false, false, true, true, true, true, true, false});
  if (const nlohmann::json* over = s.summary ? node_at(*s.summary, {"best", "over_plants", "plants"}) : nullptr;
      over && over->is_array()) {
    // Each plant's error at the chosen point (the choice: the worst plant's or the mean).
    std::vector<std::vector<std::string>> t;
    for (const auto& p : *over)
      t.push_back({md_text(str_at(p, {"file"})), md_text(str_at(p, {"model"})),
                   opt_num(metric(p, "max_error")), opt_num(metric(p, "rms_error")),
                   md_text(str_at(p, {"status"}))});
    md.para("The best point on each plant (chosen by the " + md_text(str_at(*s.summary, {"best", "over_plants", "objective"})) +
            " over them):");
    md.table({"plant", "model", "max error " + eu, "RMS error " + eu, "status"}, t, {false, false, true, true, false});
  }
  if (s.summary) {
    if (const nlohmann::json* edge = node_at(*s.summary, {"best_on_edge", "message"}); edge && edge->is_string())
      md.para("**The best grid point lies on an edge of the grid:** " + md_text(edge->get<std::string>()) + ".");
    if (const nlohmann::json* g = node_at(*s.summary, {"grid_without_effect", "message"}); g && g->is_string())
      md.para("**The sweep cannot choose ζ or ω for this model:** " + md_text(g->get<std::string>()) + ".");
  }
  if (const nlohmann::json* c = s.summary ? node_at(*s.summary, {"confirmation"}) : nullptr; c && c->is_object()) {
    // Both rankings: the screening plant's and the confirming plant's.
    const std::string sp = str_at(*c, {"screening_plant"}), cp = str_at(*c, {"plant"});
    md.h3("Confirmed on the " + md_text(cp) + " plant");
    std::vector<std::vector<std::string>> t;
    for (const auto& p : (*c)["points"]) {
      const nlohmann::json* cr = node_at(p, {"confirmed_rank"});
      t.push_back({num(p.value("zeta", 0.0)), num(p.value("omega_rad_s", 0.0)), str_at(p, {"screening_rank"}),
                   opt_num(node_at(p, {"screening"}) ? metric(p["screening"], "max_error") : std::nullopt),
                   cr && cr->is_number() ? str_at(p, {"confirmed_rank"}) : "not feasible",
                   opt_num(node_at(p, {"confirmed"}) ? metric(p["confirmed"], "max_error") : std::nullopt),
                   opt_num(node_at(p, {"confirmed"}) ? metric(p["confirmed"], "rms_error") : std::nullopt),
                   opt_num(num_at(p, {"confirmed", "metrics", "saturation_fraction"}), 100.0)});
    }
    md.table({"ζ [-]", "ω [rad/s]", "rank on " + md_text(sp), "max error on " + md_text(sp) + " " + eu,
              "rank on " + md_text(cp), "max error on " + md_text(cp) + " " + eu, "RMS on " + md_text(cp) + " " + eu,
              "saturated on " + md_text(cp) + " [%]"},
             t, {true, true, true, true, true, true, true, true});
    std::vector<std::vector<std::string>> b;
    for (const auto& x : (*c)["baselines"])
      b.push_back({md_text(str_at(x, {"inverse"})), opt_num(metric(x, "max_error")),
                   opt_num(metric(x, "rms_error")), opt_num(num_at(x, {"ratio_to_best"}))});
    if (!b.empty())
      md.table({"baseline on " + md_text(cp), "max error " + eu, "RMS error " + eu, "ratio to the confirmed best"}, b,
               {false, true, true, true});
    md.para("The recommendation is the best confirmed run (rank 1 on " + md_text(cp) + "), whatever its rank on " +
            md_text(sp) + ".");
  }
  if (mixed) {
    nlohmann::json doc = {{"provenance", s.provenance}, {"scenario", s.settings.value("scenario", nlohmann::json::object())}};
    md.para("Source of this sweep (--allow-mixed): " + md_text(source_label(&doc)) + ".");
  }
  command_block(md, "The sweep", "cablelash sweep", str_at(s.settings, {"version"}),
                nlohmann::json{{"provenance", s.provenance}}, sweep_command(s));
#if CABLELASH_REPORT_FIGURES
  figs.add(md, "fig-sweep.png", "Maximum and RMS tracking error over ζ and ω", [&] { return sweep_figure(s, colour_scale); });
#else
  (void)figs;
  (void)colour_scale;
#endif
}
#endif

/// The model a run's model plant ran, from its metrics: "backlash", "pi", "pi:rate"; or
/// "" (no metrics, or another plant). A PI file's "backlash" plant is its own PI.
std::string plant_model_of(const nlohmann::json& meta) {
  if (str_at(meta, {"plant"}) != "backlash") return "";
  if (const nlohmann::json* pm = node_at(meta, {"plant_model"}); pm && pm->is_object())
    return str_at(*pm, {"model"}) == "pi" && str_at(*pm, {"params", "variant"}) == "rate" ? "pi:rate"
                                                                                         : str_at(*pm, {"model"});
  if (str_at(meta, {"model"}) == "pi") return str_at(meta, {"pi", "variant"}) == "rate" ? "pi:rate" : "pi";
  return "backlash";
}

/// The plant as the report names it: a PI's model plant by its model, not "backlash".
std::string plant_label(const std::string& plant, const nlohmann::json* meta) {
  if (!meta || plant != "backlash") return plant;
  const std::string model = plant_model_of(*meta);
  if (node_at(*meta, {"plant_model"})) return "params:" + str_at(*meta, {"plant_model", "file"}) + " (" + model + ")";
  return model == "backlash" || model.empty() ? plant : model + " (the params' own model)";
}

/// What a sweep's model plant ran, from its settings (as plant_model_of for a run):
/// "backlash", "pi", "pi:rate", a plant file's model; "" for another plant or many plants.
std::string params_model_of(const nlohmann::json& p) {
  return str_at(p, {"model"}) == "pi" && str_at(p, {"variant"}) == "rate" ? std::string("pi:rate")
                                                                         : str_at(p, {"model"}, "backlash");
}

std::string sweep_plant_model(const nlohmann::json& settings) {
  if (str_at(settings, {"plant"}) != "backlash" || settings.contains("plants")) return "";
  const auto model_of = params_model_of;
  if (const nlohmann::json* pm = node_at(settings, {"plant_model", "params"}); pm && pm->is_object()) return model_of(*pm);
  if (const nlohmann::json* pi = node_at(settings, {"pi"}); pi && pi->is_object()) return model_of(*pi);
  return "backlash";
}

/// A sweep's plant as the report names it (plant_label for a run): a PI's model plant by
/// its model, a plant file by its name, many plants by theirs; "" for the settings' plant.
std::string sweep_plant_label(const nlohmann::json& settings) {
  if (const nlohmann::json* ps = node_at(settings, {"plants"}); ps && ps->is_array()) {
    std::string list;
    for (const auto& p : *ps)
      list += (list.empty() ? "" : ", ") + ("params:" + str_at(p, {"file"})) + " " +
              (node_at(p, {"params"}) ? params_model_of(p["params"]) : std::string("–"));
    return std::to_string(ps->size()) + " model plants (" + list + ")";
  }
  const std::string model = sweep_plant_model(settings);
  if (node_at(settings, {"plant_model"})) return "params:" + str_at(settings, {"plant_model", "file"}) + " (" + model + ")";
  return model == "backlash" || model.empty() ? "" : model + " (the params' own model)";
}

/// The answer first: which inverse to use, how well it tracks, against what, within which
/// limits, on which plant; the parameters it rests on; what this report does not know.
struct Answer {
  std::string inverse, settings, plant, from;     // from: "sweep (confirmed on cable)", "run FILE"
  std::string plant_model;                        // what the model plant ran (plant_model_of), "" if unknown
  std::string plant_shown;                        // the plant as shown (plant_label), "" for `plant`
  std::optional<double> zeta, omega, max_error, rms_error, saturation, peak_torque;
  std::optional<double> none_max, exact_max;      // the baselines' max error on the same plant
  std::string limits;                             // the sweep's objective constraints
  std::string unit = "deg";                       // the errors' unit (the output's)
};

void answer_section(Markdown& md, const std::optional<ParamsInput>& params, const std::vector<EvaluationInput>& runs,
                    const nlohmann::json* summary, const nlohmann::json* sweep_settings) {
  Answer a;
  // A row's metric in its own unit (a summary row or a confirmed run: {"metrics": ...}).
  const auto row_metric = [](const nlohmann::json& row, const char* name) -> std::optional<double> {
    const nlohmann::json* m = node_at(row, {"metrics"});
    return m ? metric_at(*m, name) : std::nullopt;
  };
  const auto row_unit = [](const nlohmann::json& row) {
    const nlohmann::json* m = node_at(row, {"metrics"});
    return m ? error_unit_at(*m) : std::string("deg");
  };
  const EvaluationInput* best_run = nullptr;
  for (const auto& r : runs) {
    if (!r.metrics || r.label == "none") continue;
    const double e = metric_at(*r.metrics, "max_error").value_or(INFINITY);
    if (!best_run || e < metric_at(*best_run->metrics, "max_error").value_or(INFINITY)) best_run = &r;
  }
  if (summary && summary->contains("recommended") && (*summary)["recommended"].contains("run") &&
      (*summary)["recommended"]["run"].is_object()) {
    const nlohmann::json& rec = (*summary)["recommended"];
    const nlohmann::json& run = rec["run"];
    a.inverse = "smooth";
    a.zeta = num_at(run, {"zeta"});
    a.omega = num_at(run, {"omega_rad_s"});
    a.plant = str_at(rec, {"plant"});
    a.from = str_at(rec, {"from"}) == "confirmed" ? "the sweep's best, confirmed on the " + a.plant + " plant"
                                                  : "the sweep's best on the " + a.plant + " plant (not confirmed on another plant)";
    a.max_error = row_metric(run, "max_error");
    a.unit = row_unit(run);
    a.rms_error = row_metric(run, "rms_error");
    a.saturation = num_at(run, {"metrics", "saturation_fraction"});
    a.peak_torque = num_at(run, {"metrics", "peak_torque_Nm"});
    const nlohmann::json* base = node_at(*summary, {"confirmation", "baselines"});
    if (str_at(rec, {"from"}) != "confirmed") base = node_at(*summary, {"baselines"});
    if (base && base->is_array())
      for (const auto& b : *base) {
        if (str_at(b, {"inverse"}) == "none") a.none_max = row_metric(b, "max_error");
        if (str_at(b, {"inverse"}) == "exact") a.exact_max = row_metric(b, "max_error");
      }
  } else if (summary && summary->contains("best") && (*summary)["best"].is_object()) {
    const nlohmann::json& run = (*summary)["best"];
    a.inverse = "smooth";
    a.zeta = num_at(run, {"zeta"});
    a.omega = num_at(run, {"omega_rad_s"});
    a.plant = sweep_settings ? str_at(*sweep_settings, {"plant"}) : "";
    a.from = "the sweep's best on the " + a.plant + " plant (not confirmed on another plant)";
    a.max_error = row_metric(run, "max_error");
    a.unit = row_unit(run);
    a.rms_error = row_metric(run, "rms_error");
    a.saturation = num_at(run, {"metrics", "saturation_fraction"});
    a.peak_torque = num_at(run, {"metrics", "peak_torque_Nm"});
    if (const nlohmann::json* base = node_at(*summary, {"baselines"}); base && base->is_array())
      for (const auto& b : *base) {
        if (str_at(b, {"inverse"}) == "none") a.none_max = row_metric(b, "max_error");
        if (str_at(b, {"inverse"}) == "exact") a.exact_max = row_metric(b, "max_error");
      }
  } else if (best_run) {
    a.inverse = best_run->label;
    a.settings = best_run->settings;
    a.zeta = best_run->zeta;
    a.omega = best_run->omega;
    a.plant = best_run->meta ? str_at(*best_run->meta, {"plant"}) : "";
    if (best_run->meta) {
      a.plant_model = plant_model_of(*best_run->meta);
      a.plant_shown = plant_label(a.plant, &*best_run->meta);
    }
    a.from = "the best of the runs given (" + best_run->path + ")";
    a.max_error = metric_at(*best_run->metrics, "max_error");
    a.unit = error_unit_at(*best_run->metrics);
    a.rms_error = metric_at(*best_run->metrics, "rms_error");
    a.saturation = num_at(*best_run->metrics, {"saturation_fraction"});
    a.peak_torque = num_at(*best_run->metrics, {"peak_torque_Nm"});
  }
  // A sweep's answer on its own plant: the plant named from its settings (a PI's model plant
  // is not "backlash"); where the model leaves ζ and ω no choice (every point is the exact
  // inverse), the exact inverse, not the grid's first point as if it had been chosen.
  if (summary && a.inverse == "smooth" && sweep_settings && a.plant == str_at(*sweep_settings, {"plant"})) {
    a.plant_model = sweep_plant_model(*sweep_settings);
    a.plant_shown = sweep_plant_label(*sweep_settings);
    const bool many = sweep_settings->contains("plants");
    const std::string shown = (a.plant_shown.empty() ? a.plant : a.plant_shown) + (many ? "" : " plant");
    if (const std::string was = "on the " + a.plant + " plant"; !a.plant_shown.empty())
      if (const std::size_t at = a.from.find(was); at != std::string::npos) a.from.replace(at, was.size(), "on the " + shown);
    const nlohmann::json* exact = nullptr;
    if (const nlohmann::json* base = node_at(*summary, {"baselines"}); base && base->is_array())
      for (const auto& b : *base)
        if (str_at(b, {"inverse"}) == "exact" && row_metric(b, "max_error")) exact = &b;
    if (const nlohmann::json* g = node_at(*summary, {"grid_without_effect", "message"}); g && g->is_string() && exact) {
      a.inverse = "exact";
      a.zeta = a.omega = std::nullopt;
      a.from = "the sweep's exact baseline on the " + shown + ": " + g->get<std::string>();
      a.max_error = row_metric(*exact, "max_error");
      a.unit = row_unit(*exact);
      a.rms_error = row_metric(*exact, "rms_error");
      a.saturation = num_at(*exact, {"metrics", "saturation_fraction"});
      a.peak_torque = num_at(*exact, {"metrics", "peak_torque_Nm"});
    }
  }
  // The runs given, on the recommendation's plant, are the baselines where they exist.
  for (const auto& r : runs) {
    if (!r.metrics || !r.meta || str_at(*r.meta, {"plant"}) != a.plant) continue;
    if (r.label == "none") a.none_max = metric_at(*r.metrics, "max_error");
    if (r.label == "exact") a.exact_max = metric_at(*r.metrics, "max_error");
  }
  if (summary) {
    std::string lim;
    auto limit = [&](const char* key, const std::string& what, double scale, const std::string& unit) {
      if (auto v = num_at(*summary, {"objective", "constraints", key}))
        lim += (lim.empty() ? "" : ", ") + what + " ≤ " + num(*v * scale) + unit;
    };
    if (auto v = num_at(*summary, {"objective", "constraints", "max_saturation_fraction"}); v && *v == 0.0)
      lim = "no sample at the torque limit";
    else
      limit("max_saturation_fraction", "samples at the torque limit", 100.0, " %");
    limit("max_rate_deg_s", "motor rate", 1.0, " deg/s");
    limit("max_torque_Nm", "motor torque", 1.0, " N m");
    a.limits = lim;
  }
  if (a.inverse.empty() && !params) return;
  md.h2("The answer");
  std::vector<std::vector<std::string>> rows;
  if (!a.inverse.empty()) {
    std::string inv = md_text(a.inverse);
    if (a.zeta && a.omega) inv += ", ζ " + num(*a.zeta) + ", ω " + num(*a.omega) + " rad/s";
    else if (!a.settings.empty()) inv += " (" + md_text(a.settings) + ")";
    rows.push_back({"recommended inverse", "**" + inv + "**"});
    std::string chosen = md_text(a.from);
    if (summary)
      if (const nlohmann::json* edge = node_at(*summary, {"best_on_edge", "message"}); edge && edge->is_string())
        chosen += "; **the sweep's best lies on an edge of its grid**: " + md_text(edge->get<std::string>());
    rows.push_back({"chosen as", chosen});
    rows.push_back({"max error", a.max_error ? num(*a.max_error) + " " + md_text(a.unit) : "–"});
    rows.push_back({"RMS error", a.rms_error ? num(*a.rms_error) + " " + md_text(a.unit) : "–"});
    auto ratio = [&](const std::optional<double>& base) -> std::string {
      if (!base || !a.max_error || !(*a.max_error > 0)) return "– (no such run on the " + md_text(a.plant_shown.empty() ? a.plant : a.plant_shown) + " plant)";
      return num(*base / *a.max_error) + "× smaller than its max error " + num(*base) + " " + md_text(a.unit);
    };
    rows.push_back({"against no compensation (none)", ratio(a.none_max)});
    // The exact inverse recommended is no improvement over itself ("1× smaller").
    rows.push_back({"against the exact inverse",
                    a.inverse == "exact" ? "– (the recommended inverse is the exact inverse)" : ratio(a.exact_max)});
    rows.push_back({"actuator limits respected",
                    (a.limits.empty() ? std::string("none imposed") : md_text(a.limits)) +
                        (a.saturation ? "; at the torque limit " + num(100.0 * *a.saturation) + " % of the samples" : "") +
                        (a.peak_torque ? ", peak torque " + num(*a.peak_torque) + " N m" : "")});
    rows.push_back({"plant", a.plant.empty() ? "–" : md_text(a.plant_shown.empty() ? a.plant : a.plant_shown)});
  }
  if (params && params->pi()) {
    rows.push_back({"identified model", std::string(params->model.rate_pi() ? "rate-dependent " : "") +
                                            "Prandtl–Ishlinskii, " + std::to_string(params->pi_params()->thresholds.size()) +
                                            " operators (" + code(params->path) + ")"});
  } else if (params) {
    const ParamsFile& p = params->params;
    auto se = [&](const char* k) {
      const auto v = num_at(params->doc, {"standard_errors", k});
      return v ? " ± " + num(*v) : std::string(" (no standard error)");
    };
    rows.push_back({"identified backlash",
                    "m " + num(p.params.m) + se("m") + " " + md_text(p.output_unit + "/" + p.input_unit) + ", c_r " +
                        num(p.params.c_r) + se("c_r") + " " + md_text(p.input_unit) + ", c_l " + num(p.params.c_l) +
                        se("c_l") + " " + md_text(p.input_unit) + " (" + code(params->path) + ")"});
  }
  md.table({"", ""}, rows);
  // What the numbers above do not rest on.
  std::vector<std::string> unknown;
  // The actuators the runs had, from their metrics: an identified one, an ideal servo
  // (--servo), or the scenario's motor model.
  bool identified_actuator = false, servo = false, scenario_motor = runs.empty();
  for (const auto& r : runs) {
    const bool identified = r.meta && r.meta->contains("actuator_model");
    const bool servoed = r.meta && r.meta->contains("servo");
    identified_actuator = identified_actuator || identified;
    servo = servo || (servoed && !identified);
    scenario_motor = scenario_motor || (!identified && !servoed);
  }
  if (sweep_settings && sweep_settings->contains("actuator_model")) identified_actuator = true;
  if (sweep_settings && sweep_settings->contains("servo") && !sweep_settings->contains("actuator_model")) {
    servo = true;  // the sweep's runs had a servo: not the scenario's motor
    if (runs.empty()) scenario_motor = false;
  }
  if (!identified_actuator && scenario_motor)
    unknown.push_back("The actuator is the scenario's motor model, not identified from your drive "
                      "(identify-actuator, then --actuator).");
  if (servo)
    unknown.push_back("The actuator is an ideal servo (--servo), not identified from your drive "
                      "(identify-actuator, then --actuator).");
  if (!a.inverse.empty() && a.plant == "backlash") {
    const std::string model = a.plant_model.empty() ? "backlash" : a.plant_model;
    if (a.plant_model.empty() && !a.plant_shown.empty())  // a sweep over many model plants
      unknown.push_back("The errors are on the " + md_text(a.plant_shown) +
                        " behind the actuator, not on the device: every error is a model's own.");
    else if (model == "backlash")
      unknown.push_back("The errors are on the backlash plant (the identified B behind the actuator), not on the cable "
                        "plant's physics (sweep --confirm K --confirm-plant cable, or evaluate --plant cable).");
    else
      unknown.push_back("The errors are on the model plant (the identified " + model +
                        " behind the actuator), not on the device: every error is the model's own.");
  }
  if (!a.inverse.empty())
    unknown.push_back("Every error is simulated; no closed-loop run on the real device is among the inputs.");
  if (params && !params->doc.contains("standard_errors"))
    unknown.push_back("The parameter file has no standard errors.");
  if (params && params->doc.contains("window"))
    unknown.push_back("The parameters are one window's of a log whose parameters may change along it (see the "
                      "window table).");
  if (!a.inverse.empty() && !a.none_max)
    unknown.push_back("No uncompensated (none) run on the same plant: the improvement over no compensation is not known.");
  if (!unknown.empty()) {
    std::string list = "**What this report does not know:**\n\n";
    for (const auto& u : unknown) list += "- " + u + "\n";
    md.para(list);
  }
}

std::string image_data_uri(const std::vector<PendingFigure>& figs, const std::string& url) {
  for (const auto& f : figs)
    if (f.file == url)
      return "data:image/png;base64," + base64(std::string_view(reinterpret_cast<const char*>(f.png.data()), f.png.size()));
  return url;
}

}  // namespace

ReportResult run_report(const ReportRequest& r) {
  OutputSet out;
  ReportResult result = run_report(r, out);
  out.commit();
  remove_stale_figures(result);
  return result;
}

void remove_stale_figures(const ReportResult& result) noexcept {
  for (const std::string& path : result.stale_figures) {
    std::error_code ec;
    fs::remove(path, ec);
  }
}

namespace {

/// The figures the report.md already in `dir` links ("(fig-NAME.png)"), present beside it,
/// that `written` does not hold: an earlier report's, left unlinked by the new one.
std::vector<std::string> stale_figures_in(const std::string& dir, const std::vector<std::string>& written) {
  std::vector<std::string> stale;
  const fs::path md = fs::path(dir) / "report.md";
  std::error_code ec;
  if (!fs::is_regular_file(md, ec)) return stale;
  std::string text;
  try {
    text = read_file(md.string());
  } catch (const Error&) {
    return stale;
  }
  for (std::size_t at = text.find("(fig-"); at != std::string::npos; at = text.find("(fig-", at + 1)) {
    const std::size_t end = text.find(".png)", at);
    if (end == std::string::npos) break;
    const std::string name = text.substr(at + 1, end + 4 - at - 1);
    if (name.find_first_of("/\\()\n") != std::string::npos) continue;  // a plain name in the folder only
    const std::string path = (fs::path(dir) / name).string();
    if (std::find(written.begin(), written.end(), path) != written.end()) continue;
    if (std::find(stale.begin(), stale.end(), path) != stale.end()) continue;
    if (fs::is_regular_file(path, ec)) stale.push_back(path);
  }
  return stale;
}

}  // namespace

ReportResult run_report(const ReportRequest& r, OutputSet& out) {
  r.validate();
  // Every output declared and checked before any input is read.
  if (r.params) out.add_input(*r.params, "--params");
  if (r.log) out.add_input(*r.log, "--log");
  if (r.trace) out.add_input(*r.trace, "--trace");
  if (r.sweep) out.add_input(*r.sweep, "--sweep");
  for (const auto& e : r.evaluations) out.add_input(e, "--evaluation");
  out.folder(r.output_dir, "-o");
  ReportResult result;
  result.markdown_path = (fs::path(r.output_dir) / "report.md").string();
  result.html_path = (fs::path(r.output_dir) / "index.html").string();
  out.declare(result.markdown_path, "-o");
  out.declare(result.html_path, "-o");
  out.check();
  std::optional<ParamsInput> params;
  if (r.params) params = read_params_input(*r.params);
  std::optional<LogInput> log;
  if (r.log) {
    log = read_log_input(*r.log, params ? &*params : nullptr);
  } else if (params) {
    // A recorded path is relative to the file that records it, not to where report runs.
    const std::string named = str_at(params->doc, {"inputs", "file"});
    fs::path found = named;
    if (!named.empty() && found.is_relative()) found = fs::path(*r.params).parent_path() / found;
    std::error_code ec;
    if (!named.empty() && named != "-" && fs::is_regular_file(found, ec)) {
      out.add_input(found.string(), "the log of --params");
      out.check();
      log = read_log_input(found.string(), &*params);
      // Another log at that path would draw its loop against these parameters: refuse it.
      const std::string recorded = str_at(params->doc, {"inputs", "samples_hash"});
      if (!recorded.empty()) {
        const std::string now = samples_hash({log->v, log->u});
        if (now != recorded)
          throw InputError(quote_for_message(*r.params, 200) + ": inputs.file " + quote_for_message(named, 200) +
                           " (found at " + quote_for_message(found.string(), 200) +
                           ") is not the log these parameters were identified from (samples hash " + now +
                           ", recorded " + recorded + "); give that log with --log");
      }
    }
  }
  std::optional<TraceInput> trace;
  if (r.trace) trace = read_trace_input(*r.trace);
  std::vector<EvaluationInput> runs;
  for (const auto& e : r.evaluations) runs.push_back(read_evaluation_input(e));
  // An online RLS run's estimates (beside it), read with the other inputs.
  std::optional<EstimatesInput> estimates;
  for (const auto& run : runs)
    if (adaptive_mode_of(run) == "rls")
      if (const std::string p = estimates_path_of(run); !p.empty()) {
        estimates = read_estimates_input(p);
        break;
      }
#if CABLELASH_REPORT_SWEEP
  std::optional<SweepInput> sweep;
  if (r.sweep) sweep = read_sweep_input(*r.sweep);
#endif

  // Inputs made from different parameters or scenarios are not one result.
  std::vector<Source> sources;
  if (params) {
    // A parameter file is its values: hashed here, whether or not it recorded its hash.
    // Every kind the same way: a run made from another file (of any kind) is refused.
    Provenance p = provenance_from_json(params->doc);
    p.params_hash = params_hash(params->model);
    sources.push_back({params->path, p});
  }
  if (log && log->meta) sources.push_back({log->path, provenance_from_json(*log->meta)});
  for (const auto& run : runs)
    if (run.meta) sources.push_back({run.metrics_path.empty() ? run.path : run.metrics_path, provenance_from_json(*run.meta)});
#if CABLELASH_REPORT_SWEEP
  if (sweep) sources.push_back({sweep->table_path, provenance_from_json(nlohmann::json{{"provenance", sweep->provenance}})});
#endif
  const bool mixed = check_mixed(sources, r.allow_mixed);

  Markdown md;
  Figures figs(r.figures && report_has_figures(), r.dpi, r.width_px, r.height_px);
  md.h1("cablelash report");
  {
    const nlohmann::json* summary = nullptr;
    const nlohmann::json* settings = nullptr;
#if CABLELASH_REPORT_SWEEP
    if (sweep && sweep->summary) summary = &*sweep->summary;
    if (sweep) settings = &sweep->settings;
#endif
    answer_section(md, params, runs, summary, settings);
  }
  std::string inputs = "Made by cablelash " + std::string(kVersion) + " from:\n\n";
  auto item = [&](const std::string& what, const std::string& path) { inputs += "- " + what + ": " + code(path) + "\n"; };
  if (params) item("parameters", params->path);
  if (log) item("log", log->path);
  if (trace) item("RLS trace", trace->path);
  for (const auto& run : runs) item("run " + md_text(run.label), run.path);
#if CABLELASH_REPORT_SWEEP
  if (sweep) item("sweep", sweep->table_path);
#endif
  md.para(inputs);
  if (const auto& inv = invocation()) {
    md.para("This report was made by (in its folder):");
    md.raw(code_block(shell_command(*inv)));
    md.raw("\n");
  }
  if (!report_has_figures()) md.para("This build draws no figures (configured with CABLELASH_WITH_PLOTS=OFF).");

  if (params) params_section(md, figs, *params, log ? &*log : nullptr, runs);
  if (log && !params) {
    md.h2("Log");
    md.para(code(log->path) + ": " + std::to_string(log->t.size()) + " samples over " + num(log->t.back() - log->t.front()) + " s.");
#if CABLELASH_REPORT_FIGURES
    figs.add(md, "fig-loop.png", "Backlash loop: measured output against motor angle, moving samples coloured",
             [&] { return loop_figure(*log, nullptr); });
#endif
    if (log->meta)
      command_block(md, "The log", str_at(*log->meta, {"tool"}), str_at(*log->meta, {"version"}), *log->meta,
                    simulate_command(*log->meta));
  }
  if (trace) trace_section(md, figs, *trace, params ? &*params : nullptr);
  if (!runs.empty()) evaluation_section(md, figs, runs, r.settle_s, estimates, mixed, r.from_s);
#if CABLELASH_REPORT_SWEEP
  if (sweep) sweep_section(md, figs, *sweep, mixed, r.colour_scale);
#endif

  result.markdown = md.str();
  result.sections = md.sections;
  ImageUrlMap embed;
  if (r.embed) embed = [&](const std::string& url) -> std::optional<std::string> { return image_data_uri(figs.list, url); };
  const std::string html = markdown_to_html_page(result.markdown, "cablelash report", embed);

  for (const auto& f : figs.list) {
    const std::string path = (fs::path(r.output_dir) / f.file).string();
    out.add(path, std::string(reinterpret_cast<const char*>(f.png.data()), f.png.size()), "-o");
    result.figure_paths.push_back(path);
  }
  result.stale_figures = stale_figures_in(r.output_dir, result.figure_paths);
  out.set(result.markdown_path, result.markdown);
  out.set(result.html_path, html);
  return result;
}

}  // namespace cablelash::report
