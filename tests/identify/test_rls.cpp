// Tests of recursive least squares: equal to batch with lambda = 1, tracking with
// lambda < 1, and numerically sound over a million updates.
#include "cablelash/identify/rls.hpp"

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "log_simulation.hpp"

namespace cablelash {
namespace {

using testing::LogSpec;
using testing::simulate_log;

/// The simulated quantized log of the batch tests, with a little more noise.
auto noisy_log() {
  LogSpec spec;
  spec.noise_deg = 0.02;
  return simulate_log(spec);
}

TEST(Rls, WithoutForgettingMatchesBatchOnTheSameSamples) {
  // RLS from P0 = p0 I solves (A^T A + I/p0) theta = A^T u + theta0/p0: with p0 = 1e8
  // the prior is negligible and the answer is the batch least squares.
  const auto log = noisy_log();
  RlsOptions o;
  o.initial_covariance = 1e8;
  const auto r = identify_rls(log.t, log.v, log.u, o);
  const auto b = identify_batch(log.t, log.v, log.u);
  EXPECT_EQ(r.moving_up, b.moving_up);
  EXPECT_EQ(r.moving_down, b.moving_down);
  EXPECT_NEAR(r.params.m, b.params.m, 1e-6 * b.params.m);
  EXPECT_NEAR(r.params.c_r, b.params.c_r, 1e-5);
  EXPECT_NEAR(r.params.c_l, b.params.c_l, 1e-5);
  EXPECT_EQ(r.trace.size(), r.moving_up + r.moving_down);  // a row per update by default
  // Its P is the least-squares covariance: the standard errors are Ceres' (batch) ones.
  ASSERT_TRUE(r.has_errors);
  ASSERT_TRUE(b.has_errors);
  EXPECT_NEAR(r.errors.m, b.errors.m, 1e-3 * b.errors.m);
  EXPECT_NEAR(r.errors.c_r, b.errors.c_r, 1e-3 * b.errors.c_r);
  EXPECT_NEAR(r.errors.c_l, b.errors.c_l, 1e-3 * b.errors.c_l);
  // A start with m = 0 (theta = 0: no line yet) is a start like any other.
  o.initial = BacklashParams{0.0, 0.0, 0.0};
  const auto z = identify_rls(log.t, log.v, log.u, o);
  EXPECT_NEAR(z.params.m, b.params.m, 1e-6 * b.params.m);
  EXPECT_NEAR(z.params.c_r, b.params.c_r, 1e-5);
}

TEST(Rls, WithForgettingReportsNoStandardErrors) {
  // P then describes a fading memory, not the uncertainty of the final estimate.
  const auto log = noisy_log();
  RlsOptions o;
  o.forgetting = 0.999;
  EXPECT_FALSE(identify_rls(log.t, log.v, log.u, o).has_errors);
}

TEST(Rls, WithForgettingFollowsAShrinkingBacklash) {
  LogSpec spec;
  spec.duration_s = 90.0;
  spec.varying = [](double t, double& m, double& cr, double& cl) {
    m = 0.8;
    cr = 1.5 - 0.01 * t;
    cl = -1.0 + 0.01 * t;
  };
  const auto log = simulate_log(spec);
  const double t_end = log.t.back();
  RlsOptions o;
  o.forgetting = 0.999;  // memory ~1000 updates, ~4 s of moving samples
  o.trace_interval_s = 0.5;
  const auto r = identify_rls(log.t, log.v, log.u, o);
  EXPECT_NEAR(r.params.c_r, 1.5 - 0.01 * t_end, 0.06);
  EXPECT_NEAR(r.params.c_l, -1.0 + 0.01 * t_end, 0.06);
  EXPECT_NEAR(r.params.m, 0.8, 0.01);
  // Without forgetting the estimate is the average over the whole log: wider.
  const auto flat = identify_rls(log.t, log.v, log.u);
  EXPECT_GT(flat.params.c_r - flat.params.c_l, r.params.c_r - r.params.c_l + 0.3);
  ASSERT_GT(r.trace.size(), 100u);
  for (std::size_t i = 1; i < r.trace.size(); ++i) ASSERT_GE(r.trace[i].t - r.trace[i - 1].t, 0.5);
}

TEST(Rls, StaysSymmetricPositiveDefiniteOverAMillionUpdates) {
  // lambda = 0.99 with regressors that leave one direction unexcited for long stretches
  // (moving up for 5000 updates, then down): the unexcited part of P grows by 1/lambda
  // per update and would overflow after ~70000 updates without the trace bound.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> vdist(-20.0, 20.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  const double truth[3] = {0.8, -1.2, 0.8};
  const double theta0[3] = {1.0, 0.0, 0.0};
  Rls3 rls(theta0, 1e4, 0.99, 3e4);
  for (int k = 0; k < 1000000; ++k) {
    const bool up = (k / 5000) % 2 == 0;
    const double phi[3] = {vdist(rng), up ? 1.0 : 0.0, up ? 0.0 : 1.0};
    const double y = truth[0] * phi[0] + truth[1] * phi[1] + truth[2] * phi[2] + noise(rng);
    rls.update(phi, y);
    if (k % 1000 == 0) {
      ASSERT_TRUE(rls.positive_definite()) << "update " << k;
      ASSERT_LE(rls.trace(), 3e4 * (1 + 1e-12)) << "update " << k;
    }
  }
  EXPECT_EQ(rls.updates(), 1000000u);
  EXPECT_EQ(rls.resets(), 0u);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(std::isfinite(rls.theta()[i]));
    EXPECT_NEAR(rls.theta()[i], truth[i], 0.01);
    for (int j = 0; j < 3; ++j) EXPECT_EQ(rls.covariance(i, j), rls.covariance(j, i));
  }
}

TEST(Rls, CovarianceResetsOnTraceFloorAndPeriod) {
  const auto log = simulate_log(LogSpec{});
  RlsOptions floor;
  floor.reset_trace_floor = 1e-3;
  const auto a = identify_rls(log.t, log.v, log.u, floor);
  EXPECT_GT(a.solver.covariance_resets, 0u);
  for (const auto& p : a.trace) ASSERT_GE(p.covariance_trace, 0.0);
  RlsOptions period;
  period.reset_period_s = 10.0;
  const auto b = identify_rls(log.t, log.v, log.u, period);
  // On the grid 10, 20, ... s up to the last sample.
  EXPECT_EQ(b.solver.covariance_resets, static_cast<std::size_t>(std::floor(log.t.back() / 10.0)));
  // Both still end near the truth: resets lose memory, not the estimate.
  EXPECT_NEAR(a.params.c_r, 1.5, 0.05);
  EXPECT_NEAR(b.params.c_l, -1.0, 0.05);
}

TEST(Rls, RejectsBadOptionsAndUnidentifiableData) {
  RlsOptions o;
  o.forgetting = 0.0;
  EXPECT_THROW(o.validate(), FieldError);
  o.forgetting = 1.5;
  EXPECT_THROW(o.validate(), FieldError);
  o = {};
  o.initial_covariance = -1.0;
  EXPECT_THROW(o.validate(), FieldError);
  std::vector<double> t, v, u;
  for (int k = 0; k < 200; ++k) {
    t.push_back(k * 0.01);
    v.push_back(k * 0.1);
    u.push_back(0.05 * k);
  }
  try {
    (void)identify_rls(t, v, u);
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("c_l cannot be identified"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cablelash

namespace cablelash {
namespace {

TEST(RlsN, ConvergesToTheKnownParametersAndEqualsTheWeightedBatchLeastSquares) {
  // y = phi^T theta + noise, phi of 5 components (the PI's shape: plays-like, v, 1).
  // The reference: the weighted normal equations of the same data, solved in the test
  // (lambda^n I / p0 + sum lambda^{n-k} phi phi^T) theta = lambda^n theta0 / p0 + sum lambda^{n-k} phi y.
  const std::vector<double> truth = {0.8, 0.3, 1.5, 0.05, -2.0};
  const std::vector<double> theta0 = {1.0, 1.0, 1.0, 1.0, 0.0};
  const double p0 = 100.0, lambda = 0.995;
  constexpr int N = 5, n = 2000;
  RlsN rls(theta0, p0, lambda, 1e300);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> x(0.0, 3.0), noise(0.0, 0.01);
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(N, N) / p0;
  Eigen::VectorXd b = Eigen::Map<const Eigen::VectorXd>(theta0.data(), N) / p0;
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd phi(N);
    for (int i = 0; i < N - 1; ++i) phi(i) = x(rng);
    phi(N - 1) = 1.0;
    double y = noise(rng);
    for (int i = 0; i < N; ++i) y += phi(i) * truth[static_cast<std::size_t>(i)];
    rls.update(phi, y);
    A = lambda * A + phi * phi.transpose();
    b = lambda * b + phi * y;
  }
  const Eigen::VectorXd batch = A.ldlt().solve(b);
  EXPECT_EQ(rls.updates(), static_cast<std::size_t>(n));
  EXPECT_EQ(rls.resets(), 0u);
  EXPECT_TRUE(rls.positive_definite());
  for (int i = 0; i < N; ++i) {
    EXPECT_NEAR(rls.theta()(i), batch(i), 1e-9) << "theta[" << i << "] against the batch weighted least squares";
    EXPECT_NEAR(rls.theta()(i), truth[static_cast<std::size_t>(i)], 5e-3) << "theta[" << i << "] against the truth";
  }
  // P is the inverse of the weighted information matrix.
  const Eigen::MatrixXd P = A.inverse();
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) EXPECT_NEAR(rls.covariance()(i, j), P(i, j), 1e-9 * P.cwiseAbs().maxCoeff());
}

TEST(RlsN, TheTraceStaysBelowItsCeilingWhereTheDataDoesNotExcite) {
  // The last component is never excited: with forgetting its variance would grow by
  // 1/lambda per update without the ceiling.
  RlsN rls({0.0, 0.0}, 1.0, 0.9, 2.0);
  Eigen::VectorXd phi(2);
  phi << 1.0, 0.0;
  for (int k = 0; k < 10000; ++k) rls.update(phi, 3.0);
  EXPECT_LE(rls.trace(), 2.0 * (1.0 + 1e-12));
  EXPECT_TRUE(rls.positive_definite());
  // The ceiling's scaling also shrinks the excited variance, to about 1/k: the error of
  // the excited parameter then falls like 3/k (3e-4 at k = 1e4), not geometrically.
  EXPECT_NEAR(rls.theta()(0), 3.0, 1e-3);
  EXPECT_EQ(rls.theta()(1), 0.0);
}

TEST(RlsN, RefusesBadOptionsNamingThem) {
  EXPECT_THROW(RlsN({}, 1.0, 1.0, 1.0), UsageError);
  EXPECT_THROW(RlsN({1.0}, 0.0, 1.0, 1.0), UsageError);
  EXPECT_THROW(RlsN({1.0}, 1.0, 1.5, 1.0), UsageError);
  try {
    RlsN({1.0}, 1.0, 0.0, 1.0);
    FAIL();
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("forgetting"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace cablelash
