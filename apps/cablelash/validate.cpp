// `cablelash validate`: flags to a ValidateRequest (identify/validate_logs.hpp), the report
// to a summary on stderr.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/identify/validate_logs.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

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

const FlagNames kValidateFlags{{"params_file", "--params"},      {"logs", "LOG"},
                       {"input_column", "--input-col"},  {"output_column", "--output-col"},
                       {"time_column", "--time-col"},    {"sample_rate_hz", "--sample-rate"},
                       {"from_s", "--from"},             {"to_s", "--to"},
                       {"method", "--method"},           {"loss", "--loss"},
                       {"moving.window_s", "--moving-window"}, {"moving.threshold", "--moving-threshold"},
                       {"offset", "--offset"},           {"model", "--model"},
                       {"operators", "--model"}};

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
  cmd->add_flag("--leave-one-out", q.leave_one_out,
                "Fit the joint --model (pi or pi:rate: one shape, each log its own offset) on all logs but one, "
                "score that one, for every log (a table; mean and worst)");
  cmd->add_option("--model", q.read.model,
                  "--cross, --leave-one-out: the model fitted, backlash | pi[:n=K] | pi:rate[,n=K][,window=S] | auto "
                  "(--leave-one-out: pi or pi:rate)")
      ->capture_default_str();
  cmd->add_option("--offset", q.offset,
                  "fixed (the file's offset) | first:SECONDS (calibrated on the first SECONDS, scored after) | "
                  "track[:SECONDS] (the causal mean of measured - model over the last SECONDS, default one input "
                  "period, scored after the first)")
      ->capture_default_str();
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
  cmd->add_option("--input-units", q.input_unit, "--cross: unit of the input column (recorded; default deg)");
  cmd->add_option("--output-units", q.output_unit, "--cross: unit of the output column (recorded; default deg)");
  add_output_option(*cmd, q.output, "Validation JSON (every log's scores and cycles; --cross: the matrix)");
  cmd->add_option("--table", q.table, "CSV: one row per cycle of each log, or --cross's matrix");
  cmd->add_option("--threads", q.threads, "Worker threads (0: all cores); results do not depend on it");
  add_quiet_flag(*cmd, args->quiet);
  cmd->callback([args] { run_with_flags(kValidateFlags, [&] { run(*args); }); });
}

}  // namespace cablelash::cli
