// The actuator model, its simulation (templated: doubles and ceres::Jet) and its
// output-error fit (see actuator.hpp).
#include "cablelash/identify/actuator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/identify/moving.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"

namespace cablelash {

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

namespace {

constexpr int kFields = 8;  // kp, ki, kd, accel_limit, viscous, coulomb, load_width, dead_time
enum Field { kKp, kKi, kKd, kAccel, kViscous, kCoulomb, kWidth, kDead };

double value_of(double x) { return x; }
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
double fastest_pole(const double* p) {
  const double k_load = p[kCoulomb] / (0.5 * p[kWidth]);
  return 2.0 * std::max({p[kKd] + p[kViscous], std::sqrt(p[kKp] + k_load), std::cbrt(0.5 * p[kKi])});
}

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

std::array<double, kFields> params_of(const ActuatorModel& m) {
  return {m.kp, m.ki, m.kd, m.accel_limit, m.viscous, m.coulomb, m.load_width, m.dead_time};
}

ActuatorModel model_of(const double* x) { return {x[0], x[1], x[2], x[3], x[4], x[5], x[6], x[7]}; }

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

}  // namespace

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

namespace {

/// A piece of the log the fit simulates on its own: from `warmup` samples before its first
/// residual (from rest at the logged motor angle: the integral and the load settle).
struct Chunk {
  std::vector<double> t, command, motor;
  std::size_t warmup = 0;  //!< [-] samples before the first residual
  double travel = 0.0;     //!< [deg] the motor's travel over the residuals' samples
  [[nodiscard]] MotorAngleResiduals residuals(int substeps) const { return {&t, &command, &motor, substeps, warmup}; }
};

// Output error over a whole log is a rugged function of the parameters: where the torque
// limit and the friction load nearly balance, stick-slip makes small changes grow into
// different motions seconds later. The basin is found on short chunks (the sum of their
// output errors, each simulated over kChunk after kWarmup), the whole log then polishes
// (docs/adaptive.md).
constexpr double kChunk = 1.0;     // [s]
constexpr double kWarmup = 0.5;    // [s]
constexpr std::size_t kScout = 6;  // [-] the most active chunks the start is chosen on
constexpr int kSweeps = 2;         // [-] coordinate-search sweeps per start, at most
constexpr std::size_t kStarts = 2; // [-] starts LM runs from (the grid's best, refined)

std::vector<Chunk> chunks_of(const std::vector<double>& t, const std::vector<double>& c, const std::vector<double>& m) {
  std::vector<Chunk> out;
  const std::size_t n = t.size();
  for (std::size_t begin = 0; begin < n;) {
    std::size_t end = begin;
    while (end < n && t[end] - t[begin] < kChunk) ++end;
    // The last piece joins its predecessor unless it is a chunk's half or more.
    std::size_t rest = end;
    while (rest < n && t[rest] - t[end] < 0.5 * kChunk) ++rest;
    if (rest == n) end = n;
    std::size_t from = begin;
    while (from > 0 && t[begin] - t[from - 1] <= kWarmup) --from;
    auto cut = [&](const std::vector<double>& v) {
      return std::vector<double>(v.begin() + static_cast<std::ptrdiff_t>(from), v.begin() + static_cast<std::ptrdiff_t>(end));
    };
    Chunk ch{cut(t), cut(c), cut(m), begin - from, 0.0};
    for (std::size_t k = begin + 1; k < end; ++k) ch.travel += std::abs(m[k] - m[k - 1]);
    if (ch.t.size() - ch.warmup >= 2) out.push_back(std::move(ch));
    begin = end;
  }
  return out;
}

double sum_of_squares(const std::vector<const Chunk*>& chunks, int substeps, const double* x) {
  double s = 0.0;
  std::vector<double> e;
  for (const Chunk* ch : chunks) {
    const MotorAngleResiduals r = ch->residuals(substeps);
    e.resize(r.count());
    r(x, e.data());
    for (const double v : e) s += v * v;
  }
  return s;
}

struct Bounds {
  double lower[kFields], upper[kFields];
};

/// Levenberg-Marquardt from x (changed in place) on the sum of the chunks' output errors.
ceres::Solver::Summary solve(const std::vector<const Chunk*>& chunks, const ActuatorFitOptions& options,
                             int substeps, const Bounds& bounds, const std::vector<int>& held, int max_iterations,
                             double* x) {
  ceres::Problem problem;
  for (const Chunk* ch : chunks)
    problem.AddResidualBlock(cost_function(ch->residuals(substeps), options.derivatives), nullptr, x);
  for (int i = 0; i < kFields; ++i) {
    if (std::isfinite(bounds.lower[i])) problem.SetParameterLowerBound(x, i, bounds.lower[i]);
    if (std::isfinite(bounds.upper[i])) problem.SetParameterUpperBound(x, i, bounds.upper[i]);
  }
  if (!held.empty()) problem.SetManifold(x, new ceres::SubsetManifold(kFields, held));
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;  // 8 columns: JᵀJ is cheap and well enough conditioned
  so.max_num_iterations = max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  // The cost is an rms of encoder-quantized angles: a relative change of 1e-5 per step is
  // far below what the data can tell.
  so.function_tolerance = 1e-5;
  so.parameter_tolerance = 1e-8;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  if (!summary.IsSolutionUsable())
    throw SolverError("identify-actuator: Ceres found no usable solution: " + summary.message);
  return summary;
}

}  // namespace

ActuatorFit identify_actuator(const std::vector<double>& t, const std::vector<double>& command,
                              const std::vector<double>& motor, const ActuatorFitOptions& options) {
  options.validate();
  if (t.size() != command.size() || t.size() != motor.size())
    throw DataError("identify-actuator: time, command and motor differ in length");
  if (t.size() < 20) throw DataError("identify-actuator: " + std::to_string(t.size()) + " samples, at least 20 needed");
  check_series(t, command, "identify-actuator");
  const auto t_start = std::chrono::steady_clock::now();
  ActuatorFit fit;
  fit.samples = t.size();
  const auto [lo, hi] = std::minmax_element(motor.begin(), motor.end());
  fit.motor_range_deg = *hi - *lo;
  if (!(fit.motor_range_deg > 0.0)) throw DataError("identify-actuator: the motor never moves: nothing to fit");
  std::vector<int> held;
  for (int i = 0; i < kFields; ++i)
    if ((i == kKi && !options.fit_integral) || ((i == kCoulomb || i == kWidth) && !options.fit_load) ||
        (i == kDead && !options.fit_dead_time) || (i == kViscous && !options.fit_viscous))
      held.push_back(i);
  auto is_held = [&](int i) { return std::find(held.begin(), held.end(), i) != held.end(); };

  const std::vector<Chunk> chunks = chunks_of(t, command, motor);
  // Finding the basin needs less accuracy than the polish: one RK4 step per interval (as
  // long as h |λ| <= 1) on the chunks.
  const int scout_substeps = 1;
  std::vector<const Chunk*> scout;
  for (const Chunk& ch : chunks) scout.push_back(&ch);
  std::stable_sort(scout.begin(), scout.end(), [](const Chunk* l, const Chunk* r) { return l->travel > r->travel; });
  scout.resize(std::min(scout.size(), kScout));

  // Starting point: the best of a grid around what the log shows, scored by one simulation
  // each on the most active chunks, refined by a coordinate search (LM from one guess ends
  // in local minima: the torque limit and the load trade against the gains). What the log
  // shows: the lag that best aligns motor and command (a 2nd-order loop lags by 2ζ/ω_n at
  // low frequency: ω_n ≈ 1.4/lag), the largest acceleration of moving detection's local
  // slopes (the torque limit's scale), the motor's range (the load width's).
  std::vector<double> dt(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) dt[k - 1] = t[k] - t[k - 1];
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double median_dt = dt[dt.size() / 2];
  double best_lag = 0.0, best = std::numeric_limits<double>::infinity();
  for (double lag = 0.0; lag <= 0.2; lag += std::max(median_dt, 1e-3)) {
    double s = 0.0;
    for (const Chunk* ch : scout) {
      std::size_t hint = 0;
      const CommandView view{ch->t.data(), ch->command.data(), ch->t.size()};
      for (std::size_t k = ch->warmup; k < ch->t.size(); ++k) {
        const double e = ch->motor[k] - command_at(view, ch->t[k] - lag, hint).value;
        s += e * e;
      }
    }
    if (s < best) {
      best = s;
      best_lag = lag;
    }
  }
  double max_accel = 0.0;
  for (const Chunk* ch : scout) {
    const double window = 5.0 * median_dt;
    const std::vector<double> rate = local_slope(ch->t, ch->motor, window);
    for (const double a : local_slope(ch->t, rate, window)) max_accel = std::max(max_accel, std::abs(a));
  }
  // A loop faster than a quarter of the sampling's Nyquist frequency is not in the log.
  const double omega_max = 0.25 * std::numbers::pi / median_dt;
  const double w0 = std::min(best_lag > 0.0 ? 1.4 / best_lag : 0.5 * omega_max, 0.5 * omega_max);
  const double a0 = 1.5 * std::max(max_accel, 1e-3);
  const double d0 = 0.0;  // a delay the log needs, LM finds from 0 (half the lag as a start: other basins)
  struct Start {
    std::array<double, kFields> x;
    double cost;
  };
  std::vector<Start> starts;
  if (options.initial) {
    options.initial->validate("initial actuator: ");
    Start z{params_of(*options.initial), 0.0};
    if (!options.fit_integral) z.x[kKi] = 0.0;
    if (!options.fit_load) z.x[kCoulomb] = 0.0;
    if (!options.fit_viscous) z.x[kViscous] = 0.0;
    if (!options.fit_dead_time) z.x[kDead] = 0.0;
    starts.push_back(z);
  } else {
    // The grid, in shape coordinates: ω_n, ζ, ki / (kp ω_n), accel_limit, coulomb /
    // accel_limit, load_width; then a coordinate search from its best few.
    using Shape = std::array<double, 6>;
    auto params = [&](const Shape& q) {
      const double w = std::min(q[0], omega_max);
      return std::array<double, kFields>{w * w, options.fit_integral ? q[2] * w * w * w : 0.0, 2.0 * q[1] * w, q[3],
                                         0.0, options.fit_load ? q[4] * q[3] : 0.0, q[5], d0};
    };
    auto cost_of = [&](const Shape& q) { return sum_of_squares(scout, scout_substeps, params(q).data()); };
    struct Candidate {
      Shape q;
      double cost;
    };
    std::vector<Candidate> grid;
    for (const double f_omega : {0.5, 0.71, 1.0, 1.41, 2.0})
      for (const double zeta : {0.3, 0.7, 1.2})
        for (const double f_accel : {0.1, 0.3, 1.0})
          for (const double load : {0.0, 0.5, 0.9})
            for (const double width : {0.05, 0.15}) {
              if (load > 0.0 && !options.fit_load) continue;
              const Shape q{f_omega * w0, zeta, 0.1, f_accel * a0, load, width * fit.motor_range_deg};
              grid.push_back({q, cost_of(q)});
            }
    std::sort(grid.begin(), grid.end(), [](const Candidate& l, const Candidate& r) { return l.cost < r.cost; });
    grid.resize(std::min(grid.size(), kStarts));
    for (Candidate& c : grid) {
      for (int sweep = 0; sweep < kSweeps; ++sweep) {
        bool better = false;
        for (std::size_t i = 0; i < c.q.size(); ++i) {
          if ((i == 2 && !options.fit_integral) || ((i == 4 || i == 5) && !options.fit_load)) continue;
          for (const double f : {0.5, 0.7, 0.85, 1.2, 1.4, 2.0}) {
            Shape q = c.q;
            q[i] = i == 4 ? 1.0 - (1.0 - q[i]) * f : q[i] * f;  // the load ratio approaches 1 geometrically
            if (i == 4 && q[i] <= 0.0) continue;
            const double cost = cost_of(q);
            if (cost < c.cost) {
              c = {q, cost};
              better = true;
            }
          }
        }
        if (!better) break;
      }
      starts.push_back({params(c.q), c.cost});
    }
    std::sort(starts.begin(), starts.end(), [](const Start& l, const Start& r) { return l.cost < r.cost; });
  }
  Bounds bounds;
  std::fill(bounds.lower, bounds.lower + kFields, 0.0);
  std::fill(bounds.upper, bounds.upper + kFields, std::numeric_limits<double>::infinity());
  bounds.lower[kKp] = 1e-6 * starts.front().x[kKp];
  bounds.upper[kKp] = omega_max * omega_max;
  bounds.upper[kKd] = 4.0 * omega_max;
  bounds.lower[kAccel] = 1e-6 * starts.front().x[kAccel];
  bounds.upper[kViscous] = 4.0 * omega_max;
  bounds.lower[kWidth] = 1e-3 * fit.motor_range_deg;
  bounds.upper[kWidth] = fit.motor_range_deg;
  bounds.upper[kDead] = 0.5;
  for (Start& z : starts)
    for (int i = 0; i < kFields; ++i)
      if (!is_held(i)) z.x[i] = std::clamp(z.x[i], bounds.lower[i], bounds.upper[i]);
  double x[kFields];
  std::copy(starts.front().x.begin(), starts.front().x.end(), x);
  {
    const MotorAngleResiduals whole{&t, &command, &motor, options.substeps};
    std::vector<double> e(t.size());
    whole(x, e.data());
    double s = 0.0;
    for (const double v : e) s += v * v;
    fit.initial_rms_deg = std::sqrt(s / static_cast<double>(t.size()));
  }

  // Stage 1: LM from each start on the most active chunks; the lowest wins. Stage 2: the
  // winner polished on the whole log, one simulation from its start (the chunks' warm-ups
  // begin from rest, not from the state the log was in: a bias the whole log removes).
  int iterations = 0;
  ceres::Solver::Summary summary;
  double lowest = std::numeric_limits<double>::infinity();
  for (Start& z : starts) {
    const ceres::Solver::Summary s1 =
        solve(scout, options, scout_substeps, bounds, held, std::max(1, options.max_iterations - iterations), z.x.data());
    iterations += static_cast<int>(s1.iterations.size()) - 1;
    if (s1.final_cost < lowest) {
      lowest = s1.final_cost;
      std::copy(z.x.begin(), z.x.end(), x);
    }
    if (iterations >= options.max_iterations) break;
  }
  const Chunk whole{t, command, motor, 0, 0.0};
  summary = solve({&whole}, options, options.substeps, bounds, held, std::max(1, options.max_iterations - iterations), x);
  iterations += static_cast<int>(summary.iterations.size()) - 1;
  fit.iterations = iterations;
  fit.termination = ceres::TerminationTypeToString(summary.termination_type);
  fit.model = model_of(x);

  // Standard errors: σ² (JᵀJ)⁻¹ with σ² the residual variance, on the fitted fields the
  // log excites (a limit never reached, a load never felt: a zero column, no standard
  // error, NaN); a held field has 0.
  const ActuatorResiduals at = actuator_residuals(fit.model, t, command, motor, options.derivatives, options.substeps);
  Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, kFields, Eigen::RowMajor>> J(
      at.jacobian.data(), static_cast<Eigen::Index>(t.size()), kFields);
  const Eigen::Matrix<double, kFields, kFields> JtJ = J.transpose() * J;
  std::vector<int> fitted;
  for (int i = 0; i < kFields; ++i)
    if (std::find(held.begin(), held.end(), i) == held.end()) fitted.push_back(i);
  const double n = static_cast<double>(t.size());
  double sum2 = 0.0;
  for (const double e : at.residuals) sum2 += e * e;
  fit.rms_deg = std::sqrt(sum2 / n);
  const double variance = sum2 / std::max(1.0, n - static_cast<double>(fitted.size()));
  double se[kFields];
  std::fill(se, se + kFields, std::numeric_limits<double>::quiet_NaN());
  for (const int i : held) se[i] = 0.0;
  double scale = 0.0;
  for (const int i : fitted) scale = std::max(scale, JtJ(i, i) * x[i] * x[i]);
  std::vector<int> excited;
  for (const int i : fitted)
    if (JtJ(i, i) * std::max(x[i] * x[i], 1e-300) > 1e-12 * scale) excited.push_back(i);
  const auto m = static_cast<Eigen::Index>(excited.size());
  if (m > 0) {
    // In relative units (each field scaled by its value), so the eigenvalue test is fair.
    Eigen::MatrixXd M(m, m);
    Eigen::VectorXd s(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const int fi = excited[static_cast<std::size_t>(i)];
      s(i) = std::abs(x[fi]) > 0.0 ? std::abs(x[fi]) : 1.0;
    }
    for (Eigen::Index i = 0; i < m; ++i)
      for (Eigen::Index j = 0; j < m; ++j)
        M(i, j) = JtJ(excited[static_cast<std::size_t>(i)], excited[static_cast<std::size_t>(j)]) * s(i) * s(j);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    const Eigen::VectorXd lam = es.eigenvalues();
    if (lam.minCoeff() > 1e-14 * lam.maxCoeff() && lam.minCoeff() > 0.0) {
      const Eigen::MatrixXd C = es.eigenvectors() * lam.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
      for (Eigen::Index i = 0; i < m; ++i)
        se[excited[static_cast<std::size_t>(i)]] = s(i) * std::sqrt(variance * C(i, i));
    }
  }
  fit.standard_errors = model_of(se);
  fit.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return fit;
}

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
