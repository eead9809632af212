// `cablelash identify`: flags to an IdentifyRequest (identify/identify_log.hpp), the
// report to the summary on stderr.
#include <iostream>
#include <memory>
#include <string>

#include "cablelash/core/error.hpp"
#include "cablelash/identify/identify_log.hpp"
#include "cablelash/io/output_set.hpp"
#include "cli_common.hpp"
#include "commands.hpp"

namespace cablelash::cli {
namespace {

struct IdentifyArgs {
  IdentifyRequest request;
  std::string delimiter;
  AngleUnit angle_units = AngleUnit::deg;
  std::string input_units, output_units;  // beyond angles: "mm" of a tendon, say
  std::string old_input_unit, old_output_unit;
  std::string thresholds;  // "a,b,..." of a PI
  bool quiet = false;
};

const FlagNames kFlags{{"time_column", "--time-col"},
                       {"sample_rate_hz", "--sample-rate"},
                       {"method", "--method"},
                       {"model", "--model"},
                       {"holdout", "--holdout"},
                       {"operators", "--model"},
                       {"thresholds", "--thresholds"},
                       {"loss", "--loss"},
                       {"trace_file", "--trace"},
                       {"max_iterations", "--max-iterations"},
                       {"moving.window_s", "--moving-window"},
                       {"moving.threshold", "--moving-threshold"},
                       {"moving.threshold_factor", "--threshold-factor"},
                       {"moving.relative_threshold", "--moving-relative"},
                       {"forgetting", "--forgetting"},
                       {"initial_covariance", "--initial-covariance"},
                       {"reset_trace_floor", "--reset-trace-floor"},
                       {"reset_period_s", "--reset-period"},
                       {"trace_interval_s", "--trace-interval"},
                       {"window_s", "--window"},
                       {"step_s", "--window-step"},
                       {"window_step_s", "--window-step"},
                       {"max_memory_bytes", "--max-memory"}};

void run(IdentifyArgs& a, const CLI::App& cmd) {
  IdentifyRequest request = a.request;
  if (!a.delimiter.empty()) {
    const std::string d = a.delimiter == "tab" || a.delimiter == "\\t" ? "\t" : a.delimiter;
    if (d.size() != 1) throw UsageError("--delimiter: one character (or 'tab'), got \"" + a.delimiter + "\"");
    request.delimiter = d[0];
  }
  // Units: --angle-units for both sides; --input-units/--output-units for other quantities;
  // the old --input-unit/--output-unit still work (with a note).
  request.input_unit = request.output_unit = to_string(a.angle_units);
  if (cmd.count("--input-unit") > 0) request.input_unit = a.old_input_unit;
  if (cmd.count("--output-unit") > 0) request.output_unit = a.old_output_unit;
  if (!a.input_units.empty()) request.input_unit = a.input_units;
  if (!a.output_units.empty()) request.output_unit = a.output_units;
  // Options of one method given with another: an error, as --trace with batch is.
  for (const char* flag : {"--forgetting", "--initial-covariance", "--reset-trace-floor", "--reset-period",
                           "--trace-interval"})
    if (cmd.count(flag) > 0 && request.method != "rls")
      throw UsageError(std::string(flag) + ": is used by --method rls only, not " + request.method);
  for (const char* flag : {"--window", "--window-step"})
    if (cmd.count(flag) > 0 && request.method != "windowed")
      throw UsageError(std::string(flag) + ": is used by --method windowed only, not " + request.method);
  if (!a.thresholds.empty()) {
    if (request.model.rfind("pi", 0) != 0 && request.model != "auto")
      throw UsageError("--thresholds: is used by --model pi or auto only, not " + request.model);
    std::size_t at = 0;
    while (at <= a.thresholds.size()) {
      const std::size_t comma = std::min(a.thresholds.find(',', at), a.thresholds.size());
      const std::string item = a.thresholds.substr(at, comma - at);
      double x = 0.0;
      if (!parse_finite(item, x)) throw UsageError("--thresholds: '" + item + "' is not a number (in \"" + a.thresholds + "\")");
      request.thresholds.push_back(x);
      at = comma + 1;
    }
  }
  require_separate_files({{request.log, "the input"}}, {{request.trace_file, "--trace"}, {request.output, "-o"}});
  const IdentifyReport report = run_identify(request);
  if (!a.quiet) {
    std::cerr << (report.summary.empty() ? identification_summary(report.result, report.source) : report.summary);
    for (const std::string& w : report.warnings) std::cerr << "cablelash identify: warning: " << w << "\n";
  }
}

}  // namespace

void add_identify_command(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  IdentifyRequest& r = args->request;
  CLI::App* cmd = app.add_subcommand("identify", "Identify backlash parameters m, c_r, c_l from a logged CSV");
  add_input_argument(*cmd, r.log, "Logged CSV (header row; ',', ';' or tab)");
  cmd->add_option("--input-col", r.input_column, "Input (motor/tendon) column: name or 1-based index")->required();
  cmd->add_option("--output-col", r.output_column, "Output column: name or 1-based index")->required();
  cmd->add_option("--time-col", r.time_column, "Time column [s] (default: a column named time or t)");
  cmd->add_option("--sample-rate", r.sample_rate_hz, "Uniform sampling rate [Hz] when the log has no time column")
      ->check(positive());
  add_output_option(*cmd, r.output, "Parameter file to write (JSON)");
  cmd->add_option("--model", r.model,
                  "backlash | pi[:n=K] (Prandtl-Ishlinskii, K plays, default 10) | auto (the lowest held-out rms)")
      ->capture_default_str();
  cmd->add_option("--thresholds", args->thresholds, "PI play thresholds a,b,... [input unit] (default: K evenly over half the input range)");
  cmd->add_option("--holdout", r.holdout,
                  "Fraction of the log at its end held out for scoring (default 0.3 with --model auto, else 0)")
      ->check(in_range(0.0, 0.9));
  cmd->add_option("--method", r.method, "Backlash fit: batch | output-error | rls | windowed")
      ->check(CLI::IsMember({"batch", "output-error", "rls", "windowed"}))
      ->capture_default_str();
  cmd->add_option("--loss", r.loss, "Robust loss: none | huber:DELTA | cauchy:DELTA (output units)")
      ->capture_default_str();
  cmd->add_option("--delimiter", args->delimiter, "Field delimiter (default: detected; 'tab' for tab)");
  add_angle_units_option(*cmd, args->angle_units, "Angle unit of both columns (recorded)");
  cmd->add_option("--input-units", args->input_units, "Unit of the input column when not an angle, e.g. mm (recorded)");
  cmd->add_option("--output-units", args->output_units, "Unit of the output column when not an angle (recorded)");
  add_deprecated_option(*cmd, "--input-unit", "--input-units or --angle-units", args->old_input_unit);
  add_deprecated_option(*cmd, "--output-unit", "--output-units or --angle-units", args->old_output_unit);
  cmd->add_option("--moving-window", r.moving.window_s,
                  "Window of the local-line du/dt estimate [s] (0 = 25 median sample intervals)")
      ->check(non_negative());
  cmd->add_option("--moving-threshold", r.moving.threshold,
                  "|du/dt| above which the output moves [output unit/s] (0 = from the data)")
      ->check(non_negative());
  cmd->add_option("--threshold-factor", r.moving.threshold_factor,
                  "Automatic threshold over the noise/quantization bound")
      ->check(positive())
      ->capture_default_str();
  cmd->add_option("--moving-relative", r.moving.relative_threshold,
                  "Automatic threshold floor as a fraction of the 95th-percentile |du/dt|")
      ->check(in_range(0.0, 0.999))
      ->capture_default_str();
  cmd->add_option("--max-iterations", r.max_iterations, "Ceres iterations (batch, output-error, windowed)")
      ->check(positive());
  cmd->add_option("--forgetting", r.rls.forgetting, "RLS forgetting factor lambda in (0, 1]")
      ->check(in_range(1e-12, 1.0))
      ->capture_default_str();
  cmd->add_option("--initial-covariance", r.rls.initial_covariance, "RLS initial covariance P0 = value * I")
      ->check(positive())
      ->capture_default_str();
  cmd->add_option("--reset-trace-floor", r.rls.reset_trace_floor,
                  "RLS: reset P to P0 when trace(P) falls below this (0 = never)")
      ->check(non_negative());
  cmd->add_option("--reset-period", r.rls.reset_period_s, "RLS: reset P to P0 every this many seconds (0 = never)")
      ->check(non_negative());
  cmd->add_option("--trace-interval", r.rls.trace_interval_s, "RLS: a trace row at most every this many seconds")
      ->check(non_negative());
  cmd->add_option("--window", r.window_s, "Windowed: window length [s]")->check(positive())->capture_default_str();
  cmd->add_option("--window-step", r.window_step_s, "Windowed: window advance [s] (0 = window / 10)")
      ->check(non_negative());
  cmd->add_option("--trace", r.trace_file, "Write t, m, c_r, c_l, covariance trace over time (rls, windowed)");
  add_max_memory_option(*cmd, r.max_memory_bytes);
  add_quiet_flag(*cmd, args->quiet);
  cmd->callback([args, cmd] { run_with_flags(kFlags, [&] { run(*args, *cmd); }); });
}

}  // namespace cablelash::cli
