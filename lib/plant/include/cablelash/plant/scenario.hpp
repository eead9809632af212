#pragma once
// A simulation scenario: plant parameters, the motor command, the log's sample rate, the
// sensors and the solver settings, read from a JSON file (schema in docs/plant.md):
//
//   {"schema_version": 1, "name": "laprotek", "description": "...",
//    "plant":   {"J_m": 2e-5, ..., "friction": "smooth_coulomb"},      SI units
//    "command": {"trajectory": "sine:amp=10,freq=0.1", "duration_s": 60},  degrees
//    "log":     {"rate_hz": 1000},
//    "sensors": {"motor_resolution_deg": 0.18, "output_resolution_deg": 0.025,
//                "noise_std_deg": 0, "seed": 1},
//    "solver":  {"rtol": 1e-6, "atol": 1e-7, "max_order": 5, "max_step": 0,
//                "max_steps": 1000000, "stability_limit_detection": false}}
//
// Every object is optional (defaults below); unknown keys and out-of-range values are
// DataErrors naming the file and key ("s.json: plant.mu: must be >= 0, got -0.1").
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/plant/cable_plant.hpp"
#include "cablelash/plant/cvode.hpp"

namespace cablelash {

inline constexpr int kScenarioSchemaVersion = 1;

/// What the encoders report: the true angle plus white noise, quantized.
struct SensorSettings {
  double motor_resolution_deg = 0.0;   //!< [deg] motor encoder step, >= 0 (0: not quantized)
  double output_resolution_deg = 0.0;  //!< [deg] output encoder step, >= 0 (0: not quantized)
  double noise_std_deg = 0.0;          //!< [deg] noise standard deviation on both angles, >= 0
  std::uint64_t seed = 1;              //!< [-] seed of the noise generator

  [[nodiscard]] CheckResult check(const std::string& prefix = "sensors.") const;  //!< the first bad key
  void validate(const std::string& prefix = "sensors.") const;  //!< throws check()'s problem
};

/// The field table of SensorSettings (section "sensors").
[[nodiscard]] const FieldTable<SensorSettings>& sensor_settings_fields();

struct Scenario {
  std::string name;          //!< short name ("laprotek")
  std::string description;   //!< one paragraph: what it models and how it was calibrated
  CablePlantParams plant;    //!< SI units
  std::string command = "sine:amp=10,freq=0.1";  //!< motor command, trajectory spec [deg]
  double duration_s = 10.0;  //!< [s] simulated time, > 0
  double log_rate_hz = 1000.0;  //!< [Hz] log sample rate, > 0
  SensorSettings sensors;
  CvodeSettings solver;

  /// The first bad key of any part ("plant.mu", "command.duration_s"), or nothing.
  [[nodiscard]] CheckResult check() const;
  /// Throws check()'s problem as a FieldError; messages start with `where` (a file name).
  void validate(const std::string& where = "") const;
};

/// Parses and validates a scenario document. `where` prefixes messages.
[[nodiscard]] Scenario scenario_from_json(const nlohmann::json& doc, const std::string& where);

/// The complete document (every key, defaults included) that reads back as `scenario`.
[[nodiscard]] nlohmann::json scenario_to_json(const Scenario& scenario);

/// Every key of a scenario, dotted ("name", "plant.mu", "solver.rtol"), in table order.
[[nodiscard]] std::vector<std::string> scenario_keys();

/// docs/scenario-keys.md: every key's unit, default, rule and description, from the tables.
[[nodiscard]] std::string scenario_keys_markdown();

/// Names of the scenarios bundled with cablelash ("laprotek", "polymer").
[[nodiscard]] std::vector<std::string> bundled_scenario_names();

/// The JSON text of a bundled scenario (compiled in from data/scenarios/), or "" if none.
[[nodiscard]] std::string bundled_scenario_text(const std::string& name);

/// The hash of a scenario's values (scenario_to_json, every key): equal scenarios hash
/// equal wherever they came from (a bundled name, a file, --set).
[[nodiscard]] std::string scenario_hash(const Scenario& scenario);

/// The bundled scenario `scenario` is, value for value ("laprotek"), or "" when it is none
/// of them (a file of its own, or a bundled one changed by --set).
[[nodiscard]] std::string bundled_scenario_of(const Scenario& scenario);

/// Sets `key` (a dotted path such as "plant.mu") in `doc` to `value`, parsed as JSON when
/// it is a JSON literal (number, true, false) and as a string otherwise (text keys always as
/// text). Throws FieldError (field "overrides") for a malformed assignment; an unknown key
/// or a bad value is caught later by scenario_from_json.
void apply_scenario_override(nlohmann::json& doc, const std::string& assignment);

/// A bundled scenario by name, or a scenario file by path, with `overrides` ("key=value")
/// applied. InputError if the file cannot be read, DataError if it is invalid.
[[nodiscard]] Scenario load_scenario(const std::string& name_or_path,
                                     const std::vector<std::string>& overrides = {});

}  // namespace cablelash
