#include "cablelash/core/second_order_filter.hpp"

#include <cmath>
#include <string>

#include <unsupported/Eigen/MatrixFunctions>

#include "cablelash/core/format.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/series.hpp"

namespace cablelash {

SecondOrderFilter::SecondOrderFilter(double zeta, double omega, double initial_output)
    : zeta_(zeta), omega_(omega), state_(initial_output, 0.0) {
  if (!std::isfinite(zeta) || !(zeta > 0.0))
    throw FieldError(number_problem("zeta", zeta, "must be a finite number > 0"));
  if (!std::isfinite(omega) || !(omega > 0.0))
    throw FieldError(number_problem("omega", omega, "must be a finite number > 0 [rad/s]"));
  if (!std::isfinite(initial_output)) throw DataError("filter initial output is not finite");
}

void SecondOrderFilter::discretize(double dt_s) noexcept {
  if (cached_dt_ > 0.0 && std::abs(dt_s - cached_dt_) <= 1e-9 * cached_dt_) return;
  Eigen::Matrix2d a;
  a << 0.0, 1.0, -omega_ * omega_, -2.0 * zeta_ * omega_;
  phi_ = (a * dt_s).exp();
  cached_dt_ = dt_s;
}

double SecondOrderFilter::advance(double dt_s, double input) {
  if (!(dt_s > 0.0) || !std::isfinite(dt_s))
    throw DataError("filter step must be > 0 and finite, got " + message_number(dt_s) + " s");
  return advance_unchecked(dt_s, input);
}

double SecondOrderFilter::advance_unchecked(double dt_s, double input) noexcept {
  discretize(dt_s);
  const Eigen::Vector2d equilibrium(input, 0.0);
  state_ = equilibrium + phi_ * (state_ - equilibrium);
  return state_(0);
}

std::vector<double> filter_zero_order_hold(double zeta, double omega, const std::vector<double>& t,
                                           const std::vector<double>& u) {
  std::vector<double> y(u.size());
  require_series("filter", t, {{"input", u}}, {.min_samples = 0, .finite = false});
  if (u.empty()) return y;
  SecondOrderFilter f(zeta, omega, u[0]);
  y[0] = f.output();
  for (std::size_t k = 1; k < u.size(); ++k) {
    y[k] = f.advance(t[k] - t[k - 1], u[k - 1]);
  }
  return y;
}

}  // namespace cablelash
