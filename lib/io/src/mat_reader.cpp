// MATLAB logs through matio (see mat_reader.hpp and docs/matlab.md).
//
// matio reports problems through a log callback, not through return values alone: a
// truncated v5 file gives "Unexpected end-of-file" and a variable whose missing tail
// reads as zeros. So every message matio logs while a file is read makes the read fail,
// naming the file (and the variable, when one was being read). matio keeps that callback
// and HDF5 keeps its state globally (Debian's HDF5 is not thread-safe), so one mutex
// serialises every use of matio in the process.
#include <fcntl.h>
#include <matio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <type_traits>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "mat_reader.hpp"
#include "matio_library.hpp"

namespace cablelash::mat_internal {

namespace {

std::mutex& matio_mutex() {
  static std::mutex m;
  return m;
}

/// What matio logged since the last clear (under matio_mutex).
std::vector<std::string>& logged() {
  static std::vector<std::string> messages;
  return messages;
}

void on_matio_log(int /*level*/, char* message) {
  if (message != nullptr) logged().emplace_back(message);
}

/// matio's first message, on one line, for ours. An HDF5 error stack (v7.3: one message
/// per level, "HDF5 error #000 in H5Fopen() … minor: …", "#001" …) is told by its
/// deepest level: "HDF5: File has been truncated (in H5F__super_read())".
std::string first_logged() {
  if (logged().empty()) return "";
  auto one_line = [](std::string m) {
    for (char& c : m)
      if (c == '\n' || c == '\r') c = ' ';
    return quote_for_message(m, 160);
  };
  const std::vector<std::string>& all = logged();
  if (all.front().rfind("HDF5 error #000", 0) != 0) return one_line(all.front());
  std::size_t deepest = 0;
  while (deepest + 1 < all.size() && all[deepest + 1].rfind("HDF5 error #", 0) == 0 &&
         all[deepest + 1].rfind("HDF5 error #000", 0) != 0)
    ++deepest;
  const std::string& m = all[deepest];
  const std::size_t minor = m.find("minor:"), in = m.find(" in "), paren = m.find("()");
  if (minor == std::string::npos) return one_line(m);
  std::string cause = m.substr(minor + 6);
  cause.erase(0, cause.find_first_not_of(' '));
  cause = cause.substr(0, cause.find('\n'));
  std::string where;
  if (in != std::string::npos && paren != std::string::npos && paren > in) where = " (in " + m.substr(in + 4, paren + 2 - in - 4) + ")";
  return one_line("HDF5: " + cause + where);
}

struct MatCloser {
  void operator()(mat_t* m) const noexcept { matio_library("").close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const noexcept { matio_library("").var_free(v); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

std::string class_name(const matvar_t& v) {
  if (v.isLogical) return "logical";
  switch (v.class_type) {
    case MAT_C_EMPTY: return "empty";
    case MAT_C_CELL: return "cell";
    case MAT_C_STRUCT: return "struct";
    case MAT_C_OBJECT: return "object";
    case MAT_C_CHAR: return "char";
    case MAT_C_SPARSE: return "sparse";
    case MAT_C_DOUBLE: return v.isComplex ? "complex double" : "double";
    case MAT_C_SINGLE: return v.isComplex ? "complex single" : "single";
    case MAT_C_INT8: return "int8";
    case MAT_C_UINT8: return "uint8";
    case MAT_C_INT16: return "int16";
    case MAT_C_UINT16: return "uint16";
    case MAT_C_INT32: return "int32";
    case MAT_C_UINT32: return "uint32";
    case MAT_C_INT64: return "int64";
    case MAT_C_UINT64: return "uint64";
    case MAT_C_FUNCTION: return "function handle";
    case MAT_C_OPAQUE: return "opaque";
  }
  return "unknown";
}

bool numeric_class(matio_classes c) { return c >= MAT_C_DOUBLE && c <= MAT_C_UINT64; }

/// A variable as listed: name, class, shape.
struct VarInfo {
  std::string name, cls;
  std::vector<std::size_t> dims;
  bool numeric = false;  //!< a real, non-sparse, non-logical number class

  [[nodiscard]] std::string shape() const {
    std::string s;
    for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? "x" : "") + std::to_string(dims[i]);
    return s;
  }
  [[nodiscard]] bool is_vector() const { return dims.size() == 2 && (dims[0] == 1 || dims[1] == 1); }
  [[nodiscard]] bool is_matrix() const { return dims.size() == 2 && !is_vector(); }
  [[nodiscard]] std::string described() const { return name + " (" + shape() + " " + cls + ")"; }
};

/// An open MAT file with its variables listed, under matio_mutex.
class MatReader {
 public:
  explicit MatReader(const std::string& path) : path_(path), lock_(matio_mutex()), matio_(matio_library(path)) {
    static const bool log_installed = (matio_.log_init_func("cablelash", &on_matio_log), true);
    (void)log_installed;
    logged().clear();
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
    // The same message as a CSV that cannot be opened (matio would say only "not valid").
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(path + ": cannot open: " + std::strerror(errno));
    char head[128] = {};
    const ssize_t got = ::read(fd, head, sizeof head);
    ::close(fd);
    // Only v5 and v7.3: matio's v4 detection would take many a text file for a v4 MAT.
    if (got < 0 || !starts_like_mat(std::string_view(head, static_cast<std::size_t>(got))))
      throw DataError(path + ": not a MAT file (v5 or v7.3): its first 128 bytes are not a MAT header (save it "
                             "from MATLAB with save -v7 or -v7.3)");
    file_.reset(matio_.open(path.c_str(), MAT_ACC_RDONLY));
    if (!file_)
      throw DataError(path + ": malformed or truncated MAT file (its header is a MAT file's)" +
                      (logged().empty() ? std::string() : ": " + first_logged()));
    while (MatVar v{matio_.var_read_next_info(file_.get())}) {
      VarInfo info;
      info.name = v->name != nullptr ? v->name : "";
      info.cls = class_name(*v);
      for (int i = 0; i < v->rank; ++i) info.dims.push_back(v->dims[i]);
      info.numeric = numeric_class(v->class_type) && !v->isComplex && !v->isLogical;
      vars_.push_back(std::move(info));
    }
    fail_if_logged("");
    for (const VarInfo& v : vars_) {
      if (!v.numeric || v.dims.size() != 2) continue;
      if (v.is_vector()) {
        columns_.push_back(v.name);
      } else {
        for (std::size_t k = 1; k <= v.dims[1]; ++k) columns_.push_back(v.name + "[" + std::to_string(k) + "]");
      }
    }
  }

  [[nodiscard]] const std::vector<std::string>& columns() const { return columns_; }

  /// The variable and 0-based column `sel` names, checked to be one column of numbers.
  std::pair<const VarInfo*, std::size_t> resolve(const ColumnSelector& sel) const {
    std::string spec = sel.name;
    if (spec.empty() || (sel.index != 0 && !find(spec) && !bracketed(spec))) {
      // By position in the column list, as a CSV's "3".
      if (sel.index == 0 || sel.index > columns_.size())
        throw DataError(path_ + ": column " + std::to_string(sel.index) + " does not exist: the file has " +
                        std::to_string(columns_.size()) + " columns: " + list_for_message(columns_));
      spec = columns_[sel.index - 1];
    }
    std::optional<std::size_t> column;
    const VarInfo* var = find(spec);
    if (!var) {
      if (const auto b = bracketed(spec)) {
        var = find(b->first);
        column = b->second;
        if (!var) not_found(b->first);
      } else {
        not_found(spec);
      }
    }
    const std::string what = path_ + ": variable \"" + quote_for_message(var->name) + "\" is ";
    if (!var->numeric)
      throw DataError(what + var->shape() + " " + var->cls + ", not real numbers: a column must be a numeric " +
                      "(double, single or integer) vector or matrix");
    if (var->dims.size() != 2)
      throw DataError(what + std::to_string(var->dims.size()) + "-D (" + var->shape() + " " + var->cls +
                      "): a column must be a vector (N x 1 or 1 x N) or one column of an N x K matrix");
    const std::size_t rows = var->dims[0], cols = var->dims[1];
    if (rows * cols == 0) throw DataError(what + "empty (" + var->shape() + ")");
    if (!column) {
      if (var->is_matrix())
        throw DataError(what + "a " + var->shape() + " matrix: choose one column, \"" + var->name + "[1]\" .. \"" +
                        var->name + "[" + std::to_string(cols) + "]\" (counted from 1, as in MATLAB)");
      return {var, 0};
    }
    if (rows == 1)
      throw DataError(what + "a row vector (" + var->shape() + "): choose it as \"" + var->name +
                      "\", without a column number");
    if (*column < 1 || *column > cols)
      throw DataError(path_ + ": \"" + quote_for_message(spec) + "\": variable \"" + var->name + "\" (" + var->shape() +
                      ") has column" + (cols == 1 ? " " : "s 1 .. ") + std::to_string(cols) +
                      " (counted from 1, as in MATLAB)");
    return {var, *column - 1};
  }

  /// All values of numeric variable `var`, in MATLAB's column-major order, as doubles.
  std::vector<double> values(const VarInfo& var) {
    MatVar v{matio_.var_read(file_.get(), var.name.c_str())};
    fail_if_logged(var.name);
    if (!v || v->data == nullptr)
      throw DataError(path_ + ": variable \"" + quote_for_message(var.name) + "\" cannot be read (malformed file)");
    std::size_t n = 1;
    for (int i = 0; i < v->rank; ++i) n *= v->dims[i];
    const auto value_bytes = static_cast<std::size_t>(v->data_size);
    if (v->data_size <= 0 || value_bytes != matio_.size_of_class(v->class_type) || v->nbytes < n * value_bytes)
      throw DataError(path_ + ": variable \"" + quote_for_message(var.name) + "\" holds " +
                      std::to_string(v->nbytes) + " bytes, not the " + std::to_string(n) + " " + var.cls +
                      " values of its shape " + var.shape() + " (malformed file)");
    std::vector<double> out(n);
    const void* d = v->data;
    switch (v->class_type) {
      case MAT_C_DOUBLE: std::memcpy(out.data(), d, n * sizeof(double)); break;
      case MAT_C_SINGLE: convert<float>(d, out); break;
      case MAT_C_INT8: convert<std::int8_t>(d, out); break;
      case MAT_C_UINT8: convert<std::uint8_t>(d, out); break;
      case MAT_C_INT16: convert<std::int16_t>(d, out); break;
      case MAT_C_UINT16: convert<std::uint16_t>(d, out); break;
      case MAT_C_INT32: convert<std::int32_t>(d, out); break;
      case MAT_C_UINT32: convert<std::uint32_t>(d, out); break;
      case MAT_C_INT64: convert_wide<std::int64_t>(d, out, var); break;
      case MAT_C_UINT64: convert_wide<std::uint64_t>(d, out, var); break;
      default: throw DataError(path_ + ": variable \"" + quote_for_message(var.name) + "\" is not numeric");
    }
    return out;
  }

 private:
  [[nodiscard]] const VarInfo* find(const std::string& name) const {
    for (const VarInfo& v : vars_)
      if (v.name == name) return &v;
    return nullptr;
  }

  /// "name[k]" as (name, k); k counts from 1.
  static std::optional<std::pair<std::string, std::size_t>> bracketed(const std::string& spec) {
    const std::size_t open = spec.rfind('[');
    if (open == std::string::npos || open == 0 || spec.back() != ']') return std::nullopt;
    const std::string digits = spec.substr(open + 1, spec.size() - open - 2);
    if (digits.empty() || digits.size() > 9 || digits.find_first_not_of("0123456789") != std::string::npos)
      return std::nullopt;
    return std::pair{spec.substr(0, open), static_cast<std::size_t>(std::stoul(digits))};
  }

  [[noreturn]] void not_found(const std::string& name) const {
    std::vector<std::string> others;
    for (const VarInfo& v : vars_)
      if (!v.numeric || v.dims.size() != 2) others.push_back(v.described());
    std::string msg = path_ + ": variable \"" + quote_for_message(name) + "\" not found; columns are: " +
                      (columns_.empty() ? std::string("(none)") : list_for_message(columns_));
    if (!others.empty()) msg += "; not columns: " + list_for_message(others, 10);
    throw DataError(msg);
  }

  void fail_if_logged(const std::string& variable) const {
    if (logged().empty()) return;
    throw DataError(path_ + ": malformed or truncated MAT file" +
                    (variable.empty() ? std::string() : " (variable \"" + quote_for_message(variable) + "\")") + ": " +
                    first_logged());
  }

  template <class T>
  static void convert(const void* data, std::vector<double>& out) {
    const T* p = static_cast<const T*>(data);
    for (std::size_t i = 0; i < out.size(); ++i) out[i] = static_cast<double>(p[i]);  // exact for these types
  }

  /// 64-bit integers: exact only up to 2^53 in magnitude (and some beyond); others refused.
  template <class T>
  void convert_wide(const void* data, std::vector<double>& out, const VarInfo& var) const {
    const T* p = static_cast<const T*>(data);
    // The doubles a T can be cast back from: [-2^63, 2^63) or [0, 2^64).
    constexpr double kLow = std::is_signed_v<T> ? -9223372036854775808.0 : 0.0;
    constexpr double kHigh = std::is_signed_v<T> ? 9223372036854775808.0 : 18446744073709551616.0;
    for (std::size_t i = 0; i < out.size(); ++i) {
      const double d = static_cast<double>(p[i]);
      const bool exact = d >= kLow && d < kHigh && static_cast<T>(d) == p[i];
      if (!exact)
        throw DataError(path_ + ": variable \"" + quote_for_message(var.name) + "\" (" + var.cls + "): element " +
                        std::to_string(i + 1) + " is " + std::to_string(p[i]) +
                        ", which a double cannot hold exactly");
      out[i] = d;
    }
  }

  std::string path_;
  std::lock_guard<std::mutex> lock_;
  const MatioLibrary& matio_;
  MatFile file_;
  std::vector<VarInfo> vars_;
  std::vector<std::string> columns_;
};

}  // namespace

std::vector<std::string> read_mat_header(const std::string& path) {
  MatReader reader(path);
  return reader.columns();
}

CsvTable read_mat(const std::string& path, const std::vector<ColumnSelector>& selectors,
                  const CsvReadOptions& options) {
  MatReader reader(path);
  CsvTable table;
  table.source = path;
  table.format = LogFormat::mat;
  table.header = reader.columns();
  std::vector<std::pair<const VarInfo*, std::size_t>> chosen;
  for (const ColumnSelector& sel : selectors) chosen.push_back(reader.resolve(sel));
  // Lengths first: reading a long variable only to refuse the pair would waste the time.
  for (std::size_t c = 1; c < chosen.size(); ++c) {
    const VarInfo& a = *chosen[0].first;
    const VarInfo& b = *chosen[c].first;
    const std::size_t na = a.is_vector() ? a.dims[0] * a.dims[1] : a.dims[0];
    const std::size_t nb = b.is_vector() ? b.dims[0] * b.dims[1] : b.dims[0];
    if (na != nb)
      throw DataError(path + ": variable \"" + quote_for_message(a.name) + "\" (" + a.shape() + ") has " +
                      std::to_string(na) + " samples and \"" + quote_for_message(b.name) + "\" (" + b.shape() +
                      ") has " + std::to_string(nb) + ": the chosen columns must be equally long");
  }
  std::map<std::string, std::vector<double>> read;  // each variable read once
  for (std::size_t c = 0; c < chosen.size(); ++c) {
    const auto [var, k] = chosen[c];
    auto it = read.find(var->name);
    if (it == read.end()) it = read.emplace(var->name, reader.values(*var)).first;
    const std::size_t rows = var->is_vector() ? var->dims[0] * var->dims[1] : var->dims[0];
    const std::string name = var->is_vector() ? var->name : var->name + "[" + std::to_string(k + 1) + "]";
    std::vector<double> col(it->second.begin() + static_cast<std::ptrdiff_t>(k * rows),
                            it->second.begin() + static_cast<std::ptrdiff_t>((k + 1) * rows));
    table.names.push_back(name);
    const auto pos = std::find(table.header.begin(), table.header.end(), name);
    table.positions.push_back(static_cast<std::size_t>(pos - table.header.begin()) + 1);
    table.columns.push_back(std::move(col));
    // NaN and infinity refused as the CSV reader refuses them, naming the element.
    const std::vector<double>& x = table.columns.back();
    for (std::size_t i = 0; i < x.size(); ++i)
      if (!std::isfinite(x[i]))
        throw DataError(table.where(i, c) + ": " + message_number(x[i]) + " is not a finite number (variable \"" +
                        quote_for_message(var->name) + "\")");
  }
  // Drop the variables read whole, keep the columns (a variable read for two columns was
  // copied twice, which is what a CSV of those columns would hold too).
  read.clear();
  if (options.min_rows > 0 && table.rows() < options.min_rows) {
    const VarInfo& v = *chosen[0].first;
    require_rows(table, options.min_rows,
                 v.is_matrix() && v.dims[1] > v.dims[0]
                     ? "a matrix's samples go down its rows, and " + v.name + " is " + v.shape() +
                           ": transpose it in MATLAB (" + v.name + " = " + v.name + ".')"
                     : "");
  }
  return table;
}

}  // namespace cablelash::mat_internal
