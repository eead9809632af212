#pragma once
// The adaptive loop's online inverses (internal to lib/eval): compute_inverse and
// compute_pi_inverse one sample at a time, with the estimate of each sample.
#include <algorithm>
#include <optional>
#include <vector>

#include "cablelash/core/compensator.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/second_order_filter.hpp"
#include "adaptive_parts.hpp"

namespace cablelash::adaptive_detail {

/// The inverse of compute_inverse, one sample at a time, with the estimate of each sample:
/// the Compensator (core/compensator.hpp) compute_inverse loops over, started as it starts
/// and given each sample's estimate (set_backlash), so a constant estimate gives the same bits.
class OnlineInverse {
 public:
  OnlineInverse(const InverseOptions& o, const std::vector<double>& t, const std::vector<double>& u_d)
      : t_(t), u_d_(u_d), compensator_(BacklashParams{1.0, 0.0, 0.0}, o, 0.0) {
    compensator_.reset(batch_start(u_d, o.dead_band));
  }

  /// The command at sample k (k = 0, 1, ... in order) with the estimate `p`.
  double command(std::size_t k, const BacklashParams& p) {
    compensator_.set_backlash(p);
    return compensator_.step(u_d_[k], k == 0 ? t_[1] - t_[0] : t_[k] - t_[k - 1]);
  }

 private:
  const std::vector<double>& t_;
  const std::vector<double>& u_d_;
  Compensator compensator_;
};

/// compute_pi_inverse one sample at a time, with the PI of each sample: the inverse PI
/// operator of lib/core (PiModel::inverse_operator, rebuilt with each accepted θ) applied
/// to the forward plays' state z_i over the commands so far (the thresholds are fixed, so
/// that state stays valid when the weights change). The direction of the first play's
/// exact inverse is the desired output's (a new θ moves the model's output, not u_d's
/// direction); smooth filters that play's offset u_s as compute_pi_inverse does.
class OnlinePiInverse {
 public:
  OnlinePiInverse(const InverseOptions& o, const std::vector<double>& t, const std::vector<double>& u_d)
      : o_(o), t_(t), u_d_(u_d) {
    if (o.kind == InverseKind::zhou)
      throw FieldError(Problem{"inverse", "\"zhou\"", "is a backlash inverse; a PI model takes none, exact or smooth"});
  }

  /// The command at sample k (k = 0, 1, ... in order) with the PI `model` [input unit].
  double command(std::size_t k, const PiModel& model) {
    const PiParams& p = model.params();
    if (o_.kind == InverseKind::none) return (u_d_[k] - p.offset) / model.slope();
    const PiModel::InverseOperator& inv = model.inverse_operator();
    if (k == 0) {
      state_ = pi_inverse_start(model, u_d_[0]);
      before_ = p.linear_gain * state_.v + p.offset;
      for (std::size_t i = 0; i < p.thresholds.size(); ++i) before_ += p.weights[i] * state_.memory[i];
    }
    const std::size_t m = inv.weights.size();
    z_.resize(m);
    zi_.resize(m);
    for (std::size_t j = 0; j < m; ++j)
      z_[j] = inv.operators[j] < p.thresholds.size() ? state_.memory[inv.operators[j]] : state_.v;
    double tail = 0.0;  // z'_j = a_j z_j + sum_{i>j} c_i z_i, from the back (pi_model.hpp)
    for (std::size_t j = m; j-- > 0;) {
      zi_[j] = inv.slopes[j] * z_[j] + tail;
      tail += (j == 0 ? inv.slopes[0] : inv.slopes[j] - inv.slopes[j - 1]) * z_[j];
    }
    const double target = u_d_[k] - p.offset;
    double y = 0.0;
    for (std::size_t j = 0; j < m; ++j)
      y += inv.weights[j] * std::clamp(zi_[j], target - inv.thresholds[j], target + inv.thresholds[j]);
    double v = y;
    if (inv.play > 0.0) {
      const double previous = k == 0 ? before_ : u_d_[k - 1];
      if (u_d_[k] > previous) v = y + inv.play;
      else if (u_d_[k] < previous) v = y - inv.play;
      else v = std::clamp(state_.v, y - inv.play, y + inv.play);
    }
    (void)model.step(state_, v);
    if (o_.kind != InverseKind::smooth || inv.play == 0.0) return v;
    const double u_s = v - state_.memory[inv.operators.front()];  // the first play's offset, ±play moving
    double filtered;
    if (!filter_) {  // the first sample (or the first with a play: a θ made g = 0)
      filter_.emplace(o_.zeta, o_.omega, u_s);
      filtered = filter_->output();
    } else {
      filtered = filter_->advance(t_[k] - t_[k - 1], last_u_s_);
    }
    last_u_s_ = u_s;
    return v - u_s + filtered;
  }

 private:
  InverseOptions o_;
  const std::vector<double>& t_;
  const std::vector<double>& u_d_;
  HysteresisState state_;
  double before_ = 0.0;
  std::vector<double> z_, zi_;
  std::optional<SecondOrderFilter> filter_;
  double last_u_s_ = 0.0;
};


}  // namespace cablelash::adaptive_detail
