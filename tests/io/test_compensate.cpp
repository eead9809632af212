#include "cablelash/io/compensate.hpp"

#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_reader.hpp"

namespace fs = std::filesystem;
using namespace cablelash;

namespace {
CompensateRequest sine_request(const std::string& output) {
  CompensateRequest r;
  r.trajectory = "sine:amp=10,freq=0.1";
  r.rate_hz = 10.0;
  r.duration_s = 1.0;
  r.params = BacklashParams{0.5, 2.0, -2.0};
  r.inverse.kind = InverseKind::exact;
  r.output = output;
  return r;
}
}  // namespace

// The exact inverse on a rising sine: v = u_d / m + c_r, with u_d = 10 sin(2 pi 0.1 t).
TEST(Compensate, WritesTheExactInverseOfARisingSine) {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_compensate";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string out = (dir / "cmd.csv").string();
  const CompensateReport report = run_compensate(sine_request(out));
  EXPECT_EQ(report.samples, 11u);
  EXPECT_EQ(report.settings, "inverse exact");
  const CsvTable table = read_csv(out, {ColumnSelector::by_name("t"), ColumnSelector::by_name("v")});
  ASSERT_EQ(table.rows(), 11u);
  for (std::size_t k = 0; k < 3; ++k) {
    const double t = 0.1 * static_cast<double>(k);
    const double u_d = 10.0 * std::sin(2.0 * std::numbers::pi * 0.1 * t);
    EXPECT_NEAR(table.columns[1][k], u_d / 0.5 + 2.0, 1e-12) << "t = " << t;
  }
}

TEST(Compensate, RequestProblemsNameTheField) {
  CompensateRequest r = sine_request("-");
  r.desired_file = "wanted.csv";
  EXPECT_EQ(r.check().value().field, "desired_file");
  r = sine_request("-");
  r.duration_s.reset();
  EXPECT_EQ(r.check().value().field, "duration_s");
  r = sine_request("-");
  r.params_file = "p.json";
  EXPECT_EQ(r.check().value().field, "params_file");
  r = sine_request("-");
  r.inverse.kind = InverseKind::smooth;
  r.inverse.omega = -5.0;
  EXPECT_EQ(r.check().value().message(), "omega: must be a finite number > 0 [rad/s], got -5");
  r = sine_request("-");
  r.params = BacklashParams{-1.0, 1.0, 0.0};
  try {
    (void)run_compensate(r);
    FAIL() << "expected a FieldError";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.problem().field, "m");
    EXPECT_TRUE(e.where().empty()) << "values given directly, not from a file";
  }
}
