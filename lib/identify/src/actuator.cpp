// The actuator model, its simulation and its output-error fit (see actuator.hpp).
#include "cablelash/identify/actuator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "cablelash/core/error.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/identify/moving.hpp"
#include "cablelash/io/file_io.hpp"

namespace cablelash {

void ActuatorModel::validate(const std::string& where) const {
  auto check = [&](const char* name, double x, bool strictly) {
    if (!std::isfinite(x) || (strictly ? !(x > 0.0) : !(x >= 0.0)))
      throw DataError(where + name + ": must be " + (strictly ? "> 0" : ">= 0") + ", got " + message_number(x));
  };
  check("omega_n", omega_n, true);
  check("zeta", zeta, true);
  check("gain", gain, true);
  check("rate_limit", rate_limit, true);
  check("accel_limit", accel_limit, true);
  check("dead_time", dead_time, false);
}

void ActuatorFitOptions::validate() const {
  if (max_iterations < 1) throw UsageError("max_iterations: must be >= 1, got " + std::to_string(max_iterations));
  if (substeps < 1) throw UsageError("substeps: must be >= 1, got " + std::to_string(substeps));
}

namespace {

/// The command at time t: linear between samples, held outside; `hint` walks forward.
double command_at(const std::vector<double>& t, const std::vector<double>& c, double time, std::size_t& hint) {
  if (time <= t.front()) return c.front();
  if (time >= t.back()) return c.back();
  while (hint + 1 < t.size() && t[hint + 1] < time) ++hint;
  while (hint > 0 && t[hint] > time) --hint;
  const double w = (time - t[hint]) / (t[hint + 1] - t[hint]);
  return c[hint] + w * (c[hint + 1] - c[hint]);
}

struct Params {
  double omega_n, zeta, gain, rate_limit, accel_limit, dead_time;
};

/// The simulation loop, on parameters as plain numbers (Ceres hands them as an array).
void simulate(const Params& p, const std::vector<double>& t, const std::vector<double>& c, int substeps,
              double theta0, double* motor, double* rate, std::uint8_t* saturated) {
  const double w2 = p.omega_n * p.omega_n, damp = 2.0 * p.zeta * p.omega_n;
  double theta = theta0, omega = 0.0;
  std::size_t hint = 0;
  auto accel = [&](double cmd, double th, double om, bool& sat) {
    const double lin = w2 * (p.gain * cmd - th) - damp * om;
    sat = std::abs(lin) > p.accel_limit;
    double a = std::clamp(lin, -p.accel_limit, p.accel_limit);
    if ((om >= p.rate_limit && a > 0.0) || (om <= -p.rate_limit && a < 0.0)) a = 0.0;
    return a;
  };
  for (std::size_t k = 0; k < t.size(); ++k) {
    bool sat = false;
    (void)accel(command_at(t, c, t[k] - p.dead_time, hint), theta, omega, sat);
    motor[k] = theta;
    if (rate) rate[k] = omega;
    if (saturated) saturated[k] = sat ? 1 : 0;
    if (k + 1 == t.size()) break;
    // RK4 is accurate (and stable) for h |λ| <= 1; |λ| <= ω_n (ζ + √(ζ² − 1)) for ζ > 1, ω_n otherwise.
    const double span = t[k + 1] - t[k];
    const double fastest = p.omega_n * (p.zeta > 1.0 ? p.zeta + std::sqrt(p.zeta * p.zeta - 1.0) : 1.0);
    const int steps = std::max(substeps, static_cast<int>(std::ceil(span * fastest)));
    const double h = span / steps;
    for (int i = 0; i < steps; ++i) {
      const double t0 = t[k] + static_cast<double>(i) * h - p.dead_time;
      const double c0 = command_at(t, c, t0, hint), c1 = command_at(t, c, t0 + 0.5 * h, hint),
                   c2 = command_at(t, c, t0 + h, hint);
      bool s = false;
      const double a1 = accel(c0, theta, omega, s);
      const double a2 = accel(c1, theta + 0.5 * h * omega, omega + 0.5 * h * a1, s);
      const double a3 = accel(c1, theta + 0.5 * h * (omega + 0.5 * h * a1), omega + 0.5 * h * a2, s);
      const double a4 = accel(c2, theta + h * (omega + 0.5 * h * a2), omega + h * a3, s);
      theta += h * omega + h * h / 6.0 * (a1 + a2 + a3);
      omega = std::clamp(omega + h / 6.0 * (a1 + 2.0 * (a2 + a3) + a4), -p.rate_limit, p.rate_limit);
    }
  }
}

Params params_of(const ActuatorModel& m) {
  return {m.omega_n, m.zeta, m.gain, m.rate_limit, m.accel_limit, m.dead_time};
}

/// The output-error residuals: simulated minus logged motor angle at every sample.
struct MotorAngleResiduals {
  const std::vector<double>* t;
  const std::vector<double>* c;
  const std::vector<double>* motor;
  int substeps;
  bool operator()(double const* const* x, double* residuals) const {
    const double* p = x[0];
    // Central differences step across the bounds: the model there is the one at the bound.
    const double tiny = 1e-12;
    const Params q{std::max(p[0], tiny), std::max(p[1], tiny), p[2], std::max(p[3], tiny), std::max(p[4], tiny),
                   std::max(p[5], 0.0)};
    simulate(q, *t, *c, substeps, (*motor)[0], residuals, nullptr, nullptr);
    for (std::size_t k = 0; k < t->size(); ++k) residuals[k] -= (*motor)[k];
    return true;
  }
};

double rms_of(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

}  // namespace

ActuatorSimulation simulate_actuator(const ActuatorModel& model, const std::vector<double>& t,
                                     const std::vector<double>& command_deg, int substeps, double initial_motor_deg) {
  model.validate();
  if (t.size() != command_deg.size() || t.size() < 2)
    throw DataError("actuator simulation: needs at least 2 command samples, as many times as values");
  if (substeps < 1) throw DataError("actuator simulation: substeps must be >= 1");
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1])) throw DataError("actuator simulation: time must increase (sample " + std::to_string(k + 1) + ")");
  ActuatorSimulation s;
  s.motor.resize(t.size());
  s.rate.resize(t.size());
  s.saturated.resize(t.size());
  simulate(params_of(model), t, command_deg, substeps, initial_motor_deg, s.motor.data(), s.rate.data(),
           s.saturated.data());
  return s;
}

ActuatorFit identify_actuator(const std::vector<double>& t, const std::vector<double>& command,
                              const std::vector<double>& motor, const ActuatorFitOptions& options) {
  options.validate();
  if (t.size() != command.size() || t.size() != motor.size())
    throw DataError("identify-actuator: time, command and motor differ in length");
  if (t.size() < 20) throw DataError("identify-actuator: " + std::to_string(t.size()) + " samples, at least 20 needed");
  const auto t_start = std::chrono::steady_clock::now();
  ActuatorFit fit;
  fit.samples = t.size();
  const auto [lo, hi] = std::minmax_element(motor.begin(), motor.end());
  fit.motor_range_deg = *hi - *lo;
  if (!(fit.motor_range_deg > 0.0)) throw DataError("identify-actuator: the motor never moves: nothing to fit");

  // Starting point. The lag d0 that best aligns motor and command (a 2nd-order loop lags
  // by 2ζ/ω_n at low frequency); the limits from the local slopes of moving detection.
  std::vector<double> dt(t.size() - 1);
  for (std::size_t k = 1; k < t.size(); ++k) dt[k - 1] = t[k] - t[k - 1];
  std::nth_element(dt.begin(), dt.begin() + static_cast<std::ptrdiff_t>(dt.size() / 2), dt.end());
  const double median_dt = dt[dt.size() / 2];
  double best_lag = 0.0, best = std::numeric_limits<double>::infinity();
  for (double lag = 0.0; lag <= 0.2; lag += std::max(median_dt, 1e-3)) {
    double s = 0.0;
    std::size_t hint = 0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double e = motor[k] - command_at(t, command, t[k] - lag, hint);
      s += e * e;
    }
    if (s < best) {
      best = s;
      best_lag = lag;
    }
  }
  const double window = 5.0 * median_dt;
  const std::vector<double> rate = local_slope(t, motor, window);
  const std::vector<double> accel = local_slope(t, rate, window);
  double max_rate = 0.0, max_accel = 0.0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    max_rate = std::max(max_rate, std::abs(rate[k]));
    max_accel = std::max(max_accel, std::abs(accel[k]));
  }
  double x[6] = {best_lag > 0.0 ? 1.4 / best_lag : 100.0, 0.7, 1.0, 1.5 * std::max(max_rate, 1e-3),
                 1.5 * std::max(max_accel, 1e-3), options.fit_dead_time ? 0.5 * best_lag : 0.0};

  ceres::Problem problem;
  auto* cost = new ceres::DynamicNumericDiffCostFunction<MotorAngleResiduals, ceres::CENTRAL>(
      new MotorAngleResiduals{&t, &command, &motor, options.substeps});
  cost->AddParameterBlock(6);
  cost->SetNumResiduals(static_cast<int>(t.size()));
  problem.AddResidualBlock(cost, nullptr, x);
  for (int i = 0; i < 5; ++i) problem.SetParameterLowerBound(x, i, 1e-6 * x[i]);
  // A loop faster than a quarter of the sampling's Nyquist frequency is not in the log.
  const double omega_max = 0.25 * std::numbers::pi / median_dt;
  x[0] = std::min(x[0], 0.5 * omega_max);
  problem.SetParameterUpperBound(x, 0, omega_max);
  problem.SetParameterUpperBound(x, 1, 10.0);
  problem.SetParameterLowerBound(x, 5, 0.0);
  problem.SetParameterUpperBound(x, 5, 0.5);
  if (!options.fit_dead_time) problem.SetManifold(x, new ceres::SubsetManifold(6, {5}));
  {
    std::vector<double> r(t.size());
    const double* blocks[1] = {x};
    MotorAngleResiduals{&t, &command, &motor, options.substeps}(blocks, r.data());
    double s = 0.0;
    for (double e : r) s += e * e;
    fit.initial_rms_deg = std::sqrt(s / static_cast<double>(t.size()));
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  // The cost is an rms of encoder-quantized angles: a relative change of 1e-6 per step is
  // far below what the data can tell (and stops tens of iterations earlier than 1e-10).
  so.function_tolerance = 1e-6;
  so.parameter_tolerance = 1e-8;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  fit.iterations = static_cast<int>(summary.iterations.size()) - 1;
  fit.termination = ceres::TerminationTypeToString(summary.termination_type);
  if (!summary.IsSolutionUsable())
    throw SolverError("identify-actuator: Ceres found no usable solution: " + summary.message);
  fit.model = {x[0], x[1], x[2], x[3], x[4], x[5]};
  const ActuatorSimulation sim = simulate_actuator(fit.model, t, command, options.substeps, motor[0]);
  fit.rms_deg = rms_of(sim.motor, motor);

  // Standard errors: σ² (JᵀJ)⁻¹ with σ² the residual variance; a direction the log does
  // not excite (a limit never reached) leaves them unknown (NaN).
  ceres::CRSMatrix J;
  double cost_now = 0.0;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost_now, nullptr, nullptr, &J);
  Eigen::Matrix<double, 6, 6> JtJ = Eigen::Matrix<double, 6, 6>::Zero();
  for (int r = 0; r < J.num_rows; ++r)
    for (int i = J.rows[r]; i < J.rows[r + 1]; ++i)
      for (int j = J.rows[r]; j < J.rows[r + 1]; ++j) JtJ(J.cols[i], J.cols[j]) += J.values[i] * J.values[j];
  const double n = static_cast<double>(t.size()), p = options.fit_dead_time ? 6.0 : 5.0;
  const double variance = 2.0 * summary.final_cost / std::max(1.0, n - p);
  double se[6];
  std::fill(se, se + 6, std::numeric_limits<double>::quiet_NaN());
  // Without the dead time its column is the manifold's zero: drop it. A parameter the log
  // does not excite (a limit never reached: a zero column) has no standard error (NaN);
  // the others come from the sub-block of the excited ones.
  const int k = options.fit_dead_time ? 6 : 5;
  const double scale = JtJ.diagonal().head(k).maxCoeff();
  std::vector<int> excited;
  for (int i = 0; i < k; ++i)
    if (JtJ(i, i) > 1e-12 * scale) excited.push_back(i);
  const auto m = static_cast<Eigen::Index>(excited.size());
  Eigen::MatrixXd M(m, m);
  for (Eigen::Index i = 0; i < m; ++i)
    for (Eigen::Index j = 0; j < m; ++j) M(i, j) = JtJ(excited[static_cast<std::size_t>(i)], excited[static_cast<std::size_t>(j)]);
  if (m > 0) {
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M);
    const Eigen::VectorXd lam = es.eigenvalues();
    if (lam.minCoeff() > 1e-14 * lam.maxCoeff() && lam.minCoeff() > 0.0) {
      const Eigen::MatrixXd C = es.eigenvectors() * lam.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
      for (Eigen::Index i = 0; i < m; ++i) se[excited[static_cast<std::size_t>(i)]] = std::sqrt(variance * C(i, i));
    }
  }
  if (!options.fit_dead_time) se[5] = 0.0;
  fit.standard_errors = {se[0], se[1], se[2], se[3], se[4], se[5]};
  fit.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  return fit;
}

nlohmann::json actuator_to_json(const ActuatorFit& fit, const nlohmann::json& inputs) {
  auto number_or_null = [](double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); };
  const ActuatorModel& m = fit.model;
  const ActuatorModel& e = fit.standard_errors;
  return {{"schema_version", kActuatorSchemaVersion},
          {"model", "second_order_limited"},
          {"tool", "cablelash identify-actuator"},
          {"version", kVersion},
          {"omega_n", m.omega_n},
          {"zeta", m.zeta},
          {"gain", m.gain},
          {"rate_limit", m.rate_limit},
          {"accel_limit", m.accel_limit},
          {"dead_time", m.dead_time},
          {"units", {{"omega_n", "rad/s"}, {"zeta", "-"}, {"gain", "deg/deg"}, {"rate_limit", "deg/s"},
                     {"accel_limit", "deg/s^2"}, {"dead_time", "s"}}},
          {"standard_errors", {{"omega_n", number_or_null(e.omega_n)}, {"zeta", number_or_null(e.zeta)},
                               {"gain", number_or_null(e.gain)}, {"rate_limit", number_or_null(e.rate_limit)},
                               {"accel_limit", number_or_null(e.accel_limit)}, {"dead_time", number_or_null(e.dead_time)}}},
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
  if (!doc.contains("schema_version") || doc.at("schema_version") != kActuatorSchemaVersion)
    throw DataError(path + ": schema_version: expected " + std::to_string(kActuatorSchemaVersion));
  if (!doc.contains("model") || doc.at("model") != "second_order_limited")
    throw DataError(path + ": model: expected \"second_order_limited\" (an actuator.json of identify-actuator)");
  auto number = [&](const char* key) {
    if (!doc.contains(key)) throw DataError(path + ": " + key + ": missing");
    if (!doc.at(key).is_number()) throw DataError(path + ": " + key + ": must be a number, got " + doc.at(key).dump());
    return doc.at(key).get<double>();
  };
  ActuatorModel m{number("omega_n"), number("zeta"), number("gain"), number("rate_limit"), number("accel_limit"),
                  number("dead_time")};
  m.validate(path + ": ");
  return m;
}

}  // namespace cablelash
