#include "cablelash/core/compensator.hpp"

#include <algorithm>
#include <cmath>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

namespace {

double checked_period(double sample_period_s) {
  if (!std::isfinite(sample_period_s) || sample_period_s < 0.0)
    throw FieldError(number_problem("sample_period_s", sample_period_s, "must be a finite number >= 0 [s] (0: per-step dt)"));
  return sample_period_s;
}

[[noreturn]] void refuse_zhou() {
  throw FieldError(Problem{"inverse", "\"zhou\"", "is a backlash inverse; a PI model takes none, exact or smooth"});
}

}  // namespace

double sample_times_rate(double sample_period_s) noexcept {
  if (!(sample_period_s > 0.0) || !std::isfinite(sample_period_s)) return 0.0;
  const double r = std::nearbyint(1.0 / sample_period_s);
  return r >= 1.0 && 1.0 / r == sample_period_s ? r : 1.0 / sample_period_s;
}

double uniform_rate_hz(const std::vector<double>& t) noexcept {
  if (t.size() < 2 || t.front() != 0.0 || !(t.back() > 0.0)) return 0.0;
  const double r = std::nearbyint(static_cast<double>(t.size() - 1) / t.back());
  if (!(r >= 1.0) || !std::isfinite(r)) return 0.0;
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k] != static_cast<double>(k) / r) return 0.0;
  return r;
}

void Compensator::init_filter(double sample_period_s) {
  if (options_.kind != InverseKind::smooth) return;
  if (sample_period_s > 0.0)
    if (auto p = smooth_pole_problem(options_, 1.0 / sample_period_s, "the compensator's samples")) throw FieldError(*p);
  filter_ = SecondOrderFilter(options_.zeta, options_.omega, 0.0);
  // A fixed period: its matrix exponential now, reused by every step (the cache holds it).
  if (sample_period_s > 0.0) filter_.prepare(sample_period_s);
}

Compensator::Compensator(const BacklashParams& params, const InverseOptions& options, double sample_period_s)
    : model_(CompensatorModel::backlash), options_(options), period_(checked_period(sample_period_s)),
      rate_(cablelash::sample_times_rate(period_)), backlash_(params) {
  params.validate("inverse parameters");
  options.validate();
  init_filter(period_);
  filtered_ = options_.kind == InverseKind::smooth;
  reset(0.0);
}

Compensator::Compensator(const PiParams& params, const InverseOptions& options, double sample_period_s)
    : model_(CompensatorModel::pi), options_(options), period_(checked_period(sample_period_s)),
      rate_(cablelash::sample_times_rate(period_)) {
  options.validate();
  if (options.kind == InverseKind::zhou) refuse_zhou();
  pi_.emplace(params);
  init_filter(period_);
  filtered_ = options_.kind == InverseKind::smooth && pi_->inverse_operator().play != 0.0;
  state_.memory.resize(params.thresholds.size());
  scratch_a_.resize(pi_->inverse_operator().weights.size());
  scratch_b_.resize(pi_->inverse_operator().weights.size());
  reset(0.0);
}

Compensator::Compensator(const RatePiParams& params, const InverseOptions& options, double sample_period_s,
                         RateSource rate_from, double model_period_s)
    : model_(CompensatorModel::rate_pi), options_(options), period_(checked_period(sample_period_s)),
      rate_(cablelash::sample_times_rate(period_)), rate_from_(rate_from) {
  options.validate();
  if (options.kind == InverseKind::zhou) refuse_zhou();
  const double model_period = model_period_s > 0.0 ? model_period_s : period_;
  if (!(model_period > 0.0) || !std::isfinite(model_period))
    throw FieldError(number_problem("model_period_s", model_period_s,
                                    "must be a finite number > 0 [s] with per-step dt: the rate window counts samples"));
  rate_pi_.emplace(params, model_period);
  pi_.emplace(params.pi);
  init_filter(period_);
  filtered_ = options_.kind == InverseKind::smooth && pi_->inverse_operator().play != 0.0;
  state_.memory.resize(rate_pi_->memory_size());
  scratch_a_.resize(std::max<std::size_t>(1, 2 * params.pi.thresholds.size()));
  scratch_b_.resize(scratch_a_.size());
  desired_.resize(rate_pi_->window_samples() + 1);
  reset(0.0);
}

void Compensator::reset(const CompensatorStart& start) noexcept {
  first_ = true;
  filter_started_ = false;
  first_difference_ = start.first_difference;
  ticks_ = 0;
  t_applied_ = rate_ > 0.0 ? -(1.0 / rate_) : 0.0;  // t_{-1}: the first step's dt is t_0 - t_{-1} = 1 / rate
  before_ = start.u_d;
  u_s_ = u_s_f_ = 0.0;
  chi_r_ = 0.5;
  direction_ = 0;
  switch (model_) {
    case CompensatorModel::backlash: {
      const BacklashParams& p = backlash_;
      side_ = start.direction > 0 ? 1 : (start.direction < 0 ? -1 : 0);
      v_ = start.u_d / p.m + (options_.kind == InverseKind::none ? 0.5 * (p.c_r + p.c_l) : side_offset());
      break;
    }
    case CompensatorModel::pi:
    case CompensatorModel::rate_pi: {
      // pi_inverse_start, in place: the constant-gain input of u_d0 (and the window at rest there).
      const PiParams& p = pi_->params();
      const double v0 = (start.u_d - p.offset) / pi_->slope();
      if (rate_pi_)
        rate_pi_->start_into(state_, v0, start.u_d);
      else
        pi_->start_into(state_, v0, start.u_d);
      // The direction at the first sample is taken against the start's own output.
      before_ = pi_->output_of(state_);
      const auto& inv = pi_->inverse_operator();
      play_y_ = inv.play != 0.0 ? state_.memory[inv.operators.front()] : 0.0;
      std::fill(desired_.begin(), desired_.end(), start.u_d);
      desired_head_ = 0;
      v_ = v0;
      break;
    }
  }
}

double Compensator::step(double u_d) noexcept {
  // Only zhou divides by the step; the filter keeps the period's matrix exponential.
  if (options_.kind != InverseKind::zhou || !(period_ > 0.0)) return step(u_d, period_);
  const double t = static_cast<double>(ticks_++) / rate_;  // [s] exact in the count up to 2^53 samples
  const std::size_t rejected = rejected_;
  const double v = step(u_d, t - t_applied_);
  if (rejected_ == rejected) t_applied_ = t;  // a rejected sample's time passes; the next divides by both periods
  return v;
}

double Compensator::step(double u_d, double dt_s) noexcept {
  if (!std::isfinite(u_d) || !std::isfinite(dt_s) || !(dt_s > 0.0)) {
    ++rejected_;
    return v_;
  }
  switch (model_) {
    case CompensatorModel::backlash: v_ = step_backlash(u_d, dt_s); break;
    case CompensatorModel::pi: v_ = step_pi(u_d, dt_s); break;
    case CompensatorModel::rate_pi: v_ = step_rate_pi(u_d, dt_s); break;
  }
  first_ = false;
  first_difference_.reset();
  return v_;
}

double Compensator::filtered(double u_s, double dt_s) noexcept {
  // y_k: the output at this sample with the previous u_s held over dt (at rest at the
  // first u_s), before u_s is applied.
  double y;
  if (first_ || !filter_started_) {
    filter_started_ = true;
    filter_.rest_at(u_s);
    y = u_s;
  } else {
    y = filter_.advance_unchecked(dt_s, prev_u_s_);
  }
  prev_u_s_ = u_s;
  return y;
}

double Compensator::side_offset() const noexcept {
  const BacklashParams& p = backlash_;
  return side_ > 0 ? p.c_r : (side_ < 0 ? p.c_l : 0.5 * (p.c_r + p.c_l));
}

void Compensator::set_backlash(const BacklashParams& params) noexcept { backlash_ = params; }

void Compensator::set_pi(const PiParams& params) {
  if (model_ == CompensatorModel::backlash)
    throw FieldError(Problem{"model", "\"backlash\"", "has no PI parameters to set (set_backlash)"});
  if (params.thresholds != pi_->params().thresholds)
    throw FieldError(Problem{"thresholds", std::to_string(params.thresholds.size()) + " values",
                             "differ from the compensator's: they are kept online"});
  if (rate_pi_) {
    RatePiParams r = rate_pi_->params();
    r.pi = params;
    rate_pi_.emplace(r, rate_pi_->sample_period_s());
  }
  pi_.emplace(params);
  const PiModel::InverseOperator& inv = pi_->inverse_operator();
  if (!rate_pi_) {  // the classical PI's scratch is one per inverse play
    scratch_a_.resize(inv.weights.size());
    scratch_b_.resize(inv.weights.size());
  }
  filtered_ = options_.kind == InverseKind::smooth && inv.play != 0.0;
  // The smooth part's play is the forward state of the first positive-weight play (the
  // same clamp as the state's, so unchanged when that play is).
  if (inv.play != 0.0) play_y_ = state_.memory[inv.operators.front()];
}

double Compensator::step_backlash(double u_d, double dt_s) noexcept {
  const BacklashParams& p = backlash_;
  const double d = first_difference_ ? *first_difference_ : u_d - before_;
  before_ = u_d;
  const double band = options_.dead_band;
  direction_ = d > band ? 1 : (d < -band ? -1 : 0);
  double v = u_d / p.m;
  switch (options_.kind) {
    case InverseKind::none:
      // The band's centre (inverse.hpp: "no compensation" is not a device's rest offset).
      v += 0.5 * (p.c_r + p.c_l);
      break;
    case InverseKind::exact:
      if (direction_ != 0) side_ = direction_;
      u_s_ = side_offset();
      v += u_s_;
      break;
    case InverseKind::zhou: {
      const double rate = d / dt_s;
      // e^{kr} / (e^{kr} + e^{-kr}) written as (1 + tanh(kr)) / 2: no overflow for large kr.
      chi_r_ = 0.5 * (1.0 + std::tanh(options_.k * rate));
      v += chi_r_ * p.c_r + (1.0 - chi_r_) * p.c_l;
      break;
    }
    case InverseKind::smooth:
      if (direction_ != 0) side_ = direction_;
      u_s_ = side_offset();
      u_s_f_ = filtered(u_s_, dt_s);
      v += u_s_f_;
      break;
  }
  return v;
}

double Compensator::smooth_play(double v, double play, double dt_s) noexcept {
  play_y_ = std::min(std::max(play_y_, v - play), v + play);
  u_s_ = v - play_y_;
  u_s_f_ = filtered(u_s_, dt_s);
  return v - u_s_ + u_s_f_;
}

double Compensator::step_pi(double u_d, double dt_s) noexcept {
  const PiModel& model = *pi_;
  if (options_.kind == InverseKind::none) return (u_d - model.params().offset) / model.slope();
  const double v = model.inverse_step(state_, u_d, before_, scratch_a_.data(), scratch_b_.data());
  before_ = u_d;
  if (!filtered_) return v;  // exact, or smooth with a linear term (no jumps to smooth)
  return smooth_play(v, model.inverse_operator().play, dt_s);
}

double Compensator::step_rate_pi(double u_d, double dt_s) noexcept {
  const RatePiModel& model = *rate_pi_;
  if (options_.kind == InverseKind::none) return (u_d - model.params().pi.offset) / model.slope();
  double factor;  // [-] the thresholds' factor this command is chosen for
  if (rate_from_ == RateSource::desired) {
    // 1 + beta |u_d,k-1 - u_d,k-1-W| / (W dt (g + sum w_i) s); desired_ holds u_d,k-1-W
    // (oldest, at the head) .. u_d,k-1.
    const std::size_t n = desired_.size();
    const double newest = desired_[(desired_head_ + n - 1) % n];
    factor = 1.0 + model.desired_rate_gain() * std::abs(newest - desired_[desired_head_]);
    desired_[desired_head_] = u_d;
    desired_head_ = (desired_head_ + 1) % n;
  } else {
    factor = model.threshold_factor(state_);
  }
  const double v = model.inverse_step(state_, u_d, factor, scratch_a_.data(), scratch_b_.data());
  if (!filtered_) return v;
  return smooth_play(v, factor * pi_->inverse_operator().play, dt_s);
}

}  // namespace cablelash
