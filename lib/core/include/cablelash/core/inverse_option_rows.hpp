#pragma once
// The inverse's options as rows of a command's option table (core/option_table.hpp):
// --inverse, --k, --zeta, --omega, --dead-band and --rate-from, one declaration for every
// command that takes an inverse (compensate, export; evaluate and sweep next), so each
// refuses a bad setting with the same message.
#include <functional>
#include <string>

#include "cablelash/core/inverse.hpp"
#include "cablelash/core/option_table.hpp"

namespace cablelash {

/// The rows of the InverseOptions `inv(request)` reaches.
template <class R>
OptionTable<R> inverse_option_rows(std::function<InverseOptions&(R&)> inv) {
  OptionTable<R> rows;
  rows.push_back({.flags = "--inverse", .keyword = "inverse", .fields = {"inverse"},
                  .field = FieldFns<R, std::string>{
                      [inv](R& r, const std::string& name) { inv(r).kind = parse_inverse_kind(name); },
                      [inv](const R& r) -> std::optional<std::string> {
                        return to_string(inv(const_cast<R&>(r)).kind);  // read only
                      }},
                  .help = "none | exact | zhou | smooth",
                  .choices = {"none", "exact", "zhou", "smooth"}});
  rows.push_back({.flags = "--k", .keyword = "k", .fields = {"k"},
                  .field = FieldRef<R, double>([inv](R& r) -> double& { return inv(r).k; }), .unit = "s/output unit",
                  .help = "zhou: gain on the desired rate [s / output unit]", .check = OptionCheck::positive});
  rows.push_back({.flags = "--zeta", .keyword = "zeta", .fields = {"zeta"},
                  .field = FieldRef<R, double>([inv](R& r) -> double& { return inv(r).zeta; }), .unit = "-",
                  .help = "smooth: filter damping ratio [-]", .check = OptionCheck::positive});
  rows.push_back({.flags = "--omega", .keyword = "omega", .fields = {"omega"},
                  .field = FieldRef<R, double>([inv](R& r) -> double& { return inv(r).omega; }), .unit = "rad/s",
                  .help = "smooth: filter natural frequency [rad/s]", .check = OptionCheck::positive});
  rows.push_back({.flags = "--dead-band", .keyword = "dead_band", .fields = {"dead_band"},
                  .field = FieldRef<R, double>([inv](R& r) -> double& { return inv(r).dead_band; }),
                  .unit = "output unit", .help = "|change of u_d| at or below this counts as still",
                  .check = OptionCheck::non_negative});
  return rows;
}

/// --rate-from: where a rate-dependent PI's inverse takes its thresholds' rate ("" = the default).
template <class R>
OptionRow<R> rate_from_option_row(FieldRef<R, std::string> field) {
  return {.flags = "--rate-from", .keyword = "rate_from", .fields = {"rate_from"}, .field = std::move(field),
          .help = "rate-dependent PI only: its inverse takes the thresholds' rate from the desired output (default: "
                  "smooth, the better behind a real actuator) | command (its own command's: exact on the model, "
                  "steps behind a servo)",
          .choices = {"desired", "command"}, .show_default = false};
}

}  // namespace cablelash
