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
  const std::string prefix = "pi:n=";
  if (spec.rfind(prefix, 0) == 0) {
    const std::string n = spec.substr(prefix.size());
    std::size_t used = 0;
    long k = -1;
    try {
      k = std::stol(n, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != n.size() || n.empty() || k < 1 || k > 1000)
      throw FieldError(Problem{"model", "\"" + spec + "\"", "pi:n=K needs a whole number K in [1, 1000]"});
    m.kind = "pi";
    m.operators = static_cast<std::size_t>(k);
    m.operators_given = true;
    return m;
  }
  throw FieldError(Problem{"model", "\"" + spec + "\"", "must be backlash, pi, pi:n=K or auto"});
}

std::string ModelSpec::describe() const {
  if (kind == "pi" && operators_given) return "pi:n=" + std::to_string(operators);
  return kind;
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
