// Wall time of the adaptive loop (docs/adaptive.md, "Performance"): polymer on the backlash
// plant, the paper's trajectory, 250 s at 1 kHz, smooth inverse (1, 50).
//   Fixed       the loop with the fixed inverse (evaluate_adaptive, rls = false)
//   Rls         online RLS in the loop (target < 50 ms; <= 2x Fixed)
//   Evaluate    evaluate() with the same fixed inverse: the peer the fixed loop must equal
//   *Drift      the same with the relaxing band (the plant's B updated every 0.1 s)
//   ActuatorRls/S    RLS with an identified actuator (--actuator) on the backlash plant, S s
//                    (60, 250): the model stepped block by block (ActuatorStepper)
//   ActuatorFixed/S  its peer: the same loop without RLS (one block: evaluate's run)
//   PiFixed/D, PiRls/D   a PI inverse (three plays) on its PI plant, 60 s at 1 kHz, the
//                        drive D 0 the scenario's motor, 1 the 20 Hz servo: the fixed PI
//                        inverse through the loop, and the online PI (RLS on w, g, d every
//                        sample) through the same loop (issue 25: at most 2x)
// Counter max_error_deg: the runs' results, to see that they agree. motor_is_evaluates
// (1/0): the RLS loop's motor angle and output are evaluate's under the loop's own command
// bit for bit.
#include <benchmark/benchmark.h>

#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/eval/servo.hpp"
#include "cablelash/identify/actuator.hpp"
#include "polymer_experiment.hpp"

namespace {

using namespace cablelash;

EvaluationSetup polymer(double duration_s = 250.0) {
  return bench::polymer_experiment(PlantKind::backlash, 1000.0, duration_s, 80.0);
}

InverseOptions smooth() { return bench::papers_smooth(); }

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

/// An identified actuator (identify-actuator's model; tests/eval/test_adaptive.cpp's):
/// ω_n 60 rad/s, ζ 0.8, a friction load of a quarter of its torque limit, dead time 2 ms.
ActuatorModel a_fitted_actuator() {
  ActuatorModel m;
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

void run_actuator_loop(benchmark::State& state, bool rls) {
  EvaluationSetup s = polymer(static_cast<double>(state.range(0)));
  s.settle_s = 10.0;
  s.actuator_model = a_fitted_actuator();
  AdaptiveOptions o;
  o.rls = rls;
  if (!rls) o.initial = s.backlash;
  const AdaptiveReport once = evaluate_adaptive(s, smooth(), o);
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_adaptive(s, smooth(), o).run.metrics.max_error_deg);
  const EvaluationReport e = evaluate_motor_command(s, once.run.v);
  state.counters["max_error_deg"] = once.run.metrics.max_error_deg;
  state.counters["accepted"] = static_cast<double>(once.stats.accepted);
  state.counters["motor_is_evaluates"] = once.run.motor == e.motor && once.run.u == e.u ? 1.0 : 0.0;
}
void ActuatorRls(benchmark::State& state) { run_actuator_loop(state, true); }
void ActuatorFixed(benchmark::State& state) { run_actuator_loop(state, false); }

/// A three-play PI (tests/eval/test_adaptive.cpp's plant) on the laprotek motor or a 20 Hz
/// servo, a 10 deg 0.1 Hz sine, 60 s at 1 kHz; the online PI starts from another PI.
void run_pi_loop(benchmark::State& state, bool rls) {
  EvaluationSetup s;
  s.scenario = load_scenario("laprotek");
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, 60.0);
  s.t = d.t;
  s.u_d = d.value;
  s.settle_s = 10.0;
  const PiParams plant{{1.0, 3.0, 6.0}, {0.40, 0.30, 0.25}, 0.10, 0.5};
  s.inverse_pi = PiParams{{1.0, 3.0, 6.0}, {0.20, 0.50, 0.10}, 0.25, 0.0};
  s.plant_model = PlantModel{plant, "plant.json", "0"};
  if (state.range(0) == 1) s.servo = ServoParams::parse("bandwidth=20");
  AdaptiveOptions o;
  o.rls = rls;
  const AdaptiveReport once = evaluate_adaptive(s, smooth(), o);
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_adaptive(s, smooth(), o).run.metrics.max_error_deg);
  state.counters["max_error_deg"] = once.run.metrics.max_error_deg;
  state.counters["accepted"] = static_cast<double>(once.stats.accepted);
  state.counters["ns_per_sample"] = benchmark::Counter(static_cast<double>(s.t.size()),
                                                       benchmark::Counter::kIsIterationInvariantRate |
                                                           benchmark::Counter::kInvert);
}
void PiFixed(benchmark::State& state) { run_pi_loop(state, false); }
void PiRls(benchmark::State& state) { run_pi_loop(state, true); }

BENCHMARK(Evaluate)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(Fixed)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(Rls)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(FixedDrift)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(RlsDrift)->Unit(benchmark::kMillisecond)->MinTime(1.0);
BENCHMARK(ActuatorFixed)->Arg(60)->Arg(250)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->MinTime(0.5);
BENCHMARK(ActuatorRls)->Arg(60)->Arg(250)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->MinTime(0.5);
BENCHMARK(PiFixed)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->MinTime(0.5);
BENCHMARK(PiRls)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
