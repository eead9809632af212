#include "cablelash/identify/identify.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <memory>
#include <sstream>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "cablelash/io/csv_writer.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/core/version.hpp"

namespace cablelash {

// ---------------------------------------------------------------- options

RobustLoss RobustLoss::parse(const std::string& spec) {
  RobustLoss l;
  if (spec.empty() || spec == "none") return l;
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (kind == "huber") l.kind = Kind::huber;
  else if (kind == "cauchy") l.kind = Kind::cauchy;
  else throw FieldError(Problem{"loss", "\"" + spec + "\"", "must be none, huber:DELTA or cauchy:DELTA"});
  if (colon == std::string::npos)
    throw FieldError(Problem{"loss", "\"" + spec + "\"", "needs the scale, e.g. " + kind + ":0.5 (in output units)"});
  const std::string num = spec.substr(colon + 1);
  const char* b = num.data();
  const char* e = b + num.size();
  auto r = std::from_chars(b, e, l.scale);
  if (r.ec != std::errc() || r.ptr != e)
    throw FieldError(Problem{"loss", "\"" + spec + "\"", "needs a number after the colon"});
  l.validate();
  return l;
}

std::string RobustLoss::describe() const {
  switch (kind) {
    case Kind::huber: return "huber:" + format_number(scale);
    case Kind::cauchy: return "cauchy:" + format_number(scale);
    case Kind::none: break;
  }
  return "none";
}

CheckResult RobustLoss::check() const {
  if (kind != Kind::none && !(std::isfinite(scale) && scale > 0.0))
    return number_problem("loss", scale, "scale must be > 0");
  return std::nullopt;
}

CheckResult BatchOptions::check() const {
  if (auto p = moving.check()) return p;
  if (auto p = loss.check()) return p;
  if (max_iterations < 1) return Problem{"max_iterations", std::to_string(max_iterations), "must be >= 1"};
  return std::nullopt;
}

CheckResult OutputErrorOptions::check() const {
  if (auto p = batch.check()) return p;
  if (max_iterations < 1) return Problem{"max_iterations", std::to_string(max_iterations), "must be >= 1"};
  return std::nullopt;
}

CheckResult WindowedOptions::check() const {
  if (auto p = batch.check()) return p;
  if (!(std::isfinite(window_s) && window_s > 0.0)) return number_problem("window_s", window_s, "must be > 0");
  if (!(std::isfinite(step_s) && step_s >= 0.0))
    return number_problem("step_s", step_s, "must be >= 0 (0 = window / 10)");
  return std::nullopt;
}

void RobustLoss::validate() const { throw_if(check()); }
void BatchOptions::validate() const { throw_if(check()); }
void OutputErrorOptions::validate() const { throw_if(check()); }
void WindowedOptions::validate() const { throw_if(check()); }

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void check_lengths(const std::vector<double>& t, const std::vector<double>& v, const std::vector<double>& u) {
  require_series("identification", t, {{"input", v}, {"output", u}}, {.min_samples = 0, .finite = true});
}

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
  RegressionChunk(const double* v, const double* u, const Motion* motion, std::size_t begin, std::size_t end,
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
      double e = th[0] * v_[i] + (up ? th[1] : th[2]) - u_[i];
      const double g = loss_.apply(e);
      f(e, Eigen::Vector3d(g * v_[i], up ? g : 0.0, up ? 0.0 : g));
    }
  }

  const double* v_;
  const double* u_;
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

/// The square-root-information form of a least-squares problem around its solution:
/// residuals R (x - x0) with R^T R = J^T J. Its covariance, as Ceres computes it, is
/// that of the full problem, at O(1) memory whatever the number of samples.
class SqrtInformation final : public ceres::SizedCostFunction<3, 3> {
 public:
  explicit SqrtInformation(const Eigen::Matrix3d& R) : R_(R) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    Eigen::Map<const Eigen::Vector3d> x(parameters[0]);
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = R_ * x;
    if (jacobians && jacobians[0]) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> J(jacobians[0]);
      J = R_;
    }
    return true;
  }

 private:
  Eigen::Matrix3d R_;
};

/// Ceres' covariance of x given J^T J = M (unscaled), or false if M is singular.
bool ceres_covariance(const Eigen::Matrix3d& M, Eigen::Matrix3d& C) {
  Eigen::LLT<Eigen::Matrix3d> llt(M);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix3d R = llt.matrixU();
  double x[3] = {0.0, 0.0, 0.0};
  ceres::Problem problem;
  problem.AddResidualBlock(new SqrtInformation(R), nullptr, x);
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.num_threads = 1;
  ceres::Covariance covariance(co);
  std::vector<std::pair<const double*, const double*>> blocks{{x, x}};
  if (!covariance.Compute(blocks, &problem)) return false;
  double out[9];
  if (!covariance.GetCovarianceBlock(x, x, out)) return false;
  C = Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(out);
  return C.allFinite();
}

ceres::Solver::Options solver_options(int max_iterations) {
  ceres::Solver::Options o;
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

void add_summary(SolverReport& rep, const ceres::Solver::Summary& s) {
  rep.solver = "ceres";
  rep.termination = ceres::TerminationTypeToString(s.termination_type);
  rep.message = s.message;
  rep.usable = rep.usable && s.IsSolutionUsable();
  rep.iterations += static_cast<int>(s.iterations.size()) - 1;
  if (rep.solves == 0) rep.initial_cost = s.initial_cost;
  rep.final_cost = s.final_cost;
  rep.residuals = static_cast<std::size_t>(s.num_residuals);
  ++rep.solves;
}

std::string fmt(double x) { return std::isfinite(x) ? format_number(x) : "nan"; }

/// The moving samples of [begin, end) and the closed-form least squares of eq. (7) on
/// them (within-class centring: well conditioned whatever the offset of v).
struct ClosedForm {
  std::size_t up = 0, down = 0;
  double theta[3] = {0.0, 0.0, 0.0};
  double mean_v[2] = {0.0, 0.0}, mean_u[2] = {0.0, 0.0};  // per direction (up, down)
};

ClosedForm closed_form(const std::vector<double>& v, const std::vector<double>& u, const std::vector<Motion>& motion,
                       std::size_t begin, std::size_t end, const std::string& where) {
  ClosedForm cf;
  double sv[2] = {0, 0}, su[2] = {0, 0};
  for (std::size_t i = begin; i < end; ++i) {
    if (motion[i] == Motion::still) continue;
    const int c = motion[i] == Motion::up ? 0 : 1;
    (c == 0 ? cf.up : cf.down) += 1;
    sv[c] += v[i];
    su[c] += u[i];
  }
  const std::string at = where.empty() ? "" : where + ": ";
  if (cf.up == 0 && cf.down == 0)
    throw DataError(at + "m, c_r and c_l cannot be identified: the output never moves (no sample's |du/dt| exceeds "
                         "the moving threshold; lower moving.threshold)");
  if (cf.up == 0)
    throw DataError(at + "c_r cannot be identified: the output never moves up (" + std::to_string(cf.down) +
                    " samples move down, none up)");
  if (cf.down == 0)
    throw DataError(at + "c_l cannot be identified: the output never moves down (" + std::to_string(cf.up) +
                    " samples move up, none down)");
  const double nv[2] = {static_cast<double>(cf.up), static_cast<double>(cf.down)};
  const double mv[2] = {sv[0] / nv[0], sv[1] / nv[1]};
  const double mu[2] = {su[0] / nv[0], su[1] / nv[1]};
  double sxx = 0, sxy = 0, scale = 0;
  for (std::size_t i = begin; i < end; ++i) {
    if (motion[i] == Motion::still) continue;
    const int c = motion[i] == Motion::up ? 0 : 1;
    const double dv = v[i] - mv[c];
    sxx += dv * dv;
    sxy += dv * (u[i] - mu[c]);
    scale += v[i] * v[i];
  }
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

BacklashParams params_from_theta(const double* th, const std::string& where) {
  const std::string at = where.empty() ? "" : where + ": ";
  if (!(th[0] > 0.0) || !std::isfinite(th[0]))
    throw DataError(at + "the fitted slope m = " + fmt(th[0]) +
                    " is not positive: the output does not follow the input (check the input and output columns)");
  BacklashParams p{th[0], -th[1] / th[0], -th[2] / th[0]};
  if (!(p.c_l <= p.c_r))
    throw DataError(at + "the fitted offsets have c_l = " + fmt(p.c_l) + " > c_r = " + fmt(p.c_r) +
                    ": not a backlash (check the columns, or the moving threshold)");
  return p;
}

/// The regression of eq. (7) over samples [begin, end), solved with Ceres from `start`
/// (closed form if null). Fills params, errors, counts and the solver report; returns
/// the covariance trace of theta (NaN if not computed).
double solve_regression(const std::vector<double>& v, const std::vector<double>& u, const std::vector<Motion>& motion,
                        std::size_t begin, std::size_t end, const BatchOptions& options, const double* start,
                        IdentificationResult& res, double* theta_out, const std::string& where) {
  const ClosedForm cf = closed_form(v, u, motion, begin, end, where);
  res.moving_up = cf.up;
  res.moving_down = cf.down;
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

  auto loss = make_loss(options.loss);
  constexpr std::size_t kChunk = 8192;  // moving samples per residual block
  std::vector<RegressionChunk*> chunks;
  Eigen::Matrix3d M_linear = Eigen::Matrix3d::Zero();
  double constant = 0.0;
  std::size_t residual_count = 0;
  ceres::Problem::Options po;
  ceres::Problem problem(po);
  std::size_t i = begin;
  while (i < end) {
    std::size_t j = i;
    int count = 0;
    while (j < end && static_cast<std::size_t>(count) < kChunk) {
      count += motion[j] != Motion::still;
      ++j;
    }
    if (count > 0) {
      residual_count += static_cast<std::size_t>(count);
      if (loss) {
        auto* c = new RegressionChunk(v.data(), u.data(), motion.data(), i, j, count, loss.get());
        chunks.push_back(c);
        problem.AddResidualBlock(c, nullptr, th);
      } else {
        Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        double uu = 0.0, mvv = 0.0, mv = 0.0, mvu = 0.0;
        double n_up = 0.0, n_dn = 0.0, v_up = 0.0, v_dn = 0.0, u_up = 0.0, u_dn = 0.0;
        for (std::size_t k = i; k < j; ++k) {
          if (motion[k] == Motion::still) continue;
          const double vk = v[k], uk = u[k];
          mvv += vk * vk;
          mvu += vk * uk;
          uu += uk * uk;
          mv += vk;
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
        (void)mv;
        M << mvv, v_up, v_dn, v_up, n_up, 0.0, v_dn, 0.0, n_dn;
        b << mvu, u_up, u_dn;
        M_linear += M;
        auto* c = new CompressedChunk(M, b, uu);
        constant += c->constant();
        problem.AddResidualBlock(c, nullptr, th);
      }
    }
    i = j;
  }
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options(options.max_iterations), &problem, &summary);
  if (!loss) {
    summary.initial_cost += 0.5 * constant;
    summary.final_cost += 0.5 * constant;
  }
  add_summary(res.solver, summary);
  res.solver.residuals = residual_count;
  if (!summary.IsSolutionUsable())
    throw SolverError((where.empty() ? "" : where + ": ") + "Ceres found no usable solution: " + summary.message);
  res.params = params_from_theta(th, where);
  if (theta_out) std::copy(th, th + 3, theta_out);

  res.has_errors = false;
  if (!options.standard_errors) return std::nan("");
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
  if (dof <= 0.0 || !ceres_covariance(M, C)) return std::nan("");
  C *= 2.0 * cost / dof;  // Ceres' covariance is (J^T J)^-1; scale by the residual variance
  const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> c_row = C;
  res.errors = param_errors_from_theta_covariance(th, c_row.data());
  res.has_errors = std::isfinite(res.errors.m) && std::isfinite(res.errors.c_r) && std::isfinite(res.errors.c_l);
  return C.trace();
}

void copy_moving(const MovingDetection& d, IdentificationResult& r) {
  r.window_s = d.window_s;
  r.threshold = d.threshold;
  r.auto_threshold = d.auto_threshold;
  r.quantization = d.quantization;
  r.noise_sigma = d.noise_sigma;
}

/// B simulated over the whole input, and its sensitivities to (m, c_r, c_l): the
/// output-error residuals. The recursion x_k = clamp(x_{k-1}, m(v_k - c_r), m(v_k - c_l))
/// carries dx/dtheta forward: unchanged while x is inside the band, the derivative of
/// the side that holds it otherwise.
class OutputErrorCost final : public ceres::CostFunction {
 public:
  OutputErrorCost(const std::vector<double>& v, const std::vector<double>& u) : v_(v), u_(u) {
    set_num_residuals(static_cast<int>(v.size()));
    mutable_parameter_block_sizes()->push_back(3);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double m = parameters[0][0], cr = parameters[0][1], cl = parameters[0][2];
    if (!(m > 0.0) || !(cl <= cr)) return false;  // outside the model: Ceres shortens the step
    double* J = jacobians && jacobians[0] ? jacobians[0] : nullptr;
    double x = u_[0];
    double dx[3] = {0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < v_.size(); ++k) {
      const double lower = m * (v_[k] - cr), upper = m * (v_[k] - cl);
      if (x < lower) {
        x = lower;
        dx[0] = v_[k] - cr;
        dx[1] = -m;
        dx[2] = 0.0;
      } else if (x > upper) {
        x = upper;
        dx[0] = v_[k] - cl;
        dx[1] = 0.0;
        dx[2] = -m;
      }
      residuals[k] = x - u_[k];
      if (J) std::copy(dx, dx + 3, J + 3 * k);
    }
    return true;
  }

  Eigen::Matrix3d normal_matrix(const double* th) const {
    std::vector<double> r(v_.size()), J(3 * v_.size());
    double* jac[1] = {J.data()};
    const double* par[1] = {th};
    Evaluate(par, r.data(), jac);
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (std::size_t k = 0; k < v_.size(); ++k) {
      const Eigen::Vector3d j(J[3 * k], J[3 * k + 1], J[3 * k + 2]);
      M.noalias() += j * j.transpose();
    }
    return M;
  }

 private:
  const std::vector<double>& v_;
  const std::vector<double>& u_;
};

}  // namespace

// ---------------------------------------------------------------- public functions

ParamErrors param_errors_from_theta_covariance(const double theta[3], const double covariance[9]) {
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> C(covariance);
  const double m = theta[0];
  // Delta method: c = -a / m, so dc = (a / m^2) dm - (1 / m) da.
  const Eigen::Vector3d gr(theta[1] / (m * m), -1.0 / m, 0.0);
  const Eigen::Vector3d gl(theta[2] / (m * m), 0.0, -1.0 / m);
  return ParamErrors{std::sqrt(C(0, 0)), std::sqrt(gr.dot(C * gr)), std::sqrt(gl.dot(C * gl))};
}

FitQuality evaluate_fit(const std::vector<double>& v, const std::vector<double>& u, const std::vector<Motion>& motion,
                        const BacklashParams& params) {
  FitQuality f;
  const std::size_t n = v.size();
  if (n == 0) return f;
  double sim = 0.0, reg = 0.0;
  std::size_t nreg = 0;
  Backlash b(params, u[0]);
  double sv = 0, su = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double e = b.step(v[k]) - u[k];
    sim += e * e;
    if (k < motion.size() && motion[k] != Motion::still) {
      const double c = motion[k] == Motion::up ? params.c_r : params.c_l;
      const double r = params.m * (v[k] - c) - u[k];
      reg += r * r;
      ++nreg;
    }
    sv += v[k];
    su += u[k];
  }
  const double mv = sv / static_cast<double>(n), mu = su / static_cast<double>(n);
  double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double dv = v[k] - mv, du = u[k] - mu;
    sxx += dv * dv;
    sxy += dv * du;
    syy += du * du;
  }
  f.linear_gain = sxx > 0.0 ? sxy / sxx : 0.0;
  f.linear_offset = mu - f.linear_gain * mv;
  const double lin = std::max(0.0, syy - f.linear_gain * sxy);  // residual sum of squares of the line
  f.rms_linear = std::sqrt(lin / static_cast<double>(n));
  f.rms_simulation = std::sqrt(sim / static_cast<double>(n));
  f.rms_regression = nreg ? std::sqrt(reg / static_cast<double>(nreg)) : 0.0;
  return f;
}

IdentificationResult fit_regression(const std::vector<double>& v, const std::vector<double>& u,
                                    const std::vector<Motion>& motion, const BatchOptions& options) {
  options.validate();
  if (v.size() != u.size() || v.size() != motion.size())
    throw DataError("identification: input, output and motion differ in length");
  IdentificationResult res;
  res.method = "batch";
  res.samples = v.size();
  const auto t0 = Clock::now();
  solve_regression(v, u, motion, 0, v.size(), options, nullptr, res, nullptr, "");
  res.solver.time_s = seconds_since(t0);
  res.fit = evaluate_fit(v, u, motion, res.params);
  return res;
}

IdentificationResult identify_batch(const std::vector<double>& t, const std::vector<double>& v,
                                    const std::vector<double>& u, const BatchOptions& options) {
  options.validate();
  check_lengths(t, v, u);
  const MovingDetection d = detect_moving(t, u, options.moving);
  IdentificationResult res = fit_regression(v, u, d.motion, options);
  copy_moving(d, res);
  return res;
}

IdentificationResult identify_output_error(const std::vector<double>& t, const std::vector<double>& v,
                                           const std::vector<double>& u, const OutputErrorOptions& options) {
  options.validate();
  IdentificationResult res = identify_batch(t, v, u, options.batch);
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
  add_summary(res.solver, summary);
  if (!summary.IsSolutionUsable()) throw SolverError("output error: Ceres found no usable solution: " + summary.message);
  res.params = BacklashParams{th[0], th[1], th[2]};
  res.params.validate("output error");
  // Standard errors from the Gauss-Newton information of the simulation residuals.
  res.has_errors = false;
  Eigen::Matrix3d C;
  const double dof = static_cast<double>(v.size()) - 3.0;
  if (dof > 0.0 && ceres_covariance(cost->normal_matrix(th), C)) {
    C *= 2.0 * summary.final_cost / dof;
    res.errors = ParamErrors{std::sqrt(C(0, 0)), std::sqrt(C(1, 1)), std::sqrt(C(2, 2))};
    res.has_errors = C.allFinite() && C.diagonal().minCoeff() >= 0.0;
  }
  // Moving counts stay those of the batch start; the fit covers every sample.
  const MovingDetection d = detect_moving(t, u, options.batch.moving);
  res.fit = evaluate_fit(v, u, d.motion, res.params);
  res.solver.time_s = seconds_since(t0);
  return res;
}

IdentificationResult identify_windowed(const std::vector<double>& t, const std::vector<double>& v,
                                       const std::vector<double>& u, const WindowedOptions& options) {
  options.validate();
  check_lengths(t, v, u);
  const MovingDetection d = detect_moving(t, u, options.batch.moving);
  IdentificationResult res;
  res.method = "windowed";
  res.samples = t.size();
  copy_moving(d, res);
  const auto t0 = Clock::now();
  const double step = options.step_s > 0.0 ? options.step_s : options.window_s / 10.0;
  double theta[3];
  bool have = false;
  std::size_t skipped = 0;
  std::string last_reason;
  IdentificationResult win;
  // Window ends from t_0 + window to the last sample, then the last sample itself.
  std::vector<double> ends;
  for (double te = t.front() + options.window_s; te < t.back(); te += step) ends.push_back(te);
  ends.push_back(t.back());
  for (double te : ends) {
    const auto b = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), te - options.window_s) - t.begin());
    const auto e = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), te) - t.begin());
    try {
      double next[3];
      const double tr =
          solve_regression(v, u, d.motion, b, e, options.batch, have ? theta : nullptr, win, next, "");
      std::copy(next, next + 3, theta);
      have = true;
      res.trace.push_back(TracePoint{te, win.params.m, win.params.c_r, win.params.c_l, std::isfinite(tr) ? tr : 0.0});
    } catch (const DataError& err) {
      ++skipped;  // a window without motion both ways: keep the previous estimate
      last_reason = err.what();
    }
  }
  if (!have)
    throw DataError("windowed: no window of " + format_number(options.window_s) +
                    " s can be identified (last reason: " + last_reason + ")");
  res.params = win.params;
  res.errors = win.errors;
  res.has_errors = win.has_errors;
  res.solver = win.solver;
  res.solver.message = std::to_string(res.solver.solves) + " windows solved, " + std::to_string(skipped) +
                       " skipped (not identifiable); last: " + win.solver.message;
  res.moving_up = d.up;
  res.moving_down = d.down;
  res.fit = evaluate_fit(v, u, d.motion, res.params);
  res.solver.time_s = seconds_since(t0);
  return res;
}

// ---------------------------------------------------------------- files and messages

nlohmann::json identification_to_json(const IdentificationResult& r, const IdentifySource& s) {
  ParamsFile pf{r.params, s.input_unit, s.output_unit};
  nlohmann::json doc = params_to_json(pf);
  if (r.has_errors)
    doc["standard_errors"] = {{"m", r.errors.m}, {"c_r", r.errors.c_r}, {"c_l", r.errors.c_l}};
  else
    doc["standard_errors"] = nullptr;
  doc["inputs"] = {{"file", s.file},
                   {"columns", {{"time", s.time_column}, {"input", s.input_column}, {"output", s.output_column}}},
                   {"units", {{"time", "s"}, {"input", s.input_unit}, {"output", s.output_unit}}}};
  doc["samples"] = {{"total", r.samples},
                    {"moving_up", r.moving_up},
                    {"moving_down", r.moving_down},
                    {"still", r.samples - std::min(r.samples, r.moving_up + r.moving_down)}};
  doc["moving_detection"] = {{"window_s", r.window_s},
                             {"threshold", r.threshold},
                             {"threshold_unit", s.output_unit + "/s"},
                             {"threshold_source", r.auto_threshold ? "auto" : "given"},
                             {"quantization", r.quantization},
                             {"noise_sigma", r.noise_sigma}};
  doc["fit"] = {{"rms_regression", r.fit.rms_regression},
                {"rms_simulation", r.fit.rms_simulation},
                {"rms_linear", r.fit.rms_linear},
                {"linear", {{"gain", r.fit.linear_gain}, {"offset", r.fit.linear_offset}}},
                {"unit", s.output_unit}};
  doc["method"] = r.method;
  doc["options"] = s.options;
  doc["solver"] = {{"solver", r.solver.solver},
                   {"version", r.solver.solver == "ceres" ? std::string(CERES_VERSION_STRING) : std::string(kVersion)},
                   {"termination", r.solver.termination},
                   {"message", r.solver.message},
                   {"usable", r.solver.usable},
                   {"iterations", r.solver.iterations},
                   {"initial_cost", r.solver.initial_cost},
                   {"final_cost", r.solver.final_cost},
                   {"residuals", r.solver.residuals},
                   {"solves", r.solver.solves},
                   {"covariance_resets", r.solver.covariance_resets},
                   {"time_s", r.solver.time_s}};
  if (!r.trace.empty()) doc["trace_points"] = r.trace.size();
  return doc;
}

std::string format_trace_csv(const std::vector<TracePoint>& trace) {
  std::vector<CsvColumn> cols{{"t", {}}, {"m", {}}, {"c_r", {}}, {"c_l", {}}, {"covariance_trace", {}}};
  for (auto& c : cols) c.values.reserve(trace.size());
  for (const auto& p : trace) {
    cols[0].values.push_back(p.t);
    cols[1].values.push_back(p.m);
    cols[2].values.push_back(p.c_r);
    cols[3].values.push_back(p.c_l);
    cols[4].values.push_back(p.covariance_trace);
  }
  return format_csv(cols, {"cablelash identify trace: t [s], m, c_r, c_l, trace of the covariance of [m, -m c_r, -m c_l]"});
}

void write_trace_csv(const std::string& path, const std::vector<TracePoint>& trace) {
  write_file_atomically(path, format_trace_csv(trace));
}

std::string identification_summary(const IdentificationResult& r, const IdentifySource& s) {
  std::ostringstream o;
  o.precision(6);
  auto pm = [&](double x, double e) {
    std::ostringstream p;
    p.precision(6);
    p << x;
    if (r.has_errors) p << " +- " << std::setprecision(2) << e;
    return p.str();
  };
  o << "identify (" << r.method << "): m = " << pm(r.params.m, r.errors.m) << " " << s.output_unit << "/"
    << s.input_unit << ", c_r = " << pm(r.params.c_r, r.errors.c_r) << " " << s.input_unit
    << ", c_l = " << pm(r.params.c_l, r.errors.c_l) << " " << s.input_unit << "\n";
  o << "  samples: " << r.samples << " (moving up " << r.moving_up << ", down " << r.moving_down
    << "); moving threshold " << r.threshold << " " << s.output_unit << "/s over " << r.window_s << " s\n";
  o << "  fit: rms simulation " << r.fit.rms_simulation << " " << s.output_unit << " vs constant-gain line "
    << r.fit.rms_linear << "; rms regression " << r.fit.rms_regression << "\n";
  o << "  solver: " << r.solver.solver << ", " << r.solver.termination << ", " << r.solver.iterations
    << " iterations, " << r.solver.time_s << " s\n";
  return o.str();
}

}  // namespace cablelash
