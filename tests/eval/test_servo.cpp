#include "cablelash/eval/servo.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cablelash/core/problem.hpp"

using namespace cablelash;

namespace {

struct Step {
  std::vector<double> t, c;
};

/// A unit step (height `h`) at t = 0.1 s, sampled every 1 ms for `duration` s.
Step step(double h, double duration) {
  Step s;
  for (int k = 0; 0.001 * k <= duration + 1e-12; ++k) {
    s.t.push_back(0.001 * k);
    s.c.push_back(s.t.back() >= 0.1 - 1e-12 ? h : 0.0);
  }
  return s;
}

}  // namespace

// Without limits: the closed-form step response of a second-order system,
// 1 - e^{-zeta wn tau} (cos wd tau + zeta / sqrt(1 - zeta^2) sin wd tau), and for zeta = 1
// 1 - (1 + wn tau) e^{-wn tau}.
TEST(Servo, StepResponseIsTheSecondOrderClosedForm) {
  const Step s = step(1.0, 1.5);
  for (const double zeta : {0.3, 1.0}) {
    const ServoParams p = ServoParams::parse("bandwidth=2,zeta=" + std::to_string(zeta));
    const ServoRun r = simulate_servo(p, s.t, s.c);
    const double wn = 2.0 * std::numbers::pi * 2.0;
    double worst = 0.0;
    for (std::size_t k = 0; k < s.t.size(); ++k) {
      const double tau = s.t[k] - 0.1;
      double x = 0.0;
      if (tau > 0.0) {
        if (zeta < 1.0) {
          const double wd = wn * std::sqrt(1.0 - zeta * zeta);
          x = 1.0 - std::exp(-zeta * wn * tau) *
                        (std::cos(wd * tau) + zeta / std::sqrt(1.0 - zeta * zeta) * std::sin(wd * tau));
        } else {
          x = 1.0 - (1.0 + wn * tau) * std::exp(-wn * tau);
        }
      }
      worst = std::max(worst, std::abs(r.position[k] - x));
      EXPECT_EQ(r.saturated[k], 0);
    }
    EXPECT_LT(worst, 1e-7) << "zeta " << zeta;
  }
}

// A step too large for the rate limit: the servo cruises at exactly that rate, never faster.
TEST(Servo, RateLimitHoldsTheCruise) {
  const Step s = step(10.0, 8.0);
  const ServoRun r = simulate_servo(ServoParams::parse("bandwidth=5,zeta=1,rate=2"), s.t, s.c);
  double peak = 0.0;
  for (const double v : r.rate) peak = std::max(peak, std::abs(v));
  EXPECT_LE(peak, 2.0);
  EXPECT_NEAR(peak, 2.0, 1e-12);
  // Between 2 and 6 of the 10 it moves at the limit: 2 per second.
  const auto at = [&](double x) {
    return static_cast<std::size_t>(std::find_if(r.position.begin(), r.position.end(), [&](double p) { return p >= x; }) -
                                    r.position.begin());
  };
  const std::size_t a = at(2.0), b = at(6.0);
  EXPECT_NEAR((r.position[b] - r.position[a]) / (s.t[b] - s.t[a]), 2.0, 1e-9);
  EXPECT_EQ(r.saturated[(a + b) / 2], 1);
  EXPECT_NEAR(r.position.back(), 10.0, 1e-6);  // and it arrives
}

// An acceleration limit far below wn^2 x step: the start is x = A t^2 / 2 exactly.
TEST(Servo, AccelerationLimitGivesTheParabolicStart) {
  const Step s = step(1.0, 3.0);
  const ServoRun r = simulate_servo(ServoParams::parse("bandwidth=5,accel=50"), s.t, s.c);
  const std::size_t k = 150;  // t = 0.15 s: 0.05 s after the step
  EXPECT_NEAR(r.position[k], 0.5 * 50.0 * 0.05 * 0.05, 1e-12);
  for (std::size_t j = 1; j < r.rate.size(); ++j)
    EXPECT_LE(std::abs(r.rate[j] - r.rate[j - 1]) / 0.001, 50.0 * (1.0 + 1e-9)) << j;
  EXPECT_EQ(r.saturated[k], 1);
  EXPECT_NEAR(r.position.back(), 1.0, 1e-6);
}

TEST(Servo, IdealIsTheCommandAndBadSpellingsNameTheirPart) {
  const Step s = step(1.0, 0.2);
  EXPECT_EQ(simulate_servo(ServoParams::parse("ideal"), s.t, s.c).position, s.c);
  EXPECT_EQ(ServoParams::parse("bandwidth=3,zeta=0.7,rate=10").describe(), "bandwidth=3,zeta=0.7,rate=10");
  for (const char* bad : {"", "zeta=1", "bandwidth=-1", "bandwidth=2,speed=3", "bandwidth=x", "bandwidth=2,rate=-1"})
    EXPECT_THROW((void)ServoParams::parse(bad), FieldError) << bad;
}

// Overdamped (zeta > 1): the closed form x = 1 - (p2 e^{-p1 tau} - p1 e^{-p2 tau}) / (p2 - p1),
// p1,2 = wn (zeta -+ sqrt(zeta^2 - 1)). At zeta 100 the fast pole is 200 wn: steps of
// 1/(40 wn) made RK4 diverge ("the run diverged", issue 28); steps of 1/(40 p2) follow it.
TEST(Servo, OverdampedStepIsTheClosedFormAtZeta100) {
  const Step s = step(1.0, 3.0);
  const double zeta = 100.0, wn = 2.0 * std::numbers::pi * 5.0;
  const ServoRun r = simulate_servo(ServoParams::parse("bandwidth=5,zeta=100"), s.t, s.c);
  const double q = std::sqrt(zeta * zeta - 1.0), p1 = wn * (zeta - q), p2 = wn * (zeta + q);
  double worst = 0.0;
  for (std::size_t k = 0; k < s.t.size(); ++k) {
    ASSERT_TRUE(std::isfinite(r.position[k])) << "sample " << k;
    const double tau = s.t[k] - 0.1;
    const double x = tau <= 0.0 ? 0.0 : 1.0 - (p2 * std::exp(-p1 * tau) - p1 * std::exp(-p2 * tau)) / (p2 - p1);
    worst = std::max(worst, std::abs(r.position[k] - x));
  }
  EXPECT_LT(worst, 1e-7);
}

// The work is bounded before it starts, whatever the bandwidth or the time gap (issue 28:
// bandwidth=1e6 and a 1e12 s gap hung): 10x and 1000x past the bound refuse within 1 s.
TEST(Servo, WorkIsBoundedBeforeItStarts) {
  const Step s = step(1.0, 2.0);  // 2 s: the bound is 1e8 steps = 2 s x 40 x 2 pi bw, bw ~ 2e5 Hz
  const double limit_hz = kMaxServoSteps / (2.0 * 40.0 * 2.0 * std::numbers::pi);
  for (const double factor : {10.0, 1000.0}) {
    const ServoParams p = ServoParams::parse("bandwidth=" + std::to_string(limit_hz * factor));
    const auto t0 = std::chrono::steady_clock::now();
    try {
      (void)simulate_servo(p, s.t, s.c);
      ADD_FAILURE() << "bandwidth " << limit_hz * factor << " ran";
    } catch (const FieldError& e) {
      EXPECT_EQ(e.problem().field, "servo");
      EXPECT_NE(std::string(e.what()).find("integration steps"), std::string::npos) << e.what();
    }
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  }
  // A gap: 10x and 1000x the span the bound allows at 20 Hz.
  const double allowed_s = kMaxServoSteps / (40.0 * 2.0 * std::numbers::pi * 20.0);
  for (const double factor : {10.0, 1000.0}) {
    Step g = s;
    for (std::size_t k = g.t.size() / 2; k < g.t.size(); ++k) g.t[k] += allowed_s * factor;
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_THROW((void)simulate_servo(ServoParams::parse("bandwidth=20"), g.t, g.c), FieldError);
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
  }
  // Below the bound it runs.
  EXPECT_NO_THROW((void)simulate_servo(ServoParams::parse("bandwidth=20"), s.t, s.c));
}

TEST(Servo, AKeyGivenTwiceIsRefused) {
  try {
    (void)ServoParams::parse("bandwidth=5,zeta=0.7,zeta=0.8");
    ADD_FAILURE() << "parsed";
  } catch (const FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("gives zeta twice"), std::string::npos) << e.what();
  }
}
