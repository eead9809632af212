#include "cablelash/eval/servo.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

namespace {

double parse_value(const std::string& spec, const std::string& key, const std::string& text) {
  double x = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, x);
  if (r.ec != std::errc() || r.ptr != e || !std::isfinite(x))
    throw FieldError(Problem{"servo", "\"" + spec + "\"", key + " needs a finite number, got \"" + text + "\""});
  return x;
}

}  // namespace

ServoParams ServoParams::parse(const std::string& spec) {
  ServoParams s;
  if (spec == "ideal") {
    s.ideal = true;
    return s;
  }
  bool has_bandwidth = false;
  std::size_t begin = 0;
  while (begin <= spec.size()) {
    const std::size_t end = std::min(spec.find(',', begin), spec.size());
    const std::string part = spec.substr(begin, end - begin);
    const std::size_t eq = part.find('=');
    if (eq == std::string::npos)
      throw FieldError(Problem{"servo", "\"" + spec + "\"",
                               "must be ideal or bandwidth=HZ[,zeta=Z,rate=R,accel=A], got the part \"" + part + "\""});
    const std::string key = part.substr(0, eq), value = part.substr(eq + 1);
    const double x = parse_value(spec, key, value);
    if (key == "bandwidth") s.bandwidth_hz = x, has_bandwidth = true;
    else if (key == "zeta") s.zeta = x;
    else if (key == "rate") s.rate_limit = x;
    else if (key == "accel") s.accel_limit = x;
    else
      throw FieldError(Problem{"servo", "\"" + spec + "\"", "knows bandwidth, zeta, rate, accel, not \"" + key + "\""});
    begin = end + 1;
  }
  if (!has_bandwidth)
    throw FieldError(Problem{"servo", "\"" + spec + "\"", "needs bandwidth=HZ (or is ideal)"});
  s.validate();
  return s;
}

std::string ServoParams::describe() const {
  if (ideal) return "ideal";
  std::string o = "bandwidth=" + format_number(bandwidth_hz) + ",zeta=" + format_number(zeta);
  if (rate_limit > 0.0) o += ",rate=" + format_number(rate_limit);
  if (accel_limit > 0.0) o += ",accel=" + format_number(accel_limit);
  return o;
}

void ServoParams::validate() const {
  if (ideal) return;
  if (!(std::isfinite(bandwidth_hz) && bandwidth_hz > 0.0))
    throw FieldError(number_problem("servo", bandwidth_hz, "bandwidth must be > 0 [Hz]"));
  if (!(std::isfinite(zeta) && zeta > 0.0)) throw FieldError(number_problem("servo", zeta, "zeta must be > 0"));
  if (!(std::isfinite(rate_limit) && rate_limit >= 0.0))
    throw FieldError(number_problem("servo", rate_limit, "rate must be >= 0 (0: none) [input unit/s]"));
  if (!(std::isfinite(accel_limit) && accel_limit >= 0.0))
    throw FieldError(number_problem("servo", accel_limit, "accel must be >= 0 (0: none) [input unit/s^2]"));
}

ServoRun simulate_servo(const ServoParams& s, const std::vector<double>& t, const std::vector<double>& command) {
  s.validate();
  if (t.size() != command.size()) throw DataError("servo: time and command differ in length");
  ServoRun run;
  const std::size_t n = t.size();
  run.position.resize(n);
  run.rate.assign(n, 0.0);
  run.saturated.assign(n, 0);
  if (n == 0) return run;
  if (s.ideal) {
    run.position = command;
    for (std::size_t k = 1; k < n; ++k) run.rate[k] = (command[k] - command[k - 1]) / (t[k] - t[k - 1]);
    return run;
  }
  const double wn = 2.0 * std::numbers::pi * s.bandwidth_hz;  // [rad/s]
  const double rate = s.rate_limit > 0.0 ? s.rate_limit : INFINITY;
  const double accel = s.accel_limit > 0.0 ? s.accel_limit : INFINITY;
  double x = command[0], xd = 0.0;  // from rest at the first command
  bool limited = false;
  // The acceleration with both limits: clamped, and none that drives |x'| past the rate.
  const auto acceleration = [&](double c, double pos, double vel) {
    double a = wn * wn * (c - pos) - 2.0 * s.zeta * wn * vel;
    if (std::abs(a) > accel) a = std::copysign(accel, a), limited = true;
    if ((vel >= rate && a > 0.0) || (vel <= -rate && a < 0.0)) a = 0.0, limited = true;
    return a;
  };
  run.position[0] = x;
  const double h_max = 1.0 / (40.0 * wn);  // [s]
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = t[k] - t[k - 1];
    const double c = command[k - 1];  // held over the interval
    const auto steps = static_cast<std::size_t>(std::ceil(dt / h_max));
    const double h = dt / static_cast<double>(steps);
    limited = false;
    for (std::size_t j = 0; j < steps; ++j) {
      const double a1 = acceleration(c, x, xd);
      const double v2 = xd + 0.5 * h * a1;
      const double a2 = acceleration(c, x + 0.5 * h * xd, v2);
      const double v3 = xd + 0.5 * h * a2;
      const double a3 = acceleration(c, x + 0.5 * h * v2, v3);
      const double v4 = xd + h * a3;
      const double a4 = acceleration(c, x + h * v3, v4);
      x += h / 6.0 * (xd + 2.0 * v2 + 2.0 * v3 + v4);
      xd += h / 6.0 * (a1 + 2.0 * a2 + 2.0 * a3 + a4);
      if (std::abs(xd) > rate) xd = std::copysign(rate, xd), limited = true;
    }
    run.position[k] = x;
    run.rate[k] = xd;
    run.saturated[k] = limited ? 1 : 0;
  }
  return run;
}

}  // namespace cablelash
