#include "cablelash/io/compensate.hpp"

#include "cablelash/core/error.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/output_set.hpp"

namespace cablelash {

namespace {

struct Desired {
  std::vector<double> t;  // [s]
  std::vector<double> u_d;
  std::string source;
};

Desired load_desired(const CompensateRequest& r) {
  Desired d;
  if (!r.desired_file.empty()) {
    const CsvTable table =
        read_csv(r.desired_file, {ColumnSelector::parse(r.time_column), ColumnSelector::parse(r.value_column)});
    require_rows(table, 2, "an inverse needs at least two samples");
    require_increasing(table, 0);
    d.t = table.columns[0];
    d.u_d = table.columns[1];
    d.source = r.desired_file + " (columns \"" + table.names[0] + "\", \"" + table.names[1] + "\")";
    return d;
  }
  const Trajectory tr = parse_trajectory(r.trajectory);
  SampledTrajectory s = sample_trajectory(tr, r.rate_hz, *r.duration_s);
  d.t = std::move(s.t);
  d.u_d = std::move(s.value);
  d.source = "trajectory " + r.trajectory;
  return d;
}

ParamsFile load_params(const CompensateRequest& r) {
  if (!r.params_file.empty()) return read_params_file(r.params_file);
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
  if (desired_file.empty() == trajectory.empty())
    return Problem{"desired_file", "", "or trajectory: give exactly one of them"};
  if (!trajectory.empty() && !duration_s) return Problem{"duration_s", "", "is needed with a trajectory"};
  if (params_file.empty() == !params.has_value())
    return Problem{"params_file", "", "or params: give exactly one of them"};
  if (auto p = inverse.check()) return p;
  return std::nullopt;
}

CompensateReport run_compensate(const CompensateRequest& request) {
  throw_if(request.check());
  CompensateReport report;
  report.params = load_params(request);
  const Desired d = load_desired(request);
  const InverseOptions& o = request.inverse;
  report.inverse = compute_inverse(report.params.params, d.t, d.u_d, o);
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
  };
  OutputSet out;
  out.add(request.output, format_csv(columns, comments), "command");
  out.commit();
  report.samples = d.t.size();
  report.settings = settings;
  return report;
}

}  // namespace cablelash
