#pragma once
// The actuator from a log: a servo (a PID position loop on a motor with a torque limit,
// viscous damping and a cable's friction load), everything per unit inertia because a log
// of command c and motor angle θ shows the torques only divided by the inertia. Fitted by
// output error (the model simulated on the logged command, its motor angle matched to the
// logged one) with Ceres, derivatives by automatic differentiation (ceres::Jet) through
// the same simulation.
//
//   e = c(t − d) − θ,   İ = e,   u = kp e + ki I + kd (ċ(t − d) − θ̇)
//   θ̈ = clamp(u, ±accel_limit) − viscous θ̇ − coulomb · δ / (w/2)
//   δ = clamp(θ − p, ±w/2)   (p the load's slider: p = θ − δ after every step)
//
// The load is a Jenkins element (a spring in series with a Coulomb slider): while the
// motor drives the cable it pulls the friction `coulomb`, across a reversal that load
// turns round over the motor travel w (`load_width`) — what the backlash plant puts on the
// true motor (backlash_plant.hpp; there w is the band's width). c is the command
// interpolated linearly between its samples (held outside them), ċ the segment's slope.
// RK4 on each sample interval, at least `substeps` steps and enough that h |λ| <= 1 (λ the
// loop's fastest pole, a Fujiwara bound), δ clamped at every stage (a Lipschitz
// right-hand side), the same scheme for doubles and ceres::Jet. The clamps are not
// smoothed: Jets through them are the exact derivatives of the discrete simulation off the
// switching instants (docs/adaptive.md: smoothing biased the fit and did not help it).
// Angles in degrees, as logs and `evaluate` have them.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cablelash {

/// actuator.json: schema 2, model "pid_servo". Schema 1 ("second_order_limited", a
/// kinematic 2nd-order model with rate and acceleration limits) is refused with a message.
inline constexpr int kActuatorSchemaVersion = 2;
inline constexpr const char* kActuatorModelName = "pid_servo";

struct ActuatorModel {
  double kp = 1e4;           //!< [1/s^2] proportional gain / inertia, > 0
  double ki = 0.0;           //!< [1/s^3] integral gain / inertia, >= 0
  double kd = 100.0;         //!< [1/s] derivative gain / inertia, >= 0
  double accel_limit = 1e5;  //!< [deg/s^2] torque limit / inertia, > 0
  double viscous = 0.0;      //!< [1/s] viscous damping / inertia, >= 0
  double coulomb = 0.0;      //!< [deg/s^2] the load's friction torque / inertia, >= 0
  double load_width = 1.0;   //!< [deg] motor travel over which the load reverses, > 0
  double dead_time = 0.0;    //!< [s] command delay, >= 0

  /// The linear loop's natural frequency √kp [rad/s] and damping (kd + viscous) / (2 √kp).
  [[nodiscard]] double omega_n() const;
  [[nodiscard]] double zeta() const;
  void validate(const std::string& where = "actuator: ") const;  //!< DataError naming the field
};

/// The model's motor angle, rate and "saturated" (|u| > accel_limit) at the times `t`
/// (strictly increasing) under the command `command_deg`, from rest at
/// `initial_motor_deg` (integral 0, the load relaxed: δ = 0).
struct ActuatorSimulation {
  std::vector<double> motor;      //!< [deg]
  std::vector<double> rate;       //!< [deg/s]
  std::vector<std::uint8_t> saturated;
};
[[nodiscard]] ActuatorSimulation simulate_actuator(const ActuatorModel& model, const std::vector<double>& t,
                                                   const std::vector<double>& command_deg, int substeps = 2,
                                                   double initial_motor_deg = 0.0);

/// The model run causally, a stretch of samples at a time, for a loop that decides the
/// command as it goes (evaluate_adaptive with --actuator): the same arithmetic as
/// simulate_actuator, so run in any blocks it gives its results to the bit. It stands at a
/// sample (0 at construction, from rest at `initial_motor_deg`); advancing to sample b reads
/// the commands up to b only (the dead time looks back), sample j's flag "saturated"
/// (the drive from t_j − d on, the segment after it) included for the samples it passes.
class ActuatorStepper {
 public:
  /// `t` [s] strictly increasing, at least 2 samples (DataError naming what is wrong).
  ActuatorStepper(const ActuatorModel& model, std::vector<double> t, int substeps = 2, double initial_motor_deg = 0.0);
  ~ActuatorStepper();
  ActuatorStepper(ActuatorStepper&&) noexcept;
  ActuatorStepper& operator=(ActuatorStepper&&) noexcept;

  /// From the current sample to sample b (sample() <= b < t.size()) under command_deg [deg]
  /// (size > b; entries after b are not read); records the samples sample()..b − 1.
  void advance_to(std::size_t b, const std::vector<double>& command_deg);

  [[nodiscard]] std::size_t sample() const;  //!< [-] the current sample
  [[nodiscard]] double motor_deg() const;    //!< [deg] at the current sample
  [[nodiscard]] double rate_deg_s() const;   //!< [deg/s] at the current sample
  /// The current sample's "saturated" with the command held after command_deg[sample()]
  /// (as simulate_actuator's last sample, and its run of the commands decided so far).
  [[nodiscard]] bool saturated(const std::vector<double>& command_deg) const;
  /// Samples 0..sample() − 1 as simulate_actuator has them.
  [[nodiscard]] const ActuatorSimulation& passed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// How the fit's Jacobian is computed: forward-mode automatic differentiation through the
/// simulation (one pass), or central differences (17 simulations; the peer of the bench).
enum class ActuatorDerivatives { automatic, numeric };

struct ActuatorFitOptions {
  bool fit_dead_time = false;   //!< fit d (else held at 0)
  bool fit_integral = true;     //!< fit ki (else held at 0: a PD loop)
  bool fit_load = true;         //!< fit coulomb and load_width (else no load)
  bool fit_viscous = true;      //!< fit viscous (else held at 0)
  ActuatorDerivatives derivatives = ActuatorDerivatives::automatic;
  int max_iterations = 100;     //!< [-] Ceres iterations of all stages together, >= 1
  int substeps = 2;             //!< [-] RK4 steps per sample interval (at least) on the whole log, >= 1
  std::optional<ActuatorModel> initial;  //!< the starting point (else from the log, as below)
  void validate() const;        //!< UsageError naming the field
};

struct ActuatorFit {
  ActuatorModel model;
  ActuatorModel standard_errors;   //!< one sigma per field (0 held, NaN not excited by the log)
  double rms_deg = 0.0;            //!< [deg] RMS of simulated − logged motor angle
  double motor_range_deg = 0.0;    //!< [deg] max − min of the logged motor angle
  std::size_t samples = 0;
  int iterations = 0;
  std::string termination;         //!< Ceres' termination type
  double time_s = 0.0;             //!< [s] wall time of the fit
  double initial_rms_deg = 0.0;    //!< [deg] at the starting point
};

/// Fits the model to a log (t [s], command and motor [deg]) by output error, in two stages.
/// Output error over a long log is rugged (where torque limit and friction nearly balance,
/// stick-slip turns small differences into different motions seconds later), so the basin
/// is found on short chunks: the 6 one-second chunks where the motor travels most, each
/// simulated from rest 0.5 s before it. Their starting points: a grid around what the log
/// shows (ω_n ≈ 1.4 / the lag that best aligns motor and command; the torque limit's scale
/// 1.5× the largest acceleration of moving detection's local slopes; the load width's the
/// motor's range), the best two refined by a coordinate search, LM from each. The best is
/// then polished on the whole log, one simulation from its start. DataError for logs that
/// cannot be fitted (too short, the motor never moves).
[[nodiscard]] ActuatorFit identify_actuator(const std::vector<double>& t, const std::vector<double>& command,
                                            const std::vector<double>& motor, const ActuatorFitOptions& options = {});

/// The output-error residuals (simulated − logged motor angle, every sample) and their
/// Jacobian by the fit's derivatives at `model`, row-major samples × 8 in the order of
/// ActuatorModel's fields; for tests that compare automatic and numeric derivatives.
struct ActuatorResiduals {
  std::vector<double> residuals;  //!< [deg]
  std::vector<double> jacobian;   //!< [deg per unit of the field]
};
[[nodiscard]] ActuatorResiduals actuator_residuals(const ActuatorModel& model, const std::vector<double>& t,
                                                   const std::vector<double>& command, const std::vector<double>& motor,
                                                   ActuatorDerivatives derivatives, int substeps = 2);

/// The actuator.json document: schema_version, model, the fields with units, the derived
/// ω_n and ζ, standard errors, fit, `inputs` (added by the caller), tool and version.
[[nodiscard]] nlohmann::json actuator_to_json(const ActuatorFit& fit, const nlohmann::json& inputs);
/// Reads an actuator.json (InputError if unreadable, DataError naming the field).
[[nodiscard]] ActuatorModel read_actuator_file(const std::string& path);

}  // namespace cablelash
