#include "cablelash/core/compensator.hpp"

#include <cmath>
#include <cstring>
#include <utility>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/core/trajectory.hpp"

using namespace cablelash;

namespace {

const BacklashParams kBacklash{0.8, 2.5, -1.5};

// Ten plays without a linear term (jumps of 2 r_1 to smooth), and one with one (none).
PiParams ten_plays(double linear_gain = 0.0) {
  PiParams p;
  for (int i = 0; i < 10; ++i) {
    p.thresholds.push_back(0.3 + 0.4 * i);
    p.weights.push_back(0.05 + 0.02 * i);
  }
  p.linear_gain = linear_gain;
  p.offset = -0.7;
  return p;
}

RatePiParams rate_plays() {
  RatePiParams p;
  p.pi = ten_plays();
  p.rate_gain = 0.8;
  p.rate_scale = 20.0;
  p.rate_window_s = 0.05;
  return p;
}

// The README's trajectories (its compensate, evaluate and polymer lines), cut short.
struct Case {
  const char* spec;
  double duration_s;
};
const Case kTrajectories[] = {
    {"sine:amp=10,freq=0.1", 12.0},
    {"sine:amp=10,freq=0.2", 6.0},
    {"sine:amp=20,freq=0.1,offset=60", 12.0},
    {"sine:amp=45,freq=0.05+trapezoid:amp=135,start=8,end=19,ramp=5", 25.0},
    {"chirp:amp=5,f0=0.05,f1=2,duration=10", 10.0},
};

InverseOptions options(InverseKind kind) {
  InverseOptions o;
  o.kind = kind;
  o.zeta = 0.9;
  o.omega = 40.0;
  o.k = 0.7;
  o.dead_band = kind == InverseKind::exact ? 1e-3 : 0.0;
  return o;
}

/// At rest at u (the PIs' start: their state is from u alone).
CompensatorStart at_rest(double u) { return CompensatorStart{u, 0, std::nullopt}; }

/// The bits of two doubles (NaN compares by its bits too).
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void expect_same_bits(const std::vector<double>& stepped, const std::vector<double>& batch, const std::string& what) {
  ASSERT_EQ(stepped.size(), batch.size()) << what;
  for (std::size_t k = 0; k < batch.size(); ++k)
    ASSERT_TRUE(same_bits(stepped[k], batch[k])) << what << " sample " << k << ": " << stepped[k] << " vs " << batch[k];
}

/// What a controller does: construct at a fixed period, reset once, step(u_d) per sample.
std::vector<double> stepped(Compensator c, const std::vector<double>& u_d, const CompensatorStart& start) {
  c.reset(start);
  std::vector<double> v;
  v.reserve(u_d.size());
  for (double x : u_d) v.push_back(c.step(x));
  return v;
}

}  // namespace

TEST(Compensator, FixedPeriodStepsEqualTheBatchBitForBitForEveryModelAndInverse) {
  // The fixed period's own matrix exponential (computed at construction from 1 / rate)
  // against the batch's per-step one, cached from t_1 - t_0: t_k = k / rate makes
  // t_1 - t_0 = 1 / rate exactly, and later steps within 1e-9 of it reuse it, so the two
  // are the same numbers. zhou divides by each step's t_k - t_{k-1}, which differs from
  // 1 / rate in its last bits: the fixed-period compensator forms the same differences of
  // k / rate. 99 Hz: 1 / (1 / 99) is not 99 in double, the rate is still found.
  for (const double rate : {99.0, 100.0, 1000.0})
    for (const Case& c : kTrajectories) {
      const SampledTrajectory s = sample_trajectory(parse_trajectory(c.spec), rate, c.duration_s);
      const double h = 1.0 / rate;
      const std::string where = std::string(c.spec) + " at " + std::to_string(rate) + " Hz, ";
      {
        const InverseOptions o = options(InverseKind::zhou);
        expect_same_bits(stepped(Compensator(kBacklash, o, h), s.value, batch_start(s.value, o.dead_band)),
                         compute_inverse(kBacklash, s.t, s.value, o).v, where + "zhou backlash");
      }
      for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
        const InverseOptions o = options(kind);
        const std::string w = where + to_string(kind);
        expect_same_bits(stepped(Compensator(kBacklash, o, h), s.value, batch_start(s.value, o.dead_band)),
                         compute_inverse(kBacklash, s.t, s.value, o).v, w + " backlash");
        for (double g : {0.0, 0.3})
          expect_same_bits(stepped(Compensator(ten_plays(g), o, h), s.value, at_rest(s.value[0])),
                           compute_pi_inverse(PiModel(ten_plays(g)), s.t, s.value, o).v,
                           w + " PI, linear gain " + std::to_string(g));
        for (RateSource from : {RateSource::command, RateSource::desired})
          expect_same_bits(stepped(Compensator(rate_plays(), o, h, from), s.value, at_rest(s.value[0])),
                           compute_pi_inverse(RatePiModel(rate_plays(), h), s.t, s.value, o, from).v,
                           w + " rate PI from the " + to_string(from));
      }
    }
}

TEST(Compensator, PerStepDtEqualsTheBatchBitForBitOnUnevenTimes) {
  // Jittered times (a logger's): every step re-discretizes where dt moves by more than
  // 1e-9, the batch's rule. The first step is given the forward step t_1 - t_0 (zhou's
  // rate there is the forward difference over it).
  const SampledTrajectory base = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.3"), 500.0, 8.0);
  std::vector<double> t(base.t.size()), u(base.t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k] = base.t[k] + (k % 3 == 0 ? 3e-4 : (k % 3 == 1 ? -2e-4 : 0.0));
    u[k] = base.value[k] + 0.05 * std::sin(37.0 * static_cast<double>(k));  // noise: reversals
  }
  for (std::size_t k = 1; k < 400; ++k) u[k] = u[0];  // a still start: the first motion's side is looked ahead
  auto per_step = [&](Compensator c, const CompensatorStart& start) {
    c.reset(start);
    std::vector<double> v;
    for (std::size_t k = 0; k < u.size(); ++k) v.push_back(c.step(u[k], k == 0 ? t[1] - t[0] : t[k] - t[k - 1]));
    return v;
  };
  for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::zhou, InverseKind::smooth}) {
    const InverseOptions o = options(kind);
    expect_same_bits(per_step(Compensator(kBacklash, o, 0.0), batch_start(u, o.dead_band)),
                     compute_inverse(kBacklash, t, u, o).v, to_string(kind) + " backlash");
    if (kind == InverseKind::zhou) continue;
    expect_same_bits(per_step(Compensator(ten_plays(), o, 0.0), at_rest(u[0])),
                     compute_pi_inverse(PiModel(ten_plays()), t, u, o).v, to_string(kind) + " PI");
    const double mean = (t.back() - t.front()) / static_cast<double>(t.size() - 1);
    for (RateSource from : {RateSource::command, RateSource::desired})
      expect_same_bits(per_step(Compensator(rate_plays(), o, 0.0, from, mean), at_rest(u[0])),
                       compute_pi_inverse(RatePiModel(rate_plays(), mean), t, u, o, from).v,
                       to_string(kind) + " rate PI");
  }
}

TEST(Compensator, BacklashExactIsTheHandWrittenRecursion) {
  // Independent of the batch: v = u_d / m + u_s, u_s = c_r after a rise, c_l after a fall,
  // held when still; from reset(u_d0, +1) the band's right side.
  Compensator c(kBacklash, options(InverseKind::exact), 0.001);
  c.reset(1.0, +1);
  const double u[] = {1.0, 1.5, 2.0, 2.0, 1.0, 1.0, 1.0005, 3.0};
  const double u_s[] = {2.5, 2.5, 2.5, 2.5, -1.5, -1.5, -1.5 /* inside the dead band 1e-3 */, 2.5};
  for (std::size_t k = 0; k < 8; ++k) EXPECT_EQ(c.step(u[k]), u[k] / 0.8 + u_s[k]) << k;
}

TEST(Compensator, SmoothConvergesToTheOffsetWithTheFiltersStepResponse) {
  // A reversal of u_s from c_r to c_l filtered by w^2 / (s^2 + 2 zeta w s + w^2), zeta 1:
  // y(t) = c_l + (c_r - c_l) (1 + w t) e^{-w t} after the reversal (closed form).
  InverseOptions o = options(InverseKind::smooth);
  o.zeta = 1.0;
  o.omega = 30.0;
  const double h = 0.001;
  Compensator c(kBacklash, o, h);
  c.reset(5.0, +1);
  (void)c.step(5.0);           // at rest on the right side
  (void)c.step(4.9);           // reversal: u_s = c_l from this sample on
  for (int k = 1; k <= 200; ++k) {
    const double v = c.step(4.9);
    const double t = h * k;  // the filter has seen c_l for k steps
    const double y = -1.5 + 4.0 * (1.0 + 30.0 * t) * std::exp(-30.0 * t);
    ASSERT_NEAR(v, 4.9 / 0.8 + y, 1e-12) << k;
  }
}

TEST(Compensator, ASampleItCannotUseKeepsTheLastCommandAndIsCounted) {
  Compensator c(kBacklash, options(InverseKind::smooth), 0.0);
  c.reset(0.0);
  const double v1 = c.step(1.0, 0.001);
  EXPECT_EQ(c.step(std::nan(""), 0.001), v1);
  EXPECT_EQ(c.step(2.0, 0.0), v1);
  EXPECT_EQ(c.step(2.0, -1.0), v1);
  EXPECT_EQ(c.step(2.0, INFINITY), v1);
  EXPECT_EQ(c.rejected_samples(), 4u);
  EXPECT_NE(c.step(2.0, 0.001), v1);
  // Per-step dt without a dt: the fixed-period step has no period to use.
  EXPECT_EQ(c.step(3.0), c.command());
  EXPECT_EQ(c.rejected_samples(), 5u);
}

TEST(Compensator, ZhouAtAFixedPeriodDividesByTheTimeSinceTheLastAppliedSample) {
  // The k-th step since reset is the sample at k / rate; a rejected sample's period still
  // passes, so the next rate is its difference over two periods (the hand-written weight).
  const InverseOptions o = options(InverseKind::zhou);
  Compensator c(kBacklash, o, 1.0 / 1000.0);
  c.reset(0.0);
  const auto expected = [&](double d, double dt, double u) {
    const double chi = 0.5 * (1.0 + std::tanh(o.k * (d / dt)));
    return u / kBacklash.m + (chi * kBacklash.c_r + (1.0 - chi) * kBacklash.c_l);  // the step's order
  };
  EXPECT_EQ(c.step(0.01), expected(0.01, 1.0 / 1000.0, 0.01));                 // t_0 - t_{-1} = 1 / rate
  EXPECT_EQ(c.step(0.03), expected(0.03 - 0.01, 1.0 / 1000.0 - 0.0, 0.03));    // t_1 - t_0
  EXPECT_EQ(c.step(std::nan("")), c.command());                                // t_2: not applied
  EXPECT_EQ(c.step(0.02), expected(0.02 - 0.03, 3.0 / 1000.0 - 1.0 / 1000.0, 0.02));  // t_3 - t_1
  EXPECT_EQ(c.step(0.05), expected(0.05 - 0.02, 4.0 / 1000.0 - 3.0 / 1000.0, 0.05));  // t_4 - t_3
  EXPECT_EQ(c.rejected_samples(), 1u);
  // reset starts the sample times again at 0.
  c.reset(0.0);
  EXPECT_EQ(c.step(0.01), expected(0.01, 1.0 / 1000.0, 0.01));
}

TEST(Compensator, ResetStartsAgainBitForBit) {
  Compensator c(rate_plays(), options(InverseKind::smooth), 0.001, RateSource::command);
  const SampledTrajectory s = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.5"), 1000.0, 3.0);
  std::vector<double> first, second;
  c.reset(s.value[0]);
  for (double x : s.value) first.push_back(c.step(x));
  c.reset(s.value[0]);
  for (double x : s.value) second.push_back(c.step(x));
  expect_same_bits(second, first, "after reset");
}

TEST(Compensator, RefusesBadSettingsWithTodaysMessages) {
  auto message = [](auto make) {
    try {
      make();
    } catch (const FieldError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  InverseOptions o = options(InverseKind::smooth);
  o.omega = -1.0;
  EXPECT_NE(message([&] { (void)Compensator(kBacklash, o, 0.001); }).find("omega"), std::string::npos);
  EXPECT_NE(message([&] { (void)Compensator(ten_plays(), options(InverseKind::zhou), 0.001); })
                .find("is a backlash inverse; a PI model takes none, exact or smooth"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)Compensator(BacklashParams{0.0, 1.0, -1.0}, options(InverseKind::exact), 0.001); })
                .find("m"),
            std::string::npos);
  // The pole bound of compensate, against the fixed period: 100 x pi x 100 Hz.
  o = options(InverseKind::smooth);
  o.omega = 40000.0;
  EXPECT_NE(message([&] { (void)Compensator(kBacklash, o, 0.01); }).find("above 100 x the Nyquist rate"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)Compensator(rate_plays(), options(InverseKind::exact), 0.0); }).find("model_period_s"),
            std::string::npos);
  EXPECT_NE(message([&] { (void)Compensator(kBacklash, options(InverseKind::exact), -0.001); }).find("sample_period_s"),
            std::string::npos);
}

static_assert(noexcept(std::declval<Compensator&>().step(1.0)));
static_assert(noexcept(std::declval<Compensator&>().step(1.0, 0.001)));
static_assert(noexcept(std::declval<Compensator&>().reset(1.0)));
