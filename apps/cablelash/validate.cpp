// `cablelash validate`: flags to a ValidateRequest (identify/validate_logs.hpp), the report
// to a summary on stderr.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/identify/validate_logs.hpp"
#include "cablelash/io/output_set.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

namespace cablelash::cli {
namespace {

struct ValidateArgs {
  ValidateRequest request;
  std::string input_units, output_units;
  bool quiet = false;
};

const FlagNames kFlags{{"params_file", "--params"},      {"logs", "LOG"},
                       {"input_column", "--input-col"},  {"output_column", "--output-col"},
                       {"time_column", "--time-col"},    {"sample_rate_hz", "--sample-rate"},
                       {"from_s", "--from"},             {"to_s", "--to"},
                       {"method", "--method"},           {"loss", "--loss"},
                       {"moving.window_s", "--moving-window"}, {"moving.threshold", "--moving-threshold"}};

void run(ValidateArgs& a) {
  ValidateRequest q = a.request;
  if (q.cross && !q.params_file.empty()) throw UsageError("--params and --cross exclude each other: give one");
  if (!q.cross && q.params_file.empty()) throw UsageError("give --params P.json (the model to score) or --cross");
  if (q.cross) {
    if (q.logs.size() < 2) throw UsageError("--cross: give at least two logs");
    if (q.read.input_column.empty() || q.read.output_column.empty())
      throw UsageError("--cross: give --input-col and --output-col (the logs are fitted here)");
    q.read.input_unit = a.input_units.empty() ? "deg" : a.input_units;
    q.read.output_unit = a.output_units.empty() ? "deg" : a.output_units;
  } else if (!a.input_units.empty() || !a.output_units.empty()) {
    throw UsageError("--input-units/--output-units: the params file's units are used; they are for --cross");
  }
  OutputSet declared;  // checked before the work; run_validate writes its own
  for (const std::string& log : q.logs) declared.add_input(log, "the input");
  declared.add_input(q.params_file, "--params");
  declared.declare(q.output, "-o");
  declared.declare(q.table, "--table");
  declared.check();
  const ValidateReport report = run_validate(q);
  if (!a.quiet) {
    std::cerr << validate_summary(report);
    for (const std::string& w : report.warnings) std::cerr << "cablelash validate: warning: " << w << "\n";
  }
}

}  // namespace

void add_validate_command(CLI::App& app) {
  auto args = std::make_shared<ValidateArgs>();
  ValidateRequest& q = args->request;
  CLI::App* cmd = app.add_subcommand(
      "validate", "Score identified parameters on logs they were not fitted on (rms, max, per cycle), or --cross");
  cmd->footer("Examples:\n  cablelash validate --params fits/data_1_1.params.json data_1_5.csv -o v.json --table v.csv\n"
              "  cablelash validate --cross data_1_*.csv --input-col 'Tendon Disp.' --output-col 'Angle x' "
              "--input-units mm -o cross.json --table cross.csv");
  cmd->add_option("logs", q.logs, "Logged CSV(s) to score on")->required();
  cmd->add_option("--params", q.params_file, "Parameter file to score (from identify)");
  cmd->add_flag("--cross", q.cross, "Fit each log and score each fit on every log (a matrix)");
  cmd->add_option("--input-col", q.read.input_column, "Input column (default: the params file's)");
  cmd->add_option("--output-col", q.read.output_column, "Output column (default: the params file's)");
  cmd->add_option("--time-col", q.read.time_column, "Time column [s] (default: the params file's, or time/t)");
  cmd->add_option("--sample-rate", q.read.sample_rate_hz, "Uniform rate [Hz] when the log has no time column")
      ->check(positive());
  cmd->add_option("--from", q.read.from_s, "Use the rows with time >= this [s]")->check(finite());
  cmd->add_option("--to", q.read.to_s, "Use the rows with time < this [s]")->check(finite());
  cmd->add_option("--method", q.read.method, "--cross: batch | output-error | rls | windowed")
      ->check(CLI::IsMember({"batch", "output-error", "rls", "windowed"}))
      ->capture_default_str();
  cmd->add_option("--loss", q.read.loss, "--cross: robust loss none | huber:DELTA | cauchy:DELTA")
      ->capture_default_str();
  cmd->add_option("--input-units", args->input_units, "--cross: unit of the input column (recorded; default deg)");
  cmd->add_option("--output-units", args->output_units, "--cross: unit of the output column (recorded; default deg)");
  add_output_option(*cmd, q.output, "Validation JSON (every log's scores and cycles; --cross: the matrix)");
  cmd->add_option("--table", q.table, "CSV: one row per cycle of each log, or --cross's matrix");
  cmd->add_option("--threads", q.threads, "Worker threads (0: all cores); results do not depend on it");
  add_quiet_flag(*cmd, args->quiet);
  cmd->callback([args] { run_with_flags(kFlags, [&] { run(*args); }); });
}

}  // namespace cablelash::cli
