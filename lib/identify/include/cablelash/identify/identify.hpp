#pragma once
// Identification of backlash parameters m, c_r, c_l from a logged input v(t) and output
// u(t), following the paper's regressor form, eq. (7):
//
//   u = [v, X_r, X_l] . [m, -m c_r, -m c_l]      on samples where the output moves,
//
// with X_r = 1 moving up, X_l = 1 moving down (eq. 6; motion from moving.hpp).
//
// Methods (all solved with Ceres; results do not depend on the number of threads):
//   identify_batch          least squares of eq. (7) over all moving samples, optionally
//                           with a robust loss; standard errors from Ceres' covariance,
//                           the delta method for c_r = -a_r/m and c_l = -a_l/m.
//   identify_output_error   refines m, c_r, c_l so that B simulated over the whole input
//                           matches the measured output (still samples count too),
//                           starting from the batch result.
//   identify_windowed       the batch problem re-solved over a sliding time window,
//                           warm-started: time-varying parameters, robust to outliers.
//   identify_rls (rls.hpp)  recursive least squares of eq. (7).
//
// Unidentifiable data (the output never moves, or only one way, or the input does not
// vary while it moves) is a DataError that names the parameter and why, never a number.
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/core/backlash.hpp"
#include "cablelash/identify/moving.hpp"

namespace cablelash {

/// A robust loss on regression residuals, spelled "none", "huber:DELTA", "cauchy:DELTA".
struct RobustLoss {
  enum class Kind { none, huber, cauchy };
  Kind kind = Kind::none;
  double scale = 0.0;  //!< [output unit] residual beyond which the loss stops being quadratic

  /// Parses the spelling above; FieldError (field "loss") says what is wrong.
  [[nodiscard]] static RobustLoss parse(const std::string& spec);
  [[nodiscard]] std::string describe() const;  //!< the spelling back
  [[nodiscard]] CheckResult check() const;     //!< a problem unless scale > 0 for huber/cauchy
  void validate() const;                       //!< throws check()'s problem
};

/// Options of the batch least squares (also the inner solve of the other methods).
struct BatchOptions {
  MovingOptions moving;          //!< which samples move
  RobustLoss loss;               //!< on the regression residuals
  int max_iterations = 100;      //!< [-] Ceres iterations, >= 1
  bool standard_errors = true;   //!< compute the covariance (cheap: a 3x3 problem)
  [[nodiscard]] CheckResult check() const;  //!< the first bad field ("moving.window_s", "loss", ...)
  void validate() const;                    //!< throws check()'s problem
};

/// Options of the output-error refinement.
struct OutputErrorOptions {
  BatchOptions batch;         //!< for the starting point (and the moving counts)
  int max_iterations = 200;   //!< [-] Ceres iterations, >= 1
  [[nodiscard]] CheckResult check() const;
  void validate() const;
};

/// Options of the windowed re-fit.
struct WindowedOptions {
  BatchOptions batch;          //!< moving detection, loss and iterations of each window's solve
  double window_s = 10.0;      //!< [s] window length, > 0
  double step_s = 0.0;         //!< [s] window advance; 0 = window_s / 10
  [[nodiscard]] CheckResult check() const;
  void validate() const;
};

/// Standard errors (one sigma) of the parameters.
struct ParamErrors {
  double m = 0.0;    //!< [output unit / input unit]
  double c_r = 0.0;  //!< [input unit]
  double c_l = 0.0;  //!< [input unit]
};

/// How well the parameters explain the log.
struct FitQuality {
  double rms_regression = 0.0;  //!< [output unit] RMS residual of eq. (7) over moving samples
  double rms_simulation = 0.0;  //!< [output unit] RMS of B(v) simulated from u_0 against u, all samples
  double rms_linear = 0.0;      //!< [output unit] RMS of the best line u = gain v + offset, all samples
  double linear_gain = 0.0;     //!< [output unit / input unit] that line's slope
  double linear_offset = 0.0;   //!< [output unit] that line's intercept
};

/// The solver's outcome, as a value.
struct SolverReport {
  std::string solver = "ceres";    //!< "ceres" or "rls"
  std::string termination;         //!< Ceres' termination type, or "completed"
  std::string message;             //!< Ceres' message
  bool usable = true;              //!< Ceres says the solution is usable
  int iterations = 0;              //!< [-] total over all solves
  double initial_cost = 0.0;       //!< [output unit^2] 1/2 sum of (robust) squared residuals; infinite
                                   //!< when that exceeds a double (data beyond ~1e154), the fit is still valid
  double final_cost = 0.0;         //!< [output unit^2] (as initial_cost)
  std::size_t residuals = 0;       //!< [-] residuals in the (last) problem
  std::size_t solves = 0;          //!< [-] problems solved (windows for windowed)
  std::size_t covariance_resets = 0;  //!< [-] RLS covariance resets
  double time_s = 0.0;             //!< [s] wall time of the fit (moving detection excluded)
};

/// One row of a time trace (RLS and windowed).
struct TracePoint {
  double t = 0.0;            //!< [s]
  double m = 0.0;            //!< [output unit / input unit]
  double c_r = 0.0;          //!< [input unit]
  double c_l = 0.0;          //!< [input unit]
  double covariance_trace = 0.0;  //!< windowed: trace of the covariance of [m, -m c_r, -m c_l]; rls: trace(P) of the scaled problem (rls.hpp)
};

/// One window of the windowed re-fit: where it lies and what it found there.
struct WindowFit {
  double t_from = 0.0, t_to = 0.0;  //!< [s] the window's first and last time
  BacklashParams params;
  bool has_errors = false;
  ParamErrors errors;               //!< standard errors (when has_errors)
  FitQuality fit;                   //!< over the window's samples only
  std::size_t samples = 0;          //!< [-] in the window
  std::size_t moving = 0;           //!< [-] moving samples used (up + down)
  double covariance_trace = 0.0;    //!< trace of the covariance of [m, -m c_r, -m c_l]
};

/// Everything an identification produces.
struct IdentificationResult {
  std::string method;            //!< "batch", "output-error", "rls", "windowed"
  BacklashParams params;         //!< the estimate (for rls/windowed: the final one)
  bool has_errors = false;       //!< `errors` was computed
  ParamErrors errors;            //!< standard errors
  std::size_t samples = 0;       //!< [-] all samples
  std::size_t moving_up = 0;     //!< [-]
  std::size_t moving_down = 0;   //!< [-]
  double window_s = 0.0;         //!< [s] moving-detection window used
  double threshold = 0.0;        //!< [output unit/s] moving threshold used
  bool auto_threshold = true;    //!< the threshold came from the data
  double quantization = 0.0;     //!< [output unit] estimated output quantum
  double noise_sigma = 0.0;      //!< [output unit] estimated output noise
  FitQuality fit;
  SolverReport solver;
  std::vector<TracePoint> trace; //!< over time (rls, windowed); empty otherwise
  /// windowed: every window solved, in time order; `params`, `errors` and `fit` are the
  /// last one's (fit over its own samples), `fit_whole_log` those parameters on the whole log.
  std::vector<WindowFit> windows;
  std::optional<FitQuality> fit_whole_log;
};

/// Standard errors of m, c_r, c_l from the covariance `covariance` (row-major 3x3) of
/// theta = [m, -m c_r, -m c_l]: sqrt of its first diagonal entry for m, and the delta
/// method for c = -a / m (dc = (a / m^2) dm - (1 / m) da). Non-finite if C is not.
[[nodiscard]] ParamErrors param_errors_from_theta_covariance(const double theta[3], const double covariance[9]);

/// Batch least squares of eq. (7). `t` [s] strictly increasing, `v`, `u` same length.
[[nodiscard]] IdentificationResult identify_batch(std::span<const double> t, std::span<const double> v,
                                                  std::span<const double> u, const BatchOptions& options = {});

/// Batch, then output-error refinement of m, c_r, c_l.
[[nodiscard]] IdentificationResult identify_output_error(std::span<const double> t, std::span<const double> v,
                                                         std::span<const double> u,
                                                         const OutputErrorOptions& options = {});

/// Batch re-solved over sliding windows; `trace` holds each window's estimate at its end.
[[nodiscard]] IdentificationResult identify_windowed(std::span<const double> t, std::span<const double> v,
                                                     std::span<const double> u,
                                                     const WindowedOptions& options = {});

/// The batch regression on samples already classified (no moving detection): `motion`
/// per sample, only up/down samples used. For tests and for the other methods.
[[nodiscard]] IdentificationResult fit_regression(std::span<const double> v, std::span<const double> u,
                                                  std::span<const Motion> motion, const BatchOptions& options = {});

/// rms_simulation, rms_linear (and the line) of `params` on the log; rms_regression over
/// the samples `motion` marks moving.
[[nodiscard]] FitQuality evaluate_fit(std::span<const double> v, std::span<const double> u,
                                      std::span<const Motion> motion, const BacklashParams& params);

/// Where the data came from, for the result file.
struct IdentifySource {
  std::string file;          //!< the log's path, relative to the params file's folder where both are files
  std::string samples_hash;  //!< samples_hash({input, output}) of the whole columns read
  std::string time_column;   //!< header name ("" if sampled at a given rate)
  std::string input_column;
  std::string output_column;
  std::string input_unit = "deg";
  std::string output_unit = "deg";
  nlohmann::json options = nlohmann::json::object();  //!< the method's options as given
};

/// The parameter document `compensate` reads (params_io.hpp), with standard errors,
/// inputs, sample counts, fit, method, options and solver summary added.
[[nodiscard]] nlohmann::json identification_to_json(const IdentificationResult& result,
                                                    const IdentifySource& source);

/// The trace as CSV text (t, m, c_r, c_l, covariance_trace), `comments` after its first line.
[[nodiscard]] std::string format_trace_csv(const std::vector<TracePoint>& trace,
                                           const std::vector<std::string>& comments = {});

/// The windowed re-fit's table: one row per window (t_from, t_to, m, c_r, c_l, their
/// standard errors, rms_simulation, rms_regression, rms_linear over the window, samples,
/// moving) and, for the trace readers, t (= t_to) and covariance_trace.
[[nodiscard]] std::string format_windows_csv(const std::vector<WindowFit>& windows, const std::string& input_unit,
                                             const std::string& output_unit,
                                             const std::vector<std::string>& comments = {});

/// How far the windows' parameters spread: a warning naming the cause when they change
/// along the log by more than their standard errors allow (and more than 5 %), "" when not.
[[nodiscard]] std::string windows_change_warning(const std::vector<WindowFit>& windows, const std::string& input_unit,
                                                 const std::string& output_unit);

/// A few lines for stderr: parameters with errors, counts, fit against the line.
[[nodiscard]] std::string identification_summary(const IdentificationResult& result, const IdentifySource& source);

}  // namespace cablelash
