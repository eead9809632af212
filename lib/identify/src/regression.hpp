#pragma once
// Internal to cablelash::identify: the regression of eq. (7) as one value in, one out.
#include <array>
#include <cmath>
#include <cstddef>
#include <optional>
#include <span>
#include <string>

#include <Eigen/Core>

#include "cablelash/identify/identify.hpp"

namespace cablelash::detail {

/// The regression over samples [begin, end) of a log whose motion is already classified.
struct RegressionProblem {
  std::span<const double> v;       //!< [input unit]
  std::span<const double> u;       //!< [output unit]
  std::span<const Motion> motion;  //!< only up/down samples count
  std::size_t begin = 0, end = 0;  //!< [-] the samples used
  BatchOptions options;            //!< loss, iterations, standard errors
  std::optional<std::array<double, 3>> start;  //!< theta to start from (a previous window); none: the line
  std::string where;               //!< prefixes messages ("" for none)
};

/// What one solve found.
struct RegressionFit {
  BacklashParams params;
  std::array<double, 3> theta{};   //!< [m, -m c_r, -m c_l]
  bool has_errors = false;
  ParamErrors errors;              //!< standard errors (when has_errors)
  std::size_t up = 0, down = 0;    //!< [-] moving samples used
  SolverReport solver;             //!< this solve alone (solves = 1)
  double covariance_trace = 0.0;   //!< trace of theta's covariance, NaN if not computed
  Eigen::Matrix3d theta_covariance = Eigen::Matrix3d::Constant(std::nan(""));  //!< of theta, when computed
};

/// Solves the problem with Ceres. DataError if it cannot be identified (no motion one
/// way, an input that does not vary, a negative slope), SolverError if Ceres fails.
[[nodiscard]] RegressionFit solve_regression(const RegressionProblem& problem);

}  // namespace cablelash::detail
