// Identification results as files and messages: the parameter JSON, the trace CSV, the summary.
#include <cmath>

#include <ceres/version.h>

#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/identify/identify.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/params_io.hpp"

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
  return doc;
}

std::string format_trace_csv(const std::vector<TracePoint>& trace) {
  std::vector<CsvColumn> cols{{"t", {}}, {"m", {}}, {"c_r", {}}, {"c_l", {}}, {"covariance_trace", {}}};
  for (auto& c : cols) c.values.reserve(trace.size());
  for (const auto& p : trace) {
    cols[0].values.push_back(p.t);
    cols[1].values.push_back(p.m);
    cols[2].values.push_back(p.c_r);
    cols[3].values.push_back(p.c_l);
    cols[4].values.push_back(p.covariance_trace);
  }
  return format_csv(cols, {"cablelash identify trace: t [s], m, c_r, c_l, trace of the covariance of [m, -m c_r, -m c_l]"});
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
  o += "  fit: rms simulation " + g(r.fit.rms_simulation) + " " + s.output_unit + " vs constant-gain line " +
       g(r.fit.rms_linear) + "; rms regression " + g(r.fit.rms_regression) + "\n";
  o += "  solver: " + r.solver.solver + ", " + r.solver.termination + ", " + std::to_string(r.solver.iterations) +
       " iterations, " + g(r.solver.time_s) + " s\n";
  return o;
}

}  // namespace cablelash
