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

PiInverseResult compute_pi_inverse(const PiModel& model, const std::vector<double>& t, const std::vector<double>& u_d,
                                   const InverseOptions& options) {
  options.validate();
  if (t.size() != u_d.size() || t.size() < 2)
    throw DataError("the desired series needs at least 2 samples and one time per sample");
  for (std::size_t k = 1; k < t.size(); ++k)
    if (!(t[k] > t[k - 1])) throw DataError("time must increase strictly (sample " + std::to_string(k) + ")");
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
      const std::size_t first = inv.operators.front();
      double y = s0.memory[first];
      r.u_s.resize(r.v.size());
      for (std::size_t k = 0; k < r.v.size(); ++k) {
        y = std::min(std::max(y, r.v[k] - inv.play), r.v[k] + inv.play);
        r.u_s[k] = r.v[k] - y;
      }
      r.u_s_filtered = filter_zero_order_hold(options.zeta, options.omega, t, r.u_s);
      for (std::size_t k = 0; k < r.v.size(); ++k) r.v[k] = r.v[k] - r.u_s[k] + r.u_s_filtered[k];
      return r;
    }
    case InverseKind::zhou: break;
  }
  throw FieldError(Problem{"inverse", "\"zhou\"", "is a backlash inverse; a PI model takes none, exact or smooth"});
}

}  // namespace cablelash
