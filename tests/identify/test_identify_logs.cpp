#include "cablelash/identify/identify_logs.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/file_io.hpp"
#include "put_file.hpp"
#include "test_folder.hpp"
using testing_files::put_file;

#include "shared_data.hpp"

namespace fs = std::filesystem;
using namespace cablelash;

namespace {

const std::string kCatheter = cablelash::testing::shared_file("data/tendon-catheter/");

std::vector<std::string> catheter_logs() {
  std::vector<std::string> logs;
  for (int i = 1; i <= 5; ++i) logs.push_back(kCatheter + "data_1_" + std::to_string(i) + ".csv");
  return logs;
}

IdentifyRequest catheter_request() {
  IdentifyRequest r;
  r.input_column = "Tendon Disp.";
  r.output_column = "Angle x";
  r.input_unit = "mm";
  r.output_unit = "deg";
  return r;
}

/// A folder that does not exist yet, in this test's own scratch folder (not a fixed /tmp
/// path another run could be using at the same time).
fs::path fresh_dir(const std::string& name) { return cablelash::testing::test_folder(name) / "out"; }

/// A parameter file without its one wall-clock entry (solver.time_s), which differs
/// between any two runs, single-log or not.
std::string without_wall_time(const std::string& path) {
  nlohmann::json doc = nlohmann::json::parse(read_file(path));
  doc["solver"].erase("time_s");
  return doc.dump(2);
}

}  // namespace

// Five logs in one call: each file is the single-log run's (the wall time aside), and the
// summary and the files are the same bytes on 1 and on 2 threads.
TEST(IdentifyLogs, EachFileIsTheSingleLogRunOnAnyThreadCount) {
  for (const std::string& log : catheter_logs())
    CABLELASH_SKIP_WITHOUT(log);
  const fs::path one = fresh_dir("one"), two = fresh_dir("two"), single = fresh_dir("single");
  IdentifyLogsRequest many;
  many.base = catheter_request();
  many.logs = catheter_logs();
  many.output_dir = one.string() + "/";
  many.threads = 1;
  const IdentifyLogsReport r1 = run_identify_logs(many);
  many.output_dir = two.string() + "/";
  many.threads = 2;
  const IdentifyLogsReport r2 = run_identify_logs(many);
  EXPECT_EQ(r2.threads, 2u);
  fs::create_directories(single);
  for (const std::string& log : catheter_logs()) {
    IdentifyRequest r = catheter_request();
    r.log = log;
    r.output = (single / "p.json").string();
    run_identify(r);
    const std::string name = fs::path(log).stem().string() + ".params.json";
    EXPECT_EQ(without_wall_time((one / name).string()), without_wall_time(r.output)) << log;
    EXPECT_EQ(without_wall_time((two / name).string()), without_wall_time(r.output)) << log;
  }
  EXPECT_EQ(read_file((one / "identify-summary.csv").string()), read_file((two / "identify-summary.csv").string()));
  EXPECT_EQ(read_file((one / "identify-summary.json").string()), read_file((two / "identify-summary.json").string()));
  // The summary's input frequencies: the data README's "about" 0.1 .. 0.5 Hz (within 2 %:
  // the minima of a decaying sine on a drifting centre come a little early).
  ASSERT_EQ(r1.logs.size(), 5u);
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_NEAR(r1.logs[i].input.frequency_hz, 0.1 * double(i + 1), 0.002 * double(i + 1));
  const nlohmann::json summary = nlohmann::json::parse(read_file((one / "identify-summary.json").string()));
  EXPECT_EQ(summary["units"]["m"], "deg/mm");
  EXPECT_EQ(summary["logs"][0]["m"], r1.logs[0].report.result.params.m);
}

// --from/--to: the fit of the rows [from, to) is the fit of the CSV cut by hand.
TEST(IdentifyLogs, TimeWindowEqualsTheCsvCutByHand) {
  const std::string log = kCatheter + "data_1_2.csv";
  CABLELASH_SKIP_WITHOUT(log);
  const fs::path dir = fresh_dir("window");
  fs::create_directories(dir);
  // Cut by hand: the header and the lines whose first field (Time) is in [5, 25).
  std::ifstream in(log);
  std::ofstream cut(dir / "cut.csv");
  std::string line;
  std::getline(in, line);
  cut << line << "\n";
  std::size_t rows = 0;
  while (std::getline(in, line)) {
    const double t = std::stod(line.substr(0, line.find(',')));
    if (t >= 5.0 && t < 25.0) {
      cut << line << "\n";
      ++rows;
    }
  }
  cut.close();
  for (const std::string method : {"batch", "output-error"}) {
    IdentifyRequest whole = catheter_request();
    whole.method = method;
    whole.log = log;
    whole.from_s = 5.0;
    whole.to_s = 25.0;
    whole.output = (dir / "window.json").string();
    const IdentifyReport a = run_identify(whole);
    IdentifyRequest hand = catheter_request();
    hand.method = method;
    hand.log = (dir / "cut.csv").string();
    hand.output = (dir / "cut.json").string();
    const IdentifyReport b = run_identify(hand);
    EXPECT_EQ(a.result.samples, rows);
    EXPECT_EQ(a.result.params.m, b.result.params.m) << method;
    EXPECT_EQ(a.result.params.c_r, b.result.params.c_r) << method;
    EXPECT_EQ(a.result.params.c_l, b.result.params.c_l) << method;
    EXPECT_EQ(a.result.errors.m, b.result.errors.m) << method;
    EXPECT_EQ(a.result.fit.rms_simulation, b.result.fit.rms_simulation) << method;
    EXPECT_EQ(a.result.fit.rms_linear, b.result.fit.rms_linear) << method;
    const nlohmann::json doc = nlohmann::json::parse(read_file(whole.output));
    EXPECT_EQ(doc["inputs"]["window"]["rows"], rows);
  }
}

// Two logs of one exact backlash with different amplitudes and starting outputs: the joint
// fit is that backlash, and no log does worse under it than under its own fit.
TEST(IdentifyLogs, JointFitOfLogsOfOneBacklashIsThatBacklash) {
  const fs::path dir = fresh_dir("joint");
  fs::create_directories(dir);
  const BacklashParams truth{1.7, 0.4, -0.3};
  std::vector<std::string> logs;
  for (int i = 0; i < 2; ++i) {
    std::vector<double> t, v, u;
    Backlash b(truth, i == 0 ? -1.0 : 2.0);
    for (int k = 0; k < 3000; ++k) {
      t.push_back(0.005 * k);
      v.push_back((2.0 + 3.0 * i) * std::sin(2.0 * std::numbers::pi * (0.4 + 0.3 * i) * t.back()));
      u.push_back(b.step(v.back()));
    }
    logs.push_back((dir / ("log" + std::to_string(i) + ".csv")).string());
    put_file(logs.back(), cablelash::format_csv({{"t", t}, {"v", v}, {"u", u}}));
  }
  for (const std::string method : {"batch", "output-error"}) {
    IdentifyLogsRequest r;
    r.base.input_column = "v";
    r.base.output_column = "u";
    r.base.method = method;
    r.logs = logs;
    r.output_dir = (dir / method).string();
    r.joint = true;
    const IdentifyLogsReport report = run_identify_logs(r);
    ASSERT_TRUE(report.joint.has_value());
    const BacklashParams& p = report.joint->result.params;
    EXPECT_NEAR(p.m, truth.m, 1e-6) << method;
    EXPECT_NEAR(p.c_r, truth.c_r, 1e-5) << method;
    EXPECT_NEAR(p.c_l, truth.c_l, 1e-5) << method;
    EXPECT_EQ(report.joint->result.method, "joint-" + method);
    for (const LogSummary& s : report.logs) EXPECT_LT(*s.joint_rms, 1e-4) << method << " " << s.log;
    EXPECT_TRUE(fs::exists(dir / method / "joint.params.json"));
  }
}

TEST(IdentifyLogs, TwoLogsOfOneNameAreRefusedBeforeAnyWork) {
  IdentifyLogsRequest r;
  r.base.input_column = "v";
  r.base.output_column = "u";
  r.logs = {"a/log.csv", "b/log.csv"};
  r.output_dir = (fresh_dir("names") / "out").string();
  EXPECT_THROW(run_identify_logs(r), UsageError);
  EXPECT_FALSE(fs::exists(r.output_dir));
}
