#include "cablelash/core/second_order_filter.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"

using namespace cablelash;

TEST(SecondOrderFilter, CriticallyDampedStepMatchesTheClosedForm) {
  // zeta = 1: y(t) = 1 - e^{-w t} (1 + w t) for a unit step from rest at 0.
  const double w = 50.0;
  SecondOrderFilter f(1.0, w, 0.0);
  double t = 0.0;
  for (int k = 1; k <= 2000; ++k) {
    const double h = 1e-4;
    t += h;
    const double y = f.advance(h, 1.0);
    ASSERT_NEAR(y, 1.0 - std::exp(-w * t) * (1.0 + w * t), 1e-12) << "t = " << t;
  }
}

TEST(SecondOrderFilter, UnderdampedStepOnNonUniformTimesMatchesTheClosedForm) {
  // zeta < 1: y = 1 - e^{-zeta w t} (cos(wd t) + zeta / sqrt(1 - zeta^2) sin(wd t)).
  const double zeta = 0.3, w = 20.0, wd = w * std::sqrt(1 - zeta * zeta);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> step(1e-4, 5e-3);
  SecondOrderFilter f(zeta, w, 0.0);
  double t = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double h = step(rng);
    t += h;
    const double y = f.advance(h, 1.0);
    const double expected =
        1.0 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
    ASSERT_NEAR(y, expected, 1e-11) << "t = " << t << " (seed 7)";
  }
}

TEST(SecondOrderFilter, OverdampedStepMatchesTheClosedForm) {
  // zeta > 1: poles p1,2 = -w (zeta -+ sqrt(zeta^2 - 1)); y = 1 + (p2 e^{p1 t} - p1 e^{p2 t}) / (p1 - p2).
  const double zeta = 2.5, w = 10.0, r = std::sqrt(zeta * zeta - 1);
  const double p1 = -w * (zeta - r), p2 = -w * (zeta + r);
  SecondOrderFilter f(zeta, w, 0.0);
  for (int k = 1; k <= 500; ++k) {
    const double y = f.advance(0.002, 1.0);
    const double t = 0.002 * k;
    ASSERT_NEAR(y, 1.0 + (p2 * std::exp(p1 * t) - p1 * std::exp(p2 * t)) / (p1 - p2), 1e-11);
  }
}

TEST(SecondOrderFilter, SeriesConventionOutputBeforeTheSampleIsApplied) {
  const std::vector<double> t{0.0, 0.01, 0.02, 0.03};
  const std::vector<double> u{0.0, 1.0, 1.0, 1.0};
  const auto y = filter_zero_order_hold(1.0, 50.0, t, u);
  EXPECT_EQ(y[0], 0.0);
  EXPECT_NEAR(y[1], 0.0, 1e-15) << "u[1] must not act before t_1";
  EXPECT_NEAR(y[2], 1.0 - std::exp(-0.5) * 1.5, 1e-12);
}

TEST(SecondOrderFilter, BadSettingsAreNamed) {
  EXPECT_THROW(SecondOrderFilter(0.0, 10.0, 0.0), FieldError);
  EXPECT_THROW(SecondOrderFilter(1.0, -1.0, 0.0), FieldError);
  try {
    SecondOrderFilter(1.0, NAN, 0.0);
  } catch (const FieldError& e) {
    EXPECT_NE(std::string(e.what()).find("omega"), std::string::npos);
  }
  EXPECT_THROW((void)filter_zero_order_hold(1.0, 1.0, {0.0, 0.0}, {1.0, 1.0}), DataError);
}

TEST(SecondOrderFilter, AHeldInputIsReproducedExactlyAtRest) {
  // At its equilibrium the filter must not drift by round-off, however many steps.
  SecondOrderFilter f(0.7, 50.0, 2.42);
  for (int k = 0; k < 100000; ++k) ASSERT_EQ(f.advance(1e-3, 2.42), 2.42) << "step " << k;
}
