#include "cablelash/identify/identify_log.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/params_io.hpp"
#include "put_file.hpp"
using testing_files::put_file;
static void put_csv(const std::string& path, const std::vector<cablelash::CsvColumn>& c,
                    const std::vector<std::string>& comments = {}) {
  put_file(path, cablelash::format_csv(c, comments));
}

namespace fs = std::filesystem;
using namespace cablelash;

TEST(IdentifyLog, RequestProblemsNameTheField) {
  IdentifyRequest r;
  r.method = "magic";
  EXPECT_EQ(r.check().value().field, "method");
  r.method = "batch";
  r.trace_file = "trace.csv";
  EXPECT_EQ(r.check().value().message(), "trace_file: is written by the rls and windowed methods only");
  r.method = "rls";
  EXPECT_FALSE(r.check().has_value());
}

// A log of an exact backlash (m 0.8, c_r 1.5, c_l -1, a slow sine): the parameter file
// run_identify writes holds those numbers, and the trace goes with it.
TEST(IdentifyLog, WritesTheParameterFileOfAnExactBacklash) {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_identify_log";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::vector<double> t, v, u;
  const BacklashParams truth{0.8, 1.5, -1.0};
  Backlash b(truth, 0.0);
  for (int k = 0; k < 4000; ++k) {
    t.push_back(0.01 * k);
    v.push_back(10.0 * std::sin(2.0 * std::numbers::pi * 0.1 * t.back()));
    u.push_back(b.step(v.back()));
  }
  const std::string log = (dir / "log.csv").string();
  put_csv(log, {{"t", t}, {"v", v}, {"u", u}});
  IdentifyRequest r;
  r.log = log;
  r.input_column = "v";
  r.output_column = "u";
  r.method = "windowed";
  r.trace_file = (dir / "trace.csv").string();
  r.output = (dir / "p.json").string();
  const IdentifyReport report = run_identify(r);
  EXPECT_EQ(report.source.time_column, "t");
  const ParamsFile p = read_params_file(r.output);
  EXPECT_NEAR(p.params.m, truth.m, 1e-6);
  EXPECT_NEAR(p.params.c_r, truth.c_r, 1e-4);
  EXPECT_NEAR(p.params.c_l, truth.c_l, 1e-4);
  EXPECT_FALSE(read_file(r.trace_file).empty());
}
