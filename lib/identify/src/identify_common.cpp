#include "identify_common.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include "cablelash/core/cancel.hpp"
#include "cablelash/core/series.hpp"

namespace cablelash::detail {

void check_lengths(std::span<const double> t, std::span<const double> v, std::span<const double> u) {
  require_series("identification", t, {{"input", v}, {"output", u}}, {.min_samples = 0, .finite = true});
}

namespace {

/// Ends a solve between iterations when a stop is requested (cancel.hpp); the caller of
/// the fit reports the stop, whatever the fit then makes of the aborted summary.
class CancelCallback : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return cancel_requested() ? ceres::SOLVER_ABORT : ceres::SOLVER_CONTINUE;
  }
};

}  // namespace

ceres::Solver::Options solver_options(int max_iterations) {
  static CancelCallback cancel;
  ceres::Solver::Options o;
  o.callbacks.push_back(&cancel);
  o.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  o.max_num_iterations = max_iterations;
  o.num_threads = 1;  // results identical whatever the machine
  o.function_tolerance = 1e-14;
  o.gradient_tolerance = 1e-14;
  o.parameter_tolerance = 1e-12;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

SolverReport report_of(const ceres::Solver::Summary& s) {
  SolverReport rep;
  rep.solver = "ceres";
  rep.termination = ceres::TerminationTypeToString(s.termination_type);
  rep.message = s.message;
  rep.usable = rep.usable && s.IsSolutionUsable();
  rep.iterations += static_cast<int>(s.iterations.size()) - 1;
  if (rep.solves == 0) rep.initial_cost = s.initial_cost;
  rep.final_cost = s.final_cost;
  rep.residuals = static_cast<std::size_t>(s.num_residuals);
  ++rep.solves;
  return rep;
}

void accumulate(SolverReport& total, const SolverReport& one) {
  total.solver = one.solver;
  total.termination = one.termination;
  total.message = one.message;
  total.usable = total.usable && one.usable;
  total.iterations += one.iterations;
  if (total.solves == 0) total.initial_cost = one.initial_cost;
  total.final_cost = one.final_cost;
  total.residuals = one.residuals;
  total.solves += one.solves;
}

bool covariance_from_information(const Eigen::Matrix3d& M, Eigen::Matrix3d& C) {
  const Eigen::LLT<Eigen::Matrix3d> llt(M);
  if (llt.info() != Eigen::Success) return false;
  C = llt.solve(Eigen::Matrix3d::Identity());
  return C.allFinite();
}

Scaling scaling_of(std::span<const double> x, std::span<const Motion> motion) {
  // The least and greatest value, by blocks in parallel: a minimum does not depend on the
  // order it is taken in, so this is the serial loop's answer to the bit.
  using Range = std::pair<double, double>;
  const Range whole = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, x.size(), std::size_t{1} << 16),
      Range{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()},
      [&](const tbb::blocked_range<std::size_t>& r, Range m) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) {
          if (!motion.empty() && motion[i] == Motion::still) continue;
          m.first = std::min(m.first, x[i]);
          m.second = std::max(m.second, x[i]);
        }
        return m;
      },
      [](Range a, Range b) { return Range{std::min(a.first, b.first), std::max(a.second, b.second)}; });
  const double lo = whole.first, hi = whole.second;
  Scaling s;
  if (!(lo <= hi)) return s;
  s.centre = 0.5 * lo + 0.5 * hi;
  const double half = 0.5 * hi - 0.5 * lo;
  if (half > 0.0 && std::isfinite(half)) {
    s.scale = half;
    const double inv = 1.0 / half;
    s.inverse = std::isfinite(inv) ? inv : 0.0;  // a subnormal half range is divided by
  }
  return s;
}

BacklashParams ScaledLog::to_scaled(const BacklashParams& p) const noexcept {
  auto c = [&](double x) { return (x - v.centre + u.centre / p.m) / v.scale; };
  return BacklashParams{p.m / gain(), c(p.c_r), c(p.c_l)};
}

BacklashParams ScaledLog::from_scaled(const BacklashParams& q) const noexcept {
  const double m = gain() * q.m;
  auto c = [&](double x) { return v.scale * x + v.centre - u.centre / m; };
  return BacklashParams{m, c(q.c_r), c(q.c_l)};
}

std::array<double, 3> ScaledLog::theta_to_scaled(const std::array<double, 3>& th) const noexcept {
  auto a = [&](double x) { return (x + v.centre * th[0] - u.centre) / u.scale; };
  return {th[0] / gain(), a(th[1]), a(th[2])};
}

Eigen::Matrix3d ScaledLog::jacobian(const BacklashParams& q) const noexcept {
  const double dc_dm = (u.centre / gain()) / (q.m * q.m);  // d(-cu / (gain m')) / dm'
  Eigen::Matrix3d G;
  G << gain(), 0.0, 0.0, dc_dm, v.scale, 0.0, dc_dm, 0.0, v.scale;
  return G;
}

BacklashParams params_of_theta(const double th[3]) noexcept { return {th[0], -th[1] / th[0], -th[2] / th[0]}; }

Eigen::Matrix3d params_by_theta(const double th[3]) noexcept {
  // c = -a / m: dc = (a / m^2) dm - (1 / m) da.
  Eigen::Matrix3d D;
  D << 1.0, 0.0, 0.0, th[1] / (th[0] * th[0]), -1.0 / th[0], 0.0, th[2] / (th[0] * th[0]), 0.0, -1.0 / th[0];
  return D;
}

ParamErrors errors_through(const Eigen::Matrix3d& J, const Eigen::Matrix3d& C) {
  double e[3];
  for (int i = 0; i < 3; ++i) {
    const double s = J.row(i).cwiseAbs().maxCoeff();
    if (!(s > 0.0)) {
      e[i] = 0.0;
      continue;
    }
    const Eigen::RowVector3d j = J.row(i) / s;
    const double var = j * C * j.transpose();
    e[i] = var >= 0.0 ? s * std::sqrt(var) : std::nan("");
  }
  return ParamErrors{e[0], e[1], e[2]};
}

void copy_moving(const MovingDetection& d, IdentificationResult& r) {
  r.window_s = d.window_s;
  r.threshold = d.threshold;
  r.auto_threshold = d.auto_threshold;
  r.quantization = d.quantization;
  r.noise_sigma = d.noise_sigma;
}

}  // namespace cablelash::detail
