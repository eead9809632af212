// Closed-loop evaluation of backlash inverses on the cable plant (see closed_loop.hpp).
#include "cablelash/eval/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cablelash/core/error.hpp"
#include "cablelash/core/units.hpp"
#include "cablelash/identify/identify.hpp"

namespace cablelash {


void ClosedLoopOptions::validate() const {
  auto positive = [](const char* name, double x) {
    if (!(std::isfinite(x) && x > 0.0)) throw DataError(std::string("closed loop: ") + name + ": must be > 0");
  };
  positive("duration_s", duration_s);
  positive("command_rate_hz", command_rate_hz);
  positive("log_rate_hz", log_rate_hz);
  if (!(std::isfinite(settle_s) && settle_s >= 0.0 && settle_s < duration_s)) {
    throw DataError("closed loop: settle_s: must be in [0, duration_s)");
  }
}

TrackingError evaluate_command(const Scenario& scenario, const std::vector<double>& t,
                               const std::vector<double>& v_deg, const Trajectory& u_d_deg,
                               const ClosedLoopOptions& options) {
  options.validate();
  std::vector<double> v_rad(v_deg.size());
  std::transform(v_deg.begin(), v_deg.end(), v_rad.begin(), [](double v) { return deg_to_rad(v); });
  const MotorCommand command = MotorCommand::from_samples(t, std::move(v_rad));
  TrackingError r;
  r.log = simulate(scenario, command, {options.duration_s, options.log_rate_hz, true});
  double sum2 = 0.0;
  std::size_t count = 0;
  r.desired.reserve(r.log.t.size());
  for (std::size_t k = 0; k < r.log.t.size(); ++k) {
    const double desired = deg_to_rad(u_d_deg.value(r.log.t[k]));
    r.desired.push_back(desired);
    if (r.log.t[k] < options.settle_s) continue;
    const double out = options.measured_output ? r.log.output[k] : r.log.output_true[k];
    const double e = rad_to_deg(out - desired);
    r.max_deg = std::max(r.max_deg, std::abs(e));
    r.motor_max_deg = std::max(r.motor_max_deg, rad_to_deg(std::abs(r.log.motor_true[k] - r.log.command[k])));
    sum2 += e * e;
    ++count;
  }
  r.rms_deg = count > 0 ? std::sqrt(sum2 / static_cast<double>(count)) : 0.0;
  return r;
}

TrackingError evaluate_inverse(const Scenario& scenario, const Trajectory& u_d_deg, const BacklashParams& params_deg,
                               const InverseOptions& inverse, const ClosedLoopOptions& options) {
  options.validate();
  const SampledTrajectory desired = sample_trajectory(u_d_deg, options.command_rate_hz, options.duration_s);
  const InverseResult v = compute_inverse(params_deg, desired.t, desired.value, inverse);
  return evaluate_command(scenario, desired.t, v.v, u_d_deg, options);
}

BacklashParams identify_plant_backlash(const Scenario& scenario, const Trajectory& probe_deg, double duration_s,
                                       double rate_hz) {
  const SimulationLog log = simulate(scenario, MotorCommand::from_trajectory(probe_deg), {duration_s, rate_hz, false});
  std::vector<double> v(log.motor.size()), u(log.output.size());
  std::transform(log.motor.begin(), log.motor.end(), v.begin(), [](double x) { return rad_to_deg(x); });
  std::transform(log.output.begin(), log.output.end(), u.begin(), [](double x) { return rad_to_deg(x); });
  BatchOptions options;
  options.standard_errors = false;
  return identify_batch(log.t, v, u, options).params;
}

}  // namespace cablelash
