#include "cablelash/identify/rate_pi_fit.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "shared_data.hpp"

#include "cablelash/core/error.hpp"
#include "cablelash/io/csv_reader.hpp"

using namespace cablelash;

namespace {

// The rate-dependent PI written out here (not the library's): the rate before sample k
// over the W samples before it, the plays relaxed at v[0].
std::vector<double> rate_pi_reference(const std::vector<double>& v, double dt, long W, const std::vector<double>& r,
                                      const std::vector<double>& w, double d, double beta, double s) {
  auto at = [&](long j) { return v[static_cast<std::size_t>(std::max(0L, j))]; };
  std::vector<double> z(r.size(), v[0]), u(v.size());
  for (long k = 0; k < static_cast<long>(v.size()); ++k) {
    const double f = 1.0 + beta * std::abs(at(k - 1) - at(k - 1 - W)) / (static_cast<double>(W) * dt) / s;
    double y = d;
    for (std::size_t i = 0; i < r.size(); ++i) {
      z[i] = std::clamp(z[i], at(k) - f * r[i], at(k) + f * r[i]);
      y += w[i] * z[i];
    }
    u[static_cast<std::size_t>(k)] = y;
  }
  return u;
}

// The median of the positive backward rates, by hand.
double median_rate(const std::vector<double>& v, double dt, long W) {
  std::vector<double> rates;
  for (long k = 1; k < static_cast<long>(v.size()); ++k) {
    const double x = std::abs(v[static_cast<std::size_t>(k - 1)] - v[static_cast<std::size_t>(std::max(0L, k - 1 - W))]) /
                     (static_cast<double>(W) * dt);
    if (x > 0.0) rates.push_back(x);
  }
  std::sort(rates.begin(), rates.end());
  return rates[rates.size() / 2];
}

}  // namespace

TEST(RatePiFit, RecoversTheRateGainAndWeightsOfARatePiLog) {
  const double dt = 0.002;  // [s]
  const long W = 25;        // 0.05 s
  std::vector<double> t, v;
  for (int k = 0; k < 8000; ++k) {
    t.push_back(dt * k);
    v.push_back(2.0 * std::sin(2.0 * std::numbers::pi * 0.3 * t.back()) +
                0.8 * std::sin(2.0 * std::numbers::pi * 1.1 * t.back() + 0.5));
  }
  const std::vector<double> r{0.0, 0.3, 0.6, 0.9, 1.2}, w{0.5, 1.0, 0.0, 0.7, 0.3};
  const double d = 2.0, beta = 0.3, s = median_rate(v, dt, W);
  const std::vector<double> u = rate_pi_reference(v, dt, W, r, w, d, beta, s);
  RatePiFitOptions o;
  o.pi.thresholds = r;
  o.window_s = 0.05;
  const RatePiFitResult f = fit_rate_pi(t, v, u, o);
  EXPECT_NEAR(f.sample_period_s, dt, 1e-15);
  EXPECT_NEAR(f.params.rate_scale, s, 1e-12 * s);
  EXPECT_NEAR(f.params.rate_gain, beta, 1e-4);
  for (std::size_t i = 0; i < w.size(); ++i) EXPECT_NEAR(f.params.pi.weights[i], w[i], 1e-3) << i;
  EXPECT_NEAR(f.params.pi.offset, d, 1e-3);
  EXPECT_LT(f.fit.rms, 1e-3);
  EXPECT_EQ(f.fit.weight_errors.size(), w.size());
  // A grid point and a golden-section refinement were both tried.
  EXPECT_GT(f.search.size(), o.rate_gains.size());
}

TEST(RatePiFit, CausalRatesAreTheBackwardSlopeBeforeEachSample) {
  const std::vector<double> v{0.0, 1.0, 3.0, 6.0, 10.0};
  const std::vector<double> rho = causal_rates(v, 0.5, 2);
  // rho_k = |v_{k-1} - v_{k-3}| / (2 * 0.5), the inputs before the series at v_0.
  const std::vector<double> expected{0.0, 0.0, 1.0, 3.0, 5.0};
  for (std::size_t k = 0; k < v.size(); ++k) EXPECT_DOUBLE_EQ(rho[k], expected[k]) << k;
}

TEST(RatePiFit, BadOptionsAndStillInputsAreRefused) {
  RatePiFitOptions o;
  o.window_s = 0.0;
  EXPECT_EQ(o.check()->field, "rate_window_s");
  o = {};
  o.rate_gains = {0.0, 0.2, 0.1};
  EXPECT_EQ(o.check()->field, "rate_gains[2]");
  o = {};
  o.selection_splits = {0.7, 0.5};
  EXPECT_EQ(o.check()->field, "selection_splits[1]");
  std::vector<double> t(50);
  for (std::size_t k = 0; k < t.size(); ++k) t[k] = 0.01 * static_cast<double>(k);
  EXPECT_THROW((void)fit_rate_pi(t, std::vector<double>(50, 1.0), std::vector<double>(50, 0.0)), DataError);
}

// Issue 16 item 2: fitted on the first half of each catheter log, scored on the second
// (simulated over the whole log from its first output), against bench/pi_variants'
// figures (docs/models.md): below the classical PI on every log (the rule for
// keeping a variant), at most the bench + 0.02 deg on every log and on average, with beta
// chosen by the default rolling origin (60/70/80/90 %; data_1_5: 0.438 against the bench's
// 0.423, where one split at 70 % left 0.472: docs/models.md lists the rules tried).
TEST(RatePiFit, CatheterLogsSecondHalvesWithinTheBenchsFigures) {
  const double bench[] = {0.416, 0.435, 0.490, 0.575, 0.423};      // [deg] rate-dependent PI
  const double margin[] = {0.02, 0.02, 0.02, 0.02, 0.02};          // [deg]
  const double classical[] = {0.702, 0.780, 0.890, 0.966, 1.071};  // [deg] classical PI, same split
  double sum = 0.0, bench_sum = 0.0;
  for (int f = 1; f <= 5; ++f) {
    const std::string path = cablelash::testing::shared_file("data/tendon-catheter/data_1_" + std::to_string(f) + ".csv");
    CABLELASH_SKIP_WITHOUT(path);
    const CsvTable c = read_csv(path, {ColumnSelector::parse("Time"), ColumnSelector::parse("Tendon Disp."),
                                       ColumnSelector::parse("Angle x")});
    const std::vector<double>&t = c.columns[0], &v = c.columns[1], &u = c.columns[2];
    std::size_t half = 0;
    while (half < t.size() && t[half] < t.front() + 0.5 * (t.back() - t.front())) ++half;
    auto first = [&](const std::vector<double>& x) { return std::vector<double>(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(half)); };
    const RatePiFitResult fit = fit_rate_pi(first(t), first(v), first(u));
    const std::vector<double> y = RatePiModel(fit.params, fit.sample_period_s).apply_from(v, u.front());
    double ss = 0.0;
    for (std::size_t k = half; k < v.size(); ++k) ss += (y[k] - u[k]) * (y[k] - u[k]);
    const double held_out = std::sqrt(ss / static_cast<double>(v.size() - half));
    EXPECT_LE(held_out, bench[f - 1] + margin[f - 1]) << "data_1_" << f;
    EXPECT_LT(held_out, classical[f - 1]) << "data_1_" << f;
    sum += held_out;
    bench_sum += bench[f - 1];
    std::cout << "data_1_" << f << ": held-out rms " << held_out << " deg (bench " << bench[f - 1] << ", classical "
              << classical[f - 1] << "), rate gain " << fit.params.rate_gain << ", rate scale " << fit.params.rate_scale
              << " mm/s, " << rate_window_samples(fit.params.rate_window_s, fit.sample_period_s) << " samples, "
              << fit.time_s << " s\n";
  }
  EXPECT_LE(sum / 5.0, bench_sum / 5.0 + 0.02);
}

// beta's standard error against its spread over 20 seeded noise realisations of one rate-PI
// log (the recursion above, beta 0.3, white noise of 0.05 output units). The standard error
// leaves out the noise of the weights fitted on the fit share (rate_pi_fit.hpp), so the
// spread should come out above it, but not by much: the selection score's residuals carry
// most of it. With 20 seeds the sample standard deviation is itself uncertain by about
// 1/sqrt(2 x 19) = 16 %: the ratio spread / se must lie in [0.75, 2] (seen: 1.27).
TEST(RatePiFit, TheRateGainsStandardErrorIsItsSpreadOverNoiseSeeds) {
  const double dt = 0.002;
  const long W = 25;
  std::vector<double> t, v;
  for (int k = 0; k < 8000; ++k) {
    t.push_back(dt * k);
    v.push_back(2.0 * std::sin(2.0 * std::numbers::pi * 0.3 * t.back()) +
                0.8 * std::sin(2.0 * std::numbers::pi * 1.1 * t.back() + 0.5));
  }
  const std::vector<double> r{0.0, 0.3, 0.6, 0.9, 1.2}, w{0.5, 1.0, 0.0, 0.7, 0.3};
  const double d = 2.0, beta = 0.3, s = median_rate(v, dt, W);
  const std::vector<double> clean = rate_pi_reference(v, dt, W, r, w, d, beta, s);
  std::vector<double> betas;
  double se = 0.0;
  const int seeds = 20;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::normal_distribution<double> noise(0.0, 0.05);
    std::vector<double> u = clean;
    for (double& x : u) x += noise(rng);
    RatePiFitOptions o;
    o.pi.thresholds = r;
    o.selection_splits = {0.7};  // one split: the same standard error, a quarter of the default's time
    const RatePiFitResult f = fit_rate_pi(t, v, u, o);
    ASSERT_TRUE(std::isfinite(f.rate_gain_error)) << "seed " << seed;
    betas.push_back(f.params.rate_gain);
    se += f.rate_gain_error / seeds;
  }
  double mean = 0.0, ss = 0.0;
  for (double b : betas) mean += b / seeds;
  for (double b : betas) ss += (b - mean) * (b - mean);
  const double spread = std::sqrt(ss / (seeds - 1));
  std::cout << "beta " << mean << ", spread " << spread << ", standard error " << se << "\n";
  EXPECT_NEAR(mean, beta, 3.0 * spread / std::sqrt(static_cast<double>(seeds)) + 1e-4);
  EXPECT_GE(spread / se, 0.75);
  EXPECT_LE(spread / se, 2.0);
}
