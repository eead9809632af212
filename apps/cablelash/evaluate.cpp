// `cablelash evaluate`: one closed-loop run, its time series and its metrics.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cablelash/core/format.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/plant/simulate.hpp"
#include "closed_loop_options.hpp"
#include "commands.hpp"

namespace cablelash::cli {

namespace {

struct EvaluateArgs {
  ClosedLoopArgs loop;
  std::string inverse = "smooth";
  InverseOptions options;
  std::string output;
  std::string metrics;
  bool quiet = false;
};

void run_evaluate(const EvaluateArgs& a) {
  ClosedLoopInputs in = load_closed_loop_inputs(a.loop);
  InverseOptions inv = a.options;
  inv.kind = parse_inverse_kind(a.inverse);
  inv.validate();
  const EvaluationReport r = evaluate(in.setup, inv);

  const std::vector<CsvColumn> columns = {{"t", r.t},       {"u_d", r.u_d},     {"v", r.v},
                                          {"theta_m", r.motor}, {"u", r.u},     {"error", r.error},
                                          {"motor_rate", r.motor_rate}, {"torque", r.torque}};
  std::string settings = "inverse " + to_string(inv.kind);
  if (inv.kind == InverseKind::zhou) settings += ", k " + format_number(inv.k) + " s/deg";
  if (inv.kind == InverseKind::smooth)
    settings += ", zeta " + format_number(inv.zeta) + ", omega " + format_number(inv.omega) + " rad/s";
  const std::vector<std::string> comments = {
      std::string("cablelash ") + kVersion + " evaluate, plant " + to_string(in.setup.plant) + ", scenario " +
          in.setup.scenario.name + ", " + settings,
      "units: t [s], u_d [deg], v [deg], theta_m [deg], u [deg], error [deg] (= u_d - u), motor_rate [deg/s], "
      "torque [N m]"};

  nlohmann::json inverse = {{"kind", to_string(inv.kind)}};
  if (inv.kind == InverseKind::zhou) inverse["k_s_per_deg"] = inv.k;
  if (inv.kind == InverseKind::smooth) inverse.update({{"zeta", inv.zeta}, {"omega_rad_s", inv.omega}});
  nlohmann::json meta = {
      {"schema_version", 1},
      {"tool", "cablelash evaluate"},
      {"version", kVersion},
      {"plant", to_string(in.setup.plant)},
      {"scenario", scenario_to_json(in.setup.scenario)},
      {"params_file", a.loop.params_file},
      {"backlash_deg", {{"m", in.setup.backlash.m}, {"c_r", in.setup.backlash.c_r}, {"c_l", in.setup.backlash.c_l}}},
      {"desired", in.desired_source},
      {"inverse", inverse},
      {"settle_s", in.setup.settle_s},
      {"series", a.output},
      {"metrics", to_json(r.metrics)}};
  if (in.setup.plant == PlantKind::backlash)
    meta["backlash_plant"] = {{"load_inertia_kg_m2", in.setup.load.inertia},
                              {"coulomb_torque_Nm", in.setup.load.coulomb_torque},
                              {"integrator", in.setup.integrator.exponential ? "exponential" : "rk4"},
                              {"switch_steps", in.setup.integrator.switch_steps}};

  // The series and its metrics are one result: the metrics are checked before anything is
  // written, and a series whose metrics cannot be written is removed again.
  const std::string metrics_path = a.metrics.empty() ? (a.output == "-" ? "" : a.output + ".metrics.json") : a.metrics;
  if (!metrics_path.empty()) require_finite_numbers(meta, metrics_path);
  // A rename over a device or a symlink would replace it: refuse those.
  for (const std::string& path : {a.output, metrics_path}) {
    std::error_code ec;
    const auto st = std::filesystem::symlink_status(path, ec);
    if (path != "-" && !path.empty() && !ec && std::filesystem::exists(st) && !std::filesystem::is_regular_file(st))
      throw OutputError(path + ": exists and is not a regular file (use '-' for stdout)");
  }
  if (metrics_path == "-" && a.output == "-") throw UsageError("--metrics - and -o - cannot both go to stdout");
  write_csv(a.output, columns, comments);
  if (metrics_path == "-") {
    std::cout << meta.dump(2) << "\n";
  } else if (!metrics_path.empty()) {
    try {
      write_json_file(metrics_path, meta);
    } catch (...) {
      if (a.output != "-") std::remove(a.output.c_str());
      throw;
    }
  }
  if (!a.quiet) {
    const EvaluationMetrics& m = r.metrics;
    std::cerr << "cablelash evaluate: " << to_string(in.setup.plant) << " plant, " << settings << ": max error "
              << message_number(m.max_error_deg) << " deg, rms " << message_number(m.rms_error_deg)
              << " deg, saturated " << message_number(100.0 * m.saturation_fraction) << " % (t >= "
              << message_number(in.setup.settle_s) << " s)";
    if (a.output != "-") std::cerr << " -> " << a.output;
    std::cerr << "\n";
  }
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "One closed-loop run: desired output -> inverse -> actuator -> plant");
  cmd->footer("Example:\n  cablelash evaluate --params data/params/laprotek.json --scenario laprotek "
              "--trajectory 'sine:amp=10,freq=0.1' --duration 30 --inverse smooth --zeta 1 --omega 50 "
              "--plant cable -o run.csv   (metrics in run.csv.metrics.json)");
  add_closed_loop_options(cmd, args->loop, "backlash");
  cmd->add_option("--inverse", args->inverse, "none | exact | zhou | smooth")
      ->check(CLI::IsMember({"none", "exact", "zhou", "smooth"}))->capture_default_str();
  cmd->add_option("--k", args->options.k, "zhou: gain on the desired rate [s/deg]")->capture_default_str();
  cmd->add_option("--zeta", args->options.zeta, "smooth: filter damping ratio [-]")->capture_default_str();
  cmd->add_option("--omega", args->options.omega, "smooth: filter natural frequency [rad/s]")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "time series CSV ('-' = stdout)")->required();
  cmd->add_option("--metrics", args->metrics, "metrics JSON (default: <output>.metrics.json; '-' = stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "no messages but errors");
  cmd->callback([args] { run_with_flags(kClosedLoopFlags, [&] { run_evaluate(*args); }); });
}

}  // namespace cablelash::cli
