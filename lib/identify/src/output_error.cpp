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

// Solved on v' = (v - cv) / sv, u' = (u - cu) / su (all samples: all of them count), so
// the result, its cost and its errors do not depend on the log's units or offsets and the
// tolerances mean the same at every scale (issue 10, item 8). B commutes with increasing
// affine maps, and u = m (v - c) becomes u' = m' (v' - c') with
//   m' = m sv / su,   c' = (c - cv + cu / m) / sv;   back: m = m' su / sv, c = sv c' + cv - cu / m.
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

  const Scaling sv = scaling_of(v), su = scaling_of(u);
  std::vector<double> vs(v.size()), us(u.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    vs[k] = sv.to(v[k]);
    us[k] = su.to(u[k]);
  }
  const double gain = su.scale / sv.scale;  // m = gain m'
  const BacklashParams& start = res.params;
  const double m_start = start.m / gain;
  auto offset_scaled = [&](double c) { return (c - sv.centre + su.centre / start.m) / sv.scale; };
  double th[3] = {m_start, offset_scaled(start.c_r), offset_scaled(start.c_l)};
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
  one.initial_cost *= su.scale * su.scale;  // sums of squared output errors
  one.final_cost *= su.scale * su.scale;
  accumulate(res.solver, one);
  if (!summary.IsSolutionUsable()) throw SolverError("output error: Ceres found no usable solution: " + summary.message);
  const double m = gain * th[0];
  auto offset = [&](double c_scaled) { return sv.scale * c_scaled + sv.centre - su.centre / m; };
  res.params = BacklashParams{m, offset(th[1]), offset(th[2])};
  res.params.validate("output error");
  // Standard errors from the Gauss-Newton information of the simulation residuals, in
  // scaled terms, then through the Jacobian G of (m, c_r, c_l) by (m', c_r', c_l').
  res.has_errors = false;
  Eigen::Matrix3d C;
  const double dof = static_cast<double>(v.size()) - 3.0;
  if (dof > 0.0 && covariance_from_information(cost->normal_matrix(th), C)) {
    C *= 2.0 * summary.final_cost / dof;
    const double dc_dm = (su.centre / gain) / (th[0] * th[0]);  // d(-cu / (gain m')) / dm'
    Eigen::Matrix3d G;
    G << gain, 0.0, 0.0, dc_dm, sv.scale, 0.0, dc_dm, 0.0, sv.scale;
    res.errors = errors_through(G, C);
    res.has_errors = std::isfinite(res.errors.m) && std::isfinite(res.errors.c_r) && std::isfinite(res.errors.c_l);
  }
  // Moving counts stay those of the batch start; the fit covers every sample.
  res.fit = evaluate_fit(v, u, d.motion, res.params);
  res.solver.time_s = seconds_since(t0);
  return res;
}

}  // namespace cablelash
