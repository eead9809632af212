#include "cablelash/core/trajectory.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <set>
#include <type_traits>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/units.hpp"

namespace cablelash {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double chirp_phase(const ChirpTerm& c, double t) {  // [rad], without the initial phase
  if (t <= c.duration_s) return kTwoPi * (c.f0_hz * t + 0.5 * (c.f1_hz - c.f0_hz) * t * t / c.duration_s);
  const double at_end = kTwoPi * 0.5 * (c.f0_hz + c.f1_hz) * c.duration_s;
  return at_end + kTwoPi * c.f1_hz * (t - c.duration_s);
}

double chirp_frequency(const ChirpTerm& c, double t) {  // [Hz]
  return t <= c.duration_s ? c.f0_hz + (c.f1_hz - c.f0_hz) * t / c.duration_s : c.f1_hz;
}

double term_value(const TrajectoryTerm& term, double t) {
  if (const auto* s = std::get_if<SineTerm>(&term))
    return s->offset + s->amplitude * std::sin(kTwoPi * s->frequency_hz * t + s->phase_deg * kRadPerDeg);
  if (const auto* p = std::get_if<TrapezoidTerm>(&term)) {
    if (t <= p->start_s || t >= p->end_s) return 0.0;
    if (t < p->start_s + p->ramp_s) return p->amplitude * (t - p->start_s) / p->ramp_s;
    if (t > p->end_s - p->ramp_s) return p->amplitude * (p->end_s - t) / p->ramp_s;
    return p->amplitude;
  }
  const auto& c = std::get<ChirpTerm>(term);
  return c.amplitude * std::sin(chirp_phase(c, t) + c.phase_deg * kRadPerDeg);
}

double term_rate(const TrajectoryTerm& term, double t) {
  if (const auto* s = std::get_if<SineTerm>(&term))
    return s->amplitude * kTwoPi * s->frequency_hz *
           std::cos(kTwoPi * s->frequency_hz * t + s->phase_deg * kRadPerDeg);
  if (const auto* p = std::get_if<TrapezoidTerm>(&term)) {
    if (t <= p->start_s || t >= p->end_s) return 0.0;
    if (t < p->start_s + p->ramp_s) return p->amplitude / p->ramp_s;
    if (t > p->end_s - p->ramp_s) return -p->amplitude / p->ramp_s;
    return 0.0;
  }
  const auto& c = std::get<ChirpTerm>(term);
  return c.amplitude * kTwoPi * chirp_frequency(c, t) * std::cos(chirp_phase(c, t) + c.phase_deg * kRadPerDeg);
}

/// A problem with the spec: field "trajectory", so the caller can name its source.
[[noreturn]] void throw_spec_problem(const std::string& what) { throw FieldError(Problem{"trajectory", "", what}); }

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// Splits on '+' that starts a new term (followed by a letter), not on the '+' of "1e+3".
std::vector<std::string> split_terms(const std::string& spec) {
  std::vector<std::string> terms;
  std::string current;
  for (std::size_t i = 0; i < spec.size(); ++i) {
    if (spec[i] == '+') {
      std::size_t j = i + 1;
      while (j < spec.size() && (spec[j] == ' ' || spec[j] == '\t')) ++j;
      if (j < spec.size() && std::isalpha(static_cast<unsigned char>(spec[j]))) {
        terms.push_back(trim(current));
        current.clear();
        continue;
      }
    }
    current += spec[i];
  }
  terms.push_back(trim(current));
  return terms;
}

double parse_value(const std::string& text, const std::string& where) {
  const std::string s = trim(text);
  double x = 0.0;
  const char* b = s.data();
  const char* e = s.data() + s.size();
  if (!s.empty() && *b == '+') ++b;
  const auto res = std::from_chars(b, e, x);
  if (s.empty() || res.ec != std::errc() || res.ptr != e || !std::isfinite(x))
    throw_spec_problem(where + ": '" + s + "' is not a finite number");
  return x;
}

TrajectoryTerm parse_term(const std::string& text, std::size_t index) {
  const std::string label = "term " + std::to_string(index + 1);
  const auto colon = text.find(':');
  const std::string kind = trim(text.substr(0, colon));
  std::map<std::string, double> values;
  if (colon != std::string::npos) {
    std::string body = text.substr(colon + 1);
    std::size_t pos = 0;
    while (pos <= body.size()) {
      const auto comma = body.find(',', pos);
      const std::string item = trim(body.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos));
      pos = comma == std::string::npos ? body.size() + 1 : comma + 1;
      if (item.empty()) continue;
      const auto eq = item.find('=');
      if (eq == std::string::npos)
        throw_spec_problem(label + " (" + kind + "): '" + item + "' is not key=value");
      const std::string key = trim(item.substr(0, eq));
      if (values.count(key)) throw_spec_problem(label + " (" + kind + "): key '" + key + "' given twice");
      values[key] = parse_value(item.substr(eq + 1), label + " (" + kind + ") key '" + key + "'");
    }
  }
  auto take = [&](const std::set<std::string>& allowed, const std::set<std::string>& required) {
    for (const auto& [key, value] : values)
      if (!allowed.count(key)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        throw_spec_problem(label + " (" + kind + "): unknown key '" + key + "'; keys are: " + list);
      }
    for (const auto& r : required)
      if (!values.count(r)) throw_spec_problem(label + " (" + kind + "): key '" + r + "' is required");
  };
  auto get = [&](const char* key, double fallback) {
    const auto it = values.find(key);
    return it == values.end() ? fallback : it->second;
  };
  if (kind == "sine") {
    take({"amp", "freq", "phase", "offset"}, {"amp", "freq"});
    return SineTerm{get("amp", 0), get("freq", 0), get("phase", 0), get("offset", 0)};
  }
  if (kind == "trapezoid") {
    take({"amp", "start", "end", "ramp"}, {"amp", "start", "end"});
    return TrapezoidTerm{get("amp", 0), get("start", 0), get("end", 0), get("ramp", 1.0)};
  }
  if (kind == "chirp") {
    take({"amp", "f0", "f1", "duration", "phase"}, {"amp", "f0", "f1", "duration"});
    return ChirpTerm{get("amp", 0), get("f0", 0), get("f1", 0), get("duration", 0), get("phase", 0)};
  }
  throw_spec_problem(label + ": unknown kind '" + kind + "'; kinds are: sine, trapezoid, chirp");
}

}  // namespace

double Trajectory::value(double t_s) const {
  double sum = 0.0;
  for (const auto& term : terms) sum += term_value(term, t_s);
  return sum;
}

double Trajectory::rate(double t_s) const {
  double sum = 0.0;
  for (const auto& term : terms) sum += term_rate(term, t_s);
  return sum;
}

void Trajectory::validate() const {
  if (terms.empty()) throw_spec_problem("has no terms");
  for (std::size_t i = 0; i < terms.size(); ++i) {
    const std::string label = "term " + std::to_string(i + 1);
    auto fail = [&](const std::string& what) { throw_spec_problem(label + ": " + what); };
    if (const auto* s = std::get_if<SineTerm>(&terms[i])) {
      if (!(s->frequency_hz >= 0.0)) fail("freq: must be >= 0 [Hz], got " + message_number(s->frequency_hz));
    } else if (const auto* p = std::get_if<TrapezoidTerm>(&terms[i])) {
      if (!(p->ramp_s > 0.0)) fail("ramp: must be > 0 [s], got " + message_number(p->ramp_s));
      if (!(p->end_s - p->start_s >= 2.0 * p->ramp_s))
        fail("end - start must be >= 2 ramp (" + message_number(2.0 * p->ramp_s) + " s), got " +
             message_number(p->end_s - p->start_s) + " s");
    } else {
      const auto& c = std::get<ChirpTerm>(terms[i]);
      if (!(c.duration_s > 0.0)) fail("duration: must be > 0 [s], got " + message_number(c.duration_s));
      if (!(c.f0_hz >= 0.0)) fail("f0: must be >= 0 [Hz], got " + message_number(c.f0_hz));
      if (!(c.f1_hz >= 0.0)) fail("f1: must be >= 0 [Hz], got " + message_number(c.f1_hz));
    }
  }
}

Trajectory parse_trajectory(const std::string& spec) {
  if (trim(spec).empty()) throw_spec_problem("empty spec");
  Trajectory trajectory;
  const auto parts = split_terms(spec);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].empty()) throw_spec_problem("term " + std::to_string(i + 1) + ": empty");
    trajectory.terms.push_back(parse_term(parts[i], i));
  }
  trajectory.validate();
  return trajectory;
}

SampledTrajectory sample_trajectory(const Trajectory& trajectory, double rate_hz, double duration_s) {
  if (!std::isfinite(rate_hz) || !(rate_hz > 0.0))
    throw FieldError(number_problem("rate", rate_hz, "must be a finite number > 0 [Hz]"));
  if (!std::isfinite(duration_s) || !(duration_s > 0.0))
    throw FieldError(number_problem("duration", duration_s, "must be a finite number > 0 [s]"));
  const double count = std::floor(duration_s * rate_hz * (1.0 + 1e-12)) + 1.0;
  if (count > 1e9)
    throw FieldError(Problem{"duration", message_number(duration_s),
                             "times rate gives too many samples (" + message_number(count) + ")"});
  const auto n = static_cast<std::size_t>(count);
  SampledTrajectory s;
  s.t.resize(n);
  s.value.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    s.t[k] = static_cast<double>(k) / rate_hz;
    s.value[k] = trajectory.value(s.t[k]);
  }
  return s;
}

double highest_frequency_hz(const Trajectory& trajectory) {
  double f = 0.0;
  for (const TrajectoryTerm& term : trajectory.terms)
    std::visit(
        [&f](const auto& x) {
          using T = std::decay_t<decltype(x)>;
          if constexpr (std::is_same_v<T, SineTerm>) f = std::max(f, std::abs(x.frequency_hz));
          if constexpr (std::is_same_v<T, ChirpTerm>) f = std::max({f, std::abs(x.f0_hz), std::abs(x.f1_hz)});
        },
        term);
  return f;
}

}  // namespace cablelash
