#pragma once
// The stepping compensator (core/compensator.hpp) from a params file and the inverse's
// settings, with compensate's checks and messages: the model's numbers (params_io), the
// inverse's options, --rate-from only for a rate PI, the smooth filter's pole bound. The
// compensator itself holds only numbers; this is where files and JSON are read.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "cablelash/core/compensator.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {

/// How the compensator runs.
struct CompensatorSettings {
  InverseOptions inverse;
  /// A rate PI's rate source ("desired", "command"); "" = kDefaultRateSource. Refused for a
  /// model without a rate, as compensate refuses --rate-from.
  std::string rate_from;
  double sample_period_s = 0.001;  //!< [s] the fixed period; 0 = each step gives its dt
  /// [s] the period a rate PI's window counts samples of with per-step dt (0: the fixed period).
  double model_period_s = 0.0;
};

/// The settings of a JSON object (the C ABI's and Python's options), every key optional:
///   {"inverse": "smooth", "zeta": 1, "omega": 50, "k": 1, "dead_band": 0,
///    "rate_hz": 1000 | "sample_period_s": 0.001 (0: per-step dt), "model_period_s": 0,
///    "rate_from": "desired"}
/// DataError "where: key: ..." for an unknown key, a wrong type or a bad value.
[[nodiscard]] CompensatorSettings compensator_settings_from_json(const nlohmann::json& doc, const std::string& where);

/// compensate's refusal of a rate source for a model without a rate (nothing otherwise);
/// `file` nullptr: backlash values given directly.
[[nodiscard]] CheckResult rate_from_problem(const std::string& rate_from, const ModelFile* file);

/// The compensator of a model already read (`file`) under `settings`. FieldError naming
/// the field (the inverse's, rate_from, sample_period_s), as compensate does.
[[nodiscard]] Compensator make_compensator(const ModelFile& file, const CompensatorSettings& settings);

/// Reads `params_path` (any model: backlash, PI, rate PI; InputError if unreadable,
/// DataError naming the file and key if invalid) and builds its compensator.
[[nodiscard]] Compensator load_compensator(const std::string& params_path, const CompensatorSettings& settings);

namespace io {
using cablelash::load_compensator;  // the spelling, cablelash::io::load_compensator
using cablelash::make_compensator;
}  // namespace io

}  // namespace cablelash
