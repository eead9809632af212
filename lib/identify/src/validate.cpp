#include "cablelash/identify/validate.hpp"

#include <algorithm>
#include <cmath>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/backlash_model.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/identify/identify.hpp"

namespace cablelash {

namespace {

/// The q-quantile (0..1) of x by the nearest rank.
double quantile(std::vector<double> x, double q) {
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(x.size() - 1) + 0.5));
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
  return x[k];
}

}  // namespace

InputCycles input_cycles(const std::vector<double>& t, const std::vector<double>& v) {
  InputCycles c;
  if (v.empty() || t.size() != v.size()) return c;
  // 1..99 %: a spike or a resting start does not set the range.
  const double lo = quantile(v, 0.01), hi = quantile(v, 0.99);
  c.centre = 0.5 * (lo + hi);
  c.amplitude = 0.5 * (hi - lo);
  if (!(c.amplitude > 0.0)) return c;
  // Turning points confirmed by a reversal of 5 % of the range: noise is not a cycle, and a
  // decaying sine around a drifting centre (the catheter's) still counts every cycle.
  const double h = 0.1 * c.amplitude;
  bool seeking_max = true;
  double extreme = v[0], at = t[0];
  for (std::size_t k = 1; k < v.size(); ++k) {
    if (seeking_max) {
      if (v[k] > extreme) extreme = v[k], at = t[k];
      else if (v[k] < extreme - h) seeking_max = false, extreme = v[k], at = t[k];
    } else {
      if (v[k] < extreme) extreme = v[k], at = t[k];
      else if (v[k] > extreme + h) {
        c.minima_s.push_back(at);
        seeking_max = true, extreme = v[k], at = t[k];
      }
    }
  }
  if (c.minima_s.size() >= 2)
    c.frequency_hz = static_cast<double>(c.minima_s.size() - 1) / (c.minima_s.back() - c.minima_s.front());
  return c;
}

std::vector<double> simulate_params(const ParamsFile& params, const std::vector<double>& v, double u0) {
  return BacklashModel(params.params).apply_from(v, u0);
}

ValidationScore score_params(const ParamsFile& params, const std::vector<double>& t, const std::vector<double>& v,
                             const std::vector<double>& u) {
  return score_model(BacklashModel(params.params), t, v, u);
}

ValidationScore score_model(const HysteresisModel& model, const std::vector<double>& t, const std::vector<double>& v,
                            const std::vector<double>& u) {
  if (t.size() != v.size() || v.size() != u.size())
    throw DataError("validate: time, input and output differ in length");
  if (v.size() < 2) throw DataError("validate: needs at least two samples, got " + std::to_string(v.size()));
  ValidationScore s;
  s.samples = v.size();
  s.duration_s = t.back() - t.front();
  s.initial_output = u.front();
  const std::vector<double> y = model.apply_from(v, u.front());
  s.input = input_cycles(t, v);
  // Cycle k runs from minimum k-1 (the log's start for k = 0) to minimum k.
  const std::vector<double>& x = s.input.minima_s;
  std::size_t next = 0;  // the next minimum to pass
  double sum = 0.0, csum = 0.0;
  CycleScore cur;
  cur.t_start = t.front();
  auto close = [&](std::size_t last) {
    cur.t_end = t[last];
    cur.rms = std::sqrt(csum / static_cast<double>(cur.samples));
    s.cycles.push_back(cur);
  };
  for (std::size_t k = 0; k < v.size(); ++k) {
    if (next < x.size() && t[k] >= x[next]) {
      if (cur.samples > 0) close(k - 1);
      cur = CycleScore{};
      cur.index = s.cycles.size();
      cur.t_start = t[k];
      cur.whole = next + 1 < x.size();  // ends at the following minimum
      csum = 0.0;
      ++next;
    }
    const double e = y[k] - u[k];
    sum += e * e;
    csum += e * e;
    s.max = std::max(s.max, std::abs(e));
    cur.max = std::max(cur.max, std::abs(e));
    ++cur.samples;
  }
  if (cur.samples > 0) close(v.size() - 1);
  s.rms = std::sqrt(sum / static_cast<double>(v.size()));
  s.rms_linear = evaluate_fit(v, u, {}, BacklashParams{}).rms_linear;  // the line does not depend on B
  return s;
}

nlohmann::json score_to_json(const ValidationScore& s, const std::string& input_unit, const std::string& output_unit) {
  nlohmann::json cycles = nlohmann::json::array();
  for (const CycleScore& c : s.cycles)
    cycles.push_back({{"cycle", c.index},  {"t_start_s", c.t_start}, {"t_end_s", c.t_end}, {"samples", c.samples},
                      {"rms", c.rms},      {"max", c.max},           {"whole", c.whole}});
  return {{"samples", s.samples},
          {"duration_s", s.duration_s},
          {"initial_output", s.initial_output},
          {"rms", s.rms},
          {"max", s.max},
          {"rms_linear", s.rms_linear},
          {"unit", output_unit},
          {"input", {{"dominant_frequency_hz", s.input.frequency_hz},
                     {"amplitude", s.input.amplitude},
                     {"centre", s.input.centre},
                     {"unit", input_unit}}},
          {"cycles", cycles}};
}

std::string csv_field(const std::string& text) {
  const bool quote = text.find_first_of(",\"\n\r") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quote) return text;
  std::string out = "\"";
  for (const char ch : text) {
    if (ch == '"') out += '"';
    out += ch;
  }
  return out + "\"";
}

}  // namespace cablelash
