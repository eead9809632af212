#include "cablelash/identify/joint_fit.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/identify/identify_log.hpp"
#include "cablelash/identify/rate_pi_fit.hpp"  // RatePiFitOptions: the grid
#include "shared_data.hpp"

using namespace cablelash;

namespace {

const PiParams kTruth{{0.0, 0.3, 0.6, 0.9}, {0.5, 1.0, 0.7, 0.3}, 0.0, 0.0};

/// A log of kTruth at offset d: the plays at rest at the first input (as the fit starts
/// them), input A sin(2 pi f t) + c at 200 Hz for `periods` periods.
JointLog pi_log(const std::string& name, double d, double amplitude, double f, double centre, int periods) {
  PiParams p = kTruth;
  p.offset = d;
  const PiModel model(p);
  JointLog l{name, {}, {}, {}};
  for (int k = 0; k * 0.005 * f < periods; ++k) {
    l.t.push_back(0.005 * k);
    l.v.push_back(centre + amplitude * std::sin(2.0 * std::numbers::pi * f * l.t.back()));
  }
  HysteresisState rest;
  rest.memory.assign(p.thresholds.size(), l.v.front());
  rest.v = l.v.front();
  l.u = model.apply(l.v, rest);
  return l;
}

JointFitOptions given_thresholds() {
  JointFitOptions o;
  o.spec = ModelSpec::parse("pi");
  o.thresholds = kTruth.thresholds;
  return o;
}

}  // namespace

// Three sessions of one PI, each at its own rest angle: the joint fit is the PI's shape
// exactly and each log's own offset; the file's offset is their mean.
TEST(JointFit, SessionsOfOnePiAtOwnOffsetsGiveItsShapeAndEachOffset) {
  const std::vector<JointLog> logs{pi_log("a", 2.0, 2.0, 0.5, 0.0, 6), pi_log("b", 5.0, 1.5, 0.8, 0.3, 8),
                                   pi_log("c", -1.0, 2.5, 0.3, -0.2, 5)};
  const JointFit f = fit_joint_pi({&logs[0], &logs[1], &logs[2]}, given_thresholds());
  ASSERT_NE(f.file.pi(), nullptr);
  for (std::size_t i = 0; i < kTruth.weights.size(); ++i) EXPECT_NEAR(f.file.pi()->weights[i], kTruth.weights[i], 1e-9) << i;
  EXPECT_NEAR(f.fit.offsets[0], 2.0, 1e-9);
  EXPECT_NEAR(f.fit.offsets[1], 5.0, 1e-9);
  EXPECT_NEAR(f.fit.offsets[2], -1.0, 1e-9);
  EXPECT_NEAR(f.file.pi()->offset, 2.0, 1e-9);  // (2 + 5 - 1) / 3
  EXPECT_LT(f.rms, 1e-9);
  // One offset for all: the same logs cannot be fitted exactly by one shape and one offset.
  JointFitOptions shared = given_thresholds();
  shared.shared_offset = true;
  const JointFit g = fit_joint_pi({&logs[0], &logs[1], &logs[2]}, shared);
  EXPECT_EQ(g.fit.offsets[0], g.fit.offsets[1]);
  EXPECT_EQ(g.fit.offsets[1], g.fit.offsets[2]);
  EXPECT_GT(g.rms, 0.1);
}

// With one segment the joint machinery is fit_pi itself, bit for bit.
TEST(JointFit, OneSegmentIsTheSingleLogFitBitForBit) {
  const JointLog l = pi_log("a", 2.0, 2.0, 0.5, 0.0, 6);
  PiFitOptions o;
  const PiFitResult plain = fit_pi(l.v, l.u, o);
  o.segments = {0};
  const PiFitResult seg = fit_pi(l.v, l.u, o);
  EXPECT_EQ(plain.params.weights, seg.params.weights);
  EXPECT_EQ(plain.params.offset, seg.params.offset);
  EXPECT_EQ(plain.offset_error, seg.offset_error);
  EXPECT_EQ(plain.weight_errors, seg.weight_errors);
}

// Left out one at a time: with one rest angle for all the others' fit is the PI, so every
// log left out is reproduced (any offset mode); with rest angles apart, fixed leaves each
// log's distance from the others' mean as its mean error, and track removes it.
TEST(JointFit, LeaveOneOutReproducesSessionsOfOnePiAndTrackRemovesTheirDrift) {
  std::vector<JointLog> same{pi_log("a", 1.0, 2.0, 0.5, 0.0, 6), pi_log("b", 1.0, 1.5, 0.8, 0.3, 8),
                             pi_log("c", 1.0, 2.5, 0.3, -0.2, 5)};
  for (const char* mode : {"fixed", "track", "first:1"})
    for (const LeftOut& l : leave_one_out(same, given_thresholds(), OffsetMode::parse(mode), 1))
      EXPECT_LT(l.score.rms, 1e-8) << mode << " " << l.log;
  std::vector<JointLog> apart{pi_log("a", 2.0, 2.0, 0.5, 0.0, 10), pi_log("b", 5.0, 1.5, 0.8, 0.3, 16),
                              pi_log("c", 0.0, 2.5, 0.3, -0.2, 6)};
  const std::vector<LeftOut> fixed = leave_one_out(apart, given_thresholds(), OffsetMode::parse("fixed"), 1);
  const std::vector<LeftOut> track = leave_one_out(apart, given_thresholds(), OffsetMode::parse("track"), 2);
  const double others_mean[] = {2.5, 1.0, 3.5};  // of the other two logs' offsets
  const double own[] = {2.0, 5.0, 0.0};
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_NEAR(fixed[i].fit_offset, others_mean[i], 1e-9);
    // The error is the offsets' difference (the start from the log's first output bends
    // only the first cycle of the 6 to 16).
    const double diff = others_mean[i] - own[i];
    EXPECT_NEAR(fixed[i].score.mean, diff, 0.05 * std::abs(diff)) << i;
    EXPECT_NEAR(fixed[i].score.rms, std::abs(diff), 0.1 * std::abs(diff)) << i;
    EXPECT_LT(track[i].score.rms, 0.1 * fixed[i].score.rms) << i;
  }
  const auto [mean, worst] = mean_and_worst(track);
  EXPECT_LE(mean, worst);
}

namespace {

/// A session of one rate PI written out here (not RatePiModel): thresholds
/// r_i (1 + (beta/s) rho_k), rho_k = |v_{k-1} - v_{k-1-W}| / (W dt) with the inputs before
/// the series at v_0, the plays at rest at the first input; input A sin(2 pi f t) at 500 Hz.
JointLog rate_pi_log(const std::string& name, double gain_per_rate, double amplitude, double f, int periods) {
  const double dt = 0.002;
  const std::size_t W = 25;  // 0.05 s, the default window
  JointLog l{name, {}, {}, {}};
  for (int k = 0; k * dt * f < periods; ++k) {
    l.t.push_back(dt * k);
    l.v.push_back(amplitude * std::sin(2.0 * std::numbers::pi * f * l.t.back()));
  }
  std::vector<double> z(kTruth.thresholds.size(), l.v.front());
  for (std::size_t k = 0; k < l.v.size(); ++k) {
    const double older = k >= W + 1 ? l.v[k - 1 - W] : l.v.front(), newer = k >= 1 ? l.v[k - 1] : l.v.front();
    const double rho = std::abs(newer - older) / (static_cast<double>(W) * dt);
    double u = 2.0;  // the offset [output unit]
    for (std::size_t i = 0; i < z.size(); ++i) {
      const double r = kTruth.thresholds[i] * (1.0 + gain_per_rate * rho);
      z[i] = std::clamp(z[i], l.v[k] - r, l.v[k] + r);
      u += kTruth.weights[i] * z[i];
    }
    l.u.push_back(u);
  }
  return l;
}

}  // namespace

// With two or more logs the joint rate PI chooses its gain by a leave-one-log-out within
// them: on three sessions of one rate PI at 0.3, 0.5 and 0.8 Hz every log is the truth's
// at the truth's gain, so that is where the mean left-out rms is least. With one log it is
// the rolling origin within it (as fit_rate_pi), which finds the same gain here.
TEST(JointFit, RateGainIsChosenByLeavingEachLogOutAndWithOneLogByTheRollingOrigin) {
  const double gain_per_rate = 0.15;  // [1 / (input unit / s)] beta / s
  const std::vector<JointLog> logs{rate_pi_log("a", gain_per_rate, 2.0, 0.3, 5),
                                   rate_pi_log("b", gain_per_rate, 1.5, 0.5, 6),
                                   rate_pi_log("c", gain_per_rate, 2.5, 0.8, 8)};
  JointFitOptions o = given_thresholds();
  o.spec = ModelSpec::parse("pi:rate");
  const JointFit f = fit_joint_pi({&logs[0], &logs[1], &logs[2]}, o);
  EXPECT_EQ(f.rate_gain_rule, "leave-one-log-out");
  const RatePiParams* p = f.file.rate_pi();
  ASSERT_NE(p, nullptr);
  EXPECT_NEAR(p->rate_gain / p->rate_scale, gain_per_rate, 1e-3 * gain_per_rate);
  for (std::size_t i = 0; i < kTruth.weights.size(); ++i) EXPECT_NEAR(p->pi.weights[i], kTruth.weights[i], 1e-3) << i;
  EXPECT_LT(f.selection_rms, 1e-3);  // the mean left-out rms [output unit] at the chosen gain
  EXPECT_GT(f.search.size(), RatePiFitOptions{}.rate_gains.size());  // the grid, then golden section

  const JointFit one = fit_joint_pi({&logs[1]}, o);
  EXPECT_EQ(one.rate_gain_rule, "rolling-origin");
  const RatePiParams* q = one.file.rate_pi();
  ASSERT_NE(q, nullptr);
  EXPECT_NEAR(q->rate_gain / q->rate_scale, gain_per_rate, 1e-3 * gain_per_rate);
}

// Issue 25's done-when: the joint ten-play PI left out one catheter log at a time, its
// offset tracked over one input period, is within the issue's bounds (each log <= 0.65 deg,
// mean <= 0.57); the independent figures (0.51, 0.49, 0.52, 0.57, 0.64) are met by the
// numpy/scipy reference (tests/identify/joint_pi_reference.py, test
// identify.joint_pi_reference), which also checks the tool's numbers to 1e-6 deg. The joint
// rate PI, its gain chosen by leave-one-log-out within the fitted logs, is checked against
// the numpy reference of tests/reference/ and beats the PI on every log (docs/models.md).
TEST(JointCatheter, PiLeftOutWithTrackedOffsetIsWithinTheIssuesBounds) {
  const std::string dir = cablelash::testing::shared_file("data/tendon-catheter/");
  CABLELASH_SKIP_WITHOUT(dir + "data_1_1.csv");
  std::vector<JointLog> logs;
  for (int i = 1; i <= 5; ++i) {
    IdentifyRequest r;
    r.log = dir + "data_1_" + std::to_string(i) + ".csv";
    r.input_column = "Tendon Disp.";
    r.output_column = "Angle x";
    const LoggedSeries s = read_identify_log(r);
    logs.push_back({r.log, s.t, s.v, s.u});
  }
  JointFitOptions o;
  o.spec = ModelSpec::parse("pi");
  const std::vector<LeftOut> pi = leave_one_out(logs, o, OffsetMode::parse("track"));
  for (const LeftOut& l : pi) {
    EXPECT_LE(l.score.rms, 0.65) << l.log;
    EXPECT_LT(std::abs(l.score.mean), 0.1) << l.log;  // the offset is tracked: what is left is shape
  }
  const auto [mean, worst] = mean_and_worst(pi);
  EXPECT_LE(mean, 0.57);
  EXPECT_LE(worst, 0.65);
  o.spec = ModelSpec::parse("pi:rate");
  const std::vector<LeftOut> rate = leave_one_out(logs, o, OffsetMode::parse("track"));
  const auto [rate_mean, rate_worst] = mean_and_worst(rate);
  // The rate PI's gain chosen by a leave-one-log-out within the four fitted logs: the
  // numpy/scipy reference's figures (tests/reference/richer_pi_reference.py, its gain
  // refined between the grid's points by scipy's Brent search; the study's coarse grid
  // alone gives 0.384, 0.362, 0.360, 0.374, 0.408). 0.003 deg: the two searches stop at
  // slightly different gains of a flat criterion and the tool's slope is over the log's
  // mean period (measured within 0.001 deg of the reference on every log).
  const double reference[] = {0.3691, 0.3483, 0.3451, 0.3705, 0.3994};
  for (std::size_t i = 0; i < logs.size(); ++i) {
    std::cout << "  " << logs[i].name << ": pi " << pi[i].score.rms << ", pi:rate " << rate[i].score.rms << " deg\n";
    EXPECT_NEAR(rate[i].score.rms, reference[i], 0.003) << logs[i].name;
    // The joint rate PI beats the PI on every log left out (by 0.15-0.23 deg).
    EXPECT_LT(rate[i].score.rms, pi[i].score.rms - 0.1) << logs[i].name;
  }
  EXPECT_LT(rate_mean, mean - 0.15);  // the reference's 0.366 against 0.545 deg
  std::cout << "  mean pi " << mean << ", pi:rate " << rate_mean << "; worst " << worst << ", " << rate_worst << "\n";
  ::testing::Test::RecordProperty("pi_mean_rms", std::to_string(mean));
  ::testing::Test::RecordProperty("rate_pi_mean_rms", std::to_string(rate_mean));
}
