// The joint PI's fit and file for `identify LOG... --joint --model pi|pi:rate|auto`
// (identify_logs.hpp): moved out of identify_logs.cpp, which holds the run and the summaries.
#include "joint_document.hpp"

#include <algorithm>

#include "cablelash/core/error.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/identify/model_choice.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/io/provenance_json.hpp"

namespace cablelash::detail {

/// The joint PI (pi, pi:rate; auto: the one of the two with the lower mean leave-one-log-out
/// rms, the offset tracked) and its file.
nlohmann::json joint_pi_fit(const IdentifyLogsRequest& r, const ModelSpec& spec, const std::vector<JointLog>& logs,
                            const IdentifySource& src, const std::vector<std::string>& hashes, JointSummary& j) {
  JointFitOptions o;
  o.spec = spec;
  o.thresholds = r.base.thresholds;
  o.loss = RobustLoss::parse(r.base.loss);
  o.shared_offset = r.joint_offset == "shared";
  o.input_unit = src.input_unit;
  o.output_unit = src.output_unit;
  const std::string what = "the joint fit of " + std::to_string(logs.size()) + " logs";
  if (spec.kind == "auto") {
    if (logs.size() < 2) throw UsageError("--joint --model auto: chooses by leaving each log out: give at least two logs");
    const OffsetMode track = OffsetMode::parse("track");
    nlohmann::json candidates = nlohmann::json::array();
    double best = 0.0;
    ModelSpec chosen;
    for (const bool rate : {false, true}) {
      ModelSpec c = spec;
      c.kind = "pi";
      c.rate = rate;
      o.spec = c;
      std::vector<LeftOut> loo;
      try {
        loo = leave_one_out(logs, o, track, r.threads);
      } catch (const DataError& e) {
        throw DataError(what + " (" + c.describe() + ", leave-one-out): " + e.what());
      }
      const auto [mean, worst] = mean_and_worst(loo);
      nlohmann::json per = nlohmann::json::array();
      for (const LeftOut& l : loo) per.push_back({{"log", l.log}, {"rms", l.score.rms}});
      candidates.push_back({{"model", c.describe()}, {"mean_rms", mean}, {"worst_rms", worst}, {"per_log", per}});
      if (candidates.size() == 1 || mean < best) best = mean, chosen = c;
    }
    o.spec = chosen;
    j.selection = {{"rule", "the lower mean rms of the logs left out one at a time (fitted on the others), the offset "
                            "tracked causally over one input period (validate --offset track)"},
                   {"candidates", candidates},
                   {"chosen", chosen.describe()},
                   {"unit", src.output_unit},
                   {"note", "the backlash is no candidate: its joint fit has no per-log offset"}};
  }
  std::vector<const JointLog*> ptrs;
  for (const JointLog& l : logs) ptrs.push_back(&l);
  JointFit f;
  try {
    f = fit_joint_pi(ptrs, o);
  } catch (const DataError& e) {
    throw DataError(what + ": " + e.what());
  }
  j.model = f.model;
  nlohmann::json doc = model_to_json(f.file);
  const PiFitResult& fit = f.fit;
  doc["standard_errors"] = {{"weights", fit.weight_errors},
                            {"linear_gain", fit.linear_gain_error},
                            {"offset", fit.offset_error},
                            {"note", "one sigma, independent residuals assumed; 0 where a value is held at its bound "
                                     "0; offset: of the logs' mean offset"}};
  nlohmann::json per = nlohmann::json::array();
  double lo = fit.offsets.front(), hi = lo;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    per.push_back({{"log", logs[i].name}, {"offset", fit.offsets[i]}, {"standard_error", fit.offset_errors[i]},
                   {"samples_hash", hashes[i]}});
    lo = std::min(lo, fit.offsets[i]);
    hi = std::max(hi, fit.offsets[i]);
  }
  doc["offsets"] = {{"mode", r.joint_offset},
                    {"file_offset", o.shared_offset ? "the one offset of all logs" : "the mean of the logs' offsets"},
                    {"per_log", per},
                    {"spread", hi - lo},
                    {"unit", src.output_unit},
                    {"note", "each log's rest angle: a log of a new session needs its own (validate --offset)"}};
  std::size_t total = 0;
  for (const JointLog& l : logs) total += l.t.size();
  std::vector<std::size_t> at_bound;
  for (std::size_t i = 0; i < fit.params.weights.size(); ++i)
    if (fit.params.weights[i] == 0.0) at_bound.push_back(i);
  doc["fit"] = {{"rms_simulation", f.rms},
                {"samples", total},
                {"active_operators", fit.active},
                {"weights_at_bound", at_bound},
                {"loss", o.loss.describe()},
                {"unit", src.output_unit},
                {"start", "each log simulated from its own first output at its own offset"}};
  doc["inputs"] = {{"file", ""},
                   {"columns", {{"time", src.time_column}, {"input", src.input_column}, {"output", src.output_column}}},
                   {"units", {{"time", "s"}, {"input", src.input_unit}, {"output", src.output_unit}}}};
  doc["method"] = "joint-nnls";
  nlohmann::json opt = src.options;
  opt["model"] = r.base.model;
  opt["joint_offset"] = r.joint_offset;
  opt["operators"] = fit.params.thresholds.size();
  opt["thresholds"] = r.base.thresholds.empty() ? "evenly over half the logs' input range" : "given";
  opt.erase("holdout");  // the joint fit takes each log's fitted part (its own holdout's rest is not seen)
  doc["options"] = opt;
  doc["solver"] = {{"solver", "nnls"},
                   {"algorithm", "Lawson-Hanson active set on the normal equations, each log's intercept eliminated"},
                   {"iterations", fit.nnls_iterations},
                   {"reweightings", fit.reweightings},
                   {"converged", fit.converged},
                   {"time_s", fit.time_s}};
  if (f.model == "pi:rate") {
    nlohmann::json search = nlohmann::json::array();
    for (const auto& [beta, rms] : f.search) search.push_back({{"rate_gain", beta}, {"rms", rms}});
    nlohmann::json windows = nlohmann::json::array();
    for (std::size_t i = 0; i < logs.size(); ++i)
      windows.push_back({{"log", logs[i].name}, {"sample_period_s", f.sample_periods[i]},
                         {"window_samples", rate_window_samples(o.spec.rate_window_s, f.sample_periods[i])}});
    doc["rate_fit"] = {{"per_log", windows},
                       {"rate_scale_rule", "the median |dv/dt| > 0 over every log's fit part"},
                       {"rate_gain_rule",
                        f.rate_gain_rule == "leave-one-log-out"
                            ? "a leave-one-log-out within the logs: each fitted on the others, simulated from its own "
                              "first output at their mean offset, the offset tracked over one input period (validate "
                              "--offset track); the mean of the logs' rms; a grid, then golden section"
                            : "a rolling origin within every log: fitted on every log's share before each split (60, "
                              "70, 80, 90 %), the rms up to the next; a grid, then golden section"},
                       {"selection_rms", f.selection_rms},
                       {"search", search},
                       {"note", "the weights' standard errors are conditional on the chosen rate_gain"}};
    doc["fit"]["inverse_behind_an_actuator"] = [] {
      nlohmann::json a = rate_pi_inverse_advice();
      a.erase("message");
      return a;
    }();
  }
  if (!j.selection.is_null()) doc["model_selection"] = j.selection;
  doc["provenance"] = provenance_to_json({params_hash(f.file), "", ""});
  j.pi = std::move(f);
  return doc;
}

}  // namespace cablelash::detail
