#include "cablelash/io/load_compensator.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <utility>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/io/compensate.hpp"
#include "cablelash/io/csv_input.hpp"
#include "cablelash/io/json_reader.hpp"
#include "shared_data.hpp"
#include "test_folder.hpp"

using namespace cablelash;

namespace {

PiParams ten_plays() {
  PiParams p;
  for (int i = 0; i < 10; ++i) {
    p.thresholds.push_back(0.3 + 0.4 * i);
    p.weights.push_back(0.05 + 0.02 * i);
  }
  p.offset = -0.7;
  return p;
}

/// The three models' params files, written as identify writes them (model_to_json).
std::vector<std::string> params_files() {
  const auto dir = cablelash::testing::test_folder("params");
  RatePiParams rate;
  rate.pi = ten_plays();
  rate.rate_gain = 0.8;
  rate.rate_scale = 20.0;
  rate.rate_window_s = 0.05;
  std::vector<std::string> paths;
  const ModelFile files[] = {{BacklashParams{0.8, 2.5, -1.5}, "deg", "deg"}, {ten_plays(), "deg", "deg"},
                             {rate, "deg", "deg"}};
  const char* names[] = {"backlash.json", "pi.json", "rate_pi.json"};
  for (int i = 0; i < 3; ++i) {
    const std::string path = (dir / names[i]).string();
    std::ofstream(path) << model_to_json(files[i]).dump(2);
    paths.push_back(path);
  }
  return paths;
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

InverseOptions inverse(InverseKind kind) {
  InverseOptions o;
  o.kind = kind;
  o.zeta = 0.8;
  o.omega = 35.0;
  o.k = 0.6;
  return o;
}

/// compensate's v for `request` against the loaded compensator stepped by a controller
/// loop over the same samples: fixed period `h` (0: each sample's dt, the forward one first;
/// a rate PI's window then counts samples of `model_period_s`).
void expect_compensate_bits(CompensateRequest request, double h, double model_period_s, const std::string& what) {
  const CompensateReport report = compensate_in_memory(request);
  const std::vector<double>& t = report.columns[0].values;
  const std::vector<double>& u = report.columns[1].values;
  CompensatorSettings s;
  s.inverse = request.inverse;
  s.sample_period_s = h;
  s.model_period_s = model_period_s;
  Compensator c = load_compensator(request.params_file, s);
  if (c.model() == CompensatorModel::backlash)
    c.reset(batch_start(u, request.inverse.dead_band));  // compensate's look-ahead at its first sample
  else
    c.reset(u.front());
  ASSERT_EQ(report.inverse.v.size(), u.size());
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double v = h > 0.0 ? c.step(u[k]) : c.step(u[k], k == 0 ? t[1] - t[0] : t[k] - t[k - 1]);
    ASSERT_TRUE(same_bits(v, report.inverse.v[k])) << what << " sample " << k << ": " << v << " vs "
                                                   << report.inverse.v[k];
  }
}

/// Every model (the three files) x every inverse it takes (zhou is the backlash's), at the
/// fixed period 1 / rate and with each sample's dt: compensate's bits. `rate` 0: the
/// samples' own (uneven) times, with dt only (a rate PI at their mean period, compensate's).
void expect_matrix(const std::vector<std::string>& files, double rate, const std::function<void(CompensateRequest&)>& desired,
                   const std::string& what) {
  for (const std::string& file : files)
    for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::zhou, InverseKind::smooth}) {
      if (kind == InverseKind::zhou && file.find("pi") != std::string::npos) continue;
      CompensateRequest r;
      desired(r);
      r.params_file = file;
      r.inverse = inverse(kind);
      r.output = "";
      const std::string w = what + " " + file + " " + to_string(kind);
      if (rate > 0.0) {
        // A series sampled at k / rate: compensate's rate PI is at 1 / rate exactly.
        expect_compensate_bits(r, 1.0 / rate, 0.0, w + " fixed period");
        expect_compensate_bits(r, 0.0, 1.0 / rate, w + " per-step dt");
      } else {
        const std::vector<double>& t = *r.desired_t;
        expect_compensate_bits(r, 0.0, (t.back() - t.front()) / static_cast<double>(t.size() - 1), w + " per-step dt");
      }
    }
}

}  // namespace

TEST(LoadCompensator, StepsEqualCompensateBitForBitOnTheReadmesTrajectories) {
  const std::vector<std::string> files = params_files();
  for (const double rate : {100.0, 1000.0})
    for (const char* spec : {"sine:amp=10,freq=0.1", "sine:amp=20,freq=0.1,offset=60",
                             "sine:amp=45,freq=0.05+trapezoid:amp=135,start=4,end=9,ramp=2"})
      // 8.04 s: the mean of the rounded differences of k / rate, t_{n-1} / (n - 1), is not
      // 1 / rate at either rate (the rate PI's period must still be 1 / rate).
      for (const double duration : {12.0, 8.04}) {
        if (duration == 8.04) {
          const SampledTrajectory s = sample_trajectory(parse_trajectory(spec), rate, duration);
          ASSERT_NE(s.t.back() / static_cast<double>(s.t.size() - 1), 1.0 / rate);
        }
        expect_matrix(files, rate, [&](CompensateRequest& r) {
          r.trajectory = spec;
          r.rate_hz = rate;
          r.duration_s = duration;
        }, std::string(spec) + " " + std::to_string(rate) + " Hz " + std::to_string(duration) + " s");
      }
}

TEST(LoadCompensator, StepsEqualCompensateBitForBitOnTheMeasuredLogsAngle) {
  const std::string log = cablelash::testing::shared_file("data/tendon-catheter/data_1_1.csv");
  CABLELASH_SKIP_WITHOUT(log);
  const CsvTable table = CsvInput(log).read({ColumnSelector::parse("Time"), ColumnSelector::parse("Angle x")});
  const std::vector<std::string> files = params_files();
  // The measured angle as the desired output at the log's own (uneven) times.
  expect_matrix(files, 0.0, [&](CompensateRequest& r) {
    r.desired_t = table.columns[0];
    r.desired_u = table.columns[1];
  }, "data_1_1.csv Angle x at its own times");
  // The same samples as a controller at 100 Hz and 1 kHz gets them: at t_k = k / rate,
  // the log's first n, n the longest for which t_{n-1} / (n - 1) is not 1 / rate (34060
  // at 100 Hz, 34045 at 1 kHz of its 34061: the rate PI's period must be 1 / rate).
  for (const auto& [rate, n] : {std::pair{100.0, std::size_t{34060}}, std::pair{1000.0, std::size_t{34045}}}) {
    ASSERT_GE(table.columns[1].size(), n);
    std::vector<double> t(n);
    for (std::size_t k = 0; k < n; ++k) t[k] = static_cast<double>(k) / rate;
    ASSERT_NE(t.back() / static_cast<double>(n - 1), 1.0 / rate);
    const std::vector<double> u(table.columns[1].begin(), table.columns[1].begin() + static_cast<std::ptrdiff_t>(n));
    expect_matrix(files, rate, [&](CompensateRequest& r) {
      r.desired_t = t;
      r.desired_u = u;
    }, "data_1_1.csv Angle x at " + std::to_string(rate) + " Hz");
  }
}

TEST(LoadCompensator, RefusesWhatCompensateRefusesWithItsMessages) {
  const std::vector<std::string> files = params_files();
  auto message = [](auto run) {
    try {
      run();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CompensateRequest r;
  r.trajectory = "sine:amp=10,freq=0.1";
  r.rate_hz = 100.0;
  r.duration_s = 1.0;
  r.output = "";
  CompensatorSettings s;
  s.sample_period_s = 0.01;
  // --rate-from with a backlash and with a classical PI.
  for (const std::string& file : {files[0], files[1]}) {
    r.params_file = file;
    r.rate_from = s.rate_from = "command";
    const std::string want = message([&] { (void)compensate_in_memory(r); });
    EXPECT_NE(want.find("only a rate-dependent PI's inverse has a rate to take"), std::string::npos) << want;
    EXPECT_EQ(message([&] { (void)load_compensator(file, s); }), want);
  }
  r.rate_from = s.rate_from = "";
  // A bad omega, zhou with a PI.
  r.params_file = files[0];
  r.inverse.omega = s.inverse.omega = -2.0;
  EXPECT_EQ(message([&] { (void)load_compensator(files[0], s); }), message([&] { (void)compensate_in_memory(r); }));
  r.inverse = s.inverse = inverse(InverseKind::zhou);
  r.params_file = files[1];
  EXPECT_EQ(message([&] { (void)load_compensator(files[1], s); }), message([&] { (void)compensate_in_memory(r); }));
  // A file that is not there: the reader's message (exit 66).
  try {
    (void)load_compensator(files[0] + ".missing", s);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::no_input);
    EXPECT_NE(std::string(e.what()).find(".missing"), std::string::npos) << e.what();
  }
}

TEST(LoadCompensator, SettingsFromJsonNameTheKey) {
  const CompensatorSettings s = compensator_settings_from_json(
      parse_json_strict(R"({"inverse": "zhou", "k": 2, "dead_band": 0.1, "rate_hz": 500, "rate_from": "command"})",
                        "o"),
      "o");
  EXPECT_EQ(s.inverse.kind, InverseKind::zhou);
  EXPECT_EQ(s.inverse.k, 2.0);
  EXPECT_EQ(s.inverse.dead_band, 0.1);
  EXPECT_EQ(s.sample_period_s, 1.0 / 500.0);
  EXPECT_EQ(s.rate_from, "command");
  auto message = [](const char* text) {
    try {
      (void)compensator_settings_from_json(parse_json_strict(text, "o"), "o");
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"omga": 1})"),
            "o: omga: unknown key (expected inverse, zeta, omega, k, dead_band, rate_hz, sample_period_s, "
            "model_period_s, rate_from)");
  EXPECT_EQ(message(R"({"zeta": "1"})"), "o: zeta: must be a number, got \"1\"");
  EXPECT_EQ(message(R"({"rate_hz": 100, "sample_period_s": 0.01})"),
            "o: rate_hz: give rate_hz or sample_period_s, not both");
  EXPECT_NE(message(R"({"rate_hz": -5})").find("rate_hz"), std::string::npos);
  EXPECT_NE(message(R"({"inverse": "fast"})").find("must be none, exact, zhou or smooth"), std::string::npos);
  EXPECT_EQ(message("[1]"), "o: must be a JSON object, got [1]");
}
