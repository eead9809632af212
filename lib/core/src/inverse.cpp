#include "cablelash/core/inverse.hpp"

#include <cmath>
#include <numbers>

#include "cablelash/core/format.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/second_order_filter.hpp"
#include "cablelash/core/series.hpp"

namespace cablelash {

InverseKind parse_inverse_kind(const std::string& name) {
  if (name == "none") return InverseKind::none;
  if (name == "exact") return InverseKind::exact;
  if (name == "zhou") return InverseKind::zhou;
  if (name == "smooth") return InverseKind::smooth;
  throw FieldError(Problem{"inverse", "\"" + name + "\"", "must be none, exact, zhou or smooth"});
}

std::string to_string(InverseKind kind) {
  switch (kind) {
    case InverseKind::none: return "none";
    case InverseKind::exact: return "exact";
    case InverseKind::zhou: return "zhou";
    case InverseKind::smooth: return "smooth";
  }
  return "?";
}

double smooth_fastest_pole(double zeta, double omega) noexcept {
  return zeta > 1.0 ? omega * (zeta + std::sqrt((zeta - 1.0) * (zeta + 1.0))) : omega;
}

CheckResult smooth_pole_problem(const InverseOptions& o, double rate_hz, const std::string& samples) {
  if (o.kind != InverseKind::smooth) return std::nullopt;
  const double nyquist = std::numbers::pi * rate_hz;  // [rad/s]
  const double limit = 100.0 * nyquist;                // [rad/s]
  const double fast_pole = smooth_fastest_pole(o.zeta, o.omega);
  if (fast_pole <= limit) return std::nullopt;
  const bool by_zeta = o.zeta > 1.0;
  return Problem{by_zeta ? "zeta" : "omega", message_number(by_zeta ? o.zeta : o.omega),
                 "with {1}, puts the filter's fastest pole omega (zeta + sqrt(zeta^2 - 1)) at " +
                     message_number(fast_pole) + " rad/s, above 100 x the Nyquist rate pi x " +
                     message_number(rate_hz) + " Hz of " + samples + " (" + message_number(limit) +
                     " rad/s): lower them",
                 {by_zeta ? "omega" : "zeta"}};
}

CheckResult InverseOptions::check() const {
  auto positive = [](const char* name, double x, const char* unit) -> CheckResult {
    if (!std::isfinite(x) || !(x > 0.0)) return number_problem(name, x, std::string("must be a finite number > 0") + unit);
    return std::nullopt;
  };
  if (kind == InverseKind::zhou)
    if (auto p = positive("k", k, "")) return p;
  if (kind == InverseKind::smooth) {
    if (auto p = positive("zeta", zeta, "")) return p;
    if (auto p = positive("omega", omega, " [rad/s]")) return p;
  }
  if (!std::isfinite(dead_band) || dead_band < 0.0)
    return number_problem("dead_band", dead_band, "must be a finite number >= 0");
  return std::nullopt;
}

void InverseOptions::validate() const { throw_if(check()); }

namespace {

/// Backward difference (forward at k = 0): the change that defines the direction.
double difference_at(const std::vector<double>& x, std::size_t k) {
  return k == 0 ? x[1] - x[0] : x[k] - x[k - 1];
}

double step_at(const std::vector<double>& t, std::size_t k) { return k == 0 ? t[1] - t[0] : t[k] - t[k - 1]; }

std::vector<std::int8_t> directions(const std::vector<double>& u_d, double dead_band) {
  std::vector<std::int8_t> dir(u_d.size());
  for (std::size_t k = 0; k < u_d.size(); ++k) {
    const double d = difference_at(u_d, k);
    dir[k] = d > dead_band ? std::int8_t{1} : (d < -dead_band ? std::int8_t{-1} : std::int8_t{0});
  }
  return dir;
}

/// u_s of eq. (5): c_r up, c_l down, held when still. Before any motion it takes the
/// offset of the first motion to come (so the command does not jump at the first move).
std::vector<double> offset_term(const BacklashParams& p, const std::vector<std::int8_t>& dir) {
  double held = 0.5 * (p.c_r + p.c_l);
  for (std::int8_t d : dir)
    if (d != 0) {
      held = d > 0 ? p.c_r : p.c_l;
      break;
    }
  std::vector<double> u_s(dir.size());
  for (std::size_t k = 0; k < dir.size(); ++k) {
    if (dir[k] > 0) held = p.c_r;
    if (dir[k] < 0) held = p.c_l;
    u_s[k] = held;
  }
  return u_s;
}

}  // namespace

InverseResult compute_inverse(const BacklashParams& params, const std::vector<double>& t,
                              const std::vector<double>& u_d, const InverseOptions& options) {
  params.validate("inverse parameters");
  options.validate();
  require_series("inverse", t, {{"desired output", u_d}});

  InverseResult r;
  const std::size_t n = u_d.size();
  r.direction = directions(u_d, options.dead_band);
  r.v.resize(n);
  for (std::size_t k = 0; k < n; ++k) r.v[k] = u_d[k] / params.m;

  switch (options.kind) {
    case InverseKind::none: {
      // The band's centre: without it "no compensation" would be the offset of a device
      // with a rest angle, not the backlash (a steady-state error of m (c_r - c_l) / 2).
      const double centre = 0.5 * (params.c_r + params.c_l);
      for (std::size_t k = 0; k < n; ++k) r.v[k] += centre;
      break;
    }
    case InverseKind::exact:
      r.u_s = offset_term(params, r.direction);
      for (std::size_t k = 0; k < n; ++k) r.v[k] += r.u_s[k];
      break;
    case InverseKind::zhou:
      r.chi_r.resize(n);
      for (std::size_t k = 0; k < n; ++k) {
        const double rate = difference_at(u_d, k) / step_at(t, k);
        // e^{kr} / (e^{kr} + e^{-kr}) written as (1 + tanh(kr)) / 2: no overflow for large kr.
        const double chi_r = 0.5 * (1.0 + std::tanh(options.k * rate));
        r.chi_r[k] = chi_r;
        r.v[k] += chi_r * params.c_r + (1.0 - chi_r) * params.c_l;
      }
      break;
    case InverseKind::smooth:
      r.u_s = offset_term(params, r.direction);
      r.u_s_filtered = filter_zero_order_hold(options.zeta, options.omega, t, r.u_s);
      for (std::size_t k = 0; k < n; ++k) r.v[k] += r.u_s_filtered[k];
      break;
  }
  return r;
}

}  // namespace cablelash
