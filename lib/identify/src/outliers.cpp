#include "cablelash/identify/outliers.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

namespace {

/// Runs longer than this many samples (or 0.1 % of the log) are a segment, not corrupt
/// rows: a pulse in a log may be genuine, a stretch of corrupt rows this long is not
/// told apart from one here.
constexpr std::size_t kMinRun = 32;

/// The q-quantile (0..1) of `x` (which it reorders).
double quantile(std::vector<double>& x, double q) {
  if (x.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(x.size() - 1));
  std::nth_element(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(k), x.end());
  return x[k];
}

}  // namespace

GrossOutliers find_gross_outliers(std::span<const double> x) {
  GrossOutliers out;
  const std::size_t n = x.size();
  if (n < 3) return out;
  std::vector<double> work(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double prev = x[k == 0 ? 1 : k - 1], next = x[k + 1 == n ? k - 1 : k + 1];
    // Distance to the nearer neighbour: inside a run of equal corrupt values it is 0, so
    // the runs do not inflate this scale.
    work[k] = std::min(std::abs(x[k] - prev), std::abs(x[k] - next));
  }
  const double step = quantile(work, 0.99);
  work.assign(x.begin(), x.end());
  const double q10 = quantile(work, 0.10), q90 = quantile(work, 0.90);
  const double spread = 2.0 * (0.5 * q90 - 0.5 * q10);  // halves: no overflow
  out.limit = std::max(10.0 * spread, 1e3 * step);
  if (!(out.limit > 0.0) || !std::isfinite(out.limit)) return out;
  const std::size_t max_run = std::max<std::size_t>(kMinRun, n / 1000);
  const double lo = q10 - out.limit, hi = q90 + out.limit;
  auto far = [&](std::size_t k) { return x[k] < lo || x[k] > hi; };
  auto jumps = [&](std::size_t a, std::size_t b) { return std::abs(0.5 * x[a] - 0.5 * x[b]) > 0.5 * out.limit; };
  std::size_t k = 0;
  while (k < n) {
    if (!far(k)) {
      ++k;
      continue;
    }
    std::size_t e = k + 1;
    while (e < n && far(e)) ++e;
    // [k, e) lies far out; it is corrupt if it is entered and left by jumps (where it can
    // be: a run at the first or last row has one side only).
    const bool entered = k == 0 || jumps(k - 1, k);
    const bool left = e == n || jumps(e - 1, e);
    if (entered && left && e - k <= max_run)
      for (std::size_t j = k; j < e; ++j) out.rows.push_back(j);
    k = e;
  }
  return out;
}

void refuse_gross_outliers(const CsvTable& table, std::size_t selected) {
  const std::vector<double>& x = table.columns[selected];
  const GrossOutliers found = find_gross_outliers(x);
  const std::vector<std::size_t>& rows = found.rows;
  if (rows.empty()) return;
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < rows.size() && k < 20; ++k) lines.push_back(std::to_string(table.line_of(rows[k])));
  throw DataError(table.where(rows[0], selected) + ": " + message_number(x[rows[0]]) + " in column \"" +
                  quote_for_message(table.names[selected]) + "\" is a gross outlier (" + count_for_message(rows.size()) +
                  (rows.size() == 1 ? " sample" : " samples") + " more than " + message_number(found.limit) +
                  " outside the column's 10..90 % range, reached and left by jumps as large; lines " +
                  list_for_message(lines) + (rows.size() > 20 ? " and " + count_for_message(rows.size() - 20) + " more" : "") +
                  "): fix or remove those rows");
}

}  // namespace cablelash
