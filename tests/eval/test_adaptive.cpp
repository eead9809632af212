// The adaptive loop: its moving detection is identify's, without adaptation it is
// evaluate()'s fixed inverse, RLS finds the plant's backlash, the guard holds what it must,
// and the paper's polymer experiment (section IV.B, Fig. 7) on the relaxing backlash plant.
#include "cablelash/eval/adaptive.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/closed_loop.hpp"
#include "cablelash/identify/identify.hpp"
#include "error_message.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/plant/simulate.hpp"

namespace cablelash {
namespace {

EvaluationSetup setup_of(const std::string& scenario, PlantKind plant, const BacklashParams& b, const std::string& spec,
                         double duration, double rate = 1000.0) {
  EvaluationSetup s;
  s.plant = plant;
  s.scenario = load_scenario(scenario);
  s.backlash = b;
  s.load = cable_load_estimate(s.scenario.plant);
  const SampledTrajectory d = sample_trajectory(parse_trajectory(spec), rate, duration);
  s.t = d.t;
  s.u_d = d.value;
  s.settle_s = 0.0;
  return s;
}

InverseOptions smooth() {
  InverseOptions o;
  o.kind = InverseKind::smooth;
  o.zeta = 1.0;
  o.omega = 50.0;
  return o;
}

BacklashParams laprotek_params() {
  return read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params;
}

constexpr const char* kPapersTrajectory = "sine:amp=45,freq=0.05+trapezoid:amp=135,start=80,end=190,ramp=5";

/// The polymer cable plant's B over its first 20 s cycle under v = u_d (the paper's
/// trajectory): identify_batch on the simulated true motor and output angles [deg].
BacklashParams polymer_cable_band() {
  const Scenario sc = load_scenario("polymer");
  const SimulationLog log = simulate(sc, MotorCommand::from_trajectory(parse_trajectory(kPapersTrajectory)), {20.0, 200.0, true});
  std::vector<double> v(log.t.size()), u(log.t.size());
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    v[k] = log.motor_true[k] * 180.0 / std::numbers::pi;
    u[k] = log.output_true[k] * 180.0 / std::numbers::pi;
  }
  BatchOptions o;
  o.standard_errors = false;
  return identify_batch(log.t, v, u, o).params;
}

TEST(CausalMovingDetector, LabelsAreDetectMovingsOnTheSamplesItHasDecided) {
  // A quantized 0.025 deg output that moves, holds (the backlash band) and moves back.
  std::vector<double> t, u;
  for (int k = 0; k <= 20000; ++k) {
    const double time = 1e-3 * k;
    const double x = std::clamp(10.0 * std::sin(2.0 * std::numbers::pi * 0.1 * time), -7.0, 7.0);
    t.push_back(time);
    u.push_back(0.025 * std::round(x / 0.025));
  }
  MovingOptions o;
  o.window_s = 0.05;
  o.threshold = 2.0;
  o.trim_s = 0.025;
  const MovingDetection offline = detect_moving(t, u, o);
  CausalMovingDetector online(o.window_s, o.threshold, o.trim_s);
  for (std::size_t k = 0; k < t.size(); ++k) online.push(t[k], u[k]);
  const std::vector<Motion>& labels = online.labels();
  ASSERT_GE(labels.size(), t.size() - 60) << "at most window/2 + trim = 50 ms undecided";
  std::size_t moving = 0;
  for (std::size_t k = 0; k < labels.size(); ++k) {
    ASSERT_EQ(labels[k], offline.motion[k]) << "sample " << k;
    moving += labels[k] != Motion::still;
  }
  EXPECT_GT(moving, 5000u);
  EXPECT_LT(moving, 15000u);
  EXPECT_DOUBLE_EQ(online.delay(), 0.05);
}

TEST(Adaptive, WithoutAdaptationItIsEvaluatesFixedInverseBitForBit) {
  const EvaluationSetup s = setup_of("laprotek", PlantKind::backlash, laprotek_params(), "sine:amp=10,freq=0.1", 20.0);
  for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::zhou, InverseKind::smooth}) {
    InverseOptions inv = smooth();
    inv.kind = kind;
    AdaptiveOptions fixed;
    fixed.rls = false;
    fixed.initial = s.backlash;
    const AdaptiveReport a = evaluate_adaptive(s, inv, fixed);
    const EvaluationReport e = evaluate(s, inv);
    ASSERT_EQ(a.run.v, e.v) << to_string(kind);
    ASSERT_EQ(a.run.u, e.u) << to_string(kind);
    EXPECT_EQ(a.run.metrics.max_error_deg, e.metrics.max_error_deg);
    EXPECT_TRUE(a.estimates.empty());
  }
}

TEST(Adaptive, APlantModelIsTheLoopsPlantABacklashOrAPiBehindEveryDrive) {
  // --plant params:FILE of a backlash: the loop's plant is that B, the fixed inverse the
  // setup's, bit for bit as evaluate's.
  EvaluationSetup s = setup_of("laprotek", PlantKind::backlash, laprotek_params(), "sine:amp=10,freq=0.1", 6.0);
  BacklashParams other = s.backlash;
  other.c_r += 0.3;
  s.plant_model = PlantModel{other, "other.json", "0"};
  AdaptiveOptions fixed;
  fixed.rls = false;
  fixed.initial = s.backlash;
  const AdaptiveReport a = evaluate_adaptive(s, smooth(), fixed);
  const EvaluationReport e = evaluate(s, smooth());
  ASSERT_EQ(a.run.u, e.u);
  EvaluationSetup plain = s;
  plain.plant_model.reset();
  EXPECT_NE(evaluate(plain, smooth()).u, e.u);  // the plant model mattered
  // A PI plant (the scenario's motor, no friction load across a band, then the PI): the
  // fixed backlash inverse's run is evaluate's.
  s.plant_model->params = PiParams{{0.5, 2.0}, {0.6, 0.4}, 0.05, 0.2};
  s.load.coulomb_torque = 0.0;
  const AdaptiveReport pa = evaluate_adaptive(s, smooth(), fixed);
  const EvaluationReport pe = evaluate(s, smooth());
  ASSERT_EQ(pa.run.u.size(), pe.u.size());
  for (std::size_t k = 0; k < pe.u.size(); ++k) ASSERT_NEAR(pa.run.u[k], pe.u[k], 1e-12) << k;
  // Behind a position servo, an identified actuator, and with a rate PI: the loop runs them
  // too, evaluate's fixed inverse without adaptation (tests/eval/test_adaptive_drives.cpp).
  s.servo = ServoParams::parse("ideal");
  const AdaptiveReport sa = evaluate_adaptive(s, smooth(), fixed);
  const EvaluationReport se = evaluate(s, smooth());
  ASSERT_EQ(sa.run.v, se.v);
  ASSERT_EQ(sa.run.u, se.u);
}

TEST(Adaptive, OnTheCablePlantWithoutAdaptationItIsEvaluatesRunBitForBit) {
  // Without RLS every command is known at once: one block, evaluate's integration.
  const EvaluationSetup s = setup_of("laprotek", PlantKind::cable, laprotek_params(), "sine:amp=10,freq=0.1", 6.0);
  AdaptiveOptions fixed;
  fixed.rls = false;
  fixed.initial = s.backlash;
  const AdaptiveReport a = evaluate_adaptive(s, smooth(), fixed);
  const EvaluationReport e = evaluate(s, smooth());
  ASSERT_EQ(a.run.v, e.v);
  ASSERT_EQ(a.run.u, e.u);
  ASSERT_EQ(a.run.torque, e.torque);
  ASSERT_TRUE(a.run.metrics.solver.has_value());
  EXPECT_EQ(a.run.metrics.solver->steps, e.metrics.solver->steps);
}

TEST(Adaptive, OnTheCablePlantWithRlsTheRunIsTheCablePlantUnderItsOwnCommand) {
  // With RLS the loop stops CVODE at every offer (the next commands are not known before);
  // the reference: evaluate of the loop's own command with tolerances 10^4 tighter.
  EvaluationSetup s = setup_of("laprotek", PlantKind::cable, laprotek_params(), "sine:amp=10,freq=0.1", 6.0);
  s.scenario.plant.N = 6;  // a coarser cable: the same loop, the tight runs in seconds
  AdaptiveOptions o;
  o.min_updates = 100;
  const AdaptiveReport a = evaluate_adaptive(s, smooth(), o);
  EXPECT_GT(a.stats.accepted, 10u);
  EvaluationSetup tight = s;
  tight.scenario.solver.rtol = 1e-10;
  tight.scenario.solver.atol = 1e-11;
  const EvaluationReport ref = evaluate_motor_command(tight, a.run.v);
  const EvaluationReport e = evaluate_motor_command(s, a.run.v);
  double loop = 0.0, plain = 0.0;
  for (std::size_t k = 0; k < ref.u.size(); ++k) {
    loop = std::max(loop, std::abs(a.run.u[k] - ref.u[k]));
    plain = std::max(plain, std::abs(e.u[k] - ref.u[k]));
  }
  EXPECT_LT(loop, 1e-3);       // [deg]
  EXPECT_LT(loop, 3.0 * plain + 1e-5) << "as accurate as evaluate's own integration (" << plain << " deg)";
  // At the tight tolerance the loop converges to the same solution.
  const AdaptiveReport at = evaluate_adaptive(tight, smooth(), o);
  const EvaluationReport rt = evaluate_motor_command(tight, at.run.v);
  double converged = 0.0;
  for (std::size_t k = 0; k < rt.u.size(); ++k) converged = std::max(converged, std::abs(at.run.u[k] - rt.u[k]));
  EXPECT_LT(converged, 1e-6);  // [deg]
}

/// An identified actuator (identify-actuator's model) with a dead time of 2 samples.
ActuatorModel a_fitted_actuator() {
  ActuatorModel m;  // omega_n 60 rad/s, zeta 0.8; a friction load of a quarter of its torque limit
  m.kp = 3600.0;
  m.ki = 20000.0;
  m.kd = 96.0;
  m.accel_limit = 8000.0;
  m.viscous = 0.5;
  m.coulomb = 2000.0;
  m.load_width = 2.0;
  m.dead_time = 0.002;
  return m;
}

TEST(Adaptive, WithAnIdentifiedActuatorAndNoAdaptationItIsEvaluatesRunBitForBit) {
  EvaluationSetup s = setup_of("laprotek", PlantKind::backlash, laprotek_params(), "sine:amp=10,freq=0.1", 12.0);
  s.actuator_model = a_fitted_actuator();
  for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
    InverseOptions inv = smooth();
    inv.kind = kind;
    AdaptiveOptions fixed;
    fixed.rls = false;
    fixed.initial = s.backlash;
    const AdaptiveReport a = evaluate_adaptive(s, inv, fixed);
    const EvaluationReport e = evaluate(s, inv);
    ASSERT_EQ(a.run.v, e.v) << to_string(kind);
    ASSERT_EQ(a.run.motor, e.motor) << to_string(kind);
    ASSERT_EQ(a.run.u, e.u) << to_string(kind);
    EXPECT_EQ(a.run.metrics.saturation_fraction, e.metrics.saturation_fraction);
  }
}

TEST(Adaptive, WithAnIdentifiedActuatorRlsFindsTheBandAndTheRunIsTheActuatorUnderItsCommand) {
  const BacklashParams truth = laprotek_params();
  EvaluationSetup s = setup_of("laprotek", PlantKind::backlash, truth, "sine:amp=10,freq=0.1", 30.0);
  s.actuator_model = a_fitted_actuator();
  AdaptiveOptions o;  // from no knowledge
  const AdaptiveReport a = evaluate_adaptive(s, smooth(), o);
  const BacklashParams& p = a.stats.final_estimate;
  EXPECT_NEAR(p.m, truth.m, 0.005);
  EXPECT_NEAR(p.c_r, truth.c_r, 0.05);
  EXPECT_NEAR(p.c_l, truth.c_l, 0.05);
  EXPECT_GT(a.stats.accepted, 100u);
  // The loop steps the model block by block (ActuatorStepper) over the commands decided: causal,
  // so its motor angle is the model's under the whole command, to the last bit.
  const EvaluationReport e = evaluate_motor_command(s, a.run.v);
  ASSERT_EQ(a.run.motor, e.motor);
  ASSERT_EQ(a.run.u, e.u);
  // And the learnt inverse works: the last cycle within a few hundredths of the one with
  // the true backlash.
  AdaptiveOptions known;
  known.rls = false;
  known.initial = truth;
  const AdaptiveReport k = evaluate_adaptive(s, smooth(), known);
  EXPECT_LT(max_error_per_cycle(a.run.t, a.run.error, 10.0).back(),
            max_error_per_cycle(k.run.t, k.run.error, 10.0).back() + 0.03);
}

TEST(Adaptive, RlsFindsTheBacklashPlantsParametersFromTheQuantizedEncoders) {
  const BacklashParams truth = laprotek_params();
  const EvaluationSetup s = setup_of("laprotek", PlantKind::backlash, truth, "sine:amp=10,freq=0.1", 30.0);
  AdaptiveOptions o;  // from no knowledge: the inverse is `none` until RLS has seen both ways
  const AdaptiveReport a = evaluate_adaptive(s, smooth(), o);
  const BacklashParams& p = a.stats.final_estimate;
  // Encoders 0.18 deg (motor) and 0.025 deg (output): the offsets to a few hundredths.
  EXPECT_NEAR(p.m, truth.m, 0.005);
  EXPECT_NEAR(p.c_r, truth.c_r, 0.05);
  EXPECT_NEAR(p.c_l, truth.c_l, 0.05);
  EXPECT_GT(a.stats.accepted, 100u);
  EXPECT_EQ(a.stats.accepted + a.stats.held_warmup + a.stats.held_covariance + a.stats.held_invalid +
                a.stats.held_change,
            a.stats.offered);
  EXPECT_EQ(a.stats.moving_up + a.stats.moving_down, a.stats.rls_updates);
  // The last cycle with the learnt inverse is as good as the one with the true parameters.
  AdaptiveOptions known;
  known.rls = false;
  known.initial = truth;
  const AdaptiveReport k = evaluate_adaptive(s, smooth(), known);
  const double adaptive_last = max_error_per_cycle(a.run.t, a.run.error, 10.0).back();
  const double known_last = max_error_per_cycle(k.run.t, k.run.error, 10.0).back();
  EXPECT_LT(adaptive_last, known_last + 0.03);
  // The estimates' history: ±2σ known once RLS has residuals, rows at the update rate.
  ASSERT_NEAR(static_cast<double>(a.estimates.size()), 30.0 * o.update_rate_hz, 1.0);
  EXPECT_GT(a.estimates.back().c_r_2sigma, 0.0);
  EXPECT_LT(a.estimates.back().c_r_2sigma, 0.05);
}

TEST(Adaptive, TheGuardHoldsTheLastGoodEstimateAndCountsWhy) {
  const EvaluationSetup s = setup_of("laprotek", PlantKind::backlash, laprotek_params(), "sine:amp=10,freq=0.1", 20.0);
  {
    AdaptiveOptions o;
    o.max_condition = 1.0 + 1e-9;  // no real covariance is this well conditioned
    const AdaptiveReport a = evaluate_adaptive(s, smooth(), o);
    EXPECT_EQ(a.stats.accepted, 0u);
    EXPECT_GT(a.stats.held_covariance, 0u);
    EXPECT_EQ(a.stats.held_warmup + a.stats.held_covariance, a.stats.offered);
    EXPECT_EQ(a.stats.final_estimate.c_r, o.initial.c_r);
    for (const EstimateRow& r : a.estimates) EXPECT_NE(r.event, "accepted");
  }
  {
    AdaptiveOptions o;
    o.max_offset_rate_deg_s = 1e-3;  // the offsets may move 0.02 deg in 20 s: RLS wants 1.9
    const AdaptiveReport a = evaluate_adaptive(s, smooth(), o);
    EXPECT_GT(a.stats.held_change, 0u);
    EXPECT_EQ(a.stats.accepted, 0u);
    EXPECT_EQ(a.stats.final_estimate.c_r, 0.0);
  }
  AdaptiveOptions bad;
  bad.forgetting = 1.5;
  EXPECT_THROW((void)evaluate_adaptive(s, smooth(), bad), UsageError);
}

TEST(BacklashDrift, TheBandScalesWithTheRelaxingPretension) {
  CablePlantParams p;
  p.visco_alpha = 1.0;
  p.visco_tau = 60.0;
  const BacklashDrift d = BacklashDrift::relaxation_of(p, 10.0);
  const BacklashParams ref{0.9, 20.0, -10.0};
  const BacklashParams at_ref = d.at(ref, 10.0);
  EXPECT_DOUBLE_EQ(at_ref.c_r, 20.0);
  EXPECT_DOUBLE_EQ(at_ref.c_l, -10.0);
  // T(∞)/T(10) = (1/2) / ((1 + e^{-1/6}) / 2): the half-width 15 shrinks by that, around 5.
  const double ratio = 1.0 / (1.0 + std::exp(-10.0 / 60.0));
  const BacklashParams late = d.at(ref, 1e6);
  EXPECT_NEAR(late.c_r, 5.0 + 15.0 * ratio, 1e-12);
  EXPECT_NEAR(late.c_l, 5.0 - 15.0 * ratio, 1e-12);
  EXPECT_EQ(late.m, 0.9);
}

TEST(Adaptive, ReproducesThePapersPolymerExperimentOnTheRelaxingBacklashPlant) {
  // polymer, the paper's trajectory (45 deg sine at 0.05 Hz + 135 deg trapezoid 80-190 s),
  // 250 s. The plant: the cable plant's backlash over 0-20 s (identified here on its true
  // angles; docs/plant.md: m 0.961, +18.77 / -17.18 deg) relaxing with the scenario's
  // standard linear solid (α 1, τ 60 s).
  EvaluationSetup s = setup_of("polymer", PlantKind::backlash, polymer_cable_band(), kPapersTrajectory, 250.0, 500.0);
  const BacklashDrift drift = BacklashDrift::relaxation_of(s.scenario.plant, 10.0);
  InverseOptions none;
  none.kind = InverseKind::none;
  AdaptiveOptions constant_gain;
  constant_gain.rls = false;
  const AdaptiveReport uncompensated = evaluate_adaptive(s, none, constant_gain, drift);
  // The fixed inverse: batch identification on the first cycle of the uncompensated log
  // (encoders 0.18 deg, as logged).
  std::vector<double> t, v, u;
  for (std::size_t k = 0; k < s.t.size() && s.t[k] < 20.0; ++k) {
    t.push_back(s.t[k]);
    v.push_back(0.18 * std::round(uncompensated.run.motor[k] / 0.18));
    u.push_back(0.18 * std::round(uncompensated.run.u[k] / 0.18));
  }
  BatchOptions batch;
  batch.moving.window_s = 0.3;
  AdaptiveOptions fixed;
  fixed.rls = false;
  fixed.initial = identify_batch(t, v, u, batch).params;
  const AdaptiveReport fixed_run = evaluate_adaptive(s, smooth(), fixed, drift);
  AdaptiveOptions online;  // from no knowledge (the first cycle is uncompensated)
  const AdaptiveReport rls = evaluate_adaptive(s, smooth(), online, drift);

  const std::vector<double> n = max_error_per_cycle(s.t, uncompensated.run.error, 20.0);
  const std::vector<double> f = max_error_per_cycle(s.t, fixed_run.run.error, 20.0);
  const std::vector<double> a = max_error_per_cycle(s.t, rls.run.error, 20.0);
  ASSERT_EQ(a.size(), 13u);
  EXPECT_GT(n[0], 15.0) << "the paper: up to 25 deg without compensation";
  for (std::size_t c = 4; c < a.size(); ++c) EXPECT_LT(a[c], 3.0) << "cycle " << c + 1;
  EXPECT_GE(f.back(), 5.0 * a.back()) << "fixed " << f.back() << ", rls " << a.back();
  EXPECT_LT(f[1], n[1]) << "the fixed inverse helps while the backlash is still the identified one";
  EXPECT_EQ(rls.stats.held_invalid + rls.stats.held_covariance, 0u);
}

TEST(Adaptive, MeetsThePapersFig7OnThePolymerCablePlantThroughThePulsesRise) {
  // The paper's polymer experiment on the cable plant, shortened to the first 100 s (four
  // sine cycles, then the 135 deg pulse's rise to 180 deg at 80-85 s and 15 s there) and a
  // 100 Hz command, so that it costs seconds; the full 250 s are in the README.
  // The paper (section IV.B, Fig. 7c): up to 25 deg without compensation, under 3 deg after
  // four cycles with online RLS and the smooth inverse.
  const Scenario sc = load_scenario("polymer");
  const double duration = 100.0;  // [s]
  // Uncompensated (v = u_d, no knowledge): both cables taut at 180 deg (above 5 % of the
  // pretension, polymer_pulse's "slack") and the error within the paper's 25 deg.
  const Trajectory desired = parse_trajectory(kPapersTrajectory);
  const SimulationLog log = simulate(sc, MotorCommand::from_trajectory(desired), {duration, 100.0, true});
  double min_tension = 1e9, max_error = 0.0;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    for (const auto* T : {&log.tension_A_motor, &log.tension_A_output, &log.tension_B_motor, &log.tension_B_output})
      min_tension = std::min(min_tension, (*T)[k]);
    max_error = std::max(max_error, std::abs(desired.value(log.t[k]) - log.output_true[k] * 180.0 / std::numbers::pi));
  }
  EXPECT_GT(min_tension, 0.05 * sc.plant.T0) << "a cable goes slack";
  EXPECT_LT(max_error, 25.0);
  EXPECT_GT(max_error, 15.0) << "the backlash is tens of degrees wide";
  // Online RLS from no knowledge (its first cycle uncompensated) through the closed loop.
  const EvaluationSetup s = setup_of("polymer", PlantKind::cable, {1.0, 0.0, 0.0}, kPapersTrajectory, duration, 100.0);
  AdaptiveOptions online;
  online.forgetting = 0.999;
  const AdaptiveReport rls = evaluate_adaptive(s, smooth(), online);
  const std::vector<double> a = max_error_per_cycle(s.t, rls.run.error, 20.0);
  ASSERT_EQ(a.size(), 6u) << "five cycles and the sample at 100 s";
  EXPECT_GT(a[0], 15.0) << "the first cycle is uncompensated";
  for (std::size_t c = 1; c < 4; ++c) EXPECT_LT(a[c], 0.5 * a[0]) << "cycle " << c + 1 << ": RLS has learnt";
  EXPECT_LT(a[4], 3.0) << "the fifth cycle, with the pulse's rise to 180 deg";
  EXPECT_LT(a[5], 3.0) << "at 100 s";
  EXPECT_EQ(rls.stats.held_invalid + rls.stats.held_covariance, 0u);
}

TEST(Adaptive, OnTheCablePlantRlsFindsTheBacklashTheOfflineIdentificationFinds) {
  // laprotek cable plant, 20 s: the reference is identify_batch on a separate probe run.
  const Scenario scenario = load_scenario("laprotek");
  const BacklashParams offline = identify_plant_backlash(scenario, parse_trajectory("sine:amp=12,freq=0.1"), 20.0);
  const EvaluationSetup s = setup_of("laprotek", PlantKind::cable, offline, "sine:amp=10,freq=0.1", 20.0);
  AdaptiveOptions o;
  const AdaptiveReport a = evaluate_adaptive(s, smooth(), o);
  EXPECT_NEAR(a.stats.final_estimate.m, offline.m, 0.01);
  EXPECT_NEAR(a.stats.final_estimate.c_r, offline.c_r, 0.1);
  EXPECT_NEAR(a.stats.final_estimate.c_l, offline.c_l, 0.1);
  EXPECT_GT(a.stats.accepted, 50u);
}

// ---------------------------------------------------------------- a PI inverse

/// The laprotek motor (no friction load: a PI plant has no band for it to act across)
/// driving the PI `plant`, the inverse a PI of the same thresholds.
EvaluationSetup pi_setup(const PiParams& plant, const PiParams& inverse, double duration) {
  EvaluationSetup s = setup_of("laprotek", PlantKind::backlash, BacklashParams{1.0, 0.0, 0.0}, "sine:amp=10,freq=0.1",
                               duration);
  s.load.coulomb_torque = 0.0;
  s.inverse_pi = inverse;
  s.plant_model = PlantModel{plant, "plant.json", "0"};
  return s;
}

// The plant's PI and a wrong initial one (same thresholds, other weights, gain, offset).
const PiParams kPiPlant{{1.0, 3.0, 6.0}, {0.40, 0.30, 0.25}, 0.10, 0.5};
const PiParams kPiInitial{{1.0, 3.0, 6.0}, {0.20, 0.50, 0.10}, 0.25, 0.0};

TEST(AdaptivePi, WithoutAdaptationTheOnlinePiInverseIsComputePiInverses) {
  // The loop's sample-by-sample inverse PI against lib/core's over the whole series
  // (evaluate's), on the PI plant: the same commands to rounding.
  for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
    for (const PiParams& inverse : {kPiPlant, PiParams{{1.0, 3.0, 6.0}, {0.40, 0.30, 0.25}, 0.0, 0.5}}) {
      const EvaluationSetup s = pi_setup(kPiPlant, inverse, 12.0);
      InverseOptions inv = smooth();
      inv.kind = kind;
      AdaptiveOptions fixed;
      fixed.rls = false;
      const AdaptiveReport a = evaluate_adaptive(s, inv, fixed);
      const EvaluationReport e = evaluate(s, inv);
      ASSERT_EQ(a.run.v.size(), e.v.size());
      double worst = 0.0;
      for (std::size_t k = 0; k < e.v.size(); ++k) worst = std::max(worst, std::abs(a.run.v[k] - e.v[k]));
      EXPECT_LT(worst, 1e-9) << to_string(kind) << " g = " << inverse.linear_gain;
      EXPECT_NEAR(a.run.metrics.rms_error_deg, e.metrics.rms_error_deg, 1e-9);
      ASSERT_TRUE(a.stats.final_pi);
      EXPECT_EQ(a.stats.final_pi->weights, inverse.weights);
    }
  }
}

TEST(AdaptivePi, RlsFindsThePiPlantsWeightsAndTheErrorFallsFarBelowTheFixedInverses) {
  const EvaluationSetup s = pi_setup(kPiPlant, kPiInitial, 30.0);
  AdaptiveOptions o;
  const AdaptiveReport a = evaluate_adaptive(s, smooth(), o);
  ASSERT_TRUE(a.stats.final_pi);
  const PiParams& p = *a.stats.final_pi;
  // Encoders 0.18 deg (motor) and 0.025 deg (output) on a 10 deg sine: the weights to a
  // few hundredths of deg/deg, the offset to a few tenths of a degree.
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(p.weights[i], kPiPlant.weights[i], 0.03) << "w_" << i + 1;
  EXPECT_NEAR(p.linear_gain, kPiPlant.linear_gain, 0.03);
  EXPECT_NEAR(p.offset, kPiPlant.offset, 0.2);
  EXPECT_GT(a.stats.accepted, 50u);
  EXPECT_EQ(a.stats.accepted + a.stats.held_warmup + a.stats.held_covariance + a.stats.held_invalid +
                a.stats.held_change,
            a.stats.offered);
  // The last cycle: far below the fixed (initial) inverse's on the same run, near the true PI's.
  AdaptiveOptions fixed;
  fixed.rls = false;
  const AdaptiveReport f = evaluate_adaptive(s, smooth(), fixed);
  EvaluationSetup known_setup = s;
  known_setup.inverse_pi = kPiPlant;
  const AdaptiveReport k = evaluate_adaptive(known_setup, smooth(), fixed);
  // (cycle 2 is t in [20, 30); the sample at t = 30 s alone makes a cycle 3)
  const double adaptive_last = max_error_per_cycle(a.run.t, a.run.error, 10.0).at(2);
  const double fixed_last = max_error_per_cycle(f.run.t, f.run.error, 10.0).at(2);
  const double known_last = max_error_per_cycle(k.run.t, k.run.error, 10.0).at(2);
  std::cout << "[ PI adaptive ] last cycle max |error|: adaptive " << adaptive_last << ", fixed initial " << fixed_last
            << ", true PI " << known_last << " deg; final w " << p.weights[0] << " " << p.weights[1] << " "
            << p.weights[2] << " g " << p.linear_gain << " d " << p.offset << "\n";
  EXPECT_LT(adaptive_last, 0.2 * fixed_last);
  EXPECT_LT(adaptive_last, known_last + 0.1);
  // The estimates: a row per tick with θ = (w_1..w_3, g, d).
  ASSERT_NEAR(static_cast<double>(a.estimates.size()), 30.0 * o.update_rate_hz, 1.0);
  EXPECT_EQ(a.estimates.back().pi_used.size(), 5u);
  const std::string csv = format_estimates_csv(a.estimates, {}, kPiPlant.thresholds);
  EXPECT_NE(csv.find("t,w_1,w_2,w_3,g,d,w_1_2sigma"), std::string::npos) << csv.substr(0, 600);
}

TEST(AdaptivePi, NegativeWeightsAreProjectedAndAnInitialOfOtherThresholdsRefused) {
  EvaluationSetup s = pi_setup(kPiPlant, kPiInitial, 12.0);
  AdaptiveOptions o;
  o.initial_pi = PiParams{{1.0, 2.0, 6.0}, {0.2, 0.5, 0.1}, 0.25, 0.0};
  EXPECT_NE(testing::error_message<UsageError>([&] { (void)evaluate_adaptive(s, smooth(), o); }).find("thresholds"),
            std::string::npos);
  // A plant whose middle weight is 0: RLS's estimates go below 0 (here during the first
  // cycles), the inverse's never: an accepted estimate has its negative weights at 0.
  // (It does not find w_2 = 0 within 30 s: in the closed loop the slow stretches after
  // the reversals, where the plays differ, are short; its covariance is held as
  // ill-conditioned from 12 s on. docs/models.md.)
  PiParams zero = kPiPlant;
  zero.weights[1] = 0.0;
  s = pi_setup(zero, kPiInitial, 30.0);
  const AdaptiveReport a = evaluate_adaptive(s, smooth(), AdaptiveOptions{});
  double lowest = INFINITY;
  for (const EstimateRow& r : a.estimates) {
    lowest = std::min(lowest, *std::min_element(r.pi_rls.begin(), r.pi_rls.end() - 1));
    for (std::size_t i = 0; i < 4; ++i) {
      ASSERT_GE(r.pi_used[i], 0.0) << "t = " << r.t << " s, theta[" << i << "]";
      if (r.event == "accepted") {
        ASSERT_EQ(r.pi_used[i], std::max(0.0, r.pi_rls[i])) << "t = " << r.t << " s";
      }
    }
  }
  EXPECT_LT(lowest, 0.0);
  EXPECT_GT(a.stats.accepted, 0u);
}

}  // namespace
}  // namespace cablelash
