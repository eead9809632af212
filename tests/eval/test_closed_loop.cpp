// Closed-loop evaluation of backlash inverses on the cable plant: the paper's Laprotek
// ordering (smooth < exact < none) on the bundled scenario, and the evaluation itself on
// cases whose answer is known without the plant's friction.
#include "cablelash/eval/closed_loop.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"

namespace cablelash {
namespace {

TEST(ClosedLoop, WithoutFrictionTheCableIsNoBacklashAndTheCommandIsTracked) {
  // mu = 0: nothing holds the cables, the output follows the motor (slope r_m / r_o = 1),
  // so commanding u_d itself leaves only the small lag of the stiff loop.
  Scenario s = load_scenario("laprotek", {"plant.mu=0", "plant.N=6"});
  const Trajectory desired = parse_trajectory("sine:amp=10,freq=0.5");
  ClosedLoopOptions o;
  o.duration_s = 3.0;
  o.settle_s = 1.0;
  const TrackingError e = evaluate_inverse(s, desired, {1.0, 0.0, 0.0}, InverseOptions{InverseKind::none}, o);
  EXPECT_LT(e.max_deg, 0.1);
  EXPECT_LE(e.rms_deg, e.max_deg);
  EXPECT_EQ(e.desired.size(), e.log.t.size());
}

TEST(ClosedLoop, OptionsAreValidated) {
  ClosedLoopOptions o;
  o.settle_s = o.duration_s;
  EXPECT_THROW(o.validate(), DataError);
  o = {};
  o.command_rate_hz = 0.0;
  EXPECT_THROW(o.validate(), DataError);
}

TEST(ClosedLoop, LaprotekShowsThePapersOrderingOfTheInverses) {
  // Paper, section IV.A: 10 deg, 0.1 Hz desired output; maximum tracking error about 2 deg
  // without compensation, 1 deg with the exact inverse (its jumps saturate the motor), 0.2
  // deg with the smooth inverse (zeta = 1, omega = 50 rad/s). Backlash identified from
  // the plant's own encoder log, as the paper did.
  const Scenario s = load_scenario("laprotek");
  const BacklashParams p = identify_plant_backlash(s, parse_trajectory("sine:amp=12,freq=0.1"), 12.0);
  EXPECT_NEAR(p.m, 1.0, 0.02);  // r_m = r_o
  EXPECT_GT(p.width(), 3.0);
  const Trajectory desired = parse_trajectory("sine:amp=10,freq=0.1");
  ClosedLoopOptions o;
  o.duration_s = 15.0;  // the reversals at 7.5 s and 12.5 s, after the first half cycle
  o.settle_s = 5.0;
  auto error = [&](InverseKind kind) {
    InverseOptions inv;
    inv.kind = kind;
    return evaluate_inverse(s, desired, p, inv, o).max_deg;
  };
  const double none = error(InverseKind::none);
  const double exact = error(InverseKind::exact);
  const double smooth = error(InverseKind::smooth);
  EXPECT_NEAR(none, 2.0, 0.4);
  EXPECT_GT(exact, 0.6);
  EXPECT_LT(exact, 1.5);
  EXPECT_LT(smooth, 0.3);
  EXPECT_LT(smooth, exact);
  EXPECT_LT(exact, none);
}

}  // namespace
}  // namespace cablelash
