// The actuator model's closed forms, and the fit recovering the model from its own
// simulation (the laprotek drive's logs: tests/eval/test_identified_actuator.cpp).
#include "cablelash/identify/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/trajectory.hpp"

namespace cablelash {
namespace {

TEST(ActuatorModel, WithoutLimitsAStepIsTheSecondOrderStepResponse) {
  // ζ = 0.5, ω_n = 20: y = K (1 − e^{−ζωt} (cos ω_d t + ζ/√(1−ζ²) sin ω_d t)).
  ActuatorModel m{20.0, 0.5, 0.9, 1e9, 1e12, 0.0};
  std::vector<double> t, c;
  for (int k = 0; k <= 1000; ++k) {
    t.push_back(1e-3 * k);
    c.push_back(k == 0 ? 0.0 : 10.0);
  }
  const ActuatorSimulation s = simulate_actuator(m, t, c, 8);
  const double wd = 20.0 * std::sqrt(1.0 - 0.25);
  for (std::size_t k = 50; k < t.size(); k += 50) {
    const double x = t[k] - 1e-3;  // the step is complete at the first sample (linear in between)
    const double y = 9.0 * (1.0 - std::exp(-10.0 * x) * (std::cos(wd * x) + 0.5 / std::sqrt(0.75) * std::sin(wd * x)));
    EXPECT_NEAR(s.motor[k], y, 0.06) << "t = " << t[k];
  }
}

TEST(ActuatorModel, TheRateLimitMakesARampAndTheAccelerationLimitAParabola) {
  ActuatorModel m{200.0, 1.0, 1.0, 50.0, 1e3, 0.0};
  std::vector<double> t, c;
  for (int k = 0; k <= 2000; ++k) {
    t.push_back(1e-3 * k);
    c.push_back(k == 0 ? 0.0 : 40.0);
  }
  const ActuatorSimulation s = simulate_actuator(m, t, c, 4);
  // From rest at the acceleration limit until the rate limit (50 ms, 1.25 deg), then 50 deg/s.
  EXPECT_NEAR(s.motor[30], 0.5 * 1e3 * 0.029 * 0.029, 0.05);
  EXPECT_NEAR(s.rate[300], 50.0, 1e-9);
  EXPECT_NEAR(s.motor[500] - s.motor[300], 50.0 * 0.2, 1e-6);
  EXPECT_TRUE(s.saturated[10]);
}

TEST(IdentifyActuator, RecoversItsOwnModelFromItsSimulation) {
  const ActuatorModel truth{40.0, 0.6, 0.97, 80.0, 3000.0, 0.004};
  std::vector<double> t, c;
  const Trajectory cmd = parse_trajectory("chirp:amp=10,f0=0.2,f1=4,duration=8+trapezoid:amp=15,start=9,end=11,ramp=0.01");
  for (int k = 0; k <= 12000; ++k) {
    t.push_back(1e-3 * k);
    c.push_back(cmd.value(t.back()));
  }
  const ActuatorSimulation s = simulate_actuator(truth, t, c);
  ActuatorFitOptions o;
  o.fit_dead_time = true;
  const ActuatorFit fit = identify_actuator(t, c, s.motor, o);
  EXPECT_NEAR(fit.model.omega_n, truth.omega_n, 0.01 * truth.omega_n);
  EXPECT_NEAR(fit.model.zeta, truth.zeta, 0.01);
  EXPECT_NEAR(fit.model.gain, truth.gain, 0.002);
  EXPECT_NEAR(fit.model.rate_limit, truth.rate_limit, 0.01 * truth.rate_limit);
  EXPECT_NEAR(fit.model.accel_limit, truth.accel_limit, 0.02 * truth.accel_limit);
  EXPECT_NEAR(fit.model.dead_time, truth.dead_time, 3e-4);
  EXPECT_LT(fit.rms_deg, 1e-3);
  // Every limit is reached in this log: all six have a standard error.
  for (const double se : {fit.standard_errors.omega_n, fit.standard_errors.zeta, fit.standard_errors.gain,
                          fit.standard_errors.rate_limit, fit.standard_errors.accel_limit, fit.standard_errors.dead_time})
    EXPECT_TRUE(std::isfinite(se) && se >= 0.0) << se;
}

TEST(IdentifyActuator, RefusesALogWhoseMotorNeverMoves) {
  std::vector<double> t(100), c(100, 1.0), m(100, 0.0);
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = 1e-3 * static_cast<double>(k);
  EXPECT_THROW((void)identify_actuator(t, c, m), DataError);
}

}  // namespace
}  // namespace cablelash
