// Wall time of the cable plant on CVODE (one core). Counters: steps, RHS and Jacobian
// evaluations per simulated second. See docs/plant.md for the figures.
//   bench_plant --benchmark_filter=Laprotek60s   the 60 s, N = 20 target (<= 2 s)
//   bench_plant --benchmark_filter=PerN          cost per simulated second vs N
//   bench_plant --benchmark_filter=LuGre         the same with data/scenarios/laprotek-lugre.json
#include <string>

#include <benchmark/benchmark.h>

#include "cablelash/plant/scenario.hpp"
#include "cablelash/plant/simulate.hpp"

namespace {

using namespace cablelash;

constexpr const char* kLuGre = CABLELASH_SOURCE_DIR "/data/scenarios/laprotek-lugre.json";

void run(benchmark::State& state, int n, double duration, const std::string& scenario = "laprotek") {
  const Scenario s = load_scenario(scenario, {"plant.N=" + std::to_string(n)});
  const MotorCommand c = MotorCommand::from_trajectory(parse_trajectory(s.command));
  SimulationLog log;
  for (auto _ : state) {
    log = simulate(s, c, {duration, 100.0, false});
    benchmark::DoNotOptimize(log.output.data());
  }
  state.counters["steps"] = static_cast<double>(log.stats.steps);
  state.counters["rhs_evals"] = static_cast<double>(log.stats.rhs_evals);
  state.counters["jac_evals"] = static_cast<double>(log.stats.jac_evals);
  state.counters["wall_per_sim_s"] = log.wall_time_s / duration;
}

void Laprotek60s(benchmark::State& state) { run(state, 20, 60.0); }
BENCHMARK(Laprotek60s)->Unit(benchmark::kSecond)->Iterations(1);

void PerN(benchmark::State& state) { run(state, static_cast<int>(state.range(0)), 10.0); }
BENCHMARK(PerN)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(1);

// LuGre friction (bristle state per node) on the same runs, beside smooth Coulomb.
void Laprotek60sLuGre(benchmark::State& state) { run(state, 20, 60.0, kLuGre); }
BENCHMARK(Laprotek60sLuGre)->Unit(benchmark::kSecond)->Iterations(1);

void PerNLuGre(benchmark::State& state) { run(state, static_cast<int>(state.range(0)), 10.0, kLuGre); }
BENCHMARK(PerNLuGre)->Arg(10)->Arg(20)->Arg(50)->Arg(100)->Arg(200)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
