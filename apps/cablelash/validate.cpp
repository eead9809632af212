// `cablelash validate`: flags to a ValidateRequest (identify/validate_logs.hpp) through its
// option table (identify/validate_options.hpp), the report to a summary on stderr.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/identify/validate_logs.hpp"
#include "cablelash/identify/validate_options.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "option_cli.hpp"

namespace cablelash::cli {
namespace {

struct ValidateArgs {
  ValidateRequest request;
  bool quiet = false;
};


void run(const ValidateArgs& a) {
  const ValidateReport report = run_validate(a.request);
  if (!a.quiet) {
    std::cerr << validate_summary(report);
    for (const std::string& w : report.warnings) std::cerr << "cablelash validate: warning: " << w << "\n";
  }
}

}  // namespace

void add_validate_command(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  CLI::App* cmd = app.add_subcommand(
      "validate", "Score identified parameters on logs they were not fitted on (rms, max, per cycle), or --cross");
  cmd->footer("Examples:\n  cablelash validate --params fits/data_1_1.params.json data_1_5.csv -o v.json --table v.csv\n"
              "  cablelash validate --cross data_1_*.csv --input-col 'Tendon Disp.' --output-col 'Angle x' "
              "--input-units mm -o cross.json --table cross.csv");
  add_table_options(*cmd, validate_options(), args->request, {{"--quiet", &args->quiet}});
  cmd->callback([args] {
    static const FlagNames flags = table_flag_names(validate_options());
    run_with_flags(flags, [&] { run(*args); });
  });
}

}  // namespace cablelash::cli
