#pragma once
// A CSV input as users name it: a file, "-" for stdin, or a FIFO, /dev/stdin or <(...).
// Anything that is not a regular file is read once into memory (it cannot be opened
// twice or mapped), so a header look-up and the read of the columns see the same bytes.
#include <optional>
#include <string>
#include <vector>

#include "cablelash/io/csv_reader.hpp"

namespace cablelash {

class CsvInput {
 public:
  /// Opens `path` ("-" = stdin); non-regular inputs are read whole here (InputError if not).
  explicit CsvInput(std::string path);

  /// The header names (the file's first non-comment line).
  [[nodiscard]] std::vector<std::string> header(const CsvReadOptions& options = {}) const;

  /// The chosen columns (read_csv), refusing a chosen name that two columns share
  /// (DataError naming both positions: which one was meant is not clear).
  [[nodiscard]] CsvTable read(const std::vector<ColumnSelector>& columns, const CsvReadOptions& options = {}) const;

  /// How messages name it: the path, or "stdin" for "-".
  [[nodiscard]] const std::string& name() const noexcept { return name_; }

 private:
  std::string path_, name_;
  std::optional<std::string> text_;  //!< the contents of a non-regular input
};

/// DataError if a column of `table` chosen by name (`columns`, as given to the reader) has
/// the same name as another column.
void require_unique_chosen_names(const CsvTable& table, const std::vector<ColumnSelector>& columns);

}  // namespace cablelash
