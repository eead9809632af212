// The closed loop's offset observer (see offset_observer.hpp).
#include "cablelash/eval/offset_observer.hpp"

#include <cmath>
#include <numbers>
#include <optional>
#include <set>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/eval/evaluation.hpp"

namespace cablelash {

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;  // [deg/rad] as evaluation.cpp's
constexpr double kRad = 1.0 / kDeg;                // [rad/deg] as the plants' scaling, to the bit
constexpr const char* kFlag = "--offset-observer";
}  // namespace

OffsetObserver OffsetObserver::parse(const std::string& spec) {
  const std::string what = std::string(kFlag) + " " + quote_for_message(spec, 200) + ": ";
  std::set<std::string> seen;
  std::optional<double> tau;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = spec.find(',', start);
    const std::string item = spec.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError(what + "expected tau=SECONDS, got the item \"" + item + "\"");
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    if (key != "tau") throw UsageError(what + "unknown key \"" + key + "\" (the key is tau=SECONDS)");
    if (!seen.insert(key).second) throw UsageError(what + "the key " + key + " is given twice");
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (value.empty() || used != value.size())
      throw UsageError(what + "tau: expected a number of seconds, got \"" + value + "\"");
    if (!(std::isfinite(x) && x > 0.0))
      throw UsageError(what + "tau: must be a finite number of seconds > 0, got " + value);
    tau = x;
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (!tau) throw UsageError(what + "give tau=SECONDS");
  return OffsetObserver{*tau};
}

std::string OffsetObserver::describe() const { return "tau=" + message_number(tau_s); }

void OffsetObserver::validate() const {
  if (!(std::isfinite(tau_s) && tau_s > 0.0))
    throw DataError("offset_observer.tau_s: must be a finite number > 0, got " + message_number(tau_s));
}

ObservedCommand observed_command(const EvaluationSetup& s, const InverseOptions& inverse) {
  const OffsetObserver& observer = s.offset_observer.value();
  const std::size_t n = s.t.size();
  EvaluationSetup plain = s;  // the plant's runs: its desired output is the metrics'
  plain.offset_observer.reset();
  EvaluationSetup shaped = plain;  // the inverse's: its desired output is u_d − d̂
  const ModelParams model = inverse_model_params(s);
  const double dt = sample_period_s(s);
  ObservedCommand out;
  out.estimate.assign(n, 0.0);
  double d = 0.0;  // [output unit] the filter's state after the samples before `a`
  for (std::size_t a = 0; a < n;) {
    std::size_t b = a + 1;  // the update interval [a, b): at least one sample
    while (b < n && s.t[b] < s.t[a] + observer.update_interval_s()) ++b;
    for (std::size_t k = a; k < n; ++k) {
      shaped.u_d[k] = s.u_d[k] - d;
      out.estimate[k] = d;
    }
    out.v_deg = inverse_command(shaped, inverse);  // final up to b − 1 (causal)
    if (b == n) break;
    const EvaluationReport run = evaluate_motor_command(plain, out.v_deg);
    // The model over the drive's measured position, scaled as the model plant scales its
    // output (rad, then deg): on the inverse's own model the residual is 0 to the bit.
    const std::vector<double> m = model_output(model, run.motor, s.u_d.front(), dt);
    for (std::size_t k = a; k < b; ++k) {
      const double e = run.u[k] - (m[k] * kRad) * kDeg;
      d += -std::expm1(-(s.t[k + 1] - s.t[k]) / observer.tau_s) * (e - d);
    }
    if (!std::isfinite(d))
      throw SolverError("--offset-observer: the estimate is not finite at t = " + message_number(s.t[b]) + " s");
    a = b;
  }
  return out;
}

}  // namespace cablelash
