// `cablelash export`'s C, compiled by the system's C compiler, against `compensate` on the
// same desired samples: the double build bit for bit (README trajectories at 100 Hz and
// 1 kHz, a measured log's angle), refusals as compensate's, both files or none.
#include "cablelash/io/export_c.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/compensate.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "export_c_driver.hpp"
#include "shared_data.hpp"
#include "test_folder.hpp"

namespace fs = std::filesystem;
using namespace cablelash;
using cablelash::testing::first_motion;
using cablelash::testing::run_generated;

namespace {

const std::string kLaprotek = std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json";
// README's trajectories: the sine of the quick start, the polymer run's sine + trapezoid
// (holds: the dead band and the held offset matter).
const char* kSine = "sine:amp=10,freq=0.1";
const char* kPolymer = "sine:amp=45,freq=0.05+trapezoid:amp=135,start=80,end=190,ramp=5";

ModelFile laprotek() { return read_model_file(kLaprotek, PiVariants::rate); }

/// Ten plays, no linear term (the inverse has a first play: jumps the smooth inverse ramps).
ModelFile ten_play_pi(double linear_gain) {
  PiParams p;
  for (int i = 0; i < 10; ++i) {
    p.thresholds.push_back(0.35 * i + (linear_gain > 0 ? 0.0 : 0.2));
    p.weights.push_back(0.3 / (1.0 + 0.5 * i));
  }
  p.weights[3] = 0.0;  // a play of no weight: not an operator of the inverse
  p.linear_gain = linear_gain;
  p.offset = 0.7;
  return ModelFile{p, "deg", "deg"};
}

struct Series {
  std::vector<double> t, u_d, v;
};

/// compensate on the trajectory (or the samples) with the model `file`.
Series compensate_run(const ModelFile& file, const InverseOptions& o, const std::string& trajectory, double rate_hz,
                   double duration_s, const std::vector<double>* samples = nullptr, const std::string& rate_from = "") {
  CompensateRequest r;
  r.rate_from = rate_from;
  r.params_file = "params.json";
  r.params_model = file;
  r.inverse = o;
  r.output = "";
  if (samples) {
    std::vector<double> t(samples->size());
    for (std::size_t k = 0; k < t.size(); ++k) t[k] = static_cast<double>(k) / rate_hz;  // sample_trajectory's t
    r.desired_t = t;
    r.desired_u = *samples;
  } else {
    r.trajectory = trajectory;
    r.rate_hz = rate_hz;
    r.duration_s = duration_s;
  }
  const CompensateReport report = compensate_in_memory(r);
  return Series{report.columns[0].values, report.columns[1].values, report.inverse.v};
}

GeneratedC generate(const ModelFile& file, const InverseOptions& o, double rate_hz,
                    ExportPrecision precision = ExportPrecision::float64, const std::string& rate_from = "") {
  ExportRequest e;
  e.rate_from = rate_from;
  e.params_file = "params.json";
  e.params_model = file;
  e.inverse = o;
  e.rate_hz = rate_hz;
  e.precision = precision;
  e.prefix = "gen";
  e.output = "gen.c";
  return generate_c(file, e);
}

/// Samples from `from` on where the two differ in any bit; the first named.
void expect_bits_equal(const std::vector<double>& got, const std::vector<double>& want, std::size_t from,
                       const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  std::size_t differ = 0, first = 0;
  for (std::size_t k = from; k < want.size(); ++k)
    if (std::bit_cast<std::uint64_t>(got[k]) != std::bit_cast<std::uint64_t>(want[k]) && differ++ == 0) first = k;
  EXPECT_EQ(differ, 0u) << what << ": " << differ << " of " << want.size() << " samples differ, the first at " << first
                        << ": " << (differ ? got[first] : 0.0) << " against compensate's " << (differ ? want[first] : 0.0);
}

InverseOptions options(InverseKind kind, double zeta = 1.0, double omega = 50.0, double dead_band = 0.0) {
  InverseOptions o;
  o.kind = kind;
  o.zeta = zeta;
  o.omega = omega;
  o.dead_band = dead_band;
  return o;
}

}  // namespace

// The done-when case: backlash smooth, none and exact at 100 Hz and 1 kHz, several filters
// (under-, critically and over-damped) and a dead band.
TEST(ExportC, BacklashDoubleIsCompensateBitForBit) {
  const ModelFile file = laprotek();
  struct Case {
    const char* trajectory;
    double duration_s;
    InverseOptions o;
  };
  const std::vector<Case> cases{
      {kSine, 30.0, options(InverseKind::smooth, 1.0, 50.0)},
      {kSine, 30.0, options(InverseKind::smooth, 0.4, 120.0)},
      {kPolymer, 250.0, options(InverseKind::smooth, 2.5, 20.0, 0.01)},
      {kPolymer, 250.0, options(InverseKind::exact, 1.0, 50.0, 0.01)},
      {kSine, 30.0, options(InverseKind::exact)},
      {kSine, 30.0, options(InverseKind::none)},
  };
  for (double rate : {100.0, 1000.0})
    for (const Case& c : cases) {
      const std::string what = std::string(c.trajectory) + " at " + std::to_string(rate) + " Hz, inverse " +
                               to_string(c.o.kind) + " zeta " + std::to_string(c.o.zeta);
      const Series ref = compensate_run(file, c.o, c.trajectory, rate, c.duration_s);
      const int side = first_motion(ref.u_d, c.o.dead_band);
      const std::vector<double> v = run_generated(generate(file, c.o, rate), ref.u_d, side, "bl");
      expect_bits_equal(v, ref.v, 0, what);
    }
}

// zhou divides the difference by the step: at 1024 Hz every step t_k - t_{k-1} is the
// period exactly, and from sample 1 on the C is compensate's bits. Sample 0: compensate's
// rate there is the forward difference (one sample ahead, which a controller has not got);
// the C starts at rest against u_d0, the weight 1/2 written out here.
TEST(ExportC, ZhouFromTheSecondSampleAtAnExactPeriod) {
  const ModelFile file = laprotek();
  const BacklashParams& b = *file.backlash();
  InverseOptions o = options(InverseKind::zhou);
  o.k = 0.8;
  const double rate = 1024.0;
  const Series ref = compensate_run(file, o, kSine, rate, 30.0);
  for (std::size_t k = 1; k < ref.t.size(); ++k) ASSERT_EQ(ref.t[k] - ref.t[k - 1], 1.0 / rate) << k;
  const std::vector<double> v = run_generated(generate(file, o, rate), ref.u_d, 0, "zhou", true);
  expect_bits_equal(v, ref.v, 1, "zhou at 1024 Hz");
  ASSERT_FALSE(v.empty());
  EXPECT_EQ(v[0], ref.u_d[0] / b.m + (0.5 * b.c_r + (1.0 - 0.5) * b.c_l));
  // At 1 kHz the steps k/1000 - (k-1)/1000 differ from 1/1000 by up to 2 ulp(t_k): the
  // rate by that relative part, chi_r by at most k/2 times the rate's change (tanh' <= 1),
  // the command by (c_r - c_l) times that, plus the sum's rounding.
  const Series ref1k = compensate_run(file, o, kSine, 1000.0, 30.0);
  const std::vector<double> v1k = run_generated(generate(file, o, 1000.0), ref1k.u_d, 0, "zhou1k", true);
  ASSERT_EQ(v1k.size(), ref1k.v.size());
  std::size_t exact = 0;
  for (std::size_t k = 1; k < v1k.size(); ++k) {
    const double rate_k = (ref1k.u_d[k] - ref1k.u_d[k - 1]) * 1000.0;
    const double dh = 2.0 * (std::nextafter(ref1k.t[k], 1e300) - ref1k.t[k]);
    const double tol = (b.c_r - b.c_l) * 0.5 * o.k * std::abs(rate_k) * dh * 1000.0 + 4e-16 * std::abs(ref1k.v[k]);
    EXPECT_LE(std::abs(v1k[k] - ref1k.v[k]), tol) << k;
    if (ref1k.t[k] - ref1k.t[k - 1] == 1.0 / 1000.0) {  // where the step is the period: the same bits
      ++exact;
      EXPECT_EQ(v1k[k], ref1k.v[k]) << k;
    }
  }
  EXPECT_GT(exact, 0u);  // few: k/1000 - (k-1)/1000 is rarely 1/1000 itself (8 of 30000)
}

// The done-when case for the PI: exact (ten plays, one of weight 0), with and without a
// linear term, and none and smooth, at 100 Hz and 1 kHz.
TEST(ExportC, PiDoubleIsCompensateBitForBit) {
  for (double g : {0.0, 0.15})
    for (double rate : {100.0, 1000.0})
      for (InverseKind kind : {InverseKind::exact, InverseKind::smooth, InverseKind::none})
        for (const char* trajectory : {kSine, kPolymer}) {
          const ModelFile file = ten_play_pi(g);
          const InverseOptions o = options(kind, 0.9, 40.0);
          const Series ref = compensate_run(file, o, trajectory, rate, trajectory == kSine ? 30.0 : 250.0);
          const std::vector<double> v = run_generated(generate(file, o, rate), ref.u_d, 0, "pi");
          expect_bits_equal(v, ref.v, 0,
                            std::string(trajectory) + " g " + std::to_string(g) + " at " + std::to_string(rate) +
                                " Hz, inverse " + to_string(kind));
        }
}

// The rate-dependent PI: compensate builds its model at the desired samples' mean period
// (t_n - t_0) / n, which is the period 1/rate exactly where 1/rate is a power of two (1024
// and 128 Hz here): there bit for bit, both rate sources, exact, smooth and none. At 1 kHz
// the mean period differs from 1/1000 in its last bit (the rate window's W dt with it).
TEST(ExportC, RatePiDoubleIsCompensateBitForBit) {
  for (double g : {0.0, 0.15}) {
    RatePiParams rp;
    rp.pi = *ten_play_pi(g).pi();
    rp.rate_gain = 0.8;
    rp.rate_scale = 5.0;
    rp.rate_window_s = 0.05;
    const ModelFile file{rp, "deg", "deg"};
    // 1 kHz: compensate builds the rate PI at 1 / rate for its trajectory's times k / rate,
    // also where their mean difference is not 1 / 1000 (the sine's 8.04 s).
    for (double rate : {128.0, 1024.0, 1000.0})
      for (const char* from : {"desired", "command"})
        for (InverseKind kind : {InverseKind::exact, InverseKind::smooth, InverseKind::none})
          for (const char* trajectory : {kSine, kPolymer}) {
            const InverseOptions o = options(kind, 0.9, 40.0);
            const double duration = trajectory == kSine ? (rate == 1000.0 ? 8.04 : 30.0) : 120.0;
            const Series ref = compensate_run(file, o, trajectory, rate, duration, nullptr, from);
            const std::vector<double> v =
                run_generated(generate(file, o, rate, ExportPrecision::float64, from), ref.u_d, 0, "ratepi");
            expect_bits_equal(v, ref.v, 0,
                              std::string(trajectory) + " g " + std::to_string(g) + " at " + std::to_string(rate) +
                                  " Hz, rate from " + from + ", inverse " + to_string(kind));
          }
  }
}

// A measured log's angle as the desired output (the catheter's Angle x, at its ~500 Hz).
TEST(ExportC, MeasuredLogAngleBitForBit) {
  const std::string log = cablelash::testing::shared_file("data/tendon-catheter/data_1_1.csv");
  CABLELASH_SKIP_WITHOUT(log);
  const CsvTable table = read_csv(log, {ColumnSelector::by_name("Angle x")});
  const std::vector<double>& angle = table.columns[0];
  ASSERT_GT(angle.size(), 1000u);
  const double rate = 500.0;
  for (InverseKind kind : {InverseKind::smooth, InverseKind::exact}) {
    const InverseOptions o = options(kind, 1.0, 30.0, 0.002);
    const ModelFile file = laprotek();
    const Series ref = compensate_run(file, o, "", rate, 0.0, &angle);
    const std::vector<double> v = run_generated(generate(file, o, rate), ref.u_d, first_motion(angle, 0.002), "log");
    expect_bits_equal(v, ref.v, 0, "measured angle, backlash " + to_string(kind));
    const ModelFile pi = ten_play_pi(0.0);
    const Series ref_pi = compensate_run(pi, o, "", rate, 0.0, &angle);
    expect_bits_equal(run_generated(generate(pi, o, rate), ref_pi.u_d, 0, "logpi"), ref_pi.v, 0,
                      "measured angle, PI " + to_string(kind));
  }
}

// What cannot be generated is refused naming the field; zhou on a PI with compensate's
// own message; the filter's pole against the rate as compensate's bound words it.
TEST(ExportC, RefusesWhatItCannotGenerate) {
  const InverseOptions zhou = options(InverseKind::zhou);
  try {
    (void)generate(ten_play_pi(0.0), zhou, 1000.0);
    FAIL() << "zhou on a PI";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.problem().field, "inverse");
    EXPECT_NE(std::string(e.what()).find("is a backlash inverse; a PI model takes none, exact or smooth"),
              std::string::npos);
  }
  try {
    (void)generate(ten_play_pi(0.0), options(InverseKind::exact), 1000.0, ExportPrecision::float32);
    FAIL() << "a float PI";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.problem().field, "precision");
  }
  RatePiParams rate_pi;
  rate_pi.pi = *ten_play_pi(0.0).pi();
  rate_pi.rate_window_s = 100.0;
  try {
    (void)generate(ModelFile{rate_pi, "deg", "deg"}, options(InverseKind::exact), 1000.0);
    FAIL() << "a window of 10^5 samples";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.problem().field, "rate_window_s");
  }
  try {  // compensate's refusal of a rate source for a model without a rate
    (void)generate(laprotek(), options(InverseKind::exact), 1000.0, ExportPrecision::float64, "command");
    FAIL() << "rate_from on a backlash";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.problem().field, "rate_from");
    EXPECT_NE(std::string(e.what()).find("only a rate-dependent PI's inverse has a rate to take; the params are a "
                                         "backlash (no rate): leave it out"),
              std::string::npos);
  }
  const InverseOptions fast = options(InverseKind::smooth, 1.0, 1e6);
  std::string compensate_message;
  try {
    (void)compensate_run(laprotek(), fast, kSine, 100.0, 1.0);
  } catch (const FieldError& e) {
    compensate_message = e.what();
  }
  ASSERT_FALSE(compensate_message.empty());
  try {
    (void)generate(laprotek(), fast, 100.0);
    FAIL() << "a pole beyond 100 x Nyquist";
  } catch (const FieldError& e) {
    EXPECT_EQ(e.what(), compensate_message);
  }
  ExportRequest bad;
  bad.params_file = "p.json";
  bad.output = "gen.h";
  EXPECT_EQ(bad.check().value().field, "output");
  bad.output = "-";
  EXPECT_EQ(bad.check().value().field, "output");
  bad.output = "x.c";
  bad.prefix = "9lives";
  EXPECT_EQ(bad.check().value().field, "prefix");
}

// The files: both written (the source includes the header by name), the provenance in a
// comment and in PREFIX_provenance; a failing second file leaves the first as it was.
TEST(ExportC, WritesBothFilesOrNone) {
  const fs::path dir = cablelash::testing::test_folder("files");
  ExportRequest e;
  e.params_file = kLaprotek;
  e.inverse = options(InverseKind::smooth);
  e.rate_hz = 1000.0;
  e.output = (dir / "comp.c").string();
  const GeneratedC g = run_export(e);
  std::ifstream c(dir / "comp.c"), h(dir / "comp.h");
  const std::string source((std::istreambuf_iterator<char>(c)), std::istreambuf_iterator<char>());
  const std::string header((std::istreambuf_iterator<char>(h)), std::istreambuf_iterator<char>());
  EXPECT_EQ(source, g.source);
  EXPECT_EQ(header, g.header);
  EXPECT_NE(source.find("#include \"comp.h\""), std::string::npos);
  EXPECT_NE(source.find("const char *const compensator_provenance = \"cablelash "), std::string::npos);
  EXPECT_NE(g.provenance.find("params hash "), std::string::npos);
  EXPECT_NE(header.find(g.provenance.substr(0, 40)), std::string::npos);
  EXPECT_EQ(source.find("malloc"), std::string::npos);
  // The header's place is a folder: nothing is written, the old source survives.
  std::ofstream(dir / "old.c") << "old\n";
  fs::create_directories(dir / "old.h");
  e.output = (dir / "old.c").string();
  EXPECT_THROW((void)run_export(e), Error);
  std::ifstream old(dir / "old.c");
  std::string line;
  std::getline(old, line);
  EXPECT_EQ(line, "old");
}

// The provenance quotes what the user named (the params path): a path with a comment's end,
// quotes, a backslash, a newline, "??=" and "PREFIX" still gives C that compiles and computes
// the same command, and the provenance string keeps the path as given.
TEST(ExportC, ProvenanceOfAnyPathIsValidC) {
  const std::string odd = "odd PREFIX */ \"q\" \\ \n ?\?= ?\?/\xc3\xa9.json ?\?/";
  ExportRequest e;
  e.params_file = odd;
  e.inverse = options(InverseKind::exact);
  e.rate_hz = 100.0;
  e.prefix = "gen";
  e.output = "gen.c";
  const ModelFile file = laprotek();
  const GeneratedC g = generate_c(file, e);
  EXPECT_NE(g.provenance.find(odd), std::string::npos);
  const Series ref = compensate_run(file, e.inverse, kSine, 100.0, 5.0);
  expect_bits_equal(run_generated(g, ref.u_d, first_motion(ref.u_d, 0.0), "odd"), ref.v, 0, "odd path");
}
