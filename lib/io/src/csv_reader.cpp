#include "cablelash/io/csv_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <system_error>

#include <string.h>  // memrchr (GNU)
#include <sys/mman.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "cablelash/core/error.hpp"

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
  // line_marks is sorted by row; the last mark at or before `row` gives the offset.
  auto it = std::upper_bound(line_marks.begin(), line_marks.end(), row,
                             [](std::size_t r, const auto& mark) { return r < mark.first; });
  if (it == line_marks.begin()) return row + 2;  // no marks: header on line 1
  --it;
  return it->second + (row - it->first);
}

std::string CsvTable::where(std::size_t row) const {
  return source + ":" + std::to_string(line_of(row));
}

std::string CsvTable::where(std::size_t row, std::size_t selected) const {
  return where(row) + ":" + std::to_string(positions.at(selected));
}

std::string CsvTable::header_list() const {
  std::string out;
  for (std::size_t i = 0; i < header.size(); ++i) {
    if (i) out += ", ";
    out += header[i];
  }
  return out;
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
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (!(x[i] > x[i - 1])) {
      char a[32], b[32];
      auto ra = std::to_chars(a, a + sizeof a, x[i]);
      auto rb = std::to_chars(b, b + sizeof b, x[i - 1]);
      throw DataError(table.where(i, selected) + ": \"" + table.names[selected] +
                      "\" is not increasing: " + std::string(a, ra.ptr) + " after " +
                      std::string(b, rb.ptr) + " (line " + std::to_string(table.line_of(i - 1)) + ")");
    }
  }
}

// ---------------------------------------------------------------- the parser

namespace {

constexpr std::size_t kBlockBytes = std::size_t{1} << 22;  // 4 MiB: large enough to amortise
                                                            // reads, small next to the columns
constexpr std::size_t kChunkBytes = std::size_t{1} << 17;   // 128 KiB: a parallel piece
constexpr std::size_t kWindowBytes = std::size_t{1} << 22;  // 4 MiB: pieces parsed at once

bool is_blank(char c, char delimiter) noexcept {
  return c == ' ' || (c == '\t' && delimiter != '\t') || c == '\r';
}

std::string shown(std::string_view field) {
  constexpr std::size_t kMax = 40;
  if (field.size() <= kMax) return std::string(field);
  return std::string(field.substr(0, kMax)) + "...";
}

/// Splits one record (quotes allowed) into unescaped, trimmed fields.
void split_record(std::string_view rec, char delim, std::vector<std::string>& out) {
  out.clear();
  std::string cur;
  bool in_quotes = false;
  bool was_quoted = false;
  auto finish = [&] {
    if (!was_quoted) {
      std::size_t b = 0, e = cur.size();
      while (b < e && is_blank(cur[b], delim)) ++b;
      while (e > b && is_blank(cur[e - 1], delim)) --e;
      cur = cur.substr(b, e - b);
    }
    out.push_back(std::move(cur));
    cur.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0; i < rec.size(); ++i) {
    const char c = rec[i];
    if (in_quotes) {
      if (c == '"') {
        if (i + 1 < rec.size() && rec[i + 1] == '"') {
          cur += '"';
          ++i;
        } else {
          in_quotes = false;
        }
      } else {
        cur += c;
      }
    } else if (c == '"') {
      // A quote opens a quoted field only at its start (after blanks); the blanks go.
      if (std::all_of(cur.begin(), cur.end(), [&](char x) { return is_blank(x, delim); })) {
        cur.clear();
        in_quotes = true;
        was_quoted = true;
      } else {
        cur += c;
      }
    } else if (c == delim) {
      finish();
    } else if (was_quoted) {
      if (!is_blank(c, delim)) cur += c;  // text after a closing quote: keep (it will fail to parse)
    } else {
      cur += c;
    }
  }
  finish();
}

char detect_delimiter(std::string_view header) {
  std::size_t counts[3] = {0, 0, 0};
  const char cands[3] = {',', ';', '\t'};
  bool in_quotes = false;
  for (char c : header) {
    if (c == '"') in_quotes = !in_quotes;
    if (in_quotes) continue;
    for (int k = 0; k < 3; ++k)
      if (c == cands[k]) ++counts[k];
  }
  int best = 0;
  for (int k = 1; k < 3; ++k)
    if (counts[k] > counts[best]) best = k;
  return counts[best] > 0 ? cands[best] : ',';
}

/// Clinger's fast path: [-]digits[.digits] with at most 19 digits whose digits, read as
/// an integer M, satisfy M <= 2^53, and at most 22 decimals, is M / 10^k with both M and
/// 10^k exact doubles, so the one correctly rounded division gives exactly the correctly
/// rounded value that from_chars gives, several times faster. Returns the end of the
/// number, or nullptr when the text is anything else (exponent, more digits, junk), which
/// then goes to from_chars. `Bounded`: check p < e; otherwise the caller guarantees a
/// character that is not part of a number before e (a '\n').
template <bool Bounded>
inline const char* parse_simple_decimal(const char* p, const char* e, double& out) noexcept {
  static constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  constexpr std::uint64_t kExact = std::uint64_t{1} << 53;
  auto more = [&]() noexcept { return !Bounded || p < e; };
  auto digit = [&]() noexcept { return static_cast<unsigned>(*p - '0') < 10u; };
  const bool neg = more() && *p == '-';
  if (neg) ++p;
  std::uint64_t mant = 0;
  const char* const int_begin = p;
  while (more() && digit()) {
    mant = mant * 10 + static_cast<unsigned>(*p - '0');
    ++p;
  }
  std::ptrdiff_t digits = p - int_begin, decimals = 0;
  if (more() && *p == '.') {
    ++p;
    const char* const frac_begin = p;
    while (more() && digit()) {
      mant = mant * 10 + static_cast<unsigned>(*p - '0');
      ++p;
    }
    decimals = p - frac_begin;
    digits += decimals;
  }
  // (more than 19 digits may have wrapped mant: rejected before it is looked at)
  if (digits == 0 || digits > 19 || decimals > 22 || mant > kExact) return nullptr;
  if (more() && (*p == 'e' || *p == 'E' || *p == '.')) return nullptr;
  double x = static_cast<double>(mant);
  if (decimals) x /= kPow10[decimals];
  out = neg ? -x : x;
  return p;
}

/// Asks for transparent huge pages on the page-aligned inside of a large buffer that is
/// about to be filled: one page fault per 2 MiB instead of per 4 KiB, which is a good part
/// of the time of filling 10^7-row columns. Only a hint; ignored where not supported.
void advise_huge_pages(void* data, std::size_t bytes) noexcept {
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

/// How the fast path lays out a plain row: per field, the chunk buffer it goes to.
struct FastPlan {
  char delim = ',';
  char comment = '#';
  std::size_t nfields = 0;
  std::vector<int> slot;        // per field: index into the chunk's buffers, -1 = skipped
  std::vector<std::size_t> col_slot;  // per chosen column: its buffer
  std::size_t nslots = 0;
};

/// One piece of a window, parsed by the fast path on its own.
struct ChunkOut {
  std::vector<std::vector<double>> values;  // per slot
  std::size_t rows = 0;
  bool ok = true;  // false: the piece needs the general parser
};

/// The fast path over [p, e), whole lines (e[-1] == '\n') without quotes: every line a
/// row of exactly nfields fields, chosen fields plain numbers with nothing around them,
/// LF or CRLF. Anything else (blank, comment, blanks around a field, bad cell, wrong
/// count, non-finite) returns false and the piece goes to the general parser, which then
/// accepts it or throws its own error.
bool parse_fast(const char* p, const char* const e, const FastPlan& plan, ChunkOut& out) {
  out.rows = 0;
  out.ok = true;
  out.values.resize(plan.nslots);
  for (auto& v : out.values) v.clear();
  const char delim = plan.delim;
  const char comment = plan.comment;
  const int* const slot = plan.slot.data();
  const std::size_t last = plan.nfields - 1;
  std::vector<double>* const values = out.values.data();
  std::size_t rows = 0;
  while (p < e) {
    const char c0 = *p;
    if (c0 == '\n' || c0 == '\r' || c0 == ' ' || c0 == '\t' || c0 == comment) return out.ok = false;
    for (std::size_t f = 0;; ++f) {
      const int s = slot[f];
      if (s >= 0) {
        double x;
        const char* q = parse_simple_decimal<false>(p, e, x);
        if (!q) {
          const auto r = std::from_chars(p, e, x);
          if (r.ec != std::errc() || r.ptr == p || !std::isfinite(x)) return out.ok = false;
          q = r.ptr;
        }
        values[s].push_back(x);
        p = q;
      } else {
        while (*p != delim && *p != '\n') ++p;
      }
      if (f == last) break;
      if (*p != delim) return out.ok = false;
      ++p;
    }
    if (*p == '\r') ++p;
    if (*p != '\n') return out.ok = false;
    ++p;
    ++rows;
  }
  out.rows = rows;
  return true;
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
    used = static_cast<std::size_t>(seg_end - data);
    // The last line without a line end, at the end of the file.
    if (eof && seg_end < end) used += consume(seg_end, static_cast<std::size_t>(end - seg_end), true);
    return used;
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
        throw DataError(table_.source + ": column \"" + sel.describe() + "\" not found; columns are: " +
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
    msg += " (column \"" + table_.names[out_col] + "\")";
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

struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};

/// Feeds the file to `step(data, size, eof) -> bytes used` block by block (for what
/// cannot be mapped: pipes, devices); stops early once `stop()` is true.
template <class Step, class Stop>
void feed_file(const std::string& path, Parser& parser, Step step, Stop stop) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path + ": cannot open: " + std::strerror(errno));
  const auto total = std::filesystem::file_size(path, ec);
  std::vector<char> buf(kBlockBytes);
  std::size_t have = 0;
  std::size_t consumed_total = 0;
  bool eof = false;
  while (!eof) {
    if (have == buf.size()) buf.resize(buf.size() * 2);  // one record longer than a block
    const std::size_t got = std::fread(buf.data() + have, 1, buf.size() - have, f.get());
    if (got == 0) {
      if (std::ferror(f.get())) throw InputError(path + ": read failed: " + std::strerror(errno));
      eof = true;
    }
    have += got;
    const std::size_t used = step(buf.data(), have, eof);
    consumed_total += used;
    if (!ec) parser.reserve_for(static_cast<std::size_t>(total), consumed_total);
    std::memmove(buf.data(), buf.data() + used, have - used);
    have -= used;
    if (stop()) return;
  }
}

/// Feeds [base, base+size) to parser.consume_parallel window by window: a small first
/// window (the header, and the row estimate the columns are reserved from), then
/// kWindowBytes at a time (doubled while one record is longer). After each window
/// `release(upto)`: the text before base + upto is no longer needed.
template <class Release>
void feed_windows(Parser& parser, const char* base, std::size_t size, Release release) {
  std::size_t pos = 0, window = 65536;
  for (;;) {
    const std::size_t len = std::min(window, size - pos);
    const bool eof = pos + len == size;
    const std::size_t used = parser.consume_parallel(base + pos, len, eof);
    pos += used;
    if (eof) return;
    parser.reserve_for(size, pos);
    window = used == 0 ? 2 * len : kWindowBytes;
    release(pos);
  }
}

struct Unmap {
  std::size_t size = 0;
  void operator()(void* p) const noexcept { ::munmap(p, size); }
};

/// Reads a regular, non-empty file through a read-only mapping, releasing the pages
/// behind the parser as it goes. False (nothing read) if the file cannot be mapped.
bool feed_mapped(const std::string& path, Parser& parser) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // the block reader says why
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0) {
    ::close(fd);
    return false;
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  void* const m = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);  // the mapping stays valid
  if (m == MAP_FAILED) return false;
  const std::unique_ptr<void, Unmap> guard(m, Unmap{size});
  auto* const base = static_cast<char*>(m);
  ::madvise(base, size, MADV_SEQUENTIAL);
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  std::size_t released = 0;
  feed_windows(parser, base, size, [&](std::size_t upto) {
    const std::size_t to = upto / page * page;
    if (to > released) {
      ::madvise(base + released, to - released, MADV_DONTNEED);  // keeps RSS to a window
      released = to;
    }
  });
  return true;
}

}  // namespace

CsvTable read_csv(const std::string& path, const std::vector<ColumnSelector>& columns,
                  const CsvReadOptions& options) {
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
  Parser parser(source, columns, options);
  if (text.empty()) return parser.finish();
  feed_windows(parser, text.data(), text.size(), [](std::size_t) {});
  return parser.finish();
}

std::vector<std::string> read_csv_header(const std::string& path, const CsvReadOptions& options) {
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
