// The actuator's output-error fit to a log of command and motor angle, by Ceres (identify_actuator, actuator.hpp).
#include "cablelash/identify/actuator.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/identify/moving.hpp"
#include "actuator_servo.hpp"

namespace cablelash {

using namespace actuator_detail;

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

}  // namespace cablelash
