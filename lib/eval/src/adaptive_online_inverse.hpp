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
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/eval/evaluation.hpp"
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

/// compute_pi_inverse one sample at a time, with the PI of each sample: the Compensator
/// (core/compensator.hpp) compute_pi_inverse loops over, for a PI or a rate PI, started as
/// it starts and given each accepted estimate (set_pi: the weights, gain and offset; the
/// thresholds and the rate's numbers kept, and the plays' state, which stays valid when
/// the weights change). So a constant estimate gives compute_pi_inverse's bits, and the
/// steps allocate nothing between two accepted estimates.
class OnlinePiInverse {
 public:
  OnlinePiInverse(const EvaluationSetup& s, const InverseOptions& o, const PiParams& initial)
      : t_(s.t), u_d_(s.u_d), compensator_(make(s, o, initial)) {
    compensator_.reset(u_d_.front());
  }

  /// The command at sample k (k = 0, 1, ... in order); `changed`: a new estimate from this
  /// sample on (nullptr: the last one).
  double command(std::size_t k, const PiParams* changed) {
    if (changed != nullptr) compensator_.set_pi(*changed);
    return compensator_.step(u_d_[k], k == 0 ? t_[1] - t_[0] : t_[k] - t_[k - 1]);
  }

 private:
  static Compensator make(const EvaluationSetup& s, const InverseOptions& o, const PiParams& initial) {
    if (s.inverse_rate_pi) {
      RatePiParams r = *s.inverse_rate_pi;
      r.pi = initial;
      return Compensator(r, o, 0.0, s.rate_from, sample_period_s(s));
    }
    return Compensator(initial, o, 0.0);
  }

  const std::vector<double>& t_;
  const std::vector<double>& u_d_;
  Compensator compensator_;
};

}  // namespace cablelash::adaptive_detail
