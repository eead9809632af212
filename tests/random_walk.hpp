#pragma once
// A seeded random walk for model tests: steps ~ N(0, step), held for `still_fraction` of
// the samples (so the input also stands still and reverses).
#include <cstddef>
#include <random>
#include <vector>

namespace cablelash::testing {

inline std::vector<double> random_walk(std::size_t n, unsigned seed, double step, double still_fraction = 0.0) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> d(0.0, step);
  std::uniform_real_distribution<double> coin(0.0, 1.0);
  std::vector<double> v(n);
  double x = 0.0;
  for (auto& e : v) {
    if (coin(rng) >= still_fraction) x += d(rng);
    e = x;
  }
  return v;
}

}  // namespace cablelash::testing
