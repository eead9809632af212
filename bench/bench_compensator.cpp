// Compensator::step per sample beside the batch compensate (compute_inverse /
// compute_pi_inverse, per sample), a plain loop of the same arithmetic written here with
// no object (the floor) and `cablelash export`'s generated C (written at build time from
// compensator_params/, compiled in as C99: the bound is within 1.5x of step):
// backlash smooth (target <= 30 ns a step) and a ten-play PI exact inverse (target
// <= 150 ns), at 1 kHz on 2^16 samples of a sine with noise.
// The counter ns_per_step is per sample. docs/deploy.md records a run.
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>
#include <unsupported/Eigen/MatrixFunctions>
#include <benchmark/benchmark.h>

#include "cablelash/core/compensator.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "bench_bl.h"    // cablelash export: compensator_params/backlash.json, smooth, zeta 1, omega 50, 1 kHz
#include "bench_pi10.h"  // cablelash export: compensator_params/pi10.json (ten_plays()), exact, 1 kHz

namespace {

using namespace cablelash;

constexpr double kPeriod = 0.001;  // [s]
constexpr std::size_t kSamples = 1 << 16;

const BacklashParams kBacklash{0.8, 2.5, -1.5};

struct Series {
  std::vector<double> t, u;
};
const Series& series() {
  static const Series s = [] {
    Series x;
    for (std::size_t k = 0; k < kSamples; ++k) {
      x.t.push_back(static_cast<double>(k) * kPeriod);
      x.u.push_back(10.0 * std::sin(0.6 * x.t.back()) + 0.05 * std::sin(37.0 * static_cast<double>(k)));
    }
    return x;
  }();
  return s;
}

PiParams ten_plays() {
  PiParams p;
  for (int i = 0; i < 10; ++i) {
    p.thresholds.push_back(0.3 + 0.4 * i);
    p.weights.push_back(0.05 + 0.02 * i);
  }
  p.offset = -0.7;
  return p;
}

InverseOptions smooth() {
  InverseOptions o;
  o.kind = InverseKind::smooth;
  return o;
}

InverseOptions exact() {
  InverseOptions o;
  o.kind = InverseKind::exact;
  return o;
}

void per_step(benchmark::State& state) {
  state.counters["ns_per_step"] = benchmark::Counter(static_cast<double>(kSamples) * 1e-9,
                                                     benchmark::Counter::kIsIterationInvariantRate |
                                                         benchmark::Counter::kInvert);
}

template <class Make>
void run_steps(benchmark::State& state, Make make) {
  Compensator c = make();
  const std::vector<double>& u = series().u;
  for (auto _ : state) {
    c.reset(u[0]);
    double sum = 0.0;
    for (double x : u) sum += c.step(x);
    benchmark::DoNotOptimize(sum);
  }
  per_step(state);
}

void BM_StepBacklashSmooth(benchmark::State& state) {
  run_steps(state, [] { return Compensator(kBacklash, smooth(), kPeriod); });
}

void BM_BatchBacklashSmooth(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(compute_inverse(kBacklash, series().t, series().u, smooth()).v.data());
  per_step(state);
}

// The same arithmetic with no object: direction, held offset, the filter's 2x2 step with
// its matrix exponential computed before.
void BM_PlainLoopBacklashSmooth(benchmark::State& state) {
  Eigen::Matrix2d a;
  const InverseOptions o = smooth();
  a << 0.0, 1.0, -o.omega * o.omega, -2.0 * o.zeta * o.omega;
  const Eigen::Matrix2d phi = (a * kPeriod).exp();
  const double p00 = phi(0, 0), p01 = phi(0, 1), p10 = phi(1, 0), p11 = phi(1, 1);
  const double m = kBacklash.m, c_r = kBacklash.c_r, c_l = kBacklash.c_l;
  const std::vector<double>& u = series().u;
  for (auto _ : state) {
    double before = u[0], held = 0.5 * (c_r + c_l), prev = held, y = held, dy = 0.0, sum = 0.0;
    bool first = true;
    for (double x : u) {
      const double d = x - before;
      before = x;
      if (d > 0.0) held = c_r;
      if (d < 0.0) held = c_l;
      if (first) {
        y = held;
        dy = 0.0;
        first = false;
      } else {
        const double e0 = y - prev, e1 = dy;
        y = prev + (p00 * e0 + p01 * e1);
        dy = p10 * e0 + p11 * e1;
      }
      prev = held;
      sum += x / m + y;
    }
    benchmark::DoNotOptimize(sum);
  }
  per_step(state);
}

void BM_StepPiExact10(benchmark::State& state) {
  run_steps(state, [] { return Compensator(ten_plays(), exact(), kPeriod); });
}

void BM_BatchPiExact10(benchmark::State& state) {
  const PiModel model(ten_plays());
  for (auto _ : state) benchmark::DoNotOptimize(compute_pi_inverse(model, series().t, series().u, exact()).v.data());
  per_step(state);
}

// The inverse PI operator's arithmetic in flat arrays: the ten plays, their inverse's
// thresholds and weights, the first play's inversion, the plays moved by the command.
void BM_PlainLoopPiExact10(benchmark::State& state) {
  const PiModel model(ten_plays());
  const auto& inv = model.inverse_operator();
  const PiParams& p = model.params();
  const std::size_t n = p.thresholds.size(), m = inv.weights.size();
  const std::vector<double>& u = series().u;
  std::vector<double> z(n), zz(m), zi(m), c(m);
  for (std::size_t j = 0; j < m; ++j) c[j] = j == 0 ? inv.slopes[0] : inv.slopes[j] - inv.slopes[j - 1];
  for (auto _ : state) {
    HysteresisState s = pi_inverse_start(model, u[0]);
    std::copy(s.memory.begin(), s.memory.end(), z.begin());
    double last_v = s.v, before = model.output_of(s), sum = 0.0;
    for (double x : u) {
      for (std::size_t j = 0; j < m; ++j) zz[j] = z[inv.operators[j]];
      double tail = 0.0;
      for (std::size_t j = m; j-- > 0;) {
        zi[j] = inv.slopes[j] * zz[j] + tail;
        tail += c[j] * zz[j];
      }
      const double target = x - p.offset;
      double y = 0.0;
      for (std::size_t j = 0; j < m; ++j)
        y += inv.weights[j] * std::clamp(zi[j], target - inv.thresholds[j], target + inv.thresholds[j]);
      const double v = x > before ? y + inv.play : (x < before ? y - inv.play : std::clamp(last_v, y - inv.play, y + inv.play));
      before = x;
      for (std::size_t i = 0; i < n; ++i) z[i] = std::min(std::max(z[i], v - p.thresholds[i]), v + p.thresholds[i]);
      last_v = v;
      sum += v;
    }
    benchmark::DoNotOptimize(sum);
  }
  per_step(state);
}

// The generated C's step over the same samples (the params files are kBacklash and
// ten_plays(); the side +1 and the PI's start are reset's, as a controller calls it).
/// Whether `step_c` gives the Compensator's commands bit for bit over the series (the same
/// arithmetic, or the comparison means nothing).
template <class StepC>
bool same_as_compensator(Compensator c, StepC step_c) {
  const std::vector<double>& u = series().u;
  c.reset(u[0]);
  for (double x : u)
    if (c.step(x) != step_c(x)) return false;
  return true;
}

void BM_GeneratedCBacklashSmooth(benchmark::State& state) {
  const std::vector<double>& u = series().u;
  bench_bl_state s;
  bench_bl_reset(&s, u[0], 0);
  if (!same_as_compensator(Compensator(kBacklash, smooth(), kPeriod), [&](double x) { return bench_bl_step(&s, x); }))
    state.SkipWithError("the generated C is not the Compensator's arithmetic");
  for (auto _ : state) {
    bench_bl_reset(&s, u[0], 0);
    double sum = 0.0;
    for (double x : u) sum += bench_bl_step(&s, x);
    benchmark::DoNotOptimize(sum);
  }
  per_step(state);
}

void BM_GeneratedCPiExact10(benchmark::State& state) {
  const std::vector<double>& u = series().u;
  bench_pi10_state s;
  bench_pi10_reset(&s, u[0], 0);
  if (!same_as_compensator(Compensator(ten_plays(), exact(), kPeriod), [&](double x) { return bench_pi10_step(&s, x); }))
    state.SkipWithError("the generated C is not the Compensator's arithmetic");
  for (auto _ : state) {
    bench_pi10_reset(&s, u[0], 0);
    double sum = 0.0;
    for (double x : u) sum += bench_pi10_step(&s, x);
    benchmark::DoNotOptimize(sum);
  }
  per_step(state);
}

}  // namespace

BENCHMARK(BM_StepBacklashSmooth);
BENCHMARK(BM_BatchBacklashSmooth);
BENCHMARK(BM_PlainLoopBacklashSmooth);
BENCHMARK(BM_GeneratedCBacklashSmooth);
BENCHMARK(BM_StepPiExact10);
BENCHMARK(BM_BatchPiExact10);
BENCHMARK(BM_PlainLoopPiExact10);
BENCHMARK(BM_GeneratedCPiExact10);
BENCHMARK_MAIN();
