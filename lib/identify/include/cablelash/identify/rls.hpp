#pragma once
// Recursive least squares of the paper's regression, eq. (7): theta = [m, -m c_r, -m c_l],
// phi = [v, X_r, X_l], updated sample by sample while the output moves; the paper's
// online estimator, with the forgetting factor and covariance resetting its conclusion
// asks for.
//
// Numerics, for 10^8 updates and more:
//   * P is updated in the symmetric form P <- (P - g g^T / (lambda + phi^T g)) / lambda,
//     g = P phi, computing only the upper triangle, so P is symmetric by construction;
//   * with lambda < 1, directions the data does not excite grow by 1/lambda per update
//     (X_l is zero while moving up): P is scaled back whenever trace(P) exceeds
//     `trace_ceiling` (bounded-trace RLS), so nothing overflows;
//   * P is checked positive definite (Sylvester's criterion, a few flops) after each
//     update and reset to P0 if rounding ever breaks it; resets are counted.
// identify_rls runs it on the log centred and scaled by its moving samples' half ranges
// (v' = (v - cv) / sv, u' likewise), so P0, the trace floor and ceiling and the trace it
// reports are those of that scaled problem: the same whatever the units and offsets.
#include <cstddef>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "cablelash/identify/identify.hpp"

namespace cablelash {

/// Options of the recursive least squares.
struct RlsOptions {
  MovingOptions moving;             //!< which samples move (only those update)
  double forgetting = 1.0;          //!< [-] lambda in (0, 1]; 1 = no forgetting
  double initial_covariance = 1e4;  //!< [-] P0 = this * I of the scaled problem, > 0 (large: the initial theta counts little)
  BacklashParams initial{1.0, 0.0, 0.0};  //!< starting estimate
  double reset_trace_floor = 0.0;   //!< reset P to P0 when trace(P) falls below this; 0 = never
  double reset_period_s = 0.0;      //!< [s] reset P to P0 every this many seconds; 0 = never
  double trace_ceiling = 0.0;       //!< bound on trace(P); 0 = trace(P0)
  double trace_interval_s = 0.0;    //!< [s] a trace row at most this often; 0 = every update
  [[nodiscard]] CheckResult check() const;  //!< the first bad field ("forgetting") or nothing
  void validate() const;            //!< throws check()'s problem as a FieldError
};

/// The 3-parameter RLS estimator itself, for use in a loop (the benchmark drives it).
class Rls3 {
 public:
  /// P = p0 I, theta = theta0; `lambda` in (0, 1], `ceiling` bounds trace(P) (> 0).
  Rls3(const double theta0[3], double p0, double lambda, double ceiling);

  /// One update with regressor `phi` and measurement `y`.
  void update(const double phi[3], double y) noexcept;
  /// P back to p0 I (theta kept).
  void reset() noexcept;

  [[nodiscard]] const double* theta() const noexcept { return th_; }
  /// P(i, j), i, j in 0..2.
  [[nodiscard]] double covariance(int i, int j) const noexcept;
  [[nodiscard]] double trace() const noexcept { return p_[0] + p_[3] + p_[5]; }
  /// Sylvester's criterion on P (all leading minors > 0) and every entry finite.
  [[nodiscard]] bool positive_definite() const noexcept;
  [[nodiscard]] std::size_t resets() const noexcept { return resets_; }  //!< forced by lost definiteness
  [[nodiscard]] std::size_t updates() const noexcept { return updates_; }

 private:
  double th_[3];
  double p_[6];  // upper triangle: 00 01 02 11 12 22
  double p0_, lambda_, ceiling_;
  std::size_t resets_ = 0, updates_ = 0;
};

/// RLS with exponential forgetting over an N-dimensional regressor (the adaptive loop's
/// PI: theta = (w_1..w_K, g, d), phi = (F_{r_1}[v], ..., F_{r_K}[v], v, 1)), with Rls3's
/// numerics: the symmetric update P <- (P - g g^T / (lambda + phi^T g)) / lambda (P
/// mirrored from its upper triangle), trace(P) bounded by `ceiling`, and P reset to P0 if
/// it ever stops being positive definite (Cholesky), counted. Without the ceiling acting,
/// theta after n updates is the weighted least squares
///   argmin lambda^n |theta - theta0|^2 / p0 + sum_k lambda^{n-k} (y_k - phi_k^T theta)^2.
class RlsN {
 public:
  /// P = p0 I, theta = theta0 (N >= 1); `lambda` in (0, 1], `ceiling` > 0.
  RlsN(const std::vector<double>& theta0, double p0, double lambda, double ceiling);

  /// One update with regressor `phi` (size N) and measurement `y`.
  void update(const Eigen::VectorXd& phi, double y);
  /// P back to p0 I (theta kept).
  void reset() noexcept;

  [[nodiscard]] const Eigen::VectorXd& theta() const noexcept { return th_; }
  [[nodiscard]] const Eigen::MatrixXd& covariance() const noexcept { return p_; }
  [[nodiscard]] double trace() const noexcept { return p_.trace(); }
  [[nodiscard]] std::size_t size() const noexcept { return static_cast<std::size_t>(th_.size()); }
  /// Cholesky succeeds and every entry is finite.
  [[nodiscard]] bool positive_definite() const;
  [[nodiscard]] std::size_t resets() const noexcept { return resets_; }  //!< forced by lost definiteness
  [[nodiscard]] std::size_t updates() const noexcept { return updates_; }

 private:
  Eigen::VectorXd th_, g_;
  Eigen::MatrixXd p_;
  double p0_, lambda_, ceiling_;
  std::size_t resets_ = 0, updates_ = 0;
};

/// RLS over a log: moving detection, then an update per moving sample. The result's
/// params are the final estimate, `trace` the estimate over time.
/// Throws DataError if the output never moves both ways (as the batch method does).
[[nodiscard]] IdentificationResult identify_rls(std::span<const double> t, std::span<const double> v,
                                                std::span<const double> u, const RlsOptions& options = {});

}  // namespace cablelash
