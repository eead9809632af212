// Options of the Ceres-based methods: the robust loss spelling and each method's checks.
#include <charconv>
#include <cmath>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/identify/identify.hpp"

namespace cablelash {

RobustLoss RobustLoss::parse(const std::string& spec) {
  RobustLoss l;
  if (spec.empty() || spec == "none") return l;
  const auto colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (kind == "huber") l.kind = Kind::huber;
  else if (kind == "cauchy") l.kind = Kind::cauchy;
  else throw FieldError(Problem{"loss", "\"" + spec + "\"", "must be none, huber:DELTA or cauchy:DELTA"});
  if (colon == std::string::npos)
    throw FieldError(Problem{"loss", "\"" + spec + "\"", "needs the scale, e.g. " + kind + ":0.5 (in output units)"});
  const std::string num = spec.substr(colon + 1);
  const char* b = num.data();
  const char* e = b + num.size();
  auto r = std::from_chars(b, e, l.scale);
  if (r.ec != std::errc() || r.ptr != e)
    throw FieldError(Problem{"loss", "\"" + spec + "\"", "needs a number after the colon"});
  l.validate();
  return l;
}

std::string RobustLoss::describe() const {
  switch (kind) {
    case Kind::huber: return "huber:" + format_number(scale);
    case Kind::cauchy: return "cauchy:" + format_number(scale);
    case Kind::none: break;
  }
  return "none";
}

CheckResult RobustLoss::check() const {
  if (kind != Kind::none && !(std::isfinite(scale) && scale > 0.0))
    return number_problem("loss", scale, "scale must be > 0");
  return std::nullopt;
}

CheckResult BatchOptions::check() const {
  if (auto p = moving.check()) return p;
  if (auto p = loss.check()) return p;
  if (max_iterations < 1) return Problem{"max_iterations", std::to_string(max_iterations), "must be >= 1"};
  return std::nullopt;
}

CheckResult OutputErrorOptions::check() const {
  if (auto p = batch.check()) return p;
  if (max_iterations < 1) return Problem{"max_iterations", std::to_string(max_iterations), "must be >= 1"};
  return std::nullopt;
}

CheckResult WindowedOptions::check() const {
  if (auto p = batch.check()) return p;
  if (!(std::isfinite(window_s) && window_s > 0.0)) return number_problem("window_s", window_s, "must be > 0");
  if (!(std::isfinite(step_s) && step_s >= 0.0))
    return number_problem("step_s", step_s, "must be >= 0 (0 = window / 10)");
  return std::nullopt;
}

void RobustLoss::validate() const { throw_if(check()); }
void BatchOptions::validate() const { throw_if(check()); }
void OutputErrorOptions::validate() const { throw_if(check()); }
void WindowedOptions::validate() const { throw_if(check()); }

}  // namespace cablelash
