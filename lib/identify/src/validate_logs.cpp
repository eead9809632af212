#include "cablelash/identify/validate_logs.hpp"
#include "cablelash/core/cancel.hpp"

#include <cmath>
#include <exception>
#include <tuple>
#include <filesystem>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/identify/joint_fit.hpp"
#include "cablelash/identify/model_choice.hpp"
#include "cablelash/identify/solver_messages.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/provenance_json.hpp"

namespace cablelash {

namespace {

/// A number of a validate table: a non-finite one (the errors of a log near 1e300 overflow
/// their squares) refused naming the log and the column; the writer's "cannot write a
/// non-finite number (inf)" named neither (issue 28).
std::string table_number(double x, const std::string& log, const char* column) {
  if (!std::isfinite(x))
    throw DataError(log + ": " + column + " is " + message_number(x) +
                    ", not a finite number: the log's errors overflow a double (values near 1e300?); scale the log");
  return format_number(x);
}

std::string stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

/// Runs body(i) for i in [0, n) on `threads`; rethrows the first failure in index order.
template <class Body>
void for_each_log(std::size_t n, unsigned threads, const Body& body) {
  std::vector<std::exception_ptr> failures(n);
  tbb::task_arena arena(threads == 0 ? tbb::task_arena::automatic : static_cast<int>(threads));
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      try {
        body(i);
      } catch (...) {
        failures[i] = std::current_exception();
      }
    });
  });
  for (const std::exception_ptr& f : failures)
    if (f) std::rethrow_exception(f);
}

nlohmann::json window_json(const IdentifyRequest& r) {
  return {{"from_s", r.from_s ? nlohmann::json(*r.from_s) : nlohmann::json(nullptr)},
          {"to_s", r.to_s ? nlohmann::json(*r.to_s) : nlohmann::json(nullptr)}};
}

/// What every validate document starts with (scores of a params file, --cross, --leave-one-out).
nlohmann::json validate_document(const std::string& iu, const std::string& ou, const IdentifyRequest& read) {
  return {{"schema_version", 1},
          {"tool", "cablelash validate"},
          {"version", kVersion},
          {"units", {{"input", iu}, {"output", ou}, {"rms", ou}, {"max", ou}, {"time", "s"}}},
          {"window", window_json(read)},
          {"start", "each log's own first output"}};
}


/// The model's score in an offset mode (simulated from the log's first output, as today).
OffsetScore score_in_mode(const HysteresisModel& model, const LoggedSeries& l, const OffsetMode& mode,
                          double input_frequency_hz) {
  const std::vector<double> y = model.apply_from(l.v, l.u.front());
  return score_offset(l.t, y, l.u, mode, input_frequency_hz);
}

/// --leave-one-out: the joint PI on all logs but one, scored on that one; the documents.
ValidateReport& leave_one_out_validation(const ValidateRequest& q, const IdentifyRequest& read, const ModelSpec& spec,
                                         const OffsetMode& mode, std::vector<LoggedSeries>& series,
                                         ValidateReport& report) {
  const std::size_t n = series.size();
  std::vector<JointLog> logs;
  for (std::size_t i = 0; i < n; ++i) logs.push_back({q.logs[i], series[i].t, series[i].v, series[i].u});
  JointFitOptions o;
  o.spec = spec;
  o.thresholds = read.thresholds;
  o.loss = RobustLoss::parse(read.loss);
  o.input_unit = read.input_unit;
  o.output_unit = read.output_unit;
  const std::vector<LeftOut> left = leave_one_out(logs, o, mode, q.threads);
  std::tie(report.mean_rms, report.worst_rms) = mean_and_worst(left);
  std::size_t worst = 0;
  for (std::size_t i = 0; i < n; ++i) {
    report.logs[i].log = q.logs[i];
    report.logs[i].offset = left[i].score;
    report.logs[i].fit_offset = left[i].fit_offset;
    if (left[i].score.rms > left[worst].score.rms) worst = i;
  }
  for (LoggedSeries& l : series)
    for (std::string& w : l.warnings) report.warnings.push_back(std::move(w));
  for (std::string& m : take_solver_messages()) report.warnings.push_back(std::move(m));
  const std::string& iu = report.input_unit;
  const std::string& ou = report.output_unit;
  nlohmann::json rows = nlohmann::json::array();
  for (const LogValidation& l : report.logs) {
    nlohmann::json e = offset_score_to_json(l.offset, ou);
    e["log"] = l.log;
    e["fit_offset"] = l.fit_offset;
    rows.push_back(e);
  }
  nlohmann::json& doc = report.document;
  doc = validate_document(iu, ou, read);
  doc["leave_one_out"] = nlohmann::json{{"model", spec.describe()},
                            {"fit", "one shape for the other logs, each its own offset (identify --joint --model " +
                                        spec.describe() + "); scored at their mean offset"},
                            {"offset", mode.describe()},
                            {"logs", rows},
                            {"mean_rms", report.mean_rms},
                            {"worst_rms", report.worst_rms},
                            {"worst_log", q.logs[worst]},
                            {"unit", ou}};
  doc["provenance"] = provenance_to_json({"", "", ""});
  std::string& csv = report.table_csv;
  csv = "# " + provenance_comment(doc["provenance"]) + "\n# cablelash validate --leave-one-out: the joint " +
        spec.describe() + " fitted on every other log, scored on each log from its first output, offset " +
        mode.describe() + "; rms, mean (the offset left), rms_about_mean (the shape), max [" + ou +
        "]; scored_from_s, window_s [s]; fit_offset [" + ou + "] the other logs' mean offset; mean rms " +
        format_number(report.mean_rms) + ", worst " + format_number(report.worst_rms) + "\n";
  csv += "log,rms,mean,rms_about_mean,max,samples,scored_from_s,window_s,fit_offset\n";
  for (const LogValidation& l : report.logs) {
    const OffsetScore& x = l.offset;
    csv += csv_field(l.log) + "," + table_number(x.rms, l.log, "rms") + "," + table_number(x.mean, l.log, "mean") + "," +
           table_number(x.rms_about_mean, l.log, "rms_about_mean") + "," + table_number(x.max, l.log, "max") + "," +
           std::to_string(x.samples) + "," + format_number(x.scored_from_s) + "," + format_number(x.window_s) + "," +
           table_number(l.fit_offset, l.log, "fit_offset") + "\n";
  }
  OutputSet out;
  for (const std::string& log : q.logs) out.add_input(log, "the input");
  if (!q.output.empty()) out.add(q.output, format_json(doc, q.output), "validation");
  if (!q.table.empty()) out.add(q.table, csv, "leave-one-out table");
  out.commit();
  return report;
}

}  // namespace

ValidateReport run_validate(const ValidateRequest& request) {
  // The command's usage rules (what goes with --params, what with --cross), then the
  // outputs, all before the work.
  ValidateRequest q = request;
  const OffsetMode offset_mode = OffsetMode::parse(q.offset);
  if (q.leave_one_out && (q.cross || !q.params_file.empty()))
    throw UsageError(std::string("--leave-one-out and ") + (q.cross ? "--cross" : "--params") +
                     " exclude each other: give one");
  if (q.cross && !q.params_file.empty()) throw UsageError("--params and --cross exclude each other: give one");
  if (!q.cross && !q.leave_one_out && q.params_file.empty())
    throw UsageError("give --params P.json (the model to score) or --cross");  // (or --leave-one-out: its --help)
  if (!q.params_file.empty() && q.read.model != "backlash")
    throw UsageError("--model: the params file is the model scored; --model is for --cross and --leave-one-out");
  const ModelSpec spec = ModelSpec::parse(q.read.model);
  const bool fits_here = q.cross || q.leave_one_out;
  if (q.leave_one_out && spec.kind != "pi")
    throw UsageError("--leave-one-out: fits the joint pi or pi:rate (one shape, each log its own offset): give "
                     "--model pi or pi:rate, not " + spec.describe() + " (--cross fits each log on its own)");
  if (fits_here) {
    const char* what = q.cross ? "--cross" : "--leave-one-out";
    if (q.logs.size() < 2) throw UsageError(std::string(what) + ": give at least two logs");
    if (q.read.input_column.empty() || q.read.output_column.empty())
      throw UsageError(std::string(what) + ": give --input-col and --output-col (the logs are fitted here)");
    q.read.input_unit = q.input_unit.empty() ? "deg" : q.input_unit;
    q.read.output_unit = q.output_unit.empty() ? "deg" : q.output_unit;
  } else if (!q.input_unit.empty() || !q.output_unit.empty()) {
    throw UsageError("--input-units/--output-units: the params file's units are used; they are for --cross and "
                     "--leave-one-out");
  }
  {
    OutputSet declared;  // checked before the work; written at the end
    for (const std::string& log : q.logs) declared.add_input(log, "the input");
    if (!q.params_document) declared.add_input(q.params_file, "--params");
    declared.declare(q.output, "-o");
    declared.declare(q.table, "--table");
    declared.check();
  }
  if (q.logs.empty()) throw FieldError(Problem{"logs", "", "give at least one log"});
  if (fits_here == !q.params_file.empty())
    throw FieldError(Problem{"params_file", q.params_file, "give a params file, --cross or --leave-one-out, one of them"});
  if (q.read.holdout > 0.0) throw FieldError(number_problem("holdout", q.read.holdout, "is identify's, not validate's"));
  ValidateReport report;
  IdentifyRequest read = q.read;
  if (!fits_here) {
    report.params = q.params_document ? model_from_json(*q.params_document, q.params_file, PiVariants::rate)
                                      : read_model_file(q.params_file, PiVariants::rate);
    const nlohmann::json doc =
        q.params_document ? *q.params_document : parse_json_strict(read_file(q.params_file), q.params_file);
    // The columns the file was fitted on, unless given: a log of the same rig has them.
    const auto column = [&](const char* key) {
      const nlohmann::json* c = &doc;
      for (const char* k : {"inputs", "columns", key}) {
        if (!c->is_object() || !c->contains(k)) return std::string();
        c = &(*c)[k];
      }
      return c->is_string() ? c->get<std::string>() : std::string();
    };
    if (read.input_column.empty()) read.input_column = column("input");
    if (read.output_column.empty()) read.output_column = column("output");
    if (read.time_column.empty() && read.sample_rate_hz == 0.0) read.time_column = column("time");
    if (read.input_column.empty() || read.output_column.empty())
      throw FieldError(Problem{read.input_column.empty() ? "input_column" : "output_column", "",
                               "is needed: " + quote_for_message(q.params_file, 200) + " names no columns"});
    read.input_unit = report.params.input_unit;
    read.output_unit = report.params.output_unit;
  }
  report.input_unit = read.input_unit;
  report.output_unit = read.output_unit;
  const std::size_t n = q.logs.size();
  std::vector<LoggedSeries> series(n);
  report.logs.resize(n);
  if (q.cross) report.fits.resize(n), report.fitted_models.resize(n);
  for_each_log(n, q.threads, [&](std::size_t i) {
    throw_if_cancelled();  // between the logs (a fit stops between its solver's iterations)
    IdentifyRequest one = read;
    one.log = q.logs[i];
    series[i] = read_identify_log(one);
    if (q.cross) {
      const IdentifyReport fit = identify_series(one, series[i]);
      if (spec.kind == "backlash") {
        report.fits[i] = fit.result.params;
        report.fitted_models[i] = ModelFile{fit.result.params, read.input_unit, read.output_unit};
      } else {
        report.fitted_models[i] = model_from_json(fit.document, q.logs[i], PiVariants::rate);
      }
    }
  });
  if (q.leave_one_out) return std::move(leave_one_out_validation(q, read, spec, offset_mode, series, report));
  // The model interface: a params file of any kind (backlash, PI, rate PI) scores the same
  // way. A rate PI runs at each log's mean sample period (as identify fitted it): one model
  // per log.
  const bool per_log = q.cross || report.params.rate_pi() != nullptr;
  std::vector<std::shared_ptr<const HysteresisModel>> models;
  if (q.cross)
    for (std::size_t i = 0; i < n; ++i) models.push_back(report.fitted_models[i].model_over(series[i].t, series[i].source.file));
  else if (per_log)
    for (const LoggedSeries& l : series) models.push_back(report.params.model_over(l.t, l.source.file));
  else
    models.push_back(report.params.model());
  const auto model = [&](std::size_t i) -> const HysteresisModel& { return *models[per_log ? i : 0]; };
  if (q.cross) report.cross.assign(n, std::vector<double>(n, 0.0));
  for_each_log(n, q.threads, [&](std::size_t j) {
    throw_if_cancelled();
    report.logs[j].log = q.logs[j];
    report.logs[j].score = score_model(model(j), series[j].t, series[j].v, series[j].u);
    report.logs[j].offset = score_in_mode(model(j), series[j], offset_mode, report.logs[j].score.input.frequency_hz);
    if (q.cross) {
      // The rate PI fitted on log i runs at log j's period; the cell is the offset mode's rms
      // (fixed: today's, every sample).
      const bool fixed = offset_mode.kind == OffsetMode::Kind::fixed;
      for (std::size_t i = 0; i < n; ++i) {
        if (i == j) {
          report.cross[i][j] = fixed ? report.logs[j].score.rms : report.logs[j].offset.rms;
          continue;
        }
        const auto mi = report.fitted_models[i].model_over(series[j].t, series[j].source.file);
        report.cross[i][j] = fixed ? score_model(*mi, series[j].t, series[j].v, series[j].u).rms
                                   : score_in_mode(*mi, series[j], offset_mode, report.logs[j].score.input.frequency_hz).rms;
      }
    }
  });
  // Each log's reading warnings (a sample rate that replaces its times), in log order,
  // then the solver's.
  for (LoggedSeries& l : series)
    for (std::string& w : l.warnings) report.warnings.push_back(std::move(w));
  for (std::string& m : take_solver_messages()) report.warnings.push_back(std::move(m));

  // The documents.
  const std::string& iu = report.input_unit;
  const std::string& ou = report.output_unit;
  nlohmann::json logs = nlohmann::json::array();
  for (std::size_t j = 0; j < n; ++j) {
    const LogValidation& l = report.logs[j];
    nlohmann::json e = score_to_json(l.score, iu, ou);
    e["log"] = l.log;
    e["offset"] = offset_score_to_json(l.offset, ou);
    if (!q.cross && report.params.rate_pi() != nullptr) {  // the period the rate's window counts
      const auto& m = static_cast<const RatePiModel&>(*models[j]);
      e["rate_window"] = {{"sample_period_s", m.sample_period_s()}, {"samples", m.window_samples()},
                          {"window_s", m.params().rate_window_s}};
    }
    logs.push_back(e);
  }
  nlohmann::json& doc = report.document;
  doc = validate_document(iu, ou, read);
  doc["logs"] = logs;
  // What made the files (issue 18): the command and, scoring a params file, its hash.
  doc["provenance"] = provenance_to_json({q.cross ? "" : params_hash(report.params), "", ""});
  std::string& csv = report.table_csv;
  if (!q.cross) {
    doc["params_file"] = q.params_file;
    doc["model"] = model_to_json(report.params);
    csv = "# " + provenance_comment(doc["provenance"]) + "\n# cablelash validate: " + csv_field(q.params_file) + " on each log from its first output, per cycle of "
          "the input (minimum to minimum); t [s], rms and max of simulated - measured [" + ou + "]\n";
    csv += "log,cycle,t_start,t_end,samples,rms,max,whole\n";
    for (const LogValidation& l : report.logs)
      for (const CycleScore& c : l.score.cycles)
        csv += csv_field(l.log) + "," + std::to_string(c.index) + "," + format_number(c.t_start) + "," +
               format_number(c.t_end) + "," + std::to_string(c.samples) + "," +
               table_number(c.rms, l.log, "cycle rms") + "," + table_number(c.max, l.log, "cycle max") + "," +
               (c.whole ? "1" : "0") + "\n";
  } else {
    nlohmann::json fits = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i)
      if (spec.kind == "backlash")
        fits.push_back({{"log", q.logs[i]}, {"method", read.method}, {"m", report.fits[i].m},
                        {"c_r", report.fits[i].c_r}, {"c_l", report.fits[i].c_l}, {"width", report.fits[i].width()}});
      else
        fits.push_back({{"log", q.logs[i]}, {"method", "nnls"}, {"model", model_to_json(report.fitted_models[i])}});
    std::vector<std::string> names;
    for (const std::string& l : q.logs) names.push_back(stem(l));
    doc["cross"] = {{"fitted_on", names}, {"scored_on", names}, {"rms", report.cross}, {"unit", ou},
                    {"fits", fits}};
    if (spec.kind != "backlash") doc["cross"]["model"] = spec.describe();
    if (offset_mode.kind != OffsetMode::Kind::fixed) doc["cross"]["offset"] = offset_mode.describe();
    const std::string fitted = spec.kind == "backlash" ? read.method : spec.describe();
    const std::string offset_words =
        offset_mode.kind == OffsetMode::Kind::fixed ? "" : ", offset " + offset_mode.describe() + " (scored after its window)";
    csv = "# " + provenance_comment(doc["provenance"]) + "\n# cablelash validate --cross: rms [" + ou + "] of the " + fitted +
          " fit of each row's log simulated on each column's log from its first output" + offset_words + "\n";
    csv += "fitted_on";
    for (const std::string& s : names) csv += "," + csv_field(s);
    csv += "\n";
    for (std::size_t i = 0; i < n; ++i) {
      csv += csv_field(names[i]);
      for (std::size_t j = 0; j < n; ++j) csv += "," + format_number(report.cross[i][j]);
      csv += "\n";
    }
  }
  OutputSet out;
  for (const std::string& log : q.logs) out.add_input(log, "the input");
  if (!q.params_document) out.add_input(q.params_file, "--params");
  if (!q.output.empty()) out.add(q.output, format_json(doc, q.output), "validation");
  if (!q.table.empty()) out.add(q.table, csv, q.cross ? "cross matrix" : "per-cycle table");
  out.commit();
  return report;
}

std::string validate_summary(const ValidateReport& r) {
  const auto g = [](double x) { return format_significant(x, 4); };
  std::string o;
  if (!r.document.contains("leave_one_out") && r.cross.empty()) {
    const std::shared_ptr<const HysteresisModel> m = r.params.at_zero_rate();  // the slope: at any period
    const std::string kind = r.params.rate_pi() ? "rate-dependent pi" : std::string(r.params.kind());
    o = "validate: " + kind + " model, slope " + g(m->slope()) + " " + r.output_unit + "/" +
        r.input_unit + " (rms, max, line in " + r.output_unit + ")\n";
    for (const LogValidation& l : r.logs) {
      o += "  " + quote_for_message(l.log, 120) + ": rms " + g(l.score.rms) + ", max " + g(l.score.max) + ", line " +
           g(l.score.rms_linear) + ", " + std::to_string(l.score.cycles.size()) + " cycles";
      o += l.offset.mode == "fixed" ? "; " : "; offset " + l.offset.mode + ": rms " + g(l.offset.rms) + ", ";
      o += "mean " + g(l.offset.mean) + ", about the mean " + g(l.offset.rms_about_mean) + "\n";
    }
    return o;
  }
  if (r.cross.empty()) {  // leave-one-out
    o = "validate --leave-one-out: rms [" + r.output_unit + "] of each log scored by the fit of the others, offset " +
        r.logs.front().offset.mode + "\n";
    for (const LogValidation& l : r.logs)
      o += "  " + quote_for_message(l.log, 120) + ": rms " + g(l.offset.rms) + " (mean " + g(l.offset.mean) +
           ", about the mean " + g(l.offset.rms_about_mean) + ")\n";
    o += "  mean " + g(r.mean_rms) + ", worst " + g(r.worst_rms) + "\n";
    return o;
  }
  o = "validate --cross: rms [" + r.output_unit + "], rows fitted on, columns scored on\n";
  for (std::size_t i = 0; i < r.cross.size(); ++i) {
    o += "  " + quote_for_message(stem(r.logs[i].log), 40) + ":";
    for (const double x : r.cross[i]) o += " " + g(x);
    o += "\n";
  }
  return o;
}

}  // namespace cablelash
