#include "cablelash/identify/model_choice.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cablelash/core/error.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {

ModelSpec ModelSpec::parse(const std::string& spec) {
  ModelSpec m;
  if (spec == "backlash" || spec == "pi" || spec == "auto") {
    m.kind = spec;
    return m;
  }
  // auto compares the backlash, the PI and the rate-dependent PI (every command takes each);
  // auto:rate, its name while only compensate took the rate PI, is kept as the same.
  if (spec == "auto:rate") {
    m.kind = "auto";
    m.rate = true;
    return m;
  }
  const std::string usage = "must be backlash, pi, pi:n=K, pi:rate[,n=K][,window=S], auto or auto:rate";
  if (spec.rfind("pi:", 0) != 0) throw FieldError(Problem{"model", "\"" + spec + "\"", usage});
  m.kind = "pi";
  std::size_t at = 3;
  while (at <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', at), spec.size());
    const std::string item = spec.substr(at, comma - at);
    at = comma + 1;
    if (item == "rate" && !m.rate) {
      m.rate = true;
    } else if (item.rfind("n=", 0) == 0 && !m.operators_given) {
      const std::string n = item.substr(2);
      std::size_t used = 0;
      long k = -1;
      try {
        k = std::stol(n, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != n.size() || n.empty() || k < 1 || k > 1000)
        throw FieldError(Problem{"model", "\"" + spec + "\"", "pi:n=K needs a whole number K in [1, 1000]"});
      m.operators = static_cast<std::size_t>(k);
      m.operators_given = true;
    } else if (item.rfind("window=", 0) == 0 && !m.window_given) {
      const std::string w = item.substr(7);
      std::size_t used = 0;
      double x = NAN;
      try {
        x = std::stod(w, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != w.size() || w.empty() || !std::isfinite(x) || !(x > 0.0))
        throw FieldError(Problem{"model", "\"" + spec + "\"", "window=S needs a number of seconds > 0"});
      m.rate_window_s = x;
      m.window_given = true;
    } else {
      throw FieldError(Problem{"model", "\"" + spec + "\"", usage + " (\"" + item + "\" is none of rate, n=K, window=S, or repeated)"});
    }
  }
  if (m.window_given && !m.rate)
    throw FieldError(Problem{"model", "\"" + spec + "\"", "window=S is the rate's window: pi:rate,window=S"});
  return m;
}

std::string ModelSpec::describe() const {
  if (kind == "auto") return rate ? "auto:rate" : "auto";
  if (kind != "pi" || (!operators_given && !rate)) return kind;
  std::string s = "pi:";
  if (rate) s += "rate";
  if (operators_given) s += std::string(rate ? "," : "") + "n=" + std::to_string(operators);
  if (window_given) s += ",window=" + message_number(rate_window_s);
  return s;
}

double simulated_rms(const HysteresisModel& model, const std::vector<double>& v, const std::vector<double>& u,
                     std::size_t from, std::size_t to) {
  if (to <= from) return std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> y = model.apply_from(v, u.front());
  double ss = 0.0;
  for (std::size_t k = from; k < to; ++k) ss += (y[k] - u[k]) * (y[k] - u[k]);
  return std::sqrt(ss / static_cast<double>(to - from));
}

std::size_t fit_samples(const std::vector<double>& t, double holdout) {
  if (!(holdout >= 0.0 && holdout <= 0.95)) throw FieldError(number_problem("holdout", holdout, "must be in [0, 0.95]"));
  const std::size_t samples = t.size();
  if (samples == 0) throw DataError("the log has no samples");
  const double split = t.front() + (1.0 - holdout) * (t.back() - t.front());
  const std::size_t fit =
      holdout > 0.0 ? static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), split) - t.begin()) : samples;
  if (fit < 10 || (holdout > 0.0 && samples - fit < 10))
    throw DataError("the log's " + std::to_string(samples) + " samples split at " + message_number(holdout) +
                    " leave fewer than 10 in a part");
  return fit;
}

nlohmann::json pi_document(const PiFitResult& f, const IdentifySource& s, const RobustLoss& loss,
                           const ModelScore& score, std::size_t fit_n, std::size_t held_n) {
  ModelFile file;
  file.params = f.params;
  file.input_unit = s.input_unit;
  file.output_unit = s.output_unit;
  nlohmann::json doc = model_to_json(file);
  doc["standard_errors"] = {{"weights", f.weight_errors},
                            {"linear_gain", f.linear_gain_error},
                            {"offset", f.offset_error},
                            {"note", "one sigma, independent residuals assumed; 0 where a value is held at its bound 0"}};
  std::vector<std::size_t> at_bound;
  for (std::size_t i = 0; i < f.params.weights.size(); ++i)
    if (f.params.weights[i] == 0.0) at_bound.push_back(i);
  doc["fit"] = {{"rms_simulation", score.rms_fit},
                {"samples", fit_n},
                {"active_operators", f.active},
                {"weights_at_bound", at_bound},
                {"loss", loss.describe()},
                {"unit", s.output_unit}};
  if (held_n > 0) {
    doc["fit"]["rms_held_out"] = score.rms_held_out;
    doc["fit"]["held_out_samples"] = held_n;
  }
  doc["inputs"] = {{"file", s.file},
                   {"samples_hash", s.samples_hash},  // report's log identity, as a backlash's
                   {"columns", {{"time", s.time_column}, {"input", s.input_column}, {"output", s.output_column}}},
                   {"units", {{"time", "s"}, {"input", s.input_unit}, {"output", s.output_unit}}}};
  doc["method"] = "nnls";
  doc["options"] = s.options;
  doc["solver"] = {{"solver", "nnls"},
                   {"algorithm", "Lawson-Hanson active set on the normal equations"},
                   {"iterations", f.nnls_iterations},
                   {"reweightings", f.reweightings},
                   {"converged", f.converged},
                   {"time_s", f.time_s}};
  return doc;
}

nlohmann::json rate_pi_document(const RatePiFitResult& f, const IdentifySource& s, const RobustLoss& loss,
                                const ModelScore& score, std::size_t fit_n, std::size_t held_n) {
  nlohmann::json doc = pi_document(f.fit, s, loss, score, fit_n, held_n);
  ModelFile file;
  file.params = f.params;
  file.input_unit = s.input_unit;
  file.output_unit = s.output_unit;
  const nlohmann::json base = model_to_json(file);
  for (const char* key : {"variant", "rate_gain", "rate_scale", "rate_window_s", "units"}) doc[key] = base.at(key);
  doc["standard_errors"]["rate_gain"] =
      std::isfinite(f.rate_gain_error) ? nlohmann::json(f.rate_gain_error) : nlohmann::json(nullptr);
  doc["standard_errors"]["rate_gain_note"] =
      "one sigma from the curvature of the selection score's sum of squares at rate_gain +- " +
      message_number(f.rate_gain_error_step) +
      " (the weights refitted at each), sigma^2 from the scored residuals; conditional on the fitted share's "
      "weights and assuming independent residuals (null: the score is not convex there)";
  nlohmann::json search = nlohmann::json::array();
  for (const auto& [beta, rms] : f.search) search.push_back({{"rate_gain", beta}, {"rms", rms}});
  doc["rate_fit"] = {
      {"sample_period_s", f.sample_period_s},
      {"window_samples", rate_window_samples(f.params.rate_window_s, f.sample_period_s)},
      {"rate_scale_rule", "the median |dv/dt| > 0 of the fit part"},
      {"rate_gain_rule", "a rolling origin over the fit part: fitted before each split (60, 70, 80, 90 %), the "
                         "rms up to the next; a grid, then golden section"},
      {"selection_rms", f.selection_rms},
      {"search", search},
      {"note", "the weights' standard errors are conditional on the chosen rate_gain"}};
  doc["fit"]["time_s"] = f.time_s;
  return doc;
}

nlohmann::json rate_pi_inverse_advice() {
  return {{"rate_from", "desired"},
          {"why", "behind a servo of finite bandwidth the exact inverse (--rate-from command) is exact no more: it "
                  "takes the rate from its own command, which steps (85 steps over 0.2 mm on data_1_1), and the "
                  "servo's position has not that rate. On the catheter logs' own rate PIs behind 20 and 5 Hz servos "
                  "(docs/models.md) the desired output's rate (--rate-from desired) was better than the classical "
                  "PI's inverse in all 12 runs and its worst case 2.0x the better of the two, where the command's "
                  "rate was worse than the classical PI on data_1_1 (1.03 against 0.59 deg rms at 20 Hz; 0.29 with "
                  "the desired rate) and its worst case 3.6x; the command's rate was the better in 7 of the 12 "
                  "runs (the 0.2-0.5 Hz logs, where it steps rarely): evaluate both behind your actuator"},
          {"message", "inverse behind a real actuator: --rate-from desired (the default; never worse than the "
                      "classical PI's inverse behind 20 and 5 Hz servos on the catheter logs); --rate-from command "
                      "is exact only behind an ideal one and steps (docs/models.md): evaluate both behind yours"}};
}

nlohmann::json selection_document(const std::vector<ModelScore>& scores, std::size_t chosen, double holdout,
                                  std::size_t fit_n, std::size_t held_n, double split_time_s) {
  nlohmann::json c = nlohmann::json::array();
  for (const auto& s : scores) {
    nlohmann::json e = {{"model", s.model}, {"label", s.label}, {"rms_fit", s.rms_fit}};
    if (std::isfinite(s.rms_held_out)) e["rms_held_out"] = s.rms_held_out;
    if (!s.parameters.is_null()) e["parameters"] = s.parameters;
    c.push_back(e);
  }
  return {{"holdout", holdout},
          {"fit_samples", fit_n},
          {"held_out_samples", held_n},
          {"split_time_s", split_time_s},
          {"candidates", c},
          {"chosen", scores.at(chosen).model},
          {"rule", "lowest rms on the held-out part"}};
}

}  // namespace cablelash
