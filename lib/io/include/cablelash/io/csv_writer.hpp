#pragma once
// Writing CSV files: one header row, then rows of numbers in shortest round-trip form
// (std::to_chars), so a value read back is bit-for-bit the value written.
#include <string>
#include <vector>

#include "cablelash/core/format.hpp"

namespace cablelash {

/// One named column of a table. All columns of a table have the same length.
struct CsvColumn {
  std::string name;
  std::vector<double> values;
};

/// The whole CSV text: optional `# comment` lines, the header, the rows, '\n' endings.
/// Names with a comma, quote or leading/trailing space are quoted. Throws DataError if
/// the columns differ in length or a value is not finite (naming the column and row).
[[nodiscard]] std::string format_csv(const std::vector<CsvColumn>& columns,
                                     const std::vector<std::string>& comment_lines = {});

}  // namespace cablelash
