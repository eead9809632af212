// Reading the commands' files back: errors name the file; commands rebuilt from metadata.
#include "cablelash/report/inputs.hpp"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"

using namespace cablelash;
using namespace cablelash::report;

namespace {

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("cablelash_report_inputs_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

template <typename E, typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Inputs, MissingAndMalformedFilesAreErrorsNamingThem) {
  const auto dir = scratch("bad");
  EXPECT_NE(error_of<InputError>([&] { (void)read_params_input((dir / "nope.json").string()); }).find("nope.json"),
            std::string::npos);
  write(dir / "broken.json", "{\"m\": 1,");
  const std::string broken = error_of<DataError>([&] { (void)read_params_input((dir / "broken.json").string()); });
  // The text ends after 8 bytes, where a key must follow: line 1, column 9.
  EXPECT_NE(broken.find("broken.json:1:9: "), std::string::npos) << broken;
  write(dir / "neg.json", R"({"schema_version": 1, "model": "backlash", "m": -1, "c_r": 1, "c_l": -1})");
  const std::string neg = error_of<DataError>([&] { (void)read_params_input((dir / "neg.json").string()); });
  EXPECT_NE(neg.find("neg.json"), std::string::npos) << neg;
  EXPECT_NE(neg.find("m"), std::string::npos) << neg;
  write(dir / "trace.csv", "t,m,c_r\n0,1,2\n1,1,2\n");
  const std::string tr = error_of<DataError>([&] { (void)read_trace_input((dir / "trace.csv").string()); });
  EXPECT_NE(tr.find("trace.csv"), std::string::npos) << tr;
  EXPECT_NE(tr.find("c_l"), std::string::npos) << tr;
  write(dir / "run.csv", "a,b\n1,2\n");
  const std::string run = error_of<DataError>([&] { (void)read_evaluation_input((dir / "run.csv").string()); });
  EXPECT_NE(run.find("run.csv: neither"), std::string::npos) << run;
  EXPECT_NE(run.find("columns are: a, b"), std::string::npos) << run;
}

TEST(Inputs, EvaluateFilesAreReadWithTheirMetrics) {
  const auto dir = scratch("eval");
  write(dir / "run.csv", "# cablelash evaluate\nt,u_d,v,theta_m,u,error,motor_rate,torque\n0,0,1,0.5,0,0,0,0\n1,1,2,1.5,0.75,0.25,1,0.1\n");
  write(dir / "run.csv.metrics.json",
        R"({"tool": "cablelash evaluate", "version": "0.2.0", "inverse": {"kind": "smooth", "zeta": 1, "omega_rad_s": 50},
            "metrics": {"max_error_deg": 0.25}, "series": "run.csv", "params_file": "p.json", "scenario": {"name": "laprotek"},
            "desired": {"trajectory": "sine:amp=10,freq=0.1", "duration_s": 30, "rate_hz": 1000}, "plant": "cable"})");
  for (const auto& path : {dir / "run.csv", dir / "run.csv.metrics.json"}) {
    const EvaluationInput r = read_evaluation_input(path.string());
    EXPECT_EQ(r.label, "smooth");
    EXPECT_EQ(r.settings, "ζ 1, ω 50 rad/s");
    ASSERT_EQ(r.t.size(), 2u);
    EXPECT_DOUBLE_EQ(r.error[1], 0.25);
    ASSERT_TRUE(r.metrics.has_value());
    EXPECT_DOUBLE_EQ((*r.metrics)["max_error_deg"].get<double>(), 0.25);
    EXPECT_EQ(evaluate_command(*r.meta),
              "cablelash evaluate --params p.json --scenario laprotek --trajectory sine:amp=10,freq=0.1 --duration 30 "
              "--rate 1000 --inverse smooth --zeta 1 --omega 50 --plant cable -o run.csv");
  }
  // Metrics from the series: |error| max 0.25, RMS sqrt((0 + 0.0625) / 2), |v − θm| 0.5.
  const RunMetrics m = metrics_of(read_evaluation_input((dir / "run.csv").string()), 0.0);
  EXPECT_DOUBLE_EQ(m.max_error, 0.25);
  EXPECT_DOUBLE_EQ(m.rms_error, std::sqrt(0.0625 / 2));
  EXPECT_DOUBLE_EQ(m.max_tracking, 0.5);
}

TEST(Inputs, CommandsAreRebuiltFromMetadata) {
  const nlohmann::json params = {
      {"inputs", {{"file", "my log.csv"}, {"columns", {{"time", "Time"}, {"input", "Tendon Disp."}, {"output", "Angle x"}}},
                  {"units", {{"input", "mm"}, {"output", "deg"}}}}},
      {"method", "rls"},
      {"options", {{"forgetting", 0.999}, {"moving_threshold", 0.0}, {"loss", "none"}}}};
  EXPECT_EQ(identify_command(params, "p.json"),
            "cablelash identify 'my log.csv' --time-col Time --input-col 'Tendon Disp.' --output-col 'Angle x' "
            "--input-units mm --method rls --forgetting 0.999 -o p.json");
  const nlohmann::json meta = {{"scenario", {{"name", "laprotek"}}},
                               {"duration_s", 60.0},
                               {"log", {{"rate_hz", 1000.0}, {"path", "log.csv"}, {"truth", false}}},
                               {"command", {{"kind", "file"}, {"path", "cmd.csv"}, {"command_column", "v"}}},
                               {"overrides", {"plant.mu=0.1"}}};
  EXPECT_EQ(simulate_command(meta),
            "cablelash simulate --scenario laprotek --duration 60 --rate 1000 --command cmd.csv --command-col v "
            "--set plant.mu=0.1 -o log.csv");
  EXPECT_EQ(identify_command(nlohmann::json::object()), "");
}

TEST(Inputs, TheLoopUsesTheColumnsAndMovingSettingsParamsRecorded) {
  const std::string root = CABLELASH_SOURCE_DIR;
  const ParamsInput p = read_params_input(root + "/data/params/laprotek.json");
  const LogInput log = read_log_input(root + "/data/logs/laprotek.csv", &p);
  EXPECT_EQ(log.input_col, "motor");
  EXPECT_EQ(log.output_col, "output");
  EXPECT_EQ(log.t.size(), 30001u);
  const MovingDetection m = moving_for(log, &p);
  // The same counts identify recorded.
  EXPECT_EQ(m.up, p.doc["samples"]["moving_up"].get<std::size_t>());
  EXPECT_EQ(m.down, p.doc["samples"]["moving_down"].get<std::size_t>());
}

TEST(Inputs, EstimatesAreReadAndFoundBesideTheirRun) {
  const auto dir = scratch("estimates");
  write(dir / "run.csv", "t,u_d,v,theta_m,u,error,motor_rate,torque\n0,0,1,0.5,0,0,0,0\n1,1,2,1.5,0.75,0.25,1,0.1\n");
  write(dir / "run.csv.metrics.json",
        R"({"tool": "cablelash evaluate", "inverse": {"kind": "smooth", "zeta": 1, "omega_rad_s": 50},
            "adaptive": {"mode": "rls", "forgetting": 0.999}, "series": "run.csv", "estimates": "e.csv"})");
  // Named by the metrics: found beside it.
  write(dir / "e.csv", "# evaluate\nt,m,c_r,c_l,m_2sigma,c_r_2sigma,c_l_2sigma,rls_m,accepted\n0.1,1,0,0,9,9,9,1,0\n0.2,0.9,2,-1,0.1,0.2,0.3,0.9,1\n");
  const EvaluationInput run = read_evaluation_input((dir / "run.csv").string());
  EXPECT_EQ(adaptive_mode_of(run), "rls");
  EXPECT_EQ(estimates_path_of(run), (dir / "e.csv").string());
  const EstimatesInput e = read_estimates_input(estimates_path_of(run));
  EXPECT_EQ(e.t, (std::vector<double>{0.1, 0.2}));
  EXPECT_EQ(e.c_r, (std::vector<double>{0, 2}));
  EXPECT_EQ(e.c_l_2sigma, (std::vector<double>{9, 0.3}));
  EXPECT_EQ(e.accepted, (std::vector<std::uint8_t>{0, 1}));
  // Named but gone: an error naming the metrics file and the name.
  std::filesystem::remove(dir / "e.csv");
  const std::string gone = error_of<InputError>([&] { (void)estimates_path_of(run); });
  EXPECT_NE(gone.find("run.csv.metrics.json: names estimates e.csv"), std::string::npos) << gone;
  // Written to stdout ("-"): nothing to read back.
  write(dir / "out.csv", "t,u_d,v,theta_m,u,error,motor_rate,torque\n0,0,1,0.5,0,0,0,0\n1,1,2,1.5,0.75,0.25,1,0.1\n");
  write(dir / "out.csv.metrics.json", R"({"adaptive": {"mode": "rls"}, "series": "out.csv", "estimates": "-"})");
  EXPECT_EQ(estimates_path_of(read_evaluation_input((dir / "out.csv").string())), "");
  // No metrics: <series>.estimates.csv when it exists, else none.
  const auto bare = dir / "bare.csv";
  std::filesystem::copy_file(dir / "run.csv", bare);
  EXPECT_EQ(estimates_path_of(read_evaluation_input(bare.string())), "");
  write(dir / "bare.csv.estimates.csv", "t,m,c_r,c_l\n0,1,0,0\n1,1,1,-1\n");
  EXPECT_EQ(estimates_path_of(read_evaluation_input(bare.string())), bare.string() + ".estimates.csv");
  const EstimatesInput plain = read_estimates_input(bare.string() + ".estimates.csv");
  EXPECT_TRUE(plain.m_2sigma.empty() && plain.accepted.empty());
}

TEST(Inputs, BadEstimatesAreErrorsNamingFileLineAndColumn) {
  const auto dir = scratch("bad_estimates");
  write(dir / "few.csv", "t,m,c_r\n0,1,0\n1,1,1\n");
  const std::string few = error_of<DataError>([&] { (void)read_estimates_input((dir / "few.csv").string()); });
  EXPECT_NE(few.find("few.csv: no column \"c_l\""), std::string::npos) << few;
  write(dir / "flag.csv", "# c\nt,m,c_r,c_l,accepted\n0,1,0,0,0\n1,1,1,-1,2\n");
  const std::string flag = error_of<DataError>([&] { (void)read_estimates_input((dir / "flag.csv").string()); });
  EXPECT_NE(flag.find("flag.csv:4:"), std::string::npos) << flag;
  EXPECT_NE(flag.find("accepted is 2, expected 0 or 1"), std::string::npos) << flag;
  write(dir / "text.csv", "t,m,c_r,c_l\n0,1,0,0\n1,x,1,-1\n");
  const std::string text = error_of<DataError>([&] { (void)read_estimates_input((dir / "text.csv").string()); });
  EXPECT_NE(text.find("text.csv:3"), std::string::npos) << text;
  EXPECT_NE(error_of<InputError>([&] { (void)read_estimates_input((dir / "nope.csv").string()); }).find("nope.csv"),
            std::string::npos);
}
