#pragma once
// Gross outliers in a logged column: corrupt samples ("1e100", a stray sign, a unit
// slip) that would otherwise decide a least-squares fit and its rms (issue 10, item 9).
//
// A gross outlier is a run of consecutive samples (one or many: two adjacent corrupt
// rows hide each other from any test on neighbouring differences alone), at most 32
// samples or 0.1 % of the log long, that lies beyond `limit` outside the column's
// 10 %..90 % range and is entered and left by jumps larger than `limit` (a run at the
// first or last row on its one side), where
//   limit = max(10 x (q90 - q10), 1000 x the 99th percentile of |x_k - nearest neighbour|).
// The range ignores up to 10 % of corrupt samples, the step scale any runs (inside a run
// the nearest neighbour is as corrupt) and up to 1 % of isolated spikes. A genuine motion
// reaches far values by small steps, so it is never a run entered by such a jump; a log
// that is constant almost everywhere has no scale (limit 0) and nothing is flagged.
#include <cstddef>
#include <span>
#include <vector>

#include "cablelash/io/csv_reader.hpp"

namespace cablelash {

/// The rows (0-based) of gross outliers in `x`, and the limit they exceeded.
struct GrossOutliers {
  std::vector<std::size_t> rows;  //!< [-] ascending
  double limit = 0.0;             //!< [unit of x] distance from the range and jump size beyond which
};

/// Finds the gross outliers of one column (see the header); `x` finite.
[[nodiscard]] GrossOutliers find_gross_outliers(std::span<const double> x);

/// DataError naming the file, the first line and column, the value and up to 20 lines of
/// the gross outliers in chosen column `selected` (0-based) of `table`, if it has any.
void refuse_gross_outliers(const CsvTable& table, std::size_t selected);

/// The same with the gross outliers of that column already found (find_gross_outliers).
void refuse_gross_outliers(const CsvTable& table, std::size_t selected, const GrossOutliers& found);

}  // namespace cablelash
