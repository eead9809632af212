#pragma once
// Internal to cablelash::io (CSV reader): splitting a record into fields, and the
// delimiter a header row uses.
#include <string>
#include <string_view>
#include <vector>

namespace cablelash::csv_internal {

/// A blank around a field: space, CR, and tab unless tab is the delimiter.
inline bool is_blank(char c, char delimiter) noexcept {
  return c == ' ' || (c == '\t' && delimiter != '\t') || c == '\r';
}

/// A field as messages show it (escaped, cut after 40 characters with "…").
[[nodiscard]] std::string shown(std::string_view field);

/// Splits one record (quotes allowed) into unescaped, trimmed fields.
void split_record(std::string_view rec, char delim, std::vector<std::string>& out);

/// The most frequent of ',', ';', '\t' outside quotes (',' if none).
[[nodiscard]] char detect_delimiter(std::string_view header);

}  // namespace cablelash::csv_internal
