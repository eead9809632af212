#pragma once
// Internal to cablelash::identify: what the Ceres-based methods share (solver settings,
// summaries as values, the covariance from the information matrix, timing).
#include <array>
#include <chrono>
#include <span>
#include <string>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "cablelash/identify/identify.hpp"

namespace cablelash::detail {

using Clock = std::chrono::steady_clock;

[[nodiscard]] inline double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// Equal lengths, finite values, time increasing (identification's series check).
void check_lengths(std::span<const double> t, std::span<const double> v, std::span<const double> u);

/// The settings every solve uses: one thread (results identical on any machine), tight
/// tolerances, silent.
[[nodiscard]] ceres::Solver::Options solver_options(int max_iterations);

/// One solve's outcome as a SolverReport (solves = 1).
[[nodiscard]] SolverReport report_of(const ceres::Solver::Summary& summary);

/// Adds one solve's report to a running total (iterations add up; the costs are the
/// first solve's initial and the last one's final).
void accumulate(SolverReport& total, const SolverReport& one);

/// The unscaled covariance (J^T J)^-1 from the information matrix M = J^T J by its
/// Cholesky factor, or false if M is not positive definite.
[[nodiscard]] bool covariance_from_information(const Eigen::Matrix3d& M, Eigen::Matrix3d& C);

/// Standard errors of p = J x from the covariance C of x: sqrt(J_i C J_i^T) per row,
/// each row scaled by its largest entry first, so that errors of data at 1e300 stay finite.
[[nodiscard]] ParamErrors errors_through(const Eigen::Matrix3d& J, const Eigen::Matrix3d& C);

/// Moving detection's settings and estimates into the result.
void copy_moving(const MovingDetection& d, IdentificationResult& r);

/// Centre and half range of a series, for working on x' = (x - centre) / scale: computed
/// without overflow (halves first), so that data at 1e300 and at 1e-300 scale alike; 0 and
/// 1 if there is nothing to scale. Fits on scaled data do not depend on the units or
/// offsets of the log, and their tolerances mean the same at every scale (issue 10, item 8).
struct Scaling {
  double centre = 0.0, scale = 1.0;
  double inverse = 1.0;  //!< 1 / scale (rounded); 0 where that is not a finite double (then divided)
  /// (x - centre) / scale, by the inverse: a division costs several multiplications, and
  /// 10^7-sample logs take this a dozen times a sample (the two differ by an ulp).
  [[nodiscard]] double to(double x) const noexcept { return in_scale(x - centre); }
  /// A difference d in units of the scale: d / scale, the same way.
  [[nodiscard]] double in_scale(double d) const noexcept { return inverse != 0.0 ? d * inverse : d / scale; }
};

/// Scaling of x over all samples, or (when `motion` is given) over its moving ones only:
/// the centre of its range and half its range.
[[nodiscard]] Scaling scaling_of(std::span<const double> x, std::span<const Motion> motion = {});

/// A log on scaled data v' = v.to(v), u' = u.to(u), and its parameters both ways. B
/// commutes with increasing affine maps: u = m (v - c) is u' = m' (v' - c') with
///   m' = m sv / su,  c' = (c - cv + cu / m) / sv;   back: m = m' su / sv,  c = sv c' + cv - cu / m,
/// in an order that does not overflow while the data is a double.
struct ScaledLog {
  Scaling v, u;
  [[nodiscard]] double gain() const noexcept { return u.scale / v.scale; }  //!< m / m'
  [[nodiscard]] BacklashParams to_scaled(const BacklashParams& p) const noexcept;
  [[nodiscard]] BacklashParams from_scaled(const BacklashParams& q) const noexcept;
  /// theta = [m, a_r, a_l] of u = m v + a in scaled terms: m' = m sv / su,
  /// a' = (a + m cv - cu) / su (defined for m = 0 too).
  [[nodiscard]] std::array<double, 3> theta_to_scaled(const std::array<double, 3>& th) const noexcept;
  /// d(m, c_r, c_l) / d(m', c_r', c_l') at the scaled parameters q.
  [[nodiscard]] Eigen::Matrix3d jacobian(const BacklashParams& q) const noexcept;
};

/// Parameters of theta = [m, -m c_r, -m c_l] (m must not be 0) and d(m, c_r, c_l) / d theta.
[[nodiscard]] BacklashParams params_of_theta(const double th[3]) noexcept;
[[nodiscard]] Eigen::Matrix3d params_by_theta(const double th[3]) noexcept;

/// A number for messages, "nan" when it is not finite.
[[nodiscard]] inline std::string fmt(double x) { return message_number(x); }

}  // namespace cablelash::detail
