#pragma once
// Adaptive compensation: the closed loop of evaluation.hpp with the inverse's backlash
// estimated online by recursive least squares, the paper's section IV.B (Fig. 7).
//
// Each sample t_k of the loop:
//   1. the encoders are read (true angle + noise, quantized to the scenario's resolutions,
//      as `simulate` logs them);
//   2. a causal moving detector (the detection of moving.hpp on a window of past samples
//      only, see CausalMovingDetector) labels the sample t_k − delay, and RLS (rls.hpp,
//      eq. 7) updates on it when it moves;
//   3. at the update rate the RLS estimate is offered to the inverse; it is accepted only
//      when the covariance is healthy and the parameters valid and close to the last
//      accepted ones (AdaptiveOptions), otherwise the last good estimate is held and the
//      event counted (AdaptiveStats);
//   4. the inverse computes the next command v_{k+1} from the planned desired output and
//      the estimate in use, and the plant integrates over [t_k, t_{k+1}] under the
//      command interpolated linearly from v_k to v_{k+1} (as evaluate's).
// With adaptation off (`rls = false`) the loop is the fixed inverse of evaluate(), to the
// last bit on the backlash plant (tests/eval/test_adaptive.cpp).
//
// A PI inverse (a PI params file, setup.inverse_pi, or a rate PI's, setup.inverse_rate_pi)
// is estimated the same way over its parameters θ = (w_1..w_K, g, d), the thresholds r_i
// (and a rate PI's rate gain, scale and window) kept: the PI output is linear in θ
// with the regressor φ = (F_{r_1}[v], ..., F_{r_K}[v], v, 1) of the plays run over the
// drive's measured position v (RlsN, rls.hpp), updated on every sample (the plays carry
// the memory; the weights show in the slow stretch after a reversal, which the moving
// detector calls still), the labels counting only the warm-up's motion each way. An offered θ has its negative weights (and
// gain) projected to 0, and the inverse PI is rebuilt from it when accepted; a θ with
// g + Σw <= 0 after the projection is held (invalid). A rate PI's plays are its own, their
// thresholds grown with the measured position's rate. The plant is the model plant's (the
// scenario's motor, an identified actuator or a position servo, then the backlash, PI or
// rate PI of --plant params: or of the inverse) or the cable plant.
//
// The backlash plant can drift (BacklashDrift): the polymer cable's pretension relaxes
// (standard linear solid, cable-plant.md), and the band's half-width scales with it.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/identify/moving.hpp"
#include "cablelash/io/csv_writer.hpp"

namespace cablelash {

/// moving.hpp's detection, online. A sample is labelled by the slope of the least-squares
/// line over the samples within ±window/2 of it, and a moving run loses `trim_s` at both
/// ends, exactly as detect_moving with the same window, threshold and trim; the label of
/// sample j is final once every sample up to t_j + window/2 + trim has been pushed, so
/// labels come out `delay()` seconds late and only past samples are used.
class CausalMovingDetector {
 public:
  /// window_s > 0 [s], threshold > 0 [unit/s], trim_s >= 0 [s]. UsageError otherwise.
  CausalMovingDetector(double window_s, double threshold, double trim_s);

  /// Room for this many samples (a loop knows its length).
  void reserve(std::size_t samples);
  /// Adds sample (t, u) (t increasing). Returns how many more labels are final.
  std::size_t push(double t, double u);
  /// Labels final so far, sample by sample from the first.
  [[nodiscard]] const std::vector<Motion>& labels() const noexcept { return final_; }
  [[nodiscard]] double delay() const noexcept { return 0.5 * window_ + trim_; }  //!< [s]

 private:
  [[nodiscard]] double slope(std::size_t c) const noexcept;
  void rebase(std::size_t c) noexcept;
  void add(std::size_t j, double sign) noexcept;

  double window_, threshold_, trim_;
  std::vector<double> t_, u_;
  std::vector<Motion> raw_;              // per sample, once its window is complete
  std::vector<std::size_t> run_start_;   // first sample of each raw label's run
  std::vector<Motion> final_;            // per sample, once its trim is decided
  std::size_t lo_ = 0, hi_ = 0;          // the window of the last raw label
  std::size_t end_ = 0;                  // first sample at or beyond t_j + trim
  double t0_ = 0.0, u0_ = 0.0, s1_ = 0.0, s2_ = 0.0, su_ = 0.0, stu_ = 0.0;  // sliding sums
  std::size_t rebased_at_ = 0;
};

/// The plant's backlash over time (backlash plant only).
struct BacklashDrift {
  enum class Kind { none, relaxation };
  Kind kind = Kind::none;
  double alpha = 0.0;        //!< [-] Maxwell-arm stiffness ratio (the scenario's visco_alpha)
  double tau_s = 0.0;        //!< [s] relaxation time constant (visco_tau)
  double reference_s = 0.0;  //!< [s] the time at which the plant's backlash is the given one
  double step_s = 0.1;       //!< [s] the plant's backlash is updated this often, > 0

  /// Pretension relaxation of a standard linear solid held at its stretch:
  /// T(t) / T0 = (1 + α e^{−t/τ}) / (1 + α). The band's half-width scales with T (the
  /// capstan friction grows with it), its centre and the slope stay:
  /// c_{r,l}(t) = mid + (c_{r,l} − mid) T(t) / T(reference).
  [[nodiscard]] static BacklashDrift relaxation_of(const CablePlantParams& plant, double reference_s);
  [[nodiscard]] BacklashParams at(const BacklashParams& reference, double t) const;
  void validate() const;  //!< DataError naming the field
};

/// How the estimate is made and guarded.
struct AdaptiveOptions {
  bool rls = true;                      //!< false: the initial estimate throughout (fixed inverse)
  BacklashParams initial{1.0, 0.0, 0.0};  //!< [deg] the inverse's estimate until one is accepted
  double forgetting = 0.9999;           //!< [-] λ in (0, 1], per RLS update (a moving sample)
  double initial_covariance = 1e4;      //!< [-] P0 = this · I
  double update_rate_hz = 10.0;         //!< [Hz] how often an estimate is offered to the inverse, > 0
  double window_s = 0.0;                //!< [s] moving-detection window; 0: 25 sample intervals
  double threshold = 0.0;               //!< [deg/s] moving threshold; 0: from the encoder (see .cpp)
  double relative_threshold = 0.05;     //!< [-] auto threshold floor: this × P95 of |du_d/dt|
  // Safety of the loop.
  std::size_t min_updates = 200;        //!< [-] RLS updates each way before any estimate is used
  double max_offset_rate_deg_s = 5.0;   //!< [deg/s] |Δc| allowed per second since the last accepted
  double max_slope_rate_per_s = 0.2;    //!< [1/s] |Δm| / m allowed per second since the last accepted
  double max_condition = 1e12;          //!< [-] a covariance more ill-conditioned than this is not healthy
  /// A PI inverse: its thresholds (kept) and initial θ (default: the setup's inverse_pi).
  /// Its change guard: |Δ(g + Σw)| / (g + Σw) per second as the slope's, and the change of
  /// the model's output at the current plays |Δθ·φ| [output unit] per second as the offsets'.
  std::optional<PiParams> initial_pi;

  void validate() const;  //!< UsageError naming the field and value
};

/// What happened to the estimates offered to the inverse.
struct AdaptiveStats {
  std::size_t rls_updates = 0;        //!< [-] RLS updates (moving samples)
  std::size_t moving_up = 0;          //!< [-]
  std::size_t moving_down = 0;        //!< [-]
  std::size_t offered = 0;            //!< [-] estimates offered (update ticks)
  std::size_t accepted = 0;           //!< [-]
  std::size_t held_warmup = 0;        //!< [-] too few updates each way yet
  std::size_t held_covariance = 0;    //!< [-] covariance not positive definite, not finite or ill-conditioned
  std::size_t held_invalid = 0;       //!< [-] m <= 0, c_l > c_r or not finite
  std::size_t held_change = 0;        //!< [-] a change faster than the allowed rates
  std::size_t covariance_resets = 0;  //!< [-] RLS resets forced by lost definiteness
  double threshold = 0.0;             //!< [deg/s] moving threshold used
  double window_s = 0.0;              //!< [s] moving window used
  double delay_s = 0.0;               //!< [s] the detector's delay
  BacklashParams final_estimate;      //!< [deg] the estimate in use at the end (a backlash inverse)
  std::optional<PiParams> final_pi;   //!< the PI in use at the end (a PI inverse)
};

/// One row of the estimates' history (at each update tick).
struct EstimateRow {
  double t = 0.0;                       //!< [s]
  BacklashParams used;                  //!< [deg] the inverse's estimate after this tick
  BacklashParams rls;                   //!< [deg] the RLS estimate offered
  double m_2sigma = 0.0, c_r_2sigma = 0.0, c_l_2sigma = 0.0;  //!< ±2σ of the RLS estimate (NaN: unknown)
  double covariance_trace = 0.0;        //!< trace of P
  std::string event;                    //!< accepted | warmup | covariance | invalid | change | fixed
  /// A PI inverse: θ = (w_1..w_K, g, d) in use after the tick (projected), offered by RLS
  /// (raw), and ±2σ of the RLS estimate (NaN: unknown). Empty for a backlash inverse.
  std::vector<double> pi_used, pi_rls, pi_2sigma;
};

struct AdaptiveReport {
  EvaluationReport run;               //!< series and metrics as evaluate's
  std::vector<EstimateRow> estimates;
  AdaptiveStats stats;
};

/// The PI whose weights, linear gain and offset RLS estimates: the inverse's PI, or the
/// classical part of its rate PI (its rate's numbers kept); none for a backlash inverse.
[[nodiscard]] std::optional<PiParams> adaptive_pi(const EvaluationSetup& setup);

/// The one rule of what the adaptive loop runs, for `evaluate --adaptive rls` (through
/// evaluate_adaptive) and `sweep --adaptive rls` (SweepSettings::validate) alike. Every
/// drive (the scenario's motor, --servo, --actuator, the cable plant) with every model (a
/// backlash, a PI, a rate PI, as the inverse or the plant) runs; refused (UsageError):
/// an initial PI without a PI inverse, or of other thresholds; --drift on the cable plant
/// or with a PI plant model (only a backlash drifts by a model).
void require_adaptive_loop(const EvaluationSetup& setup, const AdaptiveOptions& options, const BacklashDrift& drift);

/// The loop described at the top. `setup.backlash` is the backlash plant's B (at
/// drift.reference_s); the inverse starts from `adaptive.initial`. Throws as evaluate().
[[nodiscard]] AdaptiveReport evaluate_adaptive(const EvaluationSetup& setup, const InverseOptions& inverse,
                                               const AdaptiveOptions& adaptive, const BacklashDrift& drift = {});

/// Maximum |error| over each cycle [k P, (k+1) P) of period `period_s` from t = 0 [deg].
[[nodiscard]] std::vector<double> max_error_per_cycle(const std::vector<double>& t, const std::vector<double>& error,
                                                      double period_s);

[[nodiscard]] nlohmann::json to_json(const AdaptiveStats& stats);

/// The columns format_estimates_csv writes, as numbers (the Python module's estimates):
/// t [s], the estimate in use, its ±2σ, the RLS estimate, covariance_trace, accepted (1/0).
/// UsageError for a PI's rows without its thresholds.
[[nodiscard]] std::vector<CsvColumn> estimate_columns(const std::vector<EstimateRow>& rows,
                                                      const std::vector<double>& pi_thresholds = {});

/// The estimates as CSV columns t, m, c_r, c_l (the estimate in use), their ±2σ,
/// rls_m, rls_c_r, rls_c_l, covariance_trace, accepted (1/0): the CSV text. Rows of a PI
/// inverse: t, w_1..w_K, g, d (in use), their _2sigma, rls_w_1.., rls_g, rls_d,
/// covariance_trace, accepted, the thresholds `pi_thresholds` in a comment.
[[nodiscard]] std::string format_estimates_csv(const std::vector<EstimateRow>& rows,
                                               const std::vector<std::string>& comments = {},
                                               const std::vector<double>& pi_thresholds = {});

}  // namespace cablelash
