// CPU time of the backlash plant (actuator + B, backlash_plant.hpp) per run, at the sweep's
// 1 kHz and at coarse command rates (docs/plant.md, "The backlash plant at any command rate").
//   bench_backlash_plant --benchmark_filter=Laprotek60s   60 s of laprotek, none / exact / smooth
//                                                          at 1 kHz, smooth at 1, 10, 100 Hz
//   bench_backlash_plant --benchmark_filter=Polymer250s   250 s of the paper's polymer trajectory
// Counters: sub-steps redone with RK4 (switched) per run. Compare builds in one sitting.
#include <numbers>
#include <string>

#include <benchmark/benchmark.h>

#include "cablelash/core/inverse.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/io/params_io.hpp"

namespace {

using namespace cablelash;
constexpr double kDeg = 180.0 / std::numbers::pi;

struct Run {
  ActuatorParams actuator;
  BacklashParams backlash_rad;
  std::vector<double> t, v_rad;
};

Run make_run(const std::string& scenario, const BacklashParams& b_deg, const std::string& spec, double rate_hz,
             double duration, InverseKind kind) {
  EvaluationSetup s;
  s.scenario = load_scenario(scenario);
  s.load = cable_load_estimate(s.scenario.plant);
  Run r;
  r.actuator = loaded_actuator(s);
  r.backlash_rad = {b_deg.m, b_deg.c_r / kDeg, b_deg.c_l / kDeg};
  const SampledTrajectory d = sample_trajectory(parse_trajectory(spec), rate_hz, duration);
  InverseOptions inv;
  inv.kind = kind;
  r.t = d.t;
  r.v_rad = compute_inverse(b_deg, d.t, d.value, inv).v;
  for (double& v : r.v_rad) v /= kDeg;
  return r;
}

void run(benchmark::State& state, const Run& r) {
  BacklashPlantRun out;
  for (auto _ : state) {
    out = run_backlash_plant(r.actuator, r.backlash_rad, r.t, r.v_rad);
    benchmark::DoNotOptimize(out.output_rad.data());
  }
  state.counters["switched"] = static_cast<double>(out.switched_intervals);
}

BacklashParams laprotek_params() {
  return read_params_file(CABLELASH_SOURCE_DIR "/data/params/laprotek.json").params;
}

void Laprotek60s(benchmark::State& state, InverseKind kind, double rate_hz) {
  run(state, make_run("laprotek", laprotek_params(), "sine:amp=10,freq=0.1", rate_hz, 60.0, kind));
}
BENCHMARK_CAPTURE(Laprotek60s, none_1kHz, InverseKind::none, 1000.0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(Laprotek60s, exact_1kHz, InverseKind::exact, 1000.0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(Laprotek60s, smooth_1kHz, InverseKind::smooth, 1000.0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(Laprotek60s, smooth_100Hz, InverseKind::smooth, 100.0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(Laprotek60s, smooth_10Hz, InverseKind::smooth, 10.0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(Laprotek60s, smooth_1Hz, InverseKind::smooth, 1.0)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

void Polymer250s(benchmark::State& state) {
  run(state, make_run("polymer", {0.88, 18.5, -17.0}, "sine:amp=45,freq=0.05+trapezoid:amp=135,start=80,end=190,ramp=5",
                      1000.0, 250.0, InverseKind::smooth));
}
BENCHMARK(Polymer250s)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
