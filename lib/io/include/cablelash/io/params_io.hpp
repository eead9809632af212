#pragma once
// The backlash parameter file, written by `identify` and read by `compensate`:
//   {"schema_version": 1, "model": "backlash", "m": ..., "c_r": ..., "c_l": ...,
//    "units": {"input": "deg", "output": "deg", "m": "deg/deg", "c_r": "deg", "c_l": "deg"},
//    ... anything else the writer adds (standard errors, fit, method) ...}
#include <string>

#include <nlohmann/json.hpp>

#include "cablelash/core/backlash.hpp"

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

/// Parses and validates a parameter document; `where` names it in errors
/// ("params.json: c_l: must be <= c_r ...").
[[nodiscard]] ParamsFile params_from_json(const nlohmann::json& doc, const std::string& where);

/// Reads and validates a parameter file. InputError if unreadable, DataError if invalid.
[[nodiscard]] ParamsFile read_params_file(const std::string& path);

/// Throws DataError naming the first non-finite number inside `doc` (its JSON pointer).
void require_finite_numbers(const nlohmann::json& doc, const std::string& where);

}  // namespace cablelash
