// Output-error refinement: B simulated over the whole input against the measured output.
#include <cmath>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "cablelash/core/error.hpp"
#include "cablelash/identify/identify.hpp"
#include "identify_common.hpp"
#include "output_error_cost.hpp"

namespace cablelash {

using namespace detail;

IdentificationResult identify_output_error(const std::vector<double>& t, const std::vector<double>& v,
                                           const std::vector<double>& u, const OutputErrorOptions& options) {
  options.validate();
  check_lengths(t, v, u);
  // One moving detection: the batch start and the fit's regression both use it.
  const MovingDetection d = detect_moving(t, u, options.batch.moving);
  IdentificationResult res = fit_regression(v, u, d.motion, options.batch);
  copy_moving(d, res);
  const auto t0 = Clock::now();
  res.method = "output-error";
  res.solver = SolverReport{};
  double th[3] = {res.params.m, res.params.c_r, res.params.c_l};
  ceres::Problem problem;
  auto* cost = new OutputErrorCost(v, u);
  problem.AddResidualBlock(cost, nullptr, th);
  problem.SetParameterLowerBound(th, 0, 1e-9 * th[0]);
  auto so = solver_options(options.max_iterations);
  so.function_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  accumulate(res.solver, report_of(summary));
  if (!summary.IsSolutionUsable()) throw SolverError("output error: Ceres found no usable solution: " + summary.message);
  res.params = BacklashParams{th[0], th[1], th[2]};
  res.params.validate("output error");
  // Standard errors from the Gauss-Newton information of the simulation residuals.
  res.has_errors = false;
  Eigen::Matrix3d C;
  const double dof = static_cast<double>(v.size()) - 3.0;
  if (dof > 0.0 && covariance_from_information(cost->normal_matrix(th), C)) {
    C *= 2.0 * summary.final_cost / dof;
    res.errors = ParamErrors{std::sqrt(C(0, 0)), std::sqrt(C(1, 1)), std::sqrt(C(2, 2))};
    res.has_errors = C.allFinite() && C.diagonal().minCoeff() >= 0.0;
  }
  // Moving counts stay those of the batch start; the fit covers every sample.
  res.fit = evaluate_fit(v, u, d.motion, res.params);
  res.solver.time_s = seconds_since(t0);
  return res;
}

}  // namespace cablelash
