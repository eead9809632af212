#pragma once
// The paper's polymer experiment (docs/adaptive.md, "The paper's polymer experiment"), as
// the adaptive benchmarks run it: the polymer scenario, a 45° sine at 0.05 Hz and the 135°
// trapezoid from 80 s to 190 s, the smooth inverse at the paper's ζ 1, ω 50 rad/s.
#include "cablelash/core/inverse.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/plant/scenario.hpp"

namespace cablelash::bench {

inline constexpr const char* kPolymerTrajectory = "sine:amp=45,freq=0.05+trapezoid:amp=135,start=80,end=190,ramp=5";

/// B of the polymer plant (docs/plant.md: identified on the cable plant's true output, 0–20 s,
/// under v = u_d with the paper's trajectory).
inline constexpr BacklashParams kPolymerBand{0.961, 18.77, -17.18};

/// The paper's smooth inverse (Section III.A).
inline InverseOptions papers_smooth() {
  InverseOptions o;
  o.kind = InverseKind::smooth;
  o.zeta = 1.0;
  o.omega = 50.0;
  return o;
}

/// The experiment on `plant`, sampled at `rate_hz` for `duration_s`, errors counted from
/// `settle_s`; the cable load estimate for the backlash plant.
inline EvaluationSetup polymer_experiment(PlantKind plant, double rate_hz, double duration_s, double settle_s = 0.0) {
  EvaluationSetup s;
  s.plant = plant;
  s.scenario = load_scenario("polymer");
  s.backlash = kPolymerBand;
  s.load = cable_load_estimate(s.scenario.plant);
  const SampledTrajectory d = sample_trajectory(parse_trajectory(kPolymerTrajectory), rate_hz, duration_s);
  s.t = d.t;
  s.u_d = d.value;
  s.settle_s = settle_s;
  return s;
}

}  // namespace cablelash::bench
