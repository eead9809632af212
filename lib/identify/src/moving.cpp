#include "cablelash/identify/moving.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_invoke.h>

#include "cablelash/io/csv_writer.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/series.hpp"
#include "checked_series.hpp"

namespace cablelash {

/// The reference slope at k over the window [lo, hi): the least-squares line through
/// those samples, with sums relative to the centre sample (small numbers, no cancellation).
/// Every rate that decides anything is this value, bit for bit.
double direct_slope(const double* t, const double* u, std::size_t k, std::size_t lo, std::size_t hi) noexcept {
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
  return den > 0.0 ? (s0 * stu - s1 * su) / den : 0.0;
}

CheckResult MovingOptions::check(const std::string& prefix) const {
  auto bad = [&](const char* field, double x, const char* rule) { return number_problem(prefix + field, x, rule); };
  if (!std::isfinite(window_s) || window_s < 0.0) return bad("window_s", window_s, "must be >= 0 (0 = auto)");
  if (!std::isfinite(threshold) || threshold < 0.0) return bad("threshold", threshold, "must be >= 0 (0 = auto)");
  if (!std::isfinite(threshold_factor) || !(threshold_factor > 0.0))
    return bad("threshold_factor", threshold_factor, "must be > 0");
  if (!std::isfinite(trim_s)) return bad("trim_s", trim_s, "must be finite (< 0 = window / 2)");
  if (!std::isfinite(relative_threshold) || relative_threshold < 0.0 || relative_threshold >= 1.0)
    return bad("relative_threshold", relative_threshold, "must be in [0, 1)");
  return std::nullopt;
}

void MovingOptions::validate() const { throw_if(check()); }

namespace {

void check_series(std::span<const double> t, std::span<const double> u) {
  require_series("moving detection", t, {{"output", u}}, {.min_samples = 3, .finite = true});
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


/// The window of sample k: [first t >= t_k - h, first t > t_k + h).
struct Span {
  std::size_t lo, hi;
};
inline Span window_of(std::span<const double> t, std::size_t k, double h) {
  return {static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), t[k] - h) - t.begin()),
          static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), t[k] + h) - t.begin())};
}

/// Samples per block of the fast slope: fixed, so nothing depends on the thread count.
constexpr std::size_t kSlopeBlock = 512;

/// The fast slope of block `blk` (samples [blk kSlopeBlock, ...) into rate[0..]): the
/// window sums slide (one sample in, one out: O(1) per sample instead of O(window))
/// relative to the block's first sample. Sliding and the shifted origin cost accuracy, so
/// the block also gets a bound on |fast - direct_slope| (rounding analysis below, with a
/// factor 2 to spare), returned: a sample whose fast rate is within that bound of a
/// threshold is recomputed with direct_slope, so every classification is exactly that of
/// the direct slope. A bound < 0: the block could not be bounded (extreme cancellation)
/// and holds direct slopes already. Samples k with k % exact_stride == 0 get the direct
/// slope as well (`strided[k / exact_stride]`, computed before, where given); none with
/// exact_stride 0. Blocks are fixed, so nothing depends on the thread count.
double block_slopes(std::span<const double> t, std::span<const double> u, double h, std::size_t exact_stride,
                    const double* strided, std::size_t blk, double* rate) {
  const std::size_t n = t.size();
  constexpr double eps = 0.5 * std::numeric_limits<double>::epsilon();
  const std::size_t b0 = blk * kSlopeBlock, b1 = std::min(n, b0 + kSlopeBlock);
  Span w = window_of(t, b0, h);
  if (exact_stride == 1) {  // every sample wanted exact (small logs): only the direct slope
    for (std::size_t k = b0; k < b1; ++k) {
      while (t[w.lo] < t[k] - h) ++w.lo;
      while (w.hi < n && t[w.hi] <= t[k] + h) ++w.hi;
      rate[k - b0] = strided ? strided[k] : direct_slope(t.data(), u.data(), k, w.lo, w.hi);
    }
    return -1.0;
  }
  const std::size_t first_lo = w.lo;
  const double ta = t[b0], ua = u[b0];
  double s1 = 0, s2 = 0, su = 0, stu = 0;
  auto add = [&](std::size_t j, double sign) {
    const double x = t[j] - ta, y = u[j] - ua;
    s1 += sign * x;
    s2 += sign * (x * x);
    su += sign * y;
    stu += sign * (x * y);
  };
  for (std::size_t j = w.lo; j < w.hi; ++j) add(j, 1.0);
  double den_min = std::numeric_limits<double>::infinity(), rmax = 0.0;
  std::size_t nmax = 0;
  std::size_t next_exact =
      exact_stride == 0 ? n : (b0 + exact_stride - 1) / exact_stride * exact_stride;
  for (std::size_t k = b0; k < b1; ++k) {
    while (t[w.lo] < t[k] - h) add(w.lo++, -1.0);
    while (w.hi < n && t[w.hi] <= t[k] + h) add(w.hi++, 1.0);
    if (k == next_exact) {
      rate[k - b0] = strided ? strided[k / exact_stride] : direct_slope(t.data(), u.data(), k, w.lo, w.hi);
      next_exact += exact_stride;
      continue;
    }
    const std::size_t cnt = w.hi - w.lo;
    if (cnt < 2) {  // one sample: the direct slope is exactly 0 too
      rate[k - b0] = 0.0;
      continue;
    }
    const double c = static_cast<double>(cnt);
    const double den = c * s2 - s1 * s1;
    const double x = den > 0.0 ? (c * stu - s1 * su) / den : 0.0;
    rate[k - b0] = x;
    den_min = std::min(den_min, den);
    rmax = std::max(rmax, std::abs(x));
    nmax = std::max(nmax, cnt);
  }
  if (nmax == 0) return 0.0;  // every window a single sample: all exact
  // Bound. Over the samples the block touched, |x| <= X, |y| <= Y; each sum took m
  // additions and removals, so its error is <= (m + 2) eps N max|term|, N the largest
  // window. Then |d num| <= (3m + 10) eps N^2 X Y, |d den| <= (3m + 10) eps N^2 X^2, and
  // |d rate| <= (d num + |rate| d den) / den + eps |rate|. The direct slope's own error
  // is the same with m = N, X = h, Y = 2Y. Both against the exact slope, summed.
  double ymax = 0.0;
  for (std::size_t j = first_lo; j < w.hi; ++j) ymax = std::max(ymax, std::abs(u[j] - ua));
  const double X = std::max(std::abs(t[first_lo] - ta), std::abs(t[w.hi - 1] - ta));
  const double N = static_cast<double>(nmax), m = 2.0 * static_cast<double>(w.hi - first_lo);
  const double gf = (3.0 * m + 10.0) * eps * N * N, gd = (3.0 * N + 10.0) * eps * N * N;
  const double dden = gf * X * X + gd * h * h;
  if (!(den_min > 4.0 * dden) || !std::isfinite(den_min)) {
    for (std::size_t k = b0; k < b1; ++k) {
      const Span s = window_of(t, k, h);
      rate[k - b0] = direct_slope(t.data(), u.data(), k, s.lo, s.hi);
    }
    return -1.0;
  }
  const double e = (gf * X * (ymax + rmax * X) + gd * h * (2.0 * ymax + rmax * h)) / (den_min - dden) + 2.0 * eps * rmax;
  return 2.0 * e;
}

}  // namespace

std::vector<double> local_slope(std::span<const double> t, std::span<const double> u, double window_s) {
  check_series(t, u);
  const std::size_t n = t.size();
  const double h = 0.5 * window_s;
  std::vector<double> rate(n);
  // Each block finds its first window by binary search, then slides two pointers; every
  // slope is computed from its own window alone, so blocks (threads) do not interact.
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 16384), [&](const tbb::blocked_range<std::size_t>& r) {
    Span w = window_of(t, r.begin(), h);
    for (std::size_t k = r.begin(); k < r.end(); ++k) {
      while (t[w.lo] < t[k] - h) ++w.lo;
      while (w.hi < n && t[w.hi] <= t[k] + h) ++w.hi;
      rate[k] = direct_slope(t.data(), u.data(), k, w.lo, w.hi);
    }
  });
  return rate;
}

MovingDetection detect_moving(std::span<const double> t, std::span<const double> u, const MovingOptions& options,
                              MovingRates rates) {
  options.validate();
  check_series(t, u);
  return detail::detect_moving_checked(t, u, options, rates);
}

MovingDetection detail::detect_moving_checked(std::span<const double> t, std::span<const double> u,
                                              const MovingOptions& options, MovingRates rates) {
  options.validate();
  if (t.size() < 3) check_series(t, u);  // the count's message; the other rules hold (caller)
  const std::size_t n = t.size();
  MovingDetection d;
  const std::size_t stride = stride_for(n);

  // The robust statistics of the strided samples, each from its own sample (independent:
  // computed side by side). Median interval: the window; quantum: the 5th percentile of
  // the non-zero steps (on a quantized output these are multiples of q; on a noisy one it
  // is small and the noise term dominates); noise: MAD of second differences, which a
  // smooth motion hardly touches (white noise sigma gives second differences of standard
  // deviation sigma sqrt(6)).
  tbb::parallel_invoke(
      [&] {
        std::vector<double> work;
        work.reserve(n / stride + 1);
        for (std::size_t i = 1; i < n; i += stride) work.push_back(t[i] - t[i - 1]);
        d.median_dt = quantile(work, 0.5);
      },
      [&] {
        std::vector<double> work;
        work.reserve(n / stride + 1);
        for (std::size_t i = 1; i < n; i += stride) {
          const double du = std::abs(u[i] - u[i - 1]);
          if (du > 0.0) work.push_back(du);
        }
        d.quantization = quantile(work, 0.05);
      },
      [&] {
        std::vector<double> work;
        work.reserve(n / stride + 1);
        for (std::size_t i = 2; i < n; i += stride) work.push_back(u[i] - 2.0 * u[i - 1] + u[i - 2]);
        const double med = quantile(work, 0.5);
        for (double& x : work) x = std::abs(x - med);
        d.noise_sigma = 1.4826 * quantile(work, 0.5) / std::sqrt(6.0);
      });
  d.window_s = options.window_s > 0.0 ? options.window_s : 25.0 * d.median_dt;
  if (d.window_s < 2.0 * d.median_dt)
    throw DataError("moving detection: window " + message_number(d.window_s) + " s holds fewer than 3 samples (median interval " +
                    message_number(d.median_dt) + " s)");

  // du/dt: the 95th percentile comes from the strided samples' direct slopes (which the
  // fast slopes below give those samples too), so the threshold is exactly the direct one's.
  // Not needed (and not computed: NaN) where the threshold is given and the rates dropped;
  // then no sample needs its direct slope but those near the threshold (small logs, under
  // 2^21 samples, take direct slopes throughout either way).
  const double h = 0.5 * d.window_s;
  const double w = d.window_s;
  const double samples = std::max(3.0, w / d.median_dt + 1.0);
  const double quantum_term = 1.5 * d.quantization / w;
  const double noise_term = 3.0 * d.noise_sigma * std::sqrt(12.0 / samples) / w;
  d.still_bound = std::hypot(quantum_term, noise_term);
  const bool want_p95 = !(options.threshold > 0.0) || rates == MovingRates::keep;
  std::vector<double> strided;  // the direct slope of every stride-th sample
  if (want_p95) {
    strided.resize((n + stride - 1) / stride);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, strided.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      Span s = window_of(t, r.begin() * stride, h);
      for (std::size_t j = r.begin(); j < r.end(); ++j) {
        const std::size_t k = j * stride;
        while (t[s.lo] < t[k] - h) ++s.lo;
        while (s.hi < n && t[s.hi] <= t[k] + h) ++s.hi;
        strided[j] = direct_slope(t.data(), u.data(), k, s.lo, s.hi);
      }
    });
    std::vector<double> speed(strided.size());
    for (std::size_t j = 0; j < strided.size(); ++j) speed[j] = std::abs(strided[j]);
    d.speed_p95 = quantile(speed, 0.95);
  } else {
    d.speed_p95 = std::numeric_limits<double>::quiet_NaN();
  }
  const std::size_t exact_stride = stride == 1 ? 1 : (want_p95 ? stride : 0);

  if (options.threshold > 0.0) {
    d.threshold = options.threshold;
    d.auto_threshold = false;
  } else {
    d.threshold = std::max(options.threshold_factor * d.still_bound, options.relative_threshold * d.speed_p95);
    d.auto_threshold = true;
  }
  // Fast slopes and classification in one pass, block by block; a fast rate within its
  // block's bound of +-threshold is replaced by the direct one. The rates are kept only
  // when asked for (80 MB at 10^7 samples that identification does not need).
  d.motion.resize(n);
  if (rates == MovingRates::keep) d.rate.resize(n);
  const double thr = d.threshold;
  const std::size_t blocks = (n + kSlopeBlock - 1) / kSlopeBlock;
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 8), [&](const tbb::blocked_range<std::size_t>& br) {
    double local[kSlopeBlock];
    for (std::size_t blk = br.begin(); blk < br.end(); ++blk) {
      const std::size_t b0 = blk * kSlopeBlock, b1 = std::min(n, b0 + kSlopeBlock);
      double* const rate = rates == MovingRates::keep ? d.rate.data() + b0 : local;
      const double e = block_slopes(t, u, h, exact_stride, strided.empty() ? nullptr : strided.data(), blk, rate);
      for (std::size_t k = b0; k < b1; ++k) {
        double r = rate[k - b0];
        if (e > 0.0 && (std::abs(r - thr) <= e || std::abs(r + thr) <= e)) {
          const Span s = window_of(t, k, h);
          r = rate[k - b0] = direct_slope(t.data(), u.data(), k, s.lo, s.hi);
        }
        d.motion[k] = r > thr ? Motion::up : (r < -thr ? Motion::down : Motion::still);
      }
    }
  });
  // Trim each run of equal motion by trim_s at both ends (see the header).
  d.trim_s = options.trim_s >= 0.0 ? options.trim_s : 0.5 * d.window_s;
  if (d.trim_s > 0.0) {
    std::size_t k = 0;
    while (k < n) {
      std::size_t e = k + 1;
      while (e < n && d.motion[e] == d.motion[k]) ++e;
      if (d.motion[k] != Motion::still) {
        // t increases: the samples outside [keep_from, keep_to] are a head and a tail.
        const double keep_from = t[k] + d.trim_s, keep_to = t[e - 1] - d.trim_s;
        for (std::size_t j = k; j < e && t[j] < keep_from; ++j) d.motion[j] = Motion::still;
        for (std::size_t j = e; j > k && t[j - 1] > keep_to; --j) d.motion[j - 1] = Motion::still;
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

std::vector<Motion> naive_motion(std::span<const double> u) {
  std::vector<Motion> m(u.size(), Motion::still);
  for (std::size_t k = 1; k < u.size(); ++k)
    m[k] = u[k] > u[k - 1] ? Motion::up : (u[k] < u[k - 1] ? Motion::down : Motion::still);
  return m;
}

}  // namespace cablelash
