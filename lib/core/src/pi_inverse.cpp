#include "cablelash/core/pi_inverse.hpp"

#include <algorithm>

#include "cablelash/core/compensator.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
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

/// The Compensator over the series (one implementation): the start pi_inverse_start(u_d[0])
/// (the compensator's reset), each step's dt the backward difference (forward at k = 0).
PiInverseResult run(Compensator& c, const std::vector<double>& t, const std::vector<double>& u_d) {
  c.reset(u_d.front());
  PiInverseResult r;
  const std::size_t n = u_d.size();
  r.v.resize(n);
  const bool parts = c.options().kind == InverseKind::smooth && c.filters_offset();
  if (parts) {
    r.u_s.resize(n);
    r.u_s_filtered.resize(n);
  }
  for (std::size_t k = 0; k < n; ++k) {
    r.v[k] = c.step(u_d[k], k == 0 ? t[1] - t[0] : t[k] - t[k - 1]);
    if (parts) {
      r.u_s[k] = c.offset();
      r.u_s_filtered[k] = c.offset_filtered();
    }
  }
  return r;
}

[[noreturn]] void refuse_zhou() {
  throw FieldError(Problem{"inverse", "\"zhou\"", "is a backlash inverse; a PI model takes none, exact or smooth"});
}
}  // namespace

HysteresisState pi_inverse_start(const RatePiModel& model, double u_d0) {
  return model.start((u_d0 - model.params().pi.offset) / model.slope(), u_d0);
}

PiInverseResult compute_pi_inverse(const RatePiModel& model, const std::vector<double>& t,
                                   const std::vector<double>& u_d, const InverseOptions& options,
                                   RateSource rate_from) {
  options.validate();
  require_desired_series(t, u_d);
  if (options.kind == InverseKind::zhou) refuse_zhou();
  Compensator c(model.params(), options, 0.0, rate_from, model.sample_period_s());
  return run(c, t, u_d);
}

PiInverseResult compute_pi_inverse(const PiModel& model, const std::vector<double>& t, const std::vector<double>& u_d,
                                   const InverseOptions& options) {
  options.validate();
  require_desired_series(t, u_d);
  if (options.kind == InverseKind::zhou) refuse_zhou();
  Compensator c(model.params(), options, 0.0);
  return run(c, t, u_d);
}

}  // namespace cablelash
