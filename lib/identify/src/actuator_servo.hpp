#pragma once
// Internal to cablelash::identify: the actuator's servo loop and its simulation, templated
// on doubles and ceres::Jet, that the model (actuator_model.cpp) and the fit
// (actuator_fit.cpp) share, so both compute the same to the bit.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <ceres/ceres.h>

#include "cablelash/core/error.hpp"
#include "cablelash/identify/actuator.hpp"

namespace cablelash::actuator_detail {

constexpr int kFields = 8;  // kp, ki, kd, accel_limit, viscous, coulomb, load_width, dead_time
enum Field { kKp, kKi, kKd, kAccel, kViscous, kCoulomb, kWidth, kDead };

inline double value_of(double x) { return x; }
template <int N>
double value_of(const ceres::Jet<double, N>& x) { return x.a; }

/// clamp by value (std::clamp returns a reference, dangling for temporaries).
template <typename T>
T clamped(const T& x, const T& lo, const T& hi) {
  return x < lo ? lo : (hi < x ? hi : x);
}

template <typename T>
struct CommandSample {
  T value, rate;  //!< [deg], [deg/s]
};

/// The command samples a simulation may read: t[0..n), c[0..n), n >= 2 (the stepper's
/// view ends at the last decided sample: the command is held beyond it).
struct CommandView {
  const double* t;  //!< [s]
  const double* c;  //!< [deg]
  std::size_t n;
};

/// The command at `time`: linear between samples (its rate the segment's slope), held
/// outside them; `hint` walks forward. At a sample time the segment after it is taken for
/// `side` > 0 (the start of a step), the one before it for `side` < 0 (its end): a step
/// inside one sample interval sees that interval's slope only, as the backlash plant does.
template <typename T>
CommandSample<T> command_at(const CommandView& v, const T& time, std::size_t& hint, int side = 0) {
  const double* t = v.t;
  const double* c = v.c;
  const std::size_t n = v.n;
  double tv = value_of(time);
  if (hint + 1 < n) {  // most calls: inside the segment of the last one
    const double a = t[hint], b = t[hint + 1], tol = 1e-9 * (b - a);
    if (tv > a + tol && tv < b - tol) {
      const double slope = (c[hint + 1] - c[hint]) / (b - a);
      return {c[hint] + slope * (time - a), T(slope)};
    }
  }
  // A time a rounding error off a sample is that sample (t − d with d a multiple of the interval).
  while (hint + 2 < n && t[hint + 1] < tv) ++hint;
  while (hint > 0 && t[hint] > tv) --hint;
  const double tol = 1e-9 * (t[hint + 1] - t[hint]);
  if (std::abs(tv - t[hint]) <= tol) tv = t[hint];
  else if (std::abs(t[hint + 1] - tv) <= tol) tv = t[hint + 1];
  if (tv < t[0] || (tv == t[0] && side <= 0)) return {T(c[0]), T(0.0)};
  if (tv > t[n - 1] || (tv == t[n - 1] && side >= 0)) return {T(c[n - 1]), T(0.0)};
  if (side > 0) {
    while (hint + 2 < n && t[hint + 1] <= tv) ++hint;
    while (hint > 0 && t[hint] > tv) --hint;
  } else {
    while (hint + 2 < n && t[hint + 1] < tv) ++hint;
    while (hint > 0 && t[hint] >= tv) --hint;
  }
  const double slope = (c[hint + 1] - c[hint]) / (t[hint + 1] - t[hint]);
  return {c[hint] + slope * (time - t[hint]), T(slope)};
}

/// The loop's fastest pole, bounded (Fujiwara) from s³ + (kd + b) s² + (kp + k_load) s + ki.
double fastest_pole(const double* p);

/// The servo's state and its per-sample arithmetic, on the parameters as an array (the
/// fields' order) of doubles or Jets: what the simulation loop and ActuatorStepper share,
/// so both compute the same to the bit.
template <typename T>
class ServoLoop {
 public:
  ServoLoop(const T* p, int substeps, double theta0)
      : p_(p), half_(0.5 * p[kWidth]), stiffness_(p[kCoulomb] / half_), substeps_(substeps),
        theta(theta0), omega(0.0), integral(0.0), slider(theta0) {
    for (int i = 0; i < kFields; ++i) pv_[i] = value_of(p[i]);
    steps_per_s_ = fastest_pole(pv_);
  }

  /// The output at sample time `tk`: |u| > accel_limit under the command from t_k − d on.
  [[nodiscard]] std::uint8_t saturated(const CommandView& v, double tk, std::size_t& lookup) const {
    return saturated(command_at(v, T(tk) - p_[kDead], lookup, +1));
  }
  [[nodiscard]] std::uint8_t saturated(const CommandSample<T>& cmd) const {
    const double u = value_of(drive(cmd, theta, omega, integral));
    return std::abs(u) > pv_[kAccel] ? 1 : 0;
  }

  /// RK4 from sample k to k + 1 (v.n > k + 1): at least `substeps` steps and h |λ| <= 1.
  void step(const CommandView& v, std::size_t k) {
    const double* t = v.t;
    const double span = t[k + 1] - t[k];
    const int steps = std::max(substeps_, static_cast<int>(std::ceil(span * steps_per_s_)));
    const double h = span / steps;
    for (int i = 0; i < steps; ++i) {
      // The step's ends exactly on the samples (t[k], t[k + 1]) when they are ones.
      const double start = t[k] + static_cast<double>(i) * h;
      const double stop = i + 1 == steps ? t[k + 1] : t[k] + static_cast<double>(i + 1) * h;
      const CommandSample<T> c0 = command_at(v, T(start) - p_[kDead], hint, +1);
      const CommandSample<T> c1 = command_at(v, T(start + 0.5 * h) - p_[kDead], hint);
      const CommandSample<T> c2 = command_at(v, T(stop) - p_[kDead], hint, -1);
      const Rates k1 = rhs(c0, theta, omega, integral);
      const Rates k2 = rhs(c1, theta + 0.5 * h * k1.theta, omega + 0.5 * h * k1.omega, integral + 0.5 * h * k1.integral);
      const Rates k3 = rhs(c1, theta + 0.5 * h * k2.theta, omega + 0.5 * h * k2.omega, integral + 0.5 * h * k2.integral);
      const Rates k4 = rhs(c2, theta + h * k3.theta, omega + h * k3.omega, integral + h * k3.integral);
      theta += h / 6.0 * (k1.theta + 2.0 * (k2.theta + k3.theta) + k4.theta);
      omega += h / 6.0 * (k1.omega + 2.0 * (k2.omega + k3.omega) + k4.omega);
      integral += h / 6.0 * (k1.integral + 2.0 * (k2.integral + k3.integral) + k4.integral);
      slider = theta - clamped<T>(theta - slider, -half_, half_);
    }
  }

 private:
  struct Rates {
    T theta, omega, integral;
  };
  T drive(const CommandSample<T>& cmd, const T& th, const T& om, const T& in) const {
    return p_[kKp] * (cmd.value - th) + p_[kKi] * in + p_[kKd] * (cmd.rate - om);
  }
  Rates rhs(const CommandSample<T>& cmd, const T& th, const T& om, const T& in) const {
    const T stretch = clamped<T>(th - slider, -half_, half_);
    return Rates{om, clamped<T>(drive(cmd, th, om, in), -p_[kAccel], p_[kAccel]) - p_[kViscous] * om - stiffness_ * stretch,
                 cmd.value - th};
  }

  const T* p_;
  double pv_[kFields];
  double steps_per_s_;
  T half_, stiffness_;
  int substeps_;

 public:
  T theta, omega, integral, slider;  //!< [deg], [deg/s], [deg s], [deg]: the state at the current sample
  std::size_t hint = 0;              //!< the command segment the last lookup found
};

/// The simulation loop; the outputs from sample `first_output` on (motor[k − first_output], ...).
template <typename T>
void simulate(const T* p, const std::vector<double>& t, const std::vector<double>& c, int substeps, double theta0,
              T* motor, T* rate, std::uint8_t* saturated, std::size_t first_output = 0) {
  ServoLoop<T> loop(p, substeps, theta0);
  const CommandView view{t.data(), c.data(), t.size()};
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k >= first_output) {
      const std::size_t i = k - first_output;
      motor[i] = loop.theta;
      if (rate) rate[i] = loop.omega;
      if (saturated) saturated[i] = loop.saturated(view, t[k], loop.hint);
    }
    if (k + 1 == t.size()) break;
    loop.step(view, k);
  }
}
std::array<double, kFields> params_of(const ActuatorModel& m);
ActuatorModel model_of(const double* x);

/// The output-error residuals: simulated minus logged motor angle at every sample.
struct MotorAngleResiduals {
  const std::vector<double>* t;
  const std::vector<double>* c;
  const std::vector<double>* motor;
  int substeps;
  std::size_t warmup = 0;  //!< [-] samples simulated before the first residual (the state settles)
  template <typename T>
  bool operator()(const T* x, T* residuals) const {
    simulate(x, *t, *c, substeps, (*motor)[0], residuals, static_cast<T*>(nullptr), nullptr, warmup);
    for (std::size_t k = warmup; k < t->size(); ++k) residuals[k - warmup] -= (*motor)[k];
    return true;
  }
  [[nodiscard]] std::size_t count() const { return t->size() - warmup; }
};
ceres::CostFunction* cost_function(const MotorAngleResiduals& r, ActuatorDerivatives derivatives);
void check_times(const std::vector<double>& t, const char* what);
void check_series(const std::vector<double>& t, const std::vector<double>& c, const char* what);

}  // namespace cablelash::actuator_detail
