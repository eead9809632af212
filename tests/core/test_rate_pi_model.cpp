#include "cablelash/core/rate_pi_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "../random_walk.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"

using namespace cablelash;

namespace {

RatePiParams example(double gain, double beta) {
  RatePiParams p;
  p.pi.thresholds = {0.2, 0.7, 1.3, 2.0};
  p.pi.weights = {0.9, 0.0, 0.5, 0.25};
  p.pi.linear_gain = gain;
  p.pi.offset = 30.0;
  p.rate_gain = beta;
  p.rate_scale = 4.0;      // [input unit/s]
  p.rate_window_s = 0.01;  // [s]: 10 samples at 1 ms
  return p;
}

// The recursion written out over the whole series (the header's formula, indices by hand):
// the rate before sample k from v[k-1] and v[k-1-W], inputs before the series at v[0].
std::vector<double> reference(const RatePiParams& p, const std::vector<double>& v, double dt) {
  const auto W = static_cast<long>(std::max(1.0, std::round(p.rate_window_s / dt)));
  auto at = [&](long j) { return v[static_cast<std::size_t>(std::max(0L, j))]; };
  std::vector<double> z(p.pi.thresholds.size(), v[0]), u(v.size());
  for (long k = 0; k < static_cast<long>(v.size()); ++k) {
    const double rate = std::abs(at(k - 1) - at(k - 1 - W)) / (static_cast<double>(W) * dt);
    const double f = 1.0 + p.rate_gain * rate / p.rate_scale;
    double y = p.pi.linear_gain * at(k) + p.pi.offset;
    for (std::size_t i = 0; i < z.size(); ++i) {
      const double r = f * p.pi.thresholds[i];
      z[i] = std::min(std::max(z[i], at(k) - r), at(k) + r);
      y += p.pi.weights[i] * z[i];
    }
    u[static_cast<std::size_t>(k)] = y;
  }
  return u;
}

// The output at rest at v0 (every play at v0): start() then puts every z_i at v0.
double rest_output(const RatePiParams& p, double v0) {
  double s = p.pi.linear_gain;
  for (double w : p.pi.weights) s += w;
  return s * v0 + p.pi.offset;
}

}  // namespace

TEST(RatePiModel, ApplyIsTheRateDependentPlayRecursion) {
  const double dt = 0.001;
  const std::vector<double> v = cablelash::testing::random_walk(4000, 11, 0.05, 0.3);
  for (double gain : {0.0, 0.4}) {
    const RatePiParams p = example(gain, 0.5);
    const RatePiModel model(p, dt);
    const std::vector<double> u = model.apply_from(v, rest_output(p, v[0]));
    const std::vector<double> ref = reference(p, v, dt);
    for (std::size_t k = 0; k < v.size(); ++k) ASSERT_NEAR(u[k], ref[k], 1e-12) << "sample " << k;
  }
}

TEST(RatePiModel, StepByStepIsApply) {
  const RatePiParams p = example(0.4, 0.5);
  const RatePiModel model(p, 0.001);
  const std::vector<double> v = cablelash::testing::random_walk(500, 3, 0.05);
  HysteresisState a = model.start(v[0], 31.0), b = a;
  const std::vector<double> u = model.apply(v, a);
  for (std::size_t k = 0; k < v.size(); ++k) ASSERT_EQ(model.step(b, v[k]), u[k]);
  EXPECT_EQ(a.memory, b.memory);
}

TEST(RatePiModel, ZeroRateGainIsTheClassicalPi) {
  const RatePiParams p = example(0.4, 0.0);
  const std::vector<double> v = cablelash::testing::random_walk(3000, 5, 0.05, 0.2);
  const std::vector<double> a = RatePiModel(p, 0.001).apply_from(v, 33.0);
  const std::vector<double> b = PiModel(p.pi).apply_from(v, 33.0);
  for (std::size_t k = 0; k < v.size(); ++k) ASSERT_NEAR(a[k], b[k], 1e-12);
}

TEST(RatePiModel, WindowIsInSecondsAndTheRateInInputUnitPerSecond) {
  // A ramp of slope a [unit/s]: after the window fills, the factor is 1 + beta a / s at
  // any sample period, the window being W = window_s / dt samples of that period.
  const RatePiParams p = example(0.4, 0.5);
  const double a = 2.0;
  for (double dt : {0.001, 0.0005, 0.004}) {
    const RatePiModel model(p, dt);
    EXPECT_EQ(model.window_samples(), static_cast<std::size_t>(std::round(0.01 / dt)));
    HysteresisState s = model.start(0.0, 30.0);
    for (int k = 0; k < 100; ++k) (void)model.step(s, a * dt * k);
    EXPECT_NEAR(model.threshold_factor(s), 1.0 + 0.5 * a / 4.0, 1e-12) << "dt " << dt;
  }
  EXPECT_EQ(rate_window_samples(0.0001, 0.001), 1u);  // never less than one sample
}

TEST(RatePiModel, ExactInverseMakesTheModelOutputTheDesiredOne) {
  std::mt19937 rng(21);
  std::normal_distribution<double> d(0.0, 0.05);
  std::vector<double> u_d(6000);
  double x = 31.0;
  for (std::size_t k = 0; k < u_d.size(); ++k) {
    if (k % 7 != 0) x += d(rng);  // standing still at times: the command is held there
    u_d[k] = x;
  }
  // g = 0: the command jumps by 2 r_1 f at reversals, and the jump's rate widens the next
  // thresholds: with beta 0.8 that feedback diverges (seen: 1e286), so a small beta there.
  for (double gain : {0.0, 0.4}) {
    const RatePiModel model(example(gain, gain > 0.0 ? 0.8 : 0.05), 0.001);
    HysteresisState inv = model.start(0.0, u_d[0]);
    HysteresisState plant = inv;
    const std::vector<double> v = model.inverse(u_d, inv);
    const std::vector<double> u = model.apply(v, plant);
    double worst = 0.0;
    for (std::size_t k = 0; k < u.size(); ++k) worst = std::max(worst, std::abs(u[k] - u_d[k]));
    EXPECT_LT(worst, 1e-12) << "gain " << gain;
    EXPECT_EQ(inv.memory, plant.memory);
    // Held while u_d stands still, where the model allows (g = 0: inside the play's band).
    std::size_t held = 0, still = 0;
    for (std::size_t k = 1; k < u_d.size(); ++k) {
      if (u_d[k] != u_d[k - 1]) continue;
      ++still;
      if (v[k] == v[k - 1]) ++held;
    }
    if (gain == 0.0) {
      EXPECT_GT(held, still / 2);
    }
  }
}

TEST(RatePiModel, AnInverseStepWithAGivenFactorMakesThatPisOutputTheDesiredOne) {
  // Whatever factor f is given (here a fixed sequence, not the commands' rate), the step's
  // command v and the plays it leaves give g v + sum w_i z_i + d = u_d, the plays being
  // the recursion z_i = clamp(z_i, v - f r_i, v + f r_i) written out here.
  const RatePiParams p = example(0.4, 0.3);
  const RatePiModel model(p, 0.001);
  HysteresisState s = model.start(0.0, rest_output(p, 0.0));
  std::vector<double> z(p.pi.thresholds.size(), 0.0);
  double worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double u_d = 30.0 + 3.0 * std::sin(0.004 * k) + 0.5 * std::sin(0.031 * k);
    const double f = 1.0 + 0.5 * std::abs(std::sin(0.002 * k));
    const double v = model.inverse_step(s, u_d, f);
    double y = p.pi.linear_gain * v + p.pi.offset;
    for (std::size_t i = 0; i < z.size(); ++i) {
      z[i] = std::clamp(z[i], v - f * p.pi.thresholds[i], v + f * p.pi.thresholds[i]);
      y += p.pi.weights[i] * z[i];
    }
    worst = std::max(worst, std::abs(y - u_d));
    ASSERT_EQ(s.v, v);
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(RatePiModel, BadParamsNameTheirField) {
  auto problem = [](RatePiParams p) { return p.check().value().field; };
  RatePiParams p = example(0.4, 0.5);
  EXPECT_FALSE(p.check().has_value());
  p.rate_gain = -0.1;
  EXPECT_EQ(problem(p), "rate_gain");
  p = example(0.4, 0.5);
  p.rate_scale = 0.0;
  EXPECT_EQ(problem(p), "rate_scale");
  p = example(0.4, 0.5);
  p.rate_window_s = NAN;
  EXPECT_EQ(problem(p), "rate_window_s");
  p = example(0.4, 0.5);
  p.pi.weights[2] = -1.0;
  EXPECT_EQ(problem(p), "weights[2]");
  EXPECT_THROW(RatePiModel(example(0.4, 0.5), 0.0), FieldError);
}

// The window is a ring: a window of 1000 samples gives the hand-written recursion's output
// (the shift of W + 1 inputs per sample made a 1e7-sample window hang, issue 28).
TEST(RatePiModel, ALongWindowIsTheRecursion) {
  const double dt = 0.001;
  RatePiParams p = example(0.4, 0.5);
  p.rate_window_s = 1.0;  // 1000 samples
  const std::vector<double> v = cablelash::testing::random_walk(4000, 17, 0.05, 0.3);
  const RatePiModel model(p, dt);
  ASSERT_EQ(model.window_samples(), 1000u);
  const std::vector<double> u = model.apply_from(v, rest_output(p, v[0]));
  const std::vector<double> ref = reference(p, v, dt);
  for (std::size_t k = 0; k < v.size(); ++k) ASSERT_NEAR(u[k], ref[k], 1e-12) << "sample " << k;
}

// The window against the sample period, before any work: below half a period it rounds to
// no sample (it was taken as one, silently); past kMaxRateWindowSamples it is refused, 10x
// and 1000x past, within a second.
TEST(RatePiModel, WindowIsCheckedAgainstThePeriod) {
  RatePiParams p = example(0.4, 0.5);
  for (const double w : {1e-9, 0.0004}) {  // at 1 ms: 1e-6 and 0.4 samples
    p.rate_window_s = w;
    try {
      (void)RatePiModel(p, 0.001);
      ADD_FAILURE() << "window " << w << " s taken";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.problem().field, "rate_window_s");
      EXPECT_NE(std::string(e.what()).find("below half the sample period"), std::string::npos) << e.what();
    }
  }
  p.rate_window_s = 0.0005;  // half a sample rounds to one
  EXPECT_EQ(RatePiModel(p, 0.001).window_samples(), 1u);
  for (const double factor : {10.0, 1000.0}) {
    p.rate_window_s = 0.001 * static_cast<double>(kMaxRateWindowSamples) * factor;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_THROW((void)RatePiModel(p, 0.001), FieldError);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  }
}

// One period for uniform samples; a time gap that holds most of the span is refused (one
// gap made the mean period 145 s and the window one sample, issue 28).
TEST(RatePiModel, SamplePeriodNeedsUniformSamples) {
  std::vector<double> t;
  for (int k = 0; k < 1000; ++k) t.push_back(0.002 * k);
  EXPECT_NEAR(rate_sample_period_s(t, "log"), 0.002, 1e-15);
  for (std::size_t k = 500; k < t.size(); ++k) t[k] += 5.0;  // a 5 s gap in 2 s of samples
  try {
    (void)rate_sample_period_s(t, "log.csv");
    ADD_FAILURE() << "a gap taken";
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("log.csv: the samples are not uniform"), std::string::npos) << m;
    EXPECT_NE(m.find("a gap of 5.002 s after t = 0.998 s"), std::string::npos) << m;
  }
  // The window against the samples' span: longer than the samples is never a measured rate.
  std::vector<double> u;
  for (int k = 0; k < 1000; ++k) u.push_back(0.002 * k);
  RatePiParams p = example(0.4, 0.5);
  p.rate_window_s = 1.998;
  EXPECT_NEAR(rate_period_over(p, u, "d"), 0.002, 1e-15);
  for (const double factor : {10.0, 1000.0}) {
    p.rate_window_s = 1.998 * factor;
    try {
      (void)rate_period_over(p, u, "d");
      ADD_FAILURE() << "window " << p.rate_window_s;
    } catch (const DataError& e) {
      EXPECT_NE(std::string(e.what()).find("d: rate_window_s"), std::string::npos) << e.what();
    }
  }
}

TEST(RatePiModel, RateGainIsBounded) {
  RatePiParams p = example(0.4, 1e13);
  ASSERT_TRUE(p.check().has_value());
  EXPECT_EQ(p.check()->field, "rate_gain");
}
