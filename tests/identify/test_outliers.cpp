// Tests of gross-outlier detection: runs of 1, 2, 3 and 10 corrupt samples (1e100,
// -1e100, 1e30) at the first row, in the middle and at the last row of any column (time,
// input, output) of a simulated log are found exactly; genuine motion, steps and every numeric column of
// the real logs (the measured catheter logs, the bundled data/logs) are not flagged.
#include "cablelash/identify/outliers.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/io/csv_reader.hpp"
#include "shared_data.hpp"
#include "log_simulation.hpp"

namespace cablelash {
namespace {

std::vector<std::size_t> range(std::size_t first, std::size_t count) {
  std::vector<std::size_t> r(count);
  std::iota(r.begin(), r.end(), first);
  return r;
}

TEST(GrossOutliers, RunsOfCorruptSamplesAreFoundWhereverTheyAre) {
  testing::LogSpec spec;
  spec.duration_s = 4.0;
  const auto log = testing::simulate_log(spec);
  const std::size_t n = log.v.size();
  ASSERT_GT(n, 1000u);
  const std::vector<const std::vector<double>*> columns{&log.t, &log.v, &log.u};  // time too
  for (const auto* column : columns) EXPECT_TRUE(find_gross_outliers(*column).rows.empty());  // the clean log
  for (const double bad : {1e100, -1e100, 1e30})
    for (const std::size_t count : {1u, 2u, 3u, 10u})
      for (const std::size_t first : {std::size_t{0}, n / 2, n - count})
        for (std::size_t which = 0; which < columns.size(); ++which) {
          std::vector<double> x = *columns[which];
          for (std::size_t k = first; k < first + count; ++k) x[k] = bad;
          const GrossOutliers g = find_gross_outliers(x);
          EXPECT_EQ(g.rows, range(first, count))
              << count << " x " << bad << " from row " << first << " in column " << which;
        }
}

TEST(GrossOutliers, MixedRunsAndSeveralRunsAreFound) {
  testing::LogSpec spec;
  spec.duration_s = 4.0;
  auto x = testing::simulate_log(spec).u;
  x[100] = 1e100;
  x[101] = -1e100;  // a run whose values differ
  x[102] = 1e30;
  x[700] = 1e100;   // and a second, single one
  std::vector<std::size_t> want{100, 101, 102, 700};
  EXPECT_EQ(find_gross_outliers(x).rows, want);
  // A corrupt sample not astronomically large still is one: 1e4 x the column's range.
  auto y = testing::simulate_log(spec).v;
  y[333] = y[334] = 1e4 * 50.0;
  EXPECT_EQ(find_gross_outliers(y).rows, (std::vector<std::size_t>{333, 334}));
}

TEST(GrossOutliers, GenuineStepsAndRampsAreNot) {
  // A step of the whole level (half the log at 0, half at 1e6: its range covers both).
  std::vector<double> step(2000, 0.0);
  for (std::size_t k = 1000; k < step.size(); ++k) step[k] = 1e6;
  EXPECT_TRUE(find_gross_outliers(step).rows.empty());
  // A noisy log whose last 5 % ramps far out, fast but in small steps.
  std::vector<double> ramp(2000);
  for (std::size_t k = 0; k < ramp.size(); ++k)
    ramp[k] = 0.01 * std::sin(0.7 * static_cast<double>(k)) + (k >= 1900 ? 50.0 * static_cast<double>(k - 1900) : 0.0);
  EXPECT_TRUE(find_gross_outliers(ramp).rows.empty());
  // A noisy log that steps far out for its last 5 %: a segment, not corrupt rows.
  std::vector<double> late(2000);
  for (std::size_t k = 0; k < late.size(); ++k)
    late[k] = 0.01 * std::sin(0.7 * static_cast<double>(k)) + (k >= 1900 ? 1e6 : 0.0);
  EXPECT_TRUE(find_gross_outliers(late).rows.empty());
  // Constant almost everywhere (quantized, still): no scale, nothing flagged.
  std::vector<double> still(2000, 3.0);
  still[1500] = 4.0;
  EXPECT_TRUE(find_gross_outliers(still).rows.empty());
}

/// The limit find_gross_outliers must report, computed the plain way: copies of the
/// steps and of the values reordered by std::nth_element (what it did before its
/// streaming selection), max(10 x the 10..90 % spread, 1000 x the 99 % step).
double limit_by_sorting(const std::vector<double>& x) {
  const std::size_t n = x.size();
  auto q = [&](std::vector<double> w, double p) {
    const auto k = static_cast<std::size_t>(p * static_cast<double>(n - 1));
    std::nth_element(w.begin(), w.begin() + static_cast<std::ptrdiff_t>(k), w.end());
    return w[k];
  };
  std::vector<double> step(n);
  for (std::size_t k = 0; k < n; ++k)
    step[k] = std::min(std::abs(x[k] - x[k == 0 ? 1 : k - 1]), std::abs(x[k] - x[k + 1 == n ? k - 1 : k + 1]));
  const double q10 = q(x, 0.10), q90 = q(x, 0.90);
  return std::max(10.0 * (2.0 * (0.5 * q90 - 0.5 * q10)), 1e3 * q(step, 0.99));
}

TEST(GrossOutliers, TheLimitIsExactlyThatOfSortedCopies) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (const std::size_t n : {3u, 17u, 1000u, 300000u}) {
    // A noisy sine of negative and positive values; the same quantized to 0.25 (many
    // equal values and steps, where a selection by the keys' bits must still count
    // exactly); and one at 1e-300 (subnormal steps) shifted by -1e6 for another.
    // And one whose every 4th sample is far off: a strided sample of it sees only those
    // (the selection must still be exact where its first guess fails).
    std::vector<double> smooth(n), quantized(n), tiny(n), shifted(n), strided(n);
    for (std::size_t k = 0; k < n; ++k) {
      smooth[k] = 40.0 * std::sin(0.001 * static_cast<double>(k)) + 0.3 * noise(rng);
      quantized[k] = 0.25 * std::round(smooth[k] / 0.25);
      tiny[k] = 1e-300 * smooth[k];
      shifted[k] = smooth[k] - 1e6;
      strided[k] = k % 4 == 0 ? 1e4 + static_cast<double>(k) : smooth[k];
    }
    for (const auto* x : {&smooth, &quantized, &tiny, &shifted, &strided})
      EXPECT_EQ(find_gross_outliers(*x).limit, limit_by_sorting(*x)) << "n = " << n;
  }
}

/// Every column of the CSV log at `path`, each through find_gross_outliers: none flagged.
void expect_no_column_flagged(const std::string& path) {
  const std::vector<std::string> header = read_csv_header(path);
  std::vector<ColumnSelector> all;
  for (std::size_t c = 1; c <= header.size(); ++c) all.push_back(ColumnSelector::by_index(c));
  const CsvTable table = read_csv(path, all);
  for (std::size_t c = 0; c < table.columns.size(); ++c) {
    const GrossOutliers g = find_gross_outliers(table.columns[c]);
    EXPECT_TRUE(g.rows.empty()) << path << " column " << table.names[c] << ": " << g.rows.size()
                                << " rows flagged, first line " << table.line_of(g.rows.front());
  }
}

TEST(GrossOutliers, NoColumnOfTheBundledLogsIsFlagged) {
  for (const char* log : {"/data/logs/laprotek.csv", "/data/logs/polymer.csv"})
    expect_no_column_flagged(std::string(CABLELASH_SOURCE_DIR) + log);
}

TEST(GrossOutliers, NoColumnOfTheMeasuredCatheterLogsIsFlagged) {
  for (const char* log : {"data/tendon-catheter/data_1_1.csv", "data/tendon-catheter/data_1_5.csv"}) {
    const std::string path = testing::shared_file(log);
    CABLELASH_SKIP_WITHOUT(path);
    expect_no_column_flagged(path);
  }
}

}  // namespace
}  // namespace cablelash
