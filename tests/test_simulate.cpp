// Simulation: accuracy against a tight-tolerance run, thread independence, the backlash
// that friction and compliance make (and that relaxation shrinks), the sensor model.
#include "cablelash/simulate.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <thread>

#include <gtest/gtest.h>

#include "cablelash/error.hpp"
#include "cablelash/file_io.hpp"
#include "cablelash/identify.hpp"
#include "cablelash/rls.hpp"

namespace cablelash {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

Scenario fast_scenario() {
  Scenario s;
  s.plant.N = 6;
  s.plant.zeta_c = 0.3;
  s.plant.mu = 0.06;
  s.plant.tau_max = 2.0;  // a motor that always overcomes the friction: the test is the cable
  s.command = "sine:amp=12,freq=0.5";
  return s;
}

SimulationLog run(const Scenario& s, double duration, const std::string& spec = "") {
  const MotorCommand c = MotorCommand::from_trajectory(parse_trajectory(spec.empty() ? s.command : spec));
  return simulate(s, c, {duration, 200.0, true});
}

/// Backlash width [deg] measured independently of any identification code: the horizontal
/// distance between the falling and the rising branch of output vs motor angle where the
/// motor crosses zero (mid-stroke), averaged over the crossings after `t_from`.
double mid_stroke_width(const SimulationLog& log, double t_from, double t_to = 1e9) {
  double up_sum = 0.0, down_sum = 0.0;
  int ups = 0, downs = 0;
  for (std::size_t k = 1; k < log.t.size(); ++k) {
    if (log.t[k] < t_from || log.t[k] > t_to) continue;
    const double a = log.motor_true[k - 1], b = log.motor_true[k];
    if ((a < 0.0) == (b < 0.0)) continue;
    const double w = a / (a - b);
    const double out = log.output_true[k - 1] + w * (log.output_true[k] - log.output_true[k - 1]);
    // On the rising branch the output lags below: motor - output = c_r > 0 at motor = 0.
    if (b > a) {
      up_sum += -out;
      ++ups;
    } else {
      down_sum += -out;
      ++downs;
    }
  }
  if (ups == 0 || downs == 0) return std::nan("");
  return (up_sum / ups - down_sum / downs) * kDeg;
}

TEST(Simulate, DefaultToleranceAgreesWithATightRunWithinAHundredthOfADegree) {
  const Scenario s = fast_scenario();
  Scenario tight = s;
  tight.solver.rtol = 1e-9;
  tight.solver.atol = 1e-10;
  const SimulationLog a = run(s, 3.0);
  const SimulationLog b = run(tight, 3.0);
  ASSERT_EQ(a.t.size(), b.t.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < a.t.size(); ++k) {
    worst = std::max(worst, std::abs(a.output_true[k] - b.output_true[k]) * kDeg);
  }
  EXPECT_LT(worst, 0.01);
  EXPECT_GT(b.stats.steps, a.stats.steps);
}

TEST(Simulate, ResultsDoNotDependOnOtherSimulationsRunningBeside) {
  const Scenario s = fast_scenario();
  const SimulationLog alone = run(s, 1.5);
  std::vector<SimulationLog> logs(4);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < logs.size(); ++i) {
    threads.emplace_back([&, i] {
      Scenario other = s;
      if (i % 2 == 1) other.plant.mu = 0.2;  // different work beside it
      logs[i] = run(other, 1.5);
    });
  }
  for (std::thread& t : threads) t.join();
  for (std::size_t i = 0; i < logs.size(); i += 2) {
    EXPECT_EQ(logs[i].output_true, alone.output_true);  // bit for bit
    EXPECT_EQ(logs[i].stats.steps, alone.stats.steps);
  }
}

TEST(Simulate, BacklashWidthGrowsWithFrictionWrapAngleAndPretension) {
  const Scenario base = fast_scenario();
  const double w0 = mid_stroke_width(run(base, 3.0), 0.9);
  ASSERT_TRUE(std::isfinite(w0));
  EXPECT_GT(w0, 1.0);  // a real backlash, degrees wide
  auto width_with = [&](auto change) {
    Scenario s = base;
    change(s.plant);
    return mid_stroke_width(run(s, 3.0), 0.9);
  };
  const double w_mu = width_with([](CablePlantParams& p) { p.mu *= 1.5; });
  const double w_phi = width_with([](CablePlantParams& p) { p.Phi *= 1.5; });
  const double w_t0 = width_with([](CablePlantParams& p) { p.T0 *= 1.5; });
  const double w_mu0 = width_with([](CablePlantParams& p) { p.mu = 0.0; });
  EXPECT_GT(w_mu, 1.2 * w0);
  EXPECT_GT(w_phi, 1.2 * w0);
  EXPECT_GT(w_t0, 1.2 * w0);
  EXPECT_LT(std::abs(w_mu0), 0.1 * w0);  // no friction, no backlash
}

TEST(Simulate, ViscoelasticRelaxationShrinksTheBacklash) {
  Scenario s = fast_scenario();
  s.plant.visco_alpha = 1.0;
  s.plant.visco_tau = 4.0;
  const SimulationLog log = run(s, 12.0);
  const double early = mid_stroke_width(log, 0.9, 4.0);
  const double late = mid_stroke_width(log, 8.0, 12.0);
  EXPECT_LT(late, 0.85 * early) << "early " << early << " late " << late;
}

/// The log as an encoder records it (0.18 deg motor, 0.025 deg output), in degrees.
struct DegreeLog {
  std::vector<double> t, v, u;
};
DegreeLog quantized_log(Scenario s, double duration) {
  s.sensors.motor_resolution_deg = 0.18;
  s.sensors.output_resolution_deg = 0.025;
  const SimulationLog log = run(s, duration);
  DegreeLog d{log.t, log.motor, log.output};
  for (double& x : d.v) x *= kDeg;
  for (double& x : d.u) x *= kDeg;
  return d;
}

TEST(Simulate, IdentifiedBacklashWidthGrowsWithFrictionWrapAngleAndPretension) {
  // Capstan friction: the force that slides a cable grows with mu * Phi * T, so the width
  // that batch identification finds on the quantized log must grow with each of them.
  auto width_with = [&](auto change) {
    Scenario s = fast_scenario();
    change(s.plant);
    const DegreeLog d = quantized_log(s, 3.0);
    return identify_batch(d.t, d.v, d.u).params.width();
  };
  const double w0 = width_with([](CablePlantParams&) {});
  EXPECT_GT(w0, 1.0);
  // Agrees with the mid-stroke width measured without identification on the true angles.
  EXPECT_NEAR(w0, mid_stroke_width(run(fast_scenario(), 3.0), 0.9), 0.25 * w0);
  EXPECT_GT(width_with([](CablePlantParams& p) { p.mu *= 1.5; }), 1.2 * w0);
  EXPECT_GT(width_with([](CablePlantParams& p) { p.Phi *= 1.5; }), 1.2 * w0);
  EXPECT_GT(width_with([](CablePlantParams& p) { p.T0 *= 1.5; }), 1.2 * w0);
}

TEST(Simulate, RlsWithForgettingSeesTheViscoelasticBacklashShrink) {
  Scenario s = fast_scenario();
  s.plant.visco_alpha = 1.0;
  s.plant.visco_tau = 4.0;
  const DegreeLog d = quantized_log(s, 12.0);
  RlsOptions o;
  o.forgetting = 0.995;  // memory ~200 moving samples, about a second at 200 Hz
  const IdentificationResult r = identify_rls(d.t, d.v, d.u, o);
  double early = 0.0, late = 0.0;
  for (const TracePoint& p : r.trace) {
    if (p.t <= 4.0) early = p.c_r - p.c_l;  // last estimate before 4 s
    late = p.c_r - p.c_l;
  }
  EXPECT_GT(early, 1.0);
  EXPECT_LT(late, 0.85 * early) << "early " << early << " late " << late;
}

TEST(Simulate, EncodersQuantizeAndNoiseIsSeeded) {
  Scenario s = fast_scenario();
  s.sensors.motor_resolution_deg = 0.18;
  s.sensors.output_resolution_deg = 0.025;
  const SimulationLog q = run(s, 0.5);
  for (std::size_t k = 0; k < q.t.size(); ++k) {
    const double steps = q.motor[k] * kDeg / 0.18;
    EXPECT_NEAR(steps, std::round(steps), 1e-6);
    EXPECT_LE(std::abs(q.motor[k] - q.motor_true[k]) * kDeg, 0.09 + 1e-9);
    EXPECT_LE(std::abs(q.output[k] - q.output_true[k]) * kDeg, 0.0125 + 1e-9);
  }
  s.sensors = {};
  s.sensors.noise_std_deg = 0.1;
  s.sensors.seed = 42;
  const SimulationLog a = run(s, 0.5), b = run(s, 0.5);
  EXPECT_EQ(a.output, b.output);
  double sum2 = 0.0;
  for (std::size_t k = 0; k < a.t.size(); ++k) sum2 += std::pow((a.output[k] - a.output_true[k]) * kDeg, 2);
  EXPECT_NEAR(std::sqrt(sum2 / static_cast<double>(a.t.size())), 0.1, 0.02);
}

TEST(Simulate, SampledCommandsInterpolateLinearly) {
  const MotorCommand c = MotorCommand::from_samples({0.0, 1.0, 3.0}, {0.0, 1.0, 0.0});
  EXPECT_DOUBLE_EQ(c.value(0.5), 0.5);
  EXPECT_DOUBLE_EQ(c.rate(0.5), 1.0);
  EXPECT_DOUBLE_EQ(c.value(2.0), 0.5);
  EXPECT_DOUBLE_EQ(c.rate(2.0), -0.5);
  EXPECT_DOUBLE_EQ(c.value(5.0), 0.0);
  EXPECT_THROW((void)MotorCommand::from_samples({0.0, 0.0}, {1.0, 2.0}), DataError);
}

TEST(Simulate, RunWritesTheLogAndItsMetadata) {
  const auto dir = std::filesystem::temp_directory_path() / "cablelash_test_simulate";
  std::filesystem::create_directories(dir);
  SimulateRequest r;
  r.scenario = "laprotek";
  r.overrides = {"plant.N=4"};
  r.trajectory = "sine:amp=5,freq=1";
  r.duration_s = 0.2;
  r.rate_hz = 100.0;
  r.truth = true;
  r.output = (dir / "log.csv").string();
  const SimulateReport report = run_simulate(r);
  EXPECT_EQ(report.metadata_path, r.output + ".meta.json");
  const std::string csv = read_file(r.output);
  EXPECT_NE(csv.find("t,command,motor,output,motor_true"), std::string::npos);
  EXPECT_NE(csv.find("# units: t [s] command [deg]"), std::string::npos);
  const auto meta = nlohmann::json::parse(read_file(report.metadata_path));
  EXPECT_EQ(meta["scenario"]["plant"]["N"], 4);
  EXPECT_GT(meta["solver"]["statistics"]["steps"].get<long>(), 0);
  EXPECT_EQ(meta["log"]["samples"], 21);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cablelash
