#include "cablelash/identify/identify_logs.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include <gtest/gtest.h>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/io/params_io.hpp"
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

namespace {

/// Two logs of one PI (thresholds 0, 0.3, 0.6, 0.9) at rest angles 2 and 5, written as CSVs.
std::vector<std::string> two_pi_logs(const fs::path& dir) {
  fs::create_directories(dir);
  const PiParams p{{0.0, 0.3, 0.6, 0.9}, {0.5, 1.0, 0.7, 0.3}, 0.0, 0.0};
  std::vector<std::string> logs;
  for (int i = 0; i < 2; ++i) {
    PiParams q = p;
    q.offset = i == 0 ? 2.0 : 5.0;
    std::vector<double> t, v;
    for (int k = 0; k < 3000; ++k) {
      t.push_back(0.005 * k);
      v.push_back((2.0 + 0.5 * i) * std::sin(2.0 * std::numbers::pi * (0.5 + 0.3 * i) * t.back()));
    }
    HysteresisState rest;
    rest.memory.assign(q.thresholds.size(), v.front());
    rest.v = v.front();
    const std::vector<double> u = PiModel(q).apply(v, rest);
    logs.push_back((dir / ("pi" + std::to_string(i) + ".csv")).string());
    put_file(logs.back(), cablelash::format_csv({{"t", t}, {"v", v}, {"u", u}}));
  }
  return logs;
}

/// The summary CSV's rows (after the comment and the header) as fields.
std::vector<std::vector<std::string>> summary_rows(const std::string& path) {
  std::istringstream in(read_file(path));
  std::string line;
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("log,", 0) == 0) continue;
    std::vector<std::string> f;
    std::string cell;
    std::istringstream ls(line);
    while (std::getline(ls, cell, ',')) f.push_back(cell);
    if (line.back() == ',') f.emplace_back();
    rows.push_back(f);
  }
  return rows;
}

}  // namespace

// Issue 28: `identify LOG1 LOG2 --model pi|pi:rate|auto -o DIR/` wrote m 1, rms 0, samples 0
// and an uninitialised duration in every summary row, and auto the backlash candidate's.
// Each row is now the kept model's own file: its rms and samples, its fitted duration.
TEST(IdentifyLogs, SummaryRowsOfPiAndAutoAreEachKeptModelsOwnNumbers) {
  const fs::path dir = fresh_dir("pi-summary");
  const std::vector<std::string> logs = two_pi_logs(dir);
  for (const std::string model : {"pi", "pi:rate", "auto"}) {
    IdentifyLogsRequest r;
    r.base.input_column = "v";
    r.base.output_column = "u";
    r.base.model = model;
    r.logs = logs;
    r.output_dir = (dir / (model == "pi:rate" ? "rate" : model)).string();
    const IdentifyLogsReport report = run_identify_logs(r);
    const auto rows = summary_rows(report.summary_csv);
    ASSERT_EQ(rows.size(), 2u) << model;
    const nlohmann::json summary = nlohmann::json::parse(read_file(report.summary_json));
    for (std::size_t i = 0; i < 2; ++i) {
      const nlohmann::json doc = nlohmann::json::parse(read_file(report.logs[i].params_file));
      const std::size_t samples = doc.at("fit").at("samples").get<std::size_t>();
      // columns: log,method,m,c_r,c_l,width,se_m,se_c_r,se_c_l,rms_simulation,rms_linear,samples,duration_s,...,model
      EXPECT_EQ(rows[i][11], std::to_string(samples)) << model;
      EXPECT_GT(samples, 1000u);
      EXPECT_EQ(std::stod(rows[i][9]), doc.at("fit").at("rms_simulation").get<double>()) << model;
      EXPECT_EQ(rows[i][2], "") << model << ": a PI has no m";
      const double duration = 0.005 * static_cast<double>(samples - 1);  // the fitted part of t = 0.005 k
      EXPECT_NEAR(summary["logs"][i]["duration_s"].get<double>(), duration, 1e-9) << model;
      const std::string kept = doc.contains("variant") ? "pi:rate" : doc.at("model").get<std::string>();
      EXPECT_EQ(rows[i].back(), kept) << model;
      EXPECT_EQ(summary["logs"][i]["model"], kept) << model;
      if (model == "auto") {
        EXPECT_EQ(doc.at("model_selection").at("chosen"), kept);
      }
    }
  }
}

// The joint PI of two sessions of one PI at rest angles 2 and 5: one shape, each log's
// offset listed with its samples hash, the mean as the file's; no section of one log
// (issue 28: fit.linear zeros, zero moving detection, the first log's hash).
TEST(IdentifyLogs, JointPiFileListsEveryLogsOffsetAndHashAndNoPlaceholder) {
  const fs::path dir = fresh_dir("pi-joint");
  const std::vector<std::string> logs = two_pi_logs(dir);
  IdentifyLogsRequest r;
  r.base.input_column = "v";
  r.base.output_column = "u";
  r.base.model = "pi";
  r.base.thresholds = {0.0, 0.3, 0.6, 0.9};
  r.logs = logs;
  r.joint = true;
  r.output_dir = (dir / "fits").string();
  const IdentifyLogsReport report = run_identify_logs(r);
  const nlohmann::json j = nlohmann::json::parse(read_file(report.joint->params_file));
  EXPECT_EQ(j.at("model"), "pi");
  EXPECT_NEAR(j.at("offsets").at("per_log")[0].at("offset").get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(j.at("offsets").at("per_log")[1].at("offset").get<double>(), 5.0, 1e-9);
  EXPECT_NEAR(j.at("offset").get<double>(), 3.5, 1e-9);
  EXPECT_NEAR(j.at("offsets").at("spread").get<double>(), 3.0, 1e-9);
  EXPECT_LT(j.at("fit").at("rms_simulation").get<double>(), 1e-9);
  for (std::size_t i = 0; i < 2; ++i) {
    const nlohmann::json own = nlohmann::json::parse(read_file(report.logs[i].params_file));
    EXPECT_EQ(j.at("inputs").at("samples_hashes")[i], report.logs[i].report.source.samples_hash);
    EXPECT_EQ(j.at("offsets").at("per_log")[i].at("samples_hash"), report.logs[i].report.source.samples_hash);
    (void)own;
  }
  EXPECT_NE(j["inputs"]["samples_hashes"][0], j["inputs"]["samples_hashes"][1]);
  EXPECT_FALSE(j.at("inputs").contains("samples_hash"));
  EXPECT_FALSE(j.contains("moving_detection"));
  EXPECT_FALSE(j.at("fit").contains("linear"));
  // The file reads back as a PI at the mean offset.
  const ModelFile back = model_from_json(j, "joint.params.json");
  ASSERT_NE(back.pi(), nullptr);
  EXPECT_EQ(back.pi()->offset, j.at("offset").get<double>());
  const auto rows = summary_rows(report.summary_csv);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[2][0], "joint");
  EXPECT_EQ(rows[2][11], "6000");
  EXPECT_EQ(rows[2].back(), "pi");
  // One offset for both: the same shape cannot hold both rest angles.
  r.joint_offset = "shared";
  r.output_dir = (dir / "shared").string();
  const IdentifyLogsReport shared = run_identify_logs(r);
  const nlohmann::json s = nlohmann::json::parse(read_file(shared.joint->params_file));
  EXPECT_EQ(s["offsets"]["per_log"][0]["offset"], s["offsets"]["per_log"][1]["offset"]);
  EXPECT_GT(s["fit"]["rms_simulation"].get<double>(), 0.5);
  r.joint_offset = "each";
  EXPECT_THROW((void)run_identify_logs(r), FieldError);
}

// The joint backlash's file has no section that is one log's either.
TEST(IdentifyLogs, JointBacklashFileHasEveryLogsHashAndNoPlaceholder) {
  const fs::path dir = fresh_dir("bl-joint");
  const std::vector<std::string> logs = two_pi_logs(dir);
  IdentifyLogsRequest r;
  r.base.input_column = "v";
  r.base.output_column = "u";
  r.logs = logs;
  r.joint = true;
  r.output_dir = (dir / "fits").string();
  const IdentifyLogsReport report = run_identify_logs(r);
  const nlohmann::json j = nlohmann::json::parse(read_file(report.joint->params_file));
  EXPECT_EQ(j.at("inputs").at("samples_hashes").size(), 2u);
  EXPECT_FALSE(j.at("inputs").contains("samples_hash"));
  EXPECT_FALSE(j.contains("moving_detection"));
  EXPECT_FALSE(j.at("fit").contains("linear"));
}
