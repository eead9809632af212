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
    // A key given twice was the last one's, silently ("zeta=0.7,zeta=0.8").
    if (spec.find("," + key + "=", end) != std::string::npos)
      throw FieldError(Problem{"servo", "\"" + spec + "\"", "gives " + key + " twice"});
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

double servo_step_s(const ServoParams& s) {
  // 40 steps per 1/|fastest pole|: an overdamped servo's fast pole is wn (zeta + sqrt(zeta^2 - 1))
  // (zeta 100 at 1/(40 wn) steps made RK4 diverge, "the run diverged").
  const double wn = 2.0 * std::numbers::pi * s.bandwidth_hz;  // [rad/s]
  const double fastest = wn * (s.zeta > 1.0 ? s.zeta + std::sqrt(s.zeta * s.zeta - 1.0) : 1.0);  // [rad/s]
  return 1.0 / (40.0 * fastest);
}

void require_servo_work(const ServoParams& s, const std::vector<double>& t) {
  if (s.ideal || t.size() < 2) return;
  const std::size_t n = t.size();
  const double h_max = servo_step_s(s);
  // The work is bounded before it starts: sum_k ceil(dt_k / h_max) steps, from the
  // bandwidth, zeta and the commands' time gaps (1e6 Hz, or a gap of 1e12 s, hung).
  double total_steps = 0.0;
  std::size_t widest = 1;
  for (std::size_t k = 1; k < n; ++k) {
    total_steps += std::ceil((t[k] - t[k - 1]) / h_max);
    if (t[k] - t[k - 1] > t[widest] - t[widest - 1]) widest = k;
  }
  if (!(total_steps <= kMaxServoSteps))
    throw FieldError(Problem{"servo", "\"" + s.describe() + "\"",
                             "needs " + message_number(total_steps) + " integration steps of " + message_number(h_max) +
                                 " s (40 per time constant of its fastest pole) over the commands' " +
                                 message_number(t[n - 1] - t[0]) + " s (largest interval " +
                                 message_number(t[widest] - t[widest - 1]) + " s after t = " +
                                 message_number(t[widest - 1]) + " s), above the " + message_number(kMaxServoSteps) +
                                 " allowed: lower the bandwidth or zeta (a servo far faster than the samples is "
                                 "--servo ideal), or remove the time gap"});
}

ServoStepper::ServoStepper(const ServoParams& s, double command0)
    : s_(s), wn_(2.0 * std::numbers::pi * s.bandwidth_hz), rate_(s.rate_limit > 0.0 ? s.rate_limit : INFINITY),
      accel_(s.accel_limit > 0.0 ? s.accel_limit : INFINITY), h_max_(s.ideal ? 0.0 : servo_step_s(s)), x_(command0) {
  s.validate();
  if (s.ideal) throw FieldError(Problem{"servo", "\"ideal\"", "has no dynamics to step (its position is the command)"});
}

void ServoStepper::advance(double dt, double c) noexcept {
  // The acceleration with both limits: clamped, and none that drives |x'| past the rate.
  const auto acceleration = [this](double cmd, double pos, double vel) {
    double a = wn_ * wn_ * (cmd - pos) - 2.0 * s_.zeta * wn_ * vel;
    if (std::abs(a) > accel_) a = std::copysign(accel_, a), limited_ = true;
    if ((vel >= rate_ && a > 0.0) || (vel <= -rate_ && a < 0.0)) a = 0.0, limited_ = true;
    return a;
  };
  const auto steps = static_cast<std::size_t>(std::ceil(dt / h_max_));
  const double h = dt / static_cast<double>(steps);
  limited_ = false;
  double x = x_, xd = xd_;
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
    if (std::abs(xd) > rate_) xd = std::copysign(rate_, xd), limited_ = true;
  }
  x_ = x;
  xd_ = xd;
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
  require_servo_work(s, t);
  ServoStepper servo(s, command[0]);  // from rest at the first command
  run.position[0] = servo.position();
  for (std::size_t k = 1; k < n; ++k) {
    servo.advance(t[k] - t[k - 1], command[k - 1]);  // held over the interval
    run.position[k] = servo.position();
    run.rate[k] = servo.rate();
    run.saturated[k] = servo.saturated() ? 1 : 0;
  }
  return run;
}

}  // namespace cablelash
