// Identification results as files and messages: the parameter JSON, the trace CSV, the summary.
#include <algorithm>
#include <cmath>

#include <ceres/version.h>

#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/identify/identify.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/io/provenance_json.hpp"

namespace cablelash {


nlohmann::json identification_to_json(const IdentificationResult& r, const IdentifySource& s) {
  ParamsFile pf{r.params, s.input_unit, s.output_unit};
  nlohmann::json doc = params_to_json(pf);
  if (r.has_errors)
    doc["standard_errors"] = {{"m", r.errors.m}, {"c_r", r.errors.c_r}, {"c_l", r.errors.c_l}};
  else
    doc["standard_errors"] = nullptr;
  doc["inputs"] = {{"file", s.file},
                   {"samples_hash", s.samples_hash},
                   {"columns", {{"time", s.time_column}, {"input", s.input_column}, {"output", s.output_column}}},
                   {"units", {{"time", "s"}, {"input", s.input_unit}, {"output", s.output_unit}}}};
  doc["samples"] = {{"total", r.samples},
                    {"moving_up", r.moving_up},
                    {"moving_down", r.moving_down},
                    {"still", r.samples - std::min(r.samples, r.moving_up + r.moving_down)}};
  doc["moving_detection"] = {{"window_s", r.window_s},
                             {"threshold", r.threshold},
                             {"threshold_unit", s.output_unit + "/s"},
                             {"threshold_source", r.auto_threshold ? "auto" : "given"},
                             {"quantization", r.quantization},
                             {"noise_sigma", r.noise_sigma}};
  doc["fit"] = {{"rms_regression", r.fit.rms_regression},
                {"rms_simulation", r.fit.rms_simulation},
                {"rms_linear", r.fit.rms_linear},
                {"linear", {{"gain", r.fit.linear_gain}, {"offset", r.fit.linear_offset}}},
                {"unit", s.output_unit}};
  doc["method"] = r.method;
  doc["options"] = s.options;
  doc["solver"] = {{"solver", r.solver.solver},
                   {"version", r.solver.solver == "ceres" ? std::string(CERES_VERSION_STRING) : std::string(kVersion)},
                   {"termination", r.solver.termination},
                   {"message", r.solver.message},
                   {"usable", r.solver.usable},
                   {"iterations", r.solver.iterations},
                   {"residuals", r.solver.residuals},
                   {"solves", r.solver.solves},
                   {"covariance_resets", r.solver.covariance_resets},
                   {"time_s", r.solver.time_s}};
  // Sums of squares of data beyond ~1e154 exceed a double: left out (run_identify warns).
  if (std::isfinite(r.solver.initial_cost)) doc["solver"]["initial_cost"] = r.solver.initial_cost;
  if (std::isfinite(r.solver.final_cost)) doc["solver"]["final_cost"] = r.solver.final_cost;
  if (!r.trace.empty()) doc["trace_points"] = r.trace.size();
  if (!r.windows.empty()) {
    // Which window these parameters are, and every window (the parameters change along a log).
    const WindowFit& last = r.windows.back();
    doc["window"] = {{"t_from_s", last.t_from}, {"t_to_s", last.t_to}, {"index", r.windows.size() - 1},
                     {"of", r.windows.size()}, {"note", "m, c_r, c_l, standard_errors and fit are this window's"}};
    doc["fit"]["over"] = "window";
    if (r.fit_whole_log)
      doc["fit_whole_log"] = {{"rms_simulation", r.fit_whole_log->rms_simulation},
                              {"rms_linear", r.fit_whole_log->rms_linear},
                              {"rms_regression", r.fit_whole_log->rms_regression},
                              {"unit", s.output_unit},
                              {"note", "the last window's parameters simulated over the whole log"}};
    nlohmann::json rows = nlohmann::json::array();
    for (const WindowFit& w : r.windows) {
      nlohmann::json row = {{"t_from_s", w.t_from},          {"t_to_s", w.t_to},
                            {"m", w.params.m},               {"c_r", w.params.c_r},
                            {"c_l", w.params.c_l},           {"rms_simulation", w.fit.rms_simulation},
                            {"rms_regression", w.fit.rms_regression}, {"rms_linear", w.fit.rms_linear},
                            {"samples", w.samples},          {"moving", w.moving}};
      row["standard_errors"] = w.has_errors ? nlohmann::json{{"m", w.errors.m}, {"c_r", w.errors.c_r}, {"c_l", w.errors.c_l}}
                                            : nlohmann::json(nullptr);
      rows.push_back(row);
    }
    doc["windows"] = rows;
  }
  doc["provenance"] = provenance_to_json({params_hash(pf), "", ""});
  return doc;
}

std::string format_trace_csv(const std::vector<TracePoint>& trace, const std::vector<std::string>& comments) {
  std::vector<CsvColumn> cols{{"t", {}}, {"m", {}}, {"c_r", {}}, {"c_l", {}}, {"covariance_trace", {}}};
  for (auto& c : cols) c.values.reserve(trace.size());
  for (const auto& p : trace) {
    cols[0].values.push_back(p.t);
    cols[1].values.push_back(p.m);
    cols[2].values.push_back(p.c_r);
    cols[3].values.push_back(p.c_l);
    cols[4].values.push_back(p.covariance_trace);
  }
  std::vector<std::string> lines{"cablelash identify trace: t [s], m, c_r, c_l, trace of the covariance of [m, -m c_r, -m c_l]"};
  lines.insert(lines.end(), comments.begin(), comments.end());
  return format_csv(cols, lines);
}

std::string format_windows_csv(const std::vector<WindowFit>& windows, const std::string& input_unit,
                               const std::string& output_unit, const std::vector<std::string>& comments) {
  std::vector<CsvColumn> cols{{"t", {}},      {"m", {}},      {"c_r", {}},    {"c_l", {}},   {"covariance_trace", {}},
                              {"t_from", {}}, {"t_to", {}},   {"sd_m", {}},   {"sd_c_r", {}}, {"sd_c_l", {}},
                              {"rms_simulation", {}}, {"rms_regression", {}}, {"rms_linear", {}}, {"samples", {}},
                              {"moving", {}}};
  // Standard errors only when every window has them (a CSV cell holds a number).
  bool sd = true;
  for (const WindowFit& w : windows)
    sd = sd && w.has_errors && std::isfinite(w.errors.m) && std::isfinite(w.errors.c_r) && std::isfinite(w.errors.c_l);
  for (const WindowFit& w : windows) {
    const double row[] = {w.t_to, w.params.m, w.params.c_r, w.params.c_l, w.covariance_trace, w.t_from, w.t_to,
                          w.errors.m, w.errors.c_r, w.errors.c_l, w.fit.rms_simulation, w.fit.rms_regression,
                          w.fit.rms_linear, static_cast<double>(w.samples), static_cast<double>(w.moving)};
    for (std::size_t i = 0; i < cols.size(); ++i) cols[i].values.push_back(row[i]);
  }
  if (!sd) cols.erase(cols.begin() + 7, cols.begin() + 10);
  const std::string io = output_unit + "/" + input_unit;
  std::vector<std::string> lines{
      "cablelash identify windowed: one row per window (t = t_to, the window's end)",
      "units: t, t_from, t_to [s]; m, sd_m [" + io + "]; c_r, c_l, sd_c_r, sd_c_l [" + input_unit + "]; rms_* [" +
          output_unit + "] over the window; samples, moving [-]; covariance_trace: of [m, -m c_r, -m c_l]"};
  lines.insert(lines.end(), comments.begin(), comments.end());
  return format_csv(cols, lines);
}

std::string windows_change_warning(const std::vector<WindowFit>& windows, const std::string& input_unit,
                                   const std::string& output_unit) {
  if (windows.size() < 2) return "";
  // A parameter changes when its range over the windows exceeds 4 of its median standard
  // errors (two windows each 2 sigma off) and 5 % of its scale.
  std::string changed;
  auto check = [&](const char* name, auto get, auto sd, const std::string& unit, double scale) {
    double lo = get(windows.front()), hi = lo;
    std::vector<double> sds;
    for (const WindowFit& w : windows) {
      lo = std::min(lo, get(w));
      hi = std::max(hi, get(w));
      if (w.has_errors && std::isfinite(sd(w))) sds.push_back(sd(w));
    }
    double med = 0.0;
    if (!sds.empty()) {
      std::nth_element(sds.begin(), sds.begin() + sds.size() / 2, sds.end());
      med = sds[sds.size() / 2];
    }
    if (hi - lo > 4.0 * med && hi - lo > 0.05 * scale)
      changed += (changed.empty() ? "" : ", ") + std::string(name) + " from " + format_significant(lo, 4) + " to " +
                 format_significant(hi, 4) + " " + unit;
  };
  const double width_scale = std::max(std::abs(windows.back().params.c_r - windows.back().params.c_l),
                                      std::max(std::abs(windows.back().params.c_r), std::abs(windows.back().params.c_l)));
  check("m", [](const WindowFit& w) { return w.params.m; }, [](const WindowFit& w) { return w.errors.m; },
        output_unit + "/" + input_unit, std::abs(windows.back().params.m));
  check("c_r", [](const WindowFit& w) { return w.params.c_r; }, [](const WindowFit& w) { return w.errors.c_r; },
        input_unit, width_scale);
  check("c_l", [](const WindowFit& w) { return w.params.c_l; }, [](const WindowFit& w) { return w.errors.c_l; },
        input_unit, width_scale);
  if (changed.empty()) return "";
  return "the parameters change along the log (" + changed + " over " + std::to_string(windows.size()) +
         " windows): no one backlash fits the whole log, and the parameter file holds the last window's (t " +
         format_significant(windows.back().t_from, 6) + " to " + format_significant(windows.back().t_to, 6) +
         " s); see the window table";
}

std::string identification_summary(const IdentificationResult& r, const IdentifySource& s) {
  const auto g = [](double x) { return format_significant(x, 6); };
  auto pm = [&](double x, double e) { return g(x) + (r.has_errors ? " +- " + format_significant(e, 2) : ""); };
  std::string o;
  o += "identify (" + r.method + "): m = " + pm(r.params.m, r.errors.m) + " " + s.output_unit + "/" + s.input_unit +
       ", c_r = " + pm(r.params.c_r, r.errors.c_r) + " " + s.input_unit + ", c_l = " + pm(r.params.c_l, r.errors.c_l) +
       " " + s.input_unit + "\n";
  o += "  samples: " + std::to_string(r.samples) + " (moving up " + std::to_string(r.moving_up) + ", down " +
       std::to_string(r.moving_down) + "); moving threshold " + g(r.threshold) + " " + s.output_unit + "/s over " +
       g(r.window_s) + " s\n";
  o += "  fit" + std::string(r.windows.empty() ? "" : " over the last window") + ": rms simulation " +
       g(r.fit.rms_simulation) + " " + s.output_unit + " vs constant-gain line " + g(r.fit.rms_linear) +
       "; rms regression " + g(r.fit.rms_regression) + "\n";
  if (r.fit_whole_log)
    o += "  the last window's parameters over the whole log: rms simulation " + g(r.fit_whole_log->rms_simulation) +
         " " + s.output_unit + " vs constant-gain line " + g(r.fit_whole_log->rms_linear) + "\n";
  if (!r.windows.empty())
    o += "  windows: " + std::to_string(r.windows.size()) + " (the last from t " + g(r.windows.back().t_from) + " to " +
         g(r.windows.back().t_to) + " s is the parameter file's)\n";
  o += "  solver: " + r.solver.solver + ", " + r.solver.termination + ", " + std::to_string(r.solver.iterations) +
       " iterations, " + g(r.solver.time_s) + " s\n";
  return o;
}

}  // namespace cablelash
