#include "cablelash/core/pi_inverse.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include "cablelash/core/second_order_filter.hpp"

using namespace cablelash;

namespace {
PiModel example(double gain) {
  PiParams p;
  p.thresholds = {0.2, 0.7, 1.3, 2.0};
  p.weights = {0.9, 0.0, 0.5, 0.25};
  p.linear_gain = gain;
  p.offset = 30.0;
  return PiModel(p);
}
std::vector<double> random_desired(std::size_t n, std::vector<double>& t) {
  std::mt19937 rng(77);
  std::normal_distribution<double> d(0.0, 0.05);
  std::vector<double> u(n);
  t.resize(n);
  double x = 30.0;
  for (std::size_t k = 0; k < n; ++k) {
    t[k] = 0.001 * static_cast<double>(k);
    x += d(rng);
    u[k] = x;
  }
  return u;
}
}  // namespace

TEST(PiInverse, ExactCommandMakesThePiOutputTheDesiredOne) {
  for (double gain : {0.0, 0.4}) {
    const PiModel model = example(gain);
    std::vector<double> t;
    const auto u_d = random_desired(5000, t);
    InverseOptions o;
    o.kind = InverseKind::exact;
    const PiInverseResult r = compute_pi_inverse(model, t, u_d, o);
    HysteresisState s = pi_inverse_start(model, u_d.front());
    const auto u = model.apply(r.v, s);
    for (std::size_t k = 0; k < u.size(); ++k) ASSERT_NEAR(u[k], u_d[k], 1e-12 * std::abs(u_d[k])) << gain << " " << k;
  }
}

// The paper's decomposition v = y + F(s) u_s, y the first play's output under the exact
// command, u_s = v_exact - y (+-r_1 moving, in between when still).
TEST(PiInverse, SmoothFiltersTheFirstPlaysOffsetAsThePaperDoesTheBacklashs) {
  const PiModel model = example(0.0);
  std::vector<double> t;
  const auto u_d = random_desired(3000, t);
  InverseOptions o;
  o.kind = InverseKind::smooth;
  o.zeta = 0.8;
  o.omega = 40.0;
  const PiInverseResult r = compute_pi_inverse(model, t, u_d, o);
  o.kind = InverseKind::exact;
  const auto exact = compute_pi_inverse(model, t, u_d, o).v;
  // y by a play of threshold 0.2 written out here, from the start state's first play.
  const HysteresisState s0 = pi_inverse_start(model, u_d.front());
  double y = s0.memory[0];
  std::vector<double> u_s(exact.size());
  for (std::size_t k = 0; k < exact.size(); ++k) {
    y = std::min(std::max(y, exact[k] - 0.2), exact[k] + 0.2);
    u_s[k] = exact[k] - y;
  }
  const auto filtered = filter_zero_order_hold(0.8, 40.0, t, u_s);
  ASSERT_EQ(r.u_s, u_s);
  for (std::size_t k = 0; k < exact.size(); ++k) ASSERT_NEAR(r.v[k], exact[k] - u_s[k] + filtered[k], 1e-12) << k;
  const auto& u = r.v;
  // On a sine the exact command jumps by 2 r_1 = 0.4 at each reversal; the smooth one ramps.
  std::vector<double> ts(4000), sine(4000);
  for (std::size_t k = 0; k < ts.size(); ++k) {
    ts[k] = 0.001 * static_cast<double>(k);
    sine[k] = 30.0 + 2.0 * std::sin(2.0 * 3.141592653589793 * 0.5 * ts[k]);
  }
  const auto exact_sine = compute_pi_inverse(model, ts, sine, o).v;
  o.kind = InverseKind::smooth;
  const auto smooth_sine = compute_pi_inverse(model, ts, sine, o).v;
  double jump_exact = 0.0, jump_smooth = 0.0;
  for (std::size_t k = 1; k < ts.size(); ++k) {
    jump_exact = std::max(jump_exact, std::abs(exact_sine[k] - exact_sine[k - 1]));
    jump_smooth = std::max(jump_smooth, std::abs(smooth_sine[k] - smooth_sine[k - 1]));
  }
  EXPECT_GT(jump_exact, 0.39);
  EXPECT_LT(jump_smooth, 0.1 * jump_exact);
  (void)u;
}

TEST(PiInverse, NoneIsTheConstantGainAndZhouIsRefused) {
  const PiModel model = example(0.4);
  const std::vector<double> t{0.0, 1.0}, u_d{30.0, 32.05};
  InverseOptions o;
  o.kind = InverseKind::none;
  const auto v = compute_pi_inverse(model, t, u_d, o).v;
  EXPECT_NEAR(v[1], 2.05 / (0.4 + 0.9 + 0.5 + 0.25), 1e-12);
  o.kind = InverseKind::zhou;
  try {
    (void)compute_pi_inverse(model, t, u_d, o);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.problem().field, "inverse");
  }
}

namespace {
RatePiParams rate_example(double gain) {
  RatePiParams p;
  p.pi = example(gain).params();
  p.rate_gain = 0.05;
  p.rate_scale = 4.0;      // [input unit/s]
  p.rate_window_s = 0.01;  // [s]: 10 samples at 1 ms
  return p;
}
}  // namespace

TEST(RatePiInverse, NoneAndExactAreTheConstantGainAndTheModelsPerStepInverse) {
  for (double gain : {0.0, 0.4}) {
    const RatePiModel model(rate_example(gain), 0.001);
    std::vector<double> t;
    const auto u_d = random_desired(4000, t);
    InverseOptions o;
    o.kind = InverseKind::exact;
    const PiInverseResult exact = compute_pi_inverse(model, t, u_d, o);
    HysteresisState s = model.start((u_d.front() - 30.0) / model.slope(), u_d.front());
    const std::vector<double> u = model.apply(exact.v, s);
    for (std::size_t k = 0; k < u.size(); ++k) ASSERT_NEAR(u[k], u_d[k], 1e-12) << "gain " << gain << ", k " << k;
    o.kind = InverseKind::none;
    const PiInverseResult none = compute_pi_inverse(model, t, u_d, o);
    for (std::size_t k = 0; k < u.size(); k += 101) EXPECT_NEAR(none.v[k], (u_d[k] - 30.0) / (gain + 1.65), 1e-12);
    o.kind = InverseKind::zhou;
    EXPECT_THROW((void)compute_pi_inverse(model, t, u_d, o), FieldError);
  }
}

TEST(RatePiInverse, SmoothIsTheExactCommandWithTheFirstPlaysOffsetFiltered) {
  // g = 0, r_1 = 0.2 > 0: the exact command jumps by 2 f r_1 at reversals. smooth is
  // v_exact - u_s + F u_s with u_s = v_exact - y, y the first play at f_k r_1 along the
  // exact command (f_k from its last 10 inputs), written out here; with omega dt = 50 the
  // filter settles within a sample: smooth is then the exact command with u_s one sample late.
  const RatePiParams p = rate_example(0.0);
  const RatePiModel model(p, 0.001);
  std::vector<double> t;
  auto u_d = random_desired(3000, t);
  for (std::size_t k = 0; k < u_d.size(); ++k) u_d[k] = 30.0 + 2.0 * std::sin(2.0 * std::numbers::pi * t[k]);
  InverseOptions o;
  o.kind = InverseKind::exact;
  const std::vector<double> v = compute_pi_inverse(model, t, u_d, o).v;
  o.kind = InverseKind::smooth;
  o.zeta = 1.0;
  o.omega = 50000.0;  // [rad/s] 50 per sample
  const PiInverseResult smooth = compute_pi_inverse(model, t, u_d, o);
  const double v0 = (u_d.front() - 30.0) / 1.65;
  double y = v0;
  std::vector<double> history(11, v0);  // the last W + 1 inputs, oldest first
  std::size_t jumps = 0;
  double u_s_last = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const double f = 1.0 + 0.05 * std::abs(history.back() - history.front()) / (10 * 0.001) / 4.0;
    y = std::min(std::max(y, v[k] - f * 0.2), v[k] + f * 0.2);
    const double u_s = v[k] - y;
    ASSERT_NEAR(smooth.u_s[k], u_s, 1e-12) << k;
    const bool jumped = k > 0 && std::abs(u_s - u_s_last) > 0.1;
    jumps += jumped ? 1 : 0;
    // The filter, settled within a sample, outputs the offset held over the last one
    // (zero-order hold): one sample late, at the jumps and wherever f changes.
    ASSERT_NEAR(smooth.v[k], v[k] - u_s + (k > 0 ? u_s_last : u_s), 1e-9) << k;
    u_s_last = u_s;
    history.erase(history.begin());
    history.push_back(v[k]);
  }
  EXPECT_GE(jumps, 5u);  // 3 s at 1 Hz: reversals at every half period
  // With a linear term the exact command does not jump: smooth is exact.
  const RatePiModel linear(rate_example(0.4), 0.001);
  o.omega = 50.0;
  const std::vector<double> a = compute_pi_inverse(linear, t, u_d, o).v;
  o.kind = InverseKind::exact;
  const std::vector<double> b = compute_pi_inverse(linear, t, u_d, o).v;
  EXPECT_EQ(a, b);
}
