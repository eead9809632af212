// The actuator file: the fit as JSON (actuator.json, schema 2) and the model read back (actuator.hpp).
#include "cablelash/identify/actuator.hpp"

#include <cmath>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"

namespace cablelash {

nlohmann::json actuator_to_json(const ActuatorFit& fit, const nlohmann::json& inputs) {
  auto number_or_null = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  const ActuatorModel& m = fit.model;
  const ActuatorModel& e = fit.standard_errors;
  return {{"schema_version", kActuatorSchemaVersion},
          {"model", kActuatorModelName},
          {"tool", "cablelash identify-actuator"},
          {"version", kVersion},
          {"kp", m.kp},
          {"ki", m.ki},
          {"kd", m.kd},
          {"accel_limit", m.accel_limit},
          {"viscous", m.viscous},
          {"coulomb", m.coulomb},
          {"load_width", m.load_width},
          {"dead_time", m.dead_time},
          {"units", {{"kp", "1/s^2"}, {"ki", "1/s^3"}, {"kd", "1/s"}, {"accel_limit", "deg/s^2"}, {"viscous", "1/s"},
                     {"coulomb", "deg/s^2"}, {"load_width", "deg"}, {"dead_time", "s"},
                     {"omega_n", "rad/s"}, {"zeta", "-"}}},
          {"derived", {{"omega_n", m.omega_n()}, {"zeta", m.zeta()}}},
          {"standard_errors", {{"kp", number_or_null(e.kp)}, {"ki", number_or_null(e.ki)}, {"kd", number_or_null(e.kd)},
                               {"accel_limit", number_or_null(e.accel_limit)}, {"viscous", number_or_null(e.viscous)},
                               {"coulomb", number_or_null(e.coulomb)}, {"load_width", number_or_null(e.load_width)},
                               {"dead_time", number_or_null(e.dead_time)}}},
          {"fit", {{"rms_deg", fit.rms_deg}, {"initial_rms_deg", fit.initial_rms_deg},
                   {"motor_range_deg", fit.motor_range_deg}, {"rms_fraction_of_range", fit.rms_deg / fit.motor_range_deg},
                   {"samples", fit.samples}, {"iterations", fit.iterations}, {"termination", fit.termination},
                   {"time_s", fit.time_s}}},
          {"inputs", inputs}};
}

ActuatorModel read_actuator_file(const std::string& path) {
  const std::string text = read_file(path);
  const nlohmann::json doc = parse_json_strict(text, path);
  if (!doc.is_object()) throw DataError(path + ": must be a JSON object");
  const bool hysteresis_model = doc.contains("model") && (doc.at("model") == "backlash" || doc.at("model") == "pi");
  if (hysteresis_model || (!doc.contains("model") && doc.contains("m") && doc.contains("c_r") && doc.contains("c_l")))
    throw DataError(path + ": is a parameter file of identify (its backlash or hysteresis model), not an actuator file: "
                    "--actuator takes the actuator.json of identify-actuator");
  if (doc.contains("schema_version") && doc.at("schema_version") == 1 &&
      (!doc.contains("model") || doc.at("model") == "second_order_limited"))
    throw DataError(path + ": schema_version 1 (model \"second_order_limited\", kinematic) is no longer read: "
                    "fit the log again with identify-actuator (schema_version " +
                    std::to_string(kActuatorSchemaVersion) + ", model \"" + kActuatorModelName + "\")");
  if (!doc.contains("schema_version") || doc.at("schema_version") != kActuatorSchemaVersion)
    throw DataError(path + ": schema_version: expected " + std::to_string(kActuatorSchemaVersion));
  if (!doc.contains("model") || doc.at("model") != kActuatorModelName)
    throw DataError(path + ": model: expected \"" + std::string(kActuatorModelName) +
                    "\" (an actuator.json of identify-actuator)");
  auto number = [&](const char* key) {
    if (!doc.contains(key)) throw DataError(path + ": " + key + ": missing");
    if (!doc.at(key).is_number()) throw DataError(path + ": " + key + ": must be a number, got " + doc.at(key).dump());
    return doc.at(key).get<double>();
  };
  ActuatorModel m{number("kp"),      number("ki"),      number("kd"),         number("accel_limit"),
                  number("viscous"), number("coulomb"), number("load_width"), number("dead_time")};
  m.validate(path + ": ");
  return m;
}

}  // namespace cablelash
