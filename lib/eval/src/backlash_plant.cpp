// The actuator + backlash plant and its fixed-step integrator (see backlash_plant.hpp).
#include "cablelash/eval/backlash_plant.hpp"
#include "cablelash/core/cancel.hpp"

#include <algorithm>
#include <cmath>
#include <array>
#include <limits>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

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
      : a_(a), inv_inertia_(1.0 / (a.J_m + a.load_inertia)), c_r_(b.c_r), c_l_(b.c_l),
        mid_(0.5 * (b.c_r + b.c_l)), stiffness_(0.0) {
    const double half_width = 0.5 * (b.c_r - b.c_l);
    if (a.coulomb_torque > 0.0) {
      if (!(half_width > 0.0))
        throw DataError("backlash plant: the load's Coulomb torque " + message_number(a.coulomb_torque) +
                        " N m reverses across the band and needs c_r > c_l, got c_r " + message_number(b.c_r) +
                        " rad, c_l " + message_number(b.c_l) + " rad (no load: coulomb_torque 0)");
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
    return {omega, (tau - a_.b_m * omega + load) * inv_inertia_, command - theta};
  }

  [[nodiscard]] double stiffness() const noexcept { return stiffness_; }

 private:
  ActuatorParams a_;
  double inv_inertia_, c_r_, c_l_, mid_, stiffness_;
};

}  // namespace

namespace {

/// The exact step of one mode: the first three rows (θm, ωm, I) of exp(M h) over the
/// augmented state z = [θm, ωm, I, θc, θ̇c, s, 1], cached per mode for the current h.
class ModeSteps {
 public:
  using Rows = Eigen::Matrix<double, 3, 7>;
  ModeSteps(const ActuatorParams& a, const BacklashParams& b, double stiffness)
      : a_(a), inv_inertia_(1.0 / (a.J_m + a.load_inertia)), stiffness_(stiffness), mid_(0.5 * (b.c_r + b.c_l)) {
    // Filled on first use per step; zeroed so a copy never reads indeterminate values
    // (GCC's -Wmaybe-uninitialized sees the copy under -O2 with sanitizers).
    for (Rows& r : rows_) r.setZero();
  }

  /// sat: -1, 0, +1 (torque at -tau_max, PID, +tau_max); play: -1 sliding down, 0 stuck, +1 up.
  const Rows& rows(int sat, int play, double h) {
    if (!(std::abs(h - h_) <= 1e-9 * h)) {  // a new step length: every mode recomputed lazily
      h_ = h;
      ready_.fill(false);
    }
    const auto i = static_cast<std::size_t>(3 * (sat + 1) + (play + 1));
    if (!ready_[i]) {
      rows_[i] = (generator(sat, play) * h).exp().topRows<3>();
      ready_[i] = true;
    }
    return rows_[i];
  }

  /// [rad/s] the largest |eigenvalue| of the motor's dynamics (θm, ωm, I) over the nine
  /// modes: the actuator's fastest pole, whose inverse is its time scale.
  [[nodiscard]] double fastest_rate() const {
    double fastest = 0.0;
    for (int sat = -1; sat <= 1; ++sat)
      for (int play = -1; play <= 1; ++play) {
        const Eigen::Matrix3d a = generator(sat, play).topLeftCorner<3, 3>();
        const Eigen::EigenSolver<Eigen::Matrix3d> eig(a, false);
        fastest = std::max(fastest, eig.eigenvalues().cwiseAbs().maxCoeff());
      }
    return fastest;
  }

 private:
  [[nodiscard]] Eigen::Matrix<double, 7, 7> generator(int sat, int play) const {
    Eigen::Matrix<double, 7, 7> m = Eigen::Matrix<double, 7, 7>::Zero();
    const double g = inv_inertia_;
    m(0, 1) = 1.0;
    if (sat == 0) {
      m(1, 3) += a_.Kp * g;
      m(1, 0) -= a_.Kp * g;
      m(1, 2) += a_.Ki * g;
      m(1, 4) += a_.Kd * g;
      m(1, 1) -= a_.Kd * g;
    } else {
      m(1, 6) += sat * a_.tau_max * g;
    }
    m(1, 1) -= a_.b_m * g;
    if (play == 0) {
      m(1, 0) -= stiffness_ * g;
      m(1, 5) += stiffness_ * g;
      m(1, 6) += stiffness_ * mid_ * g;
    } else {
      m(1, 6) -= play * a_.coulomb_torque * g;
    }
    m(2, 3) = 1.0;
    m(2, 0) = -1.0;
    m(3, 4) = 1.0;
    return m;
  }

  ActuatorParams a_;
  double inv_inertia_, stiffness_, mid_;
  double h_ = -1.0;
  std::array<Rows, 9> rows_;
  std::array<bool, 9> ready_{};
};

/// [s] the longest sub-step of an interval: the actuator's time scale 1 / |λ|max, so that
/// a switch (the torque limit, a band edge, a reversal) cannot come and go unseen within
/// one exact step and the RK4 redo of a sub-step stays stable (|λ| h / switch_steps <= 1).
/// Not below 10 µs: a pole above 1e5 rad/s costs 100k sub-steps per second already.
double longest_substep(const ModeSteps& modes) {
  constexpr double kShortest = 1e-5;  // [s]
  const double fastest = modes.fastest_rate();
  return fastest > 0.0 ? std::max(kShortest, 1.0 / fastest) : std::numeric_limits<double>::infinity();
}

}  // namespace

struct BacklashPlantStepper::Impl {
  Impl(const ActuatorParams& a, const BacklashParams& b, const BacklashPlantOptions& o)
      : actuator(a), backlash(b), options(o), f(a, b), modes(a, b, f.stiffness()), max_substep(longest_substep(modes)) {}

  ActuatorParams actuator;
  BacklashParams backlash;
  BacklashPlantOptions options;
  ActuatorRhs f;
  ModeSteps modes;
  double max_substep;  //!< [s] longest_substep(modes)
  double theta = 0.0, omega = 0.0, integral = 0.0, s = 0.0;
  std::size_t switched = 0;

  [[nodiscard]] bool loaded() const noexcept { return f.stiffness() > 0.0; }
  [[nodiscard]] int saturation(double pid) const noexcept {
    return pid >= actuator.tau_max ? 1 : (pid <= -actuator.tau_max ? -1 : 0);
  }
  [[nodiscard]] double edge_tol() const noexcept {
    return 1e-12 * (1.0 + std::abs(backlash.c_r) + std::abs(backlash.c_l));
  }
  // The play's mode: sliding when the motor sits on a band edge and moves into it.
  [[nodiscard]] int play_mode(double th, double om, double sl) const noexcept {
    if (!loaded()) return 0;
    if (th - sl - backlash.c_r >= -edge_tol() && om > 0.0) return 1;
    if (th - sl - backlash.c_l <= edge_tol() && om < 0.0) return -1;
    return 0;
  }
  /// One sub-step of `span` [s] (at most max_substep) under command + rate (t − now).
  void step(double command, double rate, double span) {
    if (!options.exponential) {
      rk4(command, rate, span);
      return;
    }
    const double pid = f.pid(command, rate, theta, omega, integral);
    const int sat = saturation(pid);
    const int play = play_mode(theta, omega, s);
    const ModeSteps::Rows& e = modes.rows(sat, play, span);
    Eigen::Matrix<double, 7, 1> z;
    z << theta, omega, integral, command, rate, s, 1.0;
    const Eigen::Vector3d x = e * z;
    // Still in the same mode at the end? Else the sub-step holds a switch: redo it finely.
    const double pid_end = f.pid(command + rate * span, rate, x(0), x(1), x(2));
    bool same = saturation(pid_end) == sat;
    double s_end = s;
    if (loaded() && same) {
      const double tol = edge_tol();
      if (play == 0) same = x(0) - s - backlash.c_r <= tol && x(0) - s - backlash.c_l >= -tol;
      else same = play * x(1) > 0.0;
      if (play != 0) s_end = x(0) - (play > 0 ? backlash.c_r : backlash.c_l);
    }
    if (same) {
      theta = x(0);
      omega = x(1);
      integral = x(2);
      s = f.play(s_end, theta);
    } else {
      ++switched;
      rk4(command, rate, span);
    }
  }

  void rk4(double c_start, double rate, double span) {
    const double h = span / options.switch_steps;
    for (int i = 0; i < options.switch_steps; ++i) {
      const double c0 = c_start + rate * static_cast<double>(i) * h;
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
};

BacklashPlantStepper::BacklashPlantStepper(const ActuatorParams& actuator, const BacklashParams& backlash_rad,
                                           const BacklashPlantOptions& options) {
  actuator.validate();
  backlash_rad.validate("backlash plant: ");
  if (options.switch_steps < 1)
    throw DataError("backlash plant: switch_steps: must be >= 1, got " + std::to_string(options.switch_steps));
  impl_ = std::make_unique<Impl>(actuator, backlash_rad, options);
  impl_->s = impl_->f.play(0.0, 0.0);
}

BacklashPlantStepper::~BacklashPlantStepper() = default;

BacklashPlantSample BacklashPlantStepper::sample(double command, double rate) const {
  const Impl& m = *impl_;
  const double pid = m.f.pid(command, rate, m.theta, m.omega, m.integral);
  return {m.theta, m.omega, m.f.limit(pid), m.backlash.m * m.s, std::abs(pid) >= m.actuator.tau_max};
}

void BacklashPlantStepper::set_backlash(const BacklashParams& backlash_rad) {
  backlash_rad.validate("backlash plant: ");
  Impl& m = *impl_;
  ActuatorRhs f(m.actuator, backlash_rad);
  m.modes = ModeSteps(m.actuator, backlash_rad, f.stiffness());
  m.max_substep = longest_substep(m.modes);
  m.f = f;
  m.backlash = backlash_rad;
  m.s = m.f.play(m.s, m.theta);  // a narrower band drags the play (and the output) with it
}

std::size_t BacklashPlantStepper::switched_intervals() const noexcept { return impl_->switched; }

void BacklashPlantStepper::advance(double command, double rate, double span) {
  Impl& m = *impl_;
  if (!(span > 0.0) || !std::isfinite(span) || !std::isfinite(command) || !std::isfinite(rate))
    throw DataError("backlash plant: an interval must be > 0 and its command finite");
  // Sub-steps of equal length, at most the actuator's time scale: one at 1 kHz for the
  // bundled actuators (their time scales are 1.5 and 3 ms), hundreds for a 1 Hz command.
  // Each sees the linearly interpolated command: its value at the sub-step's start, the
  // segment's slope.
  if (!(span > m.max_substep)) {
    m.step(command, rate, span);
    return;
  }
  const double count = std::ceil(span / m.max_substep);
  if (!(count <= 1e9))
    throw DataError("backlash plant: an interval of " + message_number(span) + " s needs more than 1e9 sub-steps of " +
                    message_number(m.max_substep) + " s (the actuator's time scale)");
  const auto n = static_cast<std::size_t>(count);
  const double h = span / count;
  for (std::size_t i = 0; i < n; ++i) m.step(command + rate * (static_cast<double>(i) * h), rate, h);
}

bool BacklashPlantStepper::finite() const noexcept {
  return std::isfinite(impl_->theta) && std::isfinite(impl_->omega);
}

BacklashPlantRun run_backlash_plant(const ActuatorParams& actuator, const BacklashParams& backlash_rad,
                                    const std::vector<double>& t, const std::vector<double>& v_rad,
                                    const BacklashPlantOptions& options) {
  if (t.size() != v_rad.size() || t.size() < 2)
    throw DataError("backlash plant: needs at least 2 command samples, as many times as values");
  BacklashPlantStepper plant(actuator, backlash_rad, options);
  const std::size_t n = t.size();
  BacklashPlantRun run;
  run.motor_rad.resize(n);
  run.motor_rate.resize(n);
  run.torque.resize(n);
  run.saturated.resize(n);
  run.output_rad.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    throw_if_cancelled_every(k);
    const bool last = k + 1 == n;
    const double span = last ? 0.0 : t[k + 1] - t[k];
    if (!last && (!(span > 0.0) || !std::isfinite(span) || !std::isfinite(v_rad[k + 1])))
      throw DataError("backlash plant: sample " + std::to_string(k + 2) + ": time must increase and values be finite");
    // After the last sample the command holds (rate 0), as MotorCommand's.
    const double rate = last ? 0.0 : (v_rad[k + 1] - v_rad[k]) / span;
    const BacklashPlantSample x = plant.sample(v_rad[k], rate);
    run.motor_rad[k] = x.motor_rad;
    run.motor_rate[k] = x.motor_rate;
    run.torque[k] = x.torque;
    run.saturated[k] = x.saturated ? 1 : 0;
    run.output_rad[k] = x.output_rad;
    if (!last) plant.advance(v_rad[k], rate, span);
  }
  run.switched_intervals = plant.switched_intervals();
  if (!plant.finite())
    throw SolverError("backlash plant: the state diverged (not finite at t = " + message_number(t.back()) + " s)");
  return run;
}

}  // namespace cablelash
