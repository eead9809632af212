#pragma once
// Numbers as text, in one place: for files (shortest round-trip), for messages (as the
// user wrote it, or 6 significant digits when computed), for summaries (%g-style digits).
#include <array>
#include <charconv>
#include <cmath>
#include <string>
#include <string_view>
#include <vector>

namespace cablelash {

/// A number as error messages show it: a value as the user wrote it ("-0.1", "2",
/// "1e-05": the shortest round-trip text, when that is short), a computed one to 6
/// significant digits ("0.000259249"), and "nan", "inf", "-inf".
inline std::string message_number(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  std::array<char, 32> buf{};
  auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  if (res.ptr - buf.data() > 12) res = std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::general, 6);
  return std::string(buf.data(), res.ptr);
}

/// `x` to `digits` significant digits as printf's %g writes it ("0.994652", "1.2e-05"):
/// for summaries meant to be read, not read back. "nan", "inf", "-inf" as message_number.
inline std::string format_significant(double x, int digits) {
  if (!std::isfinite(x)) return message_number(x);
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x, std::chars_format::general, digits);
  return std::string(buf.data(), res.ptr);
}

/// Shortest text that reads back as exactly `x` ("0.1", "1e-07", "-3").
/// Throws DataError for NaN or infinity: those never go into a file silently.
[[nodiscard]] std::string format_number(double x);

/// Text from an input as a message quotes it: control bytes and bytes that are not
/// UTF-8 escaped ("\\r", "\\0", "\\xff"), cut after `max_chars` characters with "…",
/// so a CR-only file, binary garbage or a NUL never makes a message unreadable.
[[nodiscard]] std::string quote_for_message(std::string_view text, std::size_t max_chars = 80);

/// Names joined for a message, each quoted as above: "t, v, u"; past `max_items`
/// "t, v, u and 999,980 more".
[[nodiscard]] std::string list_for_message(const std::vector<std::string>& names, std::size_t max_items = 20);

/// A count with thousands separators: "999,980".
[[nodiscard]] std::string count_for_message(std::size_t n);

}  // namespace cablelash
