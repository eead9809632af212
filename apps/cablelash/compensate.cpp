// `cablelash compensate`: flags to a CompensateRequest (io/compensate.hpp) through its option
// table (io/compensate_options.hpp), the report to a message.
#include <iostream>
#include <memory>
#include <string>

#include "cablelash/core/format.hpp"
#include "cablelash/io/compensate.hpp"
#include "cablelash/io/compensate_options.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "option_cli.hpp"

namespace cablelash::cli {

namespace {

struct CompensateArgs {
  CompensateRequest request;
  bool quiet = false;
};

void run(const CompensateArgs& a, const CLI::App& cmd) {
  check_compensate_usage(a.request, [&](const std::string& flag) { return cmd.count(flag) > 0; });
  const CompensateReport report = run_compensate(a.request);
  if (!a.quiet && a.request.output != "-")
    std::cerr << "cablelash compensate: " << report.samples << " samples, " << report.settings << " -> "
              << quote_for_message(a.request.output, 200) << "\n";
}

}  // namespace

void add_compensate_command(CLI::App& app) {
  auto args = std::make_shared<CompensateArgs>();
  CLI::App* cmd = app.add_subcommand("compensate", "Motor command from a desired output through a backlash inverse");
  cmd->footer(
      "Examples:\n"
      "  cablelash compensate --trajectory 'sine:amp=10,freq=0.1' --duration 30 --params params.json "
      "--inverse smooth --zeta 1 --omega 50 -o command.csv\n"
      "  cablelash compensate --desired wanted.csv --time-col 'Time' --value-col 'Angle x' "
      "--m 1 --c-r 2.4 --c-l -2.4 --inverse exact\n"
      "Trajectory terms (joined by '+'): sine:amp,freq[,phase,offset]  "
      "trapezoid:amp,start,end[,ramp]  chirp:amp,f0,f1,duration[,phase]");
  add_table_options(*cmd, compensate_options(), args->request, {{"--quiet", &args->quiet}});
  cmd->callback([args, cmd] {
    static const FlagNames flags = table_flag_names(compensate_options());
    run_with_flags(flags, [&] { run(*args, *cmd); });
  });
}

}  // namespace cablelash::cli
