#pragma once
// Identification of a classical Prandtl–Ishlinskii model (core/pi_model.hpp) from a log:
// the plays' outputs of the logged input are the regressors, so the output error is
// linear in g, w_i, d and the fit is one bounded linear least squares:
//   min sum_k rho(u_k - g v_k - sum_i w_i F_{r_i}[v]_k - d)   subject to g >= 0, w_i >= 0,
// solved by Lawson–Hanson NNLS (nnls.hpp) on the normal equations (d eliminated by
// centring), a robust rho by iteratively reweighted least squares.
#include <cstddef>
#include <vector>

#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/identify/identify.hpp"

namespace cablelash {

struct PiFitOptions {
  std::size_t operators = 10;       //!< [-] K, when `thresholds` is empty
  std::vector<double> thresholds;   //!< [input unit] given thresholds; empty = even_thresholds(v, K)
  RobustLoss loss;                  //!< on the output residuals
  int max_reweightings = 50;        //!< [-] IRLS passes for a robust loss
  /// [-] per sample, the factor on every threshold (r_i f_k: the rate-dependent PI at a
  /// given rate gain, rate_pi_fit.hpp); empty = 1 (the classical PI). One per sample.
  std::vector<double> threshold_factors;
  /// [-] where each log starts in the samples given, for a joint fit of several logs
  /// concatenated: increasing, the first 0 (empty = one log). The plays restart at rest at
  /// each log's first input (the logs are separate runs), and each log gets its own offset
  /// d_j (the intercept eliminated by centring within each log) unless `shared_offset`.
  std::vector<std::size_t> segments;
  bool shared_offset = false;  //!< with segments: one offset d for all logs

  [[nodiscard]] CheckResult check() const;  //!< operators in [1, 1000], at most 1000 thresholds >= 0 increasing
  void validate() const;
};

struct PiFitResult {
  PiParams params;
  std::vector<double> weight_errors;  //!< [output unit / input unit] one sigma; 0 where w_i is held at 0
  double linear_gain_error = 0.0;     //!< [output unit / input unit] (0 where held at 0)
  double offset_error = 0.0;          //!< [output unit] of params.offset (with segments: of their mean)
  /// [output unit] with segments: each log's offset d_j (params.offset is their mean; with
  /// shared_offset all equal) and its one-sigma error; one entry without segments.
  std::vector<double> offsets, offset_errors;
  std::vector<double> segment_rms;    //!< [output unit] rms of the fit over each log (one entry without segments)
  std::size_t active = 0;             //!< [-] operators (and g) with a positive value
  double rms = 0.0;                   //!< [output unit] of the fit over all samples
  int nnls_iterations = 0;            //!< [-] summed over reweightings
  int reweightings = 0;               //!< [-] IRLS passes (1 without a robust loss)
  bool converged = true;              //!< NNLS's KKT and IRLS's change both met
  double time_s = 0.0;                //!< [s] wall time
};

/// r_i = i (max v - min v) / (2 K), i = 0 .. K-1: evenly over half the input range, the
/// first play (r = 0) being the input itself: where a threshold is 0, its weight is the
/// linear term and linear_gain stays 0 (the two would be one regressor). DataError if the
/// input never varies.
[[nodiscard]] std::vector<double> even_thresholds(const std::vector<double>& v, std::size_t operators);

/// Fits g, w, d on (v, u) (same length, >= 10 samples, finite). The plays start at rest
/// at v_0 (z_i = v_0), as PiModel::start does for an output near the fitted one; with
/// `segments`, at each log's first input, and d per log (PiFitResult::offsets).
[[nodiscard]] PiFitResult fit_pi(const std::vector<double>& v, const std::vector<double>& u,
                                 const PiFitOptions& options = {});

}  // namespace cablelash
