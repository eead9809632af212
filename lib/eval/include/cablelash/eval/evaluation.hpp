#pragma once
// One closed-loop run: a desired output u_d (samples) → an inverse (none, exact, zhou,
// smooth) with the identified model → motor command v → actuator → plant → output u,
// and its metrics over the window t >= settle_s. Two plants behind one request:
//   backlash  the model plant: the actuator (the scenario's motor, an identified actuator
//             or a position servo) + a hysteresis model on its position: the inverse's
//             own (a backlash B, or the PI of a PI params file) or `plant_model`, the
//             model of another params file (design on one log, evaluate on another)
//   cable     the scenario's full cable plant on CVODE (true output angle)
// In the params' units (input_unit, output_unit; degrees for the scenario's motor and the
// cable plant, whatever the "deg" in the names), rates per second, torque in N m.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/eval/backlash_plant.hpp"
#include "cablelash/eval/offset_observer.hpp"
#include "cablelash/eval/servo.hpp"
#include "cablelash/identify/actuator.hpp"
#include "cablelash/plant/cvode.hpp"
#include "cablelash/plant/scenario.hpp"

namespace cablelash {

enum class PlantKind { backlash, cable };

/// "backlash" / "cable" <-> PlantKind; parsing throws UsageError.
[[nodiscard]] PlantKind parse_plant_kind(const std::string& name);
[[nodiscard]] std::string to_string(PlantKind kind);

/// The numbers of a hysteresis model of any kind (a params file's "model" and "variant").
using ModelParams = std::variant<BacklashParams, PiParams, RatePiParams>;
/// "backlash" | "pi" | "pi:rate" (identify's --model spelling of the rate-dependent PI).
[[nodiscard]] std::string model_kind(const ModelParams& params);

/// A model plant from a params file other than the inverse's (--plant params:FILE).
struct PlantModel {
  ModelParams params;    //!< in the inverse's units (the caller checks the file's)
  std::string file;      //!< for the records: the file as given
  std::string hash;      //!< for the records: the hash of the file's values (provenance)
};

/// What stays the same across the runs of a sweep.
struct EvaluationSetup {
  PlantKind plant = PlantKind::backlash;
  Scenario scenario;                   //!< actuator (both plants) and cable (cable plant)
  BacklashParams backlash;             //!< identified B: the inverse's and the model plant's (unless below)
  /// The inverse is this PI (a PI params file) in place of `backlash`'s, and the model
  /// plant's model unless `plant_model`. The adaptive loop estimates its weights, gain, offset.
  std::optional<PiParams> inverse_pi;
  /// The inverse is this rate-dependent PI (a "variant": "rate" file) instead, and the model
  /// plant's model unless `plant_model`; both at the desired samples' mean period
  /// (sample_period_s). Excludes inverse_pi; the adaptive loop estimates its weights, gain,
  /// offset (its thresholds and rate kept).
  std::optional<RatePiParams> inverse_rate_pi;
  /// Where inverse_rate_pi's inverse takes its thresholds' rate (--rate-from).
  RateSource rate_from = kDefaultRateSource;
  /// The model plant's model when it is not the inverse's (backlash plant only).
  std::optional<PlantModel> plant_model;
  std::string input_unit = "deg";      //!< of v, the drive's position, c_r, c_l, thresholds (records only)
  std::string output_unit = "deg";     //!< of u_d, u, the error (records only)
  std::vector<double> t;               //!< [s] desired-output sample times, strictly increasing
  std::vector<double> u_d;             //!< [deg] desired output at t
  double settle_s = 10.0;              //!< [s] metrics count from this time on, >= 0, < t.back()
  ActuatorLoad load;                   //!< backlash plant only: what the cable puts on the motor
  BacklashPlantOptions integrator;     //!< backlash plant only: how it is integrated
  /// backlash plant only: an identified actuator (identify-actuator's actuator.json) in place
  /// of the scenario's motor and `load` (the model has the load the log showed: its own
  /// Jenkins element): its motor angle, then B; torque unknown (0), "saturated" where its
  /// PID asks for more than its torque (acceleration) limit.
  std::optional<ActuatorModel> actuator_model;
  /// backlash plant only: a second-order position servo (or the ideal one) in the params'
  /// input unit in place of the scenario's motor: its position, then B; torque unknown (0).
  /// With it the series are in the params' units, whatever the "deg" in their names.
  std::optional<ServoParams> servo;
  /// --offset-observer: the inverse's desired output less a slow estimate of (measured
  /// output − its model's output), offset_observer.hpp. Unset: the fixed inverse.
  std::optional<OffsetObserver> offset_observer;

  void validate() const;  //!< DataError naming the field
};

/// Metrics over the window t >= settle_s (sample-wise, at the desired output's times).
struct EvaluationMetrics {
  double max_error_deg = 0.0;        //!< [deg] max |u_d − u|
  double rms_error_deg = 0.0;        //!< [deg] RMS of u_d − u
  double max_tracking_deg = 0.0;     //!< [deg] max |v − θm| (how well the actuator follows)
  double peak_rate_deg_s = 0.0;      //!< [deg/s] max |ωm|
  double peak_torque_Nm = 0.0;       //!< [N m] max |τ| (after the limit)
  double saturation_fraction = 0.0;  //!< [-] share of window samples where the PID hit tau_max
  std::size_t window_samples = 0;    //!< [-] samples in the window
  std::optional<CvodeStats> solver;  //!< cable plant only
};

/// The whole run, sample by sample (degrees), and its metrics.
struct EvaluationReport {
  std::vector<double> t;           //!< [s]
  std::vector<double> u_d;         //!< [deg] desired output
  std::vector<double> v;           //!< [deg] motor command
  std::vector<double> motor;       //!< [deg] θm
  std::vector<double> motor_rate;  //!< [deg/s] ωm
  std::vector<double> torque;      //!< [N m] τ
  std::vector<double> u;           //!< [deg] output
  std::vector<double> error;       //!< [deg] u_d − u
  std::vector<double> offset_estimate;  //!< [deg] --offset-observer: d̂ in use per sample (empty: none)
  EvaluationMetrics metrics;
};

/// A plant's samples at setup.t, in radians (what both plants produce; adaptive.hpp too).
struct PlantSeries {
  std::vector<double> motor_rad, rate, torque, output_rad;  //!< [rad], [rad/s], [N m], [rad]
  std::vector<std::uint8_t> saturated;                       //!< 1 where the PID hit tau_max
  std::optional<CvodeStats> stats;                           //!< cable plant only
};

/// Whether the inverse is a PI of either variant (zhou and the backlash RLS do not apply).
[[nodiscard]] bool inverse_is_pi(const EvaluationSetup& setup) noexcept;
/// The desired samples' mean period [s]: the rate-dependent PI runs at it (inverse and plant).
[[nodiscard]] double sample_period_s(const EvaluationSetup& setup);

/// The model plant's model: plant_model, else inverse_rate_pi or inverse_pi, else backlash.
[[nodiscard]] ModelParams plant_model_params(const EvaluationSetup& setup);
/// The inverse's model: inverse_rate_pi or inverse_pi, else backlash.
[[nodiscard]] ModelParams inverse_model_params(const EvaluationSetup& setup);

/// The model's output over the drive's position series [input unit] from rest, as the model
/// plant runs it: a backlash from output 0, a PI from the state whose output is `u_d0` (as
/// near as its plays allow), a rate PI at the sample period `dt` [s].
[[nodiscard]] std::vector<double> model_output(const ModelParams& model, const std::vector<double>& position,
                                               double u_d0, double dt);

/// The command of `inverse` for setup's desired samples, with the inverse's model
/// (compute_inverse or compute_pi_inverse; zhou of a PI: FieldError on "inverse").
[[nodiscard]] std::vector<double> inverse_command(const EvaluationSetup& setup, const InverseOptions& inverse);

/// The backlash plant's actuator: the scenario's motor and PID with the setup's cable load.
[[nodiscard]] ActuatorParams loaded_actuator(const EvaluationSetup& setup);

/// The metrics of `series` under the command `v_rad` over setup's window. SolverError if
/// a metric is not finite (the run diverged).
[[nodiscard]] EvaluationMetrics metrics_of(const EvaluationSetup& setup, const std::vector<double>& v_rad,
                                           const PlantSeries& series);
/// The report (degrees) of a run: series, error and metrics.
[[nodiscard]] EvaluationReport report_of(const EvaluationSetup& setup, const std::vector<double>& v_deg,
                                         const std::vector<double>& v_rad, const PlantSeries& series);

/// The one bound on the smooth filter against the sampling (smooth_pole_problem) for the
/// desired samples of `setup`: FieldError naming zeta or omega. Every run checks it.
void require_filter_within_sampling(const EvaluationSetup& setup, const InverseOptions& inverse);

/// Runs `inverse` on `setup` (validated; the inverse too). Throws DataError / UsageError for
/// bad input, SolverError when CVODE fails (naming the flag, time and step).
[[nodiscard]] EvaluationReport evaluate(const EvaluationSetup& setup, const InverseOptions& inverse);

/// Only the metrics (what a sweep needs: no series kept). `validated`: the caller has
/// validated `setup` already (a sweep does once, not per run).
[[nodiscard]] EvaluationMetrics evaluate_metrics(const EvaluationSetup& setup, const InverseOptions& inverse,
                                                 bool validated = false);

/// Same with a ready motor command `v_deg` at setup.t (no inverse).
[[nodiscard]] EvaluationReport evaluate_motor_command(const EvaluationSetup& setup, const std::vector<double>& v_deg);

}  // namespace cablelash
