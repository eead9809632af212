#include "cablelash/identify/identify_log.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/io/params_io.hpp"
#include "log_simulation.hpp"
#include "shared_data.hpp"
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

namespace {

/// The window table identify --method windowed wrote, as columns by name.
std::map<std::string, std::vector<double>> read_table(const std::string& path) {
  const std::vector<std::string> names = read_csv_header(path);
  std::vector<ColumnSelector> sel;
  for (const auto& n : names) sel.push_back(ColumnSelector::by_name(n));
  const CsvTable t = read_csv(path, sel);
  std::map<std::string, std::vector<double>> out;
  for (std::size_t i = 0; i < names.size(); ++i) out[names[i]] = t.columns[i];
  return out;
}

bool any_warning_has(const IdentifyReport& r, const std::string& text) {
  for (const auto& w : r.warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

// A log whose backlash narrows halfway (c_r 1.5 -> 0.6, c_l -1.0 -> -0.3 deg at 30 s, m 0.8
// throughout; eq. (1) in tests/log_simulation.hpp): every window is in the table, the windows
// wholly before and after the change find each half's truth, the parameter file holds the
// last window and says which, and the warning names the change (not the columns or units).
TEST(IdentifyLog, WindowedWritesEveryWindowOfALogWhoseBacklashChanges) {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_identify_windowed";
  fs::remove_all(dir);
  fs::create_directories(dir);
  cablelash::testing::LogSpec spec;
  spec.varying = [](double t, double& m, double& cr, double& cl) {
    m = 0.8;
    cr = t < 30.0 ? 1.5 : 0.6;
    cl = t < 30.0 ? -1.0 : -0.3;
  };
  const cablelash::testing::SimulatedLog log = cablelash::testing::simulate_log(spec);
  const std::string log_path = (dir / "log.csv").string();
  put_csv(log_path, {{"t", log.t}, {"v", log.v}, {"u", log.u}});
  IdentifyRequest r;
  r.log = log_path;
  r.input_column = "v";
  r.output_column = "u";
  r.method = "windowed";
  r.window_s = 8.0;
  r.window_step_s = 2.0;
  r.trace_file = (dir / "windows.csv").string();
  r.output = (dir / "p.json").string();
  const IdentifyReport report = run_identify(r);

  auto table = read_table(r.trace_file);
  for (const char* c : {"t_from", "t_to", "m", "c_r", "c_l", "rms_simulation", "rms_linear", "samples", "moving"})
    ASSERT_TRUE(table.count(c)) << c;
  const std::size_t n = table["t_to"].size();
  // Window ends every 2 s from 8 s to the end, and the last sample: all solvable here.
  EXPECT_GE(n, static_cast<std::size_t>((log.t.back() - 8.0) / 2.0));
  std::size_t before = 0, after = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(table["t_to"][i] - table["t_from"][i], 8.0, 0.05) << "window " << i;
    EXPECT_NEAR(table["m"][i], 0.8, 0.02) << "window " << i;
    if (table["t_to"][i] < 30.0) {
      ++before;
      EXPECT_NEAR(table["c_r"][i], 1.5, 0.06) << "window " << i;
      EXPECT_NEAR(table["c_l"][i], -1.0, 0.06) << "window " << i;
    } else if (table["t_from"][i] > 30.0) {
      ++after;
      EXPECT_NEAR(table["c_r"][i], 0.6, 0.06) << "window " << i;
      EXPECT_NEAR(table["c_l"][i], -0.3, 0.06) << "window " << i;
    }
  }
  EXPECT_GE(before, 5u);
  EXPECT_GE(after, 5u);

  const nlohmann::json doc = parse_json_strict(read_file(r.output), r.output);
  EXPECT_EQ(doc["window"]["t_from_s"].get<double>(), table["t_from"].back());
  EXPECT_EQ(doc["window"]["t_to_s"].get<double>(), table["t_to"].back());
  EXPECT_EQ(doc["window"]["of"].get<std::size_t>(), n);
  ASSERT_EQ(doc["windows"].size(), n);
  EXPECT_EQ(doc["c_r"].get<double>(), table["c_r"].back());
  EXPECT_EQ(doc["fit"]["over"], "window");
  EXPECT_EQ(doc["fit"]["rms_simulation"].get<double>(), table["rms_simulation"].back());
  EXPECT_TRUE(doc.contains("fit_whole_log"));
  EXPECT_TRUE(any_warning_has(report, "the parameters change along the log")) << ::testing::PrintToString(report.warnings);
  EXPECT_TRUE(any_warning_has(report, "c_r from ")) << ::testing::PrintToString(report.warnings);
  EXPECT_FALSE(any_warning_has(report, "check the columns")) << ::testing::PrintToString(report.warnings);
}

// The same log with a constant backlash: no warning of a change.
TEST(IdentifyLog, WindowedDoesNotWarnOfAChangeWhereThereIsNone) {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_identify_windowed_const";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const cablelash::testing::SimulatedLog log = cablelash::testing::simulate_log(cablelash::testing::LogSpec{});
  const std::string log_path = (dir / "log.csv").string();
  put_csv(log_path, {{"t", log.t}, {"v", log.v}, {"u", log.u}});
  IdentifyRequest r;
  r.log = log_path;
  r.input_column = "v";
  r.output_column = "u";
  r.method = "windowed";
  r.window_s = 8.0;
  r.window_step_s = 4.0;
  r.output = (dir / "p.json").string();
  const IdentifyReport report = run_identify(r);
  EXPECT_FALSE(any_warning_has(report, "change along")) << ::testing::PrintToString(report.warnings);
  const nlohmann::json doc = parse_json_strict(read_file(r.output), r.output);
  EXPECT_GE(doc["windows"].size(), 10u);
}

// The measured catheter log (tendon mm in, angle deg out; its README): the windowed fit
// writes every window, and the params file names the last one.
TEST(IdentifyLog, WindowedOnTheMeasuredCatheterLogWritesEveryWindow) {
  const std::string path = cablelash::testing::shared_file("data/tendon-catheter/data_1_1.csv");
  CABLELASH_SKIP_WITHOUT(path);
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_identify_windowed_catheter";
  fs::remove_all(dir);
  fs::create_directories(dir);
  IdentifyRequest r;
  r.log = path;
  r.time_column = "Time";
  r.input_column = "Tendon Disp.";
  r.output_column = "Angle x";
  r.input_unit = "mm";
  r.output_unit = "deg";
  r.method = "windowed";
  r.trace_file = (dir / "windows.csv").string();
  r.output = (dir / "p.json").string();
  const IdentifyReport report = run_identify(r);
  auto table = read_table(r.trace_file);
  const nlohmann::json doc = parse_json_strict(read_file(r.output), r.output);
  const std::size_t n = table["t_to"].size();
  ASSERT_GE(n, 2u);
  EXPECT_EQ(doc["windows"].size(), n);
  EXPECT_EQ(doc["window"]["t_to_s"].get<double>(), table["t_to"].back());
  EXPECT_EQ(doc["m"].get<double>(), table["m"].back());
  EXPECT_EQ(doc["units"]["c_r"], "mm");
  for (std::size_t i = 0; i < n; ++i) EXPECT_LT(table["t_from"][i], table["t_to"][i]);
  // Whatever this log's windows find, no warning blames the columns or units for the
  // windows' spread.
  for (const auto& w : report.warnings)
    if (w.find("window") != std::string::npos) { EXPECT_EQ(w.find("check the columns"), std::string::npos) << w; }
}
