// Tests of MATLAB logs read through the log reader (read_csv, read_csv_header, CsvInput):
// files written with matio's write API (tests/mat_writer.hpp) in v5, compressed v5 and
// v7.3, compared with a CSV export of the same numbers written with printf's %.17g.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_input.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "error_message.hpp"
#include "mat_writer.hpp"
#include "test_folder.hpp"

namespace cablelash {
namespace {

using testing::data_error;
using testing::MatFormat;
using testing::MatWriter;

std::vector<ColumnSelector> cols(std::initializer_list<const char*> specs) {
  std::vector<ColumnSelector> out;
  for (const char* s : specs) out.push_back(ColumnSelector::parse(s));
  return out;
}

/// Numbers a log holds, and the awkward ones: subnormal, huge, negative zero, exact
/// binary fractions and ones with 17 significant digits.
std::vector<double> awkward_numbers(std::size_t n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 3.0);
  std::vector<double> x(n);
  for (std::size_t i = 0; i < n; ++i) x[i] = normal(rng) * std::pow(10.0, static_cast<double>(i % 7) - 3.0);
  x[1] = 5e-324;
  x[2] = -0.0;
  x[3] = 1.7976931348623157e308;
  x[4] = 0.1;
  x[5] = 1.0 / 3.0;
  return x;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

class MatFormats : public ::testing::TestWithParam<MatFormat> {
 protected:
  std::string path(const std::string& name) const {
    return (testing::test_folder(testing::mat_format_name(GetParam())) / name).string();
  }
};

INSTANTIATE_TEST_SUITE_P(All, MatFormats, ::testing::Values(MatFormat::v5, MatFormat::v5_compressed, MatFormat::v73),
                         [](const auto& p) { return std::string(testing::mat_format_name(p.param)); });

TEST_P(MatFormats, ColumnsEqualTheCsvExportOfTheSameVariablesToTheBit) {
  const std::size_t n = 2000;
  const std::vector<double> t = awkward_numbers(n, 1), stroke = awkward_numbers(n, 2);
  std::vector<double> markers = awkward_numbers(3 * n, 3);  // n x 3, column-major
  const std::string dir = testing::test_folder(testing::mat_format_name(GetParam())).string();
  const std::string mat = dir + "/log.mat", csv = dir + "/log.csv";
  {
    MatWriter w(mat, GetParam());
    w.column("t", t);
    w.doubles("Stroke", {1, n}, stroke);  // a row vector, as MATLAB often holds a log
    w.doubles("markers", {n, 3}, markers);
    w.text("note", "rig B, tendon 2");
  }
  const std::vector<double> m2(markers.begin() + static_cast<std::ptrdiff_t>(n),
                               markers.begin() + static_cast<std::ptrdiff_t>(2 * n));
  testing::write_roundtrip_csv(csv, {"t", "Stroke", "markers[2]"}, {t, stroke, m2});

  const CsvTable a = read_csv(mat, cols({"Stroke", "markers[2]", "t"}));
  const CsvTable b = read_csv(csv, cols({"Stroke", "markers[2]", "t"}));
  ASSERT_EQ(a.rows(), n);
  EXPECT_EQ(a.format, LogFormat::mat);
  EXPECT_EQ(a.names, b.names);
  for (std::size_t c = 0; c < 3; ++c) EXPECT_TRUE(same_bits(a.columns[c], b.columns[c])) << a.names[c];
  // Against the numbers written, too (the CSV reader is not the reference).
  EXPECT_TRUE(same_bits(a.columns[0], stroke));
  EXPECT_TRUE(same_bits(a.columns[1], m2));
  EXPECT_TRUE(same_bits(a.columns[2], t));
  EXPECT_TRUE(std::signbit(a.columns[2][2]));
}

TEST_P(MatFormats, HeaderListsTheNumericColumnsAndCsvInputReadsThem) {
  const std::string mat = path("log.mat");
  {
    MatWriter w(mat, GetParam());
    w.column("time", {0, 1, 2});
    w.doubles("xyz", {3, 2}, {1, 2, 3, 4, 5, 6});
    w.text("note", "hello");
  }
  const std::vector<std::string> header = read_csv_header(mat);
  std::vector<std::string> sorted = header;
  std::sort(sorted.begin(), sorted.end());  // v7.3 lists by name, v5 in file order
  EXPECT_EQ(sorted, (std::vector<std::string>{"time", "xyz[1]", "xyz[2]"}));
  const CsvInput input(mat);
  EXPECT_EQ(input.header(), header);
  CsvReadOptions o;
  o.min_rows = 1;
  const CsvTable t = input.read(cols({"xyz[2]", "time"}), o);
  EXPECT_EQ(t.columns[0], (std::vector<double>{4, 5, 6}));
  EXPECT_EQ(t.columns[1], (std::vector<double>{0, 1, 2}));
  // By position in the column list, as a CSV's "2".
  const std::size_t second = static_cast<std::size_t>(std::find(header.begin(), header.end(), "xyz[1]") - header.begin()) + 1;
  const CsvTable p = read_csv(mat, cols({std::to_string(second).c_str()}), o);
  EXPECT_EQ(p.names[0], "xyz[1]");
  EXPECT_EQ(p.columns[0], (std::vector<double>{1, 2, 3}));
}

TEST_P(MatFormats, IntegerAndSingleClassesBecomeTheSameDoubles) {
  const std::string mat = path("ints.mat");
  const std::vector<std::int8_t> i8{-128, -1, 0, 127};
  const std::vector<std::uint16_t> u16{0, 1, 65535, 4242};
  const std::vector<std::int32_t> i32{-2147483647 - 1, 7, 2147483647, -5};
  const std::vector<std::int64_t> i64{-(std::int64_t{1} << 53), 3, (std::int64_t{1} << 53), std::int64_t{1} << 62};
  const std::vector<std::uint64_t> u64{0, 1, std::uint64_t{1} << 63, 12345678901234};
  const std::vector<float> f32{0.1f, -3.4028235e38f, 1e-45f, 2.5f};
  {
    MatWriter w(mat, GetParam());
    w.numeric("i8", MAT_C_INT8, MAT_T_INT8, {4, 1}, i8);
    w.numeric("u16", MAT_C_UINT16, MAT_T_UINT16, {4, 1}, u16);
    w.numeric("i32", MAT_C_INT32, MAT_T_INT32, {4, 1}, i32);
    w.numeric("i64", MAT_C_INT64, MAT_T_INT64, {4, 1}, i64);
    w.numeric("u64", MAT_C_UINT64, MAT_T_UINT64, {4, 1}, u64);
    w.numeric("f32", MAT_C_SINGLE, MAT_T_SINGLE, {4, 1}, f32);
  }
  CsvReadOptions o;
  o.min_rows = 1;
  const CsvTable t = read_csv(mat, cols({"i8", "u16", "i32", "i64", "u64", "f32"}), o);
  auto as_double = [](const auto& v) { return std::vector<double>(v.begin(), v.end()); };
  EXPECT_EQ(t.columns[0], as_double(i8));
  EXPECT_EQ(t.columns[1], as_double(u16));
  EXPECT_EQ(t.columns[2], as_double(i32));
  EXPECT_EQ(t.columns[3], as_double(i64));
  EXPECT_EQ(t.columns[4], as_double(u64));
  EXPECT_TRUE(same_bits(t.columns[5], as_double(f32)));
}

TEST_P(MatFormats, A64BitIntegerADoubleCannotHoldIsRefusedNamingIt) {
  const std::string mat = path("big.mat");
  {
    MatWriter w(mat, GetParam());
    w.numeric("count", MAT_C_INT64, MAT_T_INT64, {3, 1}, std::vector<std::int64_t>{1, (std::int64_t{1} << 53) + 1, 2});
  }
  const std::string msg = data_error([&] { (void)read_csv(mat, cols({"count"})); });
  EXPECT_NE(msg.find("big.mat: variable \"count\" (int64): element 2 is 9007199254740993, which a double cannot hold exactly"),
            std::string::npos)
      << msg;
}

TEST_P(MatFormats, EachShapeOrClassThatIsNoColumnIsRefusedNamingTheVariable) {
  const std::string mat = path("odd.mat");
  const std::vector<double> x(20, 1.0);
  {
    MatWriter w(mat, GetParam());
    w.column("u", x);
    w.column("short", std::vector<double>(19, 2.0));
    w.doubles("m", {20, 3}, std::vector<double>(60, 3.0));
    w.doubles("cube", {10, 3, 2}, std::vector<double>(60, 4.0));
    w.doubles("wide", {3, 20}, std::vector<double>(60, 5.0));
    w.text("label", "trial 7");
    w.logical("ok", std::vector<unsigned char>(20, 1));
    w.complex("z", x, x);
    w.cell("c", x);
    w.structure("s", x);
    w.column("bad", {0, 1, 2, std::nan(""), 4, 5, 6, 7, 8, 9, 10, 11});
    if (GetParam() != MatFormat::v73) w.sparse("sp", 20);
  }
  auto refused = [&](std::initializer_list<const char*> specs) {
    return data_error([&] { (void)read_csv(mat, cols(specs)); });
  };
  EXPECT_NE(refused({"u", "label"}).find("odd.mat: variable \"label\" is 1x7 char, not real numbers"), std::string::npos);
  EXPECT_NE(refused({"ok"}).find("variable \"ok\" is 20x1 logical, not real numbers"), std::string::npos);
  EXPECT_NE(refused({"z"}).find("variable \"z\" is 20x1 complex double, not real numbers"), std::string::npos);
  EXPECT_NE(refused({"c"}).find("variable \"c\" is 1x1 cell, not real numbers"), std::string::npos);
  EXPECT_NE(refused({"s"}).find("variable \"s\" is 1x1 struct, not real numbers"), std::string::npos);
  if (GetParam() != MatFormat::v73) {
    EXPECT_NE(refused({"sp"}).find("variable \"sp\" is 20x1 sparse, not real numbers"), std::string::npos);
  }
  EXPECT_NE(refused({"cube"}).find("odd.mat: variable \"cube\" is 3-D (10x3x2 double)"), std::string::npos);
  EXPECT_NE(refused({"m"}).find("variable \"m\" is a 20x3 matrix: choose one column, \"m[1]\" .. \"m[3]\""),
            std::string::npos);
  EXPECT_NE(refused({"m[4]"}).find("\"m[4]\": variable \"m\" (20x3) has columns 1 .. 3 (counted from 1"),
            std::string::npos);
  EXPECT_NE(refused({"m[0]"}).find("has columns 1 .. 3"), std::string::npos);
  EXPECT_NE(refused({"u", "short"})
                .find("odd.mat: variable \"u\" (20x1) has 20 samples and \"short\" (19x1) has 19: the chosen "
                      "columns must be equally long"),
            std::string::npos);
  EXPECT_NE(refused({"m[2]", "short"}).find("\"m\" (20x3) has 20 samples and \"short\" (19x1) has 19"), std::string::npos);
  const std::string missing = refused({"u", "Angle"});
  EXPECT_NE(missing.find("odd.mat: variable \"Angle\" not found; columns are: "), std::string::npos) << missing;
  EXPECT_NE(missing.find("m[1], m[2], m[3]"), std::string::npos) << missing;
  EXPECT_NE(missing.find("not columns: "), std::string::npos) << missing;
  EXPECT_NE(missing.find("label (1x7 char)"), std::string::npos) << missing;
  EXPECT_NE(missing.find("cube (10x3x2 double)"), std::string::npos) << missing;
  EXPECT_NE(refused({"bad"}).find("odd.mat: bad(4): nan is not a finite number (variable \"bad\")"), std::string::npos);
  CsvReadOptions ten;
  ten.min_rows = 10;
  const std::string wide = data_error([&] { (void)read_csv(mat, cols({"wide[2]"}), ten); });
  EXPECT_NE(wide.find("odd.mat: 3 data rows, at least 10 needed (a matrix's samples go down its rows, and wide is "
                      "3x20: transpose it in MATLAB (wide = wide.'))"),
            std::string::npos)
      << wide;
}

TEST_P(MatFormats, ATimeThatIsNotIncreasingNamesTheSample) {
  const std::string mat = path("time.mat");
  {
    MatWriter w(mat, GetParam());
    w.column("t", {0, 1, 2, 3, 3, 5});
  }
  CsvReadOptions o;
  o.min_rows = 1;
  const CsvTable t = read_csv(mat, cols({"t"}), o);
  const std::string msg = data_error([&] { require_increasing(t, 0); });
  EXPECT_EQ(msg, mat + ": t(5): \"t\" is not increasing: 3 after 3 (sample 4)");
}

TEST_P(MatFormats, ATruncatedFileIsRefusedNamingIt) {
  const std::string mat = path("whole.mat");
  {
    MatWriter w(mat, GetParam());
    w.column("t", awkward_numbers(3000, 4));
    w.column("u", awkward_numbers(3000, 5));
  }
  std::ifstream in(mat, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 1000u);
  for (const std::size_t keep : {std::size_t{64}, std::size_t{300}, bytes.size() / 3, bytes.size() / 2, bytes.size() - 9}) {
    const std::string cut = path("cut_" + std::to_string(keep) + ".mat");
    std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(keep));
    const std::string msg = data_error([&] { (void)read_csv(cut, cols({"t", "u"})); });
    EXPECT_EQ(msg.rfind(cut + ": ", 0), 0u) << keep << ": " << msg;
    const bool named = msg.find("malformed or truncated MAT file") != std::string::npos ||
                       msg.find("not a MAT file") != std::string::npos ||
                       msg.find("not found; columns are") != std::string::npos;
    EXPECT_TRUE(named) << keep << ": " << msg;
  }
}

TEST(MatReader, NotAMatFileMissingFileAndPipedMatAreRefused) {
  const std::string dir = testing::test_folder("mat").string();
  std::ofstream(dir + "/text.mat") << "t,u\n0,1\n";
  EXPECT_NE(data_error([&] { (void)read_csv(dir + "/text.mat", cols({"t"})); }).find("text.mat: not a MAT file"),
            std::string::npos);
  const std::string missing = testing::error_message<InputError>([&] { (void)read_csv(dir + "/nope.mat", cols({"t"})); });
  EXPECT_NE(missing.find("nope.mat: cannot open: No such file or directory"), std::string::npos) << missing;
  // A MAT file's bytes from a pipe or stdin: matio reads paths only, so say so.
  const std::string piped = data_error(
      [&] { (void)read_csv_text(std::string("MATLAB 5.0 MAT-file, Platform: x") + std::string(200, '\0'), "stdin", cols({"t"})); });
  EXPECT_NE(piped.find("stdin: a MAT file, read here from a pipe or stdin"), std::string::npos) << piped;
}

TEST(MatReader, AMatFileNotNamedDotMatIsRecognisedByItsHeader) {
  const std::string dir = testing::test_folder("mat").string();
  {
    MatWriter w(dir + "/log.bin", MatFormat::v5);
    w.column("u", {1, 2, 3});
  }
  CsvReadOptions o;
  o.min_rows = 1;
  EXPECT_EQ(read_csv(dir + "/log.bin", cols({"u"}), o).columns[0], (std::vector<double>{1, 2, 3}));
}

TEST(MatReader, ReadsFromManyThreadsAtOnce) {
  // matio's log and Debian's serial HDF5 are global: the reader serialises them.
  const std::string dir = testing::test_folder("mat").string();
  const std::vector<double> x = awkward_numbers(5000, 6);
  for (const MatFormat f : {MatFormat::v5_compressed, MatFormat::v73}) {
    MatWriter w(dir + "/" + testing::mat_format_name(f) + ".mat", f);
    w.column("x", x);
  }
  std::vector<std::thread> threads;
  std::vector<int> ok(8, 0);
  for (std::size_t k = 0; k < ok.size(); ++k)
    threads.emplace_back([&, k] {
      const std::string p = dir + (k % 2 ? "/v73.mat" : "/v5z.mat");
      for (int i = 0; i < 5; ++i) ok[k] += same_bits(read_csv(p, cols({"x"})).columns[0], x) ? 1 : 0;
    });
  for (auto& t : threads) t.join();
  for (const int n : ok) EXPECT_EQ(n, 5);
}

}  // namespace
}  // namespace cablelash
