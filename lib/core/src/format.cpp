#include "cablelash/core/format.hpp"

#include "cablelash/core/error.hpp"

namespace cablelash {

std::string format_number(double x) {
  if (!std::isfinite(x)) throw DataError("cannot write a non-finite number (" + message_number(x) + ")");
  std::array<char, 32> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x);
  return std::string(buf.data(), res.ptr);
}

namespace {

/// Length of the valid UTF-8 sequence at the start of `s`, or 0 if it is not one.
std::size_t utf8_sequence(std::string_view s) {
  const auto b = static_cast<unsigned char>(s[0]);
  std::size_t n = 0;
  if (b >= 0xC2 && b <= 0xDF) n = 2;
  else if (b >= 0xE0 && b <= 0xEF) n = 3;
  else if (b >= 0xF0 && b <= 0xF4) n = 4;
  else return 0;
  if (s.size() < n) return 0;
  for (std::size_t i = 1; i < n; ++i)
    if ((static_cast<unsigned char>(s[i]) & 0xC0) != 0x80) return 0;
  return n;
}

}  // namespace

std::string quote_for_message(std::string_view text, std::size_t max_chars) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  std::size_t chars = 0;
  for (std::size_t i = 0; i < text.size(); ++chars) {
    if (chars == max_chars) return out + "…";
    const auto b = static_cast<unsigned char>(text[i]);
    if (b >= 0x20 && b < 0x7F) {
      out += text[i++];
    } else if (b >= 0x80) {
      if (const std::size_t n = utf8_sequence(text.substr(i))) {
        out.append(text.substr(i, n));
        i += n;
      } else {
        out += "\\x";
        out += kHex[b >> 4];
        out += kHex[b & 15];
        ++i;
      }
    } else {
      switch (b) {
        case '\n': out += "\\n"; break;
        case '\r': out += "\\r"; break;
        case '\t': out += "\\t"; break;
        case '\0': out += "\\0"; break;
        default:
          out += "\\x";
          out += kHex[b >> 4];
          out += kHex[b & 15];
      }
      ++i;
    }
  }
  return out;
}

std::string count_for_message(std::size_t n) {
  std::string digits = std::to_string(n);
  for (std::size_t i = digits.size(); i > 3; i -= 3) digits.insert(i - 3, ",");
  return digits;
}

std::string list_for_message(const std::vector<std::string>& names, std::size_t max_items) {
  std::string out;
  const std::size_t shown = names.size() <= max_items ? names.size() : max_items;
  for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + quote_for_message(names[i]);
  if (shown < names.size()) out += " and " + count_for_message(names.size() - shown) + " more";
  return out;
}

}  // namespace cablelash
