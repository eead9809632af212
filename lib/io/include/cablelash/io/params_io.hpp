#pragma once
// The backlash parameter file, written by `identify` and read by `compensate`:
//   {"schema_version": 1, "model": "backlash", "m": ..., "c_r": ..., "c_l": ...,
//    "units": {"input": "deg", "output": "deg", "m": "deg/deg", "c_r": "deg", "c_l": "deg"},
//    ... anything else the writer adds (standard errors, fit, method) ...}
// or a Prandtl–Ishlinskii model (docs/models.md):
//   {"schema_version": 1, "model": "pi", "thresholds": [...], "weights": [...],
//    "linear_gain": g, "offset": d, "units": {"input": "mm", "output": "deg",
//    "thresholds": "mm", "weights": "deg/mm", "linear_gain": "deg/mm", "offset": "deg"}, ...}
// A file without "model" is a backlash (as written before the key existed).
#include <memory>
#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/hysteresis_model.hpp"
#include "cablelash/core/pi_model.hpp"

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

/// A parameter file of any model kind: its numbers and units.
struct ModelFile {
  std::variant<BacklashParams, PiParams> params;
  std::string input_unit = "deg";   //!< unit of v (and of c_r, c_l, the thresholds)
  std::string output_unit = "deg";  //!< unit of u

  [[nodiscard]] std::string_view kind() const noexcept { return params.index() == 0 ? "backlash" : "pi"; }
  [[nodiscard]] const BacklashParams* backlash() const noexcept { return std::get_if<BacklashParams>(&params); }
  [[nodiscard]] const PiParams* pi() const noexcept { return std::get_if<PiParams>(&params); }
  /// The model (BacklashModel or PiModel) of these numbers.
  [[nodiscard]] std::shared_ptr<const HysteresisModel> model() const;
};

/// The base document of any kind (schema, model, its numbers, units, tool version);
/// a backlash's is params_to_json's. Throws DataError if a value is not finite.
[[nodiscard]] nlohmann::json model_to_json(const ModelFile& file);

/// Parses and validates a document of any kind ("model" missing: backlash). Errors name
/// the key: "p.json: weights[2]: must be >= 0, got -0.5".
[[nodiscard]] ModelFile model_from_json(const nlohmann::json& doc, const std::string& where);

/// Reads and validates a parameter file of any kind. InputError if unreadable, DataError if invalid.
[[nodiscard]] ModelFile read_model_file(const std::string& path);

/// Throws DataError naming the first non-finite number inside `doc` (its JSON pointer).
void require_finite_numbers(const nlohmann::json& doc, const std::string& where);

}  // namespace cablelash
