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
#include "cablelash/core/version.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/io/file_io.hpp"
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
  if (!(settle_s >= 0.0) || !std::isfinite(settle_s))
    throw UsageError("report: settle_s must be a finite number >= 0, got " + message_number(settle_s));
#if !CABLELASH_REPORT_SWEEP
  if (sweep) throw FieldError(Problem{"sweep", "", "needs a build with the eval module"});
#endif
}

namespace {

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
  explicit Figures(bool on) : on_(on) {}
#if CABLELASH_REPORT_FIGURES
  void add(Markdown& md, const std::string& file, const std::string& alt, const std::function<plot::Figure()>& make) {
    if (!on_) return;
    list.push_back({file, alt, plot::encode_png(plot::render(make()))});
    md.image(alt, file);
  }
#endif
  std::vector<PendingFigure> list;

 private:
  bool on_;
};

std::string paper_max_error(const EvaluationInput& run, const std::string& scenario) {
  // The paper's Laprotek experiment, Section III.A (Fig. 5): about 2°, 1° and 0.2°
  // (smooth at ζ 1, ω 50 rad/s).
  if (scenario != "laprotek") return "";
  if (run.label == "none") return "≈ 2";
  if (run.label == "exact") return "≈ 1";
  if (is_papers_smooth(run)) return "≈ 0.2";
  return "";
}

void command_block(Markdown& md, const std::string& what, const std::string& tool, const std::string& version,
                   const std::string& cmd) {
  if (cmd.empty()) return;
  md.para(what + " was made by " + md_text(tool.empty() ? "cablelash" : tool) +
          (version.empty() ? "" : " " + md_text(version)) + "; the command, reconstructed from its metadata:");
  md.raw(code_block(cmd));
  md.raw("\n");
}

void params_section(Markdown& md, Figures& figs, const ParamsInput& p, const LogInput* log) {
  const nlohmann::json& d = p.doc;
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
  if (d.contains("fit")) {
    md.h3("Fit");
    md.table({"measure", "value", "unit"},
             {{"RMS of u − B(v) over the whole log (rms\\_simulation)", opt_num(num_at(d, {"fit", "rms_simulation"})), md_text(out_unit)},
              {"RMS of the regression on moving samples (rms\\_regression)", opt_num(num_at(d, {"fit", "rms_regression"})), md_text(out_unit)},
              {"RMS of the best constant-gain line (rms\\_linear)", opt_num(num_at(d, {"fit", "rms_linear"})), md_text(out_unit)}},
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
  figs.add(md, "fig-inverses.png", "Inverse characteristics on one triangle cycle: exact, Zhou–Wen and smooth",
           [&] { return inverses_figure(p); });
#else
  (void)figs;
  (void)log;
#endif
  command_block(md, "The parameter file", str_at(d, {"tool", "name"}), str_at(d, {"tool", "version"}), identify_command(d, p.path));
  if (log && log->meta)
    command_block(md, "The log " + code(log->path), str_at(*log->meta, {"tool"}), str_at(*log->meta, {"version"}),
                  simulate_command(*log->meta));
}

void trace_section(Markdown& md, Figures& figs, const TraceInput& tr, const ParamsInput* params) {
  md.h2("Recursive least squares");
  const std::size_t last = tr.t.size() - 1;
  md.para("From " + code(tr.path) + ": " + std::to_string(tr.t.size()) + " estimates from t = " + num(tr.t.front()) +
          " s to " + num(tr.t.back()) + " s.");
  std::vector<std::vector<std::string>> rows = {
      {"m", num(tr.m[last]), tr.sd_m.empty() ? "–" : num(tr.sd_m[last])},
      {"c_r", num(tr.c_r[last]), tr.sd_c_r.empty() ? "–" : num(tr.sd_c_r[last])},
      {"c_l", num(tr.c_l[last]), tr.sd_c_l.empty() ? "–" : num(tr.sd_c_l[last])},
      {"trace of P", num(tr.covariance_trace[last]), ""}};
  if (params) {
    rows[0].push_back(num(params->params.params.m));
    rows[1].push_back(num(params->params.params.c_r));
    rows[2].push_back(num(params->params.params.c_l));
    rows[3].push_back("");
  }
  std::vector<std::string> head = {"final estimate", "value", "standard deviation"};
  if (params) head.push_back("identified (params)");
  md.table(head, rows, {false, true, true, true});
#if CABLELASH_REPORT_FIGURES
  figs.add(md, "fig-rls.png", "RLS estimates of m, c_r, c_l over time and the trace of the covariance",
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
                        const std::optional<EstimatesInput>& estimates) {
  md.h2("Inverses compared");
  std::vector<RunRow> rows;
  bool computed = false;
  for (const auto& r : runs) {
    RunRow row{&r, 0, 0, 0, std::nullopt, std::nullopt};
    if (r.metrics) {
      row.max_error = num_at(*r.metrics, {"max_error_deg"}).value_or(NAN);
      row.rms_error = num_at(*r.metrics, {"rms_error_deg"}).value_or(NAN);
      row.max_tracking = num_at(*r.metrics, {"max_tracking_deg"}).value_or(NAN);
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
  std::vector<std::vector<std::string>> table;
  for (const auto& row : rows) {
    const std::string scenario = row.run->meta ? str_at(*row.run->meta, {"scenario", "name"}) : "";
    table.push_back({md_text(row.run->label), md_text(row.run->settings), num(row.max_error), num(row.rms_error),
                     num(row.max_tracking), opt_num(row.peak_torque), opt_num(row.saturation, 100.0),
                     paper_max_error(*row.run, scenario)});
  }
  md.table({"inverse", "settings", "max error [deg]", "RMS error [deg]", "max \\|v − θm\\| [deg]", "peak torque [N m]",
            "saturated [%]", "paper max error [deg]"},
           table, {false, false, true, true, true, true, true, true});
  if (computed)
    md.para("Runs without a metrics file: metrics from their series for t ≥ " + num(settle_s) + " s.");
  md.para("Error = u_d − u (desired minus measured output); the paper's column is Section III.A (Fig. 5) where the "
          "scenario is the Laprotek arm.");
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
           [&] { return tracking_figure(runs); });
  figs.add(md, "fig-motor.png", "Motor command and motor angle around the direction change",
           [&] { return motor_figure(runs); });
  const auto best = std::min_element(rows.begin(), rows.end(),
                                     [](const RunRow& a, const RunRow& b) { return a.max_error < b.max_error; });
  figs.add(md, "fig-trajectory.png", "Desired and measured output of the best run, error on the right axis",
           [&] { return trajectory_figure(*best->run); });
  if (estimates)
    figs.add(md, "fig-adaptive.png", "Tracking error of each run and the online RLS estimates of the inverse over time",
             [&] { return adaptive_figure(runs, estimates); });
#else
  (void)figs;
  (void)estimates;
#endif
  for (const auto& r : runs) {
    if (!r.meta) continue;
    std::string cmd = evaluate_command(*r.meta);
    if (cmd.empty()) cmd = simulate_command(*r.meta);
    command_block(md, "The run " + code(r.path), str_at(*r.meta, {"tool"}), str_at(*r.meta, {"version"}), cmd);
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
  c += " -o " + s.table_path;
  if (!s.summary_path.empty()) c += " --summary " + s.summary_path;
  if (s.refined) c += " --refine";
  return c;
}

void sweep_section(Markdown& md, Figures& figs, const SweepInput& s) {
  md.h2(s.lambda.empty() ? "Sweep of the smooth inverse over ζ and ω"
                         : "Sweep of the smooth inverse with online RLS over ζ, ω and λ");
  md.para("From " + code(s.table_path) + (s.summary_path.empty() ? "" : " and " + code(s.summary_path)) + ": " +
          std::to_string(s.zeta.size()) + " ζ × " + std::to_string(s.omega.size()) + " ω (" +
          (s.log_spacing ? "log" : "linear") + " spacing)" +
          (s.lambda.empty() ? std::string()
                            : ", online RLS with " + std::to_string(s.lambda.size()) +
                                  " forgetting factors λ (each ζ/ω cell of the figure: its best λ)") +
          ", " + std::to_string(s.failed) + " failed runs; objective " + code(s.metric) + ".");
  std::vector<std::vector<std::string>> rows;
  auto add = [&](const std::string& what, const SweepRunValue& v) {
    rows.push_back({md_text(what), md_text(v.name), v.zeta > 0 ? num(v.zeta) : "", v.omega > 0 ? num(v.omega) : "",
                    num(v.max_error), num(v.rms_error), num(100.0 * v.saturation), md_text(v.status)});
  };
  if (s.best) add("best on the grid", *s.best);
  if (s.refined) add("refined", *s.refined);
  for (const auto& b : s.baselines) add("baseline", b);
  md.table({"", "run", "ζ [-]", "ω [rad/s]", "max error [deg]", "RMS error [deg]", "saturated [%]", "status"}, rows,
           {false, false, true, true, true, true, true, false});
  command_block(md, "The sweep", "cablelash sweep", str_at(s.settings, {"version"}), sweep_command(s));
#if CABLELASH_REPORT_FIGURES
  figs.add(md, "fig-sweep.png", "Maximum and RMS tracking error over ζ and ω", [&] { return sweep_figure(s); });
#else
  (void)figs;
#endif
}
#endif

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
  return result;
}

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

  Markdown md;
  Figures figs(r.figures && report_has_figures());
  md.h1("cablelash report");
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
  if (!report_has_figures()) md.para("This build draws no figures (configured with CABLELASH_WITH_PLOTS=OFF).");

  if (params) params_section(md, figs, *params, log ? &*log : nullptr);
  if (log && !params) {
    md.h2("Log");
    md.para(code(log->path) + ": " + std::to_string(log->t.size()) + " samples over " + num(log->t.back() - log->t.front()) + " s.");
#if CABLELASH_REPORT_FIGURES
    figs.add(md, "fig-loop.png", "Backlash loop: measured output against motor angle, moving samples coloured",
             [&] { return loop_figure(*log, nullptr); });
#endif
    if (log->meta)
      command_block(md, "The log", str_at(*log->meta, {"tool"}), str_at(*log->meta, {"version"}), simulate_command(*log->meta));
  }
  if (trace) trace_section(md, figs, *trace, params ? &*params : nullptr);
  if (!runs.empty()) evaluation_section(md, figs, runs, r.settle_s, estimates);
#if CABLELASH_REPORT_SWEEP
  if (sweep) sweep_section(md, figs, *sweep);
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
  out.set(result.markdown_path, result.markdown);
  out.set(result.html_path, html);
  return result;
}

}  // namespace cablelash::report
