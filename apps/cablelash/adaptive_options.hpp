#pragma once
// `evaluate`'s adaptive flags onto the AdaptiveRequest: online RLS in the loop (--adaptive rls), its initial
// estimate, forgetting and update rate, the drifting backlash plant, the per-cycle errors.
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/eval/adaptive_request.hpp"
#include "validators.hpp"

namespace cablelash::cli {

/// The request the flags fill (lib/eval/adaptive_request.hpp).
using AdaptiveArgs = AdaptiveRequest;

/// The options `evaluate` and `sweep` share (the forgetting factor is one value for
/// evaluate, the λ axis for sweep; each adds its own).
inline void add_adaptive_loop_options(CLI::App* cmd, AdaptiveArgs& a) {
  cmd->add_option("--adaptive", a.mode, "none (the fixed inverse of --params) | rls (online RLS updates the "
                                        "inverse's m, c_r, c_l, or a PI's weights, g, d, from the quantized encoders)")
      ->check(CLI::IsMember({"none", "rls"}))->capture_default_str();
  auto* file = cmd->add_option("--initial-params", a.initial_params, "rls: initial estimate from a params JSON "
                                                                     "(default: --params; a PI: of the same thresholds)");
  auto* guess = cmd->add_option("--initial-guess", a.initial_guess, "rls: initial estimate m,c_r,c_l [-, deg, deg]");
  file->excludes(guess);
  guess->excludes(file);
  cmd->add_option("--update-rate", a.options.update_rate_hz, "rls: estimates offered to the inverse per second [Hz]")
      ->check(positive())->capture_default_str();
  cmd->add_option("--drift", a.drift, "backlash plant: none | relaxation (the plant's backlash shrinks with the "
                                      "scenario's relaxing pretension, visco_alpha / visco_tau)")
      ->check(CLI::IsMember({"none", "relaxation"}))->capture_default_str();
  cmd->add_option("--drift-reference", a.drift_reference_s, "relaxation: time at which the plant's backlash is "
                                                            "--params' [s]")->check(non_negative())
      ->capture_default_str();
}

inline void add_adaptive_options(CLI::App* cmd, AdaptiveArgs& a) {
  add_adaptive_loop_options(cmd, a);
  cmd->add_option("--forgetting", a.options.forgetting, "rls: forgetting factor per update, in (0, 1]")
      ->check(in_range(1e-6, 1.0))->capture_default_str();
  cmd->add_option("--estimates", a.estimates, "rls: estimates over time CSV (default: <output>.estimates.csv)");
  cmd->add_option("--cycle", a.cycle_s, "maximum error per cycle of this period in the metrics [s]")->check(positive());
}

}  // namespace cablelash::cli
