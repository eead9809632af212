#include "cablelash/identify/identify_logs.hpp"

#include <cmath>
#include <exception>
#include <filesystem>
#include <map>

#include <ceres/ceres.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/identify/model_choice.hpp"
#include "cablelash/identify/solver_messages.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/io/output_set.hpp"
#include "identify_common.hpp"
#include "joint_document.hpp"
#include "output_error_cost.hpp"

namespace cablelash {

using namespace detail;

namespace {

/// One log's part the fit saw (all of its window but a held-out tail).
struct FittedPart {
  std::vector<double> t, v, u;
};

FittedPart fitted_part(const LoggedSeries& log, std::size_t n) {
  const auto head = [&](const std::vector<double>& x) {
    return std::vector<double>(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n));
  };
  return {head(log.t), head(log.v), head(log.u)};
}

/// One parameter set for all logs: the regression over every log's moving samples (each
/// log's motion detected on its own), refined for output-error with every log simulated
/// from its own first output.
IdentificationResult fit_joint(const IdentifyRequest& a, const std::vector<FittedPart>& parts) {
  BatchOptions batch;
  batch.moving = a.moving;
  batch.loss = RobustLoss::parse(a.loss);
  if (a.max_iterations > 0) batch.max_iterations = a.max_iterations;
  batch.validate();
  std::vector<double> v, u;
  std::vector<Motion> motion;
  std::vector<std::vector<Motion>> motions;
  for (const FittedPart& p : parts) {
    MovingDetection d = detect_moving(p.t, p.u, batch.moving);
    v.insert(v.end(), p.v.begin(), p.v.end());
    u.insert(u.end(), p.u.begin(), p.u.end());
    motion.insert(motion.end(), d.motion.begin(), d.motion.end());
    motions.push_back(std::move(d.motion));
  }
  IdentificationResult res = fit_regression(v, u, motion, batch);
  res.method = "joint-batch";
  res.samples = v.size();
  res.moving_up = res.moving_down = 0;
  for (const Motion m : motion) {
    if (m == Motion::up) ++res.moving_up;
    if (m == Motion::down) ++res.moving_down;
  }
  if (a.method == "output-error") {
    const auto t0 = Clock::now();
    res.method = "joint-output-error";
    res.solver = SolverReport{};
    // One scaling for all logs: the parameters are shared, so must their units be.
    const ScaledLog scaled{scaling_of(v), scaling_of(u)};
    std::vector<std::unique_ptr<OutputErrorCost>> costs;
    std::vector<std::vector<double>> vs(parts.size()), us(parts.size());
    const BacklashParams start = scaled.to_scaled(res.params);
    double th[3] = {start.m, start.c_r, start.c_l};
    ceres::Problem::Options po;
    po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    for (std::size_t i = 0; i < parts.size(); ++i) {
      for (std::size_t k = 0; k < parts[i].v.size(); ++k) {
        vs[i].push_back(scaled.v.to(parts[i].v[k]));
        us[i].push_back(scaled.u.to(parts[i].u[k]));
      }
      costs.push_back(std::make_unique<OutputErrorCost>(vs[i], us[i]));
      problem.AddResidualBlock(costs.back().get(), nullptr, th);
    }
    problem.SetParameterLowerBound(th, 0, 1e-9 * th[0]);
    OutputErrorOptions defaults;
    auto so = solver_options(a.max_iterations > 0 ? a.max_iterations : defaults.max_iterations);
    so.function_tolerance = 1e-10;
    so.parameter_tolerance = 1e-10;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    SolverReport one = report_of(summary);
    const double cost_unit = scaled.u.scale * scaled.u.scale;
    one.initial_cost *= cost_unit;
    one.final_cost *= cost_unit;
    accumulate(res.solver, one);
    if (!summary.IsSolutionUsable())
      throw SolverError("joint output error: Ceres found no usable solution: " + summary.message);
    const BacklashParams found{th[0], th[1], th[2]};
    res.params = scaled.from_scaled(found);
    res.params.validate("joint output error");
    Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
    for (const auto& c : costs) M += c->normal_matrix(th);
    Eigen::Matrix3d C;
    res.has_errors = false;
    const double dof = static_cast<double>(v.size()) - 3.0;
    if (dof > 0.0 && covariance_from_information(M, C)) {
      C *= 2.0 * summary.final_cost / dof;
      res.errors = errors_through(scaled.jacobian(found), C);
      res.has_errors = std::isfinite(res.errors.m) && std::isfinite(res.errors.c_r) && std::isfinite(res.errors.c_l);
    }
    res.solver.time_s = seconds_since(t0);
  }
  // The fit over all logs, each simulated from its own first output: sums of squares add.
  double sim = 0.0, reg = 0.0, lin = 0.0;
  std::size_t nreg = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const FitQuality f = evaluate_fit(parts[i].v, parts[i].u, motions[i], res.params);
    const double n = static_cast<double>(parts[i].v.size());
    std::size_t moving = 0;
    for (const Motion m : motions[i]) moving += m != Motion::still;
    sim += f.rms_simulation * f.rms_simulation * n;
    lin += f.rms_linear * f.rms_linear * n;
    reg += f.rms_regression * f.rms_regression * static_cast<double>(moving);
    nreg += moving;
  }
  res.fit.rms_simulation = std::sqrt(sim / static_cast<double>(v.size()));
  res.fit.rms_linear = std::sqrt(lin / static_cast<double>(v.size()));  // each log's own line
  res.fit.rms_regression = nreg ? std::sqrt(reg / static_cast<double>(nreg)) : 0.0;
  res.fit.linear_gain = res.fit.linear_offset = 0.0;
  return res;
}


/// A log's own fit's rms (simulated from its first output over the fitted part), whatever
/// its model kind.
double own_rms(const LogSummary& s) {
  if (s.report.model == "backlash") return s.report.result.fit.rms_simulation;
  return s.report.document.at("fit").at("rms_simulation").get<double>();
}

/// The joint backlash's file: what it is over all logs, no section that is one log's.
nlohmann::json joint_backlash_document(const IdentificationResult& res, const IdentifySource& src) {
  nlohmann::json doc = identification_to_json(res, src);
  // One line per log (each log's own), so no single line is the joint fit's: the fit
  // records the logs' rms about their own lines, not a gain and offset of one.
  doc["fit"].erase("linear");
  doc["fit"]["rms_linear_note"] = "the rms of each log's own constant-gain line, pooled over the logs";
  // Each log's motion is detected on its own (its own window and threshold).
  doc.erase("moving_detection");
  doc["samples"]["moving_detection"] = "each log's own (identify_logs: detect_moving per log)";
  doc["inputs"].erase("samples_hash");
  return doc;
}


std::vector<JointLog> joint_logs(const std::vector<std::string>& names, const std::vector<FittedPart>& parts) {
  std::vector<JointLog> logs;
  for (std::size_t i = 0; i < parts.size(); ++i) logs.push_back({names[i], parts[i].t, parts[i].v, parts[i].u});
  return logs;
}

std::string number_or_empty(const std::optional<double>& x) { return x ? format_number(*x) : ""; }

}  // namespace

std::string params_file_for(const std::string& dir, const std::string& log) {
  return (std::filesystem::path(dir) / (std::filesystem::path(log).stem().string() + ".params.json")).string();
}

IdentifyLogsReport run_identify_logs(const IdentifyLogsRequest& r) {
  // "fits/" and "fits" are one folder (the output set matches files to it by path).
  std::string dir = r.output_dir;
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  throw_if(r.base.check());
  if (r.logs.empty()) throw FieldError(Problem{"logs", "", "give at least one log"});
  if (!r.base.trace_file.empty())
    throw FieldError(Problem{"trace_file", r.base.trace_file, "is for one log at a time, not a folder of results"});
  const ModelSpec spec = ModelSpec::parse(r.base.model);
  if (r.joint && spec.kind == "backlash" && r.base.method != "batch" && r.base.method != "output-error")
    throw FieldError(Problem{"joint", r.base.method, "fits batch or output-error, not " + r.base.method});
  if (r.joint_offset != "per-log" && r.joint_offset != "shared")
    throw FieldError(Problem{"joint_offset", "\"" + r.joint_offset + "\"", "must be per-log or shared"});
  if (r.joint_offset != "per-log" && (!r.joint || spec.kind == "backlash"))
    throw FieldError(Problem{"joint_offset", "\"" + r.joint_offset + "\"",
                             "is the offsets of a joint PI fit: give it with --joint and --model pi, pi:rate or auto"});
  IdentifyLogsReport report;
  std::map<std::string, std::string> by_file;  // params file -> the log writing it
  for (const std::string& log : r.logs) {
    const std::string file = params_file_for(dir, log);
    const auto [it, fresh] = by_file.emplace(file, log);
    if (!fresh)
      throw UsageError("logs " + quote_for_message(it->second, 200) + " and " + quote_for_message(log, 200) +
                       " would both write " + quote_for_message(file, 200) + ": give logs with different file names");
    report.logs.push_back({log, file, {}, {}, 0.0, 0.0, std::nullopt});
  }
  const std::string joint_file = (std::filesystem::path(dir) / "joint.params.json").string();
  if (r.joint && by_file.count(joint_file))
    throw UsageError("a log named joint.* would write " + quote_for_message(joint_file, 200) + ", the joint fit's file");
  report.summary_csv = (std::filesystem::path(dir) / "identify-summary.csv").string();
  report.summary_json = (std::filesystem::path(dir) / "identify-summary.json").string();

  // Every log read and fitted on its own (each fit single-threaded): the numbers are those
  // of a single-log run, whatever the thread count and order.
  const std::size_t n = r.logs.size();
  std::vector<LoggedSeries> series(n);
  std::vector<std::exception_ptr> failures(n);
  const int threads = r.threads == 0 ? tbb::task_arena::automatic : static_cast<int>(r.threads);
  tbb::task_arena arena(threads);
  report.threads = static_cast<unsigned>(arena.max_concurrency());
  arena.execute([&] {
    tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
      try {
        IdentifyRequest one = r.base;
        one.log = r.logs[i];
        one.output = report.logs[i].params_file;
        series[i] = read_identify_log(one);
        LogSummary& s = report.logs[i];
        s.report = identify_series(one, series[i]);
        const std::size_t fitted = s.report.fit_samples;
        const std::vector<double>& t = series[i].t;
        if (fitted < 2 || fitted > t.size())
          throw std::logic_error("identify: " + std::to_string(fitted) + " fitted samples of " + std::to_string(t.size()));
        s.duration_s = t[fitted - 1] - t.front();
        s.rms_linear = s.report.model == "backlash"
                           ? s.report.result.fit.rms_linear
                           : evaluate_fit(std::span<const double>(series[i].v).first(fitted),
                                          std::span<const double>(series[i].u).first(fitted), {}, BacklashParams{})
                                 .rms_linear;  // the line does not depend on B
        s.input = input_cycles(std::vector<double>(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(fitted)),
                               std::vector<double>(series[i].v.begin(),
                                                   series[i].v.begin() + static_cast<std::ptrdiff_t>(fitted)));
      } catch (...) {
        failures[i] = std::current_exception();
      }
    });
  });
  // The first failing log in the order given, whichever thread met it first.
  for (const std::exception_ptr& f : failures)
    if (f) std::rethrow_exception(f);

  OutputSet out;
  for (const LogSummary& s : report.logs) {
    for (const std::string& w : s.report.warnings) report.warnings.push_back(w);
    out.add(s.params_file, format_json(s.report.document, s.params_file), "parameter file");
  }
  if (r.joint) {
    // Each log's fitted part (all of it but a held-out tail); auto's own split of each log
    // (its implicit 30 %) is not the joint fit's, which chooses by leaving logs out.
    const bool whole = spec.kind == "auto" && r.base.holdout == 0.0;
    std::vector<FittedPart> parts;
    for (std::size_t i = 0; i < n; ++i)
      parts.push_back(fitted_part(series[i], whole ? series[i].t.size() : report.logs[i].report.fit_samples));
    std::vector<std::string> hashes;
    for (const LoggedSeries& l : series) hashes.push_back(l.source.samples_hash);
    JointSummary j;
    j.params_file = joint_file;
    IdentifySource src = series.front().source;
    src.file = "";
    src.options = report.logs.front().report.source.options;
    if (spec.kind == "backlash") {
      try {
        j.result = fit_joint(r.base, parts);
      } catch (const DataError& e) {
        throw DataError(std::string("the joint fit of ") + std::to_string(n) + " logs: " + e.what());
      }
      j.document = joint_backlash_document(j.result, src);
    } else {
      j.document = joint_pi_fit(r, spec, joint_logs(r.logs, parts), src, hashes, j);
    }
    j.document["inputs"]["files"] = r.logs;
    j.document["inputs"]["samples_hashes"] = hashes;
    j.document["fit"]["per_log"] = nlohmann::json::array();
    for (std::size_t i = 0; i < n; ++i) {
      LogSummary& s = report.logs[i];
      double rms = 0.0;
      if (j.pi) {
        rms = j.pi->log_rms[i];  // at the log's own offset, from its own first output
      } else {
        const ParamsFile pf{j.result.params, src.input_unit, src.output_unit};
        // Each log from its own first output, as its own fit's rms_simulation is.
        rms = score_params(pf, parts[i].t, parts[i].v, parts[i].u).rms;
      }
      s.joint_rms = rms;
      const double own = own_rms(s);
      j.document["fit"]["per_log"].push_back({{"log", s.log},
                                              {"rms_simulation", rms},
                                              {"own_fit_rms_simulation", own},
                                              {"own_fit_model", s.report.model},
                                              {"excess", rms - own},
                                              {"ratio", own > 0.0 ? nlohmann::json(rms / own) : nlohmann::json(nullptr)}});
    }
    out.add(j.params_file, format_json(j.document, j.params_file), "joint parameter file");
    report.joint = std::move(j);
  }
  for (std::string& m : take_solver_messages()) report.warnings.push_back(std::move(m));
  out.add(report.summary_csv, format_identify_summary_csv(report), "summary");
  out.add(report.summary_json, format_json(identify_summary_to_json(report), report.summary_json), "summary");
  // The folder made by the commit, when everything is computed; removed again if the
  // files cannot go in.
  for (const std::string& log : r.logs) out.add_input(log, "the input");
  out.folder(dir, "-o");
  out.commit();
  return report;
}

namespace {

/// A row of the summary, whatever the model kind: a backlash's m, c_r, c_l and their
/// errors; a PI's none of them (its file has its thresholds and weights).
struct SummaryRow {
  std::string model, method;
  const IdentificationResult* backlash = nullptr;  //!< the backlash's numbers (model backlash)
  double rms_simulation = 0.0, rms_linear = 0.0;
  std::optional<double> rms_linear_known;
  std::size_t samples = 0;
};

SummaryRow row_of(const LogSummary& s) {
  SummaryRow row;
  row.model = s.report.model;
  if (row.model == "backlash") {
    const IdentificationResult& res = s.report.result;
    row.method = res.method;
    row.backlash = &res;
    row.rms_simulation = res.fit.rms_simulation;
    row.rms_linear = res.fit.rms_linear;
    row.samples = res.samples;
  } else {
    const nlohmann::json& d = s.report.document;
    row.method = d.at("method").get<std::string>();
    row.rms_simulation = d.at("fit").at("rms_simulation").get<double>();
    row.rms_linear = s.rms_linear;
    row.samples = d.at("fit").at("samples").get<std::size_t>();
  }
  return row;
}

SummaryRow row_of(const JointSummary& j) {
  SummaryRow row;
  row.model = j.model;
  if (j.pi) {
    row.method = "joint-nnls";
    row.rms_simulation = j.pi->rms;
    row.samples = j.document.at("fit").at("samples").get<std::size_t>();
    row.rms_linear = std::nan("");
  } else {
    row.method = j.result.method;
    row.backlash = &j.result;
    row.rms_simulation = j.result.fit.rms_simulation;
    row.rms_linear = j.result.fit.rms_linear;
    row.samples = j.result.samples;
  }
  return row;
}

}  // namespace

std::string format_identify_summary_csv(const IdentifyLogsReport& r) {
  const IdentifySource& s0 = r.logs.front().report.source;
  const std::string& iu = s0.input_unit;
  const std::string& ou = s0.output_unit;
  // A run of other kinds than the backlash says which model each row is (the backlash's
  // columns are empty for a PI, whose numbers are in its file).
  bool kinds = r.joint && r.joint->model != "backlash";
  for (const LogSummary& s : r.logs) kinds = kinds || s.report.model != "backlash";
  std::string o = "# cablelash identify summary: m [" + ou + "/" + iu + "], c_r, c_l, width, input_amplitude [" + iu +
                  "], rms and se_m [" + ou + "], se_c_r, se_c_l [" + iu +
                  "], duration [s], input_frequency [Hz]; joint_* are the joint fit's parameters on each log";
  o += kinds ? "; m to se_c_l are a backlash's (empty for a pi: its numbers are in its params file)\n" : "\n";
  const bool holdout = r.logs.front().report.holdout_rms.has_value();
  o += "log,method,m,c_r,c_l,width,se_m,se_c_r,se_c_l,rms_simulation,rms_linear,samples,duration_s,"
       "input_frequency_hz,input_amplitude";
  if (holdout) o += ",holdout_rms";
  if (r.joint) o += ",joint_rms_simulation,joint_excess,joint_ratio";
  if (kinds) o += ",model";
  o += "\n";
  auto row = [&](const std::string& log, const SummaryRow& x, double duration, const InputCycles* in) {
    const IdentificationResult* b = x.backlash;
    const auto num = [&](double v) { return b ? format_number(v) : std::string(); };
    const auto se = [&](double v) { return b && b->has_errors ? format_number(v) : std::string(); };
    o += csv_field(log) + "," + x.method + "," + num(b ? b->params.m : 0.0) + "," + num(b ? b->params.c_r : 0.0) + "," +
         num(b ? b->params.c_l : 0.0) + "," + num(b ? b->params.width() : 0.0) + "," + se(b ? b->errors.m : 0.0) + "," +
         se(b ? b->errors.c_r : 0.0) + "," + se(b ? b->errors.c_l : 0.0) + "," + format_number(x.rms_simulation) + "," +
         (std::isfinite(x.rms_linear) ? format_number(x.rms_linear) : "") + "," + std::to_string(x.samples) + "," +
         (duration >= 0.0 ? format_number(duration) : "") + "," + (in ? format_number(in->frequency_hz) : "") + "," +
         (in ? format_number(in->amplitude) : "");
  };
  for (const LogSummary& s : r.logs) {
    row(s.log, row_of(s), s.duration_s, &s.input);
    if (holdout) o += "," + number_or_empty(s.report.holdout_rms);
    if (r.joint) {
      const double own = own_rms(s);
      o += "," + format_number(*s.joint_rms) + "," + format_number(*s.joint_rms - own) + "," +
           (own > 0.0 ? format_number(*s.joint_rms / own) : "");
    }
    if (kinds) o += "," + s.report.model;
    o += "\n";
  }
  if (r.joint) {
    const SummaryRow j = row_of(*r.joint);
    row("joint", j, -1.0, nullptr);
    if (holdout) o += ",";
    o += "," + format_number(j.rms_simulation) + ",,";
    if (kinds) o += "," + j.model;
    o += "\n";
  }
  return o;
}

nlohmann::json identify_summary_to_json(const IdentifyLogsReport& r) {
  const IdentifySource& s0 = r.logs.front().report.source;
  const std::string& iu = s0.input_unit;
  const std::string& ou = s0.output_unit;
  auto entry = [&](const SummaryRow& x) {
    nlohmann::json e = {{"method", x.method}};
    if (x.model != "backlash") e["model"] = x.model;  // a backlash run's summary keeps its bytes
    if (const IdentificationResult* b = x.backlash) {
      e["m"] = b->params.m;
      e["c_r"] = b->params.c_r;
      e["c_l"] = b->params.c_l;
      e["width"] = b->params.width();
    }
    e["rms_simulation"] = x.rms_simulation;
    e["rms_linear"] = std::isfinite(x.rms_linear) ? nlohmann::json(x.rms_linear) : nlohmann::json(nullptr);
    e["samples"] = x.samples;
    if (const IdentificationResult* b = x.backlash)
      e["standard_errors"] = b->has_errors ? nlohmann::json{{"m", b->errors.m}, {"c_r", b->errors.c_r},
                                                            {"c_l", b->errors.c_l}}
                                           : nlohmann::json(nullptr);
    return e;
  };
  nlohmann::json logs = nlohmann::json::array();
  for (const LogSummary& s : r.logs) {
    nlohmann::json e = entry(row_of(s));
    e["log"] = s.log;
    e["params_file"] = std::filesystem::path(s.params_file).filename().string();  // beside the summary
    e["duration_s"] = s.duration_s;
    e["input"] = {{"dominant_frequency_hz", s.input.frequency_hz}, {"amplitude", s.input.amplitude}};
    if (s.report.holdout_rms) e["holdout_rms"] = *s.report.holdout_rms;
    if (s.joint_rms) {
      const double own = own_rms(s);
      e["joint"] = {{"rms_simulation", *s.joint_rms},
                    {"excess", *s.joint_rms - own},
                    {"ratio", own > 0.0 ? nlohmann::json(*s.joint_rms / own) : nlohmann::json(nullptr)}};
    }
    logs.push_back(e);
  }
  nlohmann::json doc = {{"schema_version", 1},
                        {"tool", "cablelash identify"},
                        {"units", {{"input", iu}, {"output", ou}, {"m", ou + "/" + iu}, {"c_r", iu}, {"c_l", iu},
                                   {"width", iu}, {"rms", ou}, {"duration", "s"}, {"frequency", "Hz"},
                                   {"amplitude", iu}}},
                        {"logs", logs}};
  if (r.joint) {
    nlohmann::json e = entry(row_of(*r.joint));
    e["params_file"] = std::filesystem::path(r.joint->params_file).filename().string();
    if (r.joint->pi) {
      nlohmann::json offsets = nlohmann::json::array();
      for (std::size_t i = 0; i < r.logs.size(); ++i)
        offsets.push_back({{"log", r.logs[i].log}, {"offset", r.joint->pi->fit.offsets[i]}});
      e["offsets"] = offsets;
    }
    doc["joint"] = e;
  }
  return doc;
}

std::string identify_logs_summary(const IdentifyLogsReport& r) {
  const auto g = [](double x) { return format_significant(x, 4); };
  const IdentifySource& s0 = r.logs.front().report.source;
  std::string o = "identify: " + std::to_string(r.logs.size()) + " logs on " + std::to_string(r.threads) +
                  " threads (m [" + s0.output_unit + "/" + s0.input_unit + "], width [" + s0.input_unit + "], rms [" +
                  s0.output_unit + "])\n";
  for (const LogSummary& s : r.logs) {
    const SummaryRow x = row_of(s);
    o += "  " + quote_for_message(s.log, 120) + ": ";
    if (x.backlash)
      o += "m " + g(x.backlash->params.m) + ", width " + g(x.backlash->params.width()) + ", ";
    else
      o += x.model + ", ";
    o += "rms " + g(x.rms_simulation) + " (line " + g(x.rms_linear) + "), " + g(s.input.frequency_hz) + " Hz";
    if (s.report.holdout_rms) o += ", held out " + g(*s.report.holdout_rms);
    if (s.joint_rms) o += ", joint " + g(*s.joint_rms);
    o += " -> " + s.params_file + "\n";
  }
  if (r.joint && !r.joint->pi) {
    const IdentificationResult& res = r.joint->result;
    o += "  joint (" + res.method + "): m " + g(res.params.m) + ", width " + g(res.params.width()) + ", rms " +
         g(res.fit.rms_simulation) + " over all logs -> " + r.joint->params_file + "\n";
  } else if (r.joint) {
    const JointFit& f = *r.joint->pi;
    double lo = f.fit.offsets.front(), hi = lo;
    for (const double d : f.fit.offsets) lo = std::min(lo, d), hi = std::max(hi, d);
    o += "  joint (" + f.model + ", one shape";
    o += r.joint->document.at("offsets").at("mode") == "shared" ? ", one offset" : ", an offset per log";
    o += "): rms " + g(f.rms) + " over all logs, offsets " + g(lo) + " to " + g(hi) + " " + s0.output_unit;
    if (!r.joint->selection.is_null()) o += " (chosen by leave-one-log-out rms)";
    o += " -> " + r.joint->params_file + "\n";
  }
  o += "  summary -> " + r.summary_csv + ", " + r.summary_json + "\n";
  return o;
}

}  // namespace cablelash
