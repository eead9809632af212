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

/// The first problem with time `t` and the series `values` sampled at it, as a message
/// without a prefix ("time has 3 samples, u 4"), or nothing.
[[nodiscard]] std::optional<std::string> check_series(std::span<const double> t,
                                                      std::initializer_list<NamedSeries> values,
                                                      const SeriesRules& rules = {});

/// Throws DataError "<what>: <problem>" for the first problem check_series finds.
void require_series(std::string_view what, std::span<const double> t, std::initializer_list<NamedSeries> values,
                    const SeriesRules& rules = {});

}  // namespace cablelash
