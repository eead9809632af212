// `cablelash identify`: flags to an IdentifyRequest (identify/identify_log.hpp), the
// report to the summary on stderr.
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/identify/identify_log.hpp"
#include "cablelash/identify/identify_logs.hpp"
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
  bool quiet = false;
  std::string thresholds;  // "a,b,..." of a PI
  std::vector<std::string> logs;
  bool joint = false;
  std::string joint_offset = "per-log";
  unsigned threads = 0;
};

/// `-o DIR/` (a trailing slash) or an existing folder: one params file per log and the summary.
bool is_folder_output(const std::string& path) {
  if (path.empty() || path == "-") return false;
  std::error_code ec;
  return path.back() == '/' || std::filesystem::is_directory(path, ec);
}

const FlagNames kFlags{{"time_column", "--time-col"},
                       {"sample_rate_hz", "--sample-rate"},
                       {"method", "--method"},
                       {"model", "--model"},
                       {"operators", "--model"},
                       {"rate_window_s", "--model window"},  // pi:rate,window=S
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
                       {"max_memory_bytes", "--max-memory"},
                       {"from_s", "--from"},
                       {"to_s", "--to"},
                       {"holdout", "--holdout"},
                       {"joint", "--joint"},
                       {"joint_offset", "--joint-offset"},
                       {"trace_file", "--trace"},
                       {"logs", "LOG"}};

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
  if (cmd.count("--thresholds") > 0 && a.thresholds.empty())
    throw UsageError("--thresholds: is empty; give the play thresholds a,b,... or leave it out");
  if (!a.thresholds.empty()) {
    if (request.model.rfind("pi", 0) != 0 && request.model.rfind("auto", 0) != 0)
      throw UsageError("--thresholds: is used by --model pi or auto only, not " + request.model);
    // pi:n=K and the thresholds both say how many operators: n was ignored.
    if (request.model.find("n=") != std::string::npos)
      throw UsageError("--thresholds: gives the operators itself; --model " + request.model +
                       " gives their number: give one of them");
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
  if (a.logs.size() > 1 || is_folder_output(request.output)) {
    if (!is_folder_output(request.output))
      throw UsageError("-o: " + std::to_string(a.logs.size()) +
                       " logs write one parameter file each and a summary: give a folder, e.g. -o fits/");
    IdentifyLogsRequest many;
    many.base = request;
    many.logs = a.logs;
    many.output_dir = request.output;
    // "fits/" and "fits" are one folder (the set matches a file's folder by its path).
    while (many.output_dir.size() > 1 && many.output_dir.back() == '/') many.output_dir.pop_back();
    many.joint = a.joint;
    many.joint_offset = a.joint_offset;
    many.threads = a.threads;
    OutputSet declared;  // checked before the work; run_identify_logs writes its own
    for (const std::string& log : a.logs) declared.add_input(log, "the input");
    declared.folder(many.output_dir, "-o");
    for (const std::string& log : a.logs) declared.declare(params_file_for(many.output_dir, log), "-o");
    declared.check();
    const IdentifyLogsReport report = run_identify_logs(many);
    if (!a.quiet) {
      std::cerr << identify_logs_summary(report);
      for (const std::string& w : report.warnings) std::cerr << "cablelash identify: warning: " << w << "\n";
    }
    return;
  }
  if (a.joint) throw UsageError("--joint: fits several logs together: give them and -o DIR/");
  if (cmd.count("--joint-offset") > 0) throw UsageError("--joint-offset: is for --joint with several logs and -o DIR/");
  request.log = a.logs.front();
  require_separate_files({{request.log, "the input"}}, {{request.trace_file, "--trace"}, {request.output, "-o"}});
  const IdentifyReport report = run_identify(request);
  if (!a.quiet) {
    std::cerr << (report.summary.empty() ? identification_summary(report.result, report.source) : report.summary);
    if (report.holdout_rms && report.summary.empty())
      std::cerr << "  held out: rms " << format_significant(*report.holdout_rms, 6) << " " << report.source.output_unit
                << " on the last " << format_significant(100.0 * request.holdout, 3) << " % of the time (fitted on "
                << report.fit_samples << " samples)\n";
    for (const std::string& w : report.warnings) std::cerr << "cablelash identify: warning: " << w << "\n";
  }
}

}  // namespace

void add_identify_command(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  IdentifyRequest& r = args->request;
  CLI::App* cmd = app.add_subcommand("identify", "Identify backlash parameters m, c_r, c_l from a logged CSV");
  cmd->add_option("logs", args->logs,
                  "Logged CSV(s) (header row; ',', ';' or tab); several with -o DIR/: one params file each and "
                  "identify-summary.csv/.json")
      ->required();
  cmd->add_option("--input-col", r.input_column, "Input (motor/tendon) column: name or 1-based index")->required();
  cmd->add_option("--output-col", r.output_column, "Output column: name or 1-based index")->required();
  cmd->add_option("--time-col", r.time_column, "Time column [s] (default: a column named time or t)");
  cmd->add_option("--sample-rate", r.sample_rate_hz, "Uniform sampling rate [Hz] when the log has no time column")
      ->check(positive());
  add_output_option(*cmd, r.output, "Parameter file to write (JSON), or a folder DIR/ for one file per log");
  cmd->add_option("--from", r.from_s, "Use the rows with time >= this [s] (the log's own times)")->check(finite());
  cmd->add_option("--to", r.to_s, "Use the rows with time < this [s]")->check(finite());
  cmd->add_option("--holdout", r.holdout,
                  "Fit on the first 1 - F of the time, score on the rest (held-out rms in the file's fit section)")
      ->check(in_range(0.0, 0.95));
  cmd->add_flag("--joint", args->joint,
                "Several logs: also one parameter set for all of them (DIR/joint.params.json): a backlash (batch, "
                "output-error), or with --model pi, pi:rate one shape and each log its own offset; auto: pi or "
                "pi:rate by leave-one-log-out rms");
  cmd->add_option("--joint-offset", args->joint_offset,
                  "--joint with a pi: per-log (each log its own offset, their mean the file's) | shared (one offset)")
      ->check(CLI::IsMember({"per-log", "shared"}))
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "Several logs: worker threads (0: all cores); results do not depend on it");
  cmd->add_option("--model", r.model,
                  "backlash | pi[:n=K] (Prandtl-Ishlinskii, K plays, default 10) | pi:rate[,n=K][,window=S] "
                  "(thresholds growing with |dv/dt| over the last S seconds, default 0.05) | auto (backlash, pi or "
                  "pi:rate, the lowest held-out rms; --holdout 0.3 unless given; auto:rate is the same)")
      ->capture_default_str();
  cmd->add_option("--thresholds", args->thresholds,
                  "PI play thresholds a,b,... [input unit] (default: K evenly over half the input range)");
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
