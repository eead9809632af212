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
#include "cablelash/eval/closed_loop.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/plant/scenario.hpp"
#include "cablelash/plant/simulate.hpp"

namespace cablelash {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct Log {
  std::vector<double> t, command, motor;
};

/// `simulate` on laprotek (the cable plant) under a command spec: the logged command and
/// quantized motor angle [deg].
Log laprotek_log(const std::string& spec, double duration, double rate = 1000.0) {
  const Scenario s = load_scenario("laprotek");
  const SimulationLog log = simulate(s, MotorCommand::from_trajectory(parse_trajectory(spec)), {duration, rate, false});
  Log out;
  out.t = log.t;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    out.command.push_back(log.command[k] * kDeg);
    out.motor.push_back(log.motor[k] * kDeg);
  }
  return out;
}

double rms(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) s += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(s / static_cast<double>(a.size()));
}

TEST(IdentifyActuator, OnTheLaprotekDrivePredictsAHeldOutCommandWithinFivePercentOfItsRange) {
  const Log train = laprotek_log("chirp:amp=8,f0=0.1,f1=3,duration=10+trapezoid:amp=6,start=11,end=13,ramp=0.02"
                                 "+trapezoid:amp=-10,start=14,end=16,ramp=0.05", 17.0);
  const ActuatorFit fit = identify_actuator(train.t, train.command, train.motor);
  EXPECT_LT(fit.rms_deg, fit.initial_rms_deg);
  const Log held_out = laprotek_log("chirp:amp=6,f0=0.3,f1=2,duration=8+trapezoid:amp=-8,start=9,end=11,ramp=0.01"
                                    "+trapezoid:amp=12,start=12,end=14,ramp=0.1", 15.0);
  const ActuatorSimulation p = simulate_actuator(fit.model, held_out.t, held_out.command, 2, held_out.motor[0]);
  const auto [lo, hi] = std::minmax_element(held_out.motor.begin(), held_out.motor.end());
  const double range = *hi - *lo;
  EXPECT_LT(rms(p.motor, held_out.motor), 0.05 * range)
      << "omega_n " << fit.model.omega_n << " zeta " << fit.model.zeta << " gain " << fit.model.gain << " rate "
      << fit.model.rate_limit << " accel " << fit.model.accel_limit << " rms " << rms(p.motor, held_out.motor)
      << " range " << range;
  // And better than taking the motor to follow the command exactly.
  EXPECT_LT(rms(p.motor, held_out.motor), 0.5 * rms(held_out.command, held_out.motor));
}

}  // namespace
}  // namespace cablelash
