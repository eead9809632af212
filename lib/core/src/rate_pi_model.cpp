#include "cablelash/core/rate_pi_model.hpp"

#include <algorithm>
#include <cmath>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

CheckResult RatePiParams::check() const {
  if (auto p = pi.check()) return p;
  if (!std::isfinite(rate_gain)) return number_problem("rate_gain", rate_gain, "must be finite");
  if (!(rate_gain >= 0.0)) return number_problem("rate_gain", rate_gain, "must be >= 0");
  // Beyond it the thresholds' factor 1 + beta rho / s overflows at any rate.
  if (rate_gain > 1e12) return number_problem("rate_gain", rate_gain, "must be <= 1e12");
  if (!std::isfinite(rate_scale)) return number_problem("rate_scale", rate_scale, "must be finite");
  if (!(rate_scale > 0.0)) return number_problem("rate_scale", rate_scale, "must be > 0");
  if (!std::isfinite(rate_window_s)) return number_problem("rate_window_s", rate_window_s, "must be finite");
  if (!(rate_window_s > 0.0)) return number_problem("rate_window_s", rate_window_s, "must be > 0");
  return std::nullopt;
}

void RatePiParams::validate(const std::string& where) const { throw_if(check(), where); }

RateSource parse_rate_source(const std::string& name) {
  if (name == "command") return RateSource::command;
  if (name == "desired") return RateSource::desired;
  throw FieldError(Problem{"rate_from", "\"" + name + "\"", "expected desired or command"});
}

std::string to_string(RateSource source) { return source == RateSource::command ? "command" : "desired"; }

std::size_t rate_window_samples(double window_s, double sample_period_s) {
  const double w = std::round(window_s / sample_period_s);
  return w >= 1.0 ? static_cast<std::size_t>(std::min(w, static_cast<double>(kMaxRateWindowSamples))) : 1;
}

CheckResult check_rate_window(double window_s, double sample_period_s) {
  if (!std::isfinite(sample_period_s) || !(sample_period_s > 0.0))
    return number_problem("sample_period_s", sample_period_s, "must be finite and > 0");
  const double w = std::round(window_s / sample_period_s);
  // Below half a sample the window would round to none (it used to be taken as one
  // sample, silently); beyond the cap the window's memory (8 B a sample per state) is
  // more than any log this reads holds.
  if (!(w >= 1.0))
    return number_problem("rate_window_s", window_s,
                          "is below half the sample period (" + message_number(sample_period_s) +
                              " s): the rate's window needs at least one sample");
  if (w > static_cast<double>(kMaxRateWindowSamples))
    return number_problem("rate_window_s", window_s,
                          "is " + message_number(w) + " samples of " + message_number(sample_period_s) +
                              " s, above the " + std::to_string(kMaxRateWindowSamples) + " the rate's window may hold");
  return std::nullopt;
}

double rate_sample_period_s(std::span<const double> t, std::string_view what) {
  const std::string where(what);
  if (t.size() < 2) throw DataError(where + ": a rate-dependent PI needs at least two samples to know the sample period");
  const double mean = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
  std::vector<double> d(t.size() - 1);
  std::size_t widest = 0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    d[k] = t[k + 1] - t[k];
    if (d[k] > d[widest]) widest = k;
  }
  const double gap = d[widest], gap_at = t[widest];
  std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(d.size() / 2), d.end());
  const double median = d[d.size() / 2];
  // The catheter logs' mean interval is within 3 % of their median (largest gap 9x).
  if (!(mean <= 2.0 * median))
    throw DataError(where + ": the samples are not uniform: their mean interval " + message_number(mean) +
                    " s is over twice the median " + message_number(median) + " s (a gap of " + message_number(gap) +
                    " s after t = " + message_number(gap_at) +
                    " s); a rate-dependent PI's window is a number of samples of one period: split the log at the gap");
  return mean;
}

double rate_period_over(const RatePiParams& p, std::span<const double> t, std::string_view what) {
  const double dt = rate_sample_period_s(t, what);
  const double span = t.back() - t.front();
  if (!(p.rate_window_s <= span))
    throw DataError(std::string(what) + ": rate_window_s " + message_number(p.rate_window_s) +
                    " s is longer than the samples' span (" + message_number(span) +
                    " s): the rate would never be measured over it");
  if (auto problem = check_rate_window(p.rate_window_s, dt)) throw DataError(std::string(what) + ": " + problem->message());
  return dt;
}

namespace {
const RatePiParams& validated(const RatePiParams& p, double dt) {
  p.validate();
  throw_if(check_rate_window(p.rate_window_s, dt));
  return p;
}
}  // namespace

RatePiModel::RatePiModel(RatePiParams params, double sample_period_s)
    : p_(validated(params, sample_period_s)),
      classical_(p_.pi),
      dt_(sample_period_s),
      window_(rate_window_samples(p_.rate_window_s, sample_period_s)) {}

HysteresisState RatePiModel::start(double v0, double u0) const {
  HysteresisState s;
  s.memory.resize(memory_size());
  start_into(s, v0, u0);
  return s;
}

void RatePiModel::start_into(HysteresisState& state, double v0, double u0) const noexcept {
  classical_.start_into(state, v0, u0);
  std::fill(state.memory.begin() + static_cast<std::ptrdiff_t>(p_.pi.thresholds.size()), state.memory.end() - 1, v0);
  state.memory.back() = 0.0;  // the ring's oldest slot
}

double RatePiModel::desired_rate_gain() const noexcept {
  return p_.rate_gain / (static_cast<double>(window_) * dt_ * slope() * p_.rate_scale);
}

// The window is a ring (memory[h .. h + W], its oldest at memory.back()): one sample's
// work is O(1) whatever W (a shift of the W + 1 inputs made a 1e7-sample window hang).
double RatePiModel::threshold_factor(const HysteresisState& state) const {
  const std::size_t h = p_.pi.thresholds.size();
  const auto oldest = static_cast<std::size_t>(state.memory.back());
  const std::size_t last = oldest == 0 ? window_ : oldest - 1;
  const double rate =
      std::abs(state.memory[h + last] - state.memory[h + oldest]) / (static_cast<double>(window_) * dt_);
  return 1.0 + p_.rate_gain * rate / p_.rate_scale;
}

void RatePiModel::push_input(HysteresisState& state, double v) const {
  const std::size_t h = p_.pi.thresholds.size();
  auto oldest = static_cast<std::size_t>(state.memory.back());
  state.memory[h + oldest] = v;  // the oldest input leaves, v is the last
  oldest = oldest == window_ ? 0 : oldest + 1;
  state.memory.back() = static_cast<double>(oldest);
  state.v = v;
}

double RatePiModel::step(HysteresisState& state, double v) const {
  const double f = threshold_factor(state);
  const std::vector<double>& r = p_.pi.thresholds;
  double u = p_.pi.linear_gain * v + p_.pi.offset;
  for (std::size_t i = 0; i < r.size(); ++i) {
    double& z = state.memory[i];
    z = std::clamp(z, v - f * r[i], v + f * r[i]);
    u += p_.pi.weights[i] * z;
  }
  push_input(state, v);
  return u;
}

std::vector<double> RatePiModel::apply(const std::vector<double>& v, HysteresisState& state) const {
  std::vector<double> u(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) u[k] = step(state, v[k]);
  return u;
}

double RatePiModel::inverse_step(HysteresisState& state, double u_d, double f) const {
  std::vector<double> breaks(std::max<std::size_t>(1, 2 * p_.pi.thresholds.size()));
  std::vector<double> outputs(breaks.size());
  return inverse_step(state, u_d, f, breaks.data(), outputs.data());
}

double RatePiModel::inverse_step(HysteresisState& state, double u_d, double f, double* b, double* ub) const noexcept {
  const std::vector<double>& r = p_.pi.thresholds;
  const std::vector<double>& w = p_.pi.weights;
  const double slope_outside = slope();  // every play dragged: g + sum w_i (> 0 by check())
  auto output = [&](double x) {
    double u = p_.pi.linear_gain * x + p_.pi.offset;
    for (std::size_t i = 0; i < r.size(); ++i) u += w[i] * std::clamp(state.memory[i], x - f * r[i], x + f * r[i]);
    return u;
  };
  std::size_t m = 0;
  for (std::size_t i = 0; i < r.size(); ++i)
    if (w[i] > 0.0) {
      b[m++] = state.memory[i] - f * r[i];
      b[m++] = state.memory[i] + f * r[i];
    }
  if (m == 0) b[m++] = state.v;  // only the linear term
  std::sort(b, b + m);
  for (std::size_t j = 0; j < m; ++j) ub[j] = output(b[j]);
  // The input where u(v) = target on the piecewise-linear curve through (b, ub), extended
  // outside with the slope of every play dragged; `index` the first breakpoint past it.
  auto solve = [&](std::ptrdiff_t index) {
    if (index == 0) return b[0] - (ub[0] - u_d) / slope_outside;
    if (static_cast<std::size_t>(index) == m) return b[m - 1] + (u_d - ub[m - 1]) / slope_outside;
    const auto j = static_cast<std::size_t>(index);
    return b[j - 1] + (u_d - ub[j - 1]) / (ub[j] - ub[j - 1]) * (b[j] - b[j - 1]);
  };
  // lo: the least v with u(v) >= target; hi: the greatest v with u(v) <= target.
  const double lo = solve(std::lower_bound(ub, ub + m, u_d) - ub);
  const double hi = solve(std::upper_bound(ub, ub + m, u_d) - ub);
  const double v = lo < hi ? std::clamp(state.v, lo, hi) : 0.5 * (lo + hi);
  // step() with this factor (the thresholds the command was chosen for).
  for (std::size_t i = 0; i < r.size(); ++i) state.memory[i] = std::clamp(state.memory[i], v - f * r[i], v + f * r[i]);
  push_input(state, v);
  return v;
}

std::vector<double> RatePiModel::inverse(const std::vector<double>& u_d, HysteresisState& state) const {
  std::vector<double> v(u_d.size());
  for (std::size_t k = 0; k < u_d.size(); ++k) v[k] = inverse_step(state, u_d[k], threshold_factor(state));
  return v;
}

std::vector<double> RatePiModel::inverse_from_desired_rate(const std::vector<double>& u_d, HysteresisState& state,
                                                           std::vector<double>* factors) const {
  std::vector<double> v(u_d.size());
  if (factors) factors->resize(u_d.size());
  if (u_d.empty()) return v;
  const double rate_per_output = desired_rate_gain();
  const auto at = [&](std::ptrdiff_t j) { return u_d[static_cast<std::size_t>(std::max<std::ptrdiff_t>(j, 0))]; };
  const auto w = static_cast<std::ptrdiff_t>(window_);
  for (std::size_t k = 0; k < u_d.size(); ++k) {
    const auto i = static_cast<std::ptrdiff_t>(k);
    const double f = 1.0 + rate_per_output * std::abs(at(i - 1) - at(i - 1 - w));
    if (factors) (*factors)[k] = f;
    v[k] = inverse_step(state, u_d[k], f);
  }
  return v;
}

}  // namespace cablelash
