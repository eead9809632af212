#pragma once
// The offset observer of the closed loop (--offset-observer tau=S): a slow causal estimate
// d̂ of (measured output − model output) subtracted from the desired output the inverse is
// given, so the loop cancels a constant offset between the model and the plant (the rest
// angle of a device that moved between sessions). It is the loop's version of validate's
// --offset track.
//
// Each sample k: the residual e_k = u_k − M(θ_k), u_k the plant's output, θ_k the drive's
// measured position (the motor angle, the servo's or the identified actuator's position)
// and M the inverse's own model run over it (from the state evaluate's model plant starts
// in). A first-order low-pass, exact for a constant input over each sample interval:
//   d̂ ← d̂ + (1 − exp(−(t_{k+1} − t_k)/τ)) (e_k − d̂),  d̂ = 0 at the start.
// The inverse's desired output is r_k = u_d,k − d̂, with d̂ held over update intervals of
// τ/10 (at least one sample) and taken from the samples before the interval: causal, and
// a constant offset D leaves the error −D exp(−(t_j − t_0)/τ) over the interval starting at
// t_j (the filter's step response).
// With no offset (the plant is the inverse's own model) e_k is 0 to the bit and the loop
// is the fixed inverse's.
//
// How it runs: the inverse and the plants are whole-series functions (evaluation.hpp), all
// causal, so each update interval re-runs the loop over the whole run with the commands
// decided so far and the current estimate after them; the samples of the interval are then
// final. Cost: (run length / (τ/10)) runs, e.g. 300 runs for 30 s at τ = 1 s.
#include <string>
#include <vector>

#include "cablelash/core/inverse.hpp"

namespace cablelash {

struct EvaluationSetup;

struct OffsetObserver {
  double tau_s = 1.0;  //!< [s] the low-pass's time constant, finite, > 0

  /// "tau=S" (keys: tau, required). UsageError naming --offset-observer otherwise.
  [[nodiscard]] static OffsetObserver parse(const std::string& spec);
  [[nodiscard]] std::string describe() const;  //!< "tau=S"
  /// [s] how often the inverse takes a new estimate: tau/10.
  [[nodiscard]] double update_interval_s() const noexcept { return tau_s / 10.0; }
  void validate() const;  //!< DataError naming offset_observer.tau_s
};

/// The observer loop's command and the estimate each sample's command was made with.
struct ObservedCommand {
  std::vector<double> v_deg;     //!< [input unit] the command at setup.t
  std::vector<double> estimate;  //!< [output unit] d̂ in use at each sample
};

/// The loop above for `setup` (validated; setup.offset_observer set) and `inverse`.
[[nodiscard]] ObservedCommand observed_command(const EvaluationSetup& setup, const InverseOptions& inverse);

}  // namespace cablelash
