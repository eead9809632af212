#include "cablelash/io/csv_input.hpp"

#include <sys/stat.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/io/file_io.hpp"
#include "mat_reader.hpp"

namespace cablelash {

CsvInput::CsvInput(std::string path) : path_(std::move(path)), name_(path_ == "-" ? "stdin" : path_) {
  struct stat st {};
  const bool regular = path_ != "-" && ::stat(path_.c_str(), &st) == 0 && S_ISREG(st.st_mode);
  const bool exists = path_ == "-" || ::stat(path_.c_str(), &st) == 0;
  // A MAT file is read from its path by matio (a pipe holding one is refused by
  // read_csv_text, naming it).
  if (path_ != "-" && mat_internal::is_mat_path(path_)) return;
  if (!regular && exists && !S_ISDIR(st.st_mode)) text_ = read_file(path_);
}

std::vector<std::string> CsvInput::header(const CsvReadOptions& options) const {
  if (!text_) return read_csv_header(path_, options);
  CsvReadOptions o = options;
  o.min_rows = 0;
  return read_csv_text(*text_, name_, {ColumnSelector::by_index(1)}, o).header;
}

CsvTable CsvInput::read(const std::vector<ColumnSelector>& columns, const CsvReadOptions& options) const {
  CsvTable table = text_ ? read_csv_text(*text_, name_, columns, options) : read_csv(path_, columns, options);
  require_unique_chosen_names(table, columns);
  return table;
}

void require_unique_chosen_names(const CsvTable& table, const std::vector<ColumnSelector>& columns) {
  for (std::size_t c = 0; c < table.names.size() && c < columns.size(); ++c) {
    if (columns[c].name != table.names[c]) continue;  // chosen by position: nothing ambiguous
    for (std::size_t k = 0; k < table.header.size(); ++k)
      if (k + 1 != table.positions[c] && table.header[k] == table.names[c])
        throw DataError(quote_for_message(table.source, 200) + ": column \"" + quote_for_message(table.names[c]) +
                        "\" appears twice (columns " + std::to_string(std::min(k + 1, table.positions[c])) + " and " +
                        std::to_string(std::max(k + 1, table.positions[c])) +
                        "): rename one, or choose it by its position");
  }
}

}  // namespace cablelash
