// Wall time of the adaptive loop (docs/adaptive.md, "Performance"): polymer on the backlash
// plant, the paper's trajectory, 250 s at 1 kHz, smooth inverse (1, 50).
//   Fixed       the loop with the fixed inverse (evaluate_adaptive, rls = false)
//   Rls         online RLS in the loop (target < 50 ms; <= 2x Fixed)
//   Evaluate    evaluate() with the same fixed inverse: the peer the fixed loop must equal
//   *Drift      the same with the relaxing band (the plant's B updated every 0.1 s)
// Counter max_error_deg: the runs' results, to see that they agree.
#include <benchmark/benchmark.h>

#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/adaptive.hpp"

namespace {

using namespace cablelash;

EvaluationSetup polymer() {
  EvaluationSetup s;
  s.scenario = load_scenario("polymer");
  s.backlash = {0.88, 18.5, -17.0};
  s.load = cable_load_estimate(s.scenario.plant);
  const SampledTrajectory d = sample_trajectory(
      parse_trajectory("sine:amp=45,freq=0.05+trapezoid:amp=135,start=80,end=190,ramp=5"), 1000.0, 250.0);
  s.t = d.t;
  s.u_d = d.value;
  s.settle_s = 80.0;
  return s;
}

InverseOptions smooth() {
  InverseOptions o;
  o.kind = InverseKind::smooth;
  o.zeta = 1.0;
  o.omega = 50.0;
  return o;
}

void run_loop(benchmark::State& state, bool rls, bool drift) {
  const EvaluationSetup s = polymer();
  AdaptiveOptions o;
  o.rls = rls;
  if (!rls) o.initial = s.backlash;
  const BacklashDrift d = drift ? BacklashDrift::relaxation_of(s.scenario.plant, 10.0) : BacklashDrift{};
  const AdaptiveReport once = evaluate_adaptive(s, smooth(), o, d);
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_adaptive(s, smooth(), o, d).run.metrics.max_error_deg);
  state.counters["max_error_deg"] = once.run.metrics.max_error_deg;
  state.counters["accepted"] = static_cast<double>(once.stats.accepted);
}

void Fixed(benchmark::State& state) { run_loop(state, false, false); }
void Rls(benchmark::State& state) { run_loop(state, true, false); }
void FixedDrift(benchmark::State& state) { run_loop(state, false, true); }
void RlsDrift(benchmark::State& state) { run_loop(state, true, true); }
void Evaluate(benchmark::State& state) {
  const EvaluationSetup s = polymer();
  const double error = evaluate(s, smooth()).metrics.max_error_deg;
  for (auto _ : state) benchmark::DoNotOptimize(evaluate(s, smooth()).metrics.max_error_deg);
  state.counters["max_error_deg"] = error;
}

BENCHMARK(Evaluate)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(Fixed)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(Rls)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(FixedDrift)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(RlsDrift)->Unit(benchmark::kMillisecond)->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
