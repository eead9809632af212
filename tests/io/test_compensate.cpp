#include "cablelash/io/compensate.hpp"

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <fstream>
#include <numbers>

#include <nlohmann/json.hpp>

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

// A rate-dependent PI file: the exact command, fed to the recursion written out here from
// the state the inverse starts in (every play at v0 = (u_d0 - d) / (g + sum w), the
// window's inputs at v0), gives u_d back; none is the constant gain; smooth is exact
// (a threshold-0 play); zhou is refused.
TEST(Compensate, RatePiFileExactCommandGivesTheDesiredOutputBack) {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_compensate";
  fs::create_directories(dir);
  const std::vector<double> r{0.0, 0.4, 0.9}, w{0.3, 1.2, 0.6};
  const double d = 5.0, beta = 0.3, s = 2.0, window_s = 0.02;  // 20 samples at 1 kHz
  const nlohmann::json doc = {{"model", "pi"},        {"variant", "rate"},  {"thresholds", r},
                              {"weights", w},         {"linear_gain", 0.0}, {"offset", d},
                              {"rate_gain", beta},    {"rate_scale", s},    {"rate_window_s", window_s},
                              {"units", {{"input", "mm"}, {"output", "deg"}}}};
  const std::string params = (dir / "rate_pi.json").string();
  { std::ofstream(params) << doc.dump(); }
  CompensateRequest q;
  q.trajectory = "sine:amp=10,freq=0.5";
  q.rate_hz = 1000.0;
  q.duration_s = 3.0;
  q.params_file = params;
  q.inverse.kind = InverseKind::exact;
  q.output = (dir / "rate_cmd.csv").string();
  const CompensateReport report = run_compensate(q);
  EXPECT_EQ(report.settings, "inverse exact of the rate-dependent PI");
  const std::vector<double>& v = report.inverse.v;
  ASSERT_EQ(v.size(), 3001u);
  const double slope = 0.3 + 1.2 + 0.6, dt = 0.001;
  const long W = 20;
  std::vector<double> u_d(v.size());
  for (std::size_t k = 0; k < v.size(); ++k) u_d[k] = 10.0 * std::sin(2.0 * std::numbers::pi * 0.5 * dt * static_cast<double>(k));
  const double v0 = (u_d[0] - d) / slope;
  std::vector<double> z(r.size(), v0), history(static_cast<std::size_t>(W) + 1, v0);  // oldest first
  double worst = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double f = 1.0 + beta * std::abs(history.back() - history.front()) / (static_cast<double>(W) * dt) / s;
    double y = d;
    for (std::size_t i = 0; i < r.size(); ++i) {
      z[i] = std::clamp(z[i], v[k] - f * r[i], v[k] + f * r[i]);
      y += w[i] * z[i];
    }
    history.erase(history.begin());
    history.push_back(v[k]);
    worst = std::max(worst, std::abs(y - u_d[k]));
  }
  EXPECT_LT(worst, 1e-12);
  q.inverse.kind = InverseKind::none;
  const CompensateReport none = run_compensate(q);
  for (std::size_t k = 0; k < v.size(); k += 250) EXPECT_NEAR(none.inverse.v[k], (u_d[k] - d) / slope, 1e-12);
  // smooth: this PI has a threshold-0 play (no jumps), so smooth is exact; zhou is refused.
  q.inverse.kind = InverseKind::smooth;
  q.inverse.zeta = 1.0;
  q.inverse.omega = 30.0;
  const CompensateReport smooth = run_compensate(q);
  EXPECT_EQ(smooth.inverse.v, v);
  EXPECT_EQ(smooth.settings, "inverse smooth of the rate-dependent PI, zeta 1, omega 30 rad/s");
  q.inverse.kind = InverseKind::zhou;
  try {
    (void)run_compensate(q);
    FAIL() << "zhou of a rate-dependent PI";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.problem().field, "inverse");
  }
}

// Desired samples in memory: the exact inverse v = u_d / m + c_r on the rising part, the
// columns in the report, and no file where `output` is "".
TEST(Compensate, SamplesInMemoryGiveTheColumnsAndWriteNothing) {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_compensate_memory";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  CompensateRequest r = sine_request("");
  r.trajectory.clear();
  r.duration_s.reset();
  r.desired_t = std::vector<double>{0.0, 0.1, 0.2, 0.3};
  r.desired_u = std::vector<double>{0.0, 1.0, 2.0, 3.0};
  const CompensateReport report = run_compensate(r);
  fs::current_path(before);
  EXPECT_TRUE(fs::is_empty(dir));
  ASSERT_GE(report.columns.size(), 3u);
  EXPECT_EQ(report.columns[0].name, "t");
  EXPECT_EQ(report.columns[0].values, *r.desired_t);
  EXPECT_EQ(report.columns[2].name, "v");
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(report.columns[2].values[k], (*r.desired_u)[k] / 0.5 + 2.0, 1e-12);
  EXPECT_EQ(report.comments[1].rfind("desired: samples in memory (4 rows, samples hash ", 0), 0u) << report.comments[1];
  r.desired_t = std::vector<double>{0.0, 0.1, 0.1, 0.3};
  EXPECT_THROW((void)run_compensate(r), DataError);
  r.trajectory = "sine:amp=1,freq=1";
  EXPECT_EQ(r.check().value().field, "desired_file");
}
