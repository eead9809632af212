// The closed loop's offset observer (--offset-observer tau=S, offset_observer.hpp): with
// no offset it is the fixed inverse; on a plant whose model is shifted by 3 deg it removes
// the offset as a first-order filter does, exp(-t/tau), measured against the fixed inverse
// on the same run; its spec's errors name the flag.
#include "cablelash/eval/offset_observer.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/closed_loop_request.hpp"
#include "cablelash/eval/evaluate_run.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {
namespace {

/// A catheter-like PI, mm in, deg out: a linear term, so its exact inverse has no jumps.
PiParams catheter_like_pi() {
  PiParams p;
  p.thresholds = {0.0, 0.1, 0.2, 0.4};
  p.weights = {1.0, 4.0, 2.0, 1.5};  // 8.5 deg/mm of plays + 1.5 linear: 10 deg/mm
  p.linear_gain = 1.5;
  p.offset = 30.0;
  return p;
}

/// The PI's sum of plays written out here (not PiModel), plays started at v.front(): a
/// stroke of 1.2 mm (> twice the widest threshold) wipes the start within a cycle.
std::vector<double> pi_reference(const PiParams& p, const std::vector<double>& v) {
  std::vector<double> z(p.thresholds.size(), v.front()), u(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    u[k] = p.linear_gain * v[k] + p.offset;
    for (std::size_t i = 0; i < z.size(); ++i) {
      z[i] = std::min(std::max(z[i], v[k] - p.thresholds[i]), v[k] + p.thresholds[i]);
      u[k] += p.weights[i] * z[i];
    }
  }
  return u;
}

/// 6 deg at 0.5 Hz about 30 deg, 1 kHz, 10 s, behind `servo`, metrics after 7 s.
EvaluationSetup servo_setup(const std::string& servo) {
  EvaluationSetup s;
  s.scenario = load_scenario("laprotek");
  s.servo = ServoParams::parse(servo);
  s.input_unit = "mm";
  s.output_unit = "deg";
  s.inverse_pi = catheter_like_pi();
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=6,freq=0.5,offset=30"), 1000.0, 10.0);
  s.t = d.t;
  s.u_d = d.value;
  s.settle_s = 7.0;
  return s;
}

InverseOptions exact() {
  InverseOptions o;
  o.kind = InverseKind::exact;
  return o;
}

double mean_error_after(const EvaluationReport& r, double from) {
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= from) sum += r.error[k], ++n;
  return sum / static_cast<double>(n);
}

TEST(OffsetObserver, WithNoOffsetTheLoopIsTheFixedInverse) {
  // The plant is the inverse's own model: the residual is 0 (up to the plants' rad/deg
  // rounding), the estimate stays 0 and the run is the fixed inverse's to 1e-12.
  std::vector<EvaluationSetup> setups = {servo_setup("ideal"), servo_setup("bandwidth=20")};
  EvaluationSetup motor;  // the scenario's motor (deg) and a PI of the laprotek backlash
  motor.scenario = load_scenario("laprotek");
  motor.inverse_pi =
      PiParams::from_backlash(read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params);
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.2"), 1000.0, 8.0);
  motor.t = d.t;
  motor.u_d = d.value;
  motor.settle_s = 4.0;
  setups.push_back(motor);
  for (EvaluationSetup s : setups) {
    const EvaluationReport fixed = evaluate(s, exact());
    s.offset_observer = OffsetObserver{0.5};
    const EvaluationReport observed = evaluate(s, exact());
    ASSERT_EQ(observed.u.size(), fixed.u.size());
    ASSERT_EQ(observed.offset_estimate.size(), fixed.u.size());
    for (std::size_t k = 0; k < fixed.u.size(); ++k) {
      ASSERT_NEAR(observed.u[k], fixed.u[k], 1e-12) << k;
      ASSERT_NEAR(observed.v[k], fixed.v[k], 1e-12) << k;
      ASSERT_LE(std::abs(observed.offset_estimate[k]), 1e-12) << k;
    }
    EXPECT_NEAR(evaluate_metrics(s, exact()).rms_error_deg, fixed.metrics.rms_error_deg, 1e-12);
  }
}

TEST(OffsetObserver, OnAPlantShiftedBy3DegTheErrorDecaysAsTheFiltersStepResponse) {
  // The plant: the same PI with its offset 3 deg higher (another session's rest angle).
  // After the first cycle wipes the plays' start (t_w = 2 s, one period), the residual
  // u − M(position) is exactly 3 deg, so the filter's error d̂ − 3 decays by exp(−Δt/τ),
  // and the loop's error u_d − u = d̂_held − 3 with d̂ held over τ/10: between t_w and t,
  //   |e(t_w)| exp(−(t − t_w + τ/10 + 1 ms)/τ) <= |e(t)| <= |e(t_w)| exp(−(t − t_w − τ/10 − 1 ms)/τ).
  // The fixed inverse on the same run leaves the whole offset: e = −3 deg.
  const double tau = 1.0, t_w = 2.0, hold = tau / 10.0 + 1e-3;
  EvaluationSetup s = servo_setup("ideal");
  PiParams shifted = *s.inverse_pi;
  shifted.offset += 3.0;
  s.plant_model = PlantModel{shifted, "shifted.json", "h"};
  const EvaluationReport fixed = evaluate(s, exact());
  s.offset_observer = OffsetObserver{tau};
  const EvaluationReport obs = evaluate(s, exact());
  // The residual, computed here from the position: 3 deg after the wipe.
  const std::vector<double> model = pi_reference(*s.inverse_pi, obs.motor);
  std::size_t w = 0;
  while (obs.t[w] < t_w) ++w;
  for (std::size_t k = w; k < obs.t.size(); ++k) ASSERT_NEAR(obs.u[k] - model[k], 3.0, 1e-9) << k;
  const double e_w = std::abs(obs.error[w]);
  EXPECT_GT(e_w, 0.1);  // not gone at t_w = 2 tau (about 3 exp(-2) = 0.4): the decay is measured
  for (std::size_t k = w; k < obs.t.size(); ++k) {
    const double dt = obs.t[k] - obs.t[w];
    ASSERT_NEAR(fixed.error[k], -3.0, 1e-9) << k;
    ASSERT_GT(obs.error[k] * obs.error[w], 0.0) << k;  // the estimate approaches 3 from one side
    ASSERT_LE(std::abs(obs.error[k]), e_w * std::exp(-(dt - hold) / tau) + 1e-9) << k;
    ASSERT_GE(std::abs(obs.error[k]), e_w * std::exp(-(dt + hold) / tau) - 1e-9) << k;
  }
  // The window from 7 s (5 tau after t_w): the mean error bounded by the decay at its start.
  const double bound = e_w * std::exp(-(s.settle_s - t_w - hold) / tau);
  EXPECT_LT(std::abs(mean_error_after(obs, s.settle_s)), bound);
  EXPECT_NEAR(mean_error_after(fixed, s.settle_s), -3.0, 1e-9);
  EXPECT_LT(obs.metrics.rms_error_deg, bound);
  EXPECT_NEAR(fixed.metrics.rms_error_deg, 3.0, 1e-9);
  EXPECT_NEAR(obs.offset_estimate.back(), 3.0, bound);
}

TEST(OffsetObserver, BehindARealServoTheLoopBecomesTheFixedInverseOnAnUnshiftedPlant) {
  // A 20 Hz servo lags: its error is shape, not offset. The residual over the measured
  // position still sees only the 3 deg, so the observer's loop on the shifted plant tends to
  // the fixed inverse's on the unshifted one, the difference decaying as exp(−t/τ).
  const double tau = 1.0, t_w = 2.0, hold = tau / 10.0 + 1e-3;
  EvaluationSetup s = servo_setup("bandwidth=20");
  const EvaluationReport own = evaluate(s, exact());
  PiParams shifted = *s.inverse_pi;
  shifted.offset += 3.0;
  s.plant_model = PlantModel{shifted, "shifted.json", "h"};
  const EvaluationReport fixed = evaluate(s, exact());
  s.offset_observer = OffsetObserver{tau};
  const EvaluationReport obs = evaluate(s, exact());
  std::size_t w = 0;
  while (obs.t[w] < t_w) ++w;
  const double d_w = std::abs(obs.u[w] - own.u[w]);
  for (std::size_t k = w; k < obs.t.size(); ++k)
    ASSERT_LE(std::abs(obs.u[k] - own.u[k]), d_w * std::exp(-(obs.t[k] - t_w - hold) / tau) + 1e-9) << k;
  const double bound = d_w * std::exp(-(s.settle_s - t_w - hold) / tau);
  const double lag = mean_error_after(own, s.settle_s);  // the servo's own share
  EXPECT_NEAR(mean_error_after(obs, s.settle_s), lag, bound);
  EXPECT_NEAR(mean_error_after(fixed, s.settle_s), lag - 3.0, 1e-6);
  EXPECT_LT(obs.metrics.rms_error_deg, own.metrics.rms_error_deg + bound);
}

TEST(OffsetObserver, BadSpecsAreRefusedNamingTheFlag) {
  EXPECT_EQ(OffsetObserver::parse("tau=2.5").tau_s, 2.5);
  EXPECT_EQ(OffsetObserver::parse("tau=2.5").describe(), "tau=2.5");
  for (const char* bad : {"", "tau", "tau=", "tau=0", "tau=-1", "tau=nan", "tau=inf", "tau=1s", "tau=1,tau=2",
                          "tau=1,rate=3", "bandwidth=2", "=1", "tau=1,"}) {
    try {
      (void)OffsetObserver::parse(bad);
      ADD_FAILURE() << bad << ": accepted";
    } catch (const UsageError& e) {
      EXPECT_NE(std::string(e.what()).find("--offset-observer"), std::string::npos) << e.what();
    }
  }
}

EvaluateRequest laprotek_request() {
  EvaluateRequest r;
  r.loop.params_file = std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json";
  r.loop.scenario = "laprotek";
  r.loop.trajectory = "sine:amp=10,freq=0.5";
  r.loop.duration_s = 3.0;
  r.loop.settle_s = 1.0;
  r.options.zeta = 1.0;
  r.options.omega = 50.0;
  return r;
}

TEST(OffsetObserver, TheMetricsRecordItOnlyWhenGivenAndTheAdaptiveLoopRefusesIt) {
  EvaluateRequest r = laprotek_request();
  EXPECT_FALSE(run_evaluate(r).metrics.contains("offset_observer"));
  r.loop.offset_observer = "tau=2";
  const EvaluateReport with = run_evaluate(r);
  ASSERT_TRUE(with.metrics.contains("offset_observer"));
  EXPECT_EQ(with.metrics["offset_observer"]["tau_s"].get<double>(), 2.0);
  EXPECT_EQ(with.metrics["offset_observer"]["update_interval_s"].get<double>(), 0.2);
  r.adaptive.mode = "rls";
  try {
    (void)run_evaluate(r);
    ADD_FAILURE() << "--adaptive rls with --offset-observer accepted";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("--offset-observer"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("--adaptive rls"), std::string::npos) << e.what();
  }
  ClosedLoopRequest loop;
  loop.offset_observer = "tau=1";
  EXPECT_THROW(require_offset_observer_alone(loop, true), UsageError);
  EXPECT_NO_THROW(require_offset_observer_alone(loop, false));
}

TEST(OffsetObserver, ASweepsSettingsHashIncludesItsObserver) {
  SweepSettings s;
  s.setup = servo_setup("ideal");
  const nlohmann::json plain = settings_json(s);
  EXPECT_FALSE(plain.contains("offset_observer"));
  s.setup.offset_observer = OffsetObserver{1.0};
  const nlohmann::json one = settings_json(s);
  EXPECT_EQ(one["offset_observer"]["tau_s"].get<double>(), 1.0);
  s.setup.offset_observer = OffsetObserver{2.0};
  EXPECT_NE(settings_hash(settings_json(s)), settings_hash(one));
  EXPECT_NE(settings_hash(one), settings_hash(plain));
}

}  // namespace
}  // namespace cablelash
