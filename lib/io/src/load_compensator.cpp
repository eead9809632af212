#include "cablelash/io/load_compensator.hpp"

#include <cmath>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

namespace {

double number_at(const nlohmann::json& value, const std::string& key, const std::string& where) {
  if (!value.is_number()) throw DataError(where + ": " + key + ": must be a number, got " + value.dump());
  return value.get<double>();
}

std::string string_at(const nlohmann::json& value, const std::string& key, const std::string& where) {
  if (!value.is_string()) throw DataError(where + ": " + key + ": must be a string, got " + value.dump());
  return value.get<std::string>();
}

}  // namespace

CompensatorSettings compensator_settings_from_json(const nlohmann::json& doc, const std::string& where) {
  if (!doc.is_object()) throw DataError(where + ": must be a JSON object, got " + doc.dump());
  CompensatorSettings s;
  bool rate_given = false, period_given = false;
  for (auto it = doc.begin(); it != doc.end(); ++it) {
    const std::string& key = it.key();
    const nlohmann::json& v = it.value();
    if (key == "inverse") {
      s.inverse.kind = parse_inverse_kind(string_at(v, key, where));
    } else if (key == "zeta") {
      s.inverse.zeta = number_at(v, key, where);
    } else if (key == "omega") {
      s.inverse.omega = number_at(v, key, where);
    } else if (key == "k") {
      s.inverse.k = number_at(v, key, where);
    } else if (key == "dead_band") {
      s.inverse.dead_band = number_at(v, key, where);
    } else if (key == "rate_from") {
      s.rate_from = string_at(v, key, where);
    } else if (key == "rate_hz") {
      const double rate = number_at(v, key, where);
      if (!std::isfinite(rate) || !(rate > 0.0))
        throw FieldError(number_problem("rate_hz", rate, "must be a finite number > 0 [Hz]"), where);
      s.sample_period_s = 1.0 / rate;
      rate_given = true;
    } else if (key == "sample_period_s") {
      s.sample_period_s = number_at(v, key, where);
      period_given = true;
    } else if (key == "model_period_s") {
      s.model_period_s = number_at(v, key, where);
    } else {
      throw DataError(where + ": " + key +
                      ": unknown key (expected inverse, zeta, omega, k, dead_band, rate_hz, sample_period_s, "
                      "model_period_s, rate_from)");
    }
  }
  if (rate_given && period_given)
    throw DataError(where + ": rate_hz: give rate_hz or sample_period_s, not both");
  return s;
}

CheckResult rate_from_problem(const std::string& rate_from, const ModelFile* file) {
  if (rate_from.empty() || (file != nullptr && file->rate_pi() != nullptr)) return std::nullopt;
  return Problem{"rate_from", rate_from,
                 std::string("only a rate-dependent PI's inverse has a rate to take; the params are a ") +
                     (file != nullptr && file->pi() ? "classical PI" : "backlash") + " (no rate): leave it out"};
}

Compensator make_compensator(const ModelFile& file, const CompensatorSettings& s) {
  s.inverse.validate();
  if (auto p = rate_from_problem(s.rate_from, &file)) throw FieldError(*p);
  if (const BacklashParams* b = file.backlash()) return Compensator(*b, s.inverse, s.sample_period_s);
  if (const PiParams* p = file.pi()) return Compensator(*p, s.inverse, s.sample_period_s);
  const RateSource from = s.rate_from.empty() ? kDefaultRateSource : parse_rate_source(s.rate_from);
  return Compensator(*file.rate_pi(), s.inverse, s.sample_period_s, from, s.model_period_s);
}

Compensator load_compensator(const std::string& params_path, const CompensatorSettings& settings) {
  return make_compensator(read_model_file(params_path, PiVariants::rate), settings);
}

}  // namespace cablelash
