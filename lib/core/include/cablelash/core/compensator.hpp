#pragma once
// The compensator a controller runs: one desired output u_d in, one motor command v out,
// per sample (issue 27). It is the inverse of `compensate` (inverse.hpp, pi_inverse.hpp)
// stepped: compute_inverse and compute_pi_inverse are loops over it, so the two cannot
// drift apart (docs/deploy.md).
//
//   Compensator c(params, options, 0.001);   // a backlash, smooth inverse, 1 kHz
//   c.reset(u_d0);                           // at rest at the desired output u_d0
//   every 1 ms:  v = c.step(u_d);            // noexcept, no allocation, no lock
//
// Everything that costs (the smooth filter's matrix exponential at a fixed period, the PI
// inverse operator's tables, the rate PI's window and scratch) is computed or sized at
// construction, where the settings are checked (FieldError naming the field). step()
// then only does arithmetic on members: it allocates nothing, throws nothing and takes no
// lock (a test counts allocations through a replaced operator new and malloc).
//
// A sample step() cannot use (u_d not finite; with per-step times a dt not finite or
// <= 0) is not applied: the state is kept, the last command is returned again and
// rejected_samples() counts it, since a controller must get a command every period.
//
// Step semantics, the batch's (inverse.hpp) with its look-ahead replaced by the start:
// - backlash: the direction at a sample is the sign of u_d - the previous u_d (dead band
//   counts as still); the offset u_s holds the last side (c_r up, c_l down) and starts on
//   the side CompensatorStart::direction names (the band's centre when 0). zhou's rate is
//   that difference over the step's dt; at a fixed period that dt is the difference of the
//   sample times t_k = k / rate since the reset (sample_times_rate), as compensate divides by
//   the differences of its times, so a uniform series gives its bits. The smooth filter starts at rest at the first
//   step's u_s and thereafter advances over each dt with the previous u_s held.
// - PI: the inverse PI operator from pi_inverse_start(u_d0), its direction taken against
//   the start state's output at the first step; smooth as in pi_inverse.hpp.
// - rate PI: its window counts samples of `model_period_s` (the model is built for one
//   rate); the rate source command or desired as in rate_pi_model.hpp.
// `compensate` knows its whole series and starts with what a controller cannot know: the
// first motion's side and the first forward difference (CompensatorStart::first_difference).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/core/second_order_filter.hpp"

namespace cablelash {

enum class CompensatorModel : std::uint8_t { backlash, pi, rate_pi };

/// Where a reset starts from.
struct CompensatorStart {
  double u_d = 0.0;  //!< [output unit] the desired output the device rests at
  /// The backlash's side of the band: +1 its last motion was up (u_s = c_r), -1 down
  /// (c_l), 0 unknown (the band's centre). Ignored by the PIs (their state is from u_d).
  int direction = 0;
  /// The batch's look-ahead (compensate): the first step takes its direction and zhou's
  /// rate from this difference (u_d[1] - u_d[0]) instead of u_d - start.u_d.
  std::optional<double> first_difference;
};

class Compensator {
 public:
  /// `sample_period_s` > 0: a fixed period [s], use step(u_d) (the smooth filter's
  /// discretization is computed here); 0: every step gives its dt, step(u_d, dt).
  /// Throws FieldError for bad parameters or options (today's messages), for a smooth
  /// filter whose fastest pole is beyond 100 x the Nyquist rate of the fixed period, and
  /// for zhou with a PI. Starts at rest at u_d = 0 (reset() to start elsewhere).
  Compensator(const BacklashParams& params, const InverseOptions& options, double sample_period_s);
  Compensator(const PiParams& params, const InverseOptions& options, double sample_period_s);
  /// `model_period_s` [s]: the period the rate window counts samples of (0: the fixed
  /// sample period; required > 0 with per-step dt).
  Compensator(const RatePiParams& params, const InverseOptions& options, double sample_period_s,
              RateSource rate_from = kDefaultRateSource, double model_period_s = 0.0);

  /// One sample at the fixed period: the motor command [input unit] for u_d [output unit].
  /// The k-th call since reset is the sample at t_k = k / rate (a rejected one too): zhou's
  /// rate divides by t_k - t_j, j the last applied sample (t_{-1} = -1 / rate), which is
  /// compensate's t_k - t_{k-1} on a series sampled at k / rate (the smooth filter keeps the
  /// period's one matrix exponential, as compensate's cache does).
  [[nodiscard]] double step(double u_d) noexcept;
  /// One sample `dt_s` [s] after the previous one (the first step's dt is only zhou's).
  [[nodiscard]] double step(double u_d, double dt_s) noexcept;

  /// At rest at `u_d0` (the backlash's side `direction`, see CompensatorStart). No allocation.
  void reset(double u_d0, int direction = 0) noexcept { reset(CompensatorStart{u_d0, direction, std::nullopt}); }
  void reset(const CompensatorStart& start) noexcept;

  /// The online variant (evaluate --adaptive rls): the backlash's estimate from the next
  /// step on, the state (the side of the band, the filter) kept; u_s is the new estimate's
  /// c_r or c_l on the side the state is on. `params` valid (m > 0, c_l <= c_r): not checked.
  void set_backlash(const BacklashParams& params) noexcept;
  /// The online variant of a PI or rate PI (evaluate --adaptive rls): the weights, linear
  /// gain and offset of `params` from the next step on; the thresholds (and a rate PI's
  /// rate) are the compensator's, kept, and so is the state: the plays, the rate window,
  /// the smooth filter. The smooth inverse's play follows the new first positive-weight
  /// play (its forward state); a filter that had nothing to filter starts at rest at its
  /// first offset. It rebuilds the inverse operator's tables and so allocates: call it
  /// when an estimate changes, not every step. FieldError for a backlash compensator,
  /// other thresholds, or parameters the PI refuses.
  void set_pi(const PiParams& params);

  [[nodiscard]] CompensatorModel model() const noexcept { return model_; }
  [[nodiscard]] const InverseOptions& options() const noexcept { return options_; }
  [[nodiscard]] double sample_period_s() const noexcept { return period_; }  //!< [s], 0 = per-step dt
  /// [Hz] the rate of the fixed period's sample times t_k = k / rate (0 with per-step dt).
  [[nodiscard]] double sample_times_rate() const noexcept { return rate_; }

  // The last applied step's parts (compensate's columns).
  [[nodiscard]] double command() const noexcept { return v_; }              //!< [input unit] v
  [[nodiscard]] double offset() const noexcept { return u_s_; }             //!< [input unit] u_s (exact, smooth)
  [[nodiscard]] double offset_filtered() const noexcept { return u_s_f_; }  //!< [input unit] F(s) u_s (smooth)
  [[nodiscard]] double chi_r() const noexcept { return chi_r_; }            //!< [-] zhou's right weight
  [[nodiscard]] int direction() const noexcept { return direction_; }       //!< +1 up, -1 down, 0 still (backlash)
  /// Whether the smooth inverse has an offset to filter (false for a PI with a linear
  /// term: its exact inverse has no jumps, smooth is exact).
  [[nodiscard]] bool filters_offset() const noexcept { return filtered_; }
  [[nodiscard]] std::size_t rejected_samples() const noexcept { return rejected_; }

  // The coefficients computed at construction, for `cablelash export` to bake into the
  // generated C (one computation of them, not two).
  /// The smooth filter's transition for the fixed period (the identity without one).
  [[nodiscard]] const SecondOrderFilter& filter() const noexcept { return filter_; }
  /// The PI (a rate PI's classical PI: its inverse operator), nullptr for a backlash.
  [[nodiscard]] const PiModel* pi_model() const noexcept { return pi_ ? &*pi_ : nullptr; }
  /// The rate PI at its model period, nullptr for the others.
  [[nodiscard]] const RatePiModel* rate_pi_model() const noexcept { return rate_pi_ ? &*rate_pi_ : nullptr; }

 private:
  void init_filter(double sample_period_s);
  double step_backlash(double u_d, double dt_s) noexcept;
  [[nodiscard]] double side_offset() const noexcept;
  double step_pi(double u_d, double dt_s) noexcept;
  double step_rate_pi(double u_d, double dt_s) noexcept;
  /// The smooth decomposition's last part: v_exact - u_s + F(s) u_s for the first play's
  /// threshold `play` (the PIs').
  double smooth_play(double v_exact, double play, double dt_s) noexcept;
  double filtered(double u_s, double dt_s) noexcept;

  CompensatorModel model_;
  InverseOptions options_;
  double period_ = 0.0;  //!< [s] fixed sample period, 0 = per-step dt
  double rate_ = 0.0;    //!< [Hz] sample_times_rate()
  std::uint64_t ticks_ = 0;  // fixed-period step() calls since reset: the next sample is t = ticks_ / rate_
  double t_applied_ = 0.0;   // [s] the last applied fixed-period sample's time (-1 / rate_ after reset)
  RateSource rate_from_ = kDefaultRateSource;

  BacklashParams backlash_{};
  std::optional<PiModel> pi_;          // the PI's, or the rate PI's classical PI (its inverse operator)
  std::optional<RatePiModel> rate_pi_;
  SecondOrderFilter filter_{1.0, 1.0, 0.0};
  bool filtered_ = false;

  // State.
  HysteresisState state_;            // the PI's plays (and the rate PI's input window)
  std::vector<double> scratch_a_, scratch_b_;  // the PI inverse's per-step scratch, sized here
  std::vector<double> desired_;      // the rate PI's last W + 1 desired outputs (a ring)
  std::size_t desired_head_ = 0;     // index of the oldest in desired_
  double before_ = 0.0;              // the previous u_d (the PI's: the start's output first)
  int side_ = 0;                     // the backlash's side of the band: u_s = c_r (+1), c_l (-1), centre (0)
  double play_y_ = 0.0;              // [input unit] the PI smooth's first play output
  double prev_u_s_ = 0.0;            // [input unit] u_s of the previous step (the filter's held input)
  std::optional<double> first_difference_;
  bool first_ = true;                // no step since reset (the filter starts at rest there)
  bool filter_started_ = false;      // the smooth filter has had an input since reset (set_pi may start it later)

  // The last step's parts.
  double v_ = 0.0, u_s_ = 0.0, u_s_f_ = 0.0, chi_r_ = 0.5;
  int direction_ = 0;
  std::size_t rejected_ = 0;
};

/// [Hz] The rate whose sample times k / rate a fixed period `sample_period_s` stands for:
/// the integer R with 1.0 / R == sample_period_s when there is one (1 / (1 / R) is not R in
/// double for many integers, e.g. 49 and 99), else 1 / sample_period_s; 0 for 0.
[[nodiscard]] double sample_times_rate(double sample_period_s) noexcept;

/// [Hz] R when every t_k == k / R exactly (t_0 == 0) for R the integer nearest
/// (n - 1) / t_{n-1}: a series sampled uniformly at an integer rate, as a trajectory at
/// --rate or a log written with its times k / R; 0 otherwise (fewer than two samples too).
[[nodiscard]] double uniform_rate_hz(const std::vector<double>& t) noexcept;

}  // namespace cablelash
