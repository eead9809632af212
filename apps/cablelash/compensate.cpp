// `cablelash compensate`: the motor command that makes the backlash follow a desired output.
#include <iostream>
#include <optional>
#include <string>

#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/core/version.hpp"
#include "commands.hpp"

namespace cablelash::cli {

namespace {

struct CompensateArgs {
  std::string desired_file;
  std::string time_col = "t";
  std::string value_col = "u_d";
  std::string trajectory;
  double rate_hz = 1000.0;
  double duration_s = 0.0;
  std::string params_file;
  std::optional<double> m, c_r, c_l;
  std::string unit = "deg";
  std::string inverse = "smooth";
  InverseOptions options;
  std::string output = "-";
  bool quiet = false;
};

struct Desired {
  std::vector<double> t;  // [s]
  std::vector<double> u_d;
  std::string source;
};

Desired load_desired(const CompensateArgs& a, CLI::App& cmd) {
  Desired d;
  if (!a.desired_file.empty()) {
    const CsvTable table = read_csv(a.desired_file, {ColumnSelector::parse(a.time_col), ColumnSelector::parse(a.value_col)});
    require_rows(table, 2, "an inverse needs at least two samples");
    require_increasing(table, 0);
    d.t = table.columns[0];
    d.u_d = table.columns[1];
    d.source = a.desired_file + " (columns \"" + table.names[0] + "\", \"" + table.names[1] + "\")";
    return d;
  }
  if (cmd.count("--duration") == 0) throw UsageError("--trajectory needs --duration (seconds)");
  const Trajectory tr = parse_trajectory(a.trajectory);
  SampledTrajectory s = sample_trajectory(tr, a.rate_hz, a.duration_s);
  d.t = std::move(s.t);
  d.u_d = std::move(s.value);
  d.source = "trajectory " + a.trajectory;
  return d;
}

ParamsFile load_params(const CompensateArgs& a) {
  if (!a.params_file.empty()) return read_params_file(a.params_file);
  if (!a.m || !a.c_r || !a.c_l) throw UsageError("give --params FILE or all of --m, --c-r, --c-l");
  ParamsFile p;
  p.params = {*a.m, *a.c_r, *a.c_l};
  p.params.validate("command line");
  p.input_unit = p.output_unit = a.unit;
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

void run_compensate(CompensateArgs& a, CLI::App& cmd) {
  a.options.kind = parse_inverse_kind(a.inverse);
  a.options.validate();
  const ParamsFile params = load_params(a);
  const Desired d = load_desired(a, cmd);
  const InverseResult r = compute_inverse(params.params, d.t, d.u_d, a.options);

  std::vector<CsvColumn> columns{{"t", d.t}, {"u_d", d.u_d}, {"v", r.v}};
  if (!r.u_s.empty()) columns.push_back({"u_s", r.u_s});
  if (!r.u_s_filtered.empty()) columns.push_back({"u_s_filtered", r.u_s_filtered});
  if (!r.chi_r.empty()) columns.push_back({"chi_r", r.chi_r});

  std::string settings = "inverse " + to_string(a.options.kind);
  if (a.options.kind == InverseKind::zhou) settings += ", k " + format_number(a.options.k) + " s/" + params.output_unit;
  if (a.options.kind == InverseKind::smooth)
    settings += ", zeta " + format_number(a.options.zeta) + ", omega " + format_number(a.options.omega) + " rad/s";
  if (a.options.dead_band > 0) settings += ", dead band " + format_number(a.options.dead_band);
  const std::vector<std::string> comments{
      std::string("cablelash ") + kVersion + " compensate",
      "desired: " + d.source,
      "backlash: m " + format_number(params.params.m) + " " + params.output_unit + "/" + params.input_unit +
          ", c_r " + format_number(params.params.c_r) + " " + params.input_unit + ", c_l " +
          format_number(params.params.c_l) + " " + params.input_unit,
      settings,
      units_line(columns, params),
  };
  write_csv(a.output, columns, comments);
  if (!a.quiet && a.output != "-")
    std::cerr << "cablelash compensate: " << d.t.size() << " samples, " << settings << " -> " << a.output << "\n";
}

}  // namespace

void add_compensate_command(CLI::App& app) {
  auto args = std::make_shared<CompensateArgs>();
  CLI::App* cmd = app.add_subcommand("compensate", "Motor command from a desired output through a backlash inverse");
  cmd->footer(
      "Examples:\n"
      "  cablelash compensate --trajectory 'sine:amp=10,freq=0.1' --duration 30 --params params.json "
      "--inverse smooth --zeta 1 --omega 50 -o command.csv\n"
      "  cablelash compensate --desired wanted.csv --time-col 'Time' --value-col 'Angle x' "
      "--m 1 --c-r 2.4 --c-l -2.4 --inverse exact\n"
      "Trajectory terms (joined by '+'): sine:amp,freq[,phase,offset]  "
      "trapezoid:amp,start,end[,ramp]  chirp:amp,f0,f1,duration[,phase]");

  auto* desired = cmd->add_option("--desired", args->desired_file, "CSV file with the desired output")
                      ;
  cmd->add_option("--time-col", args->time_col, "time column of --desired, name or 1-based index [s]")
      ->capture_default_str();
  cmd->add_option("--value-col", args->value_col, "desired-output column of --desired, name or 1-based index")
      ->capture_default_str();
  auto* traj = cmd->add_option("--trajectory", args->trajectory, "desired output as a trajectory spec");
  cmd->add_option("--rate", args->rate_hz, "sample rate for --trajectory [Hz]")->capture_default_str();
  cmd->add_option("--duration", args->duration_s, "duration for --trajectory [s]");
  desired->excludes(traj);
  traj->excludes(desired);

  auto* pfile = cmd->add_option("--params", args->params_file, "backlash parameter JSON (from identify)")
                    ;
  auto* m = cmd->add_option("--m", args->m, "backlash slope [output unit / input unit]");
  auto* cr = cmd->add_option("--c-r", args->c_r, "right offset [input unit]");
  auto* cl = cmd->add_option("--c-l", args->c_l, "left offset [input unit]");
  pfile->excludes(m)->excludes(cr)->excludes(cl);
  cmd->add_option("--angle-units", args->unit, "units of --m/--c-r/--c-l values, recorded in the output")
      ->check(CLI::IsMember({"deg", "rad"}))
      ->capture_default_str();

  cmd->add_option("--inverse", args->inverse, "none | exact | zhou | smooth")
      ->check(CLI::IsMember({"none", "exact", "zhou", "smooth"}))
      ->capture_default_str();
  cmd->add_option("--k", args->options.k, "zhou: gain on the desired rate [s / output unit]")->capture_default_str();
  cmd->add_option("--zeta", args->options.zeta, "smooth: filter damping ratio [-]")->capture_default_str();
  cmd->add_option("--omega", args->options.omega, "smooth: filter natural frequency [rad/s]")->capture_default_str();
  cmd->add_option("--dead-band", args->options.dead_band, "|change of u_d| at or below this counts as still")
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "output CSV (t, u_d, v, ...); '-' for stdout")->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "no messages but errors");

  cmd->callback([args, cmd] {
    if (cmd->count("--desired") == 0 && cmd->count("--trajectory") == 0)
      throw UsageError("give --desired FILE or --trajectory SPEC");
    run_compensate(*args, *cmd);
  });
}

}  // namespace cablelash::cli
