#include "cablelash/identify/pi_fit.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "shared_data.hpp"

#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/identify/model_choice.hpp"
#include "cablelash/identify/nnls.hpp"
#include "cablelash/io/csv_reader.hpp"

using namespace cablelash;

namespace {

// A swept input: sines of falling amplitude, so that every play reverses many times.
std::vector<double> swept_input(std::size_t n) {
  std::vector<double> v(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = 0.01 * static_cast<double>(k);
    v[k] = (4.0 - 3.0 * t / (0.01 * static_cast<double>(n))) * std::sin(0.7 * t) + 0.5 * std::sin(2.3 * t);
  }
  return v;
}

}  // namespace

// The reference: every subset of free coordinates solved unconstrained; the best one that
// stays in the orthant is the NNLS solution (the problem is convex, so it is unique).
TEST(Nnls, IsTheBestFeasibleSubsetSolution) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const int p = 5;
    Eigen::MatrixXd A(30, p);
    Eigen::VectorXd y(30);
    for (int i = 0; i < 30; ++i) {
      y(i) = g(rng);
      for (int j = 0; j < p; ++j) A(i, j) = g(rng);
    }
    const Eigen::MatrixXd G = A.transpose() * A;
    const Eigen::VectorXd b = A.transpose() * y;
    double best = std::numeric_limits<double>::infinity();
    Eigen::VectorXd best_x = Eigen::VectorXd::Zero(p);
    for (int mask = 0; mask < (1 << p); ++mask) {
      std::vector<int> cols;
      for (int j = 0; j < p; ++j)
        if (mask & (1 << j)) cols.push_back(j);
      Eigen::VectorXd x = Eigen::VectorXd::Zero(p);
      if (!cols.empty()) {
        Eigen::MatrixXd As(30, static_cast<Eigen::Index>(cols.size()));
        for (std::size_t c = 0; c < cols.size(); ++c) As.col(static_cast<Eigen::Index>(c)) = A.col(cols[c]);
        const Eigen::VectorXd xs = As.colPivHouseholderQr().solve(y);
        if ((xs.array() < 0.0).any()) continue;
        for (std::size_t c = 0; c < cols.size(); ++c) x(cols[c]) = xs(static_cast<Eigen::Index>(c));
      }
      const double cost = (A * x - y).squaredNorm();
      if (cost < best) best = cost, best_x = x;
    }
    const NnlsResult r = solve_nnls(G, b);
    EXPECT_TRUE(r.converged);
    EXPECT_TRUE((r.x.array() >= 0.0).all());
    for (int j = 0; j < p; ++j) EXPECT_NEAR(r.x(j), best_x(j), 1e-10) << "trial " << trial << " j " << j;
  }
}

TEST(FitPi, RecoversTheModelThatMadeTheLog) {
  PiParams truth;
  truth.thresholds = even_thresholds(swept_input(20000), 8);
  truth.weights = {0.3, 0.8, 0.0, 0.4, 1.1, 0.0, 0.2, 0.05};  // the first, of threshold 0, is the linear term
  truth.linear_gain = 0.0;
  truth.offset = 12.0;
  const std::vector<double> v = swept_input(20000);
  const std::vector<double> u = PiModel(truth).apply_from(v, truth.linear_gain * v[0] + truth.offset + 1.75 * v[0]);
  PiFitOptions o;
  o.operators = 8;
  const PiFitResult f = fit_pi(v, u, o);
  EXPECT_TRUE(f.converged);
  EXPECT_EQ(f.params.thresholds, truth.thresholds);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(f.params.weights[i], truth.weights[i], 1e-9) << i;
  EXPECT_EQ(f.params.linear_gain, 0.0);
  // With thresholds that start above 0 the linear gain is its own regressor.
  PiParams shifted = truth;
  for (double& r : shifted.thresholds) r += 0.1;
  shifted.linear_gain = 0.25;
  const std::vector<double> u2 = PiModel(shifted).apply_from(v, shifted.offset);  // at rest at v_0 = 0
  PiFitOptions o2;
  o2.thresholds = shifted.thresholds;
  const PiFitResult f2 = fit_pi(v, u2, o2);
  EXPECT_NEAR(f2.params.linear_gain, 0.25, 1e-8);
  for (std::size_t i = 0; i < 8; ++i) EXPECT_NEAR(f2.params.weights[i], shifted.weights[i], 1e-8) << i;
  EXPECT_NEAR(f.params.offset, truth.offset, 1e-8);
  EXPECT_LT(f.rms, 1e-9);
}

TEST(FitPi, HuberLossResistsOutliersThePlainFitFollows) {
  PiParams truth;
  truth.thresholds = {0.25, 0.5, 1.0, 1.5};
  truth.weights = {0.5, 0.7, 0.3, 0.2};
  truth.linear_gain = 0.0;
  truth.offset = 1.0;
  const std::vector<double> v = swept_input(10000);
  std::vector<double> u = PiModel(truth).apply_from(v, 0.0);
  for (std::size_t k = 0; k < u.size(); k += 50) u[k] += 20.0;  // 2 % of the samples wild
  PiFitOptions o;
  o.thresholds = truth.thresholds;
  const PiFitResult plain = fit_pi(v, u, o);
  o.loss = RobustLoss::parse("huber:0.1");
  const PiFitResult robust = fit_pi(v, u, o);
  double err_plain = std::abs(plain.params.offset - truth.offset), err_robust = std::abs(robust.params.offset - truth.offset);
  for (std::size_t i = 0; i < 4; ++i) {
    err_plain = std::max(err_plain, std::abs(plain.params.weights[i] - truth.weights[i]));
    err_robust = std::max(err_robust, std::abs(robust.params.weights[i] - truth.weights[i]));
  }
  EXPECT_GT(err_plain, 0.1);
  EXPECT_LT(err_robust, 0.02);
  EXPECT_GT(robust.reweightings, 1);
}

// Standard errors against the spread of the estimates over noise seeds (white noise, so
// the independence they assume holds).
TEST(FitPi, StandardErrorsMatchTheSpreadOverNoise) {
  PiParams truth;
  truth.thresholds = {0.0, 0.6, 1.2};
  truth.weights = {0.5, 0.7, 0.3};
  truth.offset = 0.0;
  const std::vector<double> v = swept_input(4000);
  const std::vector<double> clean = PiModel(truth).apply_from(v, 0.0);
  PiFitOptions o;
  o.thresholds = truth.thresholds;
  std::vector<double> w1;
  double reported = 0.0;
  for (unsigned seed = 0; seed < 40; ++seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<double> u = clean;
    for (double& x : u) x += noise(rng);
    const PiFitResult f = fit_pi(v, u, o);
    w1.push_back(f.params.weights[1]);
    reported += f.weight_errors[1] / 40.0;
  }
  double mean = 0.0, var = 0.0;
  for (double x : w1) mean += x / 40.0;
  for (double x : w1) var += (x - mean) * (x - mean) / 39.0;
  EXPECT_NEAR(reported, std::sqrt(var), 0.3 * std::sqrt(var));
}

TEST(FitPi, BadOptionsNameTheField) {
  PiFitOptions o;
  o.operators = 0;
  EXPECT_EQ(o.check()->field, "operators");
  o.operators = 10;
  o.thresholds = {0.0, 2.0, 1.0};
  EXPECT_EQ(o.check()->field, "thresholds[2]");
  EXPECT_THROW((void)fit_pi(std::vector<double>(20, 1.0), std::vector<double>(20, 0.0), PiFitOptions{}), DataError);
}

// The issue's done-when: fitted on the first half of each catheter log (by time, as
// `identify --model pi --holdout 0.5` splits it), scored on the second (the model
// simulated over the whole log from its first output), with the default fit (ten plays
// over half the fit half's input range, no robust loss): at most the independent
// ten-operator figure + 0.05 deg (data_1_1: at most 0.75). The figures are
// bench/pi_reference_fit.py's (numpy, its own NNLS; the issue's 0.70, 0.78, 0.89, 0.96,
// 1.07): the same structure, so cablelash's fit is also that figure, to 2e-3.
TEST(FitPi, CatheterLogsSecondHalvesWithinTheIssuesBounds) {
  const double reference[] = {0.7015, 0.7803, 0.8904, 0.9658, 1.0709};  // [deg] bench/pi_reference_fit.py
  // With huber:0.5 the fit is below the issue's figures themselves (docs/models.md).
  const double huber_below[] = {0.75, 0.78, 0.89, 0.96, 1.07};  // [deg]
  for (int f = 1; f <= 5; ++f) {
    const std::string path = cablelash::testing::shared_file("data/tendon-catheter/data_1_" + std::to_string(f) + ".csv");
    CABLELASH_SKIP_WITHOUT(path);
    const CsvTable t = read_csv(path, {ColumnSelector::parse("Time"), ColumnSelector::parse("Tendon Disp."),
                                       ColumnSelector::parse("Angle x")});
    const std::vector<double>& v = t.columns[1];
    const std::vector<double>& u = t.columns[2];
    const std::size_t half = fit_samples(t.columns[0], 0.5);
    const std::vector<double> vf(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(half));
    const std::vector<double> uf(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(half));
    const double held_out = simulated_rms(PiModel(fit_pi(vf, uf).params), v, u, half, v.size());
    const double bound = std::min(reference[f - 1] + 0.05, f == 1 ? 0.75 : INFINITY);
    EXPECT_LE(held_out, bound) << "data_1_" << f;
    EXPECT_NEAR(held_out, reference[f - 1], 2e-3) << "data_1_" << f << ": the independent fit's figure";
    PiFitOptions o;
    o.loss = RobustLoss::parse("huber:0.5");
    const double huber = simulated_rms(PiModel(fit_pi(vf, uf, o).params), v, u, half, v.size());
    EXPECT_LE(huber, huber_below[f - 1]) << "data_1_" << f;
    std::cout << "data_1_" << f << ": held-out rms " << held_out << " deg (bound " << bound << "), huber:0.5 " << huber
              << " deg\n";
  }
}

// The issue's plant done-when, in library terms: the PI of data_1_1 as the plant behind an
// ideal servo (the command is the tendon position), data_1_5's logged angle as the desired
// output; the PI inverse (smooth, zeta 1, omega 50 rad/s) against the backlash inverse of
// the same log.
TEST(FitPi, PiInverseTracksAnotherLogOnThePiPlant) {
  const std::string fit_path = cablelash::testing::shared_file("data/tendon-catheter/data_1_1.csv");
  const std::string desired_path = cablelash::testing::shared_file("data/tendon-catheter/data_1_5.csv");
  CABLELASH_SKIP_WITHOUT(fit_path);
  CABLELASH_SKIP_WITHOUT(desired_path);
  const auto cols = std::vector<ColumnSelector>{ColumnSelector::parse("Time"), ColumnSelector::parse("Tendon Disp."),
                                                ColumnSelector::parse("Angle x")};
  const CsvTable fit_log = read_csv(fit_path, cols);
  const CsvTable desired = read_csv(desired_path, cols);
  PiFitOptions o;
  o.loss = RobustLoss::parse("huber:0.5");
  const PiModel plant(fit_pi(fit_log.columns[1], fit_log.columns[2], o).params);
  const BacklashParams backlash = identify_batch(fit_log.columns[0], fit_log.columns[1], fit_log.columns[2]).params;
  const std::vector<double>& t = desired.columns[0];
  const std::vector<double>& u_d = desired.columns[2];
  InverseOptions inv;
  inv.kind = InverseKind::smooth;
  inv.zeta = 1.0;
  inv.omega = 50.0;
  const auto rms_on_plant = [&](const std::vector<double>& v) {
    HysteresisState s = pi_inverse_start(plant, u_d.front());
    const std::vector<double> u = plant.apply(v, s);
    double ss = 0.0;
    for (std::size_t k = 0; k < u.size(); ++k) ss += (u[k] - u_d[k]) * (u[k] - u_d[k]);
    return std::sqrt(ss / static_cast<double>(u.size()));
  };
  const double pi_rms = rms_on_plant(compute_pi_inverse(plant, t, u_d, inv).v);
  const double backlash_rms = rms_on_plant(compute_inverse(backlash, t, u_d, inv).v);
  std::cout << "PI plant of data_1_1, desired data_1_5: PI inverse rms " << pi_rms << " deg, backlash inverse rms "
            << backlash_rms << " deg\n";
  EXPECT_LE(pi_rms, 0.05);
  EXPECT_GT(backlash_rms, 10 * pi_rms);
}
