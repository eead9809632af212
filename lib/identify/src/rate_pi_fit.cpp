#include "cablelash/identify/rate_pi_fit.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

CheckResult RatePiFitOptions::check() const {
  if (auto p = pi.check()) return p;
  if (!std::isfinite(window_s) || !(window_s > 0.0)) return number_problem("rate_window_s", window_s, "must be finite and > 0");
  if (rate_gains.empty()) return Problem{"rate_gains", "[]", "must have at least one value"};
  for (std::size_t i = 0; i < rate_gains.size(); ++i) {
    const double b = rate_gains[i];
    if (!std::isfinite(b) || !(b >= 0.0) || (i > 0 && !(b > rate_gains[i - 1])))
      return number_problem("rate_gains[" + std::to_string(i) + "]", b, "must be finite, >= 0 and increasing");
  }
  if (selection_splits.empty()) return Problem{"selection_splits", "[]", "must have at least one value"};
  for (std::size_t i = 0; i < selection_splits.size(); ++i) {
    const double x = selection_splits[i];
    if (!(x > 0.1 && x < 0.95) || (i > 0 && !(x > selection_splits[i - 1])))
      return number_problem("selection_splits[" + std::to_string(i) + "]", x, "must be in (0.1, 0.95) and increasing");
  }
  if (golden_iterations < 0) return Problem{"golden_iterations", std::to_string(golden_iterations), "must be >= 0"};
  return std::nullopt;
}

void RatePiFitOptions::validate() const { throw_if(check()); }

std::vector<double> causal_rates(const std::vector<double>& v, double dt, std::size_t window) {
  std::vector<double> rate(v.size(), 0.0);
  const double span = static_cast<double>(window) * dt;
  for (std::size_t k = 1; k < v.size(); ++k) {
    const double older = k >= window + 1 ? v[k - 1 - window] : v.front();
    rate[k] = std::abs(v[k - 1] - older) / span;
  }
  return rate;
}

namespace {

std::vector<double> factors(const std::vector<double>& rate, std::size_t n, double beta, double scale) {
  std::vector<double> f(n);
  for (std::size_t k = 0; k < n; ++k) f[k] = 1.0 + beta * rate[k] / scale;
  return f;
}

}  // namespace

RatePiFitResult fit_rate_pi(const std::vector<double>& t, const std::vector<double>& v, const std::vector<double>& u,
                            const RatePiFitOptions& options) {
  options.validate();
  const auto t0 = std::chrono::steady_clock::now();
  const std::size_t n = v.size();
  if (t.size() != n || u.size() != n) throw DataError("time, input and output have different lengths");
  if (n < 20) throw DataError("at least 20 samples are needed to fit a rate-dependent PI, got " + std::to_string(n));
  const double dt = rate_sample_period_s(t, "time");
  if (!std::isfinite(dt) || !(dt > 0.0)) throw DataError("the time column does not increase: no sample period");
  if (!(options.window_s <= t.back() - t.front()))
    throw FieldError(number_problem("rate_window_s", options.window_s,
                                    "is longer than the log's span (" + message_number(t.back() - t.front()) + " s)"));
  if (auto problem = check_rate_window(options.window_s, dt)) throw FieldError(*problem);
  const std::size_t window = rate_window_samples(options.window_s, dt);
  const std::vector<double> rate = causal_rates(v, dt, window);
  std::vector<double> moving;
  for (double x : rate)
    if (x > 0.0) moving.push_back(x);
  if (moving.empty()) throw DataError("the input never moves: a rate-dependent PI has no rate scale");
  std::nth_element(moving.begin(), moving.begin() + static_cast<std::ptrdiff_t>(moving.size() / 2), moving.end());
  const double scale = moving[moving.size() / 2];

  PiFitOptions base = options.pi;
  if (base.thresholds.empty()) base.thresholds = even_thresholds(v, base.operators);  // the whole fit part's range
  RatePiParams p;
  p.rate_scale = scale;
  p.rate_window_s = options.window_s;

  // beta's score: for each split, fitted on the samples before it, simulated over the fit
  // part and scored up to the next split (the last: to the end); the rms over all scored.
  std::vector<std::size_t> cut;
  for (double x : options.selection_splits) cut.push_back(static_cast<std::size_t>(x * static_cast<double>(n)));
  cut.push_back(n);
  for (std::size_t j = 0; j + 1 < cut.size(); ++j)
    if (cut[j] < 10 || cut[j + 1] - cut[j] < 10)
      throw DataError("the fit part's " + std::to_string(n) + " samples are too few to choose the rate gain");
  RatePiFitResult out;
  auto score = [&](double beta) {
    double ss = 0.0;
    for (std::size_t j = 0; j + 1 < cut.size(); ++j) {
      const std::size_t m = cut[j];
      PiFitOptions o = base;
      o.threshold_factors = factors(rate, m, beta, scale);
      RatePiParams q = p;
      q.pi = fit_pi(std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)),
                    std::vector<double>(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(m)), o)
                 .params;
      q.rate_gain = beta;
      const std::vector<double> y = RatePiModel(q, dt).apply_from(
          std::vector<double>(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(cut[j + 1])), u.front());
      for (std::size_t k = m; k < cut[j + 1]; ++k) ss += (y[k] - u[k]) * (y[k] - u[k]);
    }
    const double e = std::sqrt(ss / static_cast<double>(n - cut.front()));
    out.search.emplace_back(beta, e);
    return e;
  };
  const std::vector<double>& grid = options.rate_gains;
  std::vector<double> e(grid.size());
  std::size_t best = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    e[i] = score(grid[i]);
    if (e[i] < e[best]) best = i;
  }
  double beta = grid[best], beta_e = e[best];
  if (grid.size() > 1 && options.golden_iterations > 0) {
    // Golden section between the best grid point's neighbours (the ends: the point itself).
    double a = grid[best > 0 ? best - 1 : best], b = grid[best + 1 < grid.size() ? best + 1 : best];
    const double ratio = (std::sqrt(5.0) - 1.0) / 2.0;
    double x1 = b - ratio * (b - a), x2 = a + ratio * (b - a);
    double f1 = score(x1), f2 = score(x2);
    for (int it = 0; it < options.golden_iterations; ++it) {
      if (f1 < f2) {
        b = x2, x2 = x1, f2 = f1;
        x1 = b - ratio * (b - a);
        f1 = score(x1);
      } else {
        a = x1, x1 = x2, f1 = f2;
        x2 = a + ratio * (b - a);
        f2 = score(x2);
      }
    }
    for (const auto& [x, f] : {std::pair{x1, f1}, std::pair{x2, f2}})
      if (f < beta_e) beta = x, beta_e = f;
  }
  out.selection_rms = beta_e;

  PiFitOptions o = base;
  o.threshold_factors = factors(rate, n, beta, scale);
  out.fit = fit_pi(v, u, o);
  // beta's standard error from the curvature of the criterion it minimises, the selection
  // score's sum of squares Q(beta) (the weights refitted at each beta), at beta - h, beta,
  // beta + h (one-sided from 0 where beta < h): se = sqrt(2 sigma^2 / Q''), sigma^2 = Q / m
  // over the m scored samples. Conditional on the weights of the fitted share: their noise
  // is left out, so it is somewhat optimistic (docs/models.md measures by how much).
  {
    const double h = std::max(0.02, 0.1 * beta);
    const double b0 = beta >= h ? beta - h : 0.0;
    const double m = static_cast<double>(n - cut.front());
    const std::size_t tried = out.search.size();
    double q[3];
    for (int i = 0; i < 3; ++i) {
      const double e_i = score(b0 + i * h);
      q[i] = e_i * e_i * m;
    }
    out.search.resize(tried);  // the search lists beta's choice only
    const double curvature = (q[0] - 2.0 * q[1] + q[2]) / (h * h);
    out.rate_gain_error = curvature > 0.0 ? std::sqrt(2.0 * (q[1] / m) / curvature) : std::numeric_limits<double>::quiet_NaN();
    out.rate_gain_error_step = h;
  }
  p.pi = out.fit.params;
  p.rate_gain = beta;
  out.params = p;
  out.sample_period_s = dt;
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace cablelash
