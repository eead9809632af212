#pragma once
// The rate-dependent Prandtl–Ishlinskii model (issue 16 item 2; docs/models.md): the
// classical PI (pi_model.hpp) whose play thresholds grow with the input's speed,
//   r_i,k = r_i (1 + beta rho_k / s),
//   rho_k = |v_{k-1} - v_{k-1-W}| / (W dt),   W = max(1, round(window_s / dt)),
//   z_i,k = clamp(z_i,k-1, v_k - r_i,k, v_k + r_i,k),  u_k = g v_k + sum_i w_i z_i,k + d.
// The rate is causal and strictly before the sample (the inputs already fed): an inverse
// knows sample k's thresholds before it chooses v_k, so its per-step inverse is exact.
// The window is in seconds and the model is built for a uniform sample period dt [s]
// (HysteresisModel takes no times; the commands and plants run at one rate), so one file
// serves another sample rate: the window is W samples of that rate.
//
// Units: r_i, v in the input's unit; beta [-]; s [input unit/s]; window_s, dt [s].
#include <cstddef>
#include <span>
#include <string_view>
#include <string>
#include <vector>

#include "cablelash/core/hysteresis_model.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

struct RatePiParams {
  PiParams pi;                  //!< thresholds at zero rate, weights, linear gain, offset
  double rate_gain = 0.0;       //!< [-] beta >= 0 (0: the classical PI)
  double rate_scale = 1.0;      //!< [input unit / s] s > 0, the rate at which thresholds grow by beta
  double rate_window_s = 0.05;  //!< [s] > 0, the backward window of the rate

  /// The PI's problem, or "rate_gain" (finite, >= 0), "rate_scale" (finite, > 0),
  /// "rate_window_s" (finite, > 0); or nothing.
  [[nodiscard]] CheckResult check() const;
  void validate(const std::string& where = "") const;
};

/// Where an inverse of the rate PI takes the rate its thresholds grow with (docs/models.md,
/// "the rate's source"): `command` the command's own last window (RatePiModel::inverse, exact
/// on the model itself, but its command steps where the thresholds move: behind a servo the
/// plant's rate is not the command's); `desired` the desired output's last window over the
/// loop's slope, |u_d,k-1 - u_d,k-1-W| / (W dt (g + sum w_i)) (no feedback through the
/// command: smooth, not exact on the model, better behind a servo of finite bandwidth).
enum class RateSource { command, desired };
/// The commands' default (--rate-from): desired, measured better behind every servo of
/// finite bandwidth (docs/models.md); command is exact only behind an ideal one.
inline constexpr RateSource kDefaultRateSource = RateSource::desired;
/// "command", "desired" <-> RateSource; parsing throws FieldError (field "rate_from").
[[nodiscard]] RateSource parse_rate_source(const std::string& name);
[[nodiscard]] std::string to_string(RateSource source);

/// The most samples a rate window may hold (80 MB of inputs a state).
inline constexpr std::size_t kMaxRateWindowSamples = 10'000'000;

/// Samples in the rate's window at sample period dt: max(1, round(window_s / dt)), at most
/// kMaxRateWindowSamples.
[[nodiscard]] std::size_t rate_window_samples(double window_s, double sample_period_s);

/// The window against the sample period, before any work: "sample_period_s" (finite,
/// > 0), "rate_window_s" (at least half a sample period: round(window_s / dt) >= 1; at most
/// kMaxRateWindowSamples samples); or nothing.
[[nodiscard]] CheckResult check_rate_window(double window_s, double sample_period_s);

/// The one sample period a rate PI runs at over the times `t` [s]: their mean interval,
/// after checking that the samples are uniform enough for one period to stand for them
/// (the window is a count of samples). DataError "<what>: ..." when there are fewer than
/// two samples, or when the mean interval is over twice the median one (a time gap holds
/// most of the span: one gap of 5000 s in a 2 ms log made the period 145 s and every
/// window one sample), naming the largest gap and where it is.
[[nodiscard]] double rate_sample_period_s(std::span<const double> t, std::string_view what);

/// The checks every command makes before it runs the rate PI `p` over samples at times `t`
/// [s], in one place: rate_sample_period_s (uniform samples), then the window against the
/// samples' span (a window longer than `t` spans never measures a rate) and against the
/// period (check_rate_window). Returns the period [s]; DataError "<what>: rate_window_s ...".
[[nodiscard]] double rate_period_over(const RatePiParams& p, std::span<const double> t, std::string_view what);

class RatePiModel final : public HysteresisModel {
 public:
  /// Validates `params`, `sample_period_s` (finite, > 0) and the window against it
  /// (check_rate_window) (FieldError naming the field).
  RatePiModel(RatePiParams params, double sample_period_s);

  [[nodiscard]] std::string_view kind() const noexcept override { return "pi"; }
  /// The classical PI's start at zero rate (PiModel::start); the window filled with v0.
  /// memory = z_0 .. z_{n-1}, then the last W + 1 inputs as a ring, then the index in the
  /// ring of the oldest of them.
  [[nodiscard]] HysteresisState start(double v0, double u0) const override;
  double step(HysteresisState& state, double v) const override;
  [[nodiscard]] std::vector<double> apply(const std::vector<double>& v, HysteresisState& state) const override;
  /// Per sample, exact: with sample k's thresholds known (the rate of the commands already
  /// made), u(v) = g v + sum w_i clamp(z_i, v - r_i,k, v + r_i,k) + d is non-decreasing and
  /// piecewise linear in v; v_k solves u(v_k) = u_d,k between its breakpoints z_i +- r_i,k.
  /// Where u is flat at u_d,k the command is held (the last input clamped to that interval).
  [[nodiscard]] std::vector<double> inverse(const std::vector<double>& u_d, HysteresisState& state) const override;
  /// At zero rate: the classical PI's (a quasi-static loop).
  [[nodiscard]] double width_at(double amplitude) const override { return classical_.width_at(amplitude); }
  [[nodiscard]] double slope() const noexcept override { return classical_.slope(); }

  [[nodiscard]] const RatePiParams& params() const noexcept { return p_; }
  [[nodiscard]] double sample_period_s() const noexcept { return dt_; }
  [[nodiscard]] std::size_t window_samples() const noexcept { return window_; }

  /// One sample of the exact inverse with the thresholds' factor `factor` (inverse() passes
  /// threshold_factor(state)): the input that makes the output u_d with thresholds
  /// factor r_i, `state` advanced by it with those thresholds.
  double inverse_step(HysteresisState& state, double u_d, double factor) const;
  /// The same with caller-owned scratch of 2 params().pi.thresholds.size() (at least 1)
  /// doubles each: nothing allocated, nothing thrown (the Compensator's step).
  double inverse_step(HysteresisState& state, double u_d, double factor, double* breaks,
                      double* outputs) const noexcept;

  /// beta / (W dt (g + sum w_i) s): the desired rate's factor is 1 + this |u_d,k-1 - u_d,k-1-W|.
  [[nodiscard]] double desired_rate_gain() const noexcept;

  /// The state's memory size: n plays, the W + 1 inputs' ring and its oldest index.
  [[nodiscard]] std::size_t memory_size() const noexcept { return p_.pi.thresholds.size() + window_ + 2; }
  /// start() into an existing state whose memory has memory_size(): no allocation.
  void start_into(HysteresisState& state, double v0, double u0) const noexcept;

  /// The inverse with the thresholds' factor from the desired output's rate (RateSource::
  /// desired): factor_k = 1 + beta |u_d,k-1 - u_d,k-1-W| / (W dt (g + sum w_i)) / s, the
  /// samples before the first u_d[0] (at rest, as start() fills the window). `factors`, if
  /// given, receives factor_k per sample.
  [[nodiscard]] std::vector<double> inverse_from_desired_rate(const std::vector<double>& u_d, HysteresisState& state,
                                                              std::vector<double>* factors = nullptr) const;

  /// The thresholds' factor 1 + beta rho / s for the inputs in `state` (the next sample's).
  [[nodiscard]] double threshold_factor(const HysteresisState& state) const;

 private:
  void push_input(HysteresisState& state, double v) const;

  RatePiParams p_;
  PiModel classical_;
  double dt_;           //!< [s]
  std::size_t window_;  //!< [-] W
};

}  // namespace cablelash
