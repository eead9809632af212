// Compensator::step allocates nothing: every operator new and malloc of this process is
// counted (replaced here, so this is its own executable and the counters touch no other
// test), and the count over many steps of every model and inverse must stay 0.
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "cablelash/core/compensator.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
void count() noexcept {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

// glibc's own entry points, under the replaced malloc family.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  count();
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}

void* operator new(std::size_t n) {
  count();
  if (void* p = __libc_malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void* operator new(std::size_t n, std::align_val_t a) {
  count();
  void* p = nullptr;
  if (posix_memalign(&p, static_cast<std::size_t>(a), n == 0 ? 1 : n) != 0) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t n, std::align_val_t a) { return operator new(n, a); }
// Every new above takes glibc's malloc, so free is its match (GCC at -O2 sees only the
// names and warns of a mismatch).
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

using namespace cablelash;

namespace {

PiParams ten_plays() {
  PiParams p;
  for (int i = 0; i < 10; ++i) {
    p.thresholds.push_back(0.3 + 0.4 * i);
    p.weights.push_back(0.05 + 0.02 * i);
  }
  p.offset = -0.7;
  return p;
}

/// Allocations during 20000 steps (and a reset midway), fixed period or jittered dt (every
/// step then computes a new matrix exponential: Eigen's fixed-size one allocates nothing).
long allocations_in_steps(Compensator& c, bool per_step_dt) {
  double sum = 0.0;
  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < 20000; ++k) {
    if (k == 10000) c.reset(3.0, -1);
    const double u = 10.0 * std::sin(0.003 * k) + 0.3 * std::sin(0.9 * k);
    sum += per_step_dt ? c.step(u, 0.001 * (1.0 + 0.01 * std::sin(0.1 * k))) : c.step(u);
  }
  (void)c.step(std::nan(""));  // a rejected sample too
  g_counting = false;
  EXPECT_TRUE(std::isfinite(sum));
  return g_allocations.load();
}

}  // namespace

TEST(CompensatorAllocations, TheCounterSeesAnAllocation) {
  // The replacement is in effect (else a zero below would prove nothing).
  g_allocations = 0;
  g_counting = true;
  auto* p = new double[100];
  void* q = std::malloc(64);
  g_counting = false;
  delete[] p;
  std::free(q);
  EXPECT_EQ(g_allocations.load(), 2);
}

TEST(CompensatorAllocations, StepAllocatesNothingForAnyModelOrInverse) {
  RatePiParams rate;
  rate.pi = ten_plays();
  rate.rate_gain = 0.8;
  rate.rate_scale = 20.0;
  for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::zhou, InverseKind::smooth})
    for (bool per_step : {false, true}) {
      InverseOptions o;
      o.kind = kind;
      const double period = per_step ? 0.0 : 0.001;
      Compensator b(BacklashParams{0.8, 2.5, -1.5}, o, period);
      EXPECT_EQ(allocations_in_steps(b, per_step), 0) << "backlash " << to_string(kind) << " " << per_step;
      if (kind == InverseKind::zhou) continue;
      Compensator pi(ten_plays(), o, period);
      EXPECT_EQ(allocations_in_steps(pi, per_step), 0) << "PI " << to_string(kind) << " " << per_step;
      for (RateSource from : {RateSource::command, RateSource::desired}) {
        Compensator r(rate, o, period, from, 0.001);
        EXPECT_EQ(allocations_in_steps(r, per_step), 0) << "rate PI " << to_string(kind) << " " << per_step;
      }
    }
}

TEST(CompensatorAllocations, TheOnlinePisStepsAllocateNothingAfterSetPi) {
  // The online variant (evaluate --adaptive rls): set_pi rebuilds the inverse operator (it
  // may allocate, at an accepted estimate); the steps after it allocate nothing. The new
  // weights move the first positive-weight play (w_1 = 0) and give g > 0.
  PiParams next = ten_plays();
  next.weights[0] = 0.0;
  next.linear_gain = 0.05;
  next.offset = 0.4;
  RatePiParams rate;
  rate.pi = ten_plays();
  rate.rate_gain = 0.8;
  rate.rate_scale = 20.0;
  for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
    InverseOptions o;
    o.kind = kind;
    Compensator pi(ten_plays(), o, 0.001);
    (void)allocations_in_steps(pi, false);
    pi.set_pi(next);
    EXPECT_EQ(allocations_in_steps(pi, false), 0) << "PI " << to_string(kind);
    Compensator r(rate, o, 0.0, RateSource::desired, 0.001);
    (void)allocations_in_steps(r, true);
    r.set_pi(next);
    EXPECT_EQ(allocations_in_steps(r, true), 0) << "rate PI " << to_string(kind);
  }
}
