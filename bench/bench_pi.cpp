// PiModel::apply against the previous loop and a naive peer in the same run, and fit_pi on 10^6 samples.
#include <cmath>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include "cablelash/core/pi_model.hpp"
#include "cablelash/identify/pi_fit.hpp"

namespace {

using namespace cablelash;

std::vector<double> input(std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 0.001 * static_cast<double>(k);
    v[k] = 5.0 * std::sin(0.6 * t) + 1.5 * std::sin(3.1 * t);
  }
  return v;
}

PiParams params(std::size_t operators) {
  PiParams p;
  p.thresholds = even_thresholds(input(100000), operators);
  for (std::size_t i = 0; i < operators; ++i) p.weights.push_back(0.1 + 0.01 * static_cast<double>(i));
  p.offset = 30.0;
  return p;
}

// The peer: one object per play behind a virtual call, stepped per sample.
struct Operator {
  virtual ~Operator() = default;
  virtual double step(double v) = 0;
};
struct Play final : Operator {
  double r, z;
  Play(double r_, double z_) : r(r_), z(z_) {}
  double step(double v) override {
    z = std::min(std::max(z, v - r), v + r);
    return z;
  }
};

void BM_PiApply(benchmark::State& state) {
  const PiModel model(params(static_cast<std::size_t>(state.range(0))));
  const std::vector<double> v = input(1 << 20);
  for (auto _ : state) {
    HysteresisState s = model.start(v.front(), 30.0);
    benchmark::DoNotOptimize(model.apply(v, s));
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.size()));
}
BENCHMARK(BM_PiApply)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

// The peer of the chunked loop: the same blocks of 4 plays, each over the whole series
// (PiModel::apply before the chunks; 43 M samples/s at K = 20 on the shared machine).
void BM_PiApplyWholeSeriesPassesPeer(benchmark::State& state) {
  const PiParams p = params(static_cast<std::size_t>(state.range(0)));
  const std::vector<double> v = input(1 << 20);
  for (auto _ : state) {
    std::vector<double> z(p.thresholds.size(), v.front());
    std::vector<double> u(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) u[k] = p.linear_gain * v[k] + p.offset;
    for (std::size_t i = 0; i + 4 <= p.thresholds.size(); i += 4) {
      double zz[4], rr[4], ww[4];
      for (std::size_t j = 0; j < 4; ++j) zz[j] = z[i + j], rr[j] = p.thresholds[i + j], ww[j] = p.weights[i + j];
      for (std::size_t k = 0; k < v.size(); ++k) {
        const double vk = v[k];
        double acc = 0.0;
        for (std::size_t j = 0; j < 4; ++j) {
          zz[j] = std::min(std::max(zz[j], vk - rr[j]), vk + rr[j]);
          acc += ww[j] * zz[j];
        }
        u[k] += acc;
      }
      for (std::size_t j = 0; j < 4; ++j) z[i + j] = zz[j];
    }
    benchmark::DoNotOptimize(u);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.size()));
}
BENCHMARK(BM_PiApplyWholeSeriesPassesPeer)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_PiApplyNaiveVirtualPeer(benchmark::State& state) {
  const PiParams p = params(static_cast<std::size_t>(state.range(0)));
  const std::vector<double> v = input(1 << 20);
  for (auto _ : state) {
    std::vector<std::unique_ptr<Operator>> ops;
    for (double r : p.thresholds) ops.push_back(std::make_unique<Play>(r, v.front()));
    std::vector<double> u(v.size());
    for (std::size_t k = 0; k < v.size(); ++k) {
      double y = p.linear_gain * v[k] + p.offset;
      for (std::size_t i = 0; i < ops.size(); ++i) y += p.weights[i] * ops[i]->step(v[k]);
      u[k] = y;
    }
    benchmark::DoNotOptimize(u);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.size()));
}
BENCHMARK(BM_PiApplyNaiveVirtualPeer)->Arg(10)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_FitPi20OperatorsMillionSamples(benchmark::State& state) {
  const PiModel truth(params(20));
  const std::vector<double> v = input(1000000);
  const std::vector<double> u = truth.apply_from(v, 30.0);
  PiFitOptions o;
  o.operators = 20;
  for (auto _ : state) benchmark::DoNotOptimize(fit_pi(v, u, o));
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(v.size()));
}
BENCHMARK(BM_FitPi20OperatorsMillionSamples)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
