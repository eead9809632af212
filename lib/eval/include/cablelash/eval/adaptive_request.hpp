#pragma once
// `evaluate`'s and `sweep`'s adaptive options as plain values: online RLS in the loop
// (mode "rls"), its initial estimate, forgetting and update rate, the drifting backlash
// plant, the per-cycle errors. apps/ maps --adaptive, --drift, ... onto it; messages name
// those flags.
#include <optional>
#include <string>

#include "cablelash/eval/adaptive.hpp"
#include "cablelash/eval/evaluation.hpp"

namespace cablelash {

struct AdaptiveRequest {
  std::string mode = "none";        //!< none | rls
  AdaptiveOptions options;          //!< forgetting, update_rate_hz
  std::string initial_params;       //!< rls: initial estimate from a params file ("" = --params)
  std::string initial_guess;        //!< rls: "m,c_r,c_l" [-, deg, deg]
  std::string estimates;            //!< rls: estimates CSV ("" = <output>.estimates.csv)
  std::string drift = "none";       //!< none | relaxation
  double drift_reference_s = 0.0;   //!< [s] relaxation: time at which the plant's backlash is --params'
  std::optional<double> cycle_s;    //!< [s] maximum error per cycle of this period in the metrics

  /// The adaptive loop is needed (RLS, or a drifting plant).
  [[nodiscard]] bool needed() const { return mode == "rls" || drift != "none"; }
};

/// "m,c_r,c_l" -> params; UsageError naming --initial-guess otherwise.
[[nodiscard]] BacklashParams parse_initial_guess(const std::string& text);

/// The plant's drift (--drift), for `scenario`; DataError when it does not relax.
[[nodiscard]] BacklashDrift resolve_drift(const AdaptiveRequest& a, const Scenario& scenario, PlantKind plant);

/// The options resolved against the loop's inputs (the default estimate is `params`, or
/// the PI `inverse_pi` of a PI params file: RLS then estimates its weights, gain, offset).
[[nodiscard]] AdaptiveOptions resolve_adaptive(const AdaptiveRequest& a, const BacklashParams& params,
                                               const std::optional<PiParams>& inverse_pi = std::nullopt);

}  // namespace cablelash
