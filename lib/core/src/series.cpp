#include "cablelash/core/series.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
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


namespace {

/// The first problem in samples [b, e) (those before b are fine), as check_series says it.
std::optional<std::string> first_problem(std::span<const double> t, std::initializer_list<NamedSeries> values,
                                         const SeriesRules& rules, std::size_t b, std::size_t e) {
  for (std::size_t k = b; k < e; ++k) {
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

/// Whether samples [b, e) (b > 0) pass, without branches per sample (vectorized: the check
/// of 10^7-sample logs is a few milliseconds, not tens).
bool block_passes(std::span<const double> t, std::initializer_list<NamedSeries> values, bool finite, std::size_t b,
                  std::size_t e) noexcept {
  constexpr double kMax = std::numeric_limits<double>::max();
  unsigned bad = 0;
  for (std::size_t k = b; k < e; ++k) bad |= static_cast<unsigned>(!(t[k] > t[k - 1]));
  if (finite) {
    for (std::size_t k = b; k < e; ++k) bad |= static_cast<unsigned>(!(std::abs(t[k]) <= kMax));
    for (const NamedSeries& s : values)
      for (std::size_t k = b; k < e; ++k) bad |= static_cast<unsigned>(!(std::abs(s.values[k]) <= kMax));
  }
  return bad == 0;
}

}  // namespace

std::optional<std::string> check_series(std::span<const double> t, std::initializer_list<NamedSeries> values,
                                        const SeriesRules& rules) {
  for (const NamedSeries& s : values)
    if (s.values.size() != t.size())
      return "time has " + std::to_string(t.size()) + " samples, " + std::string(s.name) + " " +
             std::to_string(s.values.size());
  if (t.size() < rules.min_samples)
    return std::to_string(t.size()) + " sample" + (t.size() == 1 ? "" : "s") + ", at least " +
           std::to_string(rules.min_samples) + " needed";
  const std::size_t n = t.size();
  if (n == 0) return std::nullopt;
  // Sample 0 alone, then blocks checked fast; the first block that fails is searched
  // sample by sample, so the message names the same first sample as a plain loop.
  if (auto problem = first_problem(t, values, rules, 0, 1)) return problem;
  constexpr std::size_t kBlock = 4096;
  for (std::size_t b = 1; b < n; b += kBlock) {
    const std::size_t e = std::min(n, b + kBlock);
    if (!block_passes(t, values, rules.finite, b, e)) return first_problem(t, values, rules, b, e);
  }
  return std::nullopt;
}

void require_series(std::string_view what, std::span<const double> t, std::initializer_list<NamedSeries> values,
                    const SeriesRules& rules) {
  if (auto problem = check_series(t, values, rules)) throw DataError(std::string(what) + ": " + *problem);
}

}  // namespace cablelash
