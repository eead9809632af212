#include "cablelash/identify/validate.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <gtest/gtest.h>

#include "cablelash/identify/identify_log.hpp"
#include "cablelash/identify/validate_logs.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_reader.hpp"

#include "shared_data.hpp"

namespace fs = std::filesystem;
using namespace cablelash;

namespace {

const std::string kCatheter = cablelash::testing::shared_file("data/tendon-catheter/");

IdentifyRequest catheter_request(const std::string& log) {
  IdentifyRequest r;
  r.log = log;
  r.input_column = "Tendon Disp.";
  r.output_column = "Angle x";
  r.input_unit = "mm";
  r.output_unit = "deg";
  r.output = (fs::temp_directory_path() / "cablelash_test_validate.json").string();
  return r;
}

/// The backlash as one play operator of half width r = (c_r - c_l) / 2 (the design's PI
/// identity), written here on its own: z_k = clamp(z_{k-1}, v_k - r, v_k + r),
/// u_k = m z_k - m (c_r + c_l) / 2, started at z = u0 / m + (c_r + c_l) / 2.
std::vector<double> play_reference(const BacklashParams& p, const std::vector<double>& v, double u0) {
  const double r = 0.5 * (p.c_r - p.c_l), mid = 0.5 * (p.c_r + p.c_l);
  double z = u0 / p.m + mid;
  std::vector<double> u;
  for (const double x : v) {
    z = std::min(std::max(z, x - r), x + r);
    u.push_back(p.m * (z - mid));
  }
  return u;
}

double relative(double a, double b) { return std::abs(a - b) / std::max(std::abs(b), 1e-300); }

}  // namespace

// data_1_1's backlash on data_1_5 from data_1_5's own first output: the rms and max of an
// independent play recursion, the least-squares line's rms, cycles that add up.
TEST(Validate, ScoreOnAnotherLogIsThePlayRecursions) {
  const std::string fit_log = kCatheter + "data_1_1.csv", test_log = kCatheter + "data_1_5.csv";
  for (const std::string& f : {fit_log, test_log})
    CABLELASH_SKIP_WITHOUT(f);
  const IdentifyReport fit = run_identify(catheter_request(fit_log));
  const ParamsFile pf{fit.result.params, "mm", "deg"};
  const CsvTable table = read_csv(test_log, {ColumnSelector::parse("Time"), ColumnSelector::parse("Tendon Disp."),
                                             ColumnSelector::parse("Angle x")});
  const std::vector<double>& t = table.columns[0];
  const std::vector<double>& v = table.columns[1];
  const std::vector<double>& u = table.columns[2];
  const ValidationScore s = score_params(pf, t, v, u);

  const std::vector<double> y = play_reference(pf.params, v, u.front());
  double sum = 0.0, max = 0.0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    sum += (y[k] - u[k]) * (y[k] - u[k]);
    max = std::max(max, std::abs(y[k] - u[k]));
  }
  EXPECT_LT(relative(s.rms, std::sqrt(sum / double(u.size()))), 1e-9);
  EXPECT_LT(relative(s.max, max), 1e-9);
  // The line by its normal equations.
  double mv = 0, mu = 0;
  for (std::size_t k = 0; k < u.size(); ++k) mv += v[k], mu += u[k];
  mv /= double(u.size()), mu /= double(u.size());
  double sxx = 0, sxy = 0;
  for (std::size_t k = 0; k < u.size(); ++k) sxx += (v[k] - mv) * (v[k] - mv), sxy += (v[k] - mv) * (u[k] - mu);
  const double gain = sxy / sxx;
  double lin = 0;
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double e = u[k] - (mu + gain * (v[k] - mv));
    lin += e * e;
  }
  EXPECT_LT(relative(s.rms_linear, std::sqrt(lin / double(u.size()))), 1e-9);
  EXPECT_EQ(s.samples, u.size());
  EXPECT_EQ(s.initial_output, u.front());
  // Cycles tile the log; about 0.5 Hz over 14 s is 6 whole ones.
  std::size_t samples = 0, whole = 0;
  double cycle_sum = 0.0;
  for (const CycleScore& c : s.cycles) {
    samples += c.samples;
    whole += c.whole;
    cycle_sum += c.rms * c.rms * double(c.samples);
  }
  EXPECT_EQ(samples, u.size());
  EXPECT_LT(relative(std::sqrt(cycle_sum / double(u.size())), s.rms), 1e-9);
  EXPECT_GE(whole, 5u);
  EXPECT_NEAR(s.input.frequency_hz, 0.5, 0.01);
  // Another log's parameters do worse here than a fit of its own would, but beat the line.
  EXPECT_LT(s.rms, s.rms_linear);
}

// --holdout 0.5 on data_1_1: the fit of the first half (--to the split) and the score of
// that fit on the second half (from the split, from its own first output).
TEST(Validate, HoldoutIsTheFitOfTheFirstHalfScoredOnTheSecond) {
  const std::string log = kCatheter + "data_1_1.csv";
  CABLELASH_SKIP_WITHOUT(log);
  IdentifyRequest r = catheter_request(log);
  r.holdout = 0.5;
  const IdentifyReport held = run_identify(r);
  ASSERT_TRUE(held.holdout_rms.has_value());
  const LoggedSeries all = read_identify_log(catheter_request(log));
  const double split = all.t.front() + 0.5 * (all.t.back() - all.t.front());

  IdentifyRequest first = catheter_request(log);
  first.to_s = split;
  const IdentifyReport a = run_identify(first);
  EXPECT_EQ(held.result.params.m, a.result.params.m);
  EXPECT_EQ(held.result.params.c_r, a.result.params.c_r);
  EXPECT_EQ(held.result.params.c_l, a.result.params.c_l);
  IdentifyRequest second = catheter_request(log);
  second.from_s = split;
  const LoggedSeries rest = read_identify_log(second);
  const ValidationScore s = score_params({a.result.params, "mm", "deg"}, rest.t, rest.v, rest.u);
  EXPECT_EQ(*held.holdout_rms, s.rms);
  EXPECT_EQ(held.document["fit"]["holdout"]["rms"], s.rms);
  EXPECT_EQ(held.document["fit"]["holdout"]["samples"], rest.t.size());
  EXPECT_EQ(held.fit_samples + rest.t.size(), all.t.size());
  // And by the play recursion, independently.
  const std::vector<double> y = play_reference(a.result.params, rest.v, rest.u.front());
  double sum = 0;
  for (std::size_t k = 0; k < y.size(); ++k) sum += (y[k] - rest.u[k]) * (y[k] - rest.u[k]);
  EXPECT_LT(relative(s.rms, std::sqrt(sum / double(y.size()))), 1e-9);
}

TEST(Validate, InputCyclesOfASineAreItsFrequencyAndAmplitude) {
  std::vector<double> t, v;
  for (int k = 0; k < 20000; ++k) {
    t.push_back(0.001 * k);
    v.push_back(1.0 + 3.0 * std::sin(2.0 * std::numbers::pi * 0.7 * t.back() - 0.3));
  }
  const InputCycles c = input_cycles(t, v);
  EXPECT_NEAR(c.frequency_hz, 0.7, 1e-3);
  EXPECT_NEAR(c.amplitude, 3.0, 0.01);  // the 1..99 % range of a sine: 3 cos(0.1 pi) ... within 1 %
  EXPECT_NEAR(c.centre, 1.0, 1e-3);
  EXPECT_EQ(c.minima_s.size(), 14u);  // 20 s at 0.7 Hz, the first at 1.14 s
}

TEST(Validate, WindowAndHoldoutProblemsNameTheirField) {
  IdentifyRequest r;
  r.from_s = 5.0;
  r.to_s = 2.0;
  EXPECT_EQ(r.check().value().field, "to_s");
  r.to_s.reset();
  r.holdout = 1.0;
  EXPECT_EQ(r.check().value().field, "holdout");
}

// run_validate on the params file's document in memory scores as on the file, and with
// no output named writes nothing; the usage rules are the command's words.
TEST(RunValidate, ADocumentInMemoryScoresAsItsFileAndWritesNothing) {
  const std::string src = CABLELASH_SOURCE_DIR;
  ValidateRequest q;
  q.logs = {src + "/data/logs/polymer.csv"};
  q.params_file = src + "/data/params/laprotek.json";
  q.output = "";
  const fs::path dir = fs::temp_directory_path() / "cablelash_test_run_validate";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path before = fs::current_path();
  fs::current_path(dir);
  const ValidateReport from_file = run_validate(q);
  q.params_document = nlohmann::json::parse(read_file(q.params_file));
  q.params_file = "(a document)";
  const ValidateReport from_memory = run_validate(q);
  fs::current_path(before);
  EXPECT_TRUE(fs::is_empty(dir));
  ASSERT_EQ(from_memory.logs.size(), 1u);
  EXPECT_EQ(from_memory.logs[0].score.rms, from_file.logs[0].score.rms);
  EXPECT_EQ(from_memory.logs[0].score.cycles.size(), from_file.logs[0].score.cycles.size());
  EXPECT_EQ(from_memory.table_csv.substr(from_memory.table_csv.find("\nlog,")),
            from_file.table_csv.substr(from_file.table_csv.find("\nlog,")));
  EXPECT_EQ(from_memory.document["params_file"], "(a document)");
  q.cross = true;
  try {
    (void)run_validate(q);
    ADD_FAILURE() << "--params with --cross ran";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--params and --cross exclude each other: give one");
  }
}
