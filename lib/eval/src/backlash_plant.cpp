// The actuator + backlash plant and its fixed-step integrator (see backlash_plant.hpp).
#include "cablelash/eval/backlash_plant.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

void ActuatorParams::validate(const std::string& prefix) const {
  auto check = [&](const char* name, double x, bool strictly) {
    if (!std::isfinite(x) || (strictly ? !(x > 0.0) : !(x >= 0.0)))
      throw DataError(prefix + name + ": must be " + (strictly ? "> 0" : ">= 0") + ", got " + message_number(x));
  };
  check("J_m", J_m, true);
  check("b_m", b_m, false);
  check("tau_max", tau_max, true);
  check("Kp", Kp, false);
  check("Ki", Ki, false);
  check("Kd", Kd, false);
  check("load_inertia", load_inertia, false);
  check("coulomb_torque", coulomb_torque, false);
}

ActuatorParams actuator_of(const CablePlantParams& p) {
  ActuatorParams a;
  a.J_m = p.J_m;
  a.b_m = p.b_m;
  a.tau_max = p.tau_max;
  a.Kp = p.Kp;
  a.Ki = p.Ki;
  a.Kd = p.Kd;
  return a;
}

ActuatorLoad cable_load_estimate(const CablePlantParams& p) {
  const double ratio = p.r_m / p.r_o;
  ActuatorLoad load;
  load.inertia = p.J_o * ratio * ratio + 2.0 * p.rho * p.L * p.r_m * p.r_m;
  load.coulomb_torque = 2.0 * p.r_m * p.T0 * p.mu * p.Phi;
  return load;
}

namespace {

struct Rates {
  double theta, omega, integral;
};

/// The actuator's right-hand side on one command segment (value c0 + rate (t - t0)).
class ActuatorRhs {
 public:
  ActuatorRhs(const ActuatorParams& a, const BacklashParams& b)
      : a_(a), inertia_(a.J_m + a.load_inertia), c_r_(b.c_r), c_l_(b.c_l),
        mid_(0.5 * (b.c_r + b.c_l)), stiffness_(0.0) {
    const double half_width = 0.5 * (b.c_r - b.c_l);
    if (a.coulomb_torque > 0.0) {
      if (!(half_width > 0.0))
        throw DataError("actuator.coulomb_torque: needs a backlash of non-zero width (c_r > c_l)");
      stiffness_ = a.coulomb_torque / half_width;
    }
  }

  [[nodiscard]] double play(double s, double theta) const noexcept {
    return std::clamp(s, theta - c_r_, theta - c_l_);
  }
  [[nodiscard]] double pid(double command, double rate, double theta, double omega, double integral) const noexcept {
    return a_.Kp * (command - theta) + a_.Ki * integral + a_.Kd * (rate - omega);
  }
  [[nodiscard]] double limit(double tau) const noexcept { return std::clamp(tau, -a_.tau_max, a_.tau_max); }

  [[nodiscard]] Rates operator()(double command, double rate, double theta, double omega, double integral,
                                 double s) const noexcept {
    const double tau = limit(pid(command, rate, theta, omega, integral));
    const double load = -stiffness_ * (theta - play(s, theta) - mid_);
    return {omega, (tau - a_.b_m * omega + load) / inertia_, command - theta};
  }

  [[nodiscard]] double tau_max() const noexcept { return a_.tau_max; }

 private:
  ActuatorParams a_;
  double inertia_, c_r_, c_l_, mid_, stiffness_;
};

}  // namespace

BacklashPlantRun run_backlash_plant(const ActuatorParams& actuator, const BacklashParams& backlash_rad,
                                    const std::vector<double>& t, const std::vector<double>& v_rad,
                                    int steps_per_sample) {
  actuator.validate();
  backlash_rad.validate("backlash plant: ");
  if (t.size() != v_rad.size() || t.size() < 2)
    throw DataError("backlash plant: needs at least 2 command samples, as many times as values");
  if (steps_per_sample < 1)
    throw DataError("backlash plant: steps_per_sample: must be >= 1, got " + std::to_string(steps_per_sample));
  const ActuatorRhs f(actuator, backlash_rad);
  const std::size_t n = t.size();
  BacklashPlantRun run;
  run.motor_rad.resize(n);
  run.motor_rate.resize(n);
  run.torque.resize(n);
  run.saturated.resize(n);
  run.output_rad.resize(n);

  double theta = 0.0, omega = 0.0, integral = 0.0;
  double s = f.play(0.0, 0.0);
  auto record = [&](std::size_t k, double rate) {
    const double tau = f.pid(v_rad[k], rate, theta, omega, integral);
    run.motor_rad[k] = theta;
    run.motor_rate[k] = omega;
    run.torque[k] = f.limit(tau);
    run.saturated[k] = std::abs(tau) >= f.tau_max() ? 1 : 0;
    run.output_rad[k] = backlash_rad.m * s;
  };
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double span = t[k + 1] - t[k];
    if (!(span > 0.0) || !std::isfinite(span) || !std::isfinite(v_rad[k]) || !std::isfinite(v_rad[k + 1]))
      throw DataError("backlash plant: sample " + std::to_string(k + 2) + ": time must increase and values be finite");
    const double rate = (v_rad[k + 1] - v_rad[k]) / span;
    record(k, rate);
    const double h = span / steps_per_sample;
    for (int i = 0; i < steps_per_sample; ++i) {
      const double tau0 = static_cast<double>(i) * h;
      const double c0 = v_rad[k] + rate * tau0;
      const double c1 = c0 + rate * 0.5 * h;
      const double c2 = c0 + rate * h;
      const Rates k1 = f(c0, rate, theta, omega, integral, s);
      const Rates k2 = f(c1, rate, theta + 0.5 * h * k1.theta, omega + 0.5 * h * k1.omega,
                         integral + 0.5 * h * k1.integral, s);
      const Rates k3 = f(c1, rate, theta + 0.5 * h * k2.theta, omega + 0.5 * h * k2.omega,
                         integral + 0.5 * h * k2.integral, s);
      const Rates k4 = f(c2, rate, theta + h * k3.theta, omega + h * k3.omega, integral + h * k3.integral, s);
      theta += h / 6.0 * (k1.theta + 2.0 * (k2.theta + k3.theta) + k4.theta);
      omega += h / 6.0 * (k1.omega + 2.0 * (k2.omega + k3.omega) + k4.omega);
      integral += h / 6.0 * (k1.integral + 2.0 * (k2.integral + k3.integral) + k4.integral);
      s = f.play(s, theta);
    }
  }
  record(n - 1, 0.0);  // after the last sample the command holds (rate 0), as MotorCommand's
  if (!std::isfinite(theta) || !std::isfinite(omega))
    throw SolverError("backlash plant: the state diverged (not finite at t = " + message_number(t.back()) + " s)");
  return run;
}

}  // namespace cablelash
