// The backlash plant's drift in the adaptive loop (adaptive.hpp): the relaxing pretension.
#include "cablelash/eval/adaptive.hpp"

#include <cmath>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

BacklashDrift BacklashDrift::relaxation_of(const CablePlantParams& plant, double reference_s) {
  BacklashDrift d;
  d.kind = plant.visco_alpha > 0.0 && plant.visco_tau > 0.0 ? Kind::relaxation : Kind::none;
  d.alpha = plant.visco_alpha;
  d.tau_s = plant.visco_tau;
  d.reference_s = reference_s;
  return d;
}

void BacklashDrift::validate() const {
  if (kind == Kind::none) return;
  if (!(std::isfinite(alpha) && alpha >= 0.0)) throw DataError("drift: alpha: must be >= 0, got " + message_number(alpha));
  if (!(std::isfinite(tau_s) && tau_s > 0.0)) throw DataError("drift: tau_s: must be > 0, got " + message_number(tau_s));
  if (!(std::isfinite(reference_s) && reference_s >= 0.0))
    throw DataError("drift: reference_s: must be >= 0, got " + message_number(reference_s));
  if (!(std::isfinite(step_s) && step_s > 0.0)) throw DataError("drift: step_s: must be > 0, got " + message_number(step_s));
}

BacklashParams BacklashDrift::at(const BacklashParams& reference, double t) const {
  if (kind == Kind::none) return reference;
  auto tension = [this](double time) { return (1.0 + alpha * std::exp(-time / tau_s)) / (1.0 + alpha); };
  const double scale = tension(t) / tension(reference_s);
  const double mid = 0.5 * (reference.c_r + reference.c_l);
  return {reference.m, mid + (reference.c_r - mid) * scale, mid + (reference.c_l - mid) * scale};
}

}  // namespace cablelash
