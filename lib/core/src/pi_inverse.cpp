#include "cablelash/core/pi_inverse.hpp"

#include <algorithm>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/second_order_filter.hpp"
#include "cablelash/core/series.hpp"

namespace cablelash {

HysteresisState pi_inverse_start(const PiModel& model, double u_d0) {
  return model.start((u_d0 - model.params().offset) / model.slope(), u_d0);
}

namespace {
void require_desired_series(const std::vector<double>& t, const std::vector<double>& u_d) {
  if (t.size() != u_d.size() || t.size() < 2)
    throw DataError("the desired series needs at least 2 samples and one time per sample");
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1])) throw DataError("time must increase strictly (sample " + std::to_string(k) + ")");
}

/// v - u_s + F(s) u_s for the offset u_s = v - y of a play y of threshold play_k (per
/// sample) under the command v: the smooth inverse's decomposition.
void smooth_first_play(PiInverseResult& r, double y0, const std::vector<double>& play, const std::vector<double>& t,
                       const InverseOptions& options) {
  double y = y0;
  r.u_s.resize(r.v.size());
  for (std::size_t k = 0; k < r.v.size(); ++k) {
    y = std::min(std::max(y, r.v[k] - play[k]), r.v[k] + play[k]);
    r.u_s[k] = r.v[k] - y;
  }
  r.u_s_filtered = filter_zero_order_hold(options.zeta, options.omega, t, r.u_s);
  for (std::size_t k = 0; k < r.v.size(); ++k) r.v[k] = r.v[k] - r.u_s[k] + r.u_s_filtered[k];
}

[[noreturn]] void refuse_zhou() {
  throw FieldError(Problem{"inverse", "\"zhou\"", "is a backlash inverse; a PI model takes none, exact or smooth"});
}
}  // namespace

HysteresisState pi_inverse_start(const RatePiModel& model, double u_d0) {
  return model.start((u_d0 - model.params().pi.offset) / model.slope(), u_d0);
}

PiInverseResult compute_pi_inverse(const RatePiModel& model, const std::vector<double>& t,
                                   const std::vector<double>& u_d, const InverseOptions& options) {
  options.validate();
  require_desired_series(t, u_d);
  PiInverseResult r;
  if (options.kind == InverseKind::zhou) refuse_zhou();
  if (options.kind == InverseKind::none) {
    r.v.resize(u_d.size());
    for (std::size_t k = 0; k < u_d.size(); ++k) r.v[k] = (u_d[k] - model.params().pi.offset) / model.slope();
    return r;
  }
  HysteresisState s = pi_inverse_start(model, u_d.front());
  const HysteresisState s0 = s;
  r.v = model.inverse(u_d, s);
  if (options.kind == InverseKind::exact) return r;
  // smooth: the first play of positive weight (the classical inverse operator's) at its
  // thresholds along the exact command.
  const PiModel classical(model.params().pi);
  const auto& inv = classical.inverse_operator();
  if (inv.play == 0.0) return r;  // a linear term: no jumps to smooth
  std::vector<double> play(r.v.size());
  HysteresisState replay = s0;
  for (std::size_t k = 0; k < r.v.size(); ++k) {
    play[k] = model.threshold_factor(replay) * inv.play;
    (void)model.step(replay, r.v[k]);
  }
  smooth_first_play(r, s0.memory[inv.operators.front()], play, t, options);
  return r;
}

PiInverseResult compute_pi_inverse(const PiModel& model, const std::vector<double>& t, const std::vector<double>& u_d,
                                   const InverseOptions& options) {
  options.validate();
  require_desired_series(t, u_d);
  PiInverseResult r;
  switch (options.kind) {
    case InverseKind::none:
      r.v.resize(u_d.size());
      for (std::size_t k = 0; k < u_d.size(); ++k) r.v[k] = (u_d[k] - model.params().offset) / model.slope();
      return r;
    case InverseKind::exact: {
      HysteresisState s = pi_inverse_start(model, u_d.front());
      r.v = model.inverse(u_d, s);
      return r;
    }
    case InverseKind::smooth: {
      HysteresisState s = pi_inverse_start(model, u_d.front());
      const HysteresisState s0 = s;
      r.v = model.inverse(u_d, s);
      const auto& inv = model.inverse_operator();
      if (inv.play == 0.0) return r;  // no jumps to smooth
      smooth_first_play(r, s0.memory[inv.operators.front()], std::vector<double>(r.v.size(), inv.play), t, options);
      return r;
    }
    case InverseKind::zhou: break;
  }
  refuse_zhou();
}

}  // namespace cablelash
