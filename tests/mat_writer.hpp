#pragma once
// Test support: MAT files (v5, v5 compressed, v7.3) written with matio's own write API,
// as MATLAB's save would write them, and CSV exports of the same numbers in round-trip
// form (printf's %.17g, not the project's writer), for the tests of the MAT reader.
#include <matio.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

namespace cablelash::testing {

/// A MAT file's format, as save -v6 / -v7 / -v7.3 writes it.
enum class MatFormat { v5, v5_compressed, v73 };

inline const char* mat_format_name(MatFormat f) {
  return f == MatFormat::v5 ? "v5" : f == MatFormat::v5_compressed ? "v5z" : "v73";
}

/// Writes variables into a new MAT file; throws if matio cannot.
class MatWriter {
 public:
  MatWriter(const std::string& path, MatFormat format) : format_(format) {
    mat_ = Mat_CreateVer(path.c_str(), nullptr, format == MatFormat::v73 ? MAT_FT_MAT73 : MAT_FT_MAT5);
    if (mat_ == nullptr) throw std::runtime_error("cannot create " + path);
  }
  MatWriter(const MatWriter&) = delete;
  MatWriter& operator=(const MatWriter&) = delete;
  ~MatWriter() { close(); }

  void close() {
    if (mat_ != nullptr) Mat_Close(mat_);
    mat_ = nullptr;
  }

  /// A numeric array of class `cls` (data in MATLAB's column-major order).
  template <class T>
  void numeric(const std::string& name, matio_classes cls, matio_types type, std::vector<std::size_t> dims,
               std::vector<T> data, int flags = 0) {
    write(Mat_VarCreate(name.c_str(), cls, type, static_cast<int>(dims.size()), dims.data(), data.data(), flags));
  }
  void doubles(const std::string& name, std::vector<std::size_t> dims, std::vector<double> data) {
    numeric(name, MAT_C_DOUBLE, MAT_T_DOUBLE, std::move(dims), std::move(data));
  }
  void column(const std::string& name, const std::vector<double>& x) { doubles(name, {x.size(), 1}, x); }
  void text(const std::string& name, std::string s) {
    std::size_t dims[2] = {1, s.size()};
    write(Mat_VarCreate(name.c_str(), MAT_C_CHAR, MAT_T_UTF8, 2, dims, s.data(), 0));
  }
  void logical(const std::string& name, std::vector<unsigned char> x) {
    std::size_t dims[2] = {x.size(), 1};
    write(Mat_VarCreate(name.c_str(), MAT_C_UINT8, MAT_T_UINT8, 2, dims, x.data(), MAT_F_LOGICAL));
  }
  void complex(const std::string& name, std::vector<double> re, std::vector<double> im) {
    std::size_t dims[2] = {re.size(), 1};
    mat_complex_split_t z{re.data(), im.data()};
    write(Mat_VarCreate(name.c_str(), MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, &z, MAT_F_COMPLEX));
  }
  /// A 1x1 cell holding a numeric column.
  void cell(const std::string& name, std::vector<double> x) {
    std::size_t dims[2] = {1, 1}, inner[2] = {x.size(), 1};
    matvar_t* cells[1] = {Mat_VarCreate(nullptr, MAT_C_DOUBLE, MAT_T_DOUBLE, 2, inner, x.data(), 0)};
    write(Mat_VarCreate(name.c_str(), MAT_C_CELL, MAT_T_CELL, 2, dims, cells, 0));
  }
  /// A 1x1 struct with one numeric field "x".
  void structure(const std::string& name, std::vector<double> x) {
    std::size_t dims[2] = {1, 1}, inner[2] = {x.size(), 1};
    const char* fields[1] = {"x"};
    matvar_t* s = Mat_VarCreateStruct(name.c_str(), 2, dims, fields, 1);
    Mat_VarSetStructFieldByName(s, "x", 0,
                                Mat_VarCreate("x", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, inner, x.data(), 0));
    write(s);
  }
  /// A sparse n x 1 matrix with one non-zero, 1.0, at row 0 (v5 only: matio writes no
  /// sparse v7.3).
  void sparse(const std::string& name, std::size_t n) {
    std::size_t dims[2] = {n, 1};
    // Mat_VarCreate copies ir, jc and data (LeakSanitizer: Mat_VarFree never freed these),
    // so they are freed here after the write.
    mat_sparse_t sp{};
    sp.nzmax = 1;
    sp.nir = 1;
    sp.njc = 2;
    sp.ndata = 1;
    sp.ir = static_cast<mat_uint32_t*>(std::malloc(sizeof(mat_uint32_t)));
    sp.jc = static_cast<mat_uint32_t*>(std::malloc(2 * sizeof(mat_uint32_t)));
    double* value = static_cast<double*>(std::malloc(sizeof(double)));
    sp.ir[0] = 0;
    sp.jc[0] = 0;
    sp.jc[1] = 1;
    *value = 1.0;
    sp.data = value;
    matvar_t* v = Mat_VarCreate(name.c_str(), MAT_C_SPARSE, MAT_T_DOUBLE, 2, dims, &sp, 0);
    std::free(sp.ir);
    std::free(sp.jc);
    std::free(value);
    write(v);
  }

 private:
  void write(matvar_t* v) {
    if (v == nullptr) throw std::runtime_error("matio cannot create a variable");
    const int err = Mat_VarWrite(mat_, v, format_ == MatFormat::v5_compressed ? MAT_COMPRESSION_ZLIB : MAT_COMPRESSION_NONE);
    Mat_VarFree(v);
    if (err != 0) throw std::runtime_error("matio cannot write a variable");
  }
  mat_t* mat_ = nullptr;
  MatFormat format_;
};

/// A CSV of named columns, every number in %.17g (reads back as exactly the same double).
inline void write_roundtrip_csv(const std::string& path, const std::vector<std::string>& names,
                                const std::vector<std::vector<double>>& columns) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  for (std::size_t c = 0; c < names.size(); ++c) std::fprintf(f, "%s%s", c ? "," : "", names[c].c_str());
  std::fprintf(f, "\n");
  for (std::size_t r = 0; r < columns[0].size(); ++r) {
    for (std::size_t c = 0; c < columns.size(); ++c) std::fprintf(f, "%s%.17g", c ? "," : "", columns[c][r]);
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

}  // namespace cablelash::testing
