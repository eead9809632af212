// The actuator model's closed forms, its derivatives, and the fit recovering the model from
// its own simulation (the laprotek drive's logs: tests/eval/test_identified_actuator.cpp).
#include "cablelash/identify/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/trajectory.hpp"

namespace cablelash {
namespace {

constexpr double kPi = std::numbers::pi;

/// 1 kHz samples of `f` over [0, duration].
template <typename F>
void sample(double duration, F f, std::vector<double>& t, std::vector<double>& c) {
  for (int k = 0; k <= static_cast<int>(std::lround(duration * 1000.0)); ++k) {
    t.push_back(1e-3 * k);
    c.push_back(f(t.back()));
  }
}

TEST(ActuatorModel, WithoutLimitsOrLoadAStepIsTheSecondOrderStepResponse) {
  // P control with viscous damping: θ̈ = kp (c − θ) − b θ̇, ω_n² = kp, 2ζω_n = b; ζ 0.5, ω_n 20:
  // y = A (1 − e^{−ζωt} (cos ω_d t + ζ/√(1−ζ²) sin ω_d t)).
  const ActuatorModel m{400.0, 0.0, 0.0, 1e12, 20.0, 0.0, 1.0, 0.0};
  std::vector<double> t, c;
  sample(1.0, [](double x) { return x > 0.0 ? 10.0 : 0.0; }, t, c);
  const ActuatorSimulation s = simulate_actuator(m, t, c, 8);
  const double wd = 20.0 * std::sqrt(1.0 - 0.25);
  for (std::size_t k = 50; k < t.size(); k += 50) {
    const double x = t[k] - 0.5e-3;  // the command ramps over the first interval: the step at its middle
    const double y = 10.0 * (1.0 - std::exp(-10.0 * x) * (std::cos(wd * x) + 0.5 / std::sqrt(0.75) * std::sin(wd * x)));
    EXPECT_NEAR(s.motor[k], y, 2e-3) << "t = " << t[k];
  }
  EXPECT_FALSE(s.saturated[100]);
}

TEST(ActuatorModel, ThePdLoopFollowsASineAsItsFrequencyResponse) {
  // θ/c = (kd s + kp) / (s² + (kd + b) s + kp): amplitude and phase at 5 Hz, after the transient.
  const double kp = 1e4, kd = 60.0, b = 20.0, f = 5.0, w = 2.0 * kPi * f;
  const ActuatorModel m{kp, 0.0, kd, 1e12, b, 0.0, 1.0, 0.0};
  std::vector<double> t, c;
  sample(2.0, [&](double x) { return 3.0 * std::sin(w * x); }, t, c);
  const ActuatorSimulation s = simulate_actuator(m, t, c, 4);
  const std::complex<double> jw(0.0, w);
  const std::complex<double> h = (kd * jw + kp) / (jw * jw + (kd + b) * jw + kp);
  for (std::size_t k = 1000; k < t.size(); k += 37) {
    const double y = 3.0 * std::abs(h) * std::sin(w * t[k] + std::arg(h));
    EXPECT_NEAR(s.motor[k], y, 1e-3) << "t = " << t[k];
  }
}

TEST(ActuatorModel, CoulombLoadLeavesTheSteadyErrorOfPControlAtItsFrictionOverKp) {
  // P control, heavily damped (no overshoot: the load never reverses), the command ramps to
  // 5 deg and holds: the motor stops where kp e = coulomb.
  const double kp = 2500.0, coulomb = 500.0;
  const ActuatorModel m{kp, 0.0, 0.0, 1e12, 200.0, coulomb, 0.05, 0.0};
  std::vector<double> t, c;
  sample(3.0, [](double x) { return 5.0 * std::min(x, 0.5) / 0.5; }, t, c);
  const ActuatorSimulation s = simulate_actuator(m, t, c, 4);
  EXPECT_NEAR(5.0 - s.motor.back(), coulomb / kp, 1e-6);
  EXPECT_NEAR(s.rate.back(), 0.0, 1e-6);
  // With an integral the error goes (the integral takes the friction over).
  ActuatorModel with_integral = m;
  with_integral.ki = 2e4;
  EXPECT_LT(std::abs(simulate_actuator(with_integral, t, c, 4).motor.back() - 5.0), 0.1 * coulomb / kp);
}

TEST(ActuatorModel, TheJenkinsLoadIsFrictionWhileSlidingAndASpringAfterAReversal) {
  // P control with viscous damping under a slow triangle (2 deg/s up, then down), quasi-
  // static: kp (c − θ) − b θ̇ = coulomb · δ / (w/2). Sliding (δ = ±w/2) the motor lags by
  // (coulomb + b rate) / kp; after the reversal, until the motor has come back w, the load is
  // a spring k = coulomb / (w/2) and the motor follows the command with slope kp / (kp + k)
  // (a pure Coulomb load: 0, then 1).
  const double kp = 4e4, b = 400.0, coulomb = 2e3, width = 0.5, rate = 2.0;
  const ActuatorModel m{kp, 0.0, 0.0, 1e12, b, coulomb, width, 0.0};
  std::vector<double> t, c;
  sample(4.0, [&](double x) { return x < 2.0 ? rate * x : rate * (4.0 - x); }, t, c);
  const ActuatorSimulation s = simulate_actuator(m, t, c, 4);
  EXPECT_NEAR(s.motor[1500] - c[1500], -(coulomb + b * rate) / kp, 1e-5);
  EXPECT_NEAR(s.motor[3500] - c[3500], (coulomb + b * rate) / kp, 1e-5);
  const double k = coulomb / (0.5 * width);
  EXPECT_NEAR((s.motor[2200] - s.motor[2100]) / (c[2200] - c[2100]), kp / (kp + k), 1e-3);
  EXPECT_LT(s.motor[2000] - s.motor[2200], width);  // still stuck there
}

TEST(ActuatorModel, TheTorqueLimitMakesAParabola) {
  // A stiff loop 40 deg away from its command accelerates at accel_limit from rest.
  const ActuatorModel m{1e6, 0.0, 0.0, 1e3, 0.0, 0.0, 1.0, 0.0};
  std::vector<double> t, c;
  sample(0.1, [](double) { return 0.0; }, t, c);
  const ActuatorSimulation s = simulate_actuator(m, t, c, 4, -40.0);
  EXPECT_NEAR(s.motor[30], -40.0 + 0.5 * 1e3 * 0.030 * 0.030, 1e-9);
  EXPECT_NEAR(s.rate[30], 1e3 * 0.030, 1e-9);
  EXPECT_TRUE(s.saturated[10]);
}

TEST(ActuatorModel, DeadTimeDelaysTheMotor) {
  ActuatorModel m{1e4, 1e5, 100.0, 1e5, 0.0, 2e3, 1.0, 0.0};
  std::vector<double> t, c;
  sample(1.0, [](double x) { return 5.0 * std::sin(2.0 * kPi * 2.0 * x); }, t, c);
  const ActuatorSimulation now = simulate_actuator(m, t, c, 2);
  m.dead_time = 0.02;
  const ActuatorSimulation later = simulate_actuator(m, t, c, 2);
  for (std::size_t k = 20; k < t.size(); ++k) EXPECT_NEAR(later.motor[k], now.motor[k - 20], 1e-9);
}

/// Commands decided up to sample b, the rest unknown (NaN: read, it would spoil the run).
std::vector<double> decided_up_to(const std::vector<double>& c, std::size_t b) {
  std::vector<double> out(c.size(), std::numeric_limits<double>::quiet_NaN());
  std::copy(c.begin(), c.begin() + static_cast<std::ptrdiff_t>(b + 1), out.begin());
  return out;
}

TEST(ActuatorStepper, InUnevenBlocksItIsTheWholeRunToTheBitReadingNoCommandAhead) {
  // Steps the torque limit cuts (saturated on and off) on a sine; the dead time off the
  // sample grid (lookups inside intervals), on it, and none (lookups at the samples).
  std::vector<double> t, c;
  sample(0.6, [](double x) { return 4.0 * std::sin(2.0 * kPi * 3.0 * x) + (x > 0.05 ? 10.0 : 0.0) - (x > 0.3 ? 25.0 : 0.0); },
         t, c);
  for (const double d : {0.0023, 0.002, 0.0}) {
    const ActuatorModel m{1e4, 1e5, 120.0, 3e4, 2.0, 6e3, 1.5, d};
    const ActuatorSimulation whole = simulate_actuator(m, t, c, 2, 3.0);
    std::size_t on = 0;
    for (const auto f : whole.saturated) on += f;
    ASSERT_GT(on, 10u) << "the torque limit is reached";
    ASSERT_LT(on, t.size() - 10) << "and left";
    ActuatorStepper stepper(m, t, 2, 3.0);
    std::size_t held_differs = 0;  // a block's end before a step: held, no drive; the run's is the step's
    for (const std::size_t b : {std::size_t{0}, std::size_t{1}, std::size_t{8}, std::size_t{50}, std::size_t{51}, std::size_t{150},
                                t.size() - 1}) {
      const std::vector<double> known = decided_up_to(c, b);
      stepper.advance_to(b, known);
      ASSERT_EQ(stepper.sample(), b);
      EXPECT_EQ(stepper.motor_deg(), whole.motor[b]) << "d " << d << ", sample " << b;
      EXPECT_EQ(stepper.rate_deg_s(), whole.rate[b]) << "d " << d << ", sample " << b;
      // Its flag with the command held after b: a run of the commands decided so far (two
      // samples at least: at b = 0 the command held for one more).
      const std::size_t n = std::max<std::size_t>(b, 1) + 1;
      std::vector<double> tb(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(n)), cb(n);
      for (std::size_t k = 0; k < n; ++k) cb[k] = c[std::min(k, b)];
      EXPECT_EQ(stepper.saturated(known), simulate_actuator(m, tb, cb, 2, 3.0).saturated[b] != 0) << "sample " << b;
      held_differs += stepper.saturated(known) != (whole.saturated[b] != 0);
    }
    if (d == 0.0) {
      EXPECT_EQ(held_differs, 1u) << "at sample 50, before the step at 51";
    }
    const ActuatorSimulation& p = stepper.passed();
    ASSERT_EQ(p.motor.size(), t.size() - 1);
    for (std::size_t k = 0; k + 1 < t.size(); ++k) {
      ASSERT_EQ(p.motor[k], whole.motor[k]) << "d " << d << ", sample " << k;
      ASSERT_EQ(p.rate[k], whole.rate[k]) << "d " << d << ", sample " << k;
      ASSERT_EQ(p.saturated[k], whole.saturated[k]) << "d " << d << ", sample " << k;
    }
    EXPECT_EQ(stepper.saturated(c), whole.saturated.back() != 0);
  }
}

TEST(ActuatorStepper, RefusesToGoBackOrPastItsGridOrItsCommands) {
  const ActuatorModel m;
  const std::vector<double> t{0.0, 0.001, 0.002, 0.003}, c{0.0, 1.0, 2.0, 3.0};
  ActuatorStepper s(m, t);
  s.advance_to(2, c);
  EXPECT_THROW(s.advance_to(1, c), DataError);
  EXPECT_THROW(s.advance_to(4, c), DataError);
  EXPECT_THROW(s.advance_to(3, {0.0, 1.0, 2.0}), DataError);
  EXPECT_THROW(ActuatorStepper(m, {0.0}), DataError);
  EXPECT_THROW(ActuatorStepper(m, {0.0, 0.0}), DataError);
}

TEST(ActuatorModel, AutomaticDerivativesAgreeWithCentralDifferences) {
  // (With d a multiple of the sample interval the stages sit on the samples, where the
  // command's slope, and so the kd term, jumps with d: one-sided derivatives there.)
  const ActuatorModel m{3e4, 8e5, 90.0, 2e4, 3.0, 1.2e4, 2.5, 0.0034};  // d off the sample grid (see below)
  std::vector<double> t, c;
  const Trajectory cmd = parse_trajectory("chirp:amp=6,f0=0.5,f1=3,duration=1.5+trapezoid:amp=3,start=1.6,end=1.9,ramp=0.002");
  sample(2.0, [&](double x) { return cmd.value(x); }, t, c);
  const std::vector<double> motor = simulate_actuator(m, t, c).motor;
  std::vector<double> logged = motor;
  for (std::size_t k = 0; k < logged.size(); ++k) logged[k] += 0.01 * std::sin(0.37 * static_cast<double>(k));
  const ActuatorResiduals a = actuator_residuals(m, t, c, logged, ActuatorDerivatives::automatic);
  const ActuatorResiduals n = actuator_residuals(m, t, c, logged, ActuatorDerivatives::numeric);
  ASSERT_EQ(a.jacobian.size(), t.size() * 8);
  for (std::size_t k = 0; k < t.size(); ++k) EXPECT_DOUBLE_EQ(a.residuals[k], n.residuals[k]);
  for (int j = 0; j < 8; ++j) {
    double diff = 0.0, norm = 0.0;
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double x = a.jacobian[k * 8 + j], y = n.jacobian[k * 8 + j];
      diff += (x - y) * (x - y);
      norm += y * y;
    }
    EXPECT_GT(norm, 0.0) << "column " << j << " is zero: the log does not excite it";
    EXPECT_LT(std::sqrt(diff), 1e-4 * std::sqrt(norm)) << "column " << j;
  }
}

TEST(IdentifyActuator, RecoversItsOwnModelFromItsSimulation) {
  const ActuatorModel truth{4e4, 1e6, 100.0, 3e4, 0.0, 2e4, 2.0, 0.0043};  // d off the sample grid
  std::vector<double> t, c;
  const Trajectory cmd = parse_trajectory("chirp:amp=10,f0=0.2,f1=4,duration=6+trapezoid:amp=5,start=6.5,end=7.5,"
                                          "ramp=0.002+trapezoid:amp=-3,start=8,end=9,ramp=0.002");
  sample(10.0, [&](double x) { return cmd.value(x); }, t, c);
  const ActuatorSimulation s = simulate_actuator(truth, t, c);
  ActuatorFitOptions o;
  o.fit_dead_time = true;
  const ActuatorFit fit = identify_actuator(t, c, s.motor, o);
  EXPECT_LT(fit.rms_deg, 1e-3) << "kp " << fit.model.kp << " ki " << fit.model.ki << " kd " << fit.model.kd << " a "
                                << fit.model.accel_limit << " fc " << fit.model.coulomb << " w " << fit.model.load_width
                                << " d " << fit.model.dead_time << " it " << fit.iterations << " " << fit.termination;
  EXPECT_NEAR(fit.model.kp, truth.kp, 0.01 * truth.kp);
  EXPECT_NEAR(fit.model.ki, truth.ki, 0.02 * truth.ki);
  EXPECT_NEAR(fit.model.kd, truth.kd, 0.01 * truth.kd);
  EXPECT_NEAR(fit.model.accel_limit, truth.accel_limit, 0.01 * truth.accel_limit);
  EXPECT_NEAR(fit.model.coulomb, truth.coulomb, 0.01 * truth.coulomb);
  EXPECT_NEAR(fit.model.load_width, truth.load_width, 0.01 * truth.load_width);
  EXPECT_NEAR(fit.model.dead_time, truth.dead_time, 2e-4);
  EXPECT_NEAR(fit.model.viscous, truth.viscous, 0.05);  // [1/s]: kd 100 carries the damping
  for (const double se : {fit.standard_errors.kp, fit.standard_errors.ki, fit.standard_errors.kd,
                          fit.standard_errors.accel_limit, fit.standard_errors.coulomb,
                          fit.standard_errors.load_width, fit.standard_errors.dead_time})
    EXPECT_TRUE(std::isfinite(se) && se >= 0.0) << se;
}

TEST(IdentifyActuator, WithoutLoadAndIntegralFitsAPdLoop) {
  const ActuatorModel truth{2.5e4, 0.0, 120.0, 5e4, 0.0, 0.0, 1.0, 0.0};
  std::vector<double> t, c;
  const Trajectory cmd = parse_trajectory("chirp:amp=5,f0=0.5,f1=5,duration=4+trapezoid:amp=8,start=4.5,end=5.5,ramp=0.001");
  sample(6.0, [&](double x) { return cmd.value(x); }, t, c);
  ActuatorFitOptions o;
  o.fit_integral = o.fit_load = o.fit_viscous = false;
  const ActuatorFit fit = identify_actuator(t, c, simulate_actuator(truth, t, c).motor, o);
  EXPECT_NEAR(fit.model.kp, truth.kp, 1e-3 * truth.kp);
  EXPECT_NEAR(fit.model.kd, truth.kd, 1e-3 * truth.kd);
  EXPECT_NEAR(fit.model.accel_limit, truth.accel_limit, 1e-3 * truth.accel_limit);
  EXPECT_EQ(fit.model.ki, 0.0);
  EXPECT_EQ(fit.model.coulomb, 0.0);
  EXPECT_EQ(fit.model.viscous, 0.0);
  EXPECT_EQ(fit.standard_errors.ki, 0.0);  // held
}

TEST(IdentifyActuator, FromAGivenStartSkipsTheSearch) {
  const ActuatorModel truth{4e4, 1e6, 100.0, 3e4, 1.0, 2e4, 2.0, 0.0};
  std::vector<double> t, c;
  const Trajectory cmd = parse_trajectory("chirp:amp=10,f0=0.2,f1=4,duration=4+trapezoid:amp=5,start=4.5,end=5.5,ramp=0.002");
  sample(6.0, [&](double x) { return cmd.value(x); }, t, c);
  ActuatorFitOptions o;
  o.initial = ActuatorModel{4.2e4, 1.05e6, 105.0, 3.1e4, 1.0, 2.1e4, 2.1, 0.0};
  const ActuatorFit fit = identify_actuator(t, c, simulate_actuator(truth, t, c).motor, o);
  EXPECT_NEAR(fit.model.kp, truth.kp, 1e-3 * truth.kp);
  EXPECT_NEAR(fit.model.coulomb, truth.coulomb, 1e-3 * truth.coulomb);
  EXPECT_GT(fit.initial_rms_deg, 10.0 * fit.rms_deg);
  o.initial->kp = -1.0;
  EXPECT_THROW((void)identify_actuator(t, c, simulate_actuator(truth, t, c).motor, o), DataError);
}

TEST(IdentifyActuator, RefusesALogWhoseMotorNeverMoves) {
  std::vector<double> t(100), c(100, 1.0), m(100, 0.0);
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = 1e-3 * static_cast<double>(k);
  EXPECT_THROW((void)identify_actuator(t, c, m), DataError);
}

TEST(ActuatorFile, ReadsWhatItWritesAndNamesWhatIsWrong) {
  const auto dir = std::filesystem::temp_directory_path() / "cablelash_test_actuator_file";
  std::filesystem::create_directories(dir);
  ActuatorFit fit;
  fit.model = {3e4, 1e6, 90.0, 2e4, 0.5, 1e4, 2.0, 0.001};
  fit.motor_range_deg = 10.0;
  const std::string good = (dir / "good.json").string();
  std::ofstream(good) << actuator_to_json(fit, nlohmann::json::object()).dump(2);
  const ActuatorModel back = read_actuator_file(good);
  EXPECT_EQ(back.kp, fit.model.kp);
  EXPECT_EQ(back.load_width, fit.model.load_width);
  EXPECT_EQ(back.dead_time, fit.model.dead_time);
  auto message = [&](const std::string& name, const std::string& text) {
    const std::string path = (dir / name).string();
    std::ofstream(path) << text;
    try {
      (void)read_actuator_file(path);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("v1.json", R"({"schema_version": 1, "model": "second_order_limited", "omega_n": 3})")
                .find("schema_version 1 (model \"second_order_limited\", kinematic) is no longer read"),
            std::string::npos);
  nlohmann::json bad = actuator_to_json(fit, nlohmann::json::object());
  bad["load_width"] = 0.0;
  EXPECT_NE(message("bad.json", bad.dump()).find("bad.json: load_width: must be > 0, got 0"), std::string::npos);
  bad.erase("load_width");
  EXPECT_NE(message("missing.json", bad.dump()).find("missing.json: load_width: missing"), std::string::npos);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cablelash
