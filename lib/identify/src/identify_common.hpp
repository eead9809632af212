#pragma once
// Internal to cablelash::identify: what the Ceres-based methods share (solver settings,
// summaries as values, the covariance from the information matrix, timing).
#include <chrono>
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
void check_lengths(const std::vector<double>& t, const std::vector<double>& v, const std::vector<double>& u);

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

/// Moving detection's settings and estimates into the result.
void copy_moving(const MovingDetection& d, IdentificationResult& r);

/// A number for messages, "nan" when it is not finite.
[[nodiscard]] inline std::string fmt(double x) { return message_number(x); }

}  // namespace cablelash::detail
