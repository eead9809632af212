#pragma once
// Moving detection: which samples of a logged output u(t) are moving up, down, or still.
//
// The paper's regression (eq. 7) holds only where the output moves, and its indicator
// functions (eq. 6) need the sign of du/dt. On a quantized encoder (0.025 deg, say) the
// sample-to-sample difference is mostly zero even while the output moves slowly, and
// one quantum either way when it is still, so "du != 0" mislabels both. Here du/dt is
// the slope of a least-squares line through the samples within +-window/2 seconds of
// each sample (a Savitzky-Golay derivative that takes the actual sample times, so uneven
// sampling is handled), and a sample moves when |du/dt| exceeds a threshold chosen from
// the data's quantization and noise:
//
//   still-rate bound  r0 = sqrt((1.5 q / W)^2 + (3 sigma_slope)^2)
//   threshold             = max(threshold_factor * r0, relative_threshold * P95(|du/dt|))
//                           (unless given explicitly)
//
// where q is the output's quantum (5th percentile of the non-zero |du| between samples),
// W the window, and sigma_slope = sigma sqrt(12 / (N W^2)) the slope's standard deviation
// for white noise sigma (robust estimate from second differences) over N samples. 1.5 q/W
// is the largest slope a single quantum step inside the window produces at rest. The
// relative floor (5 % of the 95th-percentile speed by default) matters on smooth,
// unquantized outputs such as a tracker's: there r0 is tiny, and the slow creep of the
// output around a reversal (hysteresis, not backlash motion) would otherwise count as
// moving and bias the offsets.
//
// A centred window sees a motion up to W/2 before it starts and after it stops, so the
// first samples of each moving run are still on the plateau. Each run is therefore
// trimmed by W/2 at both ends (trim_s): a few samples lost per reversal, and no bias.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "cablelash/core/problem.hpp"

namespace cablelash {

/// How to tell moving samples from still ones.
struct MovingOptions {
  double window_s = 0.0;          //!< [s] local-fit window; 0 = auto: 25 median sample intervals
  double threshold = 0.0;         //!< [output unit/s] |du/dt| above this moves; 0 = auto (see top)
  double threshold_factor = 1.5;  //!< [-] auto threshold over the still-rate bound, > 0
  double relative_threshold = 0.05;  //!< [-] auto threshold floor as a fraction of P95(|du/dt|), in [0, 1)
  double trim_s = -1.0;           //!< [s] each moving run loses this much at both ends; < 0 = window_s / 2

  /// The first bad field, named "<prefix>window_s" etc.: all finite, window_s >= 0,
  /// threshold >= 0, threshold_factor > 0, 0 <= relative_threshold < 1; or nothing.
  [[nodiscard]] CheckResult check(const std::string& prefix = "moving.") const;
  /// Throws check()'s problem as a FieldError.
  void validate() const;
};

/// Direction of motion of one sample.
enum class Motion : std::int8_t { down = -1, still = 0, up = 1 };

/// What moving detection found, per sample and overall.
struct MovingDetection {
  std::vector<Motion> motion;  //!< per sample
  std::vector<double> rate;    //!< [output unit/s] estimated du/dt per sample (empty with MovingRates::drop): local_slope's value
                               //!< within ~1e-10, exactly it wherever it decides a classification
  double window_s = 0.0;       //!< [s] the window used
  double threshold = 0.0;      //!< [output unit/s] the threshold used
  bool auto_threshold = true;  //!< the threshold came from the data
  double quantization = 0.0;   //!< [output unit] estimated quantum q (0 if none found)
  double noise_sigma = 0.0;    //!< [output unit] estimated white-noise standard deviation
  double still_bound = 0.0;    //!< [output unit/s] r0, the largest |du/dt| noise and quantization explain
  double speed_p95 = 0.0;      //!< [output unit/s] 95th percentile of |du/dt| (NaN where not needed:
                               //!< a threshold given and the rates dropped)
  double median_dt = 0.0;      //!< [s] median sample interval
  double trim_s = 0.0;         //!< [s] trim used at both ends of each moving run
  std::size_t up = 0;          //!< samples moving up
  std::size_t down = 0;        //!< samples moving down
};

/// Whether detect_moving keeps the per-sample rates (MovingDetection::rate).
enum class MovingRates { keep, drop };

/// Detects motion in u(t). `t` strictly increasing [s], same length as `u` (>= 3).
/// Throws DataError if the lengths differ, t is not increasing or the window holds
/// fewer than 3 samples. The result does not depend on the number of threads. With
/// MovingRates::drop, `rate` stays empty (8 bytes a sample less; the identification
/// methods need only the motion); everything else is the same.
[[nodiscard]] MovingDetection detect_moving(std::span<const double> t, std::span<const double> u,
                                            const MovingOptions& options = {},
                                            MovingRates rates = MovingRates::keep);

/// The naive test the paper's eq. (6) suggests taken literally: the sign of u_k - u_{k-1}
/// (the first sample is still). Kept to show, in tests and docs, why it fails on
/// quantized logs.
[[nodiscard]] std::vector<Motion> naive_motion(std::span<const double> u);

/// Local-line slope du/dt at every sample over +-window_s/2 [output unit/s] (the first
/// stage of detect_moving, exposed for tests and plots).
[[nodiscard]] std::vector<double> local_slope(std::span<const double> t, std::span<const double> u,
                                              double window_s);

/// The reference slope at sample k over the samples [lo, hi) [output unit/s]: the
/// least-squares line with sums relative to sample k. Every rate that decides whether a
/// sample moves is this value, bit for bit (the causal detector of eval/adaptive too).
[[nodiscard]] double direct_slope(const double* t, const double* u, std::size_t k, std::size_t lo,
                                  std::size_t hi) noexcept;

}  // namespace cablelash
