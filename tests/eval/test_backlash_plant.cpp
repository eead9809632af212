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
#include "cablelash/eval/evaluation.hpp"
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

/// The backlash plant's equations integrated independently of its exact steps: classic
/// RK4 with a fixed step of at most `max_step` [s] through every sample interval, the
/// command interpolated linearly (its value and the segment's slope), the play clamped
/// into the band after each step. Motor angle and output [rad] at the samples.
std::pair<std::vector<double>, std::vector<double>> fixed_step_reference(const Case& c, double max_step) {
  const ActuatorParams& a = c.actuator;
  const BacklashParams& b = c.backlash_rad;
  const double g = 1.0 / (a.J_m + a.load_inertia), mid = 0.5 * (b.c_r + b.c_l);
  const double k = a.coulomb_torque > 0.0 ? a.coulomb_torque / (0.5 * (b.c_r - b.c_l)) : 0.0;
  double th = 0.0, om = 0.0, in = 0.0, s = std::clamp(0.0, -b.c_r, -b.c_l);
  auto play = [&](double x, double theta) { return std::clamp(x, theta - b.c_r, theta - b.c_l); };
  struct D { double th, om, in; };
  auto f = [&](double cmd, double rate, double theta, double omega, double integral) -> D {
    const double tau = std::clamp(a.Kp * (cmd - theta) + a.Ki * integral + a.Kd * (rate - omega), -a.tau_max, a.tau_max);
    const double load = -k * (theta - play(s, theta) - mid);
    return {omega, g * (tau - a.b_m * omega + load), cmd - theta};
  };
  std::vector<double> motor(c.t.size()), output(c.t.size());
  for (std::size_t i = 0; i < c.t.size(); ++i) {
    motor[i] = th;
    output[i] = b.m * s;
    if (i + 1 == c.t.size()) break;
    const double span = c.t[i + 1] - c.t[i], rate = (c.v_rad[i + 1] - c.v_rad[i]) / span;
    const int steps = static_cast<int>(std::ceil(span / max_step));
    const double h = span / steps;
    for (int j = 0; j < steps; ++j) {
      const double c0 = c.v_rad[i] + rate * j * h, c1 = c0 + 0.5 * h * rate, c2 = c0 + h * rate;
      const D k1 = f(c0, rate, th, om, in);
      const D k2 = f(c1, rate, th + 0.5 * h * k1.th, om + 0.5 * h * k1.om, in + 0.5 * h * k1.in);
      const D k3 = f(c1, rate, th + 0.5 * h * k2.th, om + 0.5 * h * k2.om, in + 0.5 * h * k2.in);
      const D k4 = f(c2, rate, th + h * k3.th, om + h * k3.om, in + h * k3.in);
      th += h / 6.0 * (k1.th + 2.0 * (k2.th + k3.th) + k4.th);
      om += h / 6.0 * (k1.om + 2.0 * (k2.om + k3.om) + k4.om);
      in += h / 6.0 * (k1.in + 2.0 * (k2.in + k3.in) + k4.in);
      s = play(s, th);
    }
  }
  return {motor, output};
}

/// laprotek's actuator, load and identified backlash; the desired output u_d sampled at
/// `rate_hz`, its `inverse` command.
EvaluationSetup laprotek_at(PlantKind plant, const std::string& spec, double rate_hz, double duration, double settle) {
  EvaluationSetup s;
  s.plant = plant;
  s.scenario = load_scenario("laprotek");
  s.backlash = read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params;
  s.load = cable_load_estimate(s.scenario.plant);
  const SampledTrajectory d = sample_trajectory(parse_trajectory(spec), rate_hz, duration);
  s.t = d.t;
  s.u_d = d.value;
  s.settle_s = settle;
  return s;
}

/// The plant's motor and output against fixed_step_reference's at every sample [deg].
std::pair<double, double> deviation_from_fixed_step(const EvaluationSetup& setup, const InverseOptions& inverse) {
  Case c;
  c.actuator = loaded_actuator(setup);
  c.backlash_rad = {setup.backlash.m, setup.backlash.c_r / kDeg, setup.backlash.c_l / kDeg};
  c.t = setup.t;
  c.v_rad = compute_inverse(setup.backlash, setup.t, setup.u_d, inverse).v;
  for (double& v : c.v_rad) v /= kDeg;
  const BacklashPlantRun run = run_backlash_plant(c.actuator, c.backlash_rad, c.t, c.v_rad);
  const auto [motor, output] = fixed_step_reference(c, 2e-5);
  double motor_dev = 0.0, output_dev = 0.0;
  for (std::size_t k = 0; k < c.t.size(); ++k) {
    motor_dev = std::max(motor_dev, std::abs(run.motor_rad[k] - motor[k]) * kDeg);
    output_dev = std::max(output_dev, std::abs(run.output_rad[k] - output[k]) * kDeg);
  }
  return {motor_dev, output_dev};
}

TEST(BacklashPlant, IsRightAtEveryCommandRateAgainstAFixedStepIntegrationAndTheCablePlant) {
  // Issue 17: at a 1 Hz command the plant took one exact step per second and redid a
  // switching one with 32 RK4 steps of 31 ms, 10x the actuator's 3 ms time scale (18187 deg
  // of error). It sub-steps by that time scale now, at any rate.
  const std::string spec = "sine:amp=10,freq=0.05";
  const std::vector<double> rates = {1.0, 2.0, 10.0, 100.0, 1000.0};  // [Hz]
  std::vector<double> fast_error, cable_error;  // [deg] none's maximum error, t >= 10 s
  for (const double rate : rates) {
    SCOPED_TRACE("command rate " + std::to_string(rate) + " Hz");
    const EvaluationSetup fast = laprotek_at(PlantKind::backlash, spec, rate, 30.0, 10.0);
    for (const InverseKind kind : {InverseKind::none, InverseKind::smooth}) {
      InverseOptions inv;
      inv.kind = kind;
      const auto [motor, output] = deviation_from_fixed_step(fast, inv);
      EXPECT_LT(motor, 1e-4) << to_string(kind);
      EXPECT_LT(output, 1e-4) << to_string(kind);
    }
    fast_error.push_back(evaluate(fast, InverseOptions{InverseKind::none}).metrics.max_error_deg);
    EvaluationSetup cable = fast;
    cable.plant = PlantKind::cable;
    cable_error.push_back(evaluate(cable, InverseOptions{InverseKind::none}).metrics.max_error_deg);
  }
  // The uncompensated error is half the band plus a little lag at every rate, on both
  // plants (measured 1.917 .. 1.938 deg backlash, 1.917 .. 1.933 cable), and the two
  // plants move together from rate to rate (the sampled desired output differs).
  const BacklashParams b = laprotek_at(PlantKind::backlash, spec, 1.0, 30.0, 10.0).backlash;
  const double half = b.m * (b.c_r - b.c_l) / 2.0;
  for (std::size_t i = 0; i < rates.size(); ++i) {
    SCOPED_TRACE("command rate " + std::to_string(rates[i]) + " Hz");
    EXPECT_GT(fast_error[i], half - 0.01);
    EXPECT_LT(fast_error[i], half + 0.05);
    EXPECT_NEAR(fast_error[i], cable_error[i], 0.02 * cable_error[i]);
    EXPECT_NEAR(fast_error[i] / fast_error.back(), cable_error[i] / cable_error.back(), 0.015);
  }
}

TEST(BacklashPlant, IsRightOnADesiredOutputSampledUnevenlyEveryOneToFiveSeconds) {
  // A --desired CSV logged every 1-5 s: a new sub-step length in every interval.
  EvaluationSetup s = laprotek_at(PlantKind::backlash, "sine:amp=10,freq=0.1", 1000.0, 2.0, 0.0);
  const Trajectory wanted = parse_trajectory("sine:amp=10,freq=0.02");
  s.t.clear();
  s.u_d.clear();
  const double steps[] = {1.0, 3.5, 2.0, 5.0, 1.25, 4.0, 2.75};  // [s]
  for (double t = 0.0, i = 0; t <= 120.0; t += steps[static_cast<int>(i++) % 7]) {
    s.t.push_back(t);
    s.u_d.push_back(wanted.value(t));
  }
  s.settle_s = 50.0;
  for (const InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
    InverseOptions inv;
    inv.kind = kind;
    const auto [motor, output] = deviation_from_fixed_step(s, inv);
    EXPECT_LT(motor, 1e-4) << to_string(kind);
    EXPECT_LT(output, 1e-4) << to_string(kind);
  }
  const double half = s.backlash.m * (s.backlash.c_r - s.backlash.c_l) / 2.0;
  const double none = evaluate(s, InverseOptions{InverseKind::none}).metrics.max_error_deg;
  EXPECT_GT(none, half - 0.01);
  EXPECT_LT(none, half + 0.05);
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
  EXPECT_NE(testing::data_error([&] { (void)run_backlash_plant(a, {1.0, 0.0, 0.0}, t, v); })
                .find("Coulomb torque 0.1 N m reverses across the band and needs c_r > c_l"),
            std::string::npos);
  a = {};
  const std::vector<double> back = {0.0, 0.0};
  EXPECT_NE(testing::data_error([&] { (void)run_backlash_plant(a, {1.0, 0.0, 0.0}, back, v); }).find("increase"),
            std::string::npos);
}

}  // namespace
}  // namespace cablelash
