// Simulation: accuracy against a tight-tolerance run, thread independence, the backlash
// that friction and compliance make (and that relaxation shrinks), the sensor model.
#include "cablelash/plant/cable_backlash.hpp"
#include "cablelash/plant/simulate.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/identify/identify.hpp"
#include "cablelash/identify/rls.hpp"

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

/// The bundled laprotek scenario under its own motor command (10 deg, 0.1 Hz sine) with its
/// encoders (0.18 deg motor, 0.025 deg output), truth recorded; `overrides` as on the CLI.
SimulationLog laprotek_log(const std::string& scenario, double duration, std::vector<std::string> overrides = {}) {
  const Scenario s = load_scenario(scenario, overrides);
  const MotorCommand c = MotorCommand::from_trajectory(parse_trajectory(s.command));
  return simulate(s, c, {duration, s.log_rate_hz, true});
}

IdentificationResult identify_degrees(const SimulationLog& log) {
  std::vector<double> v = log.motor, u = log.output;
  for (double& x : v) x *= kDeg;
  for (double& x : u) x *= kDeg;
  return identify_batch(log.t, v, u);
}

TEST(Simulate, IdentifyingALaprotekLogGivesACleanBacklash) {
  const SimulationLog log = laprotek_log("laprotek", 20.0);
  const IdentificationResult r = identify_degrees(log);
  // r_m = r_o, and while the cable slides its stretch is constant: the output follows 1:1.
  EXPECT_NEAR(r.params.m, 1.0, 0.01);
  EXPECT_GT(r.params.width(), 1.0);  // a real backlash, degrees wide
  // The plant is mirror-symmetric (two equal cables, no load): c_r = -c_l within half a
  // motor quantum.
  EXPECT_LT(std::abs(r.params.c_r + r.params.c_l), 0.09);
  // The width agrees with the one read off the true angles without identification code
  // (within a motor encoder quantum).
  EXPECT_NEAR(r.params.width(), mid_stroke_width(log, 5.0), 0.18);
  // B with these parameters over the whole input reproduces the output down to the encoders:
  // the quantization floor is sqrt((0.18^2 + 0.025^2) / 12) = 0.052 deg (B sees the
  // quantized motor angle), so twice that (4 output quanta) bounds it; a line cannot
  // follow the hysteresis loop, whose half-width is c ~ 2 deg.
  const double floor = std::sqrt((0.18 * 0.18 + 0.025 * 0.025) / 12.0);
  EXPECT_LT(r.fit.rms_simulation, 2.0 * floor);
  EXPECT_GT(r.fit.rms_linear, 10.0 * r.fit.rms_simulation);
  EXPECT_GT(r.fit.rms_linear, 0.25 * r.params.width());
}

TEST(Simulate, RlsOnAPolymerLogSeesTheBacklashShrinkWithThePretension) {
  // The bundled polymer scenario up to the pulse (80 s, four 20 s cycles). The pretension
  // relaxes as the standard linear solid's closed form T(t) = T0/(1+a) + (T0 - T0/(1+a))
  // exp(-t/tau); the capstan friction, hence the backlash width (friction over a stiffness
  // that does not relax), scales with it.
  const Scenario s = load_scenario("polymer");
  const MotorCommand c = MotorCommand::from_trajectory(parse_trajectory(s.command));
  const SimulationLog log = simulate(s, c, {80.0, 200.0, false});
  std::vector<double> v = log.motor, u = log.output;
  for (double& x : v) x *= kDeg;
  for (double& x : u) x *= kDeg;
  RlsOptions o;
  o.forgetting = 0.999;  // memory ~1000 moving samples: 5-8 s of each 20 s cycle at 200 Hz
  const IdentificationResult r = identify_rls(log.t, v, u, o);
  double early = 0.0, late = 0.0;
  for (const TracePoint& p : r.trace) {
    if (p.t <= 20.0) early = p.c_r - p.c_l;  // end of the first cycle
    late = p.c_r - p.c_l;                     // end of the fourth
  }
  const double a = s.plant.visco_alpha, tau = s.plant.visco_tau, t0 = s.plant.T0;
  auto pretension = [&](double t) { return t0 / (1.0 + a) + (t0 - t0 / (1.0 + a)) * std::exp(-t / tau); };
  EXPECT_GT(early, 10.0);  // the polymer backlash is tens of degrees wide
  EXPECT_LT(late, 0.85 * early) << "early " << early << " late " << late;
  EXPECT_NEAR(late / early, pretension(80.0) / pretension(20.0), 0.08) << "early " << early << " late " << late;
}

/// Output drift [deg] of laprotek (N = 10) after a 10 deg move over 1 s, the motor then held.
struct HoldRun {
  double gap = 0.0;        //!< [deg] motor - output when the command stops (t = 1 s)
  double drift = 0.0;      //!< [deg] |output(6 s) - output(1 s)|
  double late_drift = 0.0; //!< [deg] |output(6 s) - output(2 s)|, after the motor settled
  double final_gap = 0.0;  //!< [deg] motor - output at 6 s
};
HoldRun hold_after_move(const std::vector<std::string>& overrides) {
  std::vector<std::string> o = overrides;
  o.emplace_back("plant.N=10");
  const Scenario s = load_scenario(CABLELASH_SOURCE_DIR "/data/scenarios/laprotek-lugre.json", o);
  const MotorCommand c = MotorCommand::from_trajectory(parse_trajectory("trapezoid:amp=10,start=0,end=100,ramp=1"));
  const SimulationLog log = simulate(s, c, {6.0, 10.0, true});
  auto at = [&](const std::vector<double>& x, double t) { return x[static_cast<std::size_t>(std::lround(t * 10.0))] * kDeg; };
  HoldRun h;
  h.gap = at(log.motor_true, 1.0) - at(log.output_true, 1.0);
  h.drift = std::abs(at(log.output_true, 6.0) - at(log.output_true, 1.0));
  h.late_drift = std::abs(at(log.output_true, 6.0) - at(log.output_true, 2.0));
  h.final_gap = at(log.motor_true, 6.0) - at(log.output_true, 6.0);
  return h;
}

TEST(Simulate, LuGreSticksWithoutCreeping) {
  // Smoothed Coulomb with v_s = 1e-3 m/s, about the cable speed (10 deg/s * 10 mm = 1.7e-3
  // m/s): below v_s the law is viscous, and the equilibrium of viscous friction is the
  // frictionless one (output = motor, r_m = r_o, no load), so the output creeps across the
  // whole gap. LuGre has no steady sliding below mu N (z' = v - a(v) z / z0 = 0 needs
  // |z| = z0 |v| / a(v) > z0): once the cable has come to rest it stays.
  const HoldRun coulomb = hold_after_move({"plant.friction=smooth_coulomb", "plant.v_s=1e-3"});
  const HoldRun lugre = hold_after_move({});
  EXPECT_GT(coulomb.gap, 1.0);
  EXPECT_GT(coulomb.drift, 0.8 * coulomb.gap);
  EXPECT_LT(std::abs(coulomb.final_gap), 0.1 * coulomb.gap);
  EXPECT_GT(lugre.gap, 1.0);
  EXPECT_LT(lugre.drift, 0.1 * coulomb.drift);       // only the deceleration settling
  EXPECT_GT(lugre.final_gap, 0.8 * lugre.gap);       // the backlash gap is held
  EXPECT_LT(lugre.late_drift, 1e-3);                 // 1/25 of an output encoder quantum
}

TEST(Simulate, LaprotekLuGreScenarioHasTheSmoothCoulombBacklash) {
  const std::string file = CABLELASH_SOURCE_DIR "/data/scenarios/laprotek-lugre.json";
  const Scenario lugre = load_scenario(file);
  ASSERT_EQ(lugre.plant.friction, FrictionLaw::lugre);
  const IdentificationResult l = identify_degrees(laprotek_log(file, 20.0));
  const IdentificationResult c = identify_degrees(laprotek_log("laprotek", 20.0));
  // The bristles add presliding: at most their travel from -z0 to +z0 seen at the motor
  // pulley, 2 z0 / r_m, to each offset.
  const double presliding = 2.0 * lugre.plant.lugre_z0 / lugre.plant.r_m * kDeg;
  EXPECT_NEAR(l.params.m, 1.0, 0.01);
  EXPECT_NEAR(l.params.c_r, c.params.c_r, presliding);
  EXPECT_NEAR(l.params.c_l, c.params.c_l, presliding);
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

TEST(Simulate, InMemoryIsTheWrittenLogAndWritesNothing) {
  // The Python module's path: the same columns as the file run_simulate writes (its text
  // parsed back here), the metadata document the same but for the log's path and wall time.
  const auto dir = std::filesystem::temp_directory_path() / "cablelash_test_simulate_in_memory";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  SimulateRequest r;
  r.scenario = "laprotek";
  r.overrides = {"plant.N=4"};
  r.trajectory = "sine:amp=5,freq=1";
  r.duration_s = 0.2;
  r.rate_hz = 100.0;
  r.output = "";
  const SimulateReport mem = simulate_in_memory(r);
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  EXPECT_EQ(mem.metadata_path, "");
  r.output = (dir / "log.csv").string();
  const SimulateReport written = run_simulate(r);
  std::istringstream csv(read_file(r.output));
  std::string line;
  std::vector<std::vector<double>> rows;
  while (std::getline(csv, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 't') continue;
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  ASSERT_EQ(mem.columns.size(), 4u);
  ASSERT_EQ(rows.size(), mem.columns[0].values.size());
  for (std::size_t c = 0; c < mem.columns.size(); ++c)
    for (std::size_t k = 0; k < rows.size(); ++k) ASSERT_EQ(mem.columns[c].values[k], rows[k][c]) << c << " " << k;
  nlohmann::json a = mem.metadata, b = written.metadata;
  for (nlohmann::json* d : {&a, &b}) {
    d->erase("wall_time_s");
    (*d)["log"].erase("path");
  }
  EXPECT_EQ(a, b);
  std::filesystem::remove_all(dir);
}

// The closed form that --plant cable is checked against (cable_backlash.hpp) against the
// backlash identified on the simulated plant's log (CVODE, N = 6, the true angles): the
// slope r_m / r_o and the width 2 T0 L tanh(μΦ/2) / (EA r_m) as friction, pretension and
// the pulley ratio change.
TEST(Simulate, CableBacklashClosedFormMatchesTheIdentifiedBacklash) {
  auto compare = [&](auto change, const char* what) {
    Scenario s = fast_scenario();
    change(s.plant);
    const SimulationLog log = run(s, 3.0);
    std::vector<double> v = log.motor, u = log.output;
    for (double& x : v) x *= kDeg;
    for (double& x : u) x *= kDeg;
    const BacklashParams identified = identify_batch(log.t, v, u).params;
    const BacklashParams closed = cable_backlash_deg(s.plant);
    EXPECT_NEAR(closed.m, identified.m, 0.01 * identified.m) << what;
    EXPECT_NEAR(closed.width(), identified.width(), 0.03 * identified.width()) << what;
    EXPECT_NEAR(closed.c_r + closed.c_l, identified.c_r + identified.c_l, 0.05 * identified.width()) << what;
  };
  compare([](CablePlantParams&) {}, "fast scenario");
  compare([](CablePlantParams& p) { p.mu *= 2.0; }, "mu x 2");
  compare([](CablePlantParams& p) { p.T0 *= 1.5; }, "T0 x 1.5");
  compare([](CablePlantParams& p) { p.r_o *= 1.25; }, "r_o x 1.25");
}

}  // namespace
}  // namespace cablelash
