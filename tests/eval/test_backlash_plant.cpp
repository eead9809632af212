// The backlash plant's integrator against CVODE on the same equations and against a closed
// form, and its cable load against the cable plant's.
#include "cablelash/eval/backlash_plant.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "cablelash/core/inverse.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/plant/cvode.hpp"
#include "cablelash/plant/scenario.hpp"
#include "cablelash/plant/simulate.hpp"
#include "error_message.hpp"

namespace cablelash {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

/// The same actuator equations for CVODE, the play as a fourth state that a stiff
/// relaxation (rate kappa) keeps inside the band: s lags the exact play by ωm / kappa.
class ActuatorReference final : public OdeSystem {
 public:
  ActuatorReference(const ActuatorParams& a, const BacklashParams& b, MotorCommand command, double kappa)
      : a_(a), b_(b), command_(std::move(command)), kappa_(kappa), g_(1.0 / (a.J_m + a.load_inertia)),
        k_(a.coulomb_torque > 0 ? a.coulomb_torque / (0.5 * (b.c_r - b.c_l)) : 0.0), mid_(0.5 * (b.c_r + b.c_l)) {}
  std::size_t size() const override { return 4; }
  void rhs(double t, const double* y, double* ydot) const override {
    const double pid = a_.Kp * (command_.value(t) - y[0]) + a_.Ki * y[2] + a_.Kd * (command_.rate(t) - y[1]);
    const double tau = std::clamp(pid, -a_.tau_max, a_.tau_max);
    ydot[0] = y[1];
    ydot[1] = g_ * (tau - a_.b_m * y[1] - k_ * (y[0] - y[3] - mid_));
    ydot[2] = command_.value(t) - y[0];
    ydot[3] = kappa_ * (std::max(y[0] - b_.c_r - y[3], 0.0) - std::max(y[3] - y[0] + b_.c_l, 0.0));
  }
  void jacobian(double t, const double* y, JacobianSink& sink) const override {
    const double pid = a_.Kp * (command_.value(t) - y[0]) + a_.Ki * y[2] + a_.Kd * (command_.rate(t) - y[1]);
    const bool free = std::abs(pid) < a_.tau_max;
    sink.add(0, 1, 1.0);
    sink.add(1, 0, g_ * ((free ? -a_.Kp : 0.0) - k_));
    sink.add(1, 1, g_ * ((free ? -a_.Kd : 0.0) - a_.b_m));
    sink.add(1, 2, g_ * (free ? a_.Ki : 0.0));
    sink.add(1, 3, g_ * k_);
    sink.add(2, 0, -1.0);
    const bool right = y[0] - b_.c_r - y[3] > 0.0, left = y[3] - y[0] + b_.c_l > 0.0;
    sink.add(3, 0, right || left ? kappa_ : 0.0);
    sink.add(3, 3, right || left ? -kappa_ : 0.0);
  }
  Bandwidth bandwidth() const override { return {3, 3}; }
  std::vector<double> state_scales() const override { return {1.0, 1.0, 1.0, 1.0}; }

 private:
  ActuatorParams a_;
  BacklashParams b_;
  MotorCommand command_;
  double kappa_, g_, k_, mid_;
};

struct Case {
  ActuatorParams actuator;
  BacklashParams backlash_rad;
  std::vector<double> t, v_rad;
};

/// laprotek's actuator and cable load, its identified backlash, and the command an
/// inverse makes of the paper's desired output (10 deg, 0.1 Hz), `duration` s at 1 kHz.
Case laprotek_case(InverseKind kind, double duration) {
  const Scenario s = load_scenario("laprotek");
  Case c;
  c.actuator = actuator_of(s.plant);
  const ActuatorLoad load = cable_load_estimate(s.plant);
  c.actuator.load_inertia = load.inertia;
  c.actuator.coulomb_torque = load.coulomb_torque;
  const BacklashParams p = read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params;
  c.backlash_rad = {p.m, p.c_r / kDeg, p.c_l / kDeg};
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, duration);
  InverseOptions inv;
  inv.kind = kind;
  c.t = d.t;
  c.v_rad = compute_inverse(p, d.t, d.value, inv).v;
  for (double& v : c.v_rad) v /= kDeg;
  return c;
}

/// Largest |fast − CVODE| [deg] over the samples, of the motor angle and of the output.
std::pair<double, double> deviation_from_cvode(const Case& c, const BacklashPlantOptions& options) {
  const BacklashPlantRun fast = run_backlash_plant(c.actuator, c.backlash_rad, c.t, c.v_rad, options);
  ActuatorReference ref(c.actuator, c.backlash_rad, MotorCommand::from_samples(c.t, c.v_rad), 1e7);
  CvodeSettings tight;
  tight.rtol = 1e-10;
  tight.atol = 1e-12;
  tight.max_order = 5;
  tight.max_steps = 10000000;
  const std::vector<double> y0 = {0.0, 0.0, 0.0, 0.0};
  CvodeIntegrator cvode(ref, 0.0, y0, tight);
  double motor = 0.0, output = 0.0;
  for (std::size_t k = 1; k < c.t.size(); ++k) {
    cvode.advance_to(c.t[k]);
    motor = std::max(motor, std::abs(cvode.state()[0] - fast.motor_rad[k]) * kDeg);
    output = std::max(output, std::abs(c.backlash_rad.m * cvode.state()[3] - fast.output_rad[k]) * kDeg);
  }
  return {motor, output};
}

TEST(BacklashPlant, AgreesWithCvodeOnTheSameEquationsWhenTheExactInverseSaturatesTheMotor) {
  // The hardest case: the exact inverse's 3.8 deg jumps saturate the motor and wind up the
  // integrator, so the run crosses the torque limit and the band edges many times.
  const Case c = laprotek_case(InverseKind::exact, 12.0);
  const BacklashPlantRun run = run_backlash_plant(c.actuator, c.backlash_rad, c.t, c.v_rad);
  EXPECT_GT(std::count(run.saturated.begin(), run.saturated.end(), 1), 20);
  EXPECT_GT(run.switched_intervals, 10u);
  const auto [motor, output] = deviation_from_cvode(c, {});
  EXPECT_LT(motor, 1e-3);
  EXPECT_LT(output, 1e-3);
  BacklashPlantOptions rk4;
  rk4.exponential = false;
  rk4.switch_steps = 8;
  const auto [motor_rk4, output_rk4] = deviation_from_cvode(c, rk4);
  EXPECT_LT(motor_rk4, 1e-3);
  EXPECT_LT(output_rk4, 1e-3);
}

TEST(BacklashPlant, AgreesWithCvodeOnTheSmoothInverse) {
  const Case c = laprotek_case(InverseKind::smooth, 12.0);
  const auto [motor, output] = deviation_from_cvode(c, {});
  EXPECT_LT(motor, 1e-3);
  EXPECT_LT(output, 1e-3);
}

TEST(BacklashPlant, FollowsTheStepResponseOfTheSecondOrderLoop) {
  // PD only, no limit, no load: J θ'' = Kp (c − θ) − Kd θ' for a held command c, whose
  // solution is c [1 − e^{−ζ ωn t} (cos ωd t + ζ ωn / ωd sin ωd t)].
  ActuatorParams a;
  a.J_m = 1e-3;
  a.b_m = 0.0;
  a.Kp = 10.0;
  a.Ki = 0.0;
  a.Kd = 0.1;
  a.tau_max = 1e9;
  const double c = 0.1, wn = std::sqrt(a.Kp / a.J_m), zeta = a.Kd / (2.0 * std::sqrt(a.Kp * a.J_m));
  const double wd = wn * std::sqrt(1.0 - zeta * zeta);
  std::vector<double> t, v;
  for (int k = 0; k <= 200; ++k) {
    t.push_back(k * 1e-3);
    v.push_back(c);
  }
  for (const bool exponential : {true, false}) {
    BacklashPlantOptions o;
    o.exponential = exponential;
    const BacklashPlantRun r = run_backlash_plant(a, {1.0, 0.0, 0.0}, t, v, o);
    for (std::size_t k = 0; k < t.size(); ++k) {
      const double exact =
          c * (1.0 - std::exp(-zeta * wn * t[k]) * (std::cos(wd * t[k]) + zeta * wn / wd * std::sin(wd * t[k])));
      ASSERT_NEAR(r.motor_rad[k], exact, 1e-10) << "t = " << t[k] << (exponential ? " exponential" : " rk4");
      ASSERT_EQ(r.output_rad[k], r.motor_rad[k]) << "a backlash of zero width passes the angle";
    }
  }
}

TEST(BacklashPlant, TheCableLoadEstimateIsTheCablePlantsTorqueWhileSliding) {
  // The cable plant's motor following a slow sine: while the output slides the motor
  // pulls the capstan friction, 2 r_m T0 μ Φ by the pull-pull closed form.
  const Scenario s = load_scenario("laprotek", {"plant.N=10"});
  const double expected = cable_load_estimate(s.plant).coulomb_torque;
  EXPECT_NEAR(expected, 2.0 * 0.01 * 20.0 * 0.077 * 3.0 * std::numbers::pi, 1e-12);
  const SimulationLog log =
      simulate(s, MotorCommand::from_trajectory(parse_trajectory("sine:amp=10,freq=0.05")), {5.0, 100.0, true});
  std::size_t sliding = 0;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    if (log.t[k] < 1.0 || log.t[k] > 4.0) continue;  // output sliding up: from 1 s to 4 s
    EXPECT_NEAR(log.motor_torque[k], expected, 0.01 * expected) << "t = " << log.t[k];
    ++sliding;
  }
  EXPECT_GT(sliding, 250u);
}

TEST(BacklashPlant, BadInputIsNamed) {
  ActuatorParams a;
  a.J_m = 0.0;
  const std::vector<double> t = {0.0, 1.0}, v = {0.0, 0.0};
  EXPECT_NE(testing::data_error([&] { (void)run_backlash_plant(a, {1.0, 0.0, 0.0}, t, v); }).find("actuator.J_m"),
            std::string::npos);
  a = {};
  a.coulomb_torque = 0.1;
  EXPECT_NE(testing::data_error([&] { (void)run_backlash_plant(a, {1.0, 0.0, 0.0}, t, v); }).find("non-zero width"),
            std::string::npos);
  a = {};
  const std::vector<double> back = {0.0, 0.0};
  EXPECT_NE(testing::data_error([&] { (void)run_backlash_plant(a, {1.0, 0.0, 0.0}, back, v); }).find("increase"),
            std::string::npos);
}

}  // namespace
}  // namespace cablelash
