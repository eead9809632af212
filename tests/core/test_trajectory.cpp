#include "cablelash/core/trajectory.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"

using namespace cablelash;

namespace {
std::string error_of(const std::string& spec) {
  try {
    (void)parse_trajectory(spec);
  } catch (const FieldError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

TEST(Trajectory, PaperLaprotekSineHasItsClosedFormValues) {
  const auto tr = parse_trajectory("sine:amp=10,freq=0.1");
  EXPECT_NEAR(tr.value(2.5), 10.0, 1e-12);  // quarter period
  EXPECT_NEAR(tr.value(5.0), 0.0, 1e-12);
  EXPECT_NEAR(tr.rate(0.0), 10.0 * 2 * std::numbers::pi * 0.1, 1e-12);
}

TEST(Trajectory, PaperPolymerSinePlusTrapezoid) {
  const auto tr = parse_trajectory("sine:amp=45,freq=0.05 + trapezoid:amp=135,start=80,end=190,ramp=5");
  ASSERT_EQ(tr.terms.size(), 2u);
  const double sine_at_120 = 45.0 * std::sin(2 * std::numbers::pi * 0.05 * 120.0);
  EXPECT_NEAR(tr.value(120.0), 135.0 + sine_at_120, 1e-9);
  EXPECT_NEAR(tr.value(82.5), 45.0 * std::sin(2 * std::numbers::pi * 0.05 * 82.5) + 67.5, 1e-9);
  EXPECT_NEAR(tr.value(60.0), 45.0 * std::sin(2 * std::numbers::pi * 0.05 * 60.0), 1e-9);
  EXPECT_NEAR(tr.value(200.0), 45.0 * std::sin(2 * std::numbers::pi * 0.05 * 200.0), 1e-9);
}

TEST(Trajectory, RateIsTheDerivativeOfValue) {
  // Reference: a central difference, away from the trapezoid's corners.
  const auto tr = parse_trajectory(
      "chirp:amp=5,f0=0.1,f1=2,duration=10,phase=30+sine:amp=1,freq=3,phase=90,offset=2"
      "+trapezoid:amp=4,start=1,end=9,ramp=2");
  for (double t : {0.3, 1.7, 4.2, 8.4, 9.9, 12.5}) {
    const double h = 1e-6;
    EXPECT_NEAR(tr.rate(t), (tr.value(t + h) - tr.value(t - h)) / (2 * h), 1e-5) << "t = " << t;
  }
}

TEST(Trajectory, ChirpSweepsItsFrequencyLinearly) {
  // Instantaneous frequency f(t) = f0 + (f1 - f0) t / T: zero crossings of a chirp from
  // 0 phase are where the phase integral 2 pi (f0 t + (f1 - f0) t^2 / (2T)) = n pi.
  const auto tr = parse_trajectory("chirp:amp=1,f0=1,f1=3,duration=4");
  // n = 5: t^2 / 4 + t = 2.5 -> t = -2 + sqrt(4 + 10)
  EXPECT_NEAR(tr.value(-2.0 + std::sqrt(14.0)), 0.0, 1e-12);
  // After the sweep the frequency stays at f1: one period later, the same value.
  EXPECT_NEAR(tr.value(5.0), tr.value(5.0 + 1.0 / 3.0), 1e-9);
}

TEST(Trajectory, SamplingHitsTheEndOfTheDuration) {
  const auto s = sample_trajectory(parse_trajectory("sine:amp=1,freq=1"), 1000.0, 60.0);
  ASSERT_EQ(s.t.size(), 60001u);
  EXPECT_DOUBLE_EQ(s.t.back(), 60.0);
  EXPECT_THROW((void)sample_trajectory(parse_trajectory("sine:amp=1,freq=1"), 0.0, 1.0), FieldError);
  EXPECT_THROW((void)sample_trajectory(parse_trajectory("sine:amp=1,freq=1"), 10.0, -1.0), FieldError);
}

TEST(Trajectory, NumbersWithExponentsAreNotSplitAsTerms) {
  const auto tr = parse_trajectory("sine:amp=1e+1,freq=1e-1+sine:amp=+2,freq=1");
  ASSERT_EQ(tr.terms.size(), 2u);
  EXPECT_EQ(std::get<SineTerm>(tr.terms[0]).amplitude, 10.0);
  EXPECT_EQ(std::get<SineTerm>(tr.terms[1]).amplitude, 2.0);
}

TEST(Trajectory, ErrorsNameTermAndKey) {
  EXPECT_NE(error_of("sine:amp=10").find("term 1 (sine): key 'freq' is required"), std::string::npos);
  EXPECT_NE(error_of("sine:amp=10,freq=1,fase=3").find("unknown key 'fase'"), std::string::npos);
  EXPECT_NE(error_of("sine:amp=1,freq=1+square:amp=1").find("term 2: unknown kind 'square'"), std::string::npos);
  EXPECT_NE(error_of("sine:amp=abc,freq=1").find("'abc' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of("sine:amp=nan,freq=1").find("'nan' is not a finite number"), std::string::npos);
  EXPECT_NE(error_of("trapezoid:amp=1,start=0,end=1,ramp=2").find("end - start must be >= 2 ramp"),
            std::string::npos);
  EXPECT_NE(error_of("").find("empty"), std::string::npos);
}
