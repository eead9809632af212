#pragma once
// Identification of the rate-dependent Prandtl–Ishlinskii model (core/rate_pi_model.hpp):
// at a given rate gain beta the thresholds r_i (1 + beta rho_k / s) are known per sample,
// so the weights are fit_pi's bounded linear least squares with those thresholds; beta is
// a one-dimensional search around it. The rate scale s is the fit part's median |dv/dt|
// (> 0) and the window is in seconds (W samples of the log's mean sample period).
//
// beta is chosen on the fit part alone, by a rolling origin (`selection_splits`, default
// 60/70/80/90 %): fitted on the share before each split and scored (simulated) up to the
// next one (the last: to the end), the rms over all scored samples, over the grid
// `rate_gains`, then refined by golden
// section between the best grid point's neighbours; the weights are then refitted on the
// whole fit part at that beta. The weights' standard errors are fit_pi's at the chosen
// beta (conditional on it); beta's from the score's curvature (RatePiFitResult).
#include <cstddef>
#include <utility>
#include <vector>

#include "cablelash/core/problem.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/identify/pi_fit.hpp"

namespace cablelash {

struct RatePiFitOptions {
  PiFitOptions pi;                 //!< operators or thresholds (at zero rate), loss
  double window_s = 0.05;          //!< [s] the rate's backward window
  std::vector<double> rate_gains = {0.0, 0.05, 0.1, 0.2, 0.4, 0.8, 1.6};  //!< [-] the grid, increasing, >= 0
  /// [-] increasing, in (0.1, 0.95): beta's candidates are fitted on the fit part's share
  /// before each split and scored up to the next (the last: to the end of the fit part).
  std::vector<double> selection_splits = {0.6, 0.7, 0.8, 0.9};
  int golden_iterations = 25;      //!< [-] >= 0 golden-section steps after the grid

  [[nodiscard]] CheckResult check() const;
  void validate() const;
};

struct RatePiFitResult {
  RatePiParams params;
  PiFitResult fit;                //!< the weights' fit at the chosen beta (its params are params.pi)
  double sample_period_s = 0.0;   //!< [s] the log's mean period, the model's dt
  double selection_rms = 0.0;     //!< [output unit] the chosen beta's rms on the fit part's last share
  std::vector<std::pair<double, double>> search;  //!< (beta [-], that rms [output unit]) in the order tried
  double time_s = 0.0;            //!< [s] wall time
  /// [-] one sigma of beta from the curvature of the selection score's sum of squares at
  /// beta +- rate_gain_error_step, sigma^2 from the scored residuals (conditional on the
  /// fitted share's weights; NaN where the score is not convex there)
  double rate_gain_error = 0.0;
  double rate_gain_error_step = 0.0;  //!< [-] h
};

/// rho_k = |v_{k-1} - v_{k-1-W}| / (W dt), inputs before the series at v_0 (the model's rate).
[[nodiscard]] std::vector<double> causal_rates(const std::vector<double>& v, double sample_period_s, std::size_t window);

/// Fits beta, the weights, g and d on (t, v, u) (same length, >= 20 samples, t increasing).
/// DataError if the input never moves (no rate scale).
[[nodiscard]] RatePiFitResult fit_rate_pi(const std::vector<double>& t, const std::vector<double>& v,
                                          const std::vector<double>& u, const RatePiFitOptions& options = {});

}  // namespace cablelash
