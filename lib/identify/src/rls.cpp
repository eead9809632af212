#include "cablelash/identify/rls.hpp"
#include "cablelash/core/cancel.hpp"

#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>

#include "cablelash/io/csv_writer.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/series.hpp"
#include "identify_common.hpp"

namespace cablelash {

using namespace detail;

CheckResult RlsOptions::check() const {
  if (auto p = moving.check()) return p;
  auto bad = [](const char* field, double x, const char* rule) -> CheckResult { return number_problem(field, x, rule); };
  if (!(std::isfinite(forgetting) && forgetting > 0.0 && forgetting <= 1.0))
    return bad("forgetting", forgetting, "must be in (0, 1]");
  if (!(std::isfinite(initial_covariance) && initial_covariance > 0.0))
    return bad("initial_covariance", initial_covariance, "must be > 0");
  // Above this the update P - P phi phi' P / (1 + phi' P phi) cancels every digit.
  if (initial_covariance > 1e12) return bad("initial_covariance", initial_covariance, "must be at most 1e12");
  if (!(std::isfinite(reset_trace_floor) && reset_trace_floor >= 0.0))
    return bad("reset_trace_floor", reset_trace_floor, "must be >= 0 (0 = never)");
  if (reset_trace_floor >= 3.0 * initial_covariance)
    return bad("reset_trace_floor", reset_trace_floor, "must be below trace(P0) = 3 initial_covariance");
  if (!(std::isfinite(reset_period_s) && reset_period_s >= 0.0))
    return bad("reset_period_s", reset_period_s, "must be >= 0 (0 = never)");
  if (!(std::isfinite(trace_ceiling) && trace_ceiling >= 0.0))
    return bad("trace_ceiling", trace_ceiling, "must be >= 0 (0 = trace(P0))");
  if (!(std::isfinite(trace_interval_s) && trace_interval_s >= 0.0))
    return bad("trace_interval_s", trace_interval_s, "must be >= 0");
  if (!(std::isfinite(initial.m) && std::isfinite(initial.c_r) && std::isfinite(initial.c_l)))
    return Problem{"initial", "", "must be finite"};
  return std::nullopt;
}

void RlsOptions::validate() const { throw_if(check()); }

Rls3::Rls3(const double theta0[3], double p0, double lambda, double ceiling)
    : th_{theta0[0], theta0[1], theta0[2]}, p_{p0, 0, 0, p0, 0, p0}, p0_(p0), lambda_(lambda), ceiling_(ceiling) {}

void Rls3::reset() noexcept {
  p_[0] = p_[3] = p_[5] = p0_;
  p_[1] = p_[2] = p_[4] = 0.0;
}

double Rls3::covariance(int i, int j) const noexcept {
  if (i > j) std::swap(i, j);
  static constexpr int kIndex[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
  return p_[kIndex[i][j]];
}

bool Rls3::positive_definite() const noexcept {
  const double a = p_[0], b = p_[1], c = p_[2], d = p_[3], e = p_[4], f = p_[5];
  const double m2 = a * d - b * b;
  const double m3 = a * (d * f - e * e) - b * (b * f - e * c) + c * (b * e - d * c);
  return std::isfinite(m3) && a > 0.0 && m2 > 0.0 && m3 > 0.0;
}

void Rls3::update(const double phi[3], double y) noexcept {
  double* P = p_;
  // g = P phi (P symmetric, upper triangle stored).
  const double g0 = P[0] * phi[0] + P[1] * phi[1] + P[2] * phi[2];
  const double g1 = P[1] * phi[0] + P[3] * phi[1] + P[4] * phi[2];
  const double g2 = P[2] * phi[0] + P[4] * phi[1] + P[5] * phi[2];
  const double den = lambda_ + phi[0] * g0 + phi[1] * g1 + phi[2] * g2;
  const double e = y - (th_[0] * phi[0] + th_[1] * phi[1] + th_[2] * phi[2]);
  const double k = 1.0 / den;
  th_[0] += g0 * k * e;
  th_[1] += g1 * k * e;
  th_[2] += g2 * k * e;
  const double il = 1.0 / lambda_;
  P[0] = (P[0] - g0 * g0 * k) * il;
  P[1] = (P[1] - g0 * g1 * k) * il;
  P[2] = (P[2] - g0 * g2 * k) * il;
  P[3] = (P[3] - g1 * g1 * k) * il;
  P[4] = (P[4] - g1 * g2 * k) * il;
  P[5] = (P[5] - g2 * g2 * k) * il;
  const double tr = P[0] + P[3] + P[5];
  if (tr > ceiling_) {
    const double s = ceiling_ / tr;
    for (double& x : p_) x *= s;
  }
  ++updates_;
  if (!positive_definite()) {
    reset();
    ++resets_;
  }
}

RlsN::RlsN(const std::vector<double>& theta0, double p0, double lambda, double ceiling)
    : th_(Eigen::Map<const Eigen::VectorXd>(theta0.data(), static_cast<Eigen::Index>(theta0.size()))),
      g_(static_cast<Eigen::Index>(theta0.size())), p0_(p0), lambda_(lambda), ceiling_(ceiling) {
  if (theta0.empty()) throw UsageError("rls: the parameter vector is empty");
  if (!(std::isfinite(p0) && p0 > 0.0)) throw UsageError("rls: initial_covariance: must be > 0, got " + message_number(p0));
  if (!(std::isfinite(lambda) && lambda > 0.0 && lambda <= 1.0))
    throw UsageError("rls: forgetting: must be in (0, 1], got " + message_number(lambda));
  if (!(ceiling > 0.0)) throw UsageError("rls: trace_ceiling: must be > 0, got " + message_number(ceiling));
  reset();
}

void RlsN::reset() noexcept { p_ = Eigen::MatrixXd::Identity(th_.size(), th_.size()) * p0_; }

bool RlsN::positive_definite() const {
  if (!p_.allFinite()) return false;
  // The same Cholesky test every update, on storage kept per thread (a new LLT allocated its
  // n x n matrix on each of the online PI's per-sample updates: bench_adaptive PiRls).
  static thread_local Eigen::LLT<Eigen::MatrixXd> llt;
  llt.compute(p_);
  return llt.info() == Eigen::Success;
}

void RlsN::update(const Eigen::VectorXd& phi, double y) {
  g_.noalias() = p_.selfadjointView<Eigen::Upper>() * phi;
  const double k = 1.0 / (lambda_ + phi.dot(g_));
  const double e = y - th_.dot(phi);
  th_ += g_ * (k * e);
  const double il = 1.0 / lambda_;
  const Eigen::Index n = th_.size();
  for (Eigen::Index j = 0; j < n; ++j)  // upper triangle, then mirrored: symmetric by construction
    for (Eigen::Index i = 0; i <= j; ++i) {
      p_(i, j) = (p_(i, j) - g_(i) * g_(j) * k) * il;
      p_(j, i) = p_(i, j);
    }
  const double tr = p_.trace();
  if (tr > ceiling_) p_ *= ceiling_ / tr;
  ++updates_;
  if (!positive_definite()) {
    reset();
    ++resets_;
  }
}

IdentificationResult identify_rls(std::span<const double> t, std::span<const double> v,
                                  std::span<const double> u, const RlsOptions& options) {
  options.validate();
  require_series("rls", t, {{"input", v}, {"output", u}}, {.min_samples = 0, .finite = true});
  const MovingDetection d = detect_moving(t, u, options.moving, MovingRates::drop);
  IdentificationResult res;
  res.method = "rls";
  res.samples = t.size();
  res.window_s = d.window_s;
  res.threshold = d.threshold;
  res.auto_threshold = d.auto_threshold;
  res.quantization = d.quantization;
  res.noise_sigma = d.noise_sigma;
  res.moving_up = d.up;
  res.moving_down = d.down;
  if (d.up == 0 && d.down == 0)
    throw DataError("rls: m, c_r and c_l cannot be identified: the output never moves");
  if (d.up == 0) throw DataError("rls: c_r cannot be identified: the output never moves up");
  if (d.down == 0) throw DataError("rls: c_l cannot be identified: the output never moves down");

  const auto t0 = std::chrono::steady_clock::now();
  // Run on the scaled log (its moving samples' centres and half ranges), so that P0, the
  // trace floor and ceiling mean the same whatever the units and offsets of the log and
  // nothing overflows at 1e300 (issue 10, item 8). The scaling uses the whole log, which
  // this offline method has (the online estimator of `adaptive` runs on raw samples).
  const ScaledLog scaled{scaling_of(v, d.motion), scaling_of(u, d.motion)};
  const BacklashParams& p = options.initial;
  const std::array<double, 3> theta0 = scaled.theta_to_scaled({p.m, -p.m * p.c_r, -p.m * p.c_l});
  const double ceiling = options.trace_ceiling > 0.0 ? options.trace_ceiling : 3.0 * options.initial_covariance;
  Rls3 rls(theta0.data(), options.initial_covariance, options.forgetting, ceiling);
  std::size_t scheduled_resets = 0;
  double last_reset = t.front();
  double last_trace = -INFINITY;
  auto params_now = [&](double& m, double& cr, double& cl) {
    const double* th = rls.theta();
    if (th[0] == 0.0) {  // no slope yet: nothing to map back
      m = cr = cl = 0.0;
      return;
    }
    const BacklashParams q = scaled.from_scaled(params_of_theta(th));
    m = q.m;
    cr = q.c_r;
    cl = q.c_l;
  };
  for (std::size_t k = 0; k < t.size(); ++k) {
    throw_if_cancelled_every(k, 65536);
    if (options.reset_period_s > 0.0 && t[k] - last_reset >= options.reset_period_s) {
      rls.reset();  // on the grid t_0 + n T, so the resets do not drift with the sampling
      while (t[k] - last_reset >= options.reset_period_s) last_reset += options.reset_period_s;
      ++scheduled_resets;
    }
    if (d.motion[k] == Motion::still) continue;
    const bool up = d.motion[k] == Motion::up;
    const double phi[3] = {scaled.v.to(v[k]), up ? 1.0 : 0.0, up ? 0.0 : 1.0};
    rls.update(phi, scaled.u.to(u[k]));
    if (options.reset_trace_floor > 0.0 && rls.trace() < options.reset_trace_floor) {
      rls.reset();
      ++scheduled_resets;
    }
    if (options.trace_interval_s <= 0.0 || t[k] - last_trace >= options.trace_interval_s) {
      TracePoint tp;
      tp.t = t[k];
      params_now(tp.m, tp.c_r, tp.c_l);
      tp.covariance_trace = rls.trace();
      res.trace.push_back(tp);
      last_trace = t[k];
    }
  }
  params_now(res.params.m, res.params.c_r, res.params.c_l);
  if (!(res.params.m > 0.0))
    throw DataError("rls: the final slope m = " + message_number(res.params.m) +
                    " is not positive: the output does not follow the input (check the columns)");
  if (!(res.params.c_l <= res.params.c_r))
    throw DataError("rls: the final offsets have c_l = " + message_number(res.params.c_l) + " > c_r = " +
                    message_number(res.params.c_r) + ": not a backlash");
  res.solver.solver = "rls";
  res.solver.termination = "completed";
  res.solver.usable = true;
  res.solver.iterations = 0;
  res.solver.residuals = rls.updates();
  res.solver.solves = 1;
  res.solver.covariance_resets = rls.resets() + scheduled_resets;
  res.solver.message = std::to_string(rls.updates()) + " updates, " + std::to_string(scheduled_resets) +
                       " scheduled covariance resets, " + std::to_string(rls.resets()) +
                       " forced by lost positive definiteness; final trace(P) = " + message_number(rls.trace());
  res.solver.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.fit = evaluate_fit(v, u, d.motion, res.params);
  // Without forgetting and resets, P is (P0^-1 + A^T A)^-1, the least-squares covariance
  // up to the residual variance (and the negligible prior): standard errors as batch
  // gives them. With forgetting, P describes a fading memory, not the final estimate's
  // uncertainty, so none are reported.
  const double n = static_cast<double>(rls.updates());
  if (options.forgetting == 1.0 && res.solver.covariance_resets == 0 && n > 3.0 && rls.theta()[0] != 0.0) {
    const double rms = res.fit.rms_regression / scaled.u.scale;  // in scaled units
    const double variance = rms * rms * n / (n - 3.0);
    Eigen::Matrix3d C;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) C(i, j) = variance * rls.covariance(i, j);
    const double* th = rls.theta();
    res.errors = errors_through(scaled.jacobian(params_of_theta(th)) * params_by_theta(th), C);
    res.has_errors = std::isfinite(res.errors.m) && std::isfinite(res.errors.c_r) && std::isfinite(res.errors.c_l);
  }
  return res;
}

}  // namespace cablelash
