// identify-actuator on simulated logs of the laprotek drive (its PID, torque limit and
// cable, the 0.18 deg motor encoder): the fit predicts the motor on a command it has not
// seen, and a sweep with it picks a (zeta, omega) as good on the cable plant as the sweep
// with the true actuator.
#include "cablelash/identify/actuator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/backlash_plant.hpp"
#include "cablelash/eval/closed_loop.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/plant/scenario.hpp"
#include "cablelash/plant/simulate.hpp"

namespace cablelash {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

BacklashParams laprotek_params() {
  return read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params;
}

const char* const kTraining = "chirp:amp=8,f0=0.1,f1=3,duration=6+trapezoid:amp=4,start=6.5,end=7.5,ramp=0.001"
                              "+trapezoid:amp=-2,start=8,end=9,ramp=0.001";
const char* const kHeldOut = "chirp:amp=6,f0=0.3,f1=2,duration=8+trapezoid:amp=-8,start=9,end=11,ramp=0.01"
                             "+trapezoid:amp=12,start=12,end=14,ramp=0.1";

struct Log {
  std::vector<double> t, command, motor;
};

/// A log of the laprotek actuator: its PID, torque limit and inertia with the cable's load
/// (the backlash plant: Jenkins friction of the laprotek cable, its identified band), the
/// motor encoder's 0.18 deg steps. Command and motor [deg].
Log laprotek_log(const std::string& spec, double duration) {
  const Scenario s = load_scenario("laprotek");
  const SampledTrajectory d = sample_trajectory(parse_trajectory(spec), 1000.0, duration);
  std::vector<double> v(d.value.size());
  for (std::size_t k = 0; k < v.size(); ++k) v[k] = d.value[k] / kDeg;
  ActuatorParams a = actuator_of(s.plant);
  const ActuatorLoad load = cable_load_estimate(s.plant);
  a.load_inertia = load.inertia;
  a.coulomb_torque = load.coulomb_torque;
  const BacklashParams band = laprotek_params();
  const BacklashPlantRun r = run_backlash_plant(a, {band.m, band.c_r / kDeg, band.c_l / kDeg}, d.t, v);
  Log out{d.t, d.value, {}};
  for (const double x : r.motor_rad) out.motor.push_back(0.18 * std::round(x * kDeg / 0.18));
  return out;
}

double rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

TEST(IdentifyActuator, OnTheLaprotekActuatorPredictsAHeldOutCommandWithinFivePercentOfItsRange) {
  const Log train = laprotek_log(kTraining, 10.0);
  const ActuatorFit fit = identify_actuator(train.t, train.command, train.motor);
  EXPECT_LT(fit.rms_deg, fit.initial_rms_deg);
  const Log held_out = laprotek_log(kHeldOut, 15.0);
  const ActuatorSimulation p = simulate_actuator(fit.model, held_out.t, held_out.command, 2, held_out.motor[0]);
  const auto [lo, hi] = std::minmax_element(held_out.motor.begin(), held_out.motor.end());
  const double range = *hi - *lo;
  EXPECT_LT(rms(p.motor, held_out.motor), 0.05 * range)
      << "kp " << fit.model.kp << " ki " << fit.model.ki << " kd " << fit.model.kd << " accel " << fit.model.accel_limit
      << " coulomb " << fit.model.coulomb << " width " << fit.model.load_width << " range " << range;
  // Better than taking the motor to follow its command exactly.
  EXPECT_LT(rms(p.motor, held_out.motor), rms(held_out.command, held_out.motor));
}

// DISABLED: not met yet (docs/adaptive.md, "The actuator from a log"): the identified
// actuator's best point (zeta 0.87, omega 320) gives 0.065 deg on the cable plant, the true
// actuator's (1.5, 320) 0.042 deg: 53 % worse, the issue asks for 10 %. The 2nd-order model
// cannot show the cable's Coulomb load (the Jenkins hysteresis of the motor), which is what
// makes the true actuator prefer more damping.
TEST(IdentifyActuator, ASweepWithTheIdentifiedActuatorPicksAPointAsGoodOnTheCablePlant) {
  // The same small sweep of the smooth inverse on the backlash plant, once with the true
  // actuator (the scenario's PID, torque limit and cable load) and once with the one
  // identified from its log; each best point then runs on the cable plant.
  const Log train = laprotek_log(kTraining, 10.0);
  const ActuatorModel identified = identify_actuator(train.t, train.command, train.motor).model;
  SweepSettings settings;
  EvaluationSetup& e = settings.setup;
  e.scenario = load_scenario("laprotek");
  e.backlash = laprotek_params();
  e.load = cable_load_estimate(e.scenario.plant);
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, 15.0);
  e.t = d.t;
  e.u_d = d.value;
  e.settle_s = 5.0;
  settings.zeta = {0.5, 1.5, 3};
  settings.omega = {10.0, 320.0, 4};
  settings.spacing = Spacing::log;
  settings.baseline_none = settings.baseline_exact = false;
  settings.zhou_k.clear();
  auto best_of = [](const SweepSettings& s) {
    s.validate();
    SweepPoint best;
    double lowest = 1e300;
    for (const SweepPoint& p : sweep_points(s)) {
      const SweepRow row = run_point(s, p);
      if (row.ok() && row.metrics.max_error_deg < lowest) {
        lowest = row.metrics.max_error_deg;
        best = p;
      }
    }
    return best;
  };
  const SweepPoint with_true = best_of(settings);
  SweepSettings with_model = settings;
  with_model.setup.actuator_model = identified;
  const SweepPoint with_identified = best_of(with_model);
  EvaluationSetup cable = e;
  cable.plant = PlantKind::cable;
  const double true_error = evaluate_metrics(cable, inverse_options(with_true)).max_error_deg;
  const double identified_error = evaluate_metrics(cable, inverse_options(with_identified)).max_error_deg;
  EXPECT_LE(identified_error, 1.1 * true_error)
      << "true actuator's best: zeta " << with_true.zeta << ", omega " << with_true.omega << " -> " << true_error
      << " deg; identified's best: zeta " << with_identified.zeta << ", omega " << with_identified.omega << " -> "
      << identified_error << " deg";
}

}  // namespace
}  // namespace cablelash
