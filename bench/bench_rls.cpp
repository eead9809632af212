// RLS update rate: 10^8 updates of Rls3 with the regressors of eq. (7), lambda < 1 and
// one direction left unexcited for long stretches (the windup case), then a check that
// P is still symmetric positive definite and nothing is NaN.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "cablelash/identify/rls.hpp"

namespace {

void BM_rls_updates(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  // Inputs precomputed so the loop times the update alone.
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> vd(-20.0, 20.0);
  std::normal_distribution<double> nd(0.0, 0.01);
  const std::size_t m = 1 << 16;
  std::vector<double> v(m), y(m);
  for (std::size_t i = 0; i < m; ++i) {
    v[i] = vd(rng);
    const bool up = (i / 4096) % 2 == 0;
    y[i] = 0.8 * v[i] + (up ? -1.2 : 0.8) + nd(rng);
  }
  bool ok = true;
  for (auto _ : state) {
    const double th0[3] = {1.0, 0.0, 0.0};
    cablelash::Rls3 rls(th0, 1e4, 0.9999, 3e4);
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t i = k & (m - 1);
      const bool up = (i / 4096) % 2 == 0;
      const double phi[3] = {v[i], up ? 1.0 : 0.0, up ? 0.0 : 1.0};
      rls.update(phi, y[i]);
    }
    ok = ok && rls.positive_definite() && std::isfinite(rls.theta()[0]) && rls.resets() == 0;
    benchmark::DoNotOptimize(rls.theta()[0]);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(n) * state.iterations());
  state.counters["updates_per_s"] =
      benchmark::Counter(static_cast<double>(n), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["spd_and_finite"] = ok ? 1.0 : 0.0;
}

}  // namespace

BENCHMARK(BM_rls_updates)->Arg(100000000)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
