// The `simulate` subcommand: integrate the cable-conduit plant and write a device-like log.
#include <iostream>
#include <memory>

#include "cablelash/core/error.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/plant/simulate.hpp"
#include "commands.hpp"
#include "cli_common.hpp"

namespace cablelash::cli {

namespace {

struct SimulateOptions {
  SimulateRequest request;
  AngleUnit angle_units = AngleUnit::deg;
  double duration = 0.0;
  double rate = 0.0;
  bool quiet = false;
};

const FlagNames kFlags{{"command_file", "--command"}, {"trajectory", "--trajectory"}, {"duration_s", "--duration"},
                       {"rate_hz", "--rate"},          {"overrides", "--set"},
                       {"max_memory_bytes", "--max-memory"}};

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto opt = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Integrate the cable-conduit plant (CVODE) for a motor command and write a log like a "
      "device's: t, command, measured motor and output angles (and with --truth the true "
      "states and cable end tensions), plus <log>.meta.json with the scenario and solver "
      "statistics");
  cmd->add_option("--scenario", opt->request.scenario,
                  "Bundled scenario (laprotek, polymer) or a scenario JSON file")
      ->capture_default_str();
  auto* command = cmd->add_option("--command", opt->request.command_file,
                                  "CSV with the motor command (columns --time-col, --command-col)");
  cmd->add_option("--time-col", opt->request.time_column, "Time column of --command [s]")
      ->capture_default_str();
  cmd->add_option("--command-col", opt->request.command_column, "Command column of --command")
      ->capture_default_str();
  auto* trajectory = cmd->add_option(
      "--trajectory", opt->request.trajectory,
      "Motor command as a trajectory spec, e.g. sine:amp=10,freq=0.1 (default: the scenario's)");
  command->excludes(trajectory);
  cmd->add_option("--duration", opt->duration,
                  "Simulated time [s] (default: the scenario's, or the end of --command)")
      ->check(positive());
  cmd->add_option("--rate", opt->rate, "Log sample rate [Hz] (default: the scenario's)")
      ->check(positive());
  cmd->add_option("--set", opt->request.overrides,
                  "Override any scenario key (docs/scenario-keys.md), e.g. --set plant.mu=0.2 --set solver.rtol=1e-8");
  cmd->add_flag("--truth", opt->request.truth,
                "Also log the true states, rates, cable end tensions and motor torque");
  add_angle_units_option(*cmd, opt->angle_units, "Angle unit of the files and --trajectory");
  add_output_option(*cmd, opt->request.output, "Log CSV");
  cmd->add_option("--meta", opt->request.metadata,
                  "Metadata JSON (default: <output>.meta.json; none for stdout or a device)");
  add_max_memory_option(*cmd, opt->request.max_memory_bytes);
  add_quiet_flag(*cmd, opt->quiet);

  cmd->callback([opt, cmd]() { run_with_flags(kFlags, [&] {
    SimulateRequest request = opt->request;
    request.radians = opt->angle_units == AngleUnit::rad;
    if (cmd->count("--duration") > 0) request.duration_s = opt->duration;
    if (cmd->count("--rate") > 0) request.rate_hz = opt->rate;
    std::vector<NamedPath> outputs{{request.output, "-o"}};
    if (!request.metadata.empty()) outputs.push_back({request.metadata, "--meta"});
    else outputs.push_back({beside(request.output, ".meta.json"), "the metadata (-o + .meta.json)"});
    require_separate_files({{request.scenario, "--scenario"}, {request.command_file, "--command"}}, outputs);
    const SimulateReport report = run_simulate(request);
    if (!opt->quiet) {
      const CvodeStats& s = report.log.stats;
      std::cerr << "simulate: " << report.log.t.size() << " samples to " << request.output << " ("
                << report.log.states << " states, " << s.steps << " steps, " << s.rhs_evals
                << " RHS and " << s.jac_evals << " Jacobian evaluations, " << report.log.wall_time_s
                << " s)";
      if (!report.metadata_path.empty()) std::cerr << "; metadata " << report.metadata_path;
      std::cerr << "\n";
    }
  }); });
}

}  // namespace cablelash::cli
