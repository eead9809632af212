#include "cablelash/core/backlash.hpp"

#include <algorithm>
#include <cmath>

#include "cablelash/core/format.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

CheckResult BacklashParams::check() const {
  for (const auto& [name, x] : {std::pair{"m", m}, std::pair{"c_r", c_r}, std::pair{"c_l", c_l}})
    if (!std::isfinite(x)) return number_problem(name, x, "must be finite");
  if (!(m > 0.0)) return number_problem("m", m, "must be > 0");
  // Beyond these 1/m or m * v leave the range where double precision means anything.
  if (m < 1e-12 || m > 1e12) return number_problem("m", m, "must be in [1e-12, 1e12]");
  if (!(c_l <= c_r)) return number_problem("c_l", c_l, "must be <= c_r (" + message_number(c_r) + ")");
  return std::nullopt;
}

void BacklashParams::validate(const std::string& where) const { throw_if(check(), where); }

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
