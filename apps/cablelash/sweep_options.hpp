#pragma once
// The summary options `sweep` and `merge` share: the objective and the actuator limits.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "cablelash/eval/sweep.hpp"
#include "cli_common.hpp"

namespace cablelash::cli {

struct ObjectiveArgs {
  std::string summary;
  std::string objective = "max";
  std::string over_plants;  //!< "" (not given): worst
  std::optional<double> max_saturation_fraction, max_rate, max_torque;

  [[nodiscard]] SweepObjective objective_value() const {
    SweepObjective o;
    o.rms = objective == "rms";
    o.mean_over_plants = over_plants == "mean";
    o.max_saturation_fraction = max_saturation_fraction;
    o.max_rate_deg_s = max_rate;
    o.max_torque_Nm = max_torque;
    o.validate();
    return o;
  }
};

inline void add_objective_options(CLI::App* cmd, ObjectiveArgs& a) {
  cmd->add_option("--summary", a.summary, "summary JSON: best (zeta, omega), baselines, improvement ratios");
  cmd->add_option("--objective", a.objective, "what best minimizes: max | rms (tracking error)")
      ->check(CLI::IsMember({"max", "rms"}))->capture_default_str();
  cmd->add_option("--objective-over-plants", a.over_plants, "--plant params:A.json,params:B.json,...: a grid point's "
                  "objective is the worst plant's or the mean over them: worst | mean")
      ->check(CLI::IsMember({"worst", "mean"}))->default_str("worst");
  cmd->add_option("--max-saturation-fraction", a.max_saturation_fraction,
                  "best must saturate the motor on at most this share of the window [-]")->check(in_range(0.0, 1.0));
  cmd->add_option("--max-rate", a.max_rate, "best must keep the drive's rate below this [input unit/s: deg/s, mm/s]")->check(non_negative());
  cmd->add_option("--max-torque", a.max_torque, "best must keep the motor torque below this [N m]")
      ->check(non_negative());
}

}  // namespace cablelash::cli
