#include "cablelash/core/series.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

std::string samples_hash(std::initializer_list<std::span<const double>> series) {
  std::uint64_t h = 1469598103934665603ull;  // not FNV-1a's basis: kept, files record it (series.hpp)
  for (const std::span<const double> s : series)
    for (const double x : s) {
      std::uint64_t bits = 0;
      std::memcpy(&bits, &x, sizeof x);
      h = (h ^ bits) * 1099511628211ull;  // a word at a time: 10^7 samples in milliseconds
    }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}


std::optional<std::string> check_series(std::span<const double> t, std::initializer_list<NamedSeries> values,
                                        const SeriesRules& rules) {
  for (const NamedSeries& s : values)
    if (s.values.size() != t.size())
      return "time has " + std::to_string(t.size()) + " samples, " + std::string(s.name) + " " +
             std::to_string(s.values.size());
  if (t.size() < rules.min_samples)
    return std::to_string(t.size()) + " sample" + (t.size() == 1 ? "" : "s") + ", at least " +
           std::to_string(rules.min_samples) + " needed";
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (rules.finite) {
      if (!std::isfinite(t[k])) return "sample " + std::to_string(k + 1) + ": time is not finite";
      for (const NamedSeries& s : values)
        if (!std::isfinite(s.values[k]))
          return "sample " + std::to_string(k + 1) + ": " + std::string(s.name) + " is not finite";
    }
    if (k > 0 && !(t[k] > t[k - 1]))
      return "time must increase strictly: sample " + std::to_string(k + 1) + " (t = " + message_number(t[k]) +
             " s) is not after sample " + std::to_string(k) + " (t = " + message_number(t[k - 1]) + " s)";
  }
  return std::nullopt;
}

void require_series(std::string_view what, std::span<const double> t, std::initializer_list<NamedSeries> values,
                    const SeriesRules& rules) {
  if (auto problem = check_series(t, values, rules)) throw DataError(std::string(what) + ": " + *problem);
}

}  // namespace cablelash
