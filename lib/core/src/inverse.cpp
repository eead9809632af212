#include "cablelash/core/inverse.hpp"

#include <cmath>
#include <numbers>

#include "cablelash/core/compensator.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/error.hpp"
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

/// The side of the band the series' first motion goes to (+1 up, -1 down, 0 never moves):
/// the batch's look-ahead, so the command does not jump at the first move. The direction
/// at k is the backward difference (the forward one at k = 0) beyond the dead band.
int first_motion(const std::vector<double>& u_d, double dead_band) {
  for (std::size_t k = 0; k < u_d.size(); ++k) {
    const double d = k == 0 ? u_d[1] - u_d[0] : u_d[k] - u_d[k - 1];
    if (d > dead_band) return 1;
    if (d < -dead_band) return -1;
  }
  return 0;
}

}  // namespace

CompensatorStart batch_start(const std::vector<double>& u_d, double dead_band) {
  return CompensatorStart{u_d[0], first_motion(u_d, dead_band), u_d[1] - u_d[0]};
}

InverseResult compute_inverse(const BacklashParams& params, const std::vector<double>& t,
                              const std::vector<double>& u_d, const InverseOptions& options) {
  params.validate("inverse parameters");
  options.validate();
  require_series("inverse", t, {{"desired output", u_d}});

  // The stepping compensator over the series (one implementation), started with what the
  // whole series tells: the first motion's side and the first forward difference; each
  // step's dt the backward one (the forward one at k = 0, zhou's rate there).
  Compensator c(params, options, 0.0);
  c.reset(batch_start(u_d, options.dead_band));
  InverseResult r;
  const std::size_t n = u_d.size();
  r.v.resize(n);
  r.direction.resize(n);
  const bool offset = options.kind == InverseKind::exact || options.kind == InverseKind::smooth;
  if (offset) r.u_s.resize(n);
  if (options.kind == InverseKind::smooth) r.u_s_filtered.resize(n);
  if (options.kind == InverseKind::zhou) r.chi_r.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    r.v[k] = c.step(u_d[k], k == 0 ? t[1] - t[0] : t[k] - t[k - 1]);
    r.direction[k] = static_cast<std::int8_t>(c.direction());
    if (offset) r.u_s[k] = c.offset();
    if (options.kind == InverseKind::smooth) r.u_s_filtered[k] = c.offset_filtered();
    if (options.kind == InverseKind::zhou) r.chi_r[k] = c.chi_r();
  }
  return r;
}

}  // namespace cablelash
