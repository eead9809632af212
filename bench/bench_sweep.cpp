// Wall time of whole sweeps (docs/sweep.md, "Performance"):
//   bench_sweep --benchmark_filter=Backlash50x50   50 x 50 grid + 3 baselines on the backlash
//       plant, laprotek, 60 s at 1 kHz per run, on 1 and 2 threads (targets: <= 5 s on 2
//       cores; 2 threads >= 1.8x one). Counter runs_per_s; the tables of both are compared.
//   bench_sweep --benchmark_filter=Cable20x20      20 x 20 on the cable plant, 60 s per run
#include <cstdio>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/params_io.hpp"

namespace {

using namespace cablelash;

SweepSettings laprotek(PlantKind plant, std::size_t n) {
  SweepSettings s;
  EvaluationSetup& e = s.setup;
  e.plant = plant;
  e.scenario = load_scenario("laprotek");
  e.backlash = read_params_file(CABLELASH_SOURCE_DIR "/data/params/laprotek.json").params;
  e.load = cable_load_estimate(e.scenario.plant);
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, 60.0);
  e.t = d.t;
  e.u_d = d.value;
  e.settle_s = 10.0;
  s.zeta = {0.3, 3.0, n};
  s.omega = {5.0, 500.0, n};
  s.spacing = Spacing::log;
  return s;
}

std::string table_of(unsigned threads) {
  return (std::filesystem::temp_directory_path() / ("bench_sweep_" + std::to_string(threads) + ".csv")).string();
}

void run(benchmark::State& state, PlantKind plant, std::size_t n) {
#ifdef __GLIBC__
  mallopt(M_MMAP_THRESHOLD, 256 << 20);  // as `cablelash sweep` does (apps/cablelash/sweep.cpp)
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  SweepRequest r;
  r.settings = laprotek(plant, n);
  r.threads = static_cast<unsigned>(state.range(0));
  r.output = table_of(r.threads);
  SweepReport rep;
  for (auto _ : state) rep = run_sweep(r);
  state.counters["runs"] = static_cast<double>(rep.rows.size());
  state.counters["runs_per_s"] = static_cast<double>(rep.rows.size()) / rep.wall_time_s;
  if (r.threads == 2 && std::filesystem::exists(table_of(1)))
    state.counters["same_table_as_1_thread"] = read_file(table_of(1)) == read_file(table_of(2)) ? 1.0 : 0.0;
}

void Backlash50x50(benchmark::State& state) { run(state, PlantKind::backlash, 50); }
BENCHMARK(Backlash50x50)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void Cable20x20(benchmark::State& state) { run(state, PlantKind::cable, 20); }
BENCHMARK(Cable20x20)->Arg(2)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
