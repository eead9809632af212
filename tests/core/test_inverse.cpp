#include "cablelash/core/inverse.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/trajectory.hpp"

using namespace cablelash;

namespace {
const BacklashParams kParams{0.8, 2.5, -1.5};  // width 4

InverseResult run(InverseKind kind, const SampledTrajectory& s, double omega = 50.0, double k = 1.0) {
  InverseOptions o;
  o.kind = kind;
  o.omega = omega;
  o.k = k;
  return compute_inverse(kParams, s.t, s.value, o);
}
}  // namespace

TEST(Inverse, NoneIsTheConstantGainAroundTheBandsCentre) {
  // The best linear map without backlash compensation: v = u_d / m + (c_r + c_l) / 2.
  const auto s = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 100.0, 5.0);
  const auto r = run(InverseKind::none, s);
  for (std::size_t k = 0; k < s.t.size(); ++k) EXPECT_DOUBLE_EQ(r.v[k], s.value[k] / 0.8 + 0.5);
  EXPECT_TRUE(r.u_s.empty());
}

TEST(Inverse, NonesSteadyStateErrorIsHalfTheBandWidth) {
  // A device with a rest angle (the catheter's band lies at -3.57 .. -4.31 mm, off 0):
  // through B, moving up u = m (v - c_r) = u_d - m (c_r - c_l) / 2, moving down
  // u = u_d + m (c_r - c_l) / 2, so |u_d - u| is m (c_r - c_l) / 2 wherever the output
  // slides, and at most that in between (the output held inside the band).
  const BacklashParams device{2.7, -3.57, -4.31};
  const double half = device.m * (device.c_r - device.c_l) / 2.0;  // [output unit] 0.999
  const auto s = sample_trajectory(parse_trajectory("sine:amp=30,freq=0.1,offset=10"), 1000.0, 30.0);
  InverseOptions o;
  o.kind = InverseKind::none;
  const InverseResult r = compute_inverse(device, s.t, s.value, o);
  const std::vector<double> u = apply_backlash(device, r.v, s.value.front());
  double max_error = 0.0;
  std::size_t sliding = 0;
  for (std::size_t k = 1; k < s.t.size(); ++k) {
    if (s.t[k] < 10.0) continue;  // after the first cycle: the steady state
    const double e = s.value[k] - u[k];
    max_error = std::max(max_error, std::abs(e));
    if (u[k] != u[k - 1]) {  // sliding: the error is the half width, its sign the direction's
      EXPECT_NEAR(e, u[k] > u[k - 1] ? half : -half, 1e-9) << "t = " << s.t[k];
      ++sliding;
    }
  }
  EXPECT_NEAR(max_error, half, 1e-9);
  EXPECT_GT(sliding, 15000u) << "the output slides most of the time";
  // The old baseline v = u_d / m carried the band's centre as an error of its own.
  std::vector<double> v_gain(s.value.size());
  for (std::size_t k = 0; k < v_gain.size(); ++k) v_gain[k] = s.value[k] / device.m;
  const std::vector<double> u_gain = apply_backlash(device, v_gain, s.value.front());
  double gain_error = 0.0;
  for (std::size_t k = 0; k < s.t.size(); ++k)
    if (s.t[k] >= 10.0) gain_error = std::max(gain_error, std::abs(s.value[k] - u_gain[k]));
  EXPECT_NEAR(gain_error, half + device.m * 3.94, 1e-9) << "offset m (c_r + c_l) / 2 on top";
}

TEST(Inverse, ExactSwitchesOffsetWithDirectionAndHoldsWhenStill) {
  // Up, still, down, still, up: u_s = c_r, c_r (held), c_l, c_l (held), c_r.
  const std::vector<double> t{0, 1, 2, 3, 4, 5, 6};
  const std::vector<double> u_d{0, 1, 1, 0.5, 0.5, 0.5, 2};
  InverseOptions o;
  o.kind = InverseKind::exact;
  const auto r = compute_inverse(kParams, t, u_d, o);
  const std::vector<double> expected_us{2.5, 2.5, 2.5, -1.5, -1.5, -1.5, 2.5};
  const std::vector<std::int8_t> expected_dir{1, 1, 0, -1, 0, 0, 1};
  for (std::size_t k = 0; k < t.size(); ++k) {
    EXPECT_EQ(r.u_s[k], expected_us[k]) << k;
    EXPECT_EQ(r.direction[k], expected_dir[k]) << k;
    EXPECT_DOUBLE_EQ(r.v[k], u_d[k] / 0.8 + expected_us[k]) << k;
  }
}

TEST(Inverse, DeadBandTreatsSmallChangesAsStill) {
  const std::vector<double> t{0, 1, 2, 3};
  const std::vector<double> u_d{0, 1, 0.99, 0.2};
  InverseOptions o;
  o.kind = InverseKind::exact;
  o.dead_band = 0.05;
  const auto r = compute_inverse(kParams, t, u_d, o);
  EXPECT_EQ(r.direction[2], 0);
  EXPECT_EQ(r.u_s[2], 2.5) << "a jitter inside the dead band must not switch the offset";
  EXPECT_EQ(r.u_s[3], -1.5);
}

TEST(Inverse, SmoothApproachesExactAsOmegaGrows) {
  // Each switch of u_s by the width W is followed by the filter's step error; for
  // zeta = 1 its integral is W * 2 / omega (closed form of the integral of
  // e^{-w t}(1 + w t)). So the L1 distance to the exact command falls like 1/omega.
  const auto s = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.5"), 20000.0, 4.0);
  const auto exact = run(InverseKind::exact, s);
  int switches = 0;
  for (std::size_t k = 1; k < exact.u_s.size(); ++k) switches += exact.u_s[k] != exact.u_s[k - 1];
  ASSERT_EQ(switches, 4);  // turns at 0.5, 1.5, 2.5, 3.5 s
  for (double omega : {20.0, 100.0, 500.0}) {
    const auto smooth = run(InverseKind::smooth, s, omega);
    double l1 = 0.0, peak = 0.0;
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      const double d = std::abs(smooth.v[k] - exact.v[k]);
      l1 += d / 20000.0;
      peak = std::max(peak, d);
    }
    EXPECT_NEAR(l1, switches * 4.0 * 2.0 / omega, 0.02 * switches * 4.0 * 2.0 / omega) << "omega " << omega;
    EXPECT_LE(peak, 4.0 + 1e-9) << "the smooth command never leaves the exact one's band";
  }
}

TEST(Inverse, ZhouWeightsTendToTheIndicatorsForLargeGainAndToOneHalfForSmall) {
  const auto s = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 100.0, 10.0);
  const auto sharp = run(InverseKind::zhou, s, 50.0, 1e4);
  const auto exact = run(InverseKind::exact, s);
  const auto flat = run(InverseKind::zhou, s, 50.0, 1e-9);
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    if (exact.direction[k] > 0) {
      EXPECT_NEAR(sharp.chi_r[k], 1.0, 1e-9);
    }
    if (exact.direction[k] < 0) {
      EXPECT_NEAR(sharp.chi_r[k], 0.0, 1e-9);
    }
    if (exact.direction[k] != 0) {
      EXPECT_NEAR(sharp.v[k], exact.v[k], 1e-8);
    }
    EXPECT_NEAR(flat.chi_r[k], 0.5, 1e-6);
    EXPECT_NEAR(flat.v[k], s.value[k] / 0.8 + 0.5, 1e-5);  // (c_r + c_l) / 2 = 0.5
  }
}

TEST(Inverse, ZhouRateUsesTheTimeStepOfNonUniformSamples) {
  // Same increments, different steps: the rate (and so chi_r) must differ.
  const std::vector<double> t{0, 0.1, 1.1};
  const std::vector<double> u_d{0, 0.1, 0.2};
  InverseOptions o;
  o.kind = InverseKind::zhou;
  o.k = 1.0;
  const auto r = compute_inverse(kParams, t, u_d, o);
  EXPECT_NEAR(r.chi_r[1], 0.5 * (1 + std::tanh(1.0)), 1e-12);  // rate 1 /s
  EXPECT_NEAR(r.chi_r[2], 0.5 * (1 + std::tanh(0.1)), 1e-12);  // rate 0.1 /s
}

TEST(Inverse, BadInputsAreRefused) {
  InverseOptions o;
  o.kind = InverseKind::smooth;
  o.zeta = -1;
  EXPECT_THROW((void)compute_inverse(kParams, {0, 1}, {0, 1}, o), FieldError);
  o.zeta = 1;
  EXPECT_THROW((void)compute_inverse(kParams, {0}, {0}, o), DataError);
  EXPECT_THROW((void)compute_inverse(kParams, {0, 1, 1}, {0, 1, 2}, o), DataError);
  EXPECT_THROW((void)compute_inverse({-1, 0, 0}, {0, 1}, {0, 1}, o), DataError);
  EXPECT_THROW((void)parse_inverse_kind("fancy"), FieldError);
  EXPECT_EQ(parse_inverse_kind("zhou"), InverseKind::zhou);
}
