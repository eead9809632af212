#pragma once
// The inverse's flags as `compensate` defines them (--inverse, --k, --zeta, --omega,
// --dead-band, --rate-from): one definition for compensate and export, so both refuse a bad setting
// with the same message and exit code.
#include <string>

#include <CLI/CLI.hpp>

#include "cablelash/core/inverse.hpp"
#include "cli_common.hpp"

namespace cablelash::cli {

/// Adds the flags; `kind` receives --inverse's name (parse_inverse_kind turns it into o.kind).
inline void add_inverse_options(CLI::App& cmd, std::string& kind, InverseOptions& o) {
  cmd.add_option("--inverse", kind, "none | exact | zhou | smooth")
      ->check(CLI::IsMember({"none", "exact", "zhou", "smooth"}))
      ->capture_default_str();
  cmd.add_option("--k", o.k, "zhou: gain on the desired rate [s / output unit]")
      ->check(positive())
      ->capture_default_str();
  cmd.add_option("--zeta", o.zeta, "smooth: filter damping ratio [-]")->check(positive())->capture_default_str();
  cmd.add_option("--omega", o.omega, "smooth: filter natural frequency [rad/s]")
      ->check(positive())
      ->capture_default_str();
  cmd.add_option("--dead-band", o.dead_band, "|change of u_d| at or below this counts as still")
      ->check(non_negative())
      ->capture_default_str();
}

/// --rate-from: where a rate-dependent PI's inverse takes its thresholds' rate.
inline void add_rate_from_option(CLI::App& cmd, std::string& rate_from) {
  cmd.add_option("--rate-from", rate_from, "rate-dependent PI only: its inverse takes the thresholds' rate from the "
                                              "desired output (default: smooth, the better behind a real actuator) | "
                                              "command (its own command's: exact on the model, steps behind a servo)")
      ->check(CLI::IsMember({"desired", "command"}));
}

}  // namespace cablelash::cli
