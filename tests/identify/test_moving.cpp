// Tests of moving detection: the local-line slope against closed forms, and the
// classification of quantized logs where the naive difference test fails.
#include "cablelash/identify/moving.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "log_simulation.hpp"

namespace cablelash {
namespace {

TEST(LocalSlope, IsExactOnALineWithUnevenSampling) {
  // A least-squares line through points on a line is that line, whatever the spacing.
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dt(0.5e-3, 1.5e-3);
  std::vector<double> t{0.0}, u;
  while (t.size() < 2000) t.push_back(t.back() + dt(rng));
  for (double x : t) u.push_back(3.5 - 2.25 * x);
  for (double r : local_slope(t, u, 0.02)) EXPECT_NEAR(r, -2.25, 1e-9);
}

TEST(LocalSlope, IsTheDerivativeOfAParabolaOnASymmetricWindow) {
  // On a uniform grid the window is symmetric about interior samples, so the t^2 term is
  // orthogonal to the slope and the estimate is the exact derivative 2 a t + b.
  std::vector<double> t, u;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(k * 1e-3);
    u.push_back(4.0 * t.back() * t.back() - 1.0 * t.back());
  }
  const auto r = local_slope(t, u, 0.0205);  // +-10 samples
  for (std::size_t k = 20; k + 20 < t.size(); ++k) EXPECT_NEAR(r[k], 8.0 * t[k] - 1.0, 1e-9) << k;
}

TEST(MovingDetection, EstimatesQuantumAndKeepsADitheringOutputStill) {
  // The output rests on a level boundary and flickers between two encoder counts
  // (noise 0.3 q): it is still, though half its differences are non-zero.
  const double q = 0.025;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 0.3 * q);
  std::vector<double> t, u;
  for (int k = 0; k < 5000; ++k) {
    t.push_back(k * 2e-3);
    u.push_back(testing::quantize(10.0 * q + 0.5 * q + noise(rng), q));
  }
  const auto d = detect_moving(t, u);
  EXPECT_NEAR(d.quantization, q, 1e-12);
  EXPECT_EQ(d.up + d.down, 0u);
  const auto naive = naive_motion(u);
  std::size_t naive_moving = 0;
  for (Motion m : naive) naive_moving += m != Motion::still;
  EXPECT_GT(naive_moving, 1000u);  // the naive test calls a fifth or more of them moving
}

TEST(MovingDetection, FindsSlowQuantizedMotionTheNaiveTestMostlyMisses) {
  // A ramp of 2 deg/s sampled at 1 kHz through a 0.025 deg encoder moves one count per
  // 12.5 samples: the naive difference is zero for 92 % of the moving samples.
  const double q = 0.025;
  std::vector<double> t, u;
  for (int k = 0; k < 6000; ++k) {
    t.push_back(k * 1e-3);
    const double x = t.back() < 2.0 ? 0.0 : (t.back() < 4.0 ? 2.0 * (t.back() - 2.0) : 4.0 - 2.0 * (t.back() - 4.0));
    u.push_back(testing::quantize(x, q));
  }
  MovingOptions o;
  o.window_s = 0.1;
  const auto d = detect_moving(t, u, o);
  std::size_t up_inside = 0, down_inside = 0, still_inside = 0;
  for (std::size_t k = 0; k < t.size(); ++k) {
    const double x = t[k];
    if (x > 2.1 && x < 3.9) up_inside += d.motion[k] == Motion::up;
    if (x > 4.1 && x < 5.9) down_inside += d.motion[k] == Motion::down;
    if (x < 1.9) still_inside += d.motion[k] == Motion::still;
  }
  EXPECT_EQ(up_inside, 1799u);
  EXPECT_EQ(down_inside, 1799u);
  EXPECT_EQ(still_inside, 1900u);
  const auto naive = naive_motion(u);
  std::size_t naive_up = 0;
  for (std::size_t k = 0; k < t.size(); ++k) naive_up += t[k] > 2.1 && t[k] < 3.9 && naive[k] == Motion::up;
  EXPECT_LT(naive_up, 200u);
}

TEST(MovingDetection, ExplicitThresholdAndWindowAreUsed) {
  std::vector<double> t, u;
  for (int k = 0; k < 100; ++k) {
    t.push_back(k * 0.01);
    u.push_back(0.5 * t.back());
  }
  MovingOptions o;
  o.threshold = 0.6;
  o.window_s = 0.1;
  o.trim_s = 0.0;
  auto d = detect_moving(t, u, o);
  EXPECT_FALSE(d.auto_threshold);
  EXPECT_EQ(d.up, 0u);  // 0.5/s is below 0.6/s
  o.threshold = 0.4;
  d = detect_moving(t, u, o);
  EXPECT_EQ(d.up, 100u);
  EXPECT_DOUBLE_EQ(d.window_s, 0.1);
}

TEST(MovingDetection, TrimsEachRunSoThePlateauBeforeAMotionIsNotCounted) {
  // Still until 1 s, then a ramp. The centred window sees the ramp up to W/2 early, so
  // untrimmed, samples on the plateau count as moving; trimmed by W/2, none does.
  std::vector<double> t, u;
  for (int k = 0; k < 2000; ++k) {
    t.push_back(k * 1e-3);
    u.push_back(t.back() < 1.0 ? 0.0 : 3.0 * (t.back() - 1.0));
  }
  MovingOptions o;
  o.window_s = 0.04;
  o.threshold = 0.3;
  o.trim_s = 0.0;
  const auto raw = detect_moving(t, u, o);
  std::size_t early = 0;
  for (std::size_t k = 0; k < t.size(); ++k) early += t[k] < 1.0 && raw.motion[k] == Motion::up;
  EXPECT_GT(early, 10u);
  o.trim_s = -1.0;  // auto: W/2
  const auto trimmed = detect_moving(t, u, o);
  EXPECT_DOUBLE_EQ(trimmed.trim_s, 0.02);
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 1.0) {
      ASSERT_EQ(trimmed.motion[k], Motion::still) << t[k];
    }
  }
  EXPECT_GT(trimmed.up, 900u);
}

/// The classification as first written: every rate the direct local-line slope
/// (local_slope), compared with the threshold, then each run trimmed sample by sample.
std::vector<Motion> reference_motion(const std::vector<double>& t, const std::vector<double>& u, double window_s,
                                     double threshold, double trim_s) {
  const auto rate = local_slope(t, u, window_s);
  std::vector<Motion> m(t.size());
  for (std::size_t k = 0; k < t.size(); ++k)
    m[k] = rate[k] > threshold ? Motion::up : (rate[k] < -threshold ? Motion::down : Motion::still);
  for (std::size_t k = 0; k < t.size();) {
    std::size_t e = k + 1;
    while (e < t.size() && m[e] == m[k]) ++e;
    if (m[k] != Motion::still)
      for (std::size_t j = k; j < e; ++j)
        if (t[j] < t[k] + trim_s || t[j] > t[e - 1] - trim_s) m[j] = Motion::still;
    k = e;
  }
  return m;
}

TEST(MovingDetection, FastSlopesClassifyExactlyAsTheDirectSlopeOnAnyThreadCount) {
  // detect_moving slides the window sums (O(1) per sample) and recomputes the direct
  // slope wherever a rate is within its rounding bound of the threshold. On a uniform
  // 1 kHz grid with a 0.025 quantum, 25-sample windows and threshold 1.0 (the benchmark's
  // setting) many rates are exactly 52 * 0.025 / 1.3 = 1.0 up to rounding: the ties must
  // fall as the direct slope has them, so the motion is identical, sample for sample.
  // (Below 2^21 samples every rate is direct anyway: the 95th percentile takes them all.
  // Here about 400 ties would fall the other way without the recomputation.)
  std::vector<double> t, u;
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 0.004);
  for (int k = 0; k < 2200000; ++k) {
    t.push_back(k * 1e-3);
    u.push_back(testing::quantize(0.8 * testing::multisine(t.back()) + noise(rng), 0.025));
  }
  auto uneven = testing::simulate_log({});  // 500 Hz +- 30 % jitter, auto window and threshold
  const auto ref = reference_motion(t, u, 0.025, 1.0, 0.0125);
  const auto slope = local_slope(t, u, 0.025);
  for (int threads : {1, 2}) {
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    MovingOptions o;
    o.window_s = 0.025;
    o.threshold = 1.0;
    const auto d = detect_moving(t, u, o);
    EXPECT_TRUE(d.motion == ref) << threads << " threads";
    double worst = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) worst = std::max(worst, std::abs(d.rate[k] - slope[k]));
    EXPECT_LT(worst, 1e-9);

    const auto a = detect_moving(uneven.t, uneven.u);
    const auto sa = local_slope(uneven.t, uneven.u, a.window_s);
    std::vector<double> speed;
    for (double r : sa) speed.push_back(std::abs(r));
    std::nth_element(speed.begin(), speed.begin() + static_cast<std::ptrdiff_t>(0.95 * double(speed.size() - 1)),
                     speed.end());
    EXPECT_EQ(a.speed_p95, speed[static_cast<std::size_t>(0.95 * double(speed.size() - 1))]);  // bit for bit
    EXPECT_TRUE(a.motion == reference_motion(uneven.t, uneven.u, a.window_s, a.threshold, a.trim_s));
  }
}

TEST(MovingDetection, RejectsBadOptionsAndData) {
  MovingOptions o;
  o.threshold_factor = 0.0;
  EXPECT_THROW(o.validate(), FieldError);
  o = {};
  o.window_s = -1.0;
  EXPECT_THROW(o.validate(), FieldError);
  o = {};
  o.relative_threshold = 1.0;
  EXPECT_THROW(o.validate(), FieldError);
  EXPECT_THROW((void)detect_moving(std::vector<double>{0.0, 1.0, 1.0}, std::vector<double>{0.0, 1.0, 2.0}), DataError);  // time not increasing
  EXPECT_THROW((void)detect_moving(std::vector<double>{0.0, 1.0}, std::vector<double>{0.0, 1.0}), DataError);            // too short
  EXPECT_THROW((void)detect_moving(std::vector<double>{0.0, 1.0, 2.0}, std::vector<double>{0.0, 1.0}), DataError);       // lengths
}

}  // namespace
}  // namespace cablelash
