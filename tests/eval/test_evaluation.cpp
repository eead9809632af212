// One closed-loop run on both plants: the fast plant is trusted on the cable plant's
// laprotek figures, and the metrics are what the backlash's geometry says they are.
#include "cablelash/eval/evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "cablelash/core/trajectory.hpp"
#include "cablelash/io/params_io.hpp"
#include "error_message.hpp"

namespace cablelash {
namespace {

EvaluationSetup laprotek_setup(PlantKind plant, double duration, double settle) {
  EvaluationSetup s;
  s.plant = plant;
  s.scenario = load_scenario("laprotek");
  s.backlash = read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params;
  s.load = cable_load_estimate(s.scenario.plant);
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, duration);
  s.t = d.t;
  s.u_d = d.value;
  s.settle_s = settle;
  return s;
}

InverseOptions inverse(InverseKind kind) {
  InverseOptions o;
  o.kind = kind;
  o.zeta = 1.0;
  o.omega = 50.0;
  return o;
}

TEST(Evaluation, TheBacklashPlantsMaximumErrorIsTheCablePlantsOnLaprotek) {
  // Within 20 % or 0.1 deg, whichever is larger, for none / exact / smooth (1, 50): the
  // reversals at 7.5, 12.5 and 17.5 s are in the window.
  const EvaluationSetup fast = laprotek_setup(PlantKind::backlash, 20.0, 5.0);
  const EvaluationSetup cable = laprotek_setup(PlantKind::cable, 20.0, 5.0);
  for (const InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
    const EvaluationMetrics f = evaluate(fast, inverse(kind)).metrics;
    const EvaluationMetrics c = evaluate(cable, inverse(kind)).metrics;
    EXPECT_NEAR(f.max_error_deg, c.max_error_deg, std::max(0.2 * c.max_error_deg, 0.1)) << to_string(kind);
    EXPECT_TRUE(c.solver.has_value());
    EXPECT_FALSE(f.solver.has_value());
    if (kind == InverseKind::exact) {
      EXPECT_GT(f.saturation_fraction, 0.0) << "the exact inverse's jumps saturate the motor";
      EXPECT_GT(c.saturation_fraction, 0.0);
    } else {
      EXPECT_EQ(f.saturation_fraction, 0.0);
      EXPECT_EQ(c.saturation_fraction, 0.0);
    }
  }
}

TEST(Evaluation, WithoutCompensationTheErrorIsHalfTheBandWidthPlusTheLag) {
  // A stiff, strong actuator without load tracks v = u_d / m + (c_r + c_l) / 2 almost
  // exactly, so the output lags by half the band on the side it moves:
  // |u_d − u| <= m (c_r − c_l) / 2, reached while sliding.
  EvaluationSetup s = laprotek_setup(PlantKind::backlash, 20.0, 5.0);
  s.scenario.plant.tau_max = 100.0;
  s.scenario.plant.Kp = 3000.0;
  s.scenario.plant.Kd = 5.0;
  s.load = {};
  s.backlash = {1.0, 2.0, -2.0};
  const EvaluationReport r = evaluate(s, inverse(InverseKind::none));
  EXPECT_NEAR(r.metrics.max_error_deg, 2.0, 0.01);
  EXPECT_LT(r.metrics.max_tracking_deg, 0.01);
  EXPECT_EQ(r.metrics.saturation_fraction, 0.0);
  EXPECT_EQ(r.metrics.window_samples, 15001u);  // t = 5 s .. 20 s at 1 kHz
  // The exact inverse with that actuator cancels most of it (its 4 deg jumps in 1 ms still
  // overshoot: the derivative term on the jump's rate asks for more than 100 N m).
  EXPECT_LT(evaluate(s, inverse(InverseKind::exact)).metrics.max_error_deg, 0.15 * r.metrics.max_error_deg);
  // The series and its metrics agree: the maximum over the window is the metric.
  double max_error = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= 5.0) max_error = std::max(max_error, std::abs(r.error[k]));
  EXPECT_EQ(max_error, r.metrics.max_error_deg);
  // A band off the centre (a device with a rest angle: the catheter's, in its mm of
  // tendon): the same half width, not the offset m (c_r + c_l) / 2 = 10.6 on top of it.
  s.backlash = {2.7, -3.57, -4.31};
  const double half = 2.7 * (-3.57 + 4.31) / 2.0;
  EXPECT_NEAR(evaluate(s, inverse(InverseKind::none)).metrics.max_error_deg, half, 0.01 * 2.7);
}

TEST(Evaluation, BadSetupsAreNamed) {
  EvaluationSetup s = laprotek_setup(PlantKind::backlash, 2.0, 1.0);
  s.settle_s = 2.0;
  EXPECT_NE(testing::data_error([&] { (void)evaluate(s, inverse(InverseKind::none)); }).find("settle_s"),
            std::string::npos);
  s.settle_s = 0.5;
  s.load.coulomb_torque = -1.0;
  EXPECT_NE(testing::data_error([&] { (void)evaluate(s, inverse(InverseKind::none)); }).find("coulomb_torque"),
            std::string::npos);
  s.load = {};
  s.t[3] = s.t[2];
  EXPECT_NE(testing::data_error([&] { (void)evaluate(s, inverse(InverseKind::none)); }).find("sample 4"),
            std::string::npos);
}

TEST(Evaluation, ACvodeFailureIsASolverErrorNamingTheFlag) {
  EvaluationSetup s = laprotek_setup(PlantKind::cable, 2.0, 1.0);
  s.scenario.solver.max_steps = 3;
  const std::string m = testing::error_message<SolverError>([&] { (void)evaluate(s, inverse(InverseKind::none)); });
  EXPECT_NE(m.find("CV_TOO_MUCH_WORK"), std::string::npos) << m;
}

}  // namespace
}  // namespace cablelash
