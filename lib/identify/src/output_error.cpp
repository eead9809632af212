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

// Solved on the scaled log (ScaledLog, over all samples: all of them count), so the
// result, its cost and its errors do not depend on the log's units or offsets and the
// tolerances mean the same at every scale (issue 10, item 8).
IdentificationResult identify_output_error(std::span<const double> t, std::span<const double> v,
                                           std::span<const double> u, const OutputErrorOptions& options) {
  options.validate();
  check_lengths(t, v, u);
  // One moving detection: the batch start and the fit's regression both use it.
  const MovingDetection d = detect_moving(t, u, options.batch.moving, MovingRates::drop);
  IdentificationResult res = fit_regression(v, u, d.motion, options.batch);
  copy_moving(d, res);
  const auto t0 = Clock::now();
  res.method = "output-error";
  res.solver = SolverReport{};

  const ScaledLog scaled{scaling_of(v), scaling_of(u)};
  std::vector<double> vs(v.size()), us(u.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    vs[k] = scaled.v.to(v[k]);
    us[k] = scaled.u.to(u[k]);
  }
  const BacklashParams start = scaled.to_scaled(res.params);
  double th[3] = {start.m, start.c_r, start.c_l};
  ceres::Problem problem;
  auto* cost = new OutputErrorCost(vs, us);
  problem.AddResidualBlock(cost, nullptr, th);
  problem.SetParameterLowerBound(th, 0, 1e-9 * th[0]);
  auto so = solver_options(options.max_iterations);
  so.function_tolerance = 1e-10;
  so.parameter_tolerance = 1e-10;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  SolverReport one = report_of(summary);
  const double cost_unit = scaled.u.scale * scaled.u.scale;  // sums of squared output errors
  one.initial_cost *= cost_unit;
  one.final_cost *= cost_unit;
  accumulate(res.solver, one);
  if (!summary.IsSolutionUsable()) throw SolverError("output error: Ceres found no usable solution: " + summary.message);
  const BacklashParams found{th[0], th[1], th[2]};
  res.params = scaled.from_scaled(found);
  res.params.validate("output error");
  // Standard errors from the Gauss-Newton information of the simulation residuals, in
  // scaled terms, then through the Jacobian of the map back.
  res.has_errors = false;
  Eigen::Matrix3d C;
  const double dof = static_cast<double>(v.size()) - 3.0;
  if (dof > 0.0 && covariance_from_information(cost->normal_matrix(th), C)) {
    C *= 2.0 * summary.final_cost / dof;
    res.errors = errors_through(scaled.jacobian(found), C);
    res.has_errors = std::isfinite(res.errors.m) && std::isfinite(res.errors.c_r) && std::isfinite(res.errors.c_l);
  }
  // Moving counts stay those of the batch start; the fit covers every sample.
  res.fit = evaluate_fit(v, u, d.motion, res.params);
  res.solver.time_s = seconds_since(t0);
  return res;
}

}  // namespace cablelash
