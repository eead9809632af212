#pragma once
// Internal to cablelash::eval: what the sweep's source files share (sweep_grid, _settings,
// _table, _table_reader, _run, _merge .cpp). Nothing here is part of the library's API.
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstddef>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/eval/sweep.hpp"

namespace cablelash::sweep_detail {

// ---- numbers and fields of the flags and the table (sweep_grid.cpp, sweep_table.cpp)

bool parse_double(std::string_view text, double& x);

template <class Int>
bool parse_int(std::string_view text, Int& x) {
  const auto r = std::from_chars(text.data(), text.data() + text.size(), x);
  return !text.empty() && r.ec == std::errc() && r.ptr == text.data() + text.size();
}

std::vector<std::string_view> split(std::string_view text, char sep);

/// Fields of one line: plain fields, or "quoted" ones with "" for a quote (sweep_table.cpp).
bool split_fields(std::string_view line, std::vector<std::string>& fields);

// ---- the grid (sweep_grid.cpp)

/// The runs of a sweep, each made when asked for (a grid of any size holds its axes only).
class SweepGrid {
 public:
  explicit SweepGrid(const SweepSettings& s)
      : zs_(s.zeta.values(s.spacing)), ws_(s.omega.values(s.spacing)),
        lambdas_(s.adaptive ? s.adaptive->forgetting : std::vector<double>{0.0}), adaptive_(s.adaptive.has_value()),
        plants_(s.plants.size()) {
    if (s.baseline_none) baselines_.push_back({0, InverseKind::none, 0, 0, 0, -1, -1});
    if (s.baseline_exact) baselines_.push_back({0, InverseKind::exact, 0, 0, 0, -1, -1});
    for (double k : s.zhou_k) baselines_.push_back({0, InverseKind::zhou, k, 0, 0, -1, -1});
    per_plant_ = baselines_.size() + lambdas_.size() * zs_.size() * ws_.size();
  }
  [[nodiscard]] std::size_t size() const noexcept { return per_plant_ * std::max<std::size_t>(1, plants_); }
  /// Run `run`: the baselines, then λ outermost, each λ a whole ζ × ω grid (ζ-major); with
  /// many plants every run on each, the plant outermost.
  [[nodiscard]] SweepPoint point(std::size_t run) const {
    const std::size_t q = run % per_plant_;
    SweepPoint p;
    if (q < baselines_.size()) {
      p = baselines_[q];
    } else {
      const std::size_t g = q - baselines_.size(), cells = zs_.size() * ws_.size();
      const std::size_t l = g / cells, i = g % cells / ws_.size(), j = g % ws_.size();
      p = {0, InverseKind::smooth, 0, zs_[i], ws_[j], static_cast<long>(i), static_cast<long>(j), lambdas_[l],
           adaptive_ ? static_cast<long>(l) : -1};
    }
    p.run = run;
    if (plants_ > 0) p.plant_index = static_cast<long>(run / per_plant_);
    return p;
  }

 private:
  std::vector<double> zs_, ws_, lambdas_;
  bool adaptive_ = false;
  std::size_t plants_ = 0;
  std::vector<SweepPoint> baselines_;
  std::size_t per_plant_ = 0;
};

// ---- settings (sweep_settings.cpp)

/// Settings written before a servo's or an identified actuator's sweep left out the
/// scenario motor's load and integrator, which its runs never used: the same sweep.
bool same_sweep_but_unused_load(const nlohmann::json& before, const nlohmann::json& now);

// ---- the table's columns (sweep_table.cpp)

constexpr std::size_t kAdaptiveCounts = 8;
std::size_t adaptive_column_count(const TableLayout& layout);
std::vector<std::string> columns(const TableLayout& layout);
std::string header_row(const TableLayout& layout);

// ---- reading a table (sweep_table_reader.cpp; merge reads its shards side by side)

/// The lines of a file, read 64 KiB at a time (a table of any size is never held whole).
class LineReader {
 public:
  explicit LineReader(const std::string& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd_, &st) == 0 && S_ISDIR(st.st_mode)) {
      ::close(fd_);
      throw InputError(path + ": is a directory, not a file");
    }
  }
  ~LineReader() { ::close(fd_); }
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// The next line without its '\n' into `line`; false at the end. `whole` is false for a
  /// last line without a line end.
  bool next(std::string& line, bool& whole) {
    line.clear();
    for (;;) {
      if (pos_ == end_) {
        if (!fill()) {
          whole = false;
          return !line.empty();
        }
      }
      const char* nl = static_cast<const char*>(std::memchr(buffer_ + pos_, '\n', end_ - pos_));
      if (nl != nullptr) {
        const std::size_t n = static_cast<std::size_t>(nl - (buffer_ + pos_));
        line.append(buffer_ + pos_, n);
        pos_ += n + 1;
        whole = true;
        return true;
      }
      line.append(buffer_ + pos_, end_ - pos_);
      pos_ = end_;
    }
  }

 private:
  bool fill() {
    for (;;) {
      const ssize_t n = ::read(fd_, buffer_, sizeof buffer_);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw InputError(path_ + ": read failed: " + std::strerror(errno));
      pos_ = 0;
      end_ = static_cast<std::size_t>(n);
      return n > 0;
    }
  }
  std::string path_;
  int fd_ = -1;
  char buffer_[1 << 16];
  std::size_t pos_ = 0, end_ = 0;
};

/// A sweep table read one row at a time (the parser of read_sweep_file): head() reads the
/// `#` lines and the header row, next() each row in file order, so that merge reads its
/// shards side by side, each in bounded memory.
class SweepTableReader {
 public:
  SweepTableReader(const std::string& path, bool allow_torn_tail)
      : reader_(std::make_unique<LineReader>(path)), path_(path), allow_torn_tail_(allow_torn_tail) {
    f_.path = path;
  }
  /// Up to the header row (DataError as read_sweep_file).
  const SweepFile& head() {
    SweepRow unused;
    if (!have_header && !ended_) (void)step(unused, true);
    return f_;
  }
  /// The next row in file order; false at the end (the file checked whole there).
  bool next(SweepRow& row) { return !ended_ && step(row, false); }
  [[nodiscard]] SweepFile& file() noexcept { return f_; }

 private:
  bool step(SweepRow& row, bool head_only);

  std::unique_ptr<LineReader> reader_;
  std::string path_;
  bool allow_torn_tail_ = false;
  bool ended_ = false;
  SweepFile f_;
  std::size_t pos = 0, line_no = 0;
  bool have_header = false, have_hash = false, have_runs = false;
  std::vector<std::string> names, fields;
  std::string text_line;
};

}  // namespace cablelash::sweep_detail
