#include "cablelash/core/backlash.hpp"

#include <algorithm>
#include <cmath>

#include "cablelash/core/format.hpp"
#include "cablelash/core/error.hpp"

namespace cablelash {

void BacklashParams::validate(const std::string& where) const {
  const std::string at = where.empty() ? "" : where + ": ";
  auto finite = [&](const char* name, double x) {
    if (!std::isfinite(x)) throw DataError(at + name + ": must be finite, got " + message_number(x));
  };
  finite("m", m);
  finite("c_r", c_r);
  finite("c_l", c_l);
  if (!(m > 0.0)) throw DataError(at + "m: must be > 0, got " + format_number(m));
  if (!(c_l <= c_r))
    throw DataError(at + "c_l: must be <= c_r (" + format_number(c_r) + "), got " + format_number(c_l));
}

Backlash::Backlash(const BacklashParams& params, double initial_output) : p_(params), u_(initial_output) {}

double Backlash::step(double v) noexcept {
  const double lower = p_.m * (v - p_.c_r);  // the output is pushed up by the right side
  const double upper = p_.m * (v - p_.c_l);  // and down by the left side
  u_ = std::clamp(u_, lower, upper);
  return u_;
}

std::vector<double> apply_backlash(const BacklashParams& params, const std::vector<double>& v,
                                   double initial_output) {
  Backlash b(params, initial_output);
  std::vector<double> u(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) u[k] = b.step(v[k]);
  return u;
}

}  // namespace cablelash
