#include "cablelash/core/backlash.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/core/trajectory.hpp"

using namespace cablelash;

TEST(Backlash, OutputStaysInTheBandAndMovesOnlyOnContact) {
  // Seeded random walk input: every sample checks the invariants of eq. (1).
  const BacklashParams p{1.3, 2.0, -1.5};
  const std::uint64_t seed = 42;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> step(0.0, 0.4);
  Backlash b(p, 0.0);
  double v = 0.0;
  double u_prev = b.output();
  for (int k = 0; k < 100000; ++k) {
    v += step(rng);
    const double u = b.step(v);
    const double lower = p.m * (v - p.c_r);
    const double upper = p.m * (v - p.c_l);
    ASSERT_GE(u, lower - 1e-12) << "seed " << seed << " k " << k;
    ASSERT_LE(u, upper + 1e-12) << "seed " << seed << " k " << k;
    if (u != u_prev) {
      // It moved: then it must sit on the side that pushed it.
      const bool on_right = std::abs(u - lower) < 1e-12 && u > u_prev;
      const bool on_left = std::abs(u - upper) < 1e-12 && u < u_prev;
      ASSERT_TRUE(on_right || on_left) << "moved without contact at k " << k << " (seed " << seed << ")";
    }
    u_prev = u;
  }
}

TEST(Backlash, ReversalCrossesTheDeadBandBeforeTheOutputMoves) {
  // Closed form: after rising to v = 10, the output is m (10 - c_r); reversing, it stays
  // until v has fallen by the width c_r - c_l.
  const BacklashParams p{2.0, 1.0, -0.5};
  Backlash b(p, 0.0);
  for (double v = 0.0; v <= 10.0; v += 0.5) b.step(v);
  const double top = 2.0 * (10.0 - 1.0);
  EXPECT_DOUBLE_EQ(b.output(), top);
  EXPECT_DOUBLE_EQ(b.step(9.0), top);
  EXPECT_DOUBLE_EQ(b.step(8.6), top);             // still inside: 10 - 1.5 = 8.5 is contact
  EXPECT_DOUBLE_EQ(b.step(8.0), 2.0 * (8.0 + 0.5));  // pushed by the left side
}

TEST(Backlash, ExactInverseIsCancelledOnceTheFirstTurnHasPassed) {
  const BacklashParams p{0.9, 2.4, -2.1};
  const auto traj = parse_trajectory("sine:amp=10,freq=0.1+sine:amp=2,freq=0.37");
  const auto s = sample_trajectory(traj, 200.0, 30.0);
  InverseOptions opt;
  opt.kind = InverseKind::exact;
  const auto inv = compute_inverse(p, s.t, s.value, opt);
  // Start the backlash somewhere wrong inside the band: the first turn must fix it.
  const auto u = apply_backlash(p, inv.v, 5.0);
  std::size_t first_turn = 0;
  for (std::size_t k = 2; k < inv.direction.size(); ++k)
    if (inv.direction[k] != 0 && inv.direction[k] != inv.direction[1]) {
      first_turn = k;
      break;
    }
  ASSERT_GT(first_turn, 0u);
  for (std::size_t k = first_turn; k < u.size(); ++k) ASSERT_NEAR(u[k], s.value[k], 1e-9) << "k " << k;
}

TEST(Backlash, ValidationNamesTheBadField) {
  auto message = [](const BacklashParams& p) {
    try {
      p.validate("params.json");
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message({0.0, 1.0, -1.0}).find("params.json: m: must be > 0"), std::string::npos);
  EXPECT_NE(message({-2.0, 1.0, -1.0}).find("m: must be > 0, got -2"), std::string::npos);
  EXPECT_NE(message({1.0, -1.0, 1.0}).find("c_l: must be <= c_r"), std::string::npos);
  EXPECT_NE(message({1.0, std::nan(""), 0.0}).find("c_r: must be finite"), std::string::npos);
  EXPECT_NE(message({1.0, 0.0, INFINITY}).find("c_l: must be finite"), std::string::npos);
  EXPECT_EQ(message({1.0, 1.0, 1.0}), "(no error)");  // zero width is a valid backlash
}
