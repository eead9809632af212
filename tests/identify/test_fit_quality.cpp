// Tests of evaluate_fit, the fit section's figures, on logs of many blocks: against a
// serial reference written here (the play recursion, sums in long double), including a
// stretch where the input stays inside the play for blocks on end (the outputs of those
// blocks depend on the output before them all the way), and on any thread count.
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "cablelash/identify/identify.hpp"

namespace cablelash {
namespace {

struct Log {
  std::vector<double> v, u;
  std::vector<Motion> motion;
};

/// 400 000 samples at 1 kHz: a 0.05 Hz sine of 20 deg, then 150 000 samples of a 0.3 deg
/// wobble (inside a play 2.5 deg wide: no block there meets), then the sine again; the
/// output a play of other parameters plus noise.
Log long_log() {
  Log g;
  const BacklashParams truth{0.8, 1.5, -1.0};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 0.02);
  double y = 0.0;
  const double pi = std::acos(-1.0);
  for (std::size_t k = 0; k < 400000; ++k) {
    const double t = 1e-3 * static_cast<double>(k);
    const bool wobble = k >= 120000 && k < 270000;
    const double v = wobble ? 20.0 * std::sin(2.0 * pi * 0.05 * 120.0) + 0.3 * std::sin(2.0 * pi * 2.0 * t)
                            : 20.0 * std::sin(2.0 * pi * 0.05 * t);
    y = std::clamp(y, truth.m * (v - truth.c_r), truth.m * (v - truth.c_l));
    g.v.push_back(v);
    g.u.push_back(y + noise(rng));
    const double dv = g.v.size() > 1 ? v - g.v[g.v.size() - 2] : 0.0;
    g.motion.push_back(dv > 1e-4 ? Motion::up : (dv < -1e-4 ? Motion::down : Motion::still));
  }
  return g;
}

TEST(FitQuality, IsTheSerialPlayRecursionsOnEveryBlockAndAnyThreadCount) {
  const Log g = long_log();
  const BacklashParams p{0.79, 1.45, -0.95};  // not the truth: the errors are not the noise alone
  const FitQuality f = evaluate_fit(g.v, g.u, g.motion, p);

  // The reference: one serial recursion from u[0], sums in long double.
  const std::size_t n = g.v.size();
  long double sim = 0, reg = 0, mv = 0, mu = 0;
  std::size_t nreg = 0;
  double y = g.u[0];
  for (std::size_t k = 0; k < n; ++k) {
    y = std::clamp(y, p.m * (g.v[k] - p.c_r), p.m * (g.v[k] - p.c_l));
    sim += static_cast<long double>(y - g.u[k]) * (y - g.u[k]);
    if (g.motion[k] != Motion::still) {
      const double r = p.m * (g.v[k] - (g.motion[k] == Motion::up ? p.c_r : p.c_l)) - g.u[k];
      reg += static_cast<long double>(r) * r;
      ++nreg;
    }
    mv += g.v[k];
    mu += g.u[k];
  }
  mv /= n;
  mu /= n;
  long double sxx = 0, sxy = 0, syy = 0;
  for (std::size_t k = 0; k < n; ++k) {
    sxx += (g.v[k] - mv) * (g.v[k] - mv);
    sxy += (g.v[k] - mv) * (g.u[k] - mu);
    syy += (g.u[k] - mu) * (g.u[k] - mu);
  }
  const double rms_sim = std::sqrt(static_cast<double>(sim / n));
  const double rms_reg = std::sqrt(static_cast<double>(reg / nreg));
  const double gain = static_cast<double>(sxy / sxx);
  const double rms_lin = std::sqrt(static_cast<double>((syy - sxy * sxy / sxx) / n));
  EXPECT_GT(rms_sim, 0.05);  // a real error to get right, far above the noise's 0.02
  EXPECT_NEAR(f.rms_simulation / rms_sim, 1.0, 1e-12);
  EXPECT_NEAR(f.rms_regression / rms_reg, 1.0, 1e-12);
  EXPECT_NEAR(f.linear_gain / gain, 1.0, 1e-12);
  EXPECT_NEAR(f.linear_offset, static_cast<double>(mu - gain * mv), 1e-10);
  EXPECT_NEAR(f.rms_linear / rms_lin, 1.0, 1e-10);

  // Any thread count: the same bits (fixed blocks, summed in block order).
  for (const int threads : {1, 2, 3}) {
    const tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    const FitQuality again = evaluate_fit(g.v, g.u, g.motion, p);
    EXPECT_EQ(again.rms_simulation, f.rms_simulation) << threads << " threads";
    EXPECT_EQ(again.rms_regression, f.rms_regression) << threads << " threads";
    EXPECT_EQ(again.rms_linear, f.rms_linear) << threads << " threads";
    EXPECT_EQ(again.linear_gain, f.linear_gain) << threads << " threads";
  }
}

TEST(FitQuality, ALogInsideThePlayThroughoutIsSimulatedFromItsFirstOutput) {
  // No block meets anywhere: the output is u[0] held (the play never engages), so the
  // simulation error is exactly the distance of each sample from u[0].
  std::vector<double> v, u;
  std::vector<Motion> motion;
  for (std::size_t k = 0; k < 200000; ++k) {
    v.push_back(0.5 * std::sin(1e-3 * static_cast<double>(k)));
    u.push_back(k == 0 ? 0.25 : 0.25 + 0.1 * std::cos(3e-3 * static_cast<double>(k)));
    motion.push_back(Motion::still);
  }
  const BacklashParams p{1.0, 2.0, -2.0};
  const FitQuality f = evaluate_fit(v, u, motion, p);
  long double sum = 0;
  for (double x : u) sum += static_cast<long double>(x - 0.25) * (x - 0.25);
  EXPECT_NEAR(f.rms_simulation / std::sqrt(static_cast<double>(sum / u.size())), 1.0, 1e-12);
  EXPECT_EQ(f.rms_regression, 0.0);  // no moving sample
}

}  // namespace
}  // namespace cablelash
