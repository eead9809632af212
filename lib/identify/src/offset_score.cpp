#include "cablelash/identify/offset_score.hpp"

#include <algorithm>
#include <cmath>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/problem.hpp"

namespace cablelash {

OffsetMode OffsetMode::parse(const std::string& spec) {
  OffsetMode m;
  const std::string usage = "must be fixed, first:SECONDS, track or track:SECONDS";
  const std::size_t colon = spec.find(':');
  const std::string kind = spec.substr(0, colon);
  if (kind == "fixed" && colon == std::string::npos) return m;
  if (kind == "first") m.kind = Kind::first;
  else if (kind == "track") m.kind = Kind::track;
  else throw FieldError(Problem{"offset", "\"" + spec + "\"", usage});
  if (colon == std::string::npos) {
    if (m.kind == Kind::first) throw FieldError(Problem{"offset", "\"" + spec + "\"", "first:SECONDS needs the calibration's seconds"});
    return m;
  }
  const std::string s = spec.substr(colon + 1);
  std::size_t used = 0;
  double x = NAN;
  try {
    x = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (s.empty() || used != s.size() || !std::isfinite(x) || !(x > 0.0))
    throw FieldError(Problem{"offset", "\"" + spec + "\"", kind + ":SECONDS needs a finite number of seconds > 0"});
  m.seconds = x;
  m.seconds_given = true;
  return m;
}

std::string OffsetMode::describe() const {
  switch (kind) {
    case Kind::fixed: return "fixed";
    case Kind::first: return "first:" + message_number(seconds);
    default: return seconds_given ? "track:" + message_number(seconds) : "track";
  }
}

OffsetScore score_offset(const std::vector<double>& t, const std::vector<double>& y, const std::vector<double>& u,
                         const OffsetMode& mode, double input_frequency_hz) {
  const std::size_t n = t.size();
  if (y.size() != n || u.size() != n) throw DataError("offset score: time, model and measured output differ in length");
  if (n < 2) throw DataError("offset score: needs at least two samples");
  OffsetScore s;
  s.mode = mode.describe();
  std::vector<double> e(n, 0.0);  // y + o - u where scored
  std::size_t from = 0;
  if (mode.kind == OffsetMode::Kind::fixed) {
    for (std::size_t k = 0; k < n; ++k) e[k] = y[k] - u[k];
  } else {
    double w = mode.seconds;
    if (mode.kind == OffsetMode::Kind::track && !mode.seconds_given) {
      if (!(input_frequency_hz > 0.0) || !std::isfinite(input_frequency_hz))
        throw DataError("--offset track: the input has no dominant frequency (fewer than two cycles), so its "
                        "period is no window: give track:SECONDS");
      w = 1.0 / input_frequency_hz;
    }
    s.window_s = w;
    const double start = t.front() + w;
    from = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), start) - t.begin());
    if (from == 0) from = 1;  // at least one past sample
    if (from >= n)
      throw DataError("--offset " + s.mode + ": the window of " + message_number(w) + " s covers the whole log (" +
                      message_number(t.back() - t.front()) + " s): nothing is left to score");
    if (mode.kind == OffsetMode::Kind::first) {
      double sum = 0.0;
      for (std::size_t k = 0; k < from; ++k) sum += u[k] - y[k];
      const double o = sum / static_cast<double>(from);
      for (std::size_t k = from; k < n; ++k) e[k] = y[k] + o - u[k];
    } else {
      // A running sum over [t_k - w, t_k): past samples only (at least the last one, across a gap).
      double sum = 0.0;
      std::size_t lo = 0, hi = 0;  // the window is [lo, hi)
      for (std::size_t k = 0; k < n; ++k) {
        while (hi < k) sum += u[hi] - y[hi], ++hi;
        while (lo + 1 < hi && t[lo] < t[k] - w) sum -= u[lo] - y[lo], ++lo;
        if (k >= from) {
          // Re-summed where the window moved on: a running sum's rounding does not pile up.
          if (k % 4096 == 0) {
            sum = 0.0;
            for (std::size_t j = lo; j < hi; ++j) sum += u[j] - y[j];
          }
          e[k] = y[k] + sum / static_cast<double>(hi - lo) - u[k];
        }
      }
    }
  }
  s.scored_from_s = t[from];
  s.samples = n - from;
  double sum = 0.0, ss = 0.0;
  for (std::size_t k = from; k < n; ++k) {
    sum += e[k];
    ss += e[k] * e[k];
    s.max = std::max(s.max, std::abs(e[k]));
  }
  const double m = static_cast<double>(s.samples);
  s.rms = std::sqrt(ss / m);
  s.mean = sum / m;
  double sd = 0.0;
  for (std::size_t k = from; k < n; ++k) sd += (e[k] - s.mean) * (e[k] - s.mean);
  s.rms_about_mean = std::sqrt(sd / m);
  return s;
}

nlohmann::json offset_score_to_json(const OffsetScore& s, const std::string& output_unit) {
  return {{"mode", s.mode},
          {"window_s", s.window_s},
          {"scored_from_s", s.scored_from_s},
          {"samples", s.samples},
          {"rms", s.rms},
          {"mean", s.mean},
          {"rms_about_mean", s.rms_about_mean},
          {"max", s.max},
          {"unit", output_unit},
          {"note", "mean: the offset left; rms_about_mean: the shape"}};
}

}  // namespace cablelash
