#pragma once
// The flags `evaluate` and `sweep` share onto their ClosedLoopRequest (lib/eval): the
// identified model, the scenario, the desired output, the plant and its window. The
// request is built into an EvaluationSetup by build_closed_loop, for Python too.
#include <string>

#include <CLI/CLI.hpp>

#include "cablelash/eval/closed_loop_request.hpp"
#include "cli_common.hpp"

namespace cablelash::cli {

/// The request the flags fill (lib/eval/closed_loop_request.hpp).
using ClosedLoopArgs = ClosedLoopRequest;

inline const FlagNames kClosedLoopFlags{{"inverse", "--inverse"}, {"k", "--k"},           {"zeta", "--zeta"},
                                        {"omega", "--omega"},     {"dead_band", "--dead-band"},
                                        {"duration", "--duration"}, {"duration_s", "--duration"},
                                        {"rate", "--rate"},       {"rate_hz", "--rate"},      {"settle_s", "--settle"},
                                        {"resume", "--resume"},   {"max_evaluations", "--refine-evals"},
                                        {"max_saturation_fraction", "--max-saturation-fraction"},
                                        {"max_rate_deg_s", "--max-rate"}, {"max_torque_Nm", "--max-torque"},
                                        {"actuator_model", "--actuator"}, {"overrides", "--set"},
                                        {"max_memory_bytes", "--max-memory"}, {"servo", "--servo"},
                                        {"load", "--load"},       {"load_inertia", "--load-inertia"},
                                        {"coulomb_torque", "--coulomb-torque"}, {"integrator", "--integrator"},
                                        {"switch_steps", "--switch-steps"},
                                        {"offset_observer", "--offset-observer"}, {"trajectory", "--trajectory"}};

/// --allow-mismatch lets the cable plant run under params it does not match; without a
/// cable plant it would do nothing, silently: refused (exit 2) instead.
inline void require_cable_for_allow_mismatch(bool allow_mismatch, bool cable_plant) {
  if (allow_mismatch && !cable_plant)
    throw UsageError("--allow-mismatch: only with the cable plant (--plant cable, or sweep's --confirm-plant cable), "
                     "whose check against --params it overrides; the backlash and params: plants run the params' own "
                     "model and have nothing to mismatch");
}

/// --plant's help: evaluate takes one plant, sweep a list of params: plants.
inline constexpr const char* kPlantHelp =
    "backlash: the actuator + the params' own model (a backlash B, or the PI of a PI file), fast | cable: the "
    "scenario's cable (CVODE) | params:FILE: the actuator + the model of another params file (backlash, PI or rate "
    "PI, the same units as --params)";
inline constexpr const char* kSweepPlantHelp =
    "backlash: the actuator + the params' own model (a backlash B, or the PI of a PI file), fast | cable: the "
    "scenario's cable (CVODE) | params:A.json[,params:B.json,...]: every run on the actuator + each file's model "
    "(backlash, PI or rate PI, the same units as --params), chosen by --objective-over-plants";

inline void add_closed_loop_options(CLI::App* cmd, ClosedLoopArgs& a, const std::string& default_plant,
                                    const char* plant_help = kPlantHelp) {
  a.plant = default_plant;
  cmd->add_option("--params", a.params_file, "identified params JSON (from identify: a backlash, a PI or a rate PI): the "
                                             "inverse's model and the model plant's, in its own units")->required();
  cmd->add_option("--scenario", a.scenario, "bundled scenario name or scenario JSON: the actuator (and the cable "
                                            "for --plant cable); default laprotek (said on stderr)");
  cmd->add_option("--servo", a.servo, "backlash plant: a position servo in the params' input unit in place of the "
                                      "scenario's motor: ideal | bandwidth=HZ[,zeta=Z,rate=R,accel=A]");
  cmd->add_option("--set", a.overrides, "override a scenario key, e.g. --set plant.tau_max=0.4");
  auto* traj = cmd->add_option("--trajectory", a.trajectory, "desired output as a trajectory spec [the params' output unit]");
  auto* file = cmd->add_option("--desired", a.desired_file, "CSV with the desired output");
  traj->excludes(file);
  file->excludes(traj);
  cmd->add_option("--time-col", a.time_col, "time column of --desired [s]")->capture_default_str();
  cmd->add_option("--value-col", a.value_col, "desired-output column of --desired [the params' output unit]")->capture_default_str();
  cmd->add_option("--duration", a.duration_s, "--trajectory: run length [s] (default: the scenario's)")
      ->check(positive());
  cmd->add_option("--rate", a.rate_hz, "--trajectory: command sample rate [Hz]")->check(positive())
      ->capture_default_str();
  cmd->add_option("--settle", a.settle_s, "metrics count from this time on [s]")->check(non_negative())
      ->capture_default_str();
  cmd->add_option("--plant", a.plant, plant_help)->capture_default_str();
  cmd->add_option("--rate-from", a.rate_from, "rate-dependent PI only: its inverse takes the thresholds' rate from the "
                                              "desired output (default: smooth, the better behind a real actuator) | "
                                              "command (its own command's: exact on the model, steps behind a servo)")
      ->check(CLI::IsMember({"desired", "command"}));
  cmd->add_option("--load", a.load, "backlash plant: what the cable puts on the motor: cable (inertia and "
                                    "friction torque estimated from the scenario's cable) | none")
      ->check(CLI::IsMember({"cable", "none"}))->capture_default_str();
  cmd->add_option("--load-inertia", a.load_inertia, "backlash plant: equivalent load inertia [kg m^2] "
                                                    "(overrides --load's)")->check(non_negative());
  cmd->add_option("--coulomb-torque", a.coulomb_torque, "backlash plant: cable friction torque while sliding "
                                                        "[N m] (overrides --load's)")->check(non_negative());
  cmd->add_option("--integrator", a.integrator, "backlash plant: exponential (exact between switches) | rk4")
      ->check(CLI::IsMember({"exponential", "rk4"}))->capture_default_str();
  cmd->add_option("--switch-steps", a.switch_steps, "backlash plant: RK4 steps over a sub-step with a switch "
                                                    "(rk4: over every sub-step)")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  add_max_memory_option(*cmd, a.max_memory_bytes);
  cmd->add_flag("--allow-mismatch", a.allow_mismatch, "cable plant: run even where the scenario's cable is not the "
                                                      "backlash of --params (m off by > 10 %, width by > 25 %); "
                                                      "the mismatch is recorded");
  cmd->add_option("--offset-observer", a.offset_observer,
                  "tau=SECONDS: subtract from the inverse's desired output a first-order low-pass (time constant "
                  "tau) of the measured output less the model's output over the drive's position, so the loop "
                  "cancels a constant offset between the model and the plant (docs/adaptive.md); not with "
                  "--adaptive rls or --drift");
  cmd->add_option("--actuator", a.actuator_file, "backlash plant: an identified actuator (actuator.json from "
                                                 "identify-actuator) in place of the scenario's motor and load");
}

}  // namespace cablelash::cli
