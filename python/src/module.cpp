// cablelash._cablelash: the native part of the Python package (python/cablelash/ wraps it).
//
// Two kinds of calls:
//  - run_command(args) (native_support.cpp): a subcommand of `cablelash` run in-process,
//    with the command's own parser, request, run_* and report code (apps/, cablelash_cli).
//    The GIL is released while it runs; Ctrl-C stops a sweep between runs (progress_hook).
//  - the array calls (read_csv, identify_arrays, model_apply, evaluate/simulate/validate/
//    compensate_arrays): numpy in and out, files only when asked.
// Errors are the cablelash error classes as Python exceptions (UsageError ... OutputError).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include <pthread.h>

#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/optional.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/identify/identify_log.hpp"
#include "cablelash/identify/solver_messages.hpp"
#include "cablelash/identify/validate_logs.hpp"
#include "cablelash/identify/validate_options.hpp"
#include "cablelash/io/compensate.hpp"
#include "cablelash/io/compensate_options.hpp"
#include "cablelash/io/export_options.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/core/budget.hpp"
#include "cablelash/core/cancel.hpp"
#include "cablelash/eval/evaluate_run.hpp"
#include "cablelash/plant/simulate.hpp"
#include "cablelash/plant/simulate_options.hpp"
#include "closed_loop_options.hpp"
#include "commands.hpp"
#include "native_support.hpp"
#include "option_keywords.hpp"
#include "progress.hpp"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

using namespace cablelash_python;  // native_support.hpp: arrays, Ctrl-C, stdout, run_command

// ---------------------------------------------------------------- read_log

nb::tuple read_csv(const std::string& path, const std::optional<std::vector<std::string>>& columns,
                   const std::string& delimiter) {
  cablelash::CsvReadOptions options;
  if (!delimiter.empty()) {
    const std::string d = delimiter == "tab" || delimiter == "\\t" ? "\t" : delimiter;
    if (d.size() != 1) throw cablelash::UsageError("delimiter: one character (or 'tab'), got \"" + delimiter + "\"");
    options.delimiter = d[0];
  }
  cablelash::CsvTable table;
  {
    nb::gil_scoped_release unlocked;
    std::vector<cablelash::ColumnSelector> selectors;
    if (columns) {
      for (const std::string& c : *columns) selectors.push_back(cablelash::ColumnSelector::parse(c));
    } else {
      for (std::size_t i = 1; i <= cablelash::read_csv_header(path, options).size(); ++i)
        selectors.push_back(cablelash::ColumnSelector::by_index(i));
    }
    table = cablelash::read_csv(path, selectors, options);
  }
  nb::list arrays;
  for (std::vector<double>& c : table.columns) arrays.append(to_numpy(std::move(c)));
  return nb::make_tuple(table.names, arrays, table.header);
}

// ---------------------------------------------------------------- identify on arrays

std::vector<double> as_vector(const Array& a) {
  return std::vector<double>(a.data(), a.data() + a.shape(0));
}

/// One option of identify by its command flag's name (without "--", '-' as '_').
void set_identify_option(cablelash::IdentifyRequest& r, const std::string& key, nb::handle value) {
  const auto num = [&] { return nb::cast<double>(value); };
  const auto text = [&] { return nb::cast<std::string>(nb::str(value)); };
  if (key == "method") r.method = text();
  else if (key == "model") r.model = text();
  else if (key == "loss") r.loss = text();
  else if (key == "input_units") r.input_unit = text();
  else if (key == "output_units") r.output_unit = text();
  else if (key == "angle_units") r.input_unit = r.output_unit = text();
  else if (key == "moving_window") r.moving.window_s = num();
  else if (key == "moving_threshold") r.moving.threshold = num();
  else if (key == "threshold_factor") r.moving.threshold_factor = num();
  else if (key == "moving_relative") r.moving.relative_threshold = num();
  else if (key == "max_iterations") r.max_iterations = nb::cast<int>(value);
  else if (key == "forgetting") r.rls.forgetting = num();
  else if (key == "initial_covariance") r.rls.initial_covariance = num();
  else if (key == "reset_trace_floor") r.rls.reset_trace_floor = num();
  else if (key == "reset_period") r.rls.reset_period_s = num();
  else if (key == "trace_interval") r.rls.trace_interval_s = num();
  else if (key == "window") r.window_s = num();
  else if (key == "window_step") r.window_step_s = num();
  else if (key == "from_") r.from_s = num();
  else if (key == "to") r.to_s = num();
  else if (key == "holdout") r.holdout = num();
  else if (key == "max_memory") r.max_memory_bytes = num();
  else if (key == "thresholds") r.thresholds = nb::cast<std::vector<double>>(value);
  else
    throw cablelash::UsageError(key + ": not an option of identify on arrays (method, model, loss, input_units, "
                                      "output_units, moving_window, moving_threshold, threshold_factor, "
                                      "moving_relative, max_iterations, forgetting, initial_covariance, "
                                      "reset_trace_floor, reset_period, trace_interval, window, window_step, from_, "
                                      "to, holdout, max_memory, thresholds)");
}

/// The first index i where t[i] > t[i - 1] fails, or t.size(): blocks checked without a
/// branch per sample, the failing one searched (10^7 samples in milliseconds).
std::size_t first_not_increasing(std::span<const double> t) {
  constexpr std::size_t kBlock = 4096;
  for (std::size_t b = 1; b < t.size(); b += kBlock) {
    const std::size_t e = std::min(t.size(), b + kBlock);
    unsigned bad = 0;
    for (std::size_t i = b; i < e; ++i) bad |= static_cast<unsigned>(!(t[i] > t[i - 1]));
    if (bad != 0)
      for (std::size_t i = b; i < e; ++i)
        if (!(t[i] > t[i - 1])) return i;
  }
  return t.size();
}

/// identify's fit of t, v, u held in memory, read in place (a LogView of the arrays: no
/// copy for the backlash methods; --model pi / auto copy them once): the parameter
/// document's JSON text (as the command formats it), the warnings, the summary lines and
/// how many of the arrays the library copied (0, or 3 for pi / auto). The arrays are read
/// without the GIL: they must not change while the call runs.
nb::tuple identify_arrays(const Array& t, const Array& v, const Array& u, const nb::dict& options,
                          const std::string& input_column, const std::string& output_column,
                          const std::string& time_column) {
  if (t.shape(0) != v.shape(0) || t.shape(0) != u.shape(0))
    throw cablelash::UsageError("identify: t, v and u must have one length, got " + std::to_string(t.shape(0)) +
                                ", " + std::to_string(v.shape(0)) + " and " + std::to_string(u.shape(0)));
  cablelash::IdentifyRequest request;
  request.input_column = input_column;
  request.output_column = output_column;
  request.time_column = time_column;
  for (auto [key, value] : options) set_identify_option(request, nb::cast<std::string>(key), value);
  std::string text, summary;
  std::vector<std::string> warnings;
  int copies = 0;
  bool interrupted = false;
  {
    nb::gil_scoped_release unlocked;
    const std::lock_guard<std::mutex> one_call(g_call);
    cablelash::clear_invocation();  // no command line made this document
    try {
      cablelash::throw_if(request.check());
    } catch (const cablelash::FieldError& e) {
      throw cablelash::UsageError(e.what());  // a keyword's value, as the command's flag (exit 2)
    }
    cablelash::LogView log;
    log.t = std::span<const double>(t.data(), t.shape(0));
    log.v = std::span<const double>(v.data(), v.shape(0));
    log.u = std::span<const double>(u.data(), u.shape(0));
    copies = request.model == "backlash" ? 0 : 3;
    if (log.t.size() < 10)
      throw cablelash::DataError("identify: " + std::to_string(log.t.size()) + " samples, at least 10 are needed");
    if (const std::size_t i = first_not_increasing(log.t); i < log.t.size())
      throw cablelash::DataError("identify: t is not increasing at index " + std::to_string(i) + ": " +
                                 cablelash::message_number(log.t[i]) + " after " +
                                 cablelash::message_number(log.t[i - 1]));
    log.rows = log.t.size();
    log.source.time_column = time_column;
    log.source.input_column = input_column;
    log.source.output_column = output_column;
    log.source.input_unit = request.input_unit;
    log.source.output_unit = request.output_unit;
    // The hash of the samples (a serial pass) is only written into the document: taken
    // beside the fit, on a thread of its own, and put in its place when both are done.
    std::string hash;
    std::thread hashing([&] { hash = cablelash::samples_hash({log.v, log.u}); });
    struct Join {
      std::thread& t;
      ~Join() {
        if (t.joinable()) t.join();
      }
    } join{hashing};
    cablelash::IdentifyReport report;
    try {
      interrupted = interruptible([&] { report = cablelash::identify_series(request, log); });
    } catch (const cablelash::FieldError& e) {
      throw cablelash::UsageError(e.what());  // a keyword's value, as the command's flag (exit 2)
    } catch (const cablelash::Error& e) {
      // The library names the log's file first; these samples have none.
      const std::string m = e.what();
      if (m.rfind(": ", 0) != 0) throw;
      const std::string named = "identify(t, v, u)" + m;
      switch (e.code()) {
        case cablelash::ExitCode::data: throw cablelash::DataError(named);
        case cablelash::ExitCode::internal: throw cablelash::SolverError(named);
        default: throw;
      }
    }
    hashing.join();
    if (!interrupted) {
      report.source.samples_hash = hash;
      if (report.document.contains("inputs")) report.document["inputs"]["samples_hash"] = hash;
      text = cablelash::format_json(report.document, "identify");
      summary = report.summary.empty() ? cablelash::identification_summary(report.result, report.source)
                                       : report.summary;
      warnings = report.warnings;
    }
  }
  raise_if_interrupted(interrupted);
  return nb::make_tuple(nb::bytes(text.data(), text.size()), warnings, summary, copies);
}

/// The model of a parameter document over the input v from the output u0. A rate PI's
/// window counts samples: its sample period is `dt` [s] or the mean period of the times
/// `t` [s] (one per sample, strictly increasing), as the commands take the desired
/// samples'; a model without a rate takes either and ignores it.
OwnedArray model_apply(const std::string& document, const Array& v, double u0, std::optional<double> dt,
                       std::optional<Array> t) {
  std::vector<double> out;
  {
    nb::gil_scoped_release unlocked;
    const cablelash::ModelFile file =
        cablelash::model_from_json(nlohmann::json::parse(document), "the parameter document",
                                   cablelash::PiVariants::rate);
    if (dt && t) throw cablelash::UsageError("model_apply: dt and t exclude each other: give one");
    std::optional<double> period = dt;  // [s]
    if (t) {
      const std::vector<double> times = as_vector(*t);
      if (times.size() != v.shape(0))
        throw cablelash::UsageError("model_apply: t has " + std::to_string(times.size()) + " samples, v " +
                                    std::to_string(v.shape(0)) + ": one time per sample");
      if (times.size() < 2) throw cablelash::UsageError("model_apply: t needs at least 2 samples for a period");
      for (std::size_t k = 0; k < times.size(); ++k)
        if (!std::isfinite(times[k]) || (k > 0 && !(times[k] > times[k - 1])))
          throw cablelash::DataError("model_apply: t must be finite and increase strictly (sample " +
                                     std::to_string(k + 1) + ")");
      period = (times.back() - times.front()) / static_cast<double>(times.size() - 1);
    }
    if (period && !(std::isfinite(*period) && *period > 0.0))
      throw cablelash::UsageError("model_apply: dt must be finite and > 0 [s], got " + std::to_string(*period));
    if (file.rate_pi() && !period)
      throw cablelash::UsageError("model_apply: a rate-dependent PI (\"variant\": \"rate\") counts its window in "
                                  "samples: give dt (the sample period [s]) or t (the sample times [s])");
    out = (period ? file.model_at(*period) : file.model())->apply_from(as_vector(v), u0);
  }
  return to_numpy(std::move(out));
}

// ---------------------------------------------------------------- requests in memory

/// The files made next record `argv`, the command line that makes the same files in this
/// folder (the Python wrapper's equivalent), or none where no command line would (arrays).
void record_invocation(const std::vector<std::string>& argv) {
  if (argv.empty()) {
    cablelash::clear_invocation();
    return;
  }
  cablelash::Invocation inv;
  inv.argv = argv;
  std::error_code ec;  // a folder removed under the caller: no cwd recorded
  inv.cwd = std::filesystem::current_path(ec).string();
  cablelash::set_invocation(inv);
}

/// An unknown keyword, named as the flag it would be ("no_such" -> "--no-such").
[[noreturn]] void unknown_keyword(const std::string& command, std::string key, const std::string& known) {
  while (!key.empty() && key.back() == '_') key.pop_back();
  std::replace(key.begin(), key.end(), '_', '-');
  throw cablelash::UsageError("--" + key + ": not an option of " + command + " (its keywords: " + known + ")");
}

/// Sets each keyword of `options` by `set`; a value of the wrong type is a UsageError
/// naming the keyword as its flag ("--switch-steps: expected int, got 4.5 (float)").
template <class Set>
void set_options(const nb::dict& options, Set&& set) {
  for (auto [key, value] : options) {
    const std::string name = nb::cast<std::string>(key);
    try {
      set(name, value);
    } catch (const nb::cast_error&) {
      std::string flag = name;
      while (!flag.empty() && flag.back() == '_') flag.pop_back();
      std::replace(flag.begin(), flag.end(), '_', '-');
      const std::string got = nb::cast<std::string>(nb::repr(value));
      const std::string type = nb::cast<std::string>(nb::str(value.type().attr("__name__")));
      throw cablelash::UsageError("--" + flag + ": cannot take " + got + " (" + type + ")");
    }
  }
}

/// A keyword's value as text ("set": a list of KEY=VALUE).
std::string text_of(nb::handle value) { return nb::cast<std::string>(nb::str(value)); }
std::vector<std::string> texts_of(nb::handle value) {
  if (nb::isinstance<nb::str>(value)) return {text_of(value)};
  std::vector<std::string> out;
  for (nb::handle item : value) out.push_back(text_of(item));
  return out;
}
double memory_of(nb::handle value) {
  return nb::isinstance<nb::str>(value) ? cablelash::parse_memory_size(text_of(value)) : nb::cast<double>(value);
}

/// One keyword of the closed loop (a flag of evaluate and sweep, Python-spelled) onto the
/// request; false if it is not one.
bool set_closed_loop_option(cablelash::ClosedLoopRequest& r, const std::string& key, nb::handle value) {
  const auto num = [&] { return nb::cast<double>(value); };
  if (key == "scenario") r.scenario = text_of(value);
  else if (key == "servo") r.servo = text_of(value);
  else if (key == "set") r.overrides = texts_of(value);
  else if (key == "trajectory") r.trajectory = text_of(value);
  else if (key == "desired") r.desired_file = text_of(value);
  else if (key == "time_col") r.time_col = text_of(value);
  else if (key == "value_col") r.value_col = text_of(value);
  else if (key == "duration") r.duration_s = num();
  else if (key == "rate") r.rate_hz = num();
  else if (key == "settle") r.settle_s = num();
  else if (key == "plant") r.plant = text_of(value);
  else if (key == "load") r.load = text_of(value);
  else if (key == "load_inertia") r.load_inertia = num();
  else if (key == "coulomb_torque") r.coulomb_torque = num();
  else if (key == "integrator") r.integrator = text_of(value);
  else if (key == "switch_steps") r.switch_steps = nb::cast<int>(value);
  else if (key == "actuator") r.actuator_file = text_of(value);
  else if (key == "max_memory") r.max_memory_bytes = memory_of(value);
  else if (key == "allow_mismatch") r.allow_mismatch = nb::cast<bool>(value);
  else if (key == "offset_observer") r.offset_observer = text_of(value);
  else return false;
  return true;
}

/// One keyword of evaluate onto its request; UsageError listing them for an unknown one.
void set_evaluate_option(cablelash::EvaluateRequest& r, const std::string& key, nb::handle value) {
  if (set_closed_loop_option(r.loop, key, value)) return;
  const auto num = [&] { return nb::cast<double>(value); };
  cablelash::AdaptiveRequest& ad = r.adaptive;
  if (key == "inverse") r.inverse = text_of(value);
  else if (key == "k") r.options.k = num();
  else if (key == "zeta") r.options.zeta = num();
  else if (key == "omega") r.options.omega = num();
  else if (key == "metrics") r.metrics = text_of(value);
  else if (key == "adaptive") ad.mode = text_of(value);
  else if (key == "initial_params") ad.initial_params = text_of(value);
  else if (key == "initial_guess") ad.initial_guess = text_of(value);
  else if (key == "update_rate") ad.options.update_rate_hz = num();
  else if (key == "forgetting") ad.options.forgetting = num();
  else if (key == "estimates") ad.estimates = text_of(value);
  else if (key == "drift") ad.drift = text_of(value);
  else if (key == "drift_reference") ad.drift_reference_s = num();
  else if (key == "cycle") ad.cycle_s = num();
  else
    unknown_keyword("evaluate", key,
                    "scenario, servo, set, trajectory, desired, time_col, value_col, duration, rate, settle, plant, "
                    "load, load_inertia, coulomb_torque, integrator, switch_steps, actuator, max_memory, "
                    "allow_mismatch, offset_observer, inverse, k, zeta, omega, metrics, adaptive, initial_params, initial_guess, "
                    "update_rate, forgetting, estimates, drift, drift_reference, cycle");
}

/// What the command's flag checks (CLI11) refuse before its callback, refused here in its words.
void require_member(const std::string& flag, const std::string& value, std::initializer_list<const char*> allowed) {
  std::string list;
  for (const char* a : allowed) {
    if (value == a) return;
    list += (list.empty() ? "" : ",") + std::string(a);
  }
  throw cablelash::UsageError(flag + ": " + value + " not in {" + list + "}");
}

/// The columns of a report as (names, arrays owning the library's buffers).
nb::tuple columns_to_numpy(std::vector<cablelash::CsvColumn>&& columns) {
  std::vector<std::string> names;
  nb::list arrays;
  for (cablelash::CsvColumn& c : columns) {
    names.push_back(c.name);
    arrays.append(to_numpy(std::move(c.values)));
  }
  return nb::make_tuple(names, arrays);
}

/// evaluate in memory: the request from keywords, run_evaluate, the series as arrays that
/// own the report's vectors (no copy) and the metrics document's text. `params_file`
/// names the params (read unless `params_document` is given); t, u_d: the desired output
/// as samples (or None); `output`: also write the command's files there ("" none).
nb::tuple evaluate_arrays(const std::string& params_file, const std::optional<std::string>& params_document,
                          const std::optional<Array>& t, const std::optional<Array>& u_d, const nb::dict& options,
                          const std::string& output, const std::vector<std::string>& argv) {
  cablelash::EvaluateRequest request;
  request.loop.params_file = params_file;
  request.output = output;
  set_options(options, [&](const std::string& key, nb::handle value) { set_evaluate_option(request, key, value); });
  require_member("--inverse", request.inverse, {"none", "exact", "zhou", "smooth"});
  require_member("--load", request.loop.load, {"cable", "none"});
  require_member("--integrator", request.loop.integrator, {"exponential", "rk4"});
  require_member("--adaptive", request.adaptive.mode, {"none", "rls"});
  require_member("--drift", request.adaptive.drift, {"none", "relaxation"});
  if (request.adaptive.mode != "rls")  // the estimator's options with no estimator, as the command
    for (const char* key : {"forgetting", "estimates", "initial_params", "initial_guess", "update_rate"})
      if (options.contains(key)) {
        std::string flag = "--" + std::string(key);
        std::replace(flag.begin(), flag.end(), '_', '-');
        throw cablelash::UsageError(flag + ": only with --adaptive rls");
      }
  if (t.has_value() != u_d.has_value()) throw cablelash::UsageError("evaluate: give both t and u_d (or neither)");
  std::vector<cablelash::CsvColumn> columns, estimates;
  bool interrupted = false;
  std::string metrics;
  std::vector<std::string> notes;
  {
    nb::gil_scoped_release unlocked;
    const std::lock_guard<std::mutex> one_call(g_call);
    record_invocation(argv);
    if (params_document)
      request.loop.params = cablelash::model_from_json(nlohmann::json::parse(*params_document), params_file,
                                                       cablelash::PiVariants::rate);  // as --params reads its file
    if (t) {
      request.loop.desired_t = as_vector(*t);
      request.loop.desired_u = as_vector(*u_d);
    }
    interrupted = interruptible([&] { cablelash::cli::run_with_flags(cablelash::cli::kClosedLoopFlags, [&] {
      cablelash::OutputSet out;
      if (!output.empty()) cablelash::declare_evaluate_outputs(out, request);
      cablelash::EvaluateReport report = cablelash::run_evaluate(request);
      if (!output.empty()) {
        cablelash::set_evaluate_outputs(out, request, report);
        out.commit();
      }
      metrics = cablelash::format_json(report.metrics, "the metrics");
      notes = report.inputs.notes;
      if (report.adaptive)  // rls: the estimates file's columns
        estimates = cablelash::estimate_columns(report.adaptive->estimates,
                                                report.inputs.setup.inverse_pi ? report.inputs.setup.inverse_pi->thresholds
                                                                               : std::vector<double>{});
      cablelash::EvaluationReport& r = report.run;
      const std::vector<std::string> names = cablelash::evaluate_column_names();
      columns.push_back({names[0], std::move(r.t)});
      columns.push_back({names[1], std::move(r.u_d)});
      columns.push_back({names[2], std::move(r.v)});
      columns.push_back({names[3], std::move(r.motor)});
      columns.push_back({names[4], std::move(r.u)});
      columns.push_back({names[5], std::move(r.error)});
      columns.push_back({names[6], std::move(r.motor_rate)});
      columns.push_back({names[7], std::move(r.torque)});
    }); });
  }
  raise_if_interrupted(interrupted);
  nb::tuple series = columns_to_numpy(std::move(columns));
  nb::tuple rows = columns_to_numpy(std::move(estimates));
  return nb::make_tuple(series[0], series[1], nb::bytes(metrics.data(), metrics.size()), notes, rows[0], rows[1]);
}

/// simulate in memory: the request from keywords through simulate's option table; the
/// log's columns as arrays owning the library's buffers, the metadata document's text and
/// the command line recorded (rebuilt from the request and the table); `output` also
/// writes the command's files there ("" none).
nb::tuple simulate_arrays(const nb::dict& options, const std::string& output) {
  const cablelash::OptionTable<cablelash::SimulateRequest>& table = cablelash::simulate_options();
  cablelash::SimulateRequest request;
  cablelash::py::set_from_keywords(table, request, options, "simulate");
  request.output = output;
  std::vector<std::string> argv = cablelash::option_command_line(table, request, {"cablelash", "simulate"});
  argv.push_back("--quiet");  // a Python call prints nothing
  std::vector<cablelash::CsvColumn> columns;
  bool interrupted = false;
  std::string metadata;
  {
    nb::gil_scoped_release unlocked;
    const std::lock_guard<std::mutex> one_call(g_call);
    record_invocation(argv);
    static const cablelash::cli::FlagNames flags = cablelash::option_flag_names(table);
    interrupted = interruptible([&] { cablelash::cli::run_with_flags(flags, [&] {
      if (!output.empty()) {
        std::vector<cablelash::NamedPath> outputs{{output, "-o"}};
        outputs.push_back(request.metadata.empty()
                              ? cablelash::NamedPath{cablelash::beside(output, ".meta.json"), "the metadata (-o + .meta.json)"}
                              : cablelash::NamedPath{request.metadata, "--meta"});
        cablelash::require_separate_files({{request.scenario, "--scenario"}, {request.command_file, "--command"}},
                                          outputs);
      }
      cablelash::SimulateReport report = cablelash::simulate_in_memory(request);
      if (!output.empty()) cablelash::write_simulation(request, report);
      metadata = cablelash::format_json(report.metadata, "the metadata");
      columns = std::move(report.columns);
    }); });
  }
  raise_if_interrupted(interrupted);
  nb::tuple log = columns_to_numpy(std::move(columns));
  return nb::make_tuple(log[0], log[1], nb::bytes(metadata.data(), metadata.size()), argv);
}

// ---------------------------------------------------------------- validate, compensate

/// validate in memory: the request from keywords, run_validate, the validation document's
/// text and the table's columns as the CSV has them (per cycle: log, cycle, t_start [s],
/// t_end [s], samples, rms, max [output unit], whole; --cross: fitted_on and one rms column
/// [output unit] per log scored on). `output`, `table`: also write the command's files.
nb::tuple validate_arrays(const std::vector<std::string>& logs, const std::string& params_file,
                          const std::optional<std::string>& params_document, const nb::dict& options,
                          const std::string& output, const std::string& table, bool record) {
  const cablelash::OptionTable<cablelash::ValidateRequest>& rows = cablelash::validate_options();
  cablelash::ValidateRequest request;
  cablelash::py::set_from_keywords(rows, request, options, "validate");
  request.logs = logs;
  request.params_file = params_file;
  request.output = output;
  request.table = table;
  std::vector<std::string> argv;
  if (record) {
    argv = cablelash::option_command_line(rows, request, {"cablelash", "validate"});
    argv.push_back("--quiet");  // a Python call prints nothing
  }
  std::string document;
  std::vector<std::string> warnings, names, text_column;
  std::vector<std::vector<double>> numbers;  // the numeric columns, in order after the text one
  bool interrupted = false;
  {
    nb::gil_scoped_release unlocked;
    const std::lock_guard<std::mutex> one_call(g_call);
    record_invocation(argv);
    if (params_document) request.params_document = nlohmann::json::parse(*params_document);
    static const cablelash::cli::FlagNames flags = cablelash::option_flag_names(rows);
    interrupted = interruptible([&] { cablelash::cli::run_with_flags(flags, [&] {
      cablelash::ValidateReport report = cablelash::run_validate(request);
      document = cablelash::format_json(report.document, "the validation");
      warnings = report.warnings;
      if (!request.cross) {
        names = {"log", "cycle", "t_start", "t_end", "samples", "rms", "max", "whole"};
        numbers.resize(7);
        for (const cablelash::LogValidation& l : report.logs)
          for (const cablelash::CycleScore& c : l.score.cycles) {
            text_column.push_back(l.log);
            const double row[] = {static_cast<double>(c.index), c.t_start, c.t_end, static_cast<double>(c.samples),
                                  c.rms, c.max, c.whole ? 1.0 : 0.0};
            for (std::size_t k = 0; k < 7; ++k) numbers[k].push_back(row[k]);
          }
      } else {
        names = {"fitted_on"};
        for (const std::string& l : request.logs) {
          text_column.push_back(std::filesystem::path(l).stem().string());
          names.push_back(text_column.back());
        }
        numbers.assign(request.logs.size(), {});
        for (std::size_t j = 0; j < request.logs.size(); ++j)
          for (std::size_t i = 0; i < request.logs.size(); ++i) numbers[j].push_back(report.cross[i][j]);
      }
    }); });
  }
  raise_if_interrupted(interrupted);
  nb::list arrays;
  for (std::vector<double>& c : numbers) arrays.append(to_numpy(std::move(c)));
  return nb::make_tuple(nb::bytes(document.data(), document.size()), names, text_column, arrays, warnings, argv);
}

/// compensate in memory: the request from keywords through compensate's option table
/// (params as a file, its document, or m, c_r, c_l), run_compensate, the command's columns
/// as arrays owning the report's vectors, the CSV's comment lines and, with `record`, the
/// command line rebuilt from the request and the table (recorded in the files; else none
/// is). `output` also writes the command's CSV there.
nb::tuple compensate_arrays(const std::string& params_file, const std::optional<std::string>& params_document,
                            const std::optional<Array>& t, const std::optional<Array>& u_d, const nb::dict& options,
                            const std::string& output, bool record) {
  const cablelash::OptionTable<cablelash::CompensateRequest>& table = cablelash::compensate_options();
  cablelash::CompensateRequest request;
  std::set<std::string> given = cablelash::py::set_from_keywords(table, request, options, "compensate");
  request.params_file = params_file;
  request.output = output;
  if (!params_file.empty()) {
    given.insert("--params");
    for (const char* value : {"--m", "--c-r", "--c-l"})  // the table's exclusion, as the flags would meet it
      if (given.count(value) > 0) throw cablelash::UsageError("--params excludes " + std::string(value));
  }
  if (t.has_value() != u_d.has_value()) throw cablelash::UsageError("compensate: give both t and u_d (or neither)");
  if (t && (given.count("--desired") > 0 || given.count("--trajectory") > 0))
    throw cablelash::UsageError("compensate: t, u_d and " + std::string(given.count("--trajectory") > 0 ? "--trajectory" : "--desired") +
                                " exclude each other: give one");
  if (t) {
    request.desired_t = as_vector(*t);
    request.desired_u = as_vector(*u_d);
  }
  cablelash::check_compensate_usage(request, [&](const std::string& flag) { return given.count(flag) > 0; });
  std::vector<std::string> argv;
  if (record) {
    argv = cablelash::option_command_line(table, request, {"cablelash", "compensate"});
    argv.push_back("--quiet");  // a Python call prints nothing
  }
  std::vector<cablelash::CsvColumn> columns;
  std::vector<std::string> comments;
  bool interrupted = false;
  {
    nb::gil_scoped_release unlocked;
    const std::lock_guard<std::mutex> one_call(g_call);
    record_invocation(argv);
    static const cablelash::cli::FlagNames flags = cablelash::option_flag_names(table);
    interrupted = interruptible([&] { cablelash::cli::run_with_flags(flags, [&] {
      if (params_document)
        request.params_model = cablelash::model_from_json(nlohmann::json::parse(*params_document), params_file,
                                                          cablelash::PiVariants::rate);  // as --params reads its file
      cablelash::CompensateReport report = cablelash::run_compensate(request);
      columns = std::move(report.columns);
      comments = std::move(report.comments);
    }); });
  }
  raise_if_interrupted(interrupted);
  nb::tuple command = columns_to_numpy(std::move(columns));
  return nb::make_tuple(command[0], command[1], comments, argv);
}

/// The option table of `command` (its rows: option_keywords.hpp table_rows).
nb::list option_table(const std::string& command) {
  if (command == "compensate") return cablelash::py::table_rows(cablelash::compensate_options());
  if (command == "validate") return cablelash::py::table_rows(cablelash::validate_options());
  if (command == "simulate") return cablelash::py::table_rows(cablelash::simulate_options());
  if (command == "export") return cablelash::py::table_rows(cablelash::export_options());
  throw cablelash::UsageError("option_table: " + command + " has no option table yet (compensate, simulate, validate, export)");
}

}  // namespace

NB_MODULE(_cablelash, m) {
  m.doc() = "cablelash's native part: the commands in-process and the array calls (see the package cablelash)";
  m.attr("__version__") = CABLELASH_VERSION_STRING;
  g_main_thread = pthread_self();
  cablelash::route_solver_messages();  // Ceres' lines become identify's warnings, as in the command

  // The exit-code classes of the command (README, "Exit codes"); derived ones registered
  // after the base, so they are tried first.
  static nb::exception<cablelash::Error> error(m, "Error");
  static nb::exception<cablelash::UsageError> usage(m, "UsageError", error);
  static nb::exception<cablelash::DataError> data(m, "DataError", error);
  static nb::exception<cablelash::InputError> input(m, "InputError", error);
  static nb::exception<cablelash::SolverError> solver(m, "SolverError", error);
  static nb::exception<cablelash::OutputError> output(m, "OutputError", error);
  // FieldError (a request field out of range) is a cablelash::Error of its own code.
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    try {
      std::rethrow_exception(p);
    } catch (const cablelash::Error& e) {
      PyObject* type = error.ptr();
      switch (e.code()) {
        case cablelash::ExitCode::usage: type = usage.ptr(); break;
        case cablelash::ExitCode::data: type = data.ptr(); break;
        case cablelash::ExitCode::no_input: type = input.ptr(); break;
        case cablelash::ExitCode::internal: type = solver.ptr(); break;
        case cablelash::ExitCode::cannot_create: type = output.ptr(); break;
        default: break;
      }
      PyErr_SetString(type, e.what());
    }
  });

  m.def("run_command", &run_command, "args"_a, "capture_stdout"_a = false,
        "Runs `cablelash ARGS...` in-process (the GIL released); returns its stdout when capture_stdout.\n"
        "Raises the cablelash error of the command's exit code; KeyboardInterrupt on Ctrl-C.");
  m.def("read_csv", &read_csv, "path"_a, "columns"_a = nb::none(), "delimiter"_a = "",
        "The chosen columns (default: all) of a CSV as float64 arrays: (names, arrays, header).");
  m.def("identify_arrays", &identify_arrays, "t"_a, "v"_a, "u"_a, "options"_a, "input_column"_a = "v",
        "output_column"_a = "u", "time_column"_a = "t",
        "identify on arrays: (parameter document JSON bytes, warnings, summary, arrays copied).");
  m.def("evaluate_arrays", &evaluate_arrays, "params_file"_a, "params_document"_a.none(), "t"_a.none(),
        "u_d"_a.none(), "options"_a, "output"_a = "", "argv"_a = std::vector<std::string>{},
        "evaluate in memory: (column names, arrays owning the run's buffers, metrics JSON bytes, notes, "
        "estimate column names, arrays owning the estimates' buffers (rls; else empty)).");
  m.def("simulate_arrays", &simulate_arrays, "options"_a, "output"_a = "",
        "simulate in memory: (column names, arrays owning the log's buffers, metadata JSON bytes, the command line "
        "recorded: rebuilt from the request and simulate's option table).");
  m.def("validate_arrays", &validate_arrays, "logs"_a, "params_file"_a, "params_document"_a.none(), "options"_a,
        "output"_a = "", "table"_a = "", "record"_a = false,
        "validate in memory: (validation JSON bytes, table column names, the text column, the numeric columns, "
        "warnings, the command line recorded (record: rebuilt from the request and validate's option table; else "
        "[])).");
  m.def("compensate_arrays", &compensate_arrays, "params_file"_a, "params_document"_a.none(), "t"_a.none(),
        "u_d"_a.none(), "options"_a, "output"_a = "", "record"_a = false,
        "compensate in memory: (column names, arrays owning the command's buffers, the CSV's comment lines, the "
        "command line recorded (record: rebuilt from the request and compensate's option table; else [])).");
  m.def("option_table", &option_table, "command"_a,
        "A command's options as its table declares them (the command line, these keywords and docs/cli.md are "
        "made from it): a list of dicts with flags, keyword, type, unit, default, help, recorded, check, choices, excludes.");
  m.def("is_library_buffer", [](const Array& a) { return is_library_buffer(a.data(), a.shape(0)); }, "a"_a,
        "True where the array's memory is a library vector handed to numpy whole (read_log's, evaluate's, "
        "simulate's arrays: no copy was made).");
  m.def("model_apply", &model_apply, "document"_a, "v"_a, "u0"_a = 0.0, "dt"_a = nb::none(), "t"_a = nb::none(),
        "The model of a parameter document (JSON text) over the input v [input unit] from output u0; a rate PI "
        "needs its sample period: dt [s], or t, the sample times [s] (their mean period, as the commands).");
  void register_compensator(nb::module_&); register_compensator(m);  // compensator.cpp
}
