#pragma once
// The backlash a cable plant shows between its motor angle and its output angle, in closed
// form from the plant's parameters: what `--plant cable` is compared with before it runs
// under an identified backlash (issue 15, docs/plant.md "The cable plant's own backlash").
#include "cablelash/core/backlash.hpp"
#include "cablelash/plant/cable_plant.hpp"

namespace cablelash {

/// B(m, c_r, c_l) of the pull-pull cable pair, in degrees of motor and output angle.
/// While both cables slide their stretch is constant, so the output follows the motor at
/// m = r_m / r_o. At a reversal the output stays until the capstan tension profile of each
/// cable has turned over from the motor end to the output end: from T' e^{±μΦ(1−s/L)} to
/// T' e^{∓μΦ(1−s/L)}, with T' = T0 μΦ / sinh(μΦ) (the loop keeps its mean stretch). The
/// motor end travels the change of stretch, ∫ 2 T' sinh(μΦ(1−s/L)) / EA ds =
/// 2 T0 L tanh(μΦ/2) / EA, so the width is that over r_m, centred (the plant is
/// mirror-symmetric): c_r = −c_l.
/// Exact for the elastic cable without a load spring (laprotek: 3.832 deg against 3.833
/// identified on its simulated log). A viscoelastic cable (visco_alpha, visco_tau) answers a
/// reversal with its instantaneous stiffness EA (1 + α), and its band then shrinks as the
/// pretension relaxes: the width here is the band at the start. A load spring k_L moves the
/// band's centre with the output angle; it is not modelled here.
[[nodiscard]] BacklashParams cable_backlash_deg(const CablePlantParams& plant);

/// The same band with the pretension fully relaxed, T0 / (1 + visco_alpha) (the cable
/// plant's T0_inf), reversals still at the instantaneous stiffness: where a viscoelastic
/// cable's band ends up (polymer: 19.5 deg against 39.0 at the start; its bundled log's
/// 240 s identify to 23.8, between). The start's band for an elastic cable.
[[nodiscard]] BacklashParams cable_backlash_relaxed_deg(const CablePlantParams& plant);

}  // namespace cablelash
