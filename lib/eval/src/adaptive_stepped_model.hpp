#pragma once
// The model plant's hysteresis stepped sample by sample (internal to lib/eval): what the
// adaptive loop's plants behind --servo, --actuator and the scenario's motor put on the
// drive's position, a backlash, a PI or a rate-dependent PI. It is model_output
// (evaluation.hpp) taken one sample at a time with the same arithmetic, so one block (no
// RLS) is evaluate's run to the bit.
#include <cmath>
#include <optional>
#include <variant>
#include <vector>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/eval/evaluation.hpp"
#include "adaptive_parts.hpp"

namespace cablelash::adaptive_detail {

/// model_output (evaluation.hpp) one sample at a time: a backlash from output 0 (drifting
/// with `drift` around the setup's B, as the scenario's plant does), a PI or a rate PI from
/// the state whose output is the desired output's first value, the rate PI at the desired
/// samples' mean period. In the params' units.
class SteppedModel {
 public:
  SteppedModel(const EvaluationSetup& s, const BacklashDrift& drift)
      : s_(s), drift_(drift), backlash_(drift.at(s.backlash, s.t.front()), 0.0),
        next_drift_(s.t.front() + drift.step_s) {
    const ModelParams model = plant_model_params(s);
    if (const auto* p = std::get_if<PiParams>(&model)) pi_.emplace(*p);
    else if (const auto* r = std::get_if<RatePiParams>(&model)) rate_.emplace(*r, sample_period_s(s));
    // (a backlash plant model is the setup's B here: evaluate_adaptive moves it there; a
    // PI does not drift, require_adaptive_loop)
  }

  /// The output at sample k (k = 0, 1, ... each once, in order) for the drive's position x.
  double step(std::size_t k, double x) {
    if (pi_ || rate_) {
      const HysteresisModel& m = pi_ ? static_cast<const HysteresisModel&>(*pi_) : *rate_;
      if (k == 0) state_ = m.start(x, s_.u_d.front());
      return m.step(state_, x);
    }
    if (drift_.kind != BacklashDrift::Kind::none && s_.t[k] >= next_drift_) {
      backlash_ = Backlash(drift_.at(s_.backlash, s_.t[k]), backlash_.output());
      while (next_drift_ <= s_.t[k]) next_drift_ += drift_.step_s;
    }
    return backlash_.step(x);
  }

 private:
  const EvaluationSetup& s_;
  BacklashDrift drift_;
  Backlash backlash_;
  double next_drift_;
  std::optional<PiModel> pi_;
  std::optional<RatePiModel> rate_;
  HysteresisState state_;
};

}  // namespace cablelash::adaptive_detail
