#include "cablelash/identify/pi_fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Dense>

#include "cablelash/core/error.hpp"
#include "cablelash/identify/nnls.hpp"

namespace cablelash {

namespace {

constexpr Eigen::Index kChunk = 4096;  // rows of the regressor matrix held at once

// Regressor columns for rows [k0, k0 + rows): v, then each play (states advanced), the
// thresholds scaled by factor[k] where factors are given (the rate-dependent PI).
void fill_chunk(const std::vector<double>& v, std::size_t k0, Eigen::Index rows, const std::vector<double>& r,
                const std::vector<double>& factor, std::vector<double>& z, Eigen::MatrixXd& A) {
  for (Eigen::Index k = 0; k < rows; ++k) {
    const std::size_t kk = k0 + static_cast<std::size_t>(k);
    const double vk = v[kk];
    const double f = factor.empty() ? 1.0 : factor[kk];
    A(k, 0) = vk;
    for (std::size_t i = 0; i < r.size(); ++i) {
      z[i] = std::min(std::max(z[i], vk - f * r[i]), vk + f * r[i]);
      A(k, static_cast<Eigen::Index>(i + 1)) = z[i];
    }
  }
}

double robust_weight(const RobustLoss& loss, double residual) {
  const double a = std::abs(residual);
  switch (loss.kind) {
    case RobustLoss::Kind::huber: return a <= loss.scale ? 1.0 : loss.scale / a;
    case RobustLoss::Kind::cauchy: return 1.0 / (1.0 + (residual / loss.scale) * (residual / loss.scale));
    default: return 1.0;
  }
}

}  // namespace

CheckResult PiFitOptions::check() const {
  if (thresholds.empty() && (operators < 1 || operators > 1000))
    return Problem{"operators", std::to_string(operators), "must be in [1, 1000]"};
  // Given thresholds are operators too: the fit's work grows with their count (10,000 ran
  // over 60 s on an 800-sample log), so the same bound as pi:n=K, before any work.
  if (thresholds.size() > 1000)
    return Problem{"thresholds", std::to_string(thresholds.size()) + " values",
                   "must be at most 1000 values (the operators pi:n=K allows)"};
  PiParams probe;
  probe.thresholds = thresholds;
  probe.weights.assign(thresholds.size(), 1.0);
  if (!thresholds.empty())
    if (auto p = probe.check()) return p;
  if (auto p = loss.check()) return p;
  if (max_reweightings < 1) return Problem{"max_reweightings", std::to_string(max_reweightings), "must be >= 1"};
  return std::nullopt;
}

void PiFitOptions::validate() const { throw_if(check()); }

std::vector<double> even_thresholds(const std::vector<double>& v, std::size_t operators) {
  if (v.empty() || operators == 0) throw DataError("thresholds: no input samples or no operators");
  const auto [lo, hi] = std::minmax_element(v.begin(), v.end());
  const double range = *hi - *lo;
  if (!(range > 0.0)) throw DataError("thresholds: the input never varies, so no play can be placed");
  std::vector<double> r(operators);
  for (std::size_t i = 0; i < operators; ++i) r[i] = static_cast<double>(i) * range / (2.0 * static_cast<double>(operators));
  return r;
}

PiFitResult fit_pi(const std::vector<double>& v, const std::vector<double>& u, const PiFitOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  if (v.size() != u.size()) throw DataError("input and output have different lengths");
  if (v.size() < 10) throw DataError("at least 10 samples are needed to fit a PI model, got " + std::to_string(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]) || !std::isfinite(u[k])) throw DataError("sample " + std::to_string(k) + " is not finite");
  if (!options.threshold_factors.empty() && options.threshold_factors.size() != v.size())
    throw DataError("threshold_factors: " + std::to_string(options.threshold_factors.size()) +
                    " values, must have one per sample (" + std::to_string(v.size()) + ")");
  const std::size_t n = v.size();
  // The logs (segments): the plays restart at each one's first input.
  std::vector<std::size_t> seg = options.segments.empty() ? std::vector<std::size_t>{0} : options.segments;
  for (std::size_t j = 0; j < seg.size(); ++j)
    if ((j == 0 && seg[j] != 0) || (j > 0 && !(seg[j] > seg[j - 1])) || seg[j] >= n)
      throw DataError("segments[" + std::to_string(j) + "] = " + std::to_string(seg[j]) +
                      ": must start at 0 and increase below the " + std::to_string(n) + " samples");
  seg.push_back(n);
  const std::size_t logs = seg.size() - 1;
  // The intercepts: one per log, or one for all (shared_offset, or a single log).
  const std::vector<std::size_t> grp = options.shared_offset ? std::vector<std::size_t>{0, n} : seg;
  const std::size_t groups = grp.size() - 1;
  const std::vector<double> r = options.thresholds.empty() ? even_thresholds(v, options.operators) : options.thresholds;
  const auto p = static_cast<Eigen::Index>(r.size() + 1);  // g, w_1 .. w_K
  // Shifts that keep the sums small: every column starts at v_0, the output at u_0.
  const double v0 = v.front(), u0 = u.front();

  // Each log's regressor rows in chunks (its plays from rest at its first input), for
  // rows [k0, k0 + rows) of the group they fall in: body(k0, rows, A).
  Eigen::MatrixXd A(kChunk, p);
  const auto for_each_chunk = [&](const auto& body) {
    for (std::size_t j = 0; j < logs; ++j) {
      std::vector<double> z(r.size(), v[seg[j]]);
      for (std::size_t k0 = seg[j]; k0 < seg[j + 1]; k0 += kChunk) {
        const auto rows = static_cast<Eigen::Index>(std::min<std::size_t>(kChunk, seg[j + 1] - k0));
        fill_chunk(v, k0, rows, r, options.threshold_factors, z, A);
        body(k0, rows);
      }
    }
  };
  const auto group_of = [&](std::size_t k) {
    return static_cast<std::size_t>(std::upper_bound(grp.begin(), grp.end(), k) - grp.begin()) - 1;
  };

  std::vector<double> omega(n, 1.0);  // IRLS weights
  PiFitResult out;
  Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
  std::vector<double> d(groups, 0.0);
  std::vector<Eigen::MatrixXd> G(groups, Eigen::MatrixXd(p, p));
  std::vector<Eigen::VectorXd> gx(groups, Eigen::VectorXd(p)), bx(groups, Eigen::VectorXd(p));
  std::vector<double> sw(groups), sb(groups);
  std::vector<double> residual(n);
  for (int pass = 0; pass < options.max_reweightings; ++pass) {
    // Augmented normal equations with the intercepts, then the intercepts eliminated
    // (centring within each group).
    for (std::size_t g = 0; g < groups; ++g) {
      G[g].setZero();
      gx[g].setZero();
      bx[g].setZero();
      sw[g] = sb[g] = 0.0;
    }
    for_each_chunk([&](std::size_t k0, Eigen::Index rows) {
      const std::size_t g = group_of(k0);  // a chunk lies within one log, so within one group
      auto Ac = A.topRows(rows).array() - v0;
      const Eigen::Map<const Eigen::VectorXd> w(omega.data() + k0, rows);
      Eigen::VectorXd y(rows);
      for (Eigen::Index k = 0; k < rows; ++k) y(k) = u[k0 + static_cast<std::size_t>(k)] - u0;
      const Eigen::MatrixXd Aw = Ac.matrix().array().colwise() * w.array();
      G[g].noalias() += Aw.transpose() * Ac.matrix();
      gx[g] += Aw.colwise().sum().transpose();
      bx[g].noalias() += Aw.transpose() * y;
      sw[g] += w.sum();
      sb[g] += w.dot(y);
    });
    Eigen::MatrixXd Gc = G[0] - gx[0] * gx[0].transpose() / sw[0];
    Eigen::VectorXd bc = bx[0] - gx[0] * (sb[0] / sw[0]);
    for (std::size_t g = 1; g < groups; ++g) {
      Gc += G[g] - gx[g] * gx[g].transpose() / sw[g];
      bc += bx[g] - gx[g] * (sb[g] / sw[g]);
    }
    if (r.front() == 0.0) {  // the play of threshold 0 is the input: it is the linear term, g stays 0
      Gc.row(0).setZero();
      Gc.col(0).setZero();
      bc(0) = 0.0;
    }
    const NnlsResult sol = solve_nnls(Gc, bc);
    out.nnls_iterations += sol.iterations;
    out.converged = out.converged && sol.converged;
    const Eigen::VectorXd x_new = sol.x;
    const double change = (x_new - x).cwiseAbs().maxCoeff() / std::max(1e-300, x_new.cwiseAbs().maxCoeff());
    x = x_new;
    for (std::size_t g = 0; g < groups; ++g) {
      const double d_shifted = (sb[g] - gx[g].dot(x)) / sw[g];  // intercept of the shifted problem
      d[g] = d_shifted + u0 - v0 * x.sum();
    }
    ++out.reweightings;
    // Residuals (for the weights, the rms and the errors).
    for (std::size_t j = 0; j < logs; ++j) {
      std::vector<double> zz(r.size(), v[seg[j]]);
      for (std::size_t k = seg[j]; k < seg[j + 1]; ++k) {
        double y = x(0) * v[k] + d[group_of(k)];
        const double f = options.threshold_factors.empty() ? 1.0 : options.threshold_factors[k];
        for (std::size_t i = 0; i < r.size(); ++i) {
          zz[i] = std::min(std::max(zz[i], v[k] - f * r[i]), v[k] + f * r[i]);
          y += x(static_cast<Eigen::Index>(i + 1)) * zz[i];
        }
        residual[k] = u[k] - y;
      }
    }
    if (options.loss.kind == RobustLoss::Kind::none) break;
    if (pass > 0 && change < 1e-9) break;
    if (pass + 1 == options.max_reweightings) out.converged = false;
    for (std::size_t k = 0; k < n; ++k) omega[k] = robust_weight(options.loss, residual[k]);
  }

  out.params.thresholds = r;
  out.params.linear_gain = x(0);
  out.params.weights.assign(r.size(), 0.0);
  for (std::size_t i = 0; i < r.size(); ++i) out.params.weights[i] = x(static_cast<Eigen::Index>(i + 1));
  double d_mean = 0.0;
  for (std::size_t j = 0; j < logs; ++j) {
    out.offsets.push_back(d[group_of(seg[j])]);
    d_mean += out.offsets.back();
  }
  out.params.offset = logs == 1 ? d[0] : d_mean / static_cast<double>(logs);
  double ss = 0.0, wss = 0.0, sw_all = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    ss += residual[k] * residual[k];
    wss += omega[k] * residual[k] * residual[k];
    sw_all += omega[k];
  }
  out.rms = std::sqrt(ss / static_cast<double>(n));
  for (std::size_t j = 0; j < logs; ++j) {
    double sj = 0.0;
    for (std::size_t k = seg[j]; k < seg[j + 1]; ++k) sj += residual[k] * residual[k];
    out.segment_rms.push_back(std::sqrt(sj / static_cast<double>(seg[j + 1] - seg[j])));
  }

  // Standard errors on the free (positive) set: sigma^2 (G_PP)^-1, and the intercepts'
  // from the centred means (independent samples assumed: docs/models.md on what that means).
  {
    std::vector<Eigen::Index> free;
    for (Eigen::Index i = 0; i < p; ++i)
      if (x(i) > 0.0) free.push_back(i);
    out.active = free.size();
    const double dof = std::max(1.0, sw_all - static_cast<double>(free.size()) - static_cast<double>(groups));
    const double sigma2 = wss / dof;
    // The last pass's centred Gram matrix, rebuilt for the final weights, and each group's means.
    Eigen::MatrixXd Gf = Eigen::MatrixXd::Zero(p, p);
    std::vector<Eigen::VectorXd> mean(groups, Eigen::VectorXd::Zero(p));
    std::vector<Eigen::MatrixXd> Gg(groups, Eigen::MatrixXd::Zero(p, p));
    std::vector<double> swg(groups, 0.0);
    for_each_chunk([&](std::size_t k0, Eigen::Index rows) {
      const std::size_t g = group_of(k0);
      const Eigen::Map<const Eigen::VectorXd> w(omega.data() + k0, rows);
      const Eigen::MatrixXd Ac = A.topRows(rows).array() - v0;
      const Eigen::MatrixXd Aw = Ac.array().colwise() * w.array();
      Gg[g].noalias() += Aw.transpose() * Ac;
      mean[g] += Aw.colwise().sum().transpose();
      swg[g] += w.sum();
    });
    for (std::size_t g = 0; g < groups; ++g) {
      Gf += Gg[g] - mean[g] * mean[g].transpose() / swg[g];
      mean[g] /= swg[g];
    }
    out.weight_errors.assign(r.size(), 0.0);
    std::vector<double> var_d(groups);
    double var_mean = 0.0;  // of the logs' mean offset: (1/L^2) sum_jk cov(d_j, d_k)
    Eigen::VectorXd mean_sum;
    if (!free.empty()) {
      const auto m = static_cast<Eigen::Index>(free.size());
      Eigen::MatrixXd Gp(m, m);
      for (Eigen::Index i = 0; i < m; ++i)
        for (Eigen::Index j = 0; j < m; ++j) Gp(i, j) = Gf(free[static_cast<std::size_t>(i)], free[static_cast<std::size_t>(j)]);
      const Eigen::MatrixXd C = sigma2 * Gp.ldlt().solve(Eigen::MatrixXd::Identity(m, m));
      for (Eigen::Index i = 0; i < m; ++i) {
        const double e = std::sqrt(std::max(0.0, C(i, i)));
        const Eigen::Index col = free[static_cast<std::size_t>(i)];
        if (col == 0)
          out.linear_gain_error = e;
        else
          out.weight_errors[static_cast<std::size_t>(col - 1)] = e;
      }
      // d_g = mean_u - mean_A . x in the shifted frame (the shift is exact): its variance,
      // and the covariances between groups through the shared x.
      const auto restrict = [&](const Eigen::VectorXd& full) {
        Eigen::VectorXd mp(m);
        for (Eigen::Index i = 0; i < m; ++i) mp(i) = full(free[static_cast<std::size_t>(i)]);
        return mp;
      };
      mean_sum = Eigen::VectorXd::Zero(m);
      for (std::size_t j = 0; j < logs; ++j) mean_sum += restrict(mean[group_of(seg[j])]);
      for (std::size_t g = 0; g < groups; ++g) {
        const Eigen::VectorXd mp = restrict(mean[g]);
        var_d[g] = sigma2 / swg[g] + mp.dot(C * mp);
      }
      var_mean = mean_sum.dot(C * mean_sum);
    } else {
      for (std::size_t g = 0; g < groups; ++g) var_d[g] = sigma2 / swg[g];
    }
    for (std::size_t j = 0; j < logs; ++j) {
      const std::size_t g = group_of(seg[j]);
      out.offset_errors.push_back(std::sqrt(std::max(0.0, var_d[g])));
    }
    if (logs == 1) {
      out.offset_error = out.offset_errors.front();
    } else {
      // Each log's own noise term once per distinct group, the shared weights' term through their sum.
      double noise = 0.0;
      for (std::size_t j = 0; j < logs; ++j) {
        const std::size_t g = group_of(seg[j]);
        noise += sigma2 / swg[g] * (options.shared_offset ? static_cast<double>(logs) : 1.0);
      }
      out.offset_error = std::sqrt(std::max(0.0, (noise + var_mean) / (static_cast<double>(logs) * static_cast<double>(logs))));
    }
  }
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace cablelash
