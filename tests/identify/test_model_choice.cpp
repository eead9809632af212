#include "cablelash/identify/model_choice.hpp"

#include <filesystem>

#include <gtest/gtest.h>

#include "shared_data.hpp"

#include "cablelash/core/error.hpp"
#include "cablelash/identify/identify_log.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/params_io.hpp"

namespace fs = std::filesystem;
using namespace cablelash;

namespace {
nlohmann::json identify_auto(const std::string& log, const std::string& in, const std::string& out_col,
                             const std::string& name, const std::string& model = "auto") {
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_model_choice";
  fs::create_directories(dir);
  IdentifyRequest r;
  r.log = log;
  r.input_column = in;
  r.output_column = out_col;
  r.model = model;
  r.output = (dir / name).string();
  const IdentifyReport report = run_identify(r);
  EXPECT_NE(report.summary.find("<- chosen (lowest held-out rms)"), std::string::npos) << report.summary;
  (void)read_model_file(r.output, PiVariants::rate);  // what it wrote reads back as a model
  return nlohmann::json::parse(read_file(r.output));
}
}  // namespace

TEST(ModelSpec, ParsesTheKindsAndNamesTheFlagOtherwise) {
  EXPECT_EQ(ModelSpec::parse("pi").operators, 10u);
  EXPECT_EQ(ModelSpec::parse("pi:n=20").operators, 20u);
  EXPECT_EQ(ModelSpec::parse("pi:n=20").describe(), "pi:n=20");
  EXPECT_EQ(ModelSpec::parse("auto").kind, "auto");
  EXPECT_FALSE(ModelSpec::parse("pi:n=20").rate);
  const ModelSpec rate = ModelSpec::parse("pi:rate");
  EXPECT_EQ(rate.kind, "pi");
  EXPECT_TRUE(rate.rate);
  EXPECT_EQ(rate.operators, 10u);
  EXPECT_EQ(rate.rate_window_s, 0.05);
  EXPECT_EQ(rate.describe(), "pi:rate");
  const ModelSpec auto_rate = ModelSpec::parse("auto:rate");
  EXPECT_EQ(auto_rate.kind, "auto");
  EXPECT_TRUE(auto_rate.rate);
  EXPECT_EQ(auto_rate.describe(), "auto:rate");
  EXPECT_FALSE(ModelSpec::parse("auto").rate);
  const ModelSpec rate_n = ModelSpec::parse("pi:n=12,rate,window=0.1");
  EXPECT_TRUE(rate_n.rate);
  EXPECT_EQ(rate_n.operators, 12u);
  EXPECT_EQ(rate_n.rate_window_s, 0.1);
  EXPECT_EQ(rate_n.describe(), "pi:rate,n=12,window=0.1");
  for (const char* bad : {"pi:n=0", "pi:n=x", "pi:n=", "bouc-wen", "pi:n=3.5", "pi:rate,rate", "pi:rate,n=3,n=4",
                          "pi:window=0.1", "pi:rate,window=0", "pi:rate,window=x", "pi:", "pi:fast", "pi:rate,"}) {
    try {
      (void)ModelSpec::parse(bad);
      ADD_FAILURE() << bad;
    } catch (const FieldError& e) {
      EXPECT_EQ(e.problem().field, "model") << bad;
    }
  }
}

TEST(ModelChoice, AutoPicksTheBacklashOnTheBundledLaprotekLog) {
  const auto doc = identify_auto(std::string(CABLELASH_SOURCE_DIR) + "/data/logs/laprotek.csv", "motor", "output", "lap.json");
  EXPECT_EQ(doc.at("model"), "backlash");
  EXPECT_EQ(doc.at("model_selection").at("chosen"), "backlash");
  EXPECT_EQ(doc.at("model_selection").at("holdout"), 0.3);
  ASSERT_EQ(doc.at("model_selection").at("candidates").size(), 3u);  // backlash, pi, pi:rate
  // Each candidate's numbers are recorded (the report draws them all): the chosen one's are the file's.
  const auto& chosen = doc.at("model_selection").at("candidates").at(0);
  EXPECT_EQ(chosen.at("model"), "backlash");
  for (const char* k : {"m", "c_r", "c_l"}) EXPECT_EQ(chosen.at("parameters").at(k), doc.at(k)) << k;
  const auto& pi = doc.at("model_selection").at("candidates").at(1).at("parameters");
  EXPECT_EQ(pi.at("model"), "pi");
  EXPECT_EQ(pi.at("weights").size(), pi.at("thresholds").size());
  const auto& rate = doc.at("model_selection").at("candidates").at(2);
  EXPECT_EQ(rate.at("model"), "pi:rate");
  EXPECT_EQ(rate.at("parameters").at("variant"), "rate");
  EXPECT_GE(rate.at("rms_held_out").get<double>(), doc.at("model_selection").at("candidates").at(0).at("rms_held_out").get<double>());
  // auto:rate (its name while only compensate took the rate PI) is the same comparison.
  const auto with_rate = identify_auto(std::string(CABLELASH_SOURCE_DIR) + "/data/logs/laprotek.csv", "motor",
                                       "output", "lap-rate.json", "auto:rate");
  EXPECT_EQ(with_rate.at("model_selection").at("candidates"), doc.at("model_selection").at("candidates"));
}

TEST(ModelChoice, AutoPicksThePiOnTheCatheterLog) {
  const std::string path = cablelash::testing::shared_file("data/tendon-catheter/data_1_1.csv");
  CABLELASH_SKIP_WITHOUT(path);
  // auto compares the backlash, the PI and the rate-dependent PI (every command takes each):
  // both PIs beat the backlash held out, the rate PI the classical one (docs/models.md).
  const auto doc = identify_auto(path, "Tendon Disp.", "Angle x", "cath.json");
  EXPECT_EQ(doc.at("model"), "pi");
  const auto& c = doc.at("model_selection").at("candidates");
  ASSERT_EQ(c.size(), 3u);
  EXPECT_EQ(c.at(1).at("model"), "pi");
  EXPECT_EQ(c.at(2).at("model"), "pi:rate");
  EXPECT_LT(c.at(1).at("rms_held_out").get<double>(), c.at(0).at("rms_held_out").get<double>());
  EXPECT_LT(c.at(2).at("rms_held_out").get<double>(), c.at(1).at("rms_held_out").get<double>());
  EXPECT_EQ(doc.at("model_selection").at("chosen"), "pi:rate");
  EXPECT_EQ(doc.at("variant"), "rate");
  EXPECT_EQ(doc.at("thresholds").size(), 10u);
  EXPECT_GT(doc.at("rate_gain").get<double>(), 0.0);
  // beta's standard error is recorded beside the others (rate_pi_fit.hpp: its curvature).
  EXPECT_GT(doc.at("standard_errors").at("rate_gain").get<double>(), 0.0);
}

TEST(ModelChoice, SplitsThatLeaveTooFewSamplesAreRefused) {
  std::vector<double> t(101);
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = 0.5 * static_cast<double>(k);  // 0 .. 50 s
  EXPECT_EQ(fit_samples(t, 0.3), 70u);  // before 35 s
  EXPECT_EQ(fit_samples(t, 0.0), 101u);
  EXPECT_THROW((void)fit_samples(std::vector<double>(t.begin(), t.begin() + 15), 0.5), DataError);
  EXPECT_THROW((void)fit_samples(t, 0.99), FieldError);
}
