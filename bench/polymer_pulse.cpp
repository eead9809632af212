// The polymer cable plant during the paper's 135° pulse (docs/adaptive.md, "The cable
// plant during the pulse"): per 20 s cycle, the cable tensions at both ends of each cable
// (minimum, and the share of the time a cable is slack: below 5 % of the pretension), the
// output's excursion u − m θm of a backlash of slope m (how far the band moves), and the
// maximum tracking error, under the smooth inverse with the first-cycle backlash of the
// cable plant's true angles (bench::kPolymerBand).
//   polymer_pulse [RATE_HZ = 1000]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <vector>

#include "cablelash/core/inverse.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/plant/cable_plant.hpp"
#include "cablelash/plant/cvode.hpp"
#include "cablelash/plant/scenario.hpp"
#include "cablelash/plant/simulate.hpp"
#include "polymer_experiment.hpp"

using namespace cablelash;

int main(int argc, char** argv) {
  const double rate = argc > 1 ? std::atof(argv[1]) : 1000.0;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const Scenario sc = load_scenario("polymer");
  const SampledTrajectory d = sample_trajectory(parse_trajectory(bench::kPolymerTrajectory), rate, 250.0);
  const BacklashParams first_cycle = bench::kPolymerBand;  // docs/plant.md: identified on cycle 1
  const InverseOptions inv = bench::papers_smooth();
  std::vector<double> v = compute_inverse(first_cycle, d.t, d.value, inv).v;
  for (double& x : v) x /= kDeg;
  const MotorCommand command = MotorCommand::from_samples(d.t, v);
  const CablePlant plant(sc.plant, command.as_function());
  CvodeIntegrator cvode(plant, d.t.front(), plant.initial_state(), sc.solver);
  const double slack = 0.05 * sc.plant.T0;  // [N]
  struct Cycle {
    double min_A = std::numeric_limits<double>::infinity(), min_B = min_A, max_A = 0.0, max_B = 0.0;
    double slack_s = 0.0, max_error = 0.0, play_lo = min_A, play_hi = -min_A;
  };
  std::vector<Cycle> cycles(13);
  const double dt = 1.0 / rate;
  for (std::size_t k = 0; k < d.t.size(); ++k) {
    if (k > 0) cvode.advance_to(d.t[k]);
    const auto y = cvode.state();
    const PlantOutputs o = plant.outputs(d.t[k], y.data());
    Cycle& c = cycles[std::min<std::size_t>(12, static_cast<std::size_t>(d.t[k] / 20.0))];
    const double a = std::min(o.tension_A_motor, o.tension_A_output), b = std::min(o.tension_B_motor, o.tension_B_output);
    c.min_A = std::min(c.min_A, a);
    c.min_B = std::min(c.min_B, b);
    c.max_A = std::max(c.max_A, std::max(o.tension_A_motor, o.tension_A_output));
    c.max_B = std::max(c.max_B, std::max(o.tension_B_motor, o.tension_B_output));
    if (a < slack || b < slack) c.slack_s += dt;
    const double u = y[plant.output_angle_index()] * kDeg, motor = y[CablePlant::kMotorAngle] * kDeg;
    c.max_error = std::max(c.max_error, std::abs(d.value[k] - u));
    // u = m (θm − offset) on a band edge: the offset the output is at, θm − u / m.
    const double offset = motor - u / first_cycle.m;
    c.play_lo = std::min(c.play_lo, offset);
    c.play_hi = std::max(c.play_hi, offset);
  }
  std::printf("polymer, cable plant, smooth (1, 50) with the first cycle's B (m %.3f, c_r %.2f, c_l %.2f deg), %g Hz\n",
              first_cycle.m, first_cycle.c_r, first_cycle.c_l, rate);
  std::printf("slack: a cable's tension below %.2f N (5 %% of T0 %.0f N)\n", slack, sc.plant.T0);
  std::printf("cycle  min T_A  max T_A  min T_B  max T_B [N]  slack [s]  theta_m - u/m: min .. max [deg]  max error [deg]\n");
  for (std::size_t i = 0; i < cycles.size(); ++i) {
    const Cycle& c = cycles[i];
    std::printf("%5zu %8.2f %8.2f %8.2f %8.2f %12.2f %12.1f .. %6.1f %14.2f\n", i + 1, c.min_A, c.max_A, c.min_B, c.max_B,
                c.slack_s, c.play_lo, c.play_hi, c.max_error);
  }
  return 0;
}
