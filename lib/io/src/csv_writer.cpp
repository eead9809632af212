#include "cablelash/io/csv_writer.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <iostream>

#include "cablelash/core/error.hpp"
#include "cablelash/io/file_io.hpp"

namespace cablelash {

namespace {

std::string quote_if_needed(const std::string& name) {
  const bool needs = name.find_first_of(",\"\r\n") != std::string::npos || name.empty() ||
                     name.front() == ' ' || name.back() == ' ' || name.front() == '#';
  if (!needs) return name;
  std::string out = "\"";
  for (char c : name) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

}  // namespace

std::string format_csv(const std::vector<CsvColumn>& columns,
                       const std::vector<std::string>& comment_lines) {
  std::string out;
  for (const auto& line : comment_lines) out += "# " + line + "\n";
  const std::size_t rows = columns.empty() ? 0 : columns.front().values.size();
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (columns[c].values.size() != rows)
      throw DataError("column \"" + columns[c].name + "\" has " +
                      std::to_string(columns[c].values.size()) + " rows, expected " + std::to_string(rows));
    if (c) out += ',';
    out += quote_if_needed(columns[c].name);
  }
  out += '\n';
  out.reserve(out.size() + rows * columns.size() * 12);
  std::array<char, 32> buf{};
  for (std::size_t r = 0; r < rows; ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const double x = columns[c].values[r];
      if (!std::isfinite(x))
        throw DataError("column \"" + columns[c].name + "\", row " + std::to_string(r + 1) +
                        ": value is not finite");
      if (c) out += ',';
      const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), x);
      out.append(buf.data(), res.ptr);
    }
    out += '\n';
  }
  return out;
}

}  // namespace cablelash
