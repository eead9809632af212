// The closed form of cable_backlash.hpp.
#include "cablelash/plant/cable_backlash.hpp"

#include <cmath>
#include <numbers>

namespace cablelash {

BacklashParams cable_backlash_deg(const CablePlantParams& p) {
  const double stiffness = p.viscoelastic() ? p.EA * (1.0 + p.visco_alpha) : p.EA;  // [N] at a reversal
  const double stretch = 2.0 * p.T0 * p.L * std::tanh(0.5 * p.mu * p.Phi) / stiffness;  // [m] at the motor end
  const double width_deg = stretch / p.r_m * 180.0 / std::numbers::pi;  // [deg] of motor angle
  BacklashParams b;
  b.m = p.r_m / p.r_o;
  b.c_r = 0.5 * width_deg;
  b.c_l = -0.5 * width_deg;
  return b;
}

BacklashParams cable_backlash_relaxed_deg(const CablePlantParams& p) {
  CablePlantParams relaxed = p;
  if (p.viscoelastic()) relaxed.T0 = p.T0 / (1.0 + p.visco_alpha);  // the band is linear in T0
  return cable_backlash_deg(relaxed);
}

}  // namespace cablelash
