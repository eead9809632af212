// The actuator model: its checks, its simulation over a command, the stepper the adaptive loop drives, the residuals on a log (actuator.hpp).
#include "cablelash/identify/actuator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "actuator_servo.hpp"

namespace cablelash {

using namespace actuator_detail;

double ActuatorModel::omega_n() const { return std::sqrt(kp); }
double ActuatorModel::zeta() const { return (kd + viscous) / (2.0 * std::sqrt(kp)); }

void ActuatorModel::validate(const std::string& where) const {
  auto check = [&](const char* name, double x, bool strictly) {
    if (!std::isfinite(x) || (strictly ? !(x > 0.0) : !(x >= 0.0)))
      throw DataError(where + name + ": must be " + (strictly ? "> 0" : ">= 0") + ", got " + message_number(x));
  };
  check("kp", kp, true);
  check("ki", ki, false);
  check("kd", kd, false);
  check("accel_limit", accel_limit, true);
  check("viscous", viscous, false);
  check("coulomb", coulomb, false);
  check("load_width", load_width, true);
  check("dead_time", dead_time, false);
}

void ActuatorFitOptions::validate() const {
  if (max_iterations < 1) throw UsageError("max_iterations: must be >= 1, got " + std::to_string(max_iterations));
  if (substeps < 1) throw UsageError("substeps: must be >= 1, got " + std::to_string(substeps));
}

namespace actuator_detail {

/// The loop's fastest pole, bounded (Fujiwara) from s³ + (kd + b) s² + (kp + k_load) s + ki.
double fastest_pole(const double* p) {
  const double k_load = p[kCoulomb] / (0.5 * p[kWidth]);
  return 2.0 * std::max({p[kKd] + p[kViscous], std::sqrt(p[kKp] + k_load), std::cbrt(0.5 * p[kKi])});
}

std::array<double, kFields> params_of(const ActuatorModel& m) {
  return {m.kp, m.ki, m.kd, m.accel_limit, m.viscous, m.coulomb, m.load_width, m.dead_time};
}

ActuatorModel model_of(const double* x) { return {x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]}; }

ceres::CostFunction* cost_function(const MotorAngleResiduals& r, ActuatorDerivatives derivatives) {
  const int n = static_cast<int>(r.count());
  if (derivatives == ActuatorDerivatives::automatic)
    return new ceres::AutoDiffCostFunction<MotorAngleResiduals, ceres::DYNAMIC, kFields>(new MotorAngleResiduals(r), n);
  return new ceres::NumericDiffCostFunction<MotorAngleResiduals, ceres::CENTRAL, ceres::DYNAMIC, kFields>(
      new MotorAngleResiduals(r), ceres::TAKE_OWNERSHIP, n);
}

void check_times(const std::vector<double>& t, const char* what) {
  if (t.size() < 2) throw DataError(std::string(what) + ": needs at least 2 samples, got " + std::to_string(t.size()));
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1]))
      throw DataError(std::string(what) + ": time must increase (sample " + std::to_string(k + 1) + ")");
}

void check_series(const std::vector<double>& t, const std::vector<double>& c, const char* what) {
  if (t.size() != c.size() || t.size() < 2)
    throw DataError(std::string(what) + ": needs at least 2 command samples, as many times as values");
  check_times(t, what);
}

}  // namespace actuator_detail

ActuatorSimulation simulate_actuator(const ActuatorModel& model, const std::vector<double>& t,
                                     const std::vector<double>& command_deg, int substeps, double initial_motor_deg) {
  model.validate();
  check_series(t, command_deg, "actuator simulation");
  if (substeps < 1) throw DataError("actuator simulation: substeps must be >= 1");
  ActuatorSimulation s;
  s.motor.resize(t.size());
  s.rate.resize(t.size());
  s.saturated.resize(t.size());
  const auto p = params_of(model);
  simulate(p.data(), t, command_deg, substeps, initial_motor_deg, s.motor.data(), s.rate.data(), s.saturated.data());
  return s;
}

struct ActuatorStepper::Impl {
  Impl(const ActuatorModel& model, std::vector<double> times, int substeps, double theta0)
      : p(params_of(model)), t(std::move(times)), loop(p.data(), substeps, theta0) {}
  std::array<double, kFields> p;
  std::vector<double> t;
  ServoLoop<double> loop;  // points into p: Impl stays where it was made (behind impl_)
  std::size_t k = 0;
  ActuatorSimulation passed;
};

ActuatorStepper::ActuatorStepper(const ActuatorModel& model, std::vector<double> t, int substeps,
                                 double initial_motor_deg) {
  model.validate();
  check_times(t, "actuator stepper");
  if (substeps < 1) throw DataError("actuator stepper: substeps must be >= 1, got " + std::to_string(substeps));
  impl_ = std::make_unique<Impl>(model, std::move(t), substeps, initial_motor_deg);
}
ActuatorStepper::~ActuatorStepper() = default;
ActuatorStepper::ActuatorStepper(ActuatorStepper&&) noexcept = default;
ActuatorStepper& ActuatorStepper::operator=(ActuatorStepper&&) noexcept = default;

void ActuatorStepper::advance_to(std::size_t b, const std::vector<double>& command_deg) {
  Impl& s = *impl_;
  if (b < s.k || b >= s.t.size())
    throw DataError("actuator stepper: cannot advance from sample " + std::to_string(s.k) + " to " +
                    std::to_string(b) + " (of " + std::to_string(s.t.size()) + ")");
  if (command_deg.size() <= b)
    throw DataError("actuator stepper: " + std::to_string(command_deg.size()) + " commands, sample " +
                    std::to_string(b) + " needs " + std::to_string(b + 1));
  // The commands up to b, held after it: what a run of them alone sees (for the samples
  // before b the segments after b are never reached, so a whole run sees the same).
  const CommandView view{s.t.data(), command_deg.data(), b + 1};
  for (; s.k < b; ++s.k) {
    s.passed.motor.push_back(s.loop.theta);
    s.passed.rate.push_back(s.loop.omega);
    s.passed.saturated.push_back(s.loop.saturated(view, s.t[s.k], s.loop.hint));
    s.loop.step(view, s.k);
  }
}

std::size_t ActuatorStepper::sample() const { return impl_->k; }
double ActuatorStepper::motor_deg() const { return impl_->loop.theta; }
double ActuatorStepper::rate_deg_s() const { return impl_->loop.omega; }
const ActuatorSimulation& ActuatorStepper::passed() const { return impl_->passed; }

bool ActuatorStepper::saturated(const std::vector<double>& command_deg) const {
  const Impl& s = *impl_;
  if (command_deg.size() <= s.k)
    throw DataError("actuator stepper: " + std::to_string(command_deg.size()) + " commands, sample " +
                    std::to_string(s.k) + " needs " + std::to_string(s.k + 1));
  // At sample 0 one command: held everywhere (a lookup needs a segment).
  if (s.k == 0) return s.loop.saturated(CommandSample<double>{command_deg[0], 0.0}) != 0;
  std::size_t hint = s.loop.hint;  // a lookup of its own: the run's walks on unchanged
  return s.loop.saturated(CommandView{s.t.data(), command_deg.data(), s.k + 1}, s.t[s.k], hint) != 0;
}

ActuatorResiduals actuator_residuals(const ActuatorModel& model, const std::vector<double>& t,
                                     const std::vector<double>& command, const std::vector<double>& motor,
                                     ActuatorDerivatives derivatives, int substeps) {
  model.validate();
  check_series(t, command, "actuator residuals");
  if (motor.size() != t.size()) throw DataError("actuator residuals: motor and time differ in length");
  const MotorAngleResiduals r{&t, &command, &motor, substeps};
  std::unique_ptr<ceres::CostFunction> cost(cost_function(r, derivatives));
  const auto p = params_of(model);
  const double* blocks[1] = {p.data()};
  ActuatorResiduals out;
  out.residuals.resize(t.size());
  out.jacobian.resize(t.size() * kFields);
  double* jacobians[1] = {out.jacobian.data()};
  if (!cost->Evaluate(blocks, out.residuals.data(), jacobians))
    throw SolverError("actuator residuals: the cost function failed");
  return out;
}

}  // namespace cablelash
