// The windowed re-fit: the batch regression over a sliding time window, warm-started.
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <type_traits>

#include "cablelash/core/error.hpp"
#include "cablelash/identify/identify.hpp"
#include "identify_common.hpp"
#include "regression.hpp"

namespace cablelash {

using namespace detail;

IdentificationResult identify_windowed(std::span<const double> t, std::span<const double> v,
                                       std::span<const double> u, const WindowedOptions& options) {
  options.validate();
  check_lengths(t, v, u);
  const MovingDetection d = detect_moving(t, u, options.batch.moving, MovingRates::drop);
  IdentificationResult res;
  res.method = "windowed";
  res.samples = t.size();
  copy_moving(d, res);
  const auto t0 = Clock::now();
  const double step = options.step_s > 0.0 ? options.step_s : options.window_s / 10.0;
  std::optional<std::array<double, 3>> theta;
  std::size_t skipped = 0;
  std::string last_reason;
  RegressionFit win;
  SolverReport solver;
  // Window ends from t_0 + window to the last sample, then the last sample itself.
  std::vector<double> ends;
  for (double te = t.front() + options.window_s; te < t.back(); te += step) ends.push_back(te);
  ends.push_back(t.back());
  for (double te : ends) {
    const auto b = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), te - options.window_s) - t.begin());
    const auto e = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), te) - t.begin());
    try {
      win = solve_regression(RegressionProblem{v, u, d.motion, b, e, options.batch, theta, ""});
      accumulate(solver, win.solver);
      theta = win.theta;
      const double tr = std::isfinite(win.covariance_trace) ? win.covariance_trace : 0.0;
      res.trace.push_back(TracePoint{te, win.params.m, win.params.c_r, win.params.c_l, tr});
      // The window's own fit: B simulated from its first sample, the line, the regression.
      auto slice = [&](const auto& x) { return std::span(x).subspan(b, e - b); };
      WindowFit w;
      w.t_from = t[b];
      w.t_to = t[e - 1];
      w.params = win.params;
      w.has_errors = win.has_errors;
      w.errors = win.errors;
      w.fit = evaluate_fit(slice(v), slice(u), slice(d.motion), win.params);
      w.samples = e - b;
      w.moving = win.up + win.down;
      w.covariance_trace = tr;
      res.windows.push_back(w);
    } catch (const DataError& err) {
      ++skipped;  // a window without motion both ways: keep the previous estimate
      last_reason = err.what();
    }
  }
  if (!theta)
    throw DataError("windowed: no window of " + format_number(options.window_s) +
                    " s can be identified (last reason: " + last_reason + ")");
  res.params = win.params;
  res.errors = win.errors;
  res.has_errors = win.has_errors;
  res.solver = solver;
  res.solver.message = std::to_string(res.solver.solves) + " windows solved, " + std::to_string(skipped) +
                       " skipped (not identifiable); last: " + solver.message;
  res.moving_up = d.up;
  res.moving_down = d.down;
  // The parameters are the last window's: so is their fit; on the whole log for comparison.
  res.fit = res.windows.back().fit;
  res.fit_whole_log = evaluate_fit(v, u, d.motion, res.params);
  res.solver.time_s = seconds_since(t0);
  return res;
}

}  // namespace cablelash
