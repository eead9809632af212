#include "cablelash/identify/identify_log.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/core/backlash_model.hpp"
#include "cablelash/identify/model_choice.hpp"
#include "cablelash/identify/outliers.hpp"
#include "cablelash/identify/solver_messages.hpp"
#include "cablelash/identify/validate.hpp"
#include "cablelash/io/csv_input.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/json_reader.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "checked_series.hpp"

#include <tbb/parallel_invoke.h>

namespace cablelash {

namespace {

/// The log's path as the params file records it: relative to the params file's folder
/// (read back from there wherever the pair is moved), as given for stdin or stdout.
std::string recorded_path(const std::string& log, const std::string& params) {
  if (log == "-" || params.empty() || params == "-" || params.rfind("/dev/", 0) == 0) return log;
  std::error_code ec;
  const std::filesystem::path from = std::filesystem::weakly_canonical(std::filesystem::absolute(params, ec).parent_path(), ec);
  const std::filesystem::path to = std::filesystem::weakly_canonical(std::filesystem::absolute(log, ec), ec);
  if (ec) return log;
  const std::filesystem::path rel = to.lexically_relative(from);
  return rel.empty() ? log : rel.string();
}

}  // namespace

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

/// Periods and windows the log can resolve, and the memory and work they imply, checked
/// before any fitting: a window or reset period below the sample interval would only
/// repeat work (for hours) without telling anything new.
void check_against_sampling(const IdentifyRequest& a, const std::vector<double>& t, const std::string& log) {
  const double span = t.back() - t.front();                          // [s]
  const double dt = span / static_cast<double>(t.size() - 1);        // [s] mean sample interval
  const std::string interval = message_number(dt) + " s of " + quote_for_message(log);
  if (a.method == "windowed") {
    if (a.window_s < 10.0 * dt)
      throw FieldError(number_problem("window_s", a.window_s,
                                      "must cover at least 10 sample intervals (10 x " + interval + ")"));
    if (a.window_step_s > 0.0 && a.window_step_s < dt)
      throw FieldError(number_problem("window_step_s", a.window_step_s,
                                      "must be at least the sample interval " + interval));
    const double step = a.window_step_s > 0.0 ? a.window_step_s : a.window_s / 10.0;
    const double windows = std::max(0.0, (span - a.window_s) / step) + 2.0;
    require_memory({windows * 200.0, message_number(windows) + " windows x 200 B of trace", {"window_s", "step_s"}},
                   a.max_memory_bytes);
  }
  if (a.method == "rls" && a.rls.reset_period_s > 0.0 && a.rls.reset_period_s < dt)
    throw FieldError(number_problem("reset_period_s", a.rls.reset_period_s,
                                    "must be 0 (never) or at least the sample interval " + interval));
}

}  // namespace

CheckResult IdentifyRequest::check() const {
  if (method != "batch" && method != "output-error" && method != "rls" && method != "windowed")
    return Problem{"method", "\"" + method + "\"", "must be batch, output-error, rls or windowed"};
  if (!trace_file.empty() && method != "rls" && method != "windowed")
    return Problem{"trace_file", "", "is written by the rls and windowed methods only"};
  if (max_iterations < 0) return Problem{"max_iterations", std::to_string(max_iterations), "must be >= 0 (0: default)"};
  if (!(std::isfinite(sample_rate_hz) && sample_rate_hz >= 0.0))
    return number_problem("sample_rate_hz", sample_rate_hz, "must be >= 0 (0: from the time column)");
  if (from_s && !std::isfinite(*from_s)) return number_problem("from_s", *from_s, "must be finite");
  if (to_s && !std::isfinite(*to_s)) return number_problem("to_s", *to_s, "must be finite");
  if (from_s && to_s && !(*from_s < *to_s))
    return Problem{"to_s", message_number(*to_s), "must be above {1} (" + message_number(*from_s) + " s)", {"from_s"}};
  if (!(std::isfinite(holdout) && holdout >= 0.0 && holdout < 1.0))
    return number_problem("holdout", holdout, "must be in [0, 1): the fraction of the time held out");
  return std::nullopt;
}

LoggedSeries read_identify_log(const IdentifyRequest& a) {
  throw_if(a.check());
  CsvReadOptions ro;
  ro.delimiter = a.delimiter;

  const CsvInput input(a.log);  // read once: "-", FIFOs and /dev/stdin work
  // Time: the named column, else a column called time/t, else the sample rate.
  std::string time_col = a.time_column;
  std::string found_time_col;  // a column called time/t, if any
  if (time_col.empty()) {
    for (const auto& name : input.header(ro)) {
      const std::string l = lower(name);
      if (l == "time" || l == "t" || l == "time_s" || l == "time [s]" || l == "t [s]") {
        found_time_col = name;
        break;
      }
    }
  }
  LoggedSeries log;
  if (a.sample_rate_hz > 0.0 && !a.time_column.empty())
    throw FieldError(Problem{"sample_rate_hz", message_number(a.sample_rate_hz),
                             "and {1} exclude each other: give one", {"time_column"}});
  if (a.sample_rate_hz > 0.0 && !found_time_col.empty())
    log.warnings.push_back("the sample rate given (" + message_number(a.sample_rate_hz) +
                           " Hz) replaces the times in column \"" + quote_for_message(found_time_col) + "\" of " +
                           quote_for_message(a.log, 200));
  if (time_col.empty() && !(a.sample_rate_hz > 0.0)) {
    time_col = found_time_col;
    if (time_col.empty())
      throw FieldError(Problem{"time_column", "", "is needed: " + quote_for_message(a.log, 200) +
                                                  " has no column named time or t (or give the sample rate)"});
  }
  std::vector<ColumnSelector> sel{ColumnSelector::parse(a.input_column), ColumnSelector::parse(a.output_column)};
  if (!time_col.empty()) sel.push_back(ColumnSelector::parse(time_col));
  ro.min_rows = 10;
  CsvTable table = input.read(sel, ro);
  // The checks of the columns read, side by side (each one or two passes over its column):
  // the gross outliers of each, and the hash of the whole input and output (before
  // --from/--to, as report reads the log again). Refused below in the order named there.
  GrossOutliers outliers_t, outliers_v, outliers_u;
  std::string hash;
  tbb::parallel_invoke([&] { if (!time_col.empty()) outliers_t = find_gross_outliers(table.columns[2]); },
                       [&] { outliers_v = find_gross_outliers(table.columns[0]); },
                       [&] { outliers_u = find_gross_outliers(table.columns[1]); },
                       [&] { hash = samples_hash({table.columns[0], table.columns[1]}); });
  std::vector<double> t;
  if (!time_col.empty()) {
    // A corrupt time first: "not increasing" or the sampling would be blamed instead.
    refuse_gross_outliers(table, 2, outliers_t);
    require_increasing(table, 2);
    t = std::move(table.columns[2]);
  } else {
    t.resize(table.rows());
    for (std::size_t i = 0; i < t.size(); ++i) t[i] = static_cast<double>(i) / a.sample_rate_hz;
  }
  log.rows = t.size();
  // The window [from, to) of the log's own times: the rows a CSV cut by hand would keep.
  std::size_t first = 0, last = t.size();
  if (a.from_s) first = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), *a.from_s) - t.begin());
  if (a.to_s) last = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), *a.to_s) - t.begin());
  if (last < first + 10) {
    const double from = a.from_s.value_or(t.front()), to = a.to_s.value_or(t.back());
    throw FieldError(Problem{a.from_s ? "from_s" : "to_s", message_number(a.from_s ? from : to),
                             "leaves " + std::to_string(last > first ? last - first : 0) + " rows of " +
                                 quote_for_message(a.log, 200) + " (times " + message_number(t.front()) + " to " +
                                 message_number(t.back()) + " s); at least 10 are needed"});
  }
  auto cut = [&](std::vector<double>& x) {
    if (first == 0 && last == x.size()) return std::move(x);
    return std::vector<double>(x.begin() + static_cast<std::ptrdiff_t>(first),
                               x.begin() + static_cast<std::ptrdiff_t>(last));
  };
  log.t = cut(t);
  check_against_sampling(a, log.t, table.source);
  refuse_gross_outliers(table, 0, outliers_v);
  refuse_gross_outliers(table, 1, outliers_u);
  log.v = cut(table.columns[0]);
  log.u = cut(table.columns[1]);

  IdentifySource& src = log.source;
  src.file = recorded_path(a.log, a.output);
  src.samples_hash = hash;
  src.time_column = time_col.empty() ? "" : table.names[2];
  src.input_column = table.names[0];
  src.output_column = table.names[1];
  src.input_unit = a.input_unit;
  src.output_unit = a.output_unit;
  return log;
}

namespace {

/// The chosen method on t, v, u (the whole window, or its fitted part). `series_checked`:
/// they are (part of) a log read_identify_log read, whose rules are check_lengths' (the CSV
/// reader refuses NaN and infinity, the time passed require_increasing), so batch does not
/// check the 10^7 samples again.
IdentificationResult fit_method(const IdentifyRequest& a, std::span<const double> t, std::span<const double> v,
                                std::span<const double> u, nlohmann::json& opt, bool series_checked) {
  const RobustLoss loss = RobustLoss::parse(a.loss);
  BatchOptions batch;
  batch.moving = a.moving;
  batch.loss = loss;
  if (a.max_iterations > 0) batch.max_iterations = a.max_iterations;
  // What the data cannot support is about this log: its name starts the message.
  try {
    if (a.method == "batch")
      return series_checked ? detail::identify_batch_checked(t, v, u, batch) : identify_batch(t, v, u, batch);
    if (a.method == "output-error") {
      OutputErrorOptions o;
      o.batch = batch;
      if (a.max_iterations > 0) o.max_iterations = a.max_iterations;
      opt["max_iterations"] = o.max_iterations;
      return identify_output_error(t, v, u, o);
    }
    if (a.method == "rls") {
      RlsOptions o = a.rls;
      o.moving = a.moving;
      opt.erase("loss");
      opt["forgetting"] = o.forgetting;
      opt["initial_covariance"] = o.initial_covariance;
      opt["reset_trace_floor"] = o.reset_trace_floor;
      opt["reset_period_s"] = o.reset_period_s;
      opt["trace_interval_s"] = o.trace_interval_s;
      return identify_rls(t, v, u, o);
    }
    WindowedOptions o;
    o.batch = batch;
    o.window_s = a.window_s;
    o.step_s = a.window_step_s;
    opt["window_s"] = o.window_s;
    opt["window_step_s"] = o.step_s > 0.0 ? o.step_s : o.window_s / 10.0;
    return identify_windowed(t, v, u, o);
  } catch (const FieldError&) {
    throw;
  } catch (const DataError& e) {
    throw DataError(quote_for_message(a.log, 200) + ": " + e.what());
  }
}

using BacklashFitter = std::function<IdentificationResult(const std::vector<double>&, const std::vector<double>&,
                                                          const std::vector<double>&)>;

std::string rms_text(double x, const std::string& unit) { return format_significant(x, 4) + " " + unit; }

/// --model pi / auto / --holdout: fits each candidate on the first part, scores all on
/// both parts, keeps the chosen one's document (with the selection when there is one).
nlohmann::json identify_models(const IdentifyRequest& a, const std::vector<double>& t, const std::vector<double>& v,
                               const std::vector<double>& u, const RobustLoss& loss, const BacklashFitter& fit_backlash,
                               IdentifyReport& report) {
  const ModelSpec spec = ModelSpec::parse(a.model);
  const double holdout = a.holdout > 0.0 ? a.holdout : (spec.kind == "auto" ? 0.3 : 0.0);
  const std::size_t n = v.size(), nf = fit_samples(t, holdout);
  const std::vector<double> tf(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(nf));
  const std::vector<double> vf(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(nf));
  const std::vector<double> uf(u.begin(), u.begin() + static_cast<std::ptrdiff_t>(nf));
  const IdentifySource& src = report.source;
  std::vector<ModelScore> scores;
  std::vector<nlohmann::json> docs;
  // --model auto: a candidate the fit part cannot identify (a backlash whose c_l no
  // stroke reaches, after --holdout 0.95) is dropped and said, not the run's end.
  std::optional<IdentificationResult> backlash_fit;
  if (spec.kind == "backlash") backlash_fit = fit_backlash(tf, vf, uf);
  if (spec.kind == "auto") try {
      backlash_fit = fit_backlash(tf, vf, uf);
    } catch (const FieldError&) {
      throw;
    } catch (const DataError& e) {
      report.warnings.push_back("--model auto: the backlash candidate is dropped: its fit on the first " +
                                std::to_string(nf) + " samples failed: " + e.what());
    }
  if (backlash_fit) {
    IdentificationResult r = *backlash_fit;
    const BacklashModel model(r.params);
    ModelScore s{"backlash", "backlash (" + r.method + ")", simulated_rms(model, v, u, 0, nf),
                 simulated_rms(model, v, u, nf, n),
                 {{"model", "backlash"}, {"m", r.params.m}, {"c_r", r.params.c_r}, {"c_l", r.params.c_l}}};
    nlohmann::json doc = identification_to_json(r, src);
    if (nf < n) {
      doc["fit"]["rms_held_out"] = s.rms_held_out;
      doc["fit"]["held_out_samples"] = n - nf;
    }
    scores.push_back(s);
    docs.push_back(std::move(doc));
    report.result = r;
  }
  if ((spec.kind == "pi" && !spec.rate) || spec.kind == "auto") {
    PiFitOptions o;
    o.operators = spec.operators;
    o.thresholds = a.thresholds;
    o.loss = loss;
    const PiFitResult f = fit_pi(vf, uf, o);
    const PiModel model(f.params);
    ModelScore s{"pi", "pi (" + std::to_string(f.params.thresholds.size()) + " operators)",
                 simulated_rms(model, v, u, 0, nf), simulated_rms(model, v, u, nf, n),
                 {{"model", "pi"}, {"thresholds", f.params.thresholds}, {"weights", f.params.weights},
                  {"linear_gain", f.params.linear_gain}, {"offset", f.params.offset}}};
    nlohmann::json opt = src.options;
    opt["operators"] = f.params.thresholds.size();
    opt["thresholds"] = a.thresholds.empty() ? "evenly over half the input range" : "given";
    IdentifySource s_pi = src;
    s_pi.options = opt;
    docs.push_back(pi_document(f, s_pi, loss, s, nf, n - nf));
    scores.push_back(s);
  }
  if (spec.rate || spec.kind == "auto") {  // pi:rate, or auto (auto:rate is its old name)
    RatePiFitOptions o;
    o.pi.operators = spec.operators;
    o.pi.thresholds = a.thresholds;
    o.pi.loss = loss;
    o.window_s = spec.rate_window_s;
    std::optional<RatePiFitResult> fitted;
    if (spec.kind != "auto") fitted = fit_rate_pi(tf, vf, uf, o);
    else try {  // as the backlash: a candidate the fit part cannot identify is dropped and said
        fitted = fit_rate_pi(tf, vf, uf, o);
      } catch (const FieldError&) {
        throw;
      } catch (const DataError& e) {
        report.warnings.push_back("--model auto: the rate-dependent pi candidate is dropped: its fit on the first " +
                                  std::to_string(nf) + " samples failed: " + e.what());
      }
    if (fitted) {
      const RatePiFitResult& f = *fitted;
      const RatePiModel model(f.params, f.sample_period_s);
      const PiParams& q = f.params.pi;
      ModelScore s{"pi:rate", "rate-dependent pi (" + std::to_string(q.thresholds.size()) + " operators, rate gain " +
                                  format_significant(f.params.rate_gain, 3) + ")",
                   simulated_rms(model, v, u, 0, nf), simulated_rms(model, v, u, nf, n),
                   {{"model", "pi"}, {"variant", "rate"}, {"thresholds", q.thresholds}, {"weights", q.weights},
                    {"linear_gain", q.linear_gain}, {"offset", q.offset}, {"rate_gain", f.params.rate_gain},
                    {"rate_scale", f.params.rate_scale}, {"rate_window_s", f.params.rate_window_s}}};
      nlohmann::json opt = src.options;
      opt["operators"] = q.thresholds.size();
      opt["thresholds"] = a.thresholds.empty() ? "evenly over half the input range" : "given";
      opt["rate_window_s"] = f.params.rate_window_s;
      IdentifySource s_pi = src;
      s_pi.options = opt;
      docs.push_back(rate_pi_document(f, s_pi, loss, s, nf, n - nf));
      scores.push_back(s);
    }
  }
  // The samples every candidate was fitted on (identify LOG... reads its summary's samples
  // and duration from here, whatever the model).
  report.fit_samples = nf;
  std::size_t chosen = 0;
  for (std::size_t i = 1; i < scores.size(); ++i)
    if (scores[i].rms_held_out < scores[chosen].rms_held_out) chosen = i;
  nlohmann::json doc = docs[chosen];
  report.model = scores[chosen].model;
  const std::string& unit = src.output_unit;
  std::string& o = report.summary;
  if (report.model == "pi:rate") {
    const auto& d = doc;
    o += "identify (rate-dependent pi, " + std::to_string(d.at("thresholds").size()) +
         " operators, NNLS at each rate gain): rate gain " + format_significant(d.at("rate_gain").get<double>(), 4) +
         (d.at("standard_errors").at("rate_gain").is_number()
              ? " +- " + format_significant(d.at("standard_errors").at("rate_gain").get<double>(), 2)
              : std::string()) +
         ", rate scale " + format_significant(d.at("rate_scale").get<double>(), 4) + " " + src.input_unit +
         "/s, window " + message_number(d.at("rate_window_s").get<double>()) + " s (" +
         std::to_string(d.at("rate_fit").at("window_samples").get<std::size_t>()) + " samples), linear gain " +
         format_significant(d.at("linear_gain").get<double>(), 6) + " " + unit + "/" + src.input_unit + ", offset " +
         format_significant(d.at("offset").get<double>(), 6) + " " + unit + ", " +
         std::to_string(d.at("fit").at("active_operators").get<std::size_t>()) + " operators with weight > 0\n";
  } else if (report.model == "pi") {
    const auto& d = doc;
    o += "identify (pi, " + std::to_string(d.at("thresholds").size()) + " operators, NNLS): linear gain " +
         format_significant(d.at("linear_gain").get<double>(), 6) + " " + unit + "/" + src.input_unit + ", offset " +
         format_significant(d.at("offset").get<double>(), 6) + " " + unit + ", " +
         std::to_string(d.at("fit").at("active_operators").get<std::size_t>()) + " operators with weight > 0\n";
  } else {
    o += identification_summary(report.result, src);
  }
  if (nf < n || scores.size() > 1) {
    o += "  fitted on the first " + std::to_string(nf) + " of " + std::to_string(n) + " samples (to t = " +
         message_number(t[nf - 1]) + " s)";
    o += nf < n ? ", scored on the last " + std::to_string(n - nf) + ":\n" : ":\n";
    for (std::size_t i = 0; i < scores.size(); ++i)
      o += "    " + scores[i].label + ": rms " + rms_text(scores[i].rms_fit, unit) + " on the fit part" +
           (nf < n ? ", " + rms_text(scores[i].rms_held_out, unit) + " held out" : std::string()) +
           (scores.size() > 1 && i == chosen ? "  <- chosen (lowest held-out rms)" : "") + "\n";
  } else {
    o += "  fit: rms simulation " + rms_text(scores[chosen].rms_fit, unit) + " over all samples\n";
  }
  if (report.model == "pi:rate") {
    // Which of its inverses to take behind a real actuator (docs/models.md, "the rate's source").
    nlohmann::json advice = rate_pi_inverse_advice();
    o += "  " + advice.at("message").get<std::string>() + "\n";
    advice.erase("message");  // the file keeps the choice and its reason
    doc["fit"]["inverse_behind_an_actuator"] = advice;
  }
  if (nf < n || scores.size() > 1) {
    report.selection = selection_document(scores, chosen, holdout, nf, n - nf, t[nf - 1]);
    if (report.model == "pi:rate") report.selection["inverse_behind_an_actuator"] = doc["fit"]["inverse_behind_an_actuator"];
    doc["model_selection"] = report.selection;
  }
  return doc;
}

}  // namespace

namespace {

/// identify_series on `log`; `owned`, where given, holds the same samples as vectors
/// (the models other than backlash take them; copied from the view where not given).
/// `series_checked`: `log` is read_identify_log's (fit_method).
IdentifyReport identify_series_of(const IdentifyRequest& a, const LogView& log, const LoggedSeries* owned,
                                  bool series_checked) {
  throw_if(a.check());
  IdentifyReport report;
  report.warnings = log.warnings;
  report.source = log.source;
  IdentifySource& src = report.source;
  const RobustLoss loss = RobustLoss::parse(a.loss);
  nlohmann::json opt = {{"moving_window_s", a.moving.window_s},
                        {"moving_threshold", a.moving.threshold},
                        {"threshold_factor", a.moving.threshold_factor},
                        {"relative_threshold", a.moving.relative_threshold},
                        {"loss", loss.describe()}};
  if (src.time_column.empty()) opt["sample_rate_hz"] = a.sample_rate_hz;
  if (a.model != "backlash") {  // --model pi / auto (model_choice.hpp)
    if (!a.trace_file.empty()) throw FieldError(Problem{"trace_file", "", "is written for --model backlash only"});
    opt["model"] = a.model;
    opt["holdout"] = a.holdout;
    src.options = opt;
    const BacklashFitter fit_backlash = [&](const std::vector<double>& ts, const std::vector<double>& vs,
                                            const std::vector<double>& us) {
      return fit_method(a, ts, vs, us, opt, series_checked);
    };
    std::optional<LoggedSeries> copy;
    if (owned == nullptr) {
      copy.emplace();
      copy->t.assign(log.t.begin(), log.t.end());
      copy->v.assign(log.v.begin(), log.v.end());
      copy->u.assign(log.u.begin(), log.u.end());
      owned = &*copy;
    }
    try {
      report.document = identify_models(a, owned->t, owned->v, owned->u, loss, fit_backlash, report);
    } catch (const FieldError&) {
      throw;
    } catch (const DataError& e) {
      throw DataError(quote_for_message(a.log, 200) + ": " + e.what());
    }
    if (a.from_s || a.to_s)
      report.document["inputs"]["window"] = {{"from_s", a.from_s ? nlohmann::json(*a.from_s) : nlohmann::json(nullptr)},
                                             {"to_s", a.to_s ? nlohmann::json(*a.to_s) : nlohmann::json(nullptr)},
                                             {"rows", log.t.size()},
                                             {"rows_in_log", log.rows}};
    return report;
  }

  // --holdout: the fit sees [t0, split), the score [split, end], split by time.
  const std::span<const double> t = log.t;
  std::size_t fitted = t.size();
  double split = t.back();
  if (a.holdout > 0.0) {
    split = t.front() + (1.0 - a.holdout) * (t.back() - t.front());
    fitted = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), split) - t.begin());
    if (fitted < 10 || t.size() - fitted < 2)
      throw FieldError(number_problem("holdout", a.holdout,
                                      "leaves " + std::to_string(fitted) + " rows to fit and " +
                                          std::to_string(t.size() - fitted) + " to score in " +
                                          quote_for_message(a.log, 200) + " (at least 10 and 2 are needed)"));
  }
  IdentificationResult& result = report.result;
  result = fit_method(a, log.t.first(fitted), log.v.first(fitted), log.u.first(fitted), opt, series_checked);
  report.fit_samples = fitted;
  src.options = opt;
  if (!std::isfinite(result.solver.final_cost) || !std::isfinite(result.solver.initial_cost))
    report.warnings.push_back("the solver's costs (sums of squared residuals in " + a.output_unit + "^2) of " +
                              quote_for_message(a.log, 200) +
                              " exceed the range of a double and are left out of the parameter file; the fit is "
                              "computed on scaled data and is not affected");
  const std::string windows_table = !a.trace_file.empty() ? "--trace " + quote_for_message(a.trace_file, 200)
                                                          : "\"windows\" in " + quote_for_message(a.output, 200);
  if (a.method == "windowed") {
    // The windows' spread is the cause to name; the straight-line check is the window's own.
    if (std::string w = windows_change_warning(result.windows, a.input_unit, a.output_unit); !w.empty())
      report.warnings.push_back(quote_for_message(a.log, 200) + ": " + w + " (" + windows_table + ")");
    if (result.fit_whole_log && result.fit_whole_log->rms_simulation > result.fit_whole_log->rms_linear)
      report.warnings.push_back("the last window's backlash reproduces the whole of " + quote_for_message(a.log, 200) +
                                " worse than a straight line (rms simulation " +
                                message_number(result.fit_whole_log->rms_simulation) + " vs " +
                                message_number(result.fit_whole_log->rms_linear) +
                                "): the parameters change along the log; see the window table (" + windows_table + ")");
  }
  if (result.fit.rms_simulation > result.fit.rms_linear)
    report.warnings.push_back("the identified backlash reproduces " + quote_for_message(a.log, 200) +
                              " worse than a straight line (rms simulation " + message_number(result.fit.rms_simulation) +
                              " vs " + message_number(result.fit.rms_linear) +
                              " of the constant-gain line): check the columns, the units and the moving threshold");
  nlohmann::json& doc = report.document;
  doc = identification_to_json(result, src);
  if (a.from_s || a.to_s) {
    doc["inputs"]["window"] = {{"from_s", a.from_s ? nlohmann::json(*a.from_s) : nlohmann::json(nullptr)},
                               {"to_s", a.to_s ? nlohmann::json(*a.to_s) : nlohmann::json(nullptr)},
                               {"rows", t.size()},
                               {"rows_in_log", log.rows}};
  }
  if (fitted < t.size()) {
    const auto tail = [&](std::span<const double> x) {
      return std::vector<double>(x.begin() + static_cast<std::ptrdiff_t>(fitted), x.end());
    };
    const ParamsFile pf{result.params, src.input_unit, src.output_unit};
    const ValidationScore held = score_params(pf, tail(log.t), tail(log.v), tail(log.u));
    report.holdout_rms = held.rms;
    doc["fit"]["samples"] = fitted;
    doc["fit"]["holdout"] = {{"fraction", a.holdout},
                             {"split_s", split},
                             {"fitted", {{"from_s", t.front()}, {"to_s", split}, {"samples", fitted}}},
                             {"samples", held.samples},
                             {"from_s", t[fitted]},
                             {"to_s", t.back()},
                             {"rms", held.rms},
                             {"max", held.max},
                             {"rms_linear", held.rms_linear},
                             {"unit", src.output_unit},
                             {"start", "the held-out part's own first output"}};
  }
  if (!a.trace_file.empty()) doc["trace_file"] = a.trace_file;
  // A simulated log's scenario (its metadata beside it) is the scenario these parameters came from.
  const Provenance from = log_provenance(a.log);
  doc["provenance"]["scenario_hash"] = from.scenario_hash;
  doc["provenance"]["bundled_scenario"] = from.bundled_scenario;
  return report;
}

}  // namespace

LogView view_of(const LoggedSeries& log) { return LogView{log.t, log.v, log.u, log.source, log.rows, log.warnings}; }

IdentifyReport identify_series(const IdentifyRequest& a, const LoggedSeries& log) {
  return identify_series_of(a, view_of(log), &log, false);
}

IdentifyReport identify_series(const IdentifyRequest& a, const LogView& log) {
  return identify_series_of(a, log, nullptr, false);
}

IdentifyReport run_identify(const IdentifyRequest& a) {
  const LoggedSeries log = read_identify_log(a);
  IdentifyReport report = identify_series_of(a, view_of(log), &log, true);
  for (std::string& m : take_solver_messages()) report.warnings.push_back(std::move(m));
  // The trace and the parameter file are one result.
  OutputSet out;
  // The trace records the parameter file's provenance (its params_hash is of that file).
  const std::string provenance = provenance_comment(report.document.value("provenance", nlohmann::json::object()));
  if (!a.trace_file.empty())
    out.add(a.trace_file,
            a.method == "windowed" ? format_windows_csv(report.result.windows, a.input_unit, a.output_unit, {provenance})
                                   : format_trace_csv(report.result.trace, {provenance}),
            "trace");
  out.add(a.output, format_json(report.document, a.output), "parameter file");
  out.commit();
  return report;
}

}  // namespace cablelash
