// The cable plant: analytic Jacobian against finite differences, its band, and physics
// that needs no reference solution (energy without friction, rest stays rest).
#include "cablelash/plant/cable_plant.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/plant/cvode.hpp"
#include "cablelash/core/error.hpp"

namespace cablelash {
namespace {

class DenseSink final : public JacobianSink {
 public:
  explicit DenseSink(std::size_t n) : n_(n), a_(n * n, 0.0), touched_(n * n, false) {}
  void add(std::size_t r, std::size_t c, double v) override {
    a_[r * n_ + c] += v;
    touched_[r * n_ + c] = true;
  }
  double at(std::size_t r, std::size_t c) const { return a_[r * n_ + c]; }
  bool touched(std::size_t r, std::size_t c) const { return touched_[r * n_ + c]; }

 private:
  std::size_t n_;
  std::vector<double> a_;
  std::vector<bool> touched_;
};

/// A state away from rest: stretched cables, velocities of the order of v_s (where tanh
/// bends), Maxwell forces and bristles at part of their range.
std::vector<double> perturbed_state(const CablePlant& plant, std::uint64_t seed) {
  const CablePlantParams& p = plant.params();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<double> y = plant.initial_state();
  y[CablePlant::kMotorAngle] = 0.05 + 0.01 * u(rng);
  y[CablePlant::kMotorRate] = 0.3 * u(rng);
  y[CablePlant::kIntegral] = 1e-3 * u(rng);
  y[plant.output_angle_index()] = 0.03 + 0.01 * u(rng);
  y[plant.output_rate_index()] = 0.3 * u(rng);
  for (std::size_t i = 1; i < static_cast<std::size_t>(p.N); ++i) {
    for (int c = 0; c < 2; ++c) {
      const double along = static_cast<double>(i) / p.N;
      y[plant.node_index(i, c, 0)] = (c == 0 ? 1.0 : -1.0) * p.r_m * 0.04 * (1.0 - along) + 1e-5 * u(rng);
      y[plant.node_index(i, c, 1)] = 2.0 * p.v_s * u(rng);
      if (p.friction == FrictionLaw::lugre) y[plant.bristle_index(i, c)] = 0.7 * p.lugre_z0 * u(rng);
    }
  }
  if (p.viscoelastic()) {
    for (std::size_t j = 1; j <= static_cast<std::size_t>(p.N); ++j) {
      for (int c = 0; c < 2; ++c) y[plant.maxwell_index(j, c)] += 2.0 * u(rng);
    }
  }
  return y;
}

void expect_jacobian_matches_differences(const CablePlantParams& params) {
  // A command with a rate, so the PID is active and unsaturated.
  MotorCommandFn command{[](double t) { return 0.05 + 0.01 * t; }, [](double) { return 0.01; }};
  const CablePlant plant(params, command);
  const std::size_t n = plant.size();
  const std::vector<double> y = perturbed_state(plant, 7);
  DenseSink analytic(n);
  plant.jacobian(0.1, y.data(), analytic);

  // Steps small against the scale on which each state's law bends (v_s for velocities).
  std::vector<double> typical = plant.state_scales();
  for (std::size_t i = 1; i < static_cast<std::size_t>(params.N); ++i) {
    for (int c = 0; c < 2; ++c) typical[plant.node_index(i, c, 1)] = params.v_s;
  }
  std::vector<double> yp = y, fp(n), fm(n);
  const Bandwidth bw = plant.bandwidth();
  for (std::size_t j = 0; j < n; ++j) {
    const double h = 1e-6 * std::max(std::abs(y[j]), typical[j]);
    yp = y;
    yp[j] = y[j] + h;
    plant.rhs(0.1, yp.data(), fp.data());
    yp[j] = y[j] - h;
    plant.rhs(0.1, yp.data(), fm.data());
    for (std::size_t i = 0; i < n; ++i) {
      const double fd = (fp[i] - fm[i]) / (2.0 * h);
      const double an = analytic.at(i, j);
      const double roundoff = 1e-13 * std::max({std::abs(fp[i]), std::abs(fm[i]), 1.0}) / h;
      EXPECT_NEAR(an, fd, 1e-5 * (std::abs(fd) + std::abs(an)) + roundoff)
          << "d f[" << i << "] / d y[" << j << "]";
      if (fd != 0.0) {
        EXPECT_TRUE(analytic.touched(i, j)) << "(" << i << ", " << j << ") missing from the structure";
        EXPECT_LE(j, i + bw.upper) << "(" << i << ", " << j << ") outside the band";
        EXPECT_LE(i, j + bw.lower) << "(" << i << ", " << j << ") outside the band";
      }
    }
  }
}

TEST(CablePlant, JacobianMatchesFiniteDifferencesSmoothCoulomb) {
  CablePlantParams p;
  p.N = 6;
  expect_jacobian_matches_differences(p);
}

TEST(CablePlant, JacobianMatchesFiniteDifferencesViscoelasticLuGre) {
  CablePlantParams p;
  p.N = 5;
  p.friction = FrictionLaw::lugre;
  p.visco_alpha = 1.0;
  p.visco_tau = 60.0;
  p.k_L = 0.02;
  expect_jacobian_matches_differences(p);
}

TEST(CablePlant, BandwidthDoesNotGrowWithTheNumberOfElements) {
  for (FrictionLaw law : {FrictionLaw::smooth_coulomb, FrictionLaw::lugre}) {
    CablePlantParams p;
    p.friction = law;
    p.visco_alpha = 1.0;
    p.visco_tau = 10.0;
    p.N = 4;
    const Bandwidth small = CablePlant(p, {}).bandwidth();
    p.N = 400;
    const CablePlant big(p, {});
    EXPECT_EQ(big.bandwidth().upper, small.upper);
    EXPECT_EQ(big.bandwidth().lower, small.lower);
    EXPECT_LT(big.bandwidth().upper + big.bandwidth().lower, 30u);
    // The design note's count (5 + 4(N-1) + 2N with Maxwell arms), plus LuGre's 2(N-1).
    EXPECT_EQ(big.size(), 5u + 4u * 399u + 2u * 400u + (law == FrictionLaw::lugre ? 2u * 399u : 0u));
  }
}

TEST(CablePlant, WithoutFrictionDampingOrMotorTheEnergyIsConserved) {
  CablePlantParams p;
  p.N = 8;
  p.mu = 0.0;
  p.zeta_c = 0.0;
  p.b_m = 0.0;
  p.b_o = 0.0;
  p.Kp = p.Ki = p.Kd = 0.0;
  p.k_L = 0.05;
  const CablePlant plant(p, {});
  std::vector<double> y = plant.initial_state();
  y[plant.output_rate_index()] = 2.0;  // kick the output: waves run along the cables
  y[CablePlant::kMotorRate] = -1.0;
  const double e0 = plant.mechanical_energy(y.data());
  CvodeSettings s;
  s.rtol = 1e-10;
  s.atol = 1e-12;
  s.max_order = 5;
  CvodeIntegrator integrator(plant, 0.0, y, s);
  for (int k = 1; k <= 20; ++k) {
    integrator.advance_to(0.001 * k);
    const double e = plant.mechanical_energy(integrator.state().data());
    EXPECT_NEAR(e, e0, 1e-6 * e0) << "t = " << 0.001 * k;
  }
  // The tension floor was never approached, so the quadratic potential was exact.
  const PlantOutputs out = plant.outputs(integrator.time(), integrator.state().data());
  EXPECT_GT(std::min(out.tension_A_motor, out.tension_B_output), 1.0);
}

TEST(CablePlant, AMotorHeldStillAtRestStaysAtRest) {
  for (FrictionLaw law : {FrictionLaw::smooth_coulomb, FrictionLaw::lugre}) {
    CablePlantParams p;
    p.friction = law;
    p.k_L = 0.1;
    p.visco_alpha = 0.5;
    p.visco_tau = 2.0;
    const CablePlant plant(p, {});  // zero command
    const std::vector<double> y0 = plant.initial_state();
    std::vector<double> ydot(plant.size());
    plant.rhs(0.0, y0.data(), ydot.data());
    // Nothing moves (the Maxwell arms relax, but alike in both cables).
    for (std::size_t i = 0; i < plant.size(); ++i) {
      bool maxwell = false;
      for (std::size_t j = 1; j <= static_cast<std::size_t>(p.N); ++j) {
        maxwell = maxwell || i == plant.maxwell_index(j, 0) || i == plant.maxwell_index(j, 1);
      }
      if (!maxwell) {
        EXPECT_EQ(ydot[i], 0.0) << "state " << i;
      }
    }
    CvodeIntegrator integrator(plant, 0.0, y0, CvodeSettings{});
    integrator.advance_to(5.0);
    EXPECT_LT(std::abs(integrator.state()[plant.output_angle_index()]), 1e-12);
    EXPECT_LT(std::abs(integrator.state()[CablePlant::kMotorAngle]), 1e-12);
  }
}

TEST(CablePlant, ParametersAreValidatedByName) {
  CablePlantParams p;
  p.mu = -0.1;
  try {
    p.validate();
    FAIL();
  } catch (const DataError& e) {
    EXPECT_STREQ(e.what(), "plant.mu: must be >= 0, got -0.1");
  }
  p = CablePlantParams{};
  p.N = 1;
  EXPECT_THROW(p.validate(), DataError);
  p = CablePlantParams{};
  p.visco_alpha = 1.0;  // without a time constant
  EXPECT_THROW(p.validate(), DataError);
  EXPECT_THROW((void)parse_friction_law("viscous", "plant.friction"), DataError);
}

TEST(CablePlant, PretensionRelaxesToItsLongTermValue) {
  // Cables held still: the Maxwell arms decay with τ, T -> T0 / (1 + α) (closed form of the
  // standard linear solid under constant strain).
  CablePlantParams p;
  p.N = 3;
  p.visco_alpha = 1.0;
  p.visco_tau = 0.5;
  p.mu = 0.0;
  const CablePlant plant(p, {});
  CvodeIntegrator integrator(plant, 0.0, plant.initial_state(), CvodeSettings{});
  integrator.advance_to(1.0);
  const PlantOutputs out = plant.outputs(1.0, integrator.state().data());
  const double expected = p.T0 / 2.0 + (p.T0 - p.T0 / 2.0) * std::exp(-1.0 / 0.5);
  EXPECT_NEAR(out.tension_A_motor, expected, 1e-4 * p.T0);
}

}  // namespace
}  // namespace cablelash
