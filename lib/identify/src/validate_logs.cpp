#include "cablelash/identify/validate_logs.hpp"
#include "cablelash/core/cancel.hpp"

#include <exception>
#include <filesystem>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/identify/solver_messages.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/provenance_json.hpp"

namespace cablelash {

namespace {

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

}  // namespace

ValidateReport run_validate(const ValidateRequest& request) {
  // The command's usage rules (what goes with --params, what with --cross), then the
  // outputs, all before the work.
  ValidateRequest q = request;
  if (q.cross && !q.params_file.empty()) throw UsageError("--params and --cross exclude each other: give one");
  if (!q.cross && q.params_file.empty()) throw UsageError("give --params P.json (the model to score) or --cross");
  if (q.cross) {
    if (q.logs.size() < 2) throw UsageError("--cross: give at least two logs");
    if (q.read.input_column.empty() || q.read.output_column.empty())
      throw UsageError("--cross: give --input-col and --output-col (the logs are fitted here)");
    q.read.input_unit = q.input_unit.empty() ? "deg" : q.input_unit;
    q.read.output_unit = q.output_unit.empty() ? "deg" : q.output_unit;
  } else if (!q.input_unit.empty() || !q.output_unit.empty()) {
    throw UsageError("--input-units/--output-units: the params file's units are used; they are for --cross");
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
  if (q.cross == !q.params_file.empty())
    throw FieldError(Problem{"params_file", q.params_file, "give a params file or --cross, one of them"});
  if (q.read.holdout > 0.0) throw FieldError(number_problem("holdout", q.read.holdout, "is identify's, not validate's"));
  ValidateReport report;
  IdentifyRequest read = q.read;
  if (!q.cross) {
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
  if (q.cross) report.fits.resize(n);
  for_each_log(n, q.threads, [&](std::size_t i) {
    throw_if_cancelled();  // between the logs (a fit stops between its solver's iterations)
    IdentifyRequest one = read;
    one.log = q.logs[i];
    series[i] = read_identify_log(one);
    if (q.cross) report.fits[i] = identify_series(one, series[i]).result.params;
  });
  // The model interface: a params file of any kind (backlash, PI, rate PI) scores the same
  // way. A rate PI runs at each log's mean sample period (as identify fitted it): one model
  // per log.
  const bool per_log = q.cross || report.params.rate_pi() != nullptr;
  std::vector<std::shared_ptr<const HysteresisModel>> models;
  if (q.cross)
    for (const BacklashParams& p : report.fits) models.push_back(ModelFile{p, read.input_unit, read.output_unit}.model());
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
    if (q.cross)
      for (std::size_t i = 0; i < n; ++i)
        report.cross[i][j] = i == j ? report.logs[j].score.rms
                                    : score_model(model(i), series[j].t, series[j].v, series[j].u).rms;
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
    if (!q.cross && report.params.rate_pi() != nullptr) {  // the period the rate's window counts
      const auto& m = static_cast<const RatePiModel&>(*models[j]);
      e["rate_window"] = {{"sample_period_s", m.sample_period_s()}, {"samples", m.window_samples()},
                          {"window_s", m.params().rate_window_s}};
    }
    logs.push_back(e);
  }
  nlohmann::json& doc = report.document;
  doc = {{"schema_version", 1},
         {"tool", "cablelash validate"},
         {"version", kVersion},
         {"units", {{"input", iu}, {"output", ou}, {"rms", ou}, {"max", ou}, {"time", "s"}}},
         {"window", window_json(read)},
         {"start", "each log's own first output"},
         {"logs", logs}};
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
               format_number(c.t_end) + "," + std::to_string(c.samples) + "," + format_number(c.rms) + "," +
               format_number(c.max) + "," + (c.whole ? "1" : "0") + "\n";
  } else {
    nlohmann::json fits = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i)
      fits.push_back({{"log", q.logs[i]}, {"method", read.method}, {"m", report.fits[i].m},
                      {"c_r", report.fits[i].c_r}, {"c_l", report.fits[i].c_l}, {"width", report.fits[i].width()}});
    std::vector<std::string> names;
    for (const std::string& l : q.logs) names.push_back(stem(l));
    doc["cross"] = {{"fitted_on", names}, {"scored_on", names}, {"rms", report.cross}, {"unit", ou},
                    {"fits", fits}};
    csv = "# " + provenance_comment(doc["provenance"]) + "\n# cablelash validate --cross: rms [" + ou + "] of the " + read.method +
          " fit of each row's log simulated on each column's log from its first output\n";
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
  if (r.cross.empty()) {
    const std::shared_ptr<const HysteresisModel> m = r.params.at_zero_rate();  // the slope: at any period
    const std::string kind = r.params.rate_pi() ? "rate-dependent pi" : std::string(r.params.kind());
    o = "validate: " + kind + " model, slope " + g(m->slope()) + " " + r.output_unit + "/" +
        r.input_unit + " (rms, max, line in " + r.output_unit + ")\n";
    for (const LogValidation& l : r.logs)
      o += "  " + quote_for_message(l.log, 120) + ": rms " + g(l.score.rms) + ", max " + g(l.score.max) + ", line " +
           g(l.score.rms_linear) + ", " + std::to_string(l.score.cycles.size()) + " cycles\n";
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
