// The `identify` subcommand: reads a logged CSV, identifies m, c_r, c_l and writes the
// parameter file `compensate` reads. Argument parsing only; the work is in identify.hpp,
// rls.hpp and csv_reader.hpp.
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cablelash/io/csv_reader.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/identify/identify.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/identify/rls.hpp"
#include "commands.hpp"
#include "validators.hpp"

namespace cablelash::cli {
namespace {

struct IdentifyArgs {
  std::string log;
  std::string input_col, output_col, time_col;
  double sample_rate_hz = 0.0;
  std::string method = "batch";
  std::string output;
  std::string loss = "none";
  std::string delimiter;
  std::string input_unit = "deg", output_unit = "deg";
  MovingOptions moving;
  int max_iterations = 0;
  RlsOptions rls;
  double window_s = 10.0, window_step_s = 0.0;
  std::string trace_file;
  bool quiet = false;
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

void run_identify(const IdentifyArgs& a) {
  if (a.trace_file.size() && a.method != "rls" && a.method != "windowed")
    throw UsageError("--trace is written by --method rls and --method windowed only");
  CsvReadOptions ro;
  if (!a.delimiter.empty()) {
    const std::string d = a.delimiter == "tab" || a.delimiter == "\\t" ? "\t" : a.delimiter;
    if (d.size() != 1) throw UsageError("--delimiter: one character (or 'tab'), got \"" + a.delimiter + "\"");
    ro.delimiter = d[0];
  }
  const RobustLoss loss = RobustLoss::parse(a.loss);

  // Time: the named column, else a column called time/t, else --sample-rate.
  std::string time_col = a.time_col;
  if (time_col.empty() && !(a.sample_rate_hz > 0.0)) {
    for (const auto& name : read_csv_header(a.log, ro)) {
      const std::string l = lower(name);
      if (l == "time" || l == "t" || l == "time_s" || l == "time [s]" || l == "t [s]") {
        time_col = name;
        break;
      }
    }
    if (time_col.empty())
      throw UsageError(a.log + ": no time column found: give --time-col NAME or --sample-rate HZ");
  }
  std::vector<ColumnSelector> sel{ColumnSelector::parse(a.input_col), ColumnSelector::parse(a.output_col)};
  if (!time_col.empty()) sel.push_back(ColumnSelector::parse(time_col));
  ro.min_rows = 10;
  CsvTable table = read_csv(a.log, sel, ro);
  std::vector<double> t;
  if (!time_col.empty()) {
    require_increasing(table, 2);
    t = std::move(table.columns[2]);
  } else {
    t.resize(table.rows());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / a.sample_rate_hz;
  }
  const std::vector<double>& v = table.columns[0];
  const std::vector<double>& u = table.columns[1];

  IdentifySource src;
  src.file = a.log;
  src.time_column = time_col.empty() ? "" : table.names[2];
  src.input_column = table.names[0];
  src.output_column = table.names[1];
  src.input_unit = a.input_unit;
  src.output_unit = a.output_unit;
  nlohmann::json opt = {{"moving_window_s", a.moving.window_s},
                        {"moving_threshold", a.moving.threshold},
                        {"threshold_factor", a.moving.threshold_factor},
                        {"relative_threshold", a.moving.relative_threshold},
                        {"loss", loss.describe()}};
  if (time_col.empty()) opt["sample_rate_hz"] = a.sample_rate_hz;

  BatchOptions batch;
  batch.moving = a.moving;
  batch.loss = loss;
  if (a.max_iterations > 0) batch.max_iterations = a.max_iterations;

  IdentificationResult result;
  if (a.method == "batch") {
    result = identify_batch(t, v, u, batch);
  } else if (a.method == "output-error") {
    OutputErrorOptions o;
    o.batch = batch;
    if (a.max_iterations > 0) o.max_iterations = a.max_iterations;
    opt["max_iterations"] = o.max_iterations;
    result = identify_output_error(t, v, u, o);
  } else if (a.method == "rls") {
    RlsOptions o = a.rls;
    o.moving = a.moving;
    opt.erase("loss");
    opt["forgetting"] = o.forgetting;
    opt["initial_covariance"] = o.initial_covariance;
    opt["reset_trace_floor"] = o.reset_trace_floor;
    opt["reset_period_s"] = o.reset_period_s;
    opt["trace_interval_s"] = o.trace_interval_s;
    result = identify_rls(t, v, u, o);
  } else {
    WindowedOptions o;
    o.batch = batch;
    o.window_s = a.window_s;
    o.step_s = a.window_step_s;
    opt["window_s"] = o.window_s;
    opt["window_step_s"] = o.step_s > 0.0 ? o.step_s : o.window_s / 10.0;
    result = identify_windowed(t, v, u, o);
  }
  src.options = opt;
  nlohmann::json doc = identification_to_json(result, src);
  if (!a.trace_file.empty()) doc["trace_file"] = a.trace_file;
  // The trace and the parameter file are one result.
  OutputSet out;
  if (!a.trace_file.empty()) out.add(a.trace_file, format_trace_csv(result.trace), "trace");
  out.add(a.output, format_json(doc, a.output), "parameter file");
  out.commit();
  if (!a.quiet) std::cerr << identification_summary(result, src);
}

}  // namespace

void add_identify_command(CLI::App& app) {
  auto args = std::make_shared<IdentifyArgs>();
  CLI::App* cmd = app.add_subcommand("identify", "Identify backlash parameters m, c_r, c_l from a logged CSV");
  cmd->add_option("log", args->log, "Logged CSV (header row; ',', ';' or tab)")->required();
  cmd->add_option("--input-col", args->input_col, "Input (motor/tendon) column: name or 1-based index")->required();
  cmd->add_option("--output-col", args->output_col, "Output column: name or 1-based index")->required();
  cmd->add_option("--time-col", args->time_col, "Time column [s] (default: a column named time or t)");
  cmd->add_option("--sample-rate", args->sample_rate_hz, "Uniform sampling rate [Hz] when the log has no time column")
      ->check(positive());
  cmd->add_option("-o,--output", args->output, "Parameter file to write (JSON)")->required();
  cmd->add_option("--method", args->method, "batch | output-error | rls | windowed")
      ->check(CLI::IsMember({"batch", "output-error", "rls", "windowed"}))
      ->capture_default_str();
  cmd->add_option("--loss", args->loss, "Robust loss: none | huber:DELTA | cauchy:DELTA (output units)")
      ->capture_default_str();
  cmd->add_option("--delimiter", args->delimiter, "Field delimiter (default: detected; 'tab' for tab)");
  cmd->add_option("--input-unit", args->input_unit, "Unit of the input column (recorded)")->capture_default_str();
  cmd->add_option("--output-unit", args->output_unit, "Unit of the output column (recorded)")->capture_default_str();
  cmd->add_option("--moving-window", args->moving.window_s,
                  "Window of the local-line du/dt estimate [s] (0 = 25 median sample intervals)")
      ->check(non_negative());
  cmd->add_option("--moving-threshold", args->moving.threshold,
                  "|du/dt| above which the output moves [output unit/s] (0 = from the data)")
      ->check(non_negative());
  cmd->add_option("--threshold-factor", args->moving.threshold_factor,
                  "Automatic threshold over the noise/quantization bound")
      ->check(positive())
      ->capture_default_str();
  cmd->add_option("--moving-relative", args->moving.relative_threshold,
                  "Automatic threshold floor as a fraction of the 95th-percentile |du/dt|")
      ->check(in_range(0.0, 0.999))
      ->capture_default_str();
  cmd->add_option("--max-iterations", args->max_iterations, "Ceres iterations (batch, output-error, windowed)")
      ->check(positive());
  cmd->add_option("--forgetting", args->rls.forgetting, "RLS forgetting factor lambda in (0, 1]")
      ->check(in_range(1e-12, 1.0))
      ->capture_default_str();
  cmd->add_option("--initial-covariance", args->rls.initial_covariance, "RLS initial covariance P0 = value * I")
      ->check(positive())
      ->capture_default_str();
  cmd->add_option("--reset-trace-floor", args->rls.reset_trace_floor,
                  "RLS: reset P to P0 when trace(P) falls below this (0 = never)")
      ->check(non_negative());
  cmd->add_option("--reset-period", args->rls.reset_period_s, "RLS: reset P to P0 every this many seconds (0 = never)")
      ->check(non_negative());
  cmd->add_option("--trace-interval", args->rls.trace_interval_s, "RLS: a trace row at most every this many seconds")
      ->check(non_negative());
  cmd->add_option("--window", args->window_s, "Windowed: window length [s]")
      ->check(positive())
      ->capture_default_str();
  cmd->add_option("--window-step", args->window_step_s, "Windowed: window advance [s] (0 = window / 10)")
      ->check(non_negative());
  cmd->add_option("--trace", args->trace_file, "Write t, m, c_r, c_l, covariance trace over time (rls, windowed)");
  cmd->add_flag("-q,--quiet", args->quiet, "No summary on stderr");
  cmd->callback([args] { run_identify(*args); });
}

}  // namespace cablelash::cli
