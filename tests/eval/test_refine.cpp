// COBYLA refinement from a grid point: never worse than its start, inside the limits.
#include "cablelash/eval/refine.hpp"

#include <string>

#include <gtest/gtest.h>

#include "cablelash/core/trajectory.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {
namespace {

SweepSettings laprotek_sweep() {
  SweepSettings s;
  EvaluationSetup& e = s.setup;
  e.scenario = load_scenario("laprotek");
  e.backlash = read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params;
  e.load = cable_load_estimate(e.scenario.plant);
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, 15.0);
  e.t = d.t;
  e.u_d = d.value;
  e.settle_s = 5.0;
  s.zeta = {0.3, 3.0, 5};
  s.omega = {5.0, 500.0, 5};
  s.spacing = Spacing::log;
  return s;
}

TEST(Refine, ImprovesOnItsStartWithinTheBoxAndTheSaturationLimit) {
  const SweepSettings s = laprotek_sweep();
  SweepObjective o;
  o.max_saturation_fraction = 0.0;
  RefineRequest r;
  r.zeta = 1.0;
  r.omega = 50.0;
  r.max_evaluations = 30;
  const RefineReport rep = refine_smooth(s, o, r);
  ASSERT_TRUE(rep.row.ok()) << rep.row.message;
  EXPECT_LE(rep.evaluations, 31);
  EXPECT_GT(rep.evaluations, 3);
  EXPECT_LE(rep.row.metrics.max_error_deg, rep.start_value);
  EXPECT_EQ(rep.row.metrics.saturation_fraction, 0.0);
  EXPECT_GE(rep.zeta, s.zeta.lo);
  EXPECT_LE(rep.zeta, s.zeta.hi);
  EXPECT_GE(rep.omega, s.omega.lo);
  EXPECT_LE(rep.omega, s.omega.hi);
  // Its figures are the closed loop's at that point, evaluated independently.
  InverseOptions inv;
  inv.zeta = rep.zeta;
  inv.omega = rep.omega;
  EXPECT_EQ(evaluate(s.setup, inv).metrics.max_error_deg, rep.row.metrics.max_error_deg);
}

}  // namespace
}  // namespace cablelash
