#pragma once
// Option checks whose messages say what is wanted ("must be > 0, got -1"); CLI11's own
// PositiveNumber prints its whole numeric range instead.
#include <charconv>
#include <cmath>
#include <string>

#include <CLI/CLI.hpp>

namespace cablelash::cli {

namespace detail {
inline bool parse_finite(const std::string& text, double& x) {
  const char* b = text.data();
  const char* e = text.data() + text.size();
  if (b != e && *b == '+') ++b;
  const auto r = std::from_chars(b, e, x);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(x);
}
}  // namespace detail

/// A finite number > 0.
inline CLI::Validator positive() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double x = 0.0;
        if (!detail::parse_finite(s, x) || !(x > 0.0)) return "must be a finite number > 0, got " + s;
        return {};
      },
      "> 0");
}

/// A finite number >= 0.
inline CLI::Validator non_negative() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double x = 0.0;
        if (!detail::parse_finite(s, x) || !(x >= 0.0)) return "must be a finite number >= 0, got " + s;
        return {};
      },
      ">= 0");
}

/// A finite number in [lo, hi].
inline CLI::Validator in_range(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& s) -> std::string {
        double x = 0.0;
        if (!detail::parse_finite(s, x) || !(x >= lo && x <= hi))
          return "must be a number in [" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) +
                 "], got " + s;
        return {};
      },
      "[" + CLI::detail::to_string(lo) + ", " + CLI::detail::to_string(hi) + "]");
}

}  // namespace cablelash::cli
