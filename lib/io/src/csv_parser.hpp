#pragma once
// Internal to cablelash::io (CSV reader): the record parser. It takes text window by
// window, splits plain pieces among threads for the fast path, parses the rest (quotes,
// comments, blanks, bad cells) sequentially, and owns the table it fills.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

#include <sys/mman.h>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "csv_fast_path.hpp"
#include "csv_tokenizer.hpp"

namespace cablelash::csv_internal {

constexpr std::size_t kBlockBytes = std::size_t{1} << 22;  // 4 MiB: large enough to amortise
                                                            // reads, small next to the columns
constexpr std::size_t kChunkBytes = std::size_t{1} << 17;   // 128 KiB: a parallel piece
constexpr std::size_t kWindowBytes = std::size_t{1} << 22;  // 4 MiB: pieces parsed at once

/// Asks for transparent huge pages on the page-aligned inside of a large buffer that is
/// about to be filled: one page fault per 2 MiB instead of per 4 KiB, which is a good part
/// of the time of filling 10^7-row columns. Only a hint; ignored where not supported.
inline void advise_huge_pages(void* data, std::size_t bytes) noexcept {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{1} << 21;
  if (bytes < 4 * kHuge) return;
  const auto b = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto e = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  if (e > b) ::madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

class Parser {
 public:
  Parser(std::string source, const std::vector<ColumnSelector>& selectors, const CsvReadOptions& options)
      : selectors_(selectors), options_(options) {
    table_.source = std::move(source);
    if (selectors_.empty()) throw UsageError(table_.source + ": no columns chosen to read");
  }

  /// Consumes complete records from [data, data+size). Returns the number of bytes used;
  /// an incomplete last record is left unless `eof`.
  /// `until_header`: stop after the header record.
  std::size_t consume(const char* data, std::size_t size, bool eof, bool until_header = false) {
    const char* p = data;
    const char* const end = data + size;
    while (p < end) {
      const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
      const char* rec_end = nl ? nl : end;
      if (!nl && !eof) break;
      std::size_t extra_lines = 0;
      bool quoted = std::memchr(p, '"', static_cast<std::size_t>(rec_end - p)) != nullptr;
      // A comment line ends at its newline, quotes or not: the provenance line's JSON holds
      // an argument's '"' escaped as \", an odd count that opened a "quoted field".
      if (quoted && is_comment_line(p, rec_end)) quoted = false;
      if (quoted) {
        // A newline inside quotes does not end the record: find the true end.
        bool in_q = false;
        const char* q = p;
        for (; q < end; ++q) {
          if (*q == '"') in_q = !in_q;
          else if (*q == '\n') {
            if (!in_q) break;
            ++extra_lines;
          }
        }
        if (q == end && !eof) break;  // need more data
        if (in_q && eof) throw DataError(table_.source + ":" + std::to_string(line_ + 1) +
                                         ": a quoted field is not closed before the end of the file");
        rec_end = q;
        nl = q < end ? q : nullptr;
      }
      ++line_;
      const std::size_t first_line = line_;
      line_ += extra_lines;
      const char* e = rec_end;
      if (e > p && e[-1] == '\r') --e;
      handle_record(p, e, quoted, first_line);
      p = nl ? nl + 1 : end;
      if (until_header && have_header_) break;
    }
    return static_cast<std::size_t>(p - data);
  }

  /// Same contract as consume(), but plain text goes through the parallel fast path:
  /// [data, data+size) is cut at line ends into pieces of chunk_bytes, parsed at once into
  /// their own buffers, then appended in order; a piece the fast path refuses is parsed
  /// again by consume(), which knows the exact line numbers. A window holding a quote goes
  /// to consume() whole (a quoted field may hold newlines, so lines are not records).
  std::size_t consume_parallel(const char* data, std::size_t size, bool eof) {
    std::size_t used = 0;
    if (!have_header_) used = consume(data, size, eof, true);
    if (!have_header_ || !options_.fast_path || !fast_ok_) return used + consume(data + used, size - used, eof);
    const char* const b = data + used;
    const char* const end = data + size;
    if (b == end) return used;
    if (std::memchr(b, '"', static_cast<std::size_t>(end - b))) return used + consume(b, size - used, eof);
    const char* last_nl = static_cast<const char*>(::memrchr(b, '\n', static_cast<std::size_t>(end - b)));
    const char* const seg_end = last_nl ? last_nl + 1 : b;
    // Pieces: fixed byte offsets moved to the next line start, so independent of threads.
    const std::size_t step = options_.chunk_bytes ? options_.chunk_bytes : kChunkBytes;
    starts_.clear();
    starts_.push_back(b);
    for (const char* s = b; static_cast<std::size_t>(seg_end - s) > step;) {
      const char* nl = static_cast<const char*>(std::memchr(s + step, '\n', static_cast<std::size_t>(seg_end - s - step)));
      if (!nl || nl + 1 >= seg_end) break;
      s = nl + 1;
      starts_.push_back(s);
    }
    starts_.push_back(seg_end);
    const std::size_t pieces = starts_.size() - 1;
    if (chunks_.size() < pieces) chunks_.resize(pieces);
    auto run = [&](std::size_t i) { parse_fast(starts_[i], starts_[i + 1], plan_, chunks_[i]); };
    if (pieces == 1) {
      run(0);
    } else {
      tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pieces, 1), [&](const tbb::blocked_range<std::size_t>& r) {
        for (std::size_t i = r.begin(); i < r.end(); ++i) run(i);
      });
    }
    if (std::all_of(chunks_.begin(), chunks_.begin() + static_cast<std::ptrdiff_t>(pieces),
                    [](const ChunkOut& c) { return c.ok; })) {
      append_fast_pieces(pieces);
    } else {
      append_pieces(pieces);
    }
    used = static_cast<std::size_t>(seg_end - data);
    // The last line without a line end, at the end of the file.
    if (eof && seg_end < end) used += consume(seg_end, static_cast<std::size_t>(end - seg_end), true);
    return used;
  }

  /// Appends the window's pieces, all parsed by the fast path: each column filled by its
  /// own task (the copies write the columns' fresh pages, whose faults, zeroing 2 MiB
  /// pages, took a third of the reading time on one thread).
  void append_fast_pieces(std::size_t pieces) {
    for (std::size_t i = 0; i < pieces; ++i) {
      const ChunkOut& c = chunks_[i];
      if (c.rows == 0) continue;
      // Rows of a fast piece are consecutive lines; only its first may need a line mark.
      if (line_ + 1 != expected_line()) table_.line_marks.emplace_back(rows_, line_ + 1);
      rows_ += c.rows;
      line_ += c.rows;
    }
    tbb::parallel_for(std::size_t{0}, table_.columns.size(), [&](std::size_t k) {
      std::vector<double>& column = table_.columns[k];
      for (std::size_t i = 0; i < pieces; ++i) {
        const auto& src = chunks_[i].values[plan_.col_slot[k]];
        column.insert(column.end(), src.begin(), src.end());
      }
    });
  }

  /// Appends the window's pieces in order, those the fast path gave up on parsed again.
  void append_pieces(std::size_t pieces) {
    for (std::size_t i = 0; i < pieces; ++i) {
      const ChunkOut& c = chunks_[i];
      if (!c.ok) {
        consume(starts_[i], static_cast<std::size_t>(starts_[i + 1] - starts_[i]), false);
        continue;
      }
      if (c.rows == 0) continue;
      // Rows of a fast piece are consecutive lines; only its first may need a line mark.
      if (line_ + 1 != expected_line()) table_.line_marks.emplace_back(rows_, line_ + 1);
      for (std::size_t k = 0; k < table_.columns.size(); ++k) {
        const auto& src = c.values[plan_.col_slot[k]];
        table_.columns[k].insert(table_.columns[k].end(), src.begin(), src.end());
      }
      rows_ += c.rows;
      line_ += c.rows;
    }
  }

  void reserve_for(std::size_t total_bytes, std::size_t bytes_seen) {
    if (reserved_ || rows_ == 0 || bytes_seen == 0 || table_.columns.empty()) return;
    reserved_ = true;
    const double per_row = static_cast<double>(bytes_seen) / static_cast<double>(rows_);
    const auto estimate = static_cast<std::size_t>(static_cast<double>(total_bytes) / per_row * 1.02) + 16;
    for (auto& c : table_.columns) {
      c.reserve(estimate);
      advise_huge_pages(c.data(), c.capacity() * sizeof(double));
    }
  }

  CsvTable finish() {
    if (!have_header_) throw DataError(table_.source + ": the file is empty (no header row)");
    if (rows_ == 0) throw DataError(table_.source + ": has a header but no data rows");
    if (rows_ < options_.min_rows) require_rows(table_, options_.min_rows);
    // The reservation's unused tail was never written, so it holds address space, not
    // memory; shrinking would copy the whole column (a tenth of the reading time at 10^7
    // rows). Only a reservation more than twice too large is given back.
    for (auto& c : table_.columns)
      if (c.capacity() / 2 > c.size()) c.shrink_to_fit();
    return std::move(table_);
  }

  bool have_header() const { return have_header_; }
  std::vector<std::string> header() const { return table_.header; }

 private:
  bool is_comment_line(const char* b, const char* e) const {
    if (options_.comment == '\0') return false;
    while (b < e && (*b == ' ' || *b == '\t' || *b == '\r')) ++b;
    return b < e && *b == options_.comment;
  }

  void handle_record(const char* b, const char* e, bool quoted, std::size_t line) {
    if (line == 1 && e - b >= 3 && static_cast<unsigned char>(b[0]) == 0xEF &&
        static_cast<unsigned char>(b[1]) == 0xBB && static_cast<unsigned char>(b[2]) == 0xBF)
      b += 3;  // UTF-8 byte order mark, as spreadsheet programs write it
    // Blank and comment lines are skipped wherever they are.
    const char* s = b;
    while (s < e && (*s == ' ' || *s == '\t' || *s == '\r')) ++s;
    if (s == e) return;
    if (options_.comment != '\0' && *s == options_.comment) return;
    if (!have_header_) {
      parse_header(std::string_view(b, static_cast<std::size_t>(e - b)));
      return;
    }
    // Line numbers: a mark wherever the line is not the one after the previous row's.
    if (line != expected_line()) table_.line_marks.emplace_back(rows_, line);
    if (quoted) parse_quoted_row(std::string_view(b, static_cast<std::size_t>(e - b)), line);
    else parse_plain_row(b, e, line);
    ++rows_;
  }

  /// The line the next row would have without a new mark.
  std::size_t expected_line() const {
    return table_.line_marks.empty() ? rows_ + 2
                                     : table_.line_marks.back().second + (rows_ - table_.line_marks.back().first);
  }

  void parse_header(std::string_view rec) {
    delim_ = options_.delimiter != '\0' ? options_.delimiter : detect_delimiter(rec);
    table_.delimiter = delim_;
    split_record(rec, delim_, table_.header);
    have_header_ = true;
    nfields_ = table_.header.size();
    // Resolve the selectors: name first, then (all-digit spec) position.
    for (const auto& sel : selectors_) {
      std::size_t pos = 0;
      if (!sel.name.empty()) {
        auto it = std::find(table_.header.begin(), table_.header.end(), sel.name);
        if (it != table_.header.end()) pos = static_cast<std::size_t>(it - table_.header.begin()) + 1;
      }
      if (pos == 0 && sel.index != 0) {
        if (sel.index > nfields_)
          throw DataError(table_.source + ": column " + std::to_string(sel.index) + " does not exist: the file has " +
                          std::to_string(nfields_) + " columns: " + table_.header_list());
        pos = sel.index;
      }
      if (pos == 0)
        throw DataError(table_.source + ": column \"" + quote_for_message(sel.describe()) + "\" not found; columns are: " +
                        table_.header_list());
      table_.positions.push_back(pos);
      table_.names.push_back(table_.header[pos - 1]);
    }
    table_.columns.resize(selectors_.size());
    // Fields in file order, each with the output column(s) it feeds.
    order_.clear();
    for (std::size_t k = 0; k < table_.positions.size(); ++k) order_.push_back({table_.positions[k] - 1, k});
    std::sort(order_.begin(), order_.end());
    // The fast path: each chosen field parsed once into a buffer (a column chosen twice
    // shares it). Only delimiters that cannot be part of a number, a blank or a line end.
    plan_ = FastPlan{};
    plan_.delim = delim_;
    plan_.comment = options_.comment;
    plan_.nfields = nfields_;
    plan_.slot.assign(nfields_, -1);
    plan_.col_slot.assign(table_.positions.size(), 0);
    for (const auto& [f, k] : order_) {
      if (plan_.slot[f] < 0) plan_.slot[f] = static_cast<int>(plan_.nslots++);
      plan_.col_slot[k] = static_cast<std::size_t>(plan_.slot[f]);
    }
    const unsigned char d = static_cast<unsigned char>(delim_);
    fast_ok_ = nfields_ > 0 && d != 0 && !std::isalnum(d) && std::strchr(" .+-\r\n\"", delim_) == nullptr;
  }

  [[noreturn]] void bad_cell(std::string_view field, std::size_t line, std::size_t out_col,
                             const char* what) const {
    std::string msg = table_.source + ":" + std::to_string(line) + ":" +
                      std::to_string(table_.positions[out_col]) + ": ";
    if (field.empty()) msg += "empty cell";
    else msg += "'" + shown(field) + "' " + what;
    msg += " (column \"" + quote_for_message(table_.names[out_col]) + "\")";
    throw DataError(msg);
  }

  [[noreturn]] void bad_count(std::size_t got, std::size_t line) const {
    throw DataError(table_.source + ":" + std::to_string(line) + ": " + std::to_string(got) + " field" +
                    (got == 1 ? "" : "s") + ", the header has " + std::to_string(nfields_));
  }

  /// Parses the number at the start of [p, e) up to the delimiter; returns the position of
  /// the delimiter (or e).
  const char* parse_number(const char* p, const char* e, std::size_t line, std::size_t out_col) {
    const char* f = p;
    while (f < e && is_blank(*f, delim_)) ++f;
    const char* num = f;
    if (num < e && *num == '+') ++num;
    double x = 0.0;
    if (const char* fast = parse_simple_decimal<true>(num, e, x)) {
      const char* q = fast;
      while (q < e && is_blank(*q, delim_)) ++q;
      if (q == e || *q == delim_) {
        table_.columns[out_col].push_back(x);
        return q;
      }
    }
    auto r = std::from_chars(num, e, x);
    const char* q = r.ptr;
    while (q < e && is_blank(*q, delim_)) ++q;
    if (r.ec != std::errc() || q == num || (q < e && *q != delim_) || (num > f && num < e && *num == '-')) {
      const char* fe = static_cast<const char*>(std::memchr(p, delim_, static_cast<std::size_t>(e - p)));
      std::string_view field(f, static_cast<std::size_t>((fe ? fe : e) - f));
      while (!field.empty() && is_blank(field.back(), delim_)) field.remove_suffix(1);
      if (r.ec == std::errc::result_out_of_range) bad_cell(field, line, out_col, "is out of range");
      bad_cell(field, line, out_col, "is not a number");
    }
    if (!std::isfinite(x))
      bad_cell(std::string_view(f, static_cast<std::size_t>(r.ptr - f)), line, out_col, "is not a finite number");
    table_.columns[out_col].push_back(x);
    return q;
  }

  void parse_plain_row(const char* p, const char* e, std::size_t line) {
    std::size_t field = 0;
    std::size_t next = 0;
    // Walk the fields; parse the chosen ones, skip the rest with memchr.
    for (;;) {
      const char* stop;
      if (next < order_.size() && order_[next].first == field) {
        stop = parse_number(p, e, line, order_[next].second);
        ++next;
        // The same column chosen twice: copy the value.
        while (next < order_.size() && order_[next].first == field) {
          table_.columns[order_[next].second].push_back(table_.columns[order_[next - 1].second].back());
          ++next;
        }
      } else {
        stop = static_cast<const char*>(std::memchr(p, delim_, static_cast<std::size_t>(e - p)));
        if (!stop) stop = e;
      }
      ++field;
      if (stop >= e) break;
      p = stop + 1;
    }
    if (field != nfields_) {
      // Undo this row's values so the error leaves nothing half-done (not strictly needed:
      // the table is discarded with the exception).
      bad_count(field, line);
    }
  }

  void parse_quoted_row(std::string_view rec, std::size_t line) {
    split_record(rec, delim_, scratch_);
    if (scratch_.size() != nfields_) bad_count(scratch_.size(), line);
    for (const auto& [f, k] : order_) {
      const std::string& cell = scratch_[f];
      const char* b = cell.data();
      const char* e = b + cell.size();
      // The field is already unquoted and isolated: a delimiter inside it is not a number.
      const char* stop = parse_number(b, e, line, k);
      if (stop != e) bad_cell(cell, line, k, "is not a number");
    }
  }

  std::vector<ColumnSelector> selectors_;
  CsvReadOptions options_;
  CsvTable table_;
  bool have_header_ = false;
  bool reserved_ = false;
  char delim_ = ',';
  std::size_t nfields_ = 0;
  std::size_t line_ = 0;
  std::size_t rows_ = 0;
  std::vector<std::pair<std::size_t, std::size_t>> order_;  // (0-based field, output column)
  std::vector<std::string> scratch_;
  FastPlan plan_;
  bool fast_ok_ = false;
  std::vector<const char*> starts_;  // piece starts of the current window, then its end
  std::vector<ChunkOut> chunks_;     // per piece, reused from window to window
};

}  // namespace cablelash::csv_internal
