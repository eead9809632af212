#pragma once
// The one check of sampled series: equal lengths, enough samples, finite values, time
// strictly increasing. Messages name the series and the sample (1-based):
//   "inverse: time must increase strictly: sample 3 (t = 1 s) is not after sample 2 (t = 1 s)"
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace cablelash {

/// A named series of values sampled at the times being checked.
struct NamedSeries {
  std::string_view name;          //!< as messages name it ("desired output", "u")
  std::span<const double> values;
};

/// What to require of the series.
struct SeriesRules {
  std::size_t min_samples = 2;  //!< [-] fewer is a problem
  bool finite = true;           //!< every value (and time) must be finite
};

/// A 64-bit FNV-style hash (xor, multiply by the FNV prime) over the 64 bits of each
/// sample of each series in turn, as 16 hex digits:
/// the identity of what a file recorded (a params file's log), independent of its path.
/// Its basis, 1469598103934665603, is one digit short of FNV-1a's; it is this hash's
/// definition now, since every params file written records it (report compares them).
[[nodiscard]] std::string samples_hash(std::initializer_list<std::span<const double>> series);

/// The first problem with time `t` and the series `values` sampled at it, as a message
/// without a prefix ("time has 3 samples, u 4"), or nothing.
[[nodiscard]] std::optional<std::string> check_series(std::span<const double> t,
                                                      std::initializer_list<NamedSeries> values,
                                                      const SeriesRules& rules = {});

/// Throws DataError "<what>: <problem>" for the first problem check_series finds.
void require_series(std::string_view what, std::span<const double> t, std::initializer_list<NamedSeries> values,
                    const SeriesRules& rules = {});

}  // namespace cablelash
