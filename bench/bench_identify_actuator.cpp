// identify-actuator's fit time (issue 11: under 1 s on a 60 s, 1 kHz log) against its peer
// in the same run: the same fit with central-difference derivatives (17 simulations per
// Jacobian instead of one pass of ceres::Jet), with the agreement of the two fits and the
// prediction of a held-out command. The log: the laprotek actuator on the backlash plant
// (its PID, torque limit and inertia, the cable's Jenkins load), 0.18 deg encoder.
//   bench_identify_actuator [DURATION_S [dv]]   (d: also fit the dead time, v: hold the viscous term at 0)
// CPU time is reported beside wall time: the machine may be shared.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <string>

#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/backlash_plant.hpp"
#include "cablelash/identify/actuator.hpp"
#include "cablelash/plant/scenario.hpp"

using namespace cablelash;

namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

struct Log {
  std::vector<double> t, command, motor;
};

/// The laprotek actuator's motor under `command_deg` at 1 kHz from t = 0.
Log laprotek_log(const std::vector<double>& command_deg) {
  const Scenario s = load_scenario("laprotek");
  Log l;
  std::vector<double> v(command_deg.size());
  for (std::size_t k = 0; k < v.size(); ++k) {
    l.t.push_back(1e-3 * static_cast<double>(k));
    v[k] = command_deg[k] / kDeg;
  }
  ActuatorParams a = actuator_of(s.plant);
  const ActuatorLoad load = cable_load_estimate(s.plant);
  a.load_inertia = load.inertia;
  a.coulomb_torque = load.coulomb_torque;
  const BacklashParams band{1.0, 1.9164 / kDeg, -1.9165 / kDeg};  // data/params/laprotek.json
  const BacklashPlantRun r = run_backlash_plant(a, band, l.t, v);
  l.command = command_deg;
  for (const double x : r.motor_rad) l.motor.push_back(0.18 * std::round(x * kDeg / 0.18));
  return l;
}

std::vector<double> sampled(const std::string& spec, double duration) {
  return sample_trajectory(parse_trajectory(spec), 1000.0, duration).value;
}

double rms(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) e += (a[k] - b[k]) * (a[k] - b[k]);
  return std::sqrt(e / static_cast<double>(a.size()));
}

struct Timed {
  ActuatorFit fit;
  double wall_s, cpu_s;
};

Timed timed_fit(const Log& l, ActuatorFitOptions o) {
  const auto w0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  Timed r{identify_actuator(l.t, l.command, l.motor, o), 0.0, 0.0};
  r.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
  return r;
}

void print(const char* name, const Timed& r) {
  const ActuatorModel& m = r.fit.model;
  std::printf("%-9s cpu %.3f s wall %.3f s, %d iterations (%s), rms %.4f deg (start %.3f) | kp %.4g ki %.4g kd %.4g "
              "a_max %.4g b %.3g f_c %.4g w %.4g d %.4g\n",
              name, r.cpu_s, r.wall_s, r.fit.iterations, r.fit.termination.c_str(), r.fit.rms_deg,
              r.fit.initial_rms_deg, m.kp, m.ki, m.kd, m.accel_limit, m.viscous, m.coulomb, m.load_width, m.dead_time);
}

}  // namespace

int main(int argc, char** argv) {
  const double duration = argc > 1 ? std::atof(argv[1]) : 60.0;
  if (!(duration >= 10.0)) {
    std::fprintf(stderr, "bench_identify_actuator: DURATION_S must be >= 10, got %s\n", argv[1]);
    return 2;
  }
  // A chirp 0.1-3 Hz over all but the last 4 s, then two steps whose 1 ms ramps make the
  // torque limit bind.
  const double c_end = duration - 4.0;
  char spec[400];
  std::snprintf(spec, sizeof spec,
                "chirp:amp=8,f0=0.1,f1=3,duration=%g+trapezoid:amp=4,start=%g,end=%g,ramp=0.001"
                "+trapezoid:amp=-2,start=%g,end=%g,ramp=0.001",
                c_end, c_end + 0.5, c_end + 1.5, c_end + 2.0, c_end + 3.0);
  const std::vector<double> command = sampled(spec, duration);
  const Log train = laprotek_log(command);
  ActuatorFitOptions o;
  o.fit_dead_time = argc > 2 && std::string(argv[2]).find('d') != std::string::npos;
  o.fit_viscous = !(argc > 2 && std::string(argv[2]).find('v') != std::string::npos);
  const Timed jet = timed_fit(train, o);
  o.derivatives = ActuatorDerivatives::numeric;
  const Timed numeric = timed_fit(train, o);
  std::printf("log: %.0f s at 1 kHz, %zu samples, motor range %.2f deg\n", duration, train.t.size(),
              jet.fit.motor_range_deg);
  print("automatic", jet);
  print("numeric", numeric);
  // One simulation of the model, for scale: the fits' cost in simulations.
  const std::clock_t c0 = std::clock();
  const int reps = 5;
  for (int i = 0; i < reps; ++i) (void)simulate_actuator(jet.fit.model, train.t, train.command, 2, train.motor[0]);
  const double sim_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC / reps;
  const ActuatorModel& a = jet.fit.model;
  const ActuatorModel& b = numeric.fit.model;
  double worst = 0.0;
  for (const auto& [x, y] : {std::pair{a.kp, b.kp}, {a.ki, b.ki}, {a.kd, b.kd}, {a.accel_limit, b.accel_limit},
                             {a.coulomb, b.coulomb}, {a.load_width, b.load_width}})
    worst = std::max(worst, std::abs(x - y) / std::max(std::abs(x), std::abs(y)));
  std::printf("one simulation: cpu %.4f s; the automatic fit = %.1f simulations, the numeric %.1f\n", sim_s,
              jet.cpu_s / sim_s, numeric.cpu_s / sim_s);
  std::printf("ratio numeric / automatic: cpu %.2fx; agreement: rms %.5f vs %.5f deg, largest relative difference "
              "of kp, ki, kd, a_max, f_c, w: %.2g\n",
              numeric.cpu_s / jet.cpu_s, jet.fit.rms_deg, numeric.fit.rms_deg, worst);
  const Log held = laprotek_log(sampled("chirp:amp=6,f0=0.3,f1=2,duration=8+trapezoid:amp=-8,start=9,end=11,"
                                        "ramp=0.01+trapezoid:amp=12,start=12,end=14,ramp=0.1",
                                        15.0));
  const ActuatorSimulation p = simulate_actuator(jet.fit.model, held.t, held.command, 2, held.motor[0]);
  const auto [lo, hi] = std::minmax_element(held.motor.begin(), held.motor.end());
  std::printf("held out (15 s chirp + steps): rms %.4f deg, range %.2f deg (%.2f %%); the motor taken to follow its "
              "command: %.4f deg\n",
              rms(p.motor, held.motor), *hi - *lo, 100.0 * rms(p.motor, held.motor) / (*hi - *lo),
              rms(held.command, held.motor));
}
