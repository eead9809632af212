// The batch regression of eq. (7): per-chunk residuals for Ceres (compressed to 3 when
// there is no robust loss), the closed form that checks it, standard errors.
#include "regression.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <ceres/ceres.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>
#include <Eigen/Dense>

#include "cablelash/core/error.hpp"
#include "checked_series.hpp"
#include "identify_common.hpp"

namespace cablelash {
namespace detail {

namespace {

/// A series seen centred and scaled, x'_i = s.to(x_i), computed where it is read rather
/// than copied: the same doubles as a scaled copy, without 2 x 8 bytes a sample of memory
/// (and their page faults) on a 10^7-row log.
struct ScaledSeries {
  const double* x;
  Scaling s;
  [[nodiscard]] double operator[](std::size_t i) const noexcept { return s.to(x[i]); }
};

std::unique_ptr<ceres::LossFunction> make_loss(const RobustLoss& loss) {
  switch (loss.kind) {
    case RobustLoss::Kind::huber: return std::make_unique<ceres::HuberLoss>(loss.scale);
    case RobustLoss::Kind::cauchy: return std::make_unique<ceres::CauchyLoss>(loss.scale);
    case RobustLoss::Kind::none: break;
  }
  return nullptr;
}

/// A robust loss applied per residual inside a chunk. Ceres applies a LossFunction to a
/// whole residual block, so with many samples per block the loss is folded in here:
/// the residual e becomes sign(e) sqrt(rho(e^2)), whose square is rho(e^2), and its
/// derivative rho'(s) |e| / sqrt(rho(s)) de; the cost 1/2 sum rho(e_i^2) is then exactly
/// Ceres' robust cost and its stationary points are the same.
struct PerSampleLoss {
  const ceres::LossFunction* loss = nullptr;
  /// Transforms (e, de-scale) in place: returns the factor for the Jacobian row.
  double apply(double& e) const {
    if (!loss) return 1.0;
    const double s = e * e;
    double rho[3];
    loss->Evaluate(s, rho);
    if (s == 0.0 || rho[0] <= 0.0) return std::sqrt(rho[1]);
    const double root = std::sqrt(rho[0]);
    const double factor = rho[1] * std::abs(e) / root;
    e = std::copysign(root, e);
    return factor;
  }
};

/// The regression residuals e_i = m v_i + a_{dir(i)} - u_i of the moving samples in
/// [begin, end): one Ceres residual block per few thousand samples, because one block
/// per sample costs far more in Ceres' bookkeeping than the arithmetic.
class RegressionChunk final : public ceres::CostFunction {
 public:
  RegressionChunk(ScaledSeries v, ScaledSeries u, const Motion* motion, std::size_t begin, std::size_t end,
                  int moving, const ceres::LossFunction* loss)
      : v_(v), u_(u), motion_(motion), begin_(begin), end_(end), loss_{loss} {
    set_num_residuals(moving);
    mutable_parameter_block_sizes()->push_back(3);
  }

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    double* J = jacobians && jacobians[0] ? jacobians[0] : nullptr;
    std::size_t r = 0;
    for_each_residual(parameters[0], [&](double e, const Eigen::Vector3d& j) {
      residuals[r] = e;
      if (J) Eigen::Map<Eigen::Vector3d>(J + 3 * r) = j;
      ++r;
    });
    return true;
  }

  /// Adds J^T J at `th` (with the loss folded in) to `M`, and the cost to `cost`.
  void accumulate(const double* th, Eigen::Matrix3d& M, double& cost) const {
    for_each_residual(th, [&](double e, const Eigen::Vector3d& j) {
      M.noalias() += j * j.transpose();
      cost += 0.5 * e * e;
    });
  }

 private:
  /// Calls f(e, de/dtheta) for each moving sample, e (with the loss folded in) as Ceres sees it.
  template <class F>
  void for_each_residual(const double* th, F&& f) const {
    for (std::size_t i = begin_; i < end_; ++i) {
      const Motion m = motion_[i];
      if (m == Motion::still) continue;
      const bool up = m == Motion::up;
      const double vi = v_[i];
      double e = th[0] * vi + (up ? th[1] : th[2]) - u_[i];
      const double g = loss_.apply(e);
      f(e, Eigen::Vector3d(g * vi, up ? g : 0.0, up ? 0.0 : g));
    }
  }

  ScaledSeries v_, u_;
  const Motion* motion_;
  std::size_t begin_, end_;
  PerSampleLoss loss_;
};

/// Without a robust loss the regression is linear, so a chunk's sum of squares is exactly
/// the quadratic theta^T M theta - 2 b^T theta + u^T u with M = A^T A (3x3), b = A^T u. It
/// is handed to Ceres as 3 residuals R theta - z with R^T R = M, R^T z = b (R from the
/// eigen-decomposition, so chunks that move one way only, with singular M, work too): the
/// same problem, the same solution and Jacobian products, at 3 residuals per 8192 samples.
/// The constant u^T u - z^T z is added back to the reported cost.
class CompressedChunk final : public ceres::SizedCostFunction<3, 3> {
 public:
  CompressedChunk(const Eigen::Matrix3d& M, const Eigen::Vector3d& b, double uu) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(M);
    const Eigen::Vector3d lam = es.eigenvalues().cwiseMax(0.0);
    const double tol = 1e-13 * std::max(lam.maxCoeff(), 1e-300);
    Eigen::Vector3d sq, isq;
    for (int i = 0; i < 3; ++i) {
      sq[i] = lam[i] > tol ? std::sqrt(lam[i]) : 0.0;
      isq[i] = lam[i] > tol ? 1.0 / sq[i] : 0.0;
    }
    R_ = sq.asDiagonal() * es.eigenvectors().transpose();
    z_ = isq.asDiagonal() * (es.eigenvectors().transpose() * b);
    constant_ = uu - z_.squaredNorm();
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    Eigen::Map<const Eigen::Vector3d> x(parameters[0]);
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = R_ * x - z_;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(jacobians[0]);
      J = R_;
    }
    return true;
  }
  [[nodiscard]] double constant() const noexcept { return constant_; }

 private:
  Eigen::Matrix3d R_;
  Eigen::Vector3d z_;
  double constant_ = 0.0;
};

/// The moving samples of [begin, end) and the closed-form least squares of eq. (7) on
/// them (within-class centring: well conditioned whatever the offset of v).
struct ClosedForm {
  std::size_t up = 0, down = 0;
  double theta[3] = {0.0, 0.0, 0.0};
  double mean_v[2] = {0.0, 0.0}, mean_u[2] = {0.0, 0.0};  // per direction (up, down)
};

/// Samples per block of the sums below: fixed, so the numbers do not depend on the thread
/// count.
constexpr std::size_t kSumBlock = std::size_t{1} << 16;

/// `add(sums, i)` for the samples i of [begin, end), by fixed blocks of kSumBlock in
/// parallel (each block its own Sums, in sample order), the blocks then added in block
/// order (`Sums::operator+=`): the same numbers whatever the thread count.
template <class Sums, class Add>
Sums sum_by_blocks(std::size_t begin, std::size_t end, Add&& add) {
  const std::size_t blocks = (end - begin + kSumBlock - 1) / kSumBlock;
  std::vector<Sums> part(blocks);
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t blk) {
    Sums& s = part[blk];
    for (std::size_t i = begin + blk * kSumBlock, e = std::min(end, i + kSumBlock); i < e; ++i) add(s, i);
  });
  Sums total{};
  for (const Sums& s : part) total += s;
  return total;
}

ClosedForm closed_form(ScaledSeries v, ScaledSeries u, std::span<const Motion> motion,
                       std::size_t begin, std::size_t end, const std::string& where) {
  ClosedForm cf;
  struct Means {
    std::size_t n[2] = {0, 0};
    double sv[2] = {0, 0}, su[2] = {0, 0};
    Means& operator+=(const Means& o) {
      for (int c = 0; c < 2; ++c) n[c] += o.n[c], sv[c] += o.sv[c], su[c] += o.su[c];
      return *this;
    }
  };
  const Means means = sum_by_blocks<Means>(begin, end, [&](Means& m, std::size_t i) {
    if (motion[i] == Motion::still) return;
    const int c = motion[i] == Motion::up ? 0 : 1;
    m.n[c] += 1;
    m.sv[c] += v[i];
    m.su[c] += u[i];
  });
  cf.up = means.n[0];
  cf.down = means.n[1];
  const double* const sv = means.sv;
  const double* const su = means.su;
  const std::string at = where.empty() ? "" : where + ": ";
  if (cf.up == 0 && cf.down == 0)
    throw DataError(at + "m, c_r and c_l cannot be identified: the output never moves (no sample's |du/dt| exceeds "
                         "the moving threshold; lower the threshold, moving.threshold)");
  if (cf.up == 0)
    throw DataError(at + "c_r cannot be identified: the output never moves up (" + std::to_string(cf.down) +
                    " samples move down, none up)");
  if (cf.down == 0)
    throw DataError(at + "c_l cannot be identified: the output never moves down (" + std::to_string(cf.up) +
                    " samples move up, none down)");
  const double nv[2] = {static_cast<double>(cf.up), static_cast<double>(cf.down)};
  const double mv[2] = {sv[0] / nv[0], sv[1] / nv[1]};
  const double mu[2] = {su[0] / nv[0], su[1] / nv[1]};
  struct Moments {
    double sxx = 0, sxy = 0, scale = 0;
    Moments& operator+=(const Moments& o) {
      sxx += o.sxx, sxy += o.sxy, scale += o.scale;
      return *this;
    }
  };
  const Moments mo = sum_by_blocks<Moments>(begin, end, [&](Moments& m, std::size_t i) {
    if (motion[i] == Motion::still) return;
    const int c = motion[i] == Motion::up ? 0 : 1;
    const double vi = v[i];
    const double dv = vi - mv[c];
    m.sxx += dv * dv;
    m.sxy += dv * (u[i] - mu[c]);
    m.scale += vi * vi;
  });
  const double sxx = mo.sxx, sxy = mo.sxy, scale = mo.scale;
  if (!(sxx > 1e-20 * scale) || !(sxx > 0.0))
    throw DataError(at + "m cannot be identified: the input does not vary while the output moves");
  const double m = sxy / sxx;
  std::copy(mv, mv + 2, cf.mean_v);
  std::copy(mu, mu + 2, cf.mean_u);
  cf.theta[0] = m;
  cf.theta[1] = mu[0] - m * mv[0];
  cf.theta[2] = mu[1] - m * mv[1];
  return cf;
}

/// `p` (m > 0 already) if c_l <= c_r, else a DataError saying it is not a backlash.
BacklashParams checked_params(const BacklashParams& p, const std::string& where) {
  if (!(p.c_l <= p.c_r))
    throw DataError((where.empty() ? "" : where + ": ") + "the fitted offsets have c_l = " + fmt(p.c_l) + " > c_r = " +
                    fmt(p.c_r) + ": not a backlash (check the columns, or the moving threshold)");
  return p;
}

BacklashParams params_from_theta(const double* th, const std::string& where) {
  const std::string at = where.empty() ? "" : where + ": ";
  if (!(th[0] > 0.0) || !std::isfinite(th[0]))
    throw DataError(at + "the fitted slope m = " + fmt(th[0]) +
                    " is not positive: the output does not follow the input (check the input and output columns)");
  return checked_params(BacklashParams{th[0], -th[1] / th[0], -th[2] / th[0]}, where);
}

/// The regression on data centred and scaled (see solve_regression): `rp`'s samples
/// [begin, end) of motion, read through v and u (rp.v and rp.u are not used).
RegressionFit solve_scaled(const RegressionProblem& rp, ScaledSeries v, ScaledSeries u);

}  // namespace

// Scaled and centred internally: v' = (v - cv) / sv, u' = (u - cu) / su, so that the fit,
// its cost and its covariance do not depend on the units or offsets of the log (the
// normal equations of raw data at 1e6 or offset by 3600 lose most of their digits).
// In scaled terms theta' = T^-1 (theta - o) with m = g m', g = su / sv, and
// a = su a' + cu - cv m, i.e. theta = T theta' + o, T = [[g,0,0],[-cv g,su,0],[-cv g,0,su]].
// Everything is computed in an order that cannot overflow while the data can be
// represented (data at 1e300: su^2 cannot), so c = sv c' + cv - cu / m rather than -a / m.
RegressionFit solve_regression(const RegressionProblem& rp) {
  const std::size_t n = rp.end - rp.begin;
  const std::span<const Motion> moving = rp.motion.subspan(rp.begin, n);
  Scaling sv, su;
  tbb::parallel_invoke([&] { sv = scaling_of(rp.v.subspan(rp.begin, n), moving); },
                       [&] { su = scaling_of(rp.u.subspan(rp.begin, n), moving); });
  const ScaledSeries v{rp.v.data() + rp.begin, sv}, u{rp.u.data() + rp.begin, su};
  const double g = su.scale / sv.scale;
  RegressionProblem scaled = rp;
  scaled.v = {};
  scaled.u = {};
  scaled.motion = moving;
  scaled.begin = 0;
  scaled.end = n;
  if (scaled.options.loss.kind != RobustLoss::Kind::none) scaled.options.loss.scale /= su.scale;
  const ScaledLog scaled_log{sv, su};
  if (rp.start) scaled.start = scaled_log.theta_to_scaled(*rp.start);
  RegressionFit fit = solve_scaled(scaled, v, u);
  const std::array<double, 3> ths = fit.theta;  // theta'
  const double m = g * ths[0];
  fit.theta = {m, su.scale * ths[1] + su.centre - sv.centre * m, su.scale * ths[2] + su.centre - sv.centre * m};
  if (!(m > 0.0) || !std::isfinite(m))
    fit.params = params_from_theta(fit.theta.data(), rp.where);  // names the problem
  else
    fit.params = checked_params(scaled_log.from_scaled(params_of_theta(ths.data())), rp.where);
  const double cost_unit = su.scale * su.scale;  // costs are sums of squared output errors
  fit.solver.initial_cost *= cost_unit;
  fit.solver.final_cost *= cost_unit;
  if (fit.has_errors || std::isfinite(fit.covariance_trace)) {
    const Eigen::Matrix3d& Cs = fit.theta_covariance;  // of theta'
    // (m, c_r, c_l) by theta': the delta method of c' = -a' / m', then back from scaled.
    fit.errors = errors_through(scaled_log.jacobian(params_of_theta(ths.data())) * params_by_theta(ths.data()), Cs);
    fit.has_errors = std::isfinite(fit.errors.m) && std::isfinite(fit.errors.c_r) && std::isfinite(fit.errors.c_l);
    Eigen::Matrix3d T;
    T << g, 0.0, 0.0, -sv.centre * g, su.scale, 0.0, -sv.centre * g, 0.0, su.scale;
    fit.theta_covariance = T * Cs * T.transpose();  // infinite when su^2 is
    fit.covariance_trace = fit.theta_covariance.trace();
  }
  return fit;
}

namespace {

RegressionFit solve_scaled(const RegressionProblem& rp, ScaledSeries v, ScaledSeries u) {
  const std::span<const Motion> motion = rp.motion;
  const std::size_t begin = rp.begin, end = rp.end;
  const BatchOptions& options = rp.options;
  const std::string& where = rp.where;
  const double* start = rp.start ? rp.start->data() : nullptr;
  RegressionFit res;

  auto loss = make_loss(options.loss);
  // The chunks: fixed spans of kChunk samples (their moving samples the block's
  // residuals), counted in parallel; those without a moving sample are left out.
  constexpr std::size_t kChunk = 16384;
  struct ChunkRange {
    std::size_t i, j;
    int count;
  };
  const std::size_t spans = (end - begin + kChunk - 1) / kChunk;
  std::vector<ChunkRange> all(spans);
  tbb::parallel_for(std::size_t{0}, spans, [&](std::size_t c) {
    ChunkRange& r = all[c];
    r.i = begin + c * kChunk;
    r.j = std::min(end, r.i + kChunk);
    r.count = 0;
    for (std::size_t k = r.i; k < r.j; ++k) r.count += motion[k] != Motion::still;
  });
  std::vector<ChunkRange> ranges;
  for (const ChunkRange& r : all)
    if (r.count > 0) ranges.push_back(r);
  // Without a loss each chunk is its sums (CompressedChunk). The closed form and every
  // chunk's sums are independent passes, each summed in its own order: computed side by
  // side, the same numbers as one after the other.
  struct ChunkSums {
    Eigen::Matrix3d M;
    Eigen::Vector3d b;
    double uu = 0.0;
  };
  std::vector<ChunkSums> sums(loss ? 0 : ranges.size());
  ClosedForm cf;
  tbb::parallel_invoke([&] { cf = closed_form(v, u, motion, begin, end, where); },
                       [&] {
                         tbb::parallel_for(std::size_t{0}, sums.size(), [&](std::size_t c) {
                           double uu = 0.0, mvv = 0.0, mvu = 0.0;
                           double n_up = 0.0, n_dn = 0.0, v_up = 0.0, v_dn = 0.0, u_up = 0.0, u_dn = 0.0;
                           for (std::size_t k = ranges[c].i; k < ranges[c].j; ++k) {
                             if (motion[k] == Motion::still) continue;
                             const double vk = v[k], uk = u[k];
                             mvv += vk * vk;
                             mvu += vk * uk;
                             uu += uk * uk;
                             if (motion[k] == Motion::up) {
                               n_up += 1.0;
                               v_up += vk;
                               u_up += uk;
                             } else {
                               n_dn += 1.0;
                               v_dn += vk;
                               u_dn += uk;
                             }
                           }
                           sums[c].M << mvv, v_up, v_dn, v_up, n_up, 0.0, v_dn, 0.0, n_dn;
                           sums[c].b << mvu, u_up, u_dn;
                           sums[c].uu = uu;
                         });
                       });
  res.up = cf.up;
  res.down = cf.down;
  // Ceres starts from `start` (the previous window) or from the constant-gain line through
  // the moving samples, not from the closed form: the closed form stays an independent
  // check, and the robust losses need real iterations anyway.
  double th[3];
  if (start) {
    std::copy(start, start + 3, th);
  } else {
    const double mean_v = 0.5 * (cf.mean_v[0] + cf.mean_v[1]), mean_u = 0.5 * (cf.mean_u[0] + cf.mean_u[1]);
    th[0] = cf.theta[0];
    th[1] = th[2] = mean_u - cf.theta[0] * mean_v;
  }

  std::vector<RegressionChunk*> chunks;
  Eigen::Matrix3d M_linear = Eigen::Matrix3d::Zero();
  double constant = 0.0;
  std::size_t residual_count = 0;
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  for (std::size_t c = 0; c < ranges.size(); ++c) {  // in order: the problem is the same
    residual_count += static_cast<std::size_t>(ranges[c].count);
    if (loss) {
      auto* chunk = new RegressionChunk(v, u, motion.data(), ranges[c].i, ranges[c].j, ranges[c].count, loss.get());
      chunks.push_back(chunk);
      problem.AddResidualBlock(chunk, nullptr, th);
    } else {
      M_linear += sums[c].M;
      auto* chunk = new CompressedChunk(sums[c].M, sums[c].b, sums[c].uu);
      constant += chunk->constant();
      problem.AddResidualBlock(chunk, nullptr, th);
    }
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(options.max_iterations), &problem, &summary);
  if (!loss) {
    summary.initial_cost += 0.5 * constant;
    summary.final_cost += 0.5 * constant;
  }
  res.solver = report_of(summary);
  res.solver.residuals = residual_count;
  if (!summary.IsSolutionUsable())
    throw SolverError((where.empty() ? "" : where + ": ") + "Ceres found no usable solution: " + summary.message);
  // (m > 0 and c_l <= c_r are checked by the caller on the unscaled parameters.)
  std::copy(th, th + 3, res.theta.begin());

  res.has_errors = false;
  res.covariance_trace = std::nan("");
  if (!options.standard_errors) return res;
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  double cost = 0.0;
  if (loss) {
    for (const auto* c : chunks) c->accumulate(th, M, cost);
  } else {
    M = M_linear;
    cost = summary.final_cost;
  }
  Eigen::Matrix3d C;
  const double dof = static_cast<double>(cf.up + cf.down) - 3.0;
  if (dof <= 0.0 || !covariance_from_information(M, C)) return res;
  C *= 2.0 * cost / dof;  // Ceres' covariance is (J^T J)^-1; scale by the residual variance
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> c_row = C;
  res.errors = param_errors_from_theta_covariance(th, c_row.data());
  res.has_errors = std::isfinite(res.errors.m) && std::isfinite(res.errors.c_r) && std::isfinite(res.errors.c_l);
  res.covariance_trace = C.trace();
  res.theta_covariance = C;
  return res;
}

}  // namespace

}  // namespace detail

using namespace detail;

ParamErrors param_errors_from_theta_covariance(const double theta[3], const double covariance[9]) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> C(covariance);
  const double m = theta[0];
  // Delta method: c = -a / m, so dc = (a / m^2) dm - (1 / m) da.
  const Eigen::Vector3d gr(theta[1] / (m * m), -1.0 / m, 0.0);
  const Eigen::Vector3d gl(theta[2] / (m * m), 0.0, -1.0 / m);
  return ParamErrors{std::sqrt(C(0, 0)), std::sqrt(gr.dot(C * gr)), std::sqrt(gl.dot(C * gl))};
}

FitQuality evaluate_fit(std::span<const double> v, std::span<const double> u, std::span<const Motion> motion,
                        const BacklashParams& params) {
  FitQuality f;
  const std::size_t n = v.size();
  if (n == 0) return f;
  // Sums of squares in units of the data's own half ranges, so that data at 1e300 gives
  // finite rms values and a line (squares of 1e300 overflow), the same at every scale.
  Scaling sv, su;
  tbb::parallel_invoke([&] { sv = scaling_of(v); }, [&] { su = scaling_of(u); });
  // Every sum by fixed blocks in parallel, the blocks' sums added in block order: the same
  // numbers whatever the thread count.
  //
  // The simulation is a recursion, yet a block's outputs follow from the block alone
  // once they no longer depend on the output before it. B is monotone in its state (a
  // clamp), so every trajectory lies between the ones started at -inf and +inf; where
  // those two meet (bit for bit), every start gives that output, and from there the block
  // is simulated on its own. Only the samples before the meeting are simulated afterwards,
  // in order, from the previous block's last output (a whole block, where they never meet).
  constexpr std::size_t kBlock = kSumBlock;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  struct Part {
    std::size_t met = 0;  // the first sample whose output no longer depends on the start
    double last = 0.0;    // the block's last output, where met < the block's end
    double sim_after = 0.0, reg = 0.0, sum_v = 0.0, sum_u = 0.0;
    std::size_t nreg = 0;
  };
  std::vector<Part> parts(blocks);
  const double inf = std::numeric_limits<double>::infinity();
  auto square_error = [&](double y, std::size_t k) {
    const double e = su.in_scale(y - u[k]);
    return e * e;
  };
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t blk) {
    const std::size_t b0 = blk * kBlock, b1 = std::min(n, b0 + kBlock);
    Part& p = parts[blk];
    for (std::size_t k = b0; k < b1; ++k) {
      p.sum_v += sv.to(v[k]);
      p.sum_u += su.to(u[k]);
      if (k < motion.size() && motion[k] != Motion::still) {
        const double c = motion[k] == Motion::up ? params.c_r : params.c_l;
        const double r = su.in_scale(params.m * (v[k] - c) - u[k]);
        p.reg += r * r;
        ++p.nreg;
      }
    }
    std::size_t k = b0;
    Backlash b(params, u[0]);  // the first block starts from u[0], as the log does
    if (blk > 0) {
      Backlash low(params, -inf), high(params, inf);
      while (k < b1 && low.step(v[k]) != high.step(v[k])) ++k;
      if (k == b1) {
        p.met = b1;
        return;
      }
      p.sim_after = square_error(low.output(), k);
      b = Backlash(params, low.output());
      ++k;
    }
    p.met = blk > 0 ? k - 1 : b0;
    for (; k < b1; ++k) p.sim_after += square_error(b.step(v[k]), k);
    p.last = b.output();
  });
  double sim = 0.0, reg = 0.0, mv = 0.0, mu = 0.0;
  std::size_t nreg = 0;
  double y = u[0];  // the output before the block
  for (std::size_t blk = 0; blk < blocks; ++blk) {
    const std::size_t b0 = blk * kBlock, b1 = std::min(n, b0 + kBlock);
    const Part& p = parts[blk];
    Backlash b(params, y);
    double before = 0.0;
    for (std::size_t k = b0; k < p.met; ++k) before += square_error(b.step(v[k]), k);
    sim += before + p.sim_after;
    y = p.met < b1 ? p.last : b.output();
    reg += p.reg;
    nreg += p.nreg;
    mv += p.sum_v;
    mu += p.sum_u;
  }
  mv /= static_cast<double>(n);  // means of the scaled data
  mu /= static_cast<double>(n);
  struct Moments {
    double sxx = 0.0, sxy = 0.0, syy = 0.0;
    Moments& operator+=(const Moments& o) {
      sxx += o.sxx, sxy += o.sxy, syy += o.syy;
      return *this;
    }
  };
  const Moments mo = sum_by_blocks<Moments>(0, n, [&](Moments& m, std::size_t k) {
    const double dv = sv.to(v[k]) - mv, du = su.to(u[k]) - mu;
    m.sxx += dv * dv;
    m.sxy += dv * du;
    m.syy += du * du;
  });
  const double sxx = mo.sxx, sxy = mo.sxy, syy = mo.syy;
  const double gain = sxx > 0.0 ? sxy / sxx : 0.0;  // of the scaled data
  f.linear_gain = gain * su.scale / sv.scale;
  // u = su (mu + gain (v' - mv)) + cu with v' = (v - cv) / sv.
  f.linear_offset = su.scale * (mu - gain * mv) + su.centre - f.linear_gain * sv.centre;
  const double lin = std::max(0.0, syy - gain * sxy);  // residual sum of squares of the line
  f.rms_linear = su.scale * std::sqrt(lin / static_cast<double>(n));
  f.rms_simulation = su.scale * std::sqrt(sim / static_cast<double>(n));
  f.rms_regression = nreg ? su.scale * std::sqrt(reg / static_cast<double>(nreg)) : 0.0;
  return f;
}

IdentificationResult fit_regression(std::span<const double> v, std::span<const double> u,
                                    std::span<const Motion> motion, const BatchOptions& options) {
  options.validate();
  if (v.size() != u.size() || v.size() != motion.size())
    throw DataError("identification: input, output and motion differ in length");
  IdentificationResult res;
  res.method = "batch";
  res.samples = v.size();
  const auto t0 = Clock::now();
  RegressionProblem problem{v, u, motion, 0, v.size(), options, std::nullopt, ""};
  const RegressionFit fit = solve_regression(problem);
  res.params = fit.params;
  res.has_errors = fit.has_errors;
  res.errors = fit.errors;
  res.moving_up = fit.up;
  res.moving_down = fit.down;
  accumulate(res.solver, fit.solver);
  res.solver.time_s = seconds_since(t0);
  res.fit = evaluate_fit(v, u, motion, res.params);
  return res;
}

IdentificationResult identify_batch(std::span<const double> t, std::span<const double> v,
                                    std::span<const double> u, const BatchOptions& options) {
  options.validate();
  check_lengths(t, v, u);
  return detail::identify_batch_checked(t, v, u, options);
}

IdentificationResult detail::identify_batch_checked(std::span<const double> t, std::span<const double> v,
                                                    std::span<const double> u, const BatchOptions& options) {
  options.validate();
  // check_lengths' rules cover the moving detection's (t and u finite, t increasing).
  const MovingDetection d = detect_moving_checked(t, u, options.moving, MovingRates::drop);
  IdentificationResult res = fit_regression(v, u, d.motion, options);
  copy_moving(d, res);
  return res;
}

}  // namespace cablelash
