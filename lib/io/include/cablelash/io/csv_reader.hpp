#pragma once
// Reading logged CSV files: the project's own reader, because real logs have odd column
// names ("Tendon Disp."), semicolons or tabs, quotes, CRLF and comment lines, and can be
// tens of millions of rows long.
//
//   using namespace cablelash;
//   const CsvTable log = read_csv("log.csv", {ColumnSelector::parse("Time"),
//                                             ColumnSelector::parse("Tendon Disp."),
//                                             ColumnSelector::by_index(7)});
//   require_rows(log, 10);
//   require_increasing(log, 0);              // "log.csv:57: ... not increasing ..."
//   const std::vector<double>& v = log.column("Tendon Disp.");
//
// What it accepts: one header row (the first line that is neither blank nor a comment);
// the delimiter detected from the header (the most frequent of ',', ';', '\t' outside
// quotes) unless given; fields quoted with '"' ("" inside is a quote; a quoted field may
// hold delimiters and newlines); LF or CRLF line ends; lines whose first non-blank
// character is '#' and blank lines anywhere (skipped); spaces around a field.
// Numbers are parsed with std::from_chars and must use the whole field (a leading '+' is
// allowed); NaN and infinity are rejected. Only the chosen columns are parsed, but every
// row must have as many fields as the header.
//
// Errors say where and what, and nothing is returned:
//   InputError (exit 66) the file cannot be opened or read;
//   DataError (exit 65)  empty file, header only, a missing column (listing those that
//                        exist), a wrong field count, a cell that is not a finite number
//                        ("log.csv:57:2: 'abc' is not a number (column "v")").
//
// Speed: a regular file is mapped (mmap) and read window by window; within a window
// without quotes the lines are split into pieces parsed in parallel (TBB) by a tight
// scanner for plain "[-]digits[.digits]" numbers (exact: Clinger's fast path, else
// std::from_chars). A piece that meets anything else (a comment, a blank line, spaces
// around a field, a bad cell, a wrong field count) is parsed again by the general
// sequential parser, so results and error messages are exactly those of that parser and
// do not depend on the number of threads.
//
// Memory: the file is mapped window by window and released behind, so the only large
// allocations are the chosen columns (8 bytes per value, reserved from an estimate of
// the row count). A file truncated while it is being read may end the process (SIGBUS).
//
// MATLAB logs: a path ending in ".mat", or a file starting with a MAT v5/v7.3 header, is
// read by its variables instead (through matio): the same table, its header the columns
// the file offers ("Stroke", "markers[1]" .. "markers[3]"), and messages naming
// variable and sample ("log.mat: Stroke(57)"). See docs/matlab.md.
#include <cstddef>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace cablelash {

/// Which column to read: by its header name or by its 1-based position.
struct ColumnSelector {
  std::string name;       //!< header name, matched exactly after trimming spaces; may be empty
  std::size_t index = 0;  //!< 1-based column number; 0 = choose by name only

  /// Chooses the column whose header is exactly `name`.
  [[nodiscard]] static ColumnSelector by_name(std::string name);
  /// Chooses the `one_based`-th column (1 = first).
  [[nodiscard]] static ColumnSelector by_index(std::size_t one_based);
  /// Command-line spelling: a header name; an all-digit spec ("3") that is not a header
  /// name chooses the column by 1-based position. So a column literally named "3" still
  /// wins over position 3.
  [[nodiscard]] static ColumnSelector parse(const std::string& spec);

  /// How to name it in messages: "Tendon Disp." or "#3".
  [[nodiscard]] std::string describe() const;
};

/// How to read a file. The defaults fit almost every log.
struct CsvReadOptions {
  char delimiter = '\0';    //!< field separator; '\0' = detect from the header row
  char comment = '#';       //!< a line starting with this (after blanks) is skipped; '\0' = none
  std::size_t min_rows = 1; //!< fewer data rows than this is a DataError
  /// Plain rows are parsed in parallel, in pieces of about this many bytes split at line
  /// ends (0 = 128 KiB). The result never depends on it or on the number of threads.
  std::size_t chunk_bytes = 0;
  /// false: every record goes through the general (sequential) parser; same results,
  /// slower. For tests that compare the two paths.
  bool fast_path = true;
};

/// Where a table came from: a CSV's rows are lines of text; a MAT file's are samples of
/// its variables (messages say "log.mat: Stroke(57)", not a line and field).
enum class LogFormat { csv, mat };

/// The chosen columns of one CSV file (or MAT file), as numbers.
struct CsvTable {
  std::string source;                       //!< file name used in messages
  LogFormat format = LogFormat::csv;        //!< what `source` is
  char delimiter = ',';                     //!< the delimiter that was used
  std::vector<std::string> header;          //!< every column name in file order
  std::vector<std::string> names;           //!< the chosen columns' names, in selection order
  std::vector<std::size_t> positions;       //!< the chosen columns' 1-based positions
  std::vector<std::vector<double>> columns; //!< the chosen columns' values, in selection order

  /// Number of data rows.
  [[nodiscard]] std::size_t rows() const noexcept { return columns.empty() ? 0 : columns[0].size(); }

  /// The values of a chosen column by its header name; DataError if it was not chosen.
  [[nodiscard]] const std::vector<double>& column(std::string_view name) const;

  /// The 1-based line in the file that holds data row `row` (0-based), counting the
  /// header, comments, blank lines and newlines inside quoted fields. For a MAT file the
  /// 1-based sample number.
  [[nodiscard]] std::size_t line_of(std::size_t row) const;

  /// What line_of counts, for messages: "line", or "sample" for a MAT file.
  [[nodiscard]] const char* line_word() const noexcept { return format == LogFormat::mat ? "sample" : "line"; }

  /// "log.csv:57" or, with the chosen column `selected` (0-based in `columns`), "log.csv:57:2".
  /// A MAT file: "log.mat: sample 57" and "log.mat: Stroke(57)" or "log.mat: markers(57,2)".
  [[nodiscard]] std::string where(std::size_t row) const;
  [[nodiscard]] std::string where(std::size_t row, std::size_t selected) const;

  /// The header names joined for a message: "Time, Tendon Disp., Angle x", each escaped,
  /// at most 20 ("... and 999,980 more").
  [[nodiscard]] std::string header_list() const;

  /// Rows from which the line number jumps: (first row, line of that row). Kept sparse so
  /// line numbers cost nothing for files without comments. Filled by the reader.
  std::vector<std::pair<std::size_t, std::size_t>> line_marks;
};

/// Reads the chosen columns of the CSV file at `path` (see the top of this header).
[[nodiscard]] CsvTable read_csv(const std::string& path, const std::vector<ColumnSelector>& columns,
                                const CsvReadOptions& options = {});

/// Same, from text in memory; `source` names it in messages.
[[nodiscard]] CsvTable read_csv_text(std::string_view text, const std::string& source,
                                     const std::vector<ColumnSelector>& columns,
                                     const CsvReadOptions& options = {});

/// Only the header names of the file (for listing columns or choosing defaults). An input
/// that can be read only once (a FIFO, /dev/stdin, <(...)) is read whole and kept for the
/// next read_csv of the same path, which then parses those bytes instead of opening it
/// again (CsvInput does the same for one input without the keeping).
[[nodiscard]] std::vector<std::string> read_csv_header(const std::string& path,
                                                       const CsvReadOptions& options = {});

/// DataError "log.csv: 3 data rows, at least 10 needed (why)" if there are too few rows.
void require_rows(const CsvTable& table, std::size_t min_rows, std::string_view why = "");

/// DataError naming file and line where chosen column `selected` (0-based) is not
/// strictly increasing: "log.csv:57: "Time" is not increasing: 1.25 after 1.25".
void require_increasing(const CsvTable& table, std::size_t selected);

}  // namespace cablelash
