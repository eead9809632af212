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

// ---------------------------------------------------------------- models of any kind (issue 16)

namespace cablelash {
namespace {

/// A catheter-like setup in mm in, deg out, on an ideal servo: the desired output a
/// sine of 6 deg at 0.5 Hz about 30 deg, 1 kHz, 6 s, metrics after 2 s (one cycle wipes
/// every play's memory: the stroke 1.2 mm exceeds twice the largest threshold).
EvaluationSetup servo_setup() {
  EvaluationSetup s;
  s.scenario = load_scenario("laprotek");
  s.servo = ServoParams::parse("ideal");
  s.input_unit = "mm";
  s.output_unit = "deg";
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=6,freq=0.5,offset=30"), 1000.0, 6.0);
  s.t = d.t;
  s.u_d = d.value;
  s.settle_s = 2.0;
  return s;
}

PiParams catheter_like_pi() {
  PiParams p;
  p.thresholds = {0.0, 0.1, 0.2, 0.4};
  p.weights = {1.0, 4.0, 2.0, 1.5};  // slope 8.5 + 1.5 deg/mm
  p.linear_gain = 1.5;
  p.offset = 30.0;
  return p;
}

/// The PI sum of plays, written out here (not the library's PiModel): any start, since
/// the run's first cycle wipes it.
std::vector<double> pi_reference(const PiParams& p, const std::vector<double>& v) {
  std::vector<double> z(p.thresholds.size(), v.front()), u(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    u[k] = p.linear_gain * v[k] + p.offset;
    for (std::size_t i = 0; i < z.size(); ++i) {
      z[i] = std::min(std::max(z[i], v[k] - p.thresholds[i]), v[k] + p.thresholds[i]);
      u[k] += p.weights[i] * z[i];
    }
  }
  return u;
}

TEST(ModelPlant, APiPlantIsTheSumOfPlaysOnTheServosPosition) {
  EvaluationSetup s = servo_setup();
  s.inverse_pi = catheter_like_pi();
  const EvaluationReport r = evaluate(s, inverse(InverseKind::none));
  const std::vector<double> u = pi_reference(*s.inverse_pi, r.v);
  double worst = 0.0;
  for (std::size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= s.settle_s) worst = std::max(worst, std::abs(r.u[k] - u[k]));
  EXPECT_LT(worst, 1e-10);
  // none of a PI: the loop's centre line u = (g + sum w) v + d, inverted.
  for (std::size_t k = 0; k < r.t.size(); k += 97) EXPECT_NEAR(r.v[k], (r.u_d[k] - 30.0) / 10.0, 1e-12);
}

TEST(ModelPlant, ThePiInverseOnItsOwnPiPlantTracksExactly) {
  EvaluationSetup s = servo_setup();
  s.inverse_pi = catheter_like_pi();
  // A linear term: the exact inverse has no jumps, and smooth is exact (pi_inverse.hpp).
  for (InverseKind kind : {InverseKind::exact, InverseKind::smooth}) {
    const EvaluationMetrics m = evaluate_metrics(s, inverse(kind));
    EXPECT_LT(m.max_error_deg, 1e-9) << to_string(kind);
  }
  // Without one (g = 0, r_1 > 0) smooth filters the first play's jumps; still close.
  s.inverse_pi->linear_gain = 0.0;
  s.inverse_pi->thresholds = {0.05, 0.1, 0.2, 0.4};
  EXPECT_LT(evaluate_metrics(s, inverse(InverseKind::exact)).max_error_deg, 1e-9);
  const double smooth = evaluate_metrics(s, inverse(InverseKind::smooth)).rms_error_deg;
  EXPECT_GT(smooth, 1e-6);
  EXPECT_LT(smooth, 0.5);
}

/// A rate-dependent PI of the catheter's shape: thresholds grow by 0.3 x the input's speed
/// over 1 mm/s, the speed over the last 20 ms.
RatePiParams catheter_like_rate_pi(double linear_gain, std::vector<double> thresholds) {
  RatePiParams p;
  p.pi.thresholds = std::move(thresholds);
  p.pi.weights = {1.0, 4.0, 2.0, 1.5};
  p.pi.linear_gain = linear_gain;
  p.pi.offset = 30.0;
  p.rate_gain = 0.3;
  p.rate_scale = 1.0;       // [mm/s]
  p.rate_window_s = 0.02;   // [s]
  return p;
}

/// The rate-dependent PI written out here: thresholds r_i (1 + beta |v_{k-1} - v_{k-1-W}| /
/// (W dt) / s) with W = `window` samples (the inputs before the series at v[0]); any start,
/// since the run's first cycle wipes it.
std::vector<double> rate_pi_reference(const RatePiParams& p, const std::vector<double>& v, double dt, long window) {
  auto at = [&](long j) { return v[static_cast<std::size_t>(std::max(0L, j))]; };
  std::vector<double> z(p.pi.thresholds.size(), v.front()), u(v.size());
  for (long k = 0; k < static_cast<long>(v.size()); ++k) {
    const double rate = std::abs(at(k - 1) - at(k - 1 - window)) / (static_cast<double>(window) * dt);
    const double f = 1.0 + p.rate_gain * rate / p.rate_scale;
    double y = p.pi.linear_gain * at(k) + p.pi.offset;
    for (std::size_t i = 0; i < z.size(); ++i) {
      z[i] = std::min(std::max(z[i], at(k) - f * p.pi.thresholds[i]), at(k) + f * p.pi.thresholds[i]);
      y += p.pi.weights[i] * z[i];
    }
    u[static_cast<std::size_t>(k)] = y;
  }
  return u;
}

/// servo_setup() at `rate_hz`.
EvaluationSetup servo_setup_at(double rate_hz) {
  EvaluationSetup s = servo_setup();
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=6,freq=0.5,offset=30"), rate_hz, 6.0);
  s.t = d.t;
  s.u_d = d.value;
  return s;
}

TEST(RatePiPlant, ARatePiPlantIsItsRecursionWithTheWindowInSecondsAt100HzAnd1kHz) {
  // The largest widened threshold (0.3 mm x at most 1 + 0.3 x 1.9) is below half the stroke
  // (1.2 mm): the first cycle wipes the start, and the reference needs none of it.
  const RatePiParams p = catheter_like_rate_pi(1.5, {0.0, 0.1, 0.2, 0.3});
  for (const double rate_hz : {100.0, 1000.0}) {
    EvaluationSetup s = servo_setup_at(rate_hz);
    s.inverse_pi = catheter_like_pi();  // the inverse: another model; the plant: the rate PI
    s.plant_model = PlantModel{p, "rate.json", "0"};
    const EvaluationReport r = evaluate(s, inverse(InverseKind::none));
    const double dt = 1.0 / rate_hz;
    const long window = std::lround(0.02 * rate_hz);  // 2 and 20 samples
    const std::vector<double> u = rate_pi_reference(p, r.v, dt, window);
    const std::vector<double> other = rate_pi_reference(p, r.v, dt, window == 2 ? 20 : 2);
    double worst = 0.0, off = 0.0;
    for (std::size_t k = 0; k < r.t.size(); ++k)
      if (r.t[k] >= s.settle_s) {
        worst = std::max(worst, std::abs(r.u[k] - u[k]));
        off = std::max(off, std::abs(r.u[k] - other[k]));
      }
    EXPECT_LT(worst, 1e-10) << rate_hz << " Hz";
    EXPECT_GT(off, 1e-3) << rate_hz << " Hz: the window in samples would not matter";
    // The params' own model as the plant is the same (--plant backlash of a rate-PI file).
    s.plant_model.reset();
    s.inverse_pi.reset();
    s.inverse_rate_pi = p;
    const EvaluationReport own = evaluate_motor_command(s, r.v);
    for (std::size_t k = 0; k < r.t.size(); ++k)
      if (r.t[k] >= s.settle_s) {
        ASSERT_NEAR(own.u[k], u[k], 1e-10) << rate_hz << " Hz, t " << r.t[k];
      }
  }
}

TEST(RatePiPlant, TheExactRatePiInverseOnItsOwnPlantIsTheIdentityInTheLoop) {
  // With a linear term and without one (g = 0, r_1 > 0: the command jumps at reversals),
  // at 100 Hz and 1 kHz: the plant's output is u_d to 1e-12 from the first sample on (the
  // plant starts where the inverse does).
  for (const bool linear : {true, false}) {
    RatePiParams p = linear ? catheter_like_rate_pi(1.5, {0.0, 0.1, 0.2, 0.3})
                            : catheter_like_rate_pi(0.0, {0.05, 0.1, 0.2, 0.3});
    if (!linear) p.rate_gain = 0.05;  // the jumps' own rate widens the next thresholds: kept small
    for (const double rate_hz : {100.0, 1000.0}) {
      EvaluationSetup s = servo_setup_at(rate_hz);
      s.inverse_rate_pi = p;
      const EvaluationReport r = evaluate(s, inverse(InverseKind::exact));
      double worst = 0.0;
      for (const double e : r.error) worst = std::max(worst, std::abs(e));
      EXPECT_LT(worst, 1e-12) << (linear ? "linear term" : "no linear term") << ", " << rate_hz << " Hz";
      EXPECT_LT(r.metrics.max_error_deg, 1e-12);
      // none: the loop's centre line, (u_d - d) / (g + sum w).
      const double slope = p.pi.linear_gain + 8.5;
      const EvaluationReport none = evaluate(s, inverse(InverseKind::none));
      for (std::size_t k = 0; k < none.t.size(); k += 37) EXPECT_NEAR(none.v[k], (none.u_d[k] - 30.0) / slope, 1e-12);
      EXPECT_GT(none.metrics.rms_error_deg, 0.05);
    }
  }
}

TEST(RatePiPlant, SmoothTendsToTheExactInverseAsOmegaGrows) {
  // No linear term: the exact command jumps by 2 f r_1 at each reversal and smooth ramps the
  // first play's offset u_s = v - y over about 1/omega. As omega grows the zero-order-held
  // filter's output becomes u_s one sample late, so the error on the rate PI's own plant
  // falls towards that of v_exact - u_s[k] + u_s[k-1], computed here from the exact command
  // (y the first play at f_k r_1, f_k from the command's last W = 20 inputs).
  RatePiParams p = catheter_like_rate_pi(0.0, {0.05, 0.1, 0.2, 0.3});
  p.rate_gain = 0.05;
  EvaluationSetup s = servo_setup_at(1000.0);
  s.inverse_rate_pi = p;
  const std::vector<double> v = evaluate(s, inverse(InverseKind::exact)).v;
  std::vector<double> late(v.size());
  double y = v.front(), u_s_last = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double past = v[k >= 21 ? k - 21 : 0], last = v[k >= 1 ? k - 1 : 0];
    const double f = 1.0 + p.rate_gain * std::abs(last - past) / (20 * 0.001) / p.rate_scale;
    y = std::min(std::max(y, v[k] - f * 0.05), v[k] + f * 0.05);
    const double u_s = v[k] - y;
    late[k] = v[k] - u_s + (k > 0 ? u_s_last : u_s);
    u_s_last = u_s;
  }
  const double limit = evaluate_motor_command(s, late).metrics.rms_error_deg;
  EXPECT_GT(limit, 1e-6);
  double last = INFINITY;
  for (const double omega : {20.0, 200.0, 2000.0, 20000.0}) {
    InverseOptions o = inverse(InverseKind::smooth);
    o.omega = omega;
    const double rms = evaluate_metrics(s, o).rms_error_deg;
    EXPECT_LT(rms - limit, 0.5 * (last - limit)) << "omega " << omega;
    last = rms;
  }
  EXPECT_NEAR(last, limit, 0.01 * limit);
  s.inverse_rate_pi = catheter_like_rate_pi(1.5, {0.0, 0.1, 0.2, 0.3});
  EXPECT_LT(evaluate_metrics(s, inverse(InverseKind::smooth)).max_error_deg, 1e-12);
  // zhou is a backlash's inverse.
  EXPECT_THROW((void)evaluate_metrics(s, inverse(InverseKind::zhou)), FieldError);
}

TEST(ModelPlant, ABacklashShiftedByDeltaLeavesTheErrorMDelta) {
  // B'(v) = B(v - delta): under B's exact inverse the output is u_d - m delta once the
  // plant's start is wiped, so the max and the rms error are both m delta = 0.2 deg.
  EvaluationSetup s = servo_setup();
  s.backlash = {2.0, 14.0, 13.0};
  s.plant_model = PlantModel{BacklashParams{2.0, 14.1, 13.1}, "shifted.json", "0"};
  const EvaluationMetrics m = evaluate_metrics(s, inverse(InverseKind::exact));
  EXPECT_NEAR(m.max_error_deg, 0.2, 1e-9);
  EXPECT_NEAR(m.rms_error_deg, 0.2, 1e-9);
  // And the PI of that shifted backlash is the same plant (one operator, pi_model.hpp).
  s.plant_model->params = PiParams::from_backlash(BacklashParams{2.0, 14.1, 13.1});
  EXPECT_NEAR(evaluate_metrics(s, inverse(InverseKind::exact)).rms_error_deg, 0.2, 1e-9);
}

TEST(ModelPlant, APiPlantBehindTheScenariosMotorRefusesTheFrictionLoad) {
  EvaluationSetup s = laprotek_setup(PlantKind::backlash, 3.0, 1.0);
  s.inverse_pi = PiParams::from_backlash(s.backlash);
  EXPECT_NE(testing::error_message<UsageError>([&] { (void)evaluate_metrics(s, inverse(InverseKind::exact)); })
                .find("coulomb_torque: the cable's friction load acts across a backlash's band"),
            std::string::npos);
  // Without it, the motor's angle under its inertia then the one-operator PI: the
  // backlash's own plant without friction, to rounding.
  s.load.coulomb_torque = 0.0;
  const double pi = evaluate_metrics(s, inverse(InverseKind::exact)).max_error_deg;
  s.inverse_pi.reset();
  EXPECT_NEAR(pi, evaluate_metrics(s, inverse(InverseKind::exact)).max_error_deg, 1e-9);
}

TEST(ModelPlant, TheCablePlantTakesNoPlantModel) {
  EvaluationSetup s = laprotek_setup(PlantKind::cable, 3.0, 1.0);
  s.plant_model = PlantModel{s.backlash, "other.json", "0"};
  EXPECT_NE(testing::error_message<UsageError>([&] { s.validate(); }).find("plant model: other.json is a model plant"),
            std::string::npos);
}

}  // namespace
}  // namespace cablelash
