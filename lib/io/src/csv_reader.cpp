#include "cablelash/io/csv_reader.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>
#include <mutex>
#include <optional>
#include <system_error>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/io/file_io.hpp"
#include "csv_parser.hpp"
#include "csv_source.hpp"
#include "mat_reader.hpp"

namespace cablelash {

// ---------------------------------------------------------------- ColumnSelector

ColumnSelector ColumnSelector::by_name(std::string name) {
  ColumnSelector s;
  s.name = std::move(name);
  return s;
}

ColumnSelector ColumnSelector::by_index(std::size_t one_based) {
  if (one_based == 0) throw UsageError("column index must be >= 1 (columns are numbered from 1)");
  ColumnSelector s;
  s.index = one_based;
  return s;
}

ColumnSelector ColumnSelector::parse(const std::string& spec) {
  ColumnSelector s;
  s.name = spec;
  const bool digits = !spec.empty() && spec.size() < 10 &&
                      std::all_of(spec.begin(), spec.end(), [](char c) { return c >= '0' && c <= '9'; });
  if (digits) {
    s.index = std::stoul(spec);
    if (s.index == 0) throw UsageError("column \"0\": columns are numbered from 1");
  }
  return s;
}

std::string ColumnSelector::describe() const {
  if (!name.empty()) return name;
  std::string out(1, '#');  // (not "#" + ...: GCC 12 warns falsely on that)
  out += std::to_string(index);
  return out;
}

// ---------------------------------------------------------------- CsvTable

const std::vector<double>& CsvTable::column(std::string_view wanted) const {
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == wanted) return columns[i];
  throw DataError(source + ": column \"" + std::string(wanted) + "\" was not read");
}

std::size_t CsvTable::line_of(std::size_t row) const {
  if (format == LogFormat::mat) return row + 1;
  // line_marks is sorted by row; the last mark at or before `row` gives the offset.
  auto it = std::upper_bound(line_marks.begin(), line_marks.end(), row,
                             [](std::size_t r, const auto& mark) { return r < mark.first; });
  if (it == line_marks.begin()) return row + 2;  // no marks: header on line 1
  --it;
  return it->second + (row - it->first);
}

std::string CsvTable::where(std::size_t row) const {
  if (format == LogFormat::mat) return source + ": sample " + std::to_string(row + 1);
  return source + ":" + std::to_string(line_of(row));
}

std::string CsvTable::where(std::size_t row, std::size_t selected) const {
  if (format == LogFormat::mat) {
    // MATLAB's own indexing: Stroke(57), or markers(57,2) for the column "markers[2]".
    const std::string& name = names.at(selected);
    const std::size_t open = name.rfind('[');
    if (!name.empty() && name.back() == ']' && open != std::string::npos)
      return source + ": " + name.substr(0, open) + "(" + std::to_string(row + 1) + "," +
             name.substr(open + 1, name.size() - open - 2) + ")";
    return source + ": " + name + "(" + std::to_string(row + 1) + ")";
  }
  return where(row) + ":" + std::to_string(positions.at(selected));
}

std::string CsvTable::header_list() const {
  return list_for_message(header);  // escaped, at most 20 names: "... and 999,980 more"
}

void require_rows(const CsvTable& table, std::size_t min_rows, std::string_view why) {
  if (table.rows() >= min_rows) return;
  std::string msg = table.source + ": " + std::to_string(table.rows()) + " data row" +
                    (table.rows() == 1 ? "" : "s") + ", at least " + std::to_string(min_rows) +
                    " needed";
  if (!why.empty()) msg += " (" + std::string(why) + ")";
  throw DataError(msg);
}

void require_increasing(const CsvTable& table, std::size_t selected) {
  const auto& x = table.columns.at(selected);
  // Blocks checked without a branch per row (vectorized); the first block that fails is
  // searched row by row, so the message names the same first row as a plain loop.
  constexpr std::size_t kBlock = 4096;
  std::size_t from = 1;
  for (; from < x.size(); from += kBlock) {
    const std::size_t to = std::min(x.size(), from + kBlock);
    unsigned bad = 0;
    for (std::size_t i = from; i < to; ++i) bad |= static_cast<unsigned>(!(x[i] > x[i - 1]));
    if (bad != 0) break;
  }
  for (std::size_t i = std::max<std::size_t>(from, 1); i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) {
      throw DataError(table.where(i, selected) + ": \"" + table.names[selected] +
                      "\" is not increasing: " + format_number(x[i]) + " after " + format_number(x[i - 1]) +
                      " (" + table.line_word() + " " + std::to_string(table.line_of(i - 1)) + ")");
    }
  }
}

// ---------------------------------------------------------------- the parser

using namespace csv_internal;

namespace {

/// An input that exists and is neither a regular file nor a folder: a FIFO, /dev/stdin,
/// <(...), a device. It can be read only once.
bool read_once_only(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode) && !S_ISDIR(st.st_mode);
}

/// What a header look-up read whole from a read-once input, kept for the read of its
/// columns that follows (which takes it out): opening a FIFO again would wait for a
/// writer that is gone (issue 10, item 12). Keyed by the path as given.
class OnceOnlyTexts {
 public:
  static OnceOnlyTexts& instance() {
    static OnceOnlyTexts texts;
    return texts;
  }
  /// The text kept for `path`, or the whole input read now and kept.
  std::string peek_or_read(const std::string& path) {
    std::lock_guard lock(mutex_);
    auto it = texts_.find(path);
    if (it == texts_.end()) it = texts_.emplace(path, read_file(path)).first;
    return it->second;
  }
  /// The text kept for `path`, no longer kept; nothing if none is.
  std::optional<std::string> take(const std::string& path) {
    std::lock_guard lock(mutex_);
    auto it = texts_.find(path);
    if (it == texts_.end()) return std::nullopt;
    std::string text = std::move(it->second);
    texts_.erase(it);
    return text;
  }

 private:
  std::mutex mutex_;
  std::map<std::string, std::string> texts_;
};

}  // namespace

CsvTable read_csv(const std::string& path, const std::vector<ColumnSelector>& columns,
                  const CsvReadOptions& options) {
  if (mat_internal::is_mat_path(path)) return mat_internal::read_mat(path, columns, options);
  if (read_once_only(path))
    if (std::optional<std::string> text = OnceOnlyTexts::instance().take(path))
      return read_csv_text(*text, path, columns, options);
  Parser parser(path, columns, options);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  if (!feed_mapped(path, parser))
    feed_file(
        path, parser,
        [&](const char* data, std::size_t size, bool eof) { return parser.consume_parallel(data, size, eof); },
        [] { return false; });
  return parser.finish();
}

CsvTable read_csv_text(std::string_view text, const std::string& source,
                       const std::vector<ColumnSelector>& columns, const CsvReadOptions& options) {
  if (mat_internal::starts_like_mat(text))  // matio reads from a path only
    throw DataError(source + ": a MAT file, read here from a pipe or stdin; MAT files are read from their "
                             "path: give the file's name");
  Parser parser(source, columns, options);
  if (text.empty()) return parser.finish();
  feed_windows(parser, text.data(), text.size(), [](std::size_t) {});
  return parser.finish();
}

std::vector<std::string> read_csv_header(const std::string& path, const CsvReadOptions& options) {
  if (mat_internal::is_mat_path(path)) return mat_internal::read_mat_header(path);
  if (read_once_only(path)) {
    // Read whole and kept for the read_csv of its columns: the same bytes, one open.
    const std::string text = OnceOnlyTexts::instance().peek_or_read(path);
    CsvReadOptions o = options;
    o.min_rows = 0;
    return read_csv_text(text, path, {ColumnSelector::by_index(1)}, o).header;
  }
  // A selector that matches the first column by position, only to get through the header.
  Parser parser(path, {ColumnSelector::by_index(1)}, options);
  try {
    feed_file(
        path, parser, [&](const char* data, std::size_t size, bool eof) { return parser.consume(data, size, eof, true); },
        [&] { return parser.have_header(); });
  } catch (const DataError&) {
    if (!parser.have_header()) throw;
  }
  if (!parser.have_header()) throw DataError(path + ": the file is empty (no header row)");
  return parser.header();
}

}  // namespace cablelash
