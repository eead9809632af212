// Tests of identification: simulated logs with known parameters (quantized, noisy,
// unevenly sampled), references computed another way (normal equations in Eigen), the
// measured catheter log, and the errors for data that cannot identify a parameter.
#include "cablelash/identify/identify.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "error_message.hpp"

#include "cablelash/io/csv_reader.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/identify/rls.hpp"
#include "log_simulation.hpp"
#include "shared_data.hpp"

namespace cablelash {
namespace {

using testing::LogSpec;
using testing::simulate_log;

using testing::data_error;

TEST(IdentifyBatch, RecoversKnownParametersFromAQuantizedNoisyLog) {
  // Output quantized to 0.025 deg, motor to 0.026 deg, noise 0.004 deg, 500 Hz +- 30 %.
  const LogSpec spec;
  const auto log = simulate_log(spec);
  const auto r = identify_batch(log.t, log.v, log.u);
  EXPECT_NEAR(r.params.m / spec.m - 1.0, 0.0, 0.005);
  EXPECT_NEAR(r.params.c_r, spec.c_r, 0.05);
  EXPECT_NEAR(r.params.c_l, spec.c_l, 0.05);
  EXPECT_NEAR(r.quantization, 0.025, 1e-9);
  EXPECT_GT(r.moving_up, 1000u);
  EXPECT_GT(r.moving_down, 1000u);
  // Simulated with these parameters, B reproduces the log to about its quantization.
  EXPECT_LT(r.fit.rms_simulation, 0.03);
  EXPECT_GT(r.fit.rms_linear, 10.0 * r.fit.rms_simulation);
  ASSERT_TRUE(r.has_errors);
  EXPECT_GT(r.errors.m, 0.0);
}

TEST(IdentifyBatch, TheNaiveDifferenceTestMissesTheOffsets) {
  // Same log, motion taken as the sign of u_k - u_{k-1}: quantum flicker in the dead
  // band counts as motion, and the offsets come out tenths of a degree off.
  const LogSpec spec;
  const auto log = simulate_log(spec);
  const auto naive = fit_regression(log.v, log.u, naive_motion(log.u));
  const double worst = std::max(std::abs(naive.params.c_r - spec.c_r), std::abs(naive.params.c_l - spec.c_l));
  EXPECT_GT(worst, 0.2);
  const auto good = identify_batch(log.t, log.v, log.u);
  EXPECT_LT(std::max(std::abs(good.params.c_r - spec.c_r), std::abs(good.params.c_l - spec.c_l)), 0.05);
}

TEST(IdentifyBatch, CeresSolutionAndErrorsEqualTheNormalEquations) {
  // Reference: A = [v, X_r, X_l] on the moving samples, theta = (A^T A)^-1 A^T u,
  // cov = s^2 (A^T A)^-1 with s^2 = RSS / (n - 3); c = -a / m by the delta method.
  LogSpec spec;
  spec.noise_deg = 0.05;
  const auto log = simulate_log(spec);
  const auto d = detect_moving(log.t, log.u);
  Eigen::Matrix3d AtA = Eigen::Matrix3d::Zero();
  Eigen::Vector3d Atu = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    if (d.motion[k] == Motion::still) continue;
    const bool up = d.motion[k] == Motion::up;
    const Eigen::Vector3d a(log.v[k], up ? 1.0 : 0.0, up ? 0.0 : 1.0);
    AtA += a * a.transpose();
    Atu += a * log.u[k];
    ++n;
  }
  const Eigen::Vector3d th = AtA.ldlt().solve(Atu);
  double rss = 0.0;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    if (d.motion[k] == Motion::still) continue;
    const bool up = d.motion[k] == Motion::up;
    const double e = log.u[k] - (th[0] * log.v[k] + (up ? th[1] : th[2]));
    rss += e * e;
  }
  const Eigen::Matrix3d C = rss / static_cast<double>(n - 3) * AtA.inverse();
  const Eigen::Vector3d gr(th[1] / (th[0] * th[0]), -1.0 / th[0], 0.0);

  const auto r = identify_batch(log.t, log.v, log.u);
  EXPECT_NEAR(r.params.m, th[0], 1e-9 * th[0]);
  EXPECT_NEAR(r.params.c_r, -th[1] / th[0], 1e-8);
  EXPECT_NEAR(r.params.c_l, -th[2] / th[0], 1e-8);
  ASSERT_TRUE(r.has_errors);
  EXPECT_NEAR(r.errors.m, std::sqrt(C(0, 0)), 1e-6 * std::sqrt(C(0, 0)));
  EXPECT_NEAR(r.errors.c_r, std::sqrt(gr.dot(C * gr)), 1e-6 * std::sqrt(gr.dot(C * gr)));
  EXPECT_EQ(r.moving_up + r.moving_down, n);
  EXPECT_GT(r.solver.iterations, 0);  // Ceres did the solving, from the constant-gain start
}

TEST(IdentifyBatch, RobustLossResistsOutliers) {
  LogSpec spec;
  auto log = simulate_log(spec);
  // One sample in 50 replaced by a wild value (a tracker dropout), 3 deg off.
  std::mt19937_64 rng(5);
  for (std::size_t k = 0; k < log.u.size(); k += 50) log.u[k] += (rng() % 2 ? 3.0 : -3.0);
  BatchOptions plain;
  plain.moving.threshold = 1.0;  // the outliers would otherwise inflate the noise estimate
  BatchOptions robust = plain;
  robust.loss = RobustLoss::parse("huber:0.05");
  const auto a = identify_batch(log.t, log.v, log.u, plain);
  const auto b = identify_batch(log.t, log.v, log.u, robust);
  const auto err = [&](const IdentificationResult& r) {
    return std::max(std::abs(r.params.c_r - spec.c_r), std::abs(r.params.c_l - spec.c_l));
  };
  EXPECT_LT(err(b), 0.05);
  EXPECT_LT(err(b), 0.5 * err(a));
  EXPECT_NEAR(b.params.m / spec.m, 1.0, 0.005);
  const auto c = identify_batch(log.t, log.v, log.u, [&] {
    auto o = plain;
    o.loss = RobustLoss::parse("cauchy:0.05");
    return o;
  }());
  EXPECT_LT(err(c), 0.05);
}

TEST(IdentifyBatch, ExactDataGivesExactParameters) {
  // Noise-free, unquantized: the regression holds exactly on moving samples.
  LogSpec spec;
  spec.noise_deg = 0.0;
  spec.output_quantum = 0.0;
  spec.motor_quantum = 0.0;
  const auto log = simulate_log(spec);
  const auto r = identify_batch(log.t, log.v, log.u);
  EXPECT_NEAR(r.params.m, spec.m, 1e-4);
  EXPECT_NEAR(r.params.c_r, spec.c_r, 1e-3);
  EXPECT_NEAR(r.params.c_l, spec.c_l, 1e-3);
}

TEST(IdentifyBatch, UnidentifiableDataNamesTheParameter) {
  std::vector<double> t, v, u_still, u_up, u_neg;
  for (int k = 0; k < 500; ++k) {
    t.push_back(k * 0.01);
    v.push_back(std::sin(t.back()));
    u_still.push_back(1.0);
    u_up.push_back(0.5 * t.back());
    u_neg.push_back(-2.0 * v.back());
  }
  EXPECT_NE(data_error([&] { (void)identify_batch(t, v, u_still); })
                .find("m, c_r and c_l cannot be identified: the output never moves"),
            std::string::npos);
  EXPECT_NE(data_error([&] { (void)identify_batch(t, v, u_up); }).find("c_l cannot be identified: the output never moves down"),
            std::string::npos);
  std::vector<double> u_down(u_up);
  for (double& x : u_down) x = -x;
  EXPECT_NE(data_error([&] { (void)identify_batch(t, v, u_down); }).find("c_r cannot be identified: the output never moves up"),
            std::string::npos);
  EXPECT_NE(data_error([&] { (void)identify_batch(t, v, u_neg); }).find("is not positive"), std::string::npos);
  const std::vector<double> v_const(t.size(), 2.0);
  std::vector<double> u_wave;
  for (double x : t) u_wave.push_back(std::sin(3.0 * x));
  EXPECT_NE(data_error([&] { (void)identify_batch(t, v_const, u_wave); }).find("m cannot be identified"),
            std::string::npos);
}

TEST(IdentifyOutputError, ImprovesTheSimulationFitAndKeepsTheParameters) {
  const LogSpec spec;
  const auto log = simulate_log(spec);
  const auto b = identify_batch(log.t, log.v, log.u);
  const auto o = identify_output_error(log.t, log.v, log.u);
  EXPECT_EQ(o.method, "output-error");
  EXPECT_LE(o.fit.rms_simulation, b.fit.rms_simulation + 1e-12);
  EXPECT_NEAR(o.params.m / spec.m, 1.0, 0.005);
  EXPECT_NEAR(o.params.c_r, spec.c_r, 0.05);
  EXPECT_NEAR(o.params.c_l, spec.c_l, 0.05);
}

TEST(IdentifyWindowed, FollowsAShrinkingBacklashAndResistsOutliers) {
  // Width shrinks from 2.5 to 1.3 deg over 60 s (viscoelastic creep, as in the paper's
  // polymer cables); tracker dropouts on top. A 6 s window lags by about 3 s of drift.
  LogSpec spec;
  spec.varying = [](double t, double& m, double& cr, double& cl) {
    m = 0.8;
    cr = 1.5 - 0.01 * t;
    cl = -1.0 + 0.01 * t;
  };
  auto log = simulate_log(spec);
  for (std::size_t k = 0; k < log.u.size(); k += 97) log.u[k] += 4.0;
  WindowedOptions o;
  o.window_s = 6.0;
  o.step_s = 1.0;
  o.batch.loss = RobustLoss::parse("huber:0.05");
  o.batch.moving.threshold = 1.0;
  const auto r = identify_windowed(log.t, log.v, log.u, o);
  const double t_end = log.t.back();
  EXPECT_NEAR(r.params.c_r, 1.5 - 0.01 * t_end, 0.06);
  EXPECT_NEAR(r.params.c_l, -1.0 + 0.01 * t_end, 0.06);
  EXPECT_NEAR(r.params.m, 0.8, 0.01);
  ASSERT_GE(r.trace.size(), 50u);
  // The first window sees the early, wide backlash.
  EXPECT_NEAR(r.trace.front().c_r - r.trace.front().c_l, 2.5 - 0.02 * 3.0, 0.1);
  EXPECT_GT(r.solver.solves, 50u);
}

TEST(Identify, ResultFileIsAParameterFileWithTheFit) {
  const auto log = simulate_log(LogSpec{});
  const auto r = identify_batch(log.t, log.v, log.u);
  IdentifySource s{"log.csv", "", "t", "v", "u", "deg", "deg", {{"loss", "none"}}};
  const auto doc = identification_to_json(r, s);
  const auto back = params_from_json(doc, "params.json");
  EXPECT_EQ(back.params.m, r.params.m);
  EXPECT_EQ(back.params.c_r, r.params.c_r);
  EXPECT_EQ(back.params.c_l, r.params.c_l);
  for (const char* k : {"standard_errors", "inputs", "samples", "fit", "method", "options", "solver", "moving_detection"})
    EXPECT_TRUE(doc.contains(k)) << k;
  EXPECT_EQ(doc["samples"]["total"], log.t.size());
  EXPECT_EQ(doc["fit"]["rms_simulation"], r.fit.rms_simulation);
  EXPECT_EQ(doc["inputs"]["columns"]["input"], "v");
  EXPECT_NO_THROW(require_finite_numbers(doc, "params.json"));
}

TEST(Identify, RobustLossSpelling) {
  EXPECT_EQ(RobustLoss::parse("huber:0.5").kind, RobustLoss::Kind::huber);
  EXPECT_EQ(RobustLoss::parse("cauchy:2").scale, 2.0);
  EXPECT_EQ(RobustLoss::parse("none").kind, RobustLoss::Kind::none);
  EXPECT_EQ(RobustLoss::parse("huber:0.5").describe(), "huber:0.5");
  EXPECT_THROW((void)RobustLoss::parse("tukey:1"), FieldError);
  EXPECT_THROW((void)RobustLoss::parse("huber"), FieldError);
  EXPECT_THROW((void)RobustLoss::parse("huber:-1"), FieldError);
  EXPECT_THROW((void)RobustLoss::parse("huber:x"), FieldError);
}

class Catheter : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string path = testing::shared_file("data/tendon-catheter/data_1_1.csv");
    CABLELASH_SKIP_WITHOUT(path);
    table_ = read_csv(path, {ColumnSelector::parse("Time"), ColumnSelector::parse("Tendon Disp."),
                             ColumnSelector::parse("Angle x")});
  }
  CsvTable table_;
};

TEST_F(Catheter, BatchAndOutputErrorBeatTheConstantGainLine) {
  // Acceptance (README of the data): line 3.2 deg; backlash by the paper's regression ~1.3 deg.
  const auto& t = table_.columns[0];
  const auto& v = table_.columns[1];
  const auto& u = table_.columns[2];
  const auto b = identify_batch(t, v, u);
  EXPECT_NEAR(b.fit.rms_linear, 3.2, 0.05);
  EXPECT_LE(b.fit.rms_simulation, 1.35);
  const auto o = identify_output_error(t, v, u);
  EXPECT_LE(o.fit.rms_simulation, 1.30);
  EXPECT_LE(o.fit.rms_simulation, b.fit.rms_simulation);
  RecordProperty("rms_simulation_batch", std::to_string(b.fit.rms_simulation));
  RecordProperty("rms_simulation_output_error", std::to_string(o.fit.rms_simulation));
}

}  // namespace
}  // namespace cablelash

namespace cablelash {
namespace {

// Units and offsets of a log do not change the fit (issue 10, item 8): both columns
// scaled by k and shifted by d give u' = k u + d, v' = k v + d, so u' = m (v' - c') with
// the same m and c' = k c + d - d / m. Compared within 1e-9 relative over k in
// 1e-6 ... 1e9 and d up to 1e6 of the log's units (the regression scales and centres
// internally).
TEST(IdentifyBatch, ResultsAreInvariantToUnitsAndOffsets) {
  LogSpec spec;
  spec.duration_s = 20.0;
  const auto log = testing::simulate_log(spec);
  const MovingDetection d = detect_moving(log.t, log.u, {});
  const auto ref = fit_regression(log.v, log.u, d.motion);
  const auto ref_full = identify_batch(log.t, log.v, log.u);
  for (const double k : {1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9})
    for (const double d_units : {0.0, 3600.0, -1e6, 1e6}) {
      // The offset in the scaled log's own units: 1e6 deg shifted at k = 1e-6 is 1 in
      // those units; an offset of 1e6 on data spanning 1e-5 keeps no digits to fit.
      const double off = k * d_units;
      std::vector<double> v = log.v, u = log.u;
      for (double& x : v) x = k * x + off;
      for (double& x : u) x = k * x + off;
      const auto r = fit_regression(v, u, d.motion);
      const double m = ref.params.m;
      auto expect_close = [&](double got, double want, double scale, const char* what) {
        EXPECT_LE(std::abs(got - want), 1e-9 * scale) << what << " at k = " << k << ", d = " << off << ": " << got
                                                      << " vs " << want;
      };
      expect_close(r.params.m, m, m, "m");
      const double c_scale = std::abs(k) * std::max(std::abs(ref.params.c_r), std::abs(ref.params.c_l)) +
                             std::abs(off - off / m);
      expect_close(r.params.c_r, k * ref.params.c_r + off - off / m, c_scale, "c_r");
      expect_close(r.params.c_l, k * ref.params.c_l + off - off / m, c_scale, "c_l");
      EXPECT_GE(r.solver.final_cost, 0.0);
      // The cost sums squared residuals of ~1e-2 from data rounded at ~1e-10 when offset by
      // 1e6: its own rounding is ~1e-9 relative, so it is held to 1e-8.
      expect_close(r.solver.final_cost, k * k * ref.solver.final_cost, 10.0 * k * k * ref.solver.final_cost,
                   "final_cost");
      ASSERT_TRUE(r.has_errors);
      EXPECT_LE(std::abs(r.errors.m - ref.errors.m), 1e-6 * ref.errors.m) << "k = " << k << ", d = " << off;
      // The whole default path (moving detection included) agrees too.
      const auto full = identify_batch(log.t, v, u);
      EXPECT_LE(std::abs(full.params.m - ref_full.params.m), 1e-9 * ref_full.params.m)
          << "identify_batch m at k = " << k << ", d = " << off;
    }
  // Data at 1e300 is not "an input that does not vary".
  std::vector<double> v = log.v, u = log.u;
  for (double& x : v) x *= 1e300;
  for (double& x : u) x *= 1e300;
  const auto huge = fit_regression(v, u, d.motion);
  EXPECT_NEAR(huge.params.m / ref.params.m, 1.0, 1e-9);
  // Its offsets and errors too (c = -a / m and the delta method through theta would
  // overflow: a^2 at 1e300 is not a double).
  EXPECT_NEAR(huge.params.c_r / (1e300 * ref.params.c_r), 1.0, 1e-9);
  EXPECT_NEAR(huge.params.c_l / (1e300 * ref.params.c_l), 1.0, 1e-9);
  ASSERT_TRUE(huge.has_errors);
  EXPECT_NEAR(huge.errors.m / ref.errors.m, 1.0, 1e-6);
  EXPECT_NEAR(huge.errors.c_r / (1e300 * ref.errors.c_r), 1.0, 1e-6);
  EXPECT_NEAR(huge.fit.rms_simulation / (1e300 * ref.fit.rms_simulation), 1.0, 1e-9);
}

/// The same log in other units and with an offset on both columns (u' = k u + d,
/// v' = k v + d), fitted by `fit(t, v, u)`: B commutes with that map, so m stays, and
/// u' = m (v' - c') gives c' = k c + d - d / m (backlash.hpp: u = m (v - c_r) moving up).
/// Reference: the fit at k = 1, d = 0, transformed by that map; costs scale with k^2, rms
/// and errors of c with k. `with_cost`: the method reports a cost (RLS does not);
/// `with_errors`: and standard errors (RLS with resets or forgetting does not).
template <class Fit>
void expect_invariant_to_units_and_offsets(Fit fit, bool with_cost, bool with_errors = true) {
  LogSpec spec;
  spec.duration_s = 10.0;
  const auto log = testing::simulate_log(spec);
  const IdentificationResult ref = fit(log.t, log.v, log.u);
  ASSERT_EQ(ref.has_errors, with_errors);
  const double m = ref.params.m;
  for (const double k : {1e-6, 1e-3, 1.0, 1e3, 1e6, 1e9})
    for (const double d_units : {0.0, 3600.0, -1e6, 1e6}) {
      const double off = k * d_units;  // in the scaled log's units, as for the batch fit
      std::vector<double> v = log.v, u = log.u;
      for (double& x : v) x = k * x + off;
      for (double& x : u) x = k * x + off;
      SCOPED_TRACE("k = " + std::to_string(k) + ", d = " + std::to_string(off));
      const IdentificationResult r = fit(log.t, v, u);
      auto expect_close = [&](double got, double want, double scale, const char* what) {
        EXPECT_LE(std::abs(got - want), 1e-9 * scale) << what << ": " << got << " vs " << want;
      };
      expect_close(r.params.m, m, m, "m");
      const double c_scale = k * std::max(std::abs(ref.params.c_r), std::abs(ref.params.c_l)) + std::abs(off - off / m);
      expect_close(r.params.c_r, k * ref.params.c_r + off - off / m, c_scale, "c_r");
      expect_close(r.params.c_l, k * ref.params.c_l + off - off / m, c_scale, "c_l");
      // Residuals of ~1e-2 against data rounded at 1e-16 of the offset: held to 1e-8 as above.
      if (with_cost) {
        expect_close(r.solver.final_cost, k * k * ref.solver.final_cost, 10.0 * k * k * ref.solver.final_cost,
                     "final_cost");
      }
      expect_close(r.fit.rms_simulation, k * ref.fit.rms_simulation, 10.0 * k * ref.fit.rms_simulation,
                   "rms_simulation");
      EXPECT_EQ(r.solver.iterations, ref.solver.iterations);
      EXPECT_EQ(r.solver.covariance_resets, ref.solver.covariance_resets);
      if (!r.trace.empty() || !ref.trace.empty()) {
        ASSERT_EQ(r.trace.size(), ref.trace.size());
        expect_close(r.trace.back().m, ref.trace.back().m, m, "trace m");
      }
      ASSERT_EQ(r.has_errors, with_errors);
      if (!with_errors) continue;
      EXPECT_LE(std::abs(r.errors.m - ref.errors.m), 1e-6 * ref.errors.m);
      // (With an offset, c's error gains a term d / m^2 sigma_m and its correlation.)
      if (off == 0.0) {
        EXPECT_LE(std::abs(r.errors.c_r - k * ref.errors.c_r), 1e-6 * k * ref.errors.c_r);
        EXPECT_LE(std::abs(r.errors.c_l - k * ref.errors.c_l), 1e-6 * k * ref.errors.c_l);
      }
    }
  // Data at 1e300 fits, with finite rms and errors (their squares would overflow).
  std::vector<double> v = log.v, u = log.u;
  for (double& x : v) x *= 1e300;
  for (double& x : u) x *= 1e300;
  SCOPED_TRACE("1e300");
  const IdentificationResult huge = fit(log.t, v, u);
  EXPECT_NEAR(huge.params.m / m, 1.0, 1e-9);
  EXPECT_NEAR(huge.params.c_r / (1e300 * ref.params.c_r), 1.0, 1e-9);
  EXPECT_NEAR(huge.params.c_l / (1e300 * ref.params.c_l), 1.0, 1e-9);
  EXPECT_NEAR(huge.fit.rms_simulation / (1e300 * ref.fit.rms_simulation), 1.0, 1e-9);
  EXPECT_NEAR(huge.fit.rms_linear / (1e300 * ref.fit.rms_linear), 1.0, 1e-9);
  // Its cost, ~1e596 deg^2, is beyond a double: infinite (not NaN), and the fit unaffected.
  if (with_cost) {
    EXPECT_EQ(huge.solver.final_cost, std::numeric_limits<double>::infinity());
  }
  ASSERT_EQ(huge.has_errors, with_errors);
  if (!with_errors) return;
  EXPECT_NEAR(huge.errors.m / ref.errors.m, 1.0, 1e-6);
  EXPECT_NEAR(huge.errors.c_r / (1e300 * ref.errors.c_r), 1.0, 1e-6);
}

TEST(IdentifyOutputError, ResultsAreInvariantToUnitsAndOffsets) {
  expect_invariant_to_units_and_offsets(
      [](const auto& t, const auto& v, const auto& u) {
        const auto r = identify_output_error(t, v, u);
        EXPECT_GT(r.solver.iterations, 0);  // the refinement does move from the batch start
        return r;
      },
      true);
}

TEST(IdentifyWindowed, ResultsAreInvariantToUnitsAndOffsets) {
  WindowedOptions o;
  o.window_s = 4.0;
  expect_invariant_to_units_and_offsets([&](const auto& t, const auto& v, const auto& u) { return identify_windowed(t, v, u, o); },
                                        true);
}

TEST(IdentifyRls, ResultsAreInvariantToUnitsAndOffsets) {
  // Also P0, the trace floor and the ceiling act on the scaled problem: the same resets.
  expect_invariant_to_units_and_offsets([](const auto& t, const auto& v, const auto& u) { return identify_rls(t, v, u); },
                                        false);
  RlsOptions floor;
  floor.reset_trace_floor = 1e-2;  // of the scaled problem's P: ~1e-3 after this log
  floor.forgetting = 0.9999;
  expect_invariant_to_units_and_offsets(
      [&](const auto& t, const auto& v, const auto& u) {
        const auto r = identify_rls(t, v, u, floor);
        EXPECT_GT(r.solver.covariance_resets, 0u);
        return r;
      },
      false, false);
}

}  // namespace
}  // namespace cablelash
