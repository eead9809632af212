#pragma once
// The backlash parameter file, written by `identify` and read by `compensate`:
//   {"schema_version": 1, "model": "backlash", "m": ..., "c_r": ..., "c_l": ...,
//    "units": {"input": "deg", "output": "deg", "m": "deg/deg", "c_r": "deg", "c_l": "deg"},
//    ... anything else the writer adds (standard errors, fit, method) ...}
// or a Prandtl–Ishlinskii model (docs/models.md):
//   {"schema_version": 1, "model": "pi", "thresholds": [...], "weights": [...],
//    "linear_gain": g, "offset": d, "units": {"input": "mm", "output": "deg",
//    "thresholds": "mm", "weights": "deg/mm", "linear_gain": "deg/mm", "offset": "deg"}, ...}
// or the rate-dependent PI (core/rate_pi_model.hpp), a PI with a "variant" key:
//   {..., "model": "pi", "variant": "rate", ..., "rate_gain": beta, "rate_scale": s,
//    "rate_window_s": w, "units": {..., "rate_gain": "1", "rate_scale": "mm/s", "rate_window_s": "s"}}
// A file without "model" is a backlash (as written before the key existed); a PI without
// "variant" is the classical one. A reader refuses a variant it does not take by name.
#include <memory>
#include <string>
#include <span>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/hysteresis_model.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/rate_pi_model.hpp"

namespace cablelash {

inline constexpr int kParamsSchemaVersion = 1;

/// What a parameter file holds beyond the numbers: the units they are in.
struct ParamsFile {
  BacklashParams params;
  std::string input_unit = "deg";   //!< unit of v, c_r, c_l
  std::string output_unit = "deg";  //!< unit of u
};

/// The base document for `file` (schema, model, m, c_r, c_l, units, tool version).
/// Throws DataError if a value is not finite (nlohmann-json would write NaN as null).
[[nodiscard]] nlohmann::json params_to_json(const ParamsFile& file);

/// Parses and validates a backlash parameter document; `where` names it in errors
/// ("params.json: c_l: must be <= c_r ..."). A PI document is refused by its kind.
[[nodiscard]] ParamsFile params_from_json(const nlohmann::json& doc, const std::string& where);

/// Reads and validates a backlash parameter file. InputError if unreadable, DataError if
/// invalid or of another model kind.
[[nodiscard]] ParamsFile read_params_file(const std::string& path);

/// Which PI variants a reader takes besides the classical one. Commands whose every use of
/// the model goes through HysteresisModel with the samples' period take the rate variant;
/// the others refuse it by name (exit 65) rather than read it as the classical PI.
enum class PiVariants { classical_only, rate };

/// A parameter file of any model kind: its numbers and units.
struct ModelFile {
  std::variant<BacklashParams, PiParams, RatePiParams> params;
  std::string input_unit = "deg";   //!< unit of v (and of c_r, c_l, the thresholds)
  std::string output_unit = "deg";  //!< unit of u

  /// "backlash" or "pi" (the rate variant is a "pi" too: the file's "model" key).
  [[nodiscard]] std::string_view kind() const noexcept { return params.index() == 0 ? "backlash" : "pi"; }
  /// "" or "rate": the file's "variant" key.
  [[nodiscard]] std::string_view variant() const noexcept { return params.index() == 2 ? "rate" : ""; }
  [[nodiscard]] const BacklashParams* backlash() const noexcept { return std::get_if<BacklashParams>(&params); }
  /// The classical PI (nullptr for the rate variant, which has its own accessor).
  [[nodiscard]] const PiParams* pi() const noexcept { return std::get_if<PiParams>(&params); }
  [[nodiscard]] const RatePiParams* rate_pi() const noexcept { return std::get_if<RatePiParams>(&params); }
  /// The model (BacklashModel or PiModel) of these numbers. DataError for the rate
  /// variant, whose rate needs the samples' period: model_at().
  [[nodiscard]] std::shared_ptr<const HysteresisModel> model() const;
  /// The model for samples `sample_period_s` [s] apart (any kind; the rate variant's
  /// window is that many samples of this period).
  [[nodiscard]] std::shared_ptr<const HysteresisModel> model_at(double sample_period_s) const;
  /// The model at zero rate (any kind; the rate variant's classical PI, whose slope and
  /// loop width at zero rate are the rate model's): for slopes and widths, which need no
  /// sample period (model_at(1.0) did, and refused a 0.05 s window as below half of 1 s).
  [[nodiscard]] std::shared_ptr<const HysteresisModel> at_zero_rate() const;
  /// The model run over samples at times `t` [s], the one way every command builds it from
  /// a series: the rate variant at rate_sample_period_s(t, what) (uniform samples, else
  /// DataError naming the gap), its window checked against that period and against the
  /// samples' span ("rate_window_s" longer than `t` spans is never a measured rate).
  [[nodiscard]] std::shared_ptr<const HysteresisModel> model_over(std::span<const double> t, std::string_view what) const;
};

/// The backlash or classical PI of `file` (the two kinds every model consumer takes);
/// DataError naming the variant for a rate-dependent PI.
[[nodiscard]] std::variant<BacklashParams, PiParams> classical_params(const ModelFile& file);

/// The base document of any kind (schema, model, its numbers, units, tool version);
/// a backlash's is params_to_json's. Throws DataError if a value is not finite.
[[nodiscard]] nlohmann::json model_to_json(const ModelFile& file);

/// Parses and validates a document of any kind ("model" missing: backlash). Errors name
/// the key: "p.json: weights[2]: must be >= 0, got -0.5".
/// A "variant" the reader does not take: DataError naming it ("p.json: variant: \"rate\" ...").
[[nodiscard]] ModelFile model_from_json(const nlohmann::json& doc, const std::string& where,
                                        PiVariants accepted = PiVariants::classical_only);

/// Reads and validates a parameter file of any kind. InputError if unreadable, DataError if invalid.
[[nodiscard]] ModelFile read_model_file(const std::string& path, PiVariants accepted = PiVariants::classical_only);

/// Throws DataError naming the first non-finite number inside `doc` (its JSON pointer).
void require_finite_numbers(const nlohmann::json& doc, const std::string& where);

}  // namespace cablelash
