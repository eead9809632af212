#include "cablelash/moving.hpp"

#include <algorithm>
#include <cmath>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "cablelash/csv_writer.hpp"
#include "cablelash/error.hpp"

namespace cablelash {

void MovingOptions::validate() const {
  auto bad = [](const char* field, double x, const char* rule) {
    throw UsageError(std::string("moving detection: ") + field + ": " + rule + ", got " +
                     (std::isfinite(x) ? format_number(x) : std::string(std::isnan(x) ? "nan" : "inf")));
  };
  if (!std::isfinite(window_s) || window_s < 0.0) bad("window_s", window_s, "must be >= 0 (0 = auto)");
  if (!std::isfinite(threshold) || threshold < 0.0) bad("threshold", threshold, "must be >= 0 (0 = auto)");
  if (!std::isfinite(threshold_factor) || !(threshold_factor > 0.0))
    bad("threshold_factor", threshold_factor, "must be > 0");
  if (!std::isfinite(trim_s)) bad("trim_s", trim_s, "must be finite (< 0 = window / 2)");
  if (!std::isfinite(relative_threshold) || relative_threshold < 0.0 || relative_threshold >= 1.0)
    bad("relative_threshold", relative_threshold, "must be in [0, 1)");
}

namespace {

void check_series(const std::vector<double>& t, const std::vector<double>& u) {
  if (t.size() != u.size())
    throw DataError("moving detection: time has " + std::to_string(t.size()) + " samples, output " +
                    std::to_string(u.size()));
  if (t.size() < 3) throw DataError("moving detection: " + std::to_string(t.size()) + " samples, at least 3 needed");
  for (std::size_t i = 1; i < t.size(); ++i)
    if (!(t[i] > t[i - 1]))
      throw DataError("moving detection: time is not increasing at sample " + std::to_string(i) + " (" +
                      format_number(t[i]) + " after " + format_number(t[i - 1]) + ")");
}

/// Quantile q in [0,1] of `x` (which it reorders).
double quantile(std::vector<double>& x, double q) {
  if (x.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(x.size() - 1));
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
  return x[k];
}

/// At most ~2^20 evenly strided indices: the statistics below need a robust estimate,
/// not every sample, and striding keeps them O(1) in memory and deterministic.
std::size_t stride_for(std::size_t n) { return std::max<std::size_t>(1, n >> 20); }

}  // namespace

std::vector<double> local_slope(const std::vector<double>& t, const std::vector<double>& u, double window_s) {
  check_series(t, u);
  const std::size_t n = t.size();
  const double h = 0.5 * window_s;
  std::vector<double> rate(n);
  // Each block finds its first window by binary search, then slides two pointers; every
  // slope is computed from its own window alone, so blocks (threads) do not interact.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const tbb::blocked_range<std::size_t>& r) {
    std::size_t lo = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t[r.begin()] - h) - t.begin());
    std::size_t hi = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t[r.begin()] + h) - t.begin());
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      while (t[lo] < t[k] - h) ++lo;
      while (hi < n && t[hi] <= t[k] + h) ++hi;
      // Sums relative to the centre sample: small numbers, no cancellation.
      double s0 = 0, s1 = 0, s2 = 0, su = 0, stu = 0;
      const double tk = t[k], uk = u[k];
      for (std::size_t j = lo; j < hi; ++j) {
        const double tau = t[j] - tk, du = u[j] - uk;
        s0 += 1.0;
        s1 += tau;
        s2 += tau * tau;
        su += du;
        stu += tau * du;
      }
      const double den = s0 * s2 - s1 * s1;
      rate[k] = den > 0.0 ? (s0 * stu - s1 * su) / den : 0.0;
    }
  });
  return rate;
}

MovingDetection detect_moving(const std::vector<double>& t, const std::vector<double>& u,
                              const MovingOptions& options) {
  options.validate();
  check_series(t, u);
  const std::size_t n = t.size();
  MovingDetection d;
  const std::size_t stride = stride_for(n);

  std::vector<double> work;
  work.reserve(n / stride + 1);
  for (std::size_t i = 1; i < n; i += stride) work.push_back(t[i] - t[i - 1]);
  d.median_dt = quantile(work, 0.5);
  d.window_s = options.window_s > 0.0 ? options.window_s : 25.0 * d.median_dt;
  if (d.window_s < 2.0 * d.median_dt)
    throw DataError("moving detection: window " + format_number(d.window_s) + " s holds fewer than 3 samples (median interval " +
                    format_number(d.median_dt) + " s)");

  // Quantum: the 5th percentile of the non-zero steps (on a quantized output these are
  // multiples of q; on a noisy one it is small and the noise term dominates).
  work.clear();
  for (std::size_t i = 1; i < n; i += stride) {
    const double du = std::abs(u[i] - u[i - 1]);
    if (du > 0.0) work.push_back(du);
  }
  d.quantization = quantile(work, 0.05);
  // Noise: MAD of second differences, which a smooth motion hardly touches; white noise
  // sigma gives second differences of standard deviation sigma sqrt(6).
  work.clear();
  for (std::size_t i = 2; i < n; i += stride) work.push_back(u[i] - 2.0 * u[i - 1] + u[i - 2]);
  const double med = quantile(work, 0.5);
  for (double& x : work) x = std::abs(x - med);
  d.noise_sigma = 1.4826 * quantile(work, 0.5) / std::sqrt(6.0);

  d.rate = local_slope(t, u, d.window_s);
  const double w = d.window_s;
  const double samples = std::max(3.0, w / d.median_dt + 1.0);
  const double quantum_term = 1.5 * d.quantization / w;
  const double noise_term = 3.0 * d.noise_sigma * std::sqrt(12.0 / samples) / w;
  d.still_bound = std::hypot(quantum_term, noise_term);
  work.clear();
  for (std::size_t i = 0; i < n; i += stride) work.push_back(std::abs(d.rate[i]));
  d.speed_p95 = quantile(work, 0.95);

  if (options.threshold > 0.0) {
    d.threshold = options.threshold;
    d.auto_threshold = false;
  } else {
    d.threshold = std::max(options.threshold_factor * d.still_bound, options.relative_threshold * d.speed_p95);
    d.auto_threshold = true;
  }
  d.motion.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = d.rate[k];
    d.motion[k] = r > d.threshold ? Motion::up : (r < -d.threshold ? Motion::down : Motion::still);
  }
  // Trim each run of equal motion by trim_s at both ends (see the header).
  d.trim_s = options.trim_s >= 0.0 ? options.trim_s : 0.5 * d.window_s;
  if (d.trim_s > 0.0) {
    std::size_t k = 0;
    while (k < n) {
      std::size_t e = k + 1;
      while (e < n && d.motion[e] == d.motion[k]) ++e;
      if (d.motion[k] != Motion::still) {
        const double keep_from = t[k] + d.trim_s, keep_to = t[e - 1] - d.trim_s;
        for (std::size_t j = k; j < e; ++j)
          if (t[j] < keep_from || t[j] > keep_to) d.motion[j] = Motion::still;
      }
      k = e;
    }
  }
  for (std::size_t k = 0; k < n; ++k) {
    d.up += d.motion[k] == Motion::up;
    d.down += d.motion[k] == Motion::down;
  }
  return d;
}

std::vector<Motion> naive_motion(const std::vector<double>& u) {
  std::vector<Motion> m(u.size(), Motion::still);
  for (std::size_t k = 1; k < u.size(); ++k)
    m[k] = u[k] > u[k - 1] ? Motion::up : (u[k] < u[k - 1] ? Motion::down : Motion::still);
  return m;
}

}  // namespace cablelash
