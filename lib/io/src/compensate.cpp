#include "cablelash/io/compensate.hpp"

#include <cmath>
#include <optional>
#include <numbers>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/compensator.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/core/rate_pi_model.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/csv_input.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/load_compensator.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/provenance_json.hpp"

namespace cablelash {

namespace {

/// [bytes] per sample while computing and writing: t, u_d, v, u_s, u_s_filtered, chi_r and
/// copies (~12 doubles) and the CSV text (~6 numbers of up to 24 characters).
constexpr double kBytesPerSample = 240.0;

struct Desired {
  std::vector<double> t;  // [s]
  std::vector<double> u_d;
  std::string source;
  double rate_hz = 0.0;  //!< [Hz] a trajectory's rate: its times are exactly k / rate_hz
};

Desired load_desired(const CompensateRequest& r) {
  Desired d;
  if (r.desired_t) {
    const std::vector<double>& t = *r.desired_t;
    const std::vector<double>& u = *r.desired_u;
    if (t.size() != u.size())
      throw FieldError(Problem{"desired_u", std::to_string(u.size()) + " samples",
                               "must have the length of desired_t, " + std::to_string(t.size())});
    if (t.size() < 2)
      throw DataError("desired: " + std::to_string(t.size()) + " samples; an inverse needs at least two samples");
    for (std::size_t i = 0; i < t.size(); ++i) {
      if (!std::isfinite(t[i]) || !std::isfinite(u[i]))
        throw DataError("desired: sample " + std::to_string(i) + " is not finite (t " + message_number(t[i]) +
                        ", u_d " + message_number(u[i]) + ")");
      if (i > 0 && !(t[i] > t[i - 1]))
        throw DataError("desired: t is not increasing at index " + std::to_string(i) + ": " +
                        message_number(t[i]) + " after " + message_number(t[i - 1]));
    }
    d.t = t;
    d.u_d = u;
    d.source = "samples in memory (" + std::to_string(t.size()) + " rows, samples hash " + samples_hash({t, u}) + ")";
    return d;
  }
  if (!r.desired_file.empty()) {
    const CsvTable table =
        CsvInput(r.desired_file).read({ColumnSelector::parse(r.time_column), ColumnSelector::parse(r.value_column)});
    require_rows(table, 2, "an inverse needs at least two samples");
    require_increasing(table, 0);
    d.t = table.columns[0];
    d.u_d = table.columns[1];
    d.source = r.desired_file + " (columns \"" + table.names[0] + "\", \"" + table.names[1] + "\")";
    return d;
  }
  const Trajectory tr = parse_trajectory(r.trajectory);
  if (const double f = highest_frequency_hz(tr); f > 0.5 * r.rate_hz)
    throw FieldError(Problem{"trajectory", quote_for_message(r.trajectory),
                             "has a frequency of " + message_number(f) + " Hz, above the Nyquist frequency " +
                                 message_number(0.5 * r.rate_hz) + " Hz of {1} " + message_number(r.rate_hz) +
                                 " Hz: raise the rate or lower the frequency",
                             {"rate"}});
  require_memory({sample_count(*r.duration_s, r.rate_hz) * kBytesPerSample,
                  message_number(sample_count(*r.duration_s, r.rate_hz)) + " samples x " +
                      message_number(kBytesPerSample) + " B",
                  {"duration", "rate"}},
                 r.max_memory_bytes);
  SampledTrajectory s = sample_trajectory(tr, r.rate_hz, *r.duration_s);
  d.t = std::move(s.t);
  d.u_d = std::move(s.value);
  d.source = "trajectory " + r.trajectory;
  d.rate_hz = r.rate_hz;
  return d;
}

/// The backlash of the request: the file already read (read once: it may be stdin), or
/// the numbers given.
ParamsFile load_params(const CompensateRequest& r, const std::optional<ModelFile>& file) {
  if (file) return ParamsFile{*file->backlash(), file->input_unit, file->output_unit};
  ParamsFile p;
  p.params = *r.params;
  p.params.validate();
  p.input_unit = p.output_unit = to_string(r.angle_unit);
  return p;
}

/// "units: t [s], u_d [deg], v [mm], ..." for the columns that are there.
std::string units_line(const std::vector<CsvColumn>& columns, const ParamsFile& params) {
  std::string line = "units:";
  for (const auto& c : columns) {
    std::string unit = params.input_unit;  // v, u_s, u_s_filtered: motor-side quantities
    if (c.name == "t") unit = "s";
    if (c.name == "u_d") unit = params.output_unit;
    if (c.name == "chi_r") unit = "-";
    line += (line.size() > 6 ? ", " : " ") + c.name + " [" + unit + "]";
  }
  return line;
}

}  // namespace

CheckResult CompensateRequest::check() const {
  if (desired_t.has_value() != desired_u.has_value())
    return Problem{desired_t ? "desired_u" : "desired_t", "", "is needed with the other desired samples"};
  if (desired_t && (!desired_file.empty() || !trajectory.empty()))
    return Problem{"desired_file", desired_file, "or trajectory: not with the desired samples in memory"};
  if (!desired_t && desired_file.empty() == trajectory.empty())
    return Problem{"desired_file", "", "or trajectory: give exactly one of them"};
  if (!trajectory.empty() && !duration_s) return Problem{"duration_s", "", "is needed with a trajectory"};
  if (params_file.empty() == !params.has_value())
    return Problem{"params_file", "", "or params: give exactly one of them"};
  if (auto p = inverse.check()) return p;
  return std::nullopt;
}

namespace {

/// compensate with a PI params file: the PI's inverses (core/pi_inverse.hpp).
CompensateReport compensate_pi(const CompensateRequest& request, const ModelFile& file, const Desired& d) {
  const PiModel model(*file.pi());
  const InverseOptions& o = request.inverse;
  const PiInverseResult r = compute_pi_inverse(model, d.t, d.u_d, o);
  for (std::size_t k = 0; k < r.v.size(); ++k)
    if (!std::isfinite(r.v[k]))
      throw DataError("the command overflows at t = " + message_number(d.t[k]) + " s (desired " +
                      message_number(d.u_d[k]) + "): rescale the units");
  std::vector<CsvColumn> columns{{"t", d.t}, {"u_d", d.u_d}, {"v", r.v}};
  if (!r.u_s.empty()) columns.push_back({"u_s", r.u_s});
  if (!r.u_s_filtered.empty()) columns.push_back({"u_s_filtered", r.u_s_filtered});
  std::string settings = "inverse " + to_string(o.kind) + " of the PI";
  if (o.kind == InverseKind::smooth)
    settings += ", zeta " + format_number(o.zeta) + ", omega " + format_number(o.omega) + " rad/s";
  const PiParams& p = *file.pi();
  std::string units = "units: t [s], u_d [" + file.output_unit + "], v [" + file.input_unit + "]";
  if (!r.u_s.empty()) units += ", u_s [" + file.input_unit + "], u_s_filtered [" + file.input_unit + "]";
  const std::vector<std::string> comments{
      std::string("cablelash ") + kVersion + " compensate",
      "desired: " + d.source,
      "pi: " + std::to_string(p.thresholds.size()) + " operators, linear gain " + format_number(p.linear_gain) + " " +
          file.output_unit + "/" + file.input_unit + ", offset " + format_number(p.offset) + " " + file.output_unit,
      settings, units,
      // The PI's values as its file holds them: the same hash wherever the file lies.
      provenance_comment(provenance_to_json({content_hash(model_to_json(file).dump()), "", ""}))};
  CompensateReport report;
  report.samples = d.t.size();
  report.settings = settings;
  report.model = "pi";
  report.columns = std::move(columns);
  report.comments = comments;
  report.inverse.v = r.v;
  return report;
}

/// compensate with a rate-dependent PI file: its none, exact and smooth inverses
/// (core/pi_inverse.hpp), the model at the desired samples' mean period (its rate window is
/// that many samples of it).
CompensateReport compensate_rate_pi(const CompensateRequest& request, const ModelFile& file, const Desired& d) {
  const InverseOptions& o = request.inverse;
  const RatePiParams& p = *file.rate_pi();
  // A series sampled at k / R (a trajectory at --rate, a log written with those times) has
  // the period 1 / R exactly: the mean of its rounded differences can be off in the last
  // bit, and then the model would depend on the series' length. The fixed-period
  // Compensator builds its model at 1 / R too, so the two are one by construction.
  double dt = rate_period_over(p, d.t, "the desired samples");  // [s] the checks; the mean period
  if (const double rate = d.rate_hz > 0.0 ? d.rate_hz : uniform_rate_hz(d.t); rate > 0.0) dt = 1.0 / rate;
  const RatePiModel model(p, dt);
  if (d.t.size() >= 2)
    if (auto problem = smooth_pole_problem(o, 1.0 / dt, "the desired samples")) throw FieldError(*problem);
  const RateSource rate_from = request.rate_from.empty() ? kDefaultRateSource : parse_rate_source(request.rate_from);
  const PiInverseResult r = compute_pi_inverse(model, d.t, d.u_d, o, rate_from);
  const std::vector<double>& v = r.v;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      throw DataError("the command overflows at t = " + message_number(d.t[k]) + " s (desired " +
                      message_number(d.u_d[k]) + "): rescale the units, or the rate gain drives the thresholds away");
  std::string settings = "inverse " + to_string(o.kind) + " of the rate-dependent PI";
  if (o.kind != InverseKind::none) settings += ", rate from the " + to_string(rate_from);
  if (o.kind == InverseKind::smooth)
    settings += ", zeta " + format_number(o.zeta) + ", omega " + format_number(o.omega) + " rad/s";
  std::vector<CsvColumn> columns{{"t", d.t}, {"u_d", d.u_d}, {"v", v}};
  std::string units = "units: t [s], u_d [" + file.output_unit + "], v [" + file.input_unit + "]";
  if (!r.u_s.empty()) {
    columns.push_back({"u_s", r.u_s});
    columns.push_back({"u_s_filtered", r.u_s_filtered});
    units += ", u_s [" + file.input_unit + "], u_s_filtered [" + file.input_unit + "]";
  }
  const std::vector<std::string> comments{
      std::string("cablelash ") + kVersion + " compensate",
      "desired: " + d.source,
      "rate-dependent pi: " + std::to_string(p.pi.thresholds.size()) + " operators, linear gain " +
          format_number(p.pi.linear_gain) + " " + file.output_unit + "/" + file.input_unit + ", offset " +
          format_number(p.pi.offset) + " " + file.output_unit + ", rate gain " + format_number(p.rate_gain) +
          ", rate scale " + format_number(p.rate_scale) + " " + file.input_unit + "/s, window " +
          format_number(p.rate_window_s) + " s = " + std::to_string(model.window_samples()) +
          " samples of the desired series' mean period " + format_number(dt) + " s",
      settings, units,
      provenance_comment(provenance_to_json({content_hash(model_to_json(file).dump()), "", ""}))};
  CompensateReport report;
  report.samples = d.t.size();
  report.settings = settings;
  report.model = "pi";
  report.columns = std::move(columns);
  report.comments = comments;
  report.inverse.v = v;
  return report;
}

}  // namespace

CompensateReport compensate_in_memory(const CompensateRequest& request) {
  throw_if(request.check());
  std::optional<ModelFile> file;
  if (!request.params_file.empty()) {
    file = request.params_model ? *request.params_model : read_model_file(request.params_file, PiVariants::rate);
    if (file->rate_pi() != nullptr) return compensate_rate_pi(request, *file, load_desired(request));
  }
  // Only a rate PI's inverse has a rate to take (the compensator loader's check too).
  if (auto p = rate_from_problem(request.rate_from, file ? &*file : nullptr)) throw FieldError(*p);
  if (file && file->pi() != nullptr) return compensate_pi(request, *file, load_desired(request));
  CompensateReport report;
  report.params = load_params(request, file);
  const Desired d = load_desired(request);
  const InverseOptions& o = request.inverse;
  // Where the numbers stop meaning anything: a filter pole far beyond what the samples can
  // show (100 x their Nyquist rate) only makes the command's rates overflow.
  if (d.t.size() >= 2) {
    const double rate = static_cast<double>(d.t.size() - 1) / (d.t.back() - d.t.front());  // [Hz] mean
    if (auto p = smooth_pole_problem(o, rate, "the desired samples")) throw FieldError(*p);
  }
  report.inverse = compute_inverse(report.params.params, d.t, d.u_d, o);
  // A command that overflowed: say which inputs, not which output column.
  for (const auto* col : {&report.inverse.v, &report.inverse.u_s, &report.inverse.u_s_filtered})
    for (std::size_t k = 0; k < col->size(); ++k)
      if (!std::isfinite((*col)[k]))
        throw DataError("the command overflows at t = " + message_number(d.t[k]) + " s (desired " +
                        message_number(d.u_d[k]) + "): m " + message_number(report.params.params.m) + ", c_r " +
                        message_number(report.params.params.c_r) + ", c_l " +
                        message_number(report.params.params.c_l) +
                        " and the desired values leave double precision's range; rescale the units");
  const InverseResult& r = report.inverse;
  const ParamsFile& params = report.params;

  std::vector<CsvColumn> columns{{"t", d.t}, {"u_d", d.u_d}, {"v", r.v}};
  if (!r.u_s.empty()) columns.push_back({"u_s", r.u_s});
  if (!r.u_s_filtered.empty()) columns.push_back({"u_s_filtered", r.u_s_filtered});
  if (!r.chi_r.empty()) columns.push_back({"chi_r", r.chi_r});

  std::string settings = "inverse " + to_string(o.kind);
  if (o.kind == InverseKind::zhou) settings += ", k " + format_number(o.k) + " s/" + params.output_unit;
  if (o.kind == InverseKind::smooth)
    settings += ", zeta " + format_number(o.zeta) + ", omega " + format_number(o.omega) + " rad/s";
  if (o.dead_band > 0) settings += ", dead band " + format_number(o.dead_band);
  const std::vector<std::string> comments{
      std::string("cablelash ") + kVersion + " compensate",
      "desired: " + d.source,
      "backlash: m " + format_number(params.params.m) + " " + params.output_unit + "/" + params.input_unit +
          ", c_r " + format_number(params.params.c_r) + " " + params.input_unit + ", c_l " +
          format_number(params.params.c_l) + " " + params.input_unit,
      settings,
      units_line(columns, params),
      provenance_comment(provenance_to_json({params_hash(params), "", ""})),
  };
  report.samples = d.t.size();
  report.settings = settings;
  report.columns = std::move(columns);
  report.comments = comments;
  return report;
}

CompensateReport run_compensate(const CompensateRequest& request) {
  // No output onto an input, checked before anything is read.
  require_separate_files({{request.desired_t ? std::string() : request.desired_file, "--desired"},
                          {request.params_model ? std::string() : request.params_file, "--params"}},
                         {{request.output, "-o"}});
  CompensateReport report = compensate_in_memory(request);
  if (!request.output.empty()) {
    OutputSet out;
    out.add(request.output, format_csv(report.columns, report.comments), "command");
    out.commit();
  }
  return report;
}

}  // namespace cablelash
