// identify-actuator's fit time (target < 1 s on a 60 s, 1 kHz log) and quality: a log of
// the laprotek actuator (backlash plant: its PID, torque limit, cable load; 0.18 deg
// encoder), then the prediction of a held-out command.
//   bench_identify_actuator [DURATION_S [d]]   (d: also fit the dead time)
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/backlash_plant.hpp"
#include "cablelash/identify/actuator.hpp"
#include "cablelash/plant/scenario.hpp"
using namespace cablelash;
constexpr double kDeg = 180.0 / std::numbers::pi;
struct Log { std::vector<double> t, c, m; };
Log make(const std::string& spec, double duration) {
  const Scenario s = load_scenario("laprotek");
  const SampledTrajectory d = sample_trajectory(parse_trajectory(spec), 1000.0, duration);
  std::vector<double> v(d.value.size());
  for (size_t k = 0; k < v.size(); ++k) v[k] = d.value[k] / kDeg;
  ActuatorParams a = actuator_of(s.plant);
  const ActuatorLoad load = cable_load_estimate(s.plant);
  a.load_inertia = load.inertia;
  a.coulomb_torque = load.coulomb_torque;
  const BacklashParams b{1.0, 1.92 / kDeg, -1.92 / kDeg};  // laprotek's band: the Jenkins load's stiffness
  const BacklashPlantRun r = run_backlash_plant(a, b, d.t, v);
  Log l{d.t, d.value, {}};
  for (double x : r.motor_rad) l.m.push_back(0.18 * std::round(x * kDeg / 0.18));
  return l;
}
double rms(const std::vector<double>& a, const std::vector<double>& b) {
  double e = 0; for (size_t k = 0; k < a.size(); ++k) e += (a[k]-b[k])*(a[k]-b[k]); return std::sqrt(e / a.size());
}
int main(int argc, char** argv) {
  const double duration = argc > 1 ? atof(argv[1]) : 60;
  Log train = make("chirp:amp=8,f0=0.1,f1=3,duration=6+trapezoid:amp=4,start=6.5,end=7.5,ramp=0.001+trapezoid:amp=-2,start=8,end=9,ramp=0.001", duration);
  auto c1 = std::chrono::steady_clock::now();
  ActuatorFitOptions o; o.fit_dead_time = argc > 2;
  auto fit = identify_actuator(train.t, train.c, train.m, o);
  auto c2 = std::chrono::steady_clock::now();
  printf("fit %.3f s it %d %s rms %.3f init %.3f | wn %.2f z %.3f K %.4f r %.1f a %.1f d %.4f | se wn %.3g z %.3g K %.3g r %.3g a %.3g\n", std::chrono::duration<double>(c2-c1).count(), fit.iterations, fit.termination.c_str(), fit.rms_deg, fit.initial_rms_deg, fit.model.omega_n, fit.model.zeta, fit.model.gain, fit.model.rate_limit, fit.model.accel_limit, fit.model.dead_time, fit.standard_errors.omega_n, fit.standard_errors.zeta, fit.standard_errors.gain, fit.standard_errors.rate_limit, fit.standard_errors.accel_limit);
  Log held = make("chirp:amp=6,f0=0.3,f1=2,duration=8+trapezoid:amp=-8,start=9,end=11,ramp=0.01+trapezoid:amp=12,start=12,end=14,ramp=0.1", 15);
  auto p = simulate_actuator(fit.model, held.t, held.c, 2, held.m[0]);
  double lo = 1e9, hi = -1e9; for (double x : held.m) { lo = std::min(lo, x); hi = std::max(hi, x); }
  printf("held-out rms %.4f range %.2f (%.2f %%), follow-command rms %.4f\n", rms(p.motor, held.m), hi - lo, 100 * rms(p.motor, held.m) / (hi - lo), rms(held.c, held.m));
}
