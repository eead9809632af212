#include "cablelash/core/backlash_model.hpp"

#include <random>

#include <gtest/gtest.h>

#include "random_walk.hpp"

using namespace cablelash;

namespace {
using cablelash::testing::random_walk;
}  // namespace

TEST(BacklashModel, ApplyIsApplyBacklashToTheBit) {
  const BacklashParams p{1.3, 0.7, -1.1};
  const BacklashModel model(p);
  const auto v = random_walk(5000, 7, 0.3);
  for (double u0 : {0.0, -50.0, 50.0, 0.3}) {
    const auto expected = apply_backlash(p, v, u0);
    const auto got = model.apply_from(v, u0);
    ASSERT_EQ(got.size(), expected.size());
    for (std::size_t k = 0; k < v.size(); ++k) ASSERT_EQ(got[k], expected[k]) << "k " << k << " u0 " << u0;
    HysteresisState s = model.start(v.front(), u0);
    for (std::size_t k = 0; k < v.size(); ++k) ASSERT_EQ(model.step(s, v[k]), expected[k]) << "step k " << k;
  }
}

TEST(BacklashModel, ExactInverseMakesTheOutputTheDesiredOne) {
  const BacklashParams p{0.8, 2.0, -1.5};
  const BacklashModel model(p);
  const auto u_d = random_walk(4000, 11, 0.2, 0.3);  // with stretches that stand still
  HysteresisState s = model.start(0.0, u_d.front());
  HysteresisState replay = s;
  const auto v = model.inverse(u_d, s);
  const auto u = model.apply(v, replay);
  for (std::size_t k = 0; k < u.size(); ++k) ASSERT_NEAR(u[k], u_d[k], 1e-12 * (1.0 + std::abs(u_d[k]))) << k;
  // While u_d stands still the command holds (no needless jump across the band).
  for (std::size_t k = 1; k < u_d.size(); ++k)
    if (u_d[k] == u_d[k - 1]) { ASSERT_EQ(v[k], v[k - 1]) << k; }
  EXPECT_EQ(model.width_at(10.0), 3.5);
  EXPECT_EQ(model.slope(), 0.8);
  EXPECT_EQ(model.kind(), "backlash");
}
