#include "cablelash/core/pi_model.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "cablelash/core/format.hpp"

#include "random_walk.hpp"

#include "cablelash/core/backlash.hpp"

using namespace cablelash;

namespace {

using cablelash::testing::random_walk;

PiParams random_pi(std::size_t n, unsigned seed, double gain) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> w(0.0, 1.0), dr(0.05, 0.6);
  PiParams p;
  double r = 0.1;
  for (std::size_t i = 0; i < n; ++i) {
    p.thresholds.push_back(r);
    p.weights.push_back(i % 4 == 2 ? 0.0 : w(rng));  // some zero weights, as NNLS leaves them
    r += dr(rng);
  }
  p.linear_gain = gain;
  p.offset = 0.37;
  return p;
}

// The PI written the plain way: each play on its own over the series.
std::vector<double> reference_pi(const PiParams& p, const std::vector<double>& v, const std::vector<double>& z0) {
  std::vector<double> u(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) u[k] = p.linear_gain * v[k] + p.offset;
  for (std::size_t i = 0; i < p.thresholds.size(); ++i) {
    double z = z0[i];
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (z < v[k] - p.thresholds[i]) z = v[k] - p.thresholds[i];
      if (z > v[k] + p.thresholds[i]) z = v[k] + p.thresholds[i];
      u[k] += p.weights[i] * z;
    }
  }
  return u;
}

double output_of(const PiParams& p, const HysteresisState& s) {
  double u = p.linear_gain * s.v + p.offset;
  for (std::size_t i = 0; i < p.thresholds.size(); ++i) u += p.weights[i] * s.memory[i];
  return u;
}

}  // namespace

TEST(PiModel, OneOperatorIsTheBacklash) {
  const BacklashParams b{1.3, 0.7, -1.1};
  // The design's closed form: r = (c_r - c_l)/2, w = m, g = 0, d = -m (c_r + c_l)/2.
  PiParams by_hand;
  by_hand.thresholds = {0.9};
  by_hand.weights = {1.3};
  by_hand.linear_gain = 0.0;
  by_hand.offset = -1.3 * (0.7 - 1.1) / 2.0;
  const PiParams p = PiParams::from_backlash(b);
  EXPECT_DOUBLE_EQ(p.thresholds[0], by_hand.thresholds[0]);
  EXPECT_DOUBLE_EQ(p.weights[0], by_hand.weights[0]);
  EXPECT_DOUBLE_EQ(p.offset, by_hand.offset);
  EXPECT_EQ(p.linear_gain, 0.0);
  const PiModel pi(by_hand);
  const auto v = random_walk(5000, 3, 0.4);
  for (double u0 : {0.0, -40.0, 40.0, 0.5}) {
    const auto expected = apply_backlash(b, v, u0);
    const auto got = pi.apply_from(v, u0);
    for (std::size_t k = 0; k < v.size(); ++k) ASSERT_NEAR(got[k], expected[k], 1e-12 * (1 + std::abs(v[k]))) << k;
  }
  EXPECT_NEAR(pi.width_at(5.0), b.width(), 1e-12);
  EXPECT_EQ(pi.slope(), 1.3);
}

TEST(PiModel, ApplyIsTheSumOfItsPlaysInAnyBlockCount) {
  for (std::size_t n : {1u, 2u, 3u, 7u, 8u, 9u, 10u, 11u, 13u, 20u, 21u, 25u}) {  // every pass and remainder shape
    const PiParams p = random_pi(n, 100 + static_cast<unsigned>(n), 0.25);
    const PiModel model(p);
    const auto v = random_walk(3000, 5, 0.5);
    HysteresisState s = model.start(v.front(), 1.0);
    const auto z0 = s.memory;
    const auto expected = reference_pi(p, v, z0);
    HysteresisState stepped = s;
    const auto got = model.apply(v, s);
    for (std::size_t k = 0; k < v.size(); ++k) {
      ASSERT_NEAR(got[k], expected[k], 1e-12 * (1 + std::abs(expected[k]))) << "n " << n << " k " << k;
      ASSERT_EQ(model.step(stepped, v[k]), got[k]) << "step, n " << n << " k " << k;
    }
    EXPECT_EQ(stepped.memory, s.memory);
  }
}

TEST(PiModel, StartIsAReachableStateWithTheFirstOutput) {
  const PiParams p = random_pi(10, 9, 0.5);
  const PiModel model(p);
  // The outputs reachable at v0 = 1: from every play at its lower edge to every one at its upper.
  double lowest = p.linear_gain + p.offset, highest = lowest;
  for (std::size_t i = 0; i < p.thresholds.size(); ++i) {
    lowest += p.weights[i] * (1.0 - p.thresholds[i]);
    highest += p.weights[i] * (1.0 + p.thresholds[i]);
  }
  for (double f : {0.05, 0.5, 0.99}) {
    const double u0 = lowest + f * (highest - lowest);
    const HysteresisState s = model.start(1.0, u0);
    EXPECT_NEAR(output_of(p, s), u0, 1e-12);
    for (std::size_t i = 0; i < p.thresholds.size(); ++i) {
      EXPECT_LE(std::abs(s.memory[i] - 1.0), p.thresholds[i] + 1e-15);
      if (i > 0) { EXPECT_LE(std::abs(s.memory[i] - s.memory[i - 1]), p.thresholds[i] - p.thresholds[i - 1] + 1e-12); }
    }
  }
  // Out of reach: the nearest the band allows, every play at its lower edge.
  const HysteresisState low = model.start(1.0, -1e6);
  for (std::size_t i = 0; i < p.thresholds.size(); ++i) EXPECT_NEAR(low.memory[i], 1.0 - p.thresholds[i], 1e-15);
}

TEST(PiModel, InverseOperatorHasTheClosedFormOfTheLoadingCurve) {
  // u = g v + w F_r[v]: loading slope g up to r, g + w beyond; r' = g r, w'_0 = 1/g, w'_1 = 1/(g+w) - 1/g.
  PiParams p;
  p.thresholds = {0.5};
  p.weights = {3.0};
  p.linear_gain = 2.0;
  const PiModel model(p);
  const auto& inv = model.inverse_operator();
  ASSERT_EQ(inv.thresholds.size(), 2u);
  EXPECT_EQ(inv.play, 0.0);
  EXPECT_DOUBLE_EQ(inv.thresholds[1], 2.0 * 0.5);
  EXPECT_DOUBLE_EQ(inv.weights[0], 0.5);
  EXPECT_DOUBLE_EQ(inv.weights[1], 1.0 / 5.0 - 0.5);
}

TEST(PiModel, InverseComposedWithTheModelIsTheIdentity) {
  for (double gain : {0.3, 0.0}) {  // the inverse PI, and the inverse PI after the first play's inverse
    const PiParams p = random_pi(12, 21, gain);
    const PiModel model(p);
    const auto u_d = random_walk(6000, 31, 0.3, 0.2);
    HysteresisState s = model.start(0.2, u_d.front());
    HysteresisState replay = s;
    const auto v = model.inverse(u_d, s);
    const auto u = model.apply(v, replay);
    for (std::size_t k = 0; k < u.size(); ++k)
      ASSERT_NEAR(u[k], u_d[k], 1e-12 * (1 + std::abs(u_d[k]))) << "gain " << gain << " k " << k;
    // While u_d stands still the command stays inside the band: it never jumps across it.
    for (std::size_t k = 1; k < u_d.size(); ++k)
      if (u_d[k] == u_d[k - 1]) { ASSERT_NEAR(v[k], v[k - 1], 1e-12 * (1 + std::abs(v[k]))) << "gain " << gain << " k " << k; }
  }
  // And the other way round: with g > 0 the input is the only one with that output.
  const PiParams p = random_pi(12, 22, 0.3);
  const PiModel model(p);
  const auto v = random_walk(6000, 41, 0.3);
  HysteresisState s = model.start(v.front(), 0.0);
  HysteresisState again = s;
  const auto u = model.apply(v, s);
  const auto back = model.inverse(u, again);
  for (std::size_t k = 0; k < v.size(); ++k) ASSERT_NEAR(back[k], v[k], 1e-12 * (1 + std::abs(v[k]))) << k;
}

TEST(PiModel, WidthAtIsTheSimulatedLoopsWidth) {
  const PiParams p = random_pi(10, 51, 0.2);
  const PiModel model(p);
  for (double a : {0.8, 2.0, 6.0}) {
    // A triangle between -a and a, fine steps; the width where each branch crosses the mid-level.
    std::vector<double> v;
    for (int cycle = 0; cycle < 3; ++cycle)
      for (int k = 0; k < 8000; ++k) v.push_back(k < 4000 ? -a + 2 * a * k / 4000.0 : a - 2 * a * (k - 4000) / 4000.0);
    const auto u = model.apply_from(v, 0.0);
    const std::size_t from = 16000;  // the last cycle
    double up_min = 1e300, up_max = -1e300;
    for (std::size_t k = from; k < v.size(); ++k) up_min = std::min(up_min, u[k]), up_max = std::max(up_max, u[k]);
    const double mid = (up_min + up_max) / 2;
    double rising = 0, falling = 0;
    for (std::size_t k = from + 1; k < v.size(); ++k) {
      if (u[k - 1] < mid && u[k] >= mid) rising = v[k - 1] + (mid - u[k - 1]) / (u[k] - u[k - 1]) * (v[k] - v[k - 1]);
      if (u[k - 1] > mid && u[k] <= mid) falling = v[k - 1] + (mid - u[k - 1]) / (u[k] - u[k - 1]) * (v[k] - v[k - 1]);
    }
    EXPECT_NEAR(model.width_at(a), rising - falling, 2 * a / 4000.0) << "a " << a;
  }
}

TEST(PiParams, EachBadValueIsRefusedNamingIt) {
  const auto message = [](const PiParams& p) { return p.check() ? p.check()->message() : std::string("(none)"); };
  PiParams good;
  good.thresholds = {0.0, 1.0, 2.0};
  good.weights = {1.0, 0.5, 0.2};
  EXPECT_FALSE(good.check());
  PiParams p = good;
  p.weights[1] = -0.5;
  EXPECT_EQ(message(p), "weights[1]: must be >= 0, got -0.5");
  p = good;
  p.thresholds = {0.0, 2.0, 1.0};
  EXPECT_NE(message(p).find("thresholds[2]: must be > thresholds[1] (2)"), std::string::npos) << message(p);
  p = good;
  p.weights.pop_back();
  EXPECT_NE(message(p).find("weights: must have one per threshold (3), got 2 values"), std::string::npos) << message(p);
  p = good;
  p.thresholds[0] = -1.0;
  EXPECT_NE(message(p).find("thresholds[0]: must be >= 0"), std::string::npos);
  p = good;
  p.linear_gain = -1.0;
  EXPECT_NE(message(p).find("linear_gain: must be >= 0"), std::string::npos);
  p = good;
  p.weights = {0, 0, 0};
  EXPECT_NE(message(p).find("never moves"), std::string::npos);
  p = good;
  p.offset = std::nan("");
  EXPECT_NE(message(p).find("offset: must be finite"), std::string::npos);
}

// The backlash's bound on m for every slope of a PI (issue 28: a weight of 1e308 made
// evaluate 0 throughout, validate "cannot write inf" and report a 33 s bad_alloc).
TEST(PiParams, SlopesAreBoundedAsTheBacklashsM) {
  const auto message = [](const PiParams& p) { return p.check() ? p.check()->message() : std::string("(none)"); };
  PiParams good;
  good.thresholds = {0.0, 1.0, 2.0};
  good.weights = {1.0, 0.5, 0.2};
  for (const double w : {1e13, 1e15, 1e308}) {  // 10x, 1000x past the bound, the largest double
    PiParams p = good;
    p.weights[0] = w;
    EXPECT_EQ(message(p), "weights[0]: must be <= 1e12, got " + message_number(w));
    p = good;
    p.linear_gain = w;
    EXPECT_EQ(message(p), "linear_gain: must be <= 1e12, got " + message_number(w));
  }
  PiParams p = good;
  p.weights = {0.4e12, 0.4e12, 0.4e12};  // each within, the slope 1.2e12 not
  EXPECT_NE(message(p).find("weights: linear_gain + sum of weights must be in [1e-12, 1e12]"), std::string::npos)
      << message(p);
  p.weights = {1e-13, 0.0, 0.0};
  EXPECT_NE(message(p).find("must be in [1e-12, 1e12]"), std::string::npos) << message(p);
}
