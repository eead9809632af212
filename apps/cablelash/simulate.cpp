// The `simulate` subcommand: integrate the cable-conduit plant and write a device-like log;
// its flags from its option table (plant/simulate_options.hpp).
#include <iostream>
#include <memory>

#include "cablelash/core/error.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/plant/simulate.hpp"
#include "cablelash/plant/simulate_options.hpp"
#include "commands.hpp"
#include "cli_common.hpp"
#include "option_cli.hpp"

namespace cablelash::cli {

namespace {

struct SimulateArgs {
  SimulateRequest request;
  bool quiet = false;
};

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto opt = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Integrate the cable-conduit plant (CVODE) for a motor command and write a log like a "
      "device's: t, command, measured motor and output angles (and with --truth the true "
      "states and cable end tensions), plus <log>.meta.json with the scenario and solver "
      "statistics");
  add_table_options(*cmd, simulate_options(), opt->request, {{"--quiet", &opt->quiet}});

  cmd->callback([opt]() {
    static const FlagNames flags = table_flag_names(simulate_options());
    run_with_flags(flags, [&] {
      const SimulateRequest& request = opt->request;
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
    });
  });
}

}  // namespace cablelash::cli
