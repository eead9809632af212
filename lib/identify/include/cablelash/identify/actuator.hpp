#pragma once
// The actuator from a log: a second-order position loop with rate and acceleration
// (torque) limits and an optional dead time, fitted by output error (the model simulated
// on the logged command, its motor angle matched to the logged one) with Ceres.
//
//   a_lin = ω_n² (K c(t − d) − θ) − 2 ζ ω_n θ̇,   θ̈ = clamp(a_lin, ±a_max),
//   θ̈ = 0 where |θ̇| has reached r_max and a_lin pushes beyond it,   |θ̇| <= r_max
//
// with c the command interpolated linearly between its samples (held outside them).
// Integrated by RK4 on each sample interval (`substeps` steps, the rate clamped after
// each). Angles in degrees, as logs and `evaluate` have them.
#include <cstddef>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cablelash {

inline constexpr int kActuatorSchemaVersion = 1;

struct ActuatorModel {
  double omega_n = 50.0;            //!< [rad/s] natural frequency, > 0
  double zeta = 0.7;                //!< [-] damping ratio, > 0
  double gain = 1.0;                //!< [-] static gain command -> motor, > 0
  double rate_limit = 1e3;          //!< [deg/s] |θ̇| bound, > 0
  double accel_limit = 1e5;         //!< [deg/s^2] |θ̈| bound (torque limit / inertia), > 0
  double dead_time = 0.0;           //!< [s] command delay, >= 0
  void validate(const std::string& where = "actuator: ") const;  //!< DataError naming the field
};

/// The model's motor angle, rate and "saturated" (|a_lin| > a_max) at the times `t` (strictly
/// increasing) under the command `command_deg`, from rest at the first command value × gain.
struct ActuatorSimulation {
  std::vector<double> motor;      //!< [deg]
  std::vector<double> rate;       //!< [deg/s]
  std::vector<std::uint8_t> saturated;
};
[[nodiscard]] ActuatorSimulation simulate_actuator(const ActuatorModel& model, const std::vector<double>& t,
                                                   const std::vector<double>& command_deg, int substeps = 2,
                                                   double initial_motor_deg = 0.0);

struct ActuatorFitOptions {
  bool fit_dead_time = false;   //!< fit d (else held at 0)
  int max_iterations = 100;     //!< [-] Ceres iterations, >= 1
  int substeps = 2;             //!< [-] RK4 steps per sample interval, >= 1
  void validate() const;        //!< UsageError naming the field
};

struct ActuatorFit {
  ActuatorModel model;
  ActuatorModel standard_errors;   //!< one sigma per field (0 for a field not fitted)
  double rms_deg = 0.0;            //!< [deg] RMS of simulated − logged motor angle
  double motor_range_deg = 0.0;    //!< [deg] max − min of the logged motor angle
  std::size_t samples = 0;
  int iterations = 0;
  std::string termination;         //!< Ceres' termination type
  double time_s = 0.0;             //!< [s] wall time of the fit
  double initial_rms_deg = 0.0;    //!< [deg] at the starting point
};

/// Fits the model to a log (t [s], command and motor [deg]). The starting point: gain 1,
/// ζ 0.7, ω_n from the lag of the motor behind the command, the limits 1.5× the largest
/// motor rate and acceleration moving detection's local slopes see. DataError for logs
/// that cannot be fitted (too short, the motor never moves).
[[nodiscard]] ActuatorFit identify_actuator(const std::vector<double>& t, const std::vector<double>& command,
                                            const std::vector<double>& motor, const ActuatorFitOptions& options = {});

/// The actuator.json document: schema_version, model, the fields with units, standard
/// errors, fit, `inputs` (added by the caller), tool and version.
[[nodiscard]] nlohmann::json actuator_to_json(const ActuatorFit& fit, const nlohmann::json& inputs);
/// Reads an actuator.json (InputError if unreadable, DataError naming the field).
[[nodiscard]] ActuatorModel read_actuator_file(const std::string& path);

}  // namespace cablelash
