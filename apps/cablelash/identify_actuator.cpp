// `cablelash identify-actuator`: fits the actuator's closed loop (actuator.hpp) to a log
// of command and motor angle and writes actuator.json. Argument parsing only.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/identify/actuator.hpp"
#include "cablelash/identify/outliers.hpp"
#include "cablelash/io/csv_input.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "commands.hpp"
#include "validators.hpp"

namespace cablelash::cli {
namespace {

struct IdentifyActuatorArgs {
  std::string log;
  std::string command_col = "command", motor_col = "motor", time_col = "t";
  ActuatorFitOptions options;
  std::string output;
  bool quiet = false;
};

void run_identify_actuator(const IdentifyActuatorArgs& a) {
  OutputSet out;
  out.add_input(a.log, "the log");
  out.declare(a.output, "-o");
  out.check();
  CsvReadOptions ro;
  ro.min_rows = 20;
  // Read once ("-", FIFOs and /dev/stdin work); a corrupt row would decide the fit.
  CsvTable table = CsvInput(a.log).read(
      {ColumnSelector::parse(a.time_col), ColumnSelector::parse(a.command_col), ColumnSelector::parse(a.motor_col)},
      ro);
  const char* flags[] = {"--time-col", "--command-col", "--motor-col"};
  for (std::size_t i = 0; i < 3; ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (table.names[i] == table.names[j])
        throw UsageError(std::string(flags[j]) + " and " + flags[i] + " are the same column \"" + table.names[i] +
                         "\": the fit needs time, command and motor angle as three columns");
  refuse_gross_outliers(table, 0);  // a corrupt time first, else "not increasing" blames it
  require_increasing(table, 0);
  refuse_gross_outliers(table, 1);
  refuse_gross_outliers(table, 2);
  const ActuatorFit fit = identify_actuator(table.columns[0], table.columns[1], table.columns[2], a.options);
  const nlohmann::json inputs = {{"file", std::filesystem::path(a.log).filename().string()},
                                 {"samples_hash", samples_hash({table.columns[0], table.columns[1], table.columns[2]})},
                                 {"time_column", table.names[0]},
                                 {"command_column", table.names[1]},
                                 {"motor_column", table.names[2]},
                                 {"unit", "deg"},
                                 {"fit_dead_time", a.options.fit_dead_time},
                                 {"fit_integral", a.options.fit_integral},
                                 {"fit_load", a.options.fit_load},
                                 {"fit_viscous", a.options.fit_viscous},
                                 {"max_iterations", a.options.max_iterations},
                                 {"substeps", a.options.substeps}};
  nlohmann::json doc = actuator_to_json(fit, inputs);
  // No parameters used; the scenario of a simulated log (its metadata), the command line.
  doc["provenance"] = provenance_to_json(log_provenance(a.log));
  out.set(a.output, format_json(doc, a.output));
  out.commit();
  if (!a.quiet) {
    const ActuatorModel& m = fit.model;
    std::cerr << "cablelash identify-actuator: omega_n " << message_number(m.omega_n()) << " rad/s, zeta "
              << message_number(m.zeta()) << " (per unit inertia: kp " << message_number(m.kp) << " 1/s^2, ki "
              << message_number(m.ki) << " 1/s^3, kd " << message_number(m.kd) << " 1/s, viscous "
              << message_number(m.viscous) << " 1/s), torque limit " << message_number(m.accel_limit)
              << " deg/s^2, load " << message_number(m.coulomb) << " deg/s^2 over " << message_number(m.load_width)
              << " deg, dead time " << message_number(m.dead_time) << " s; rms " << message_number(fit.rms_deg)
              << " deg (" << message_number(100.0 * fit.rms_deg / fit.motor_range_deg) << " % of the motor's range), "
              << fit.iterations << " iterations, " << message_number(std::round(fit.time_s * 1e3) / 1e3) << " s";
    if (a.output != "-") std::cerr << " -> " << quote_for_message(a.output, 200);
    std::cerr << "\n";
  }
}

}  // namespace

void add_identify_actuator_command(CLI::App& app) {
  auto args = std::make_shared<IdentifyActuatorArgs>();
  CLI::App* cmd = app.add_subcommand(
      "identify-actuator", "Fit the actuator's closed loop (PID servo per unit inertia: torque limit, cable friction load, dead time) "
      "to a log");
  cmd->footer("Example:\n  cablelash identify-actuator log.csv --command-col command --motor-col motor -o actuator.json");
  cmd->add_option("log", args->log, "logged CSV with time, command and motor angle [s, deg]")->required();
  cmd->add_option("--command-col", args->command_col, "command column (name or 1-based index)")->capture_default_str();
  cmd->add_option("--motor-col", args->motor_col, "motor angle column")->capture_default_str();
  cmd->add_option("--time-col", args->time_col, "time column [s]")->capture_default_str();
  cmd->add_flag("--dead-time", args->options.fit_dead_time, "also fit a dead time (else 0)");
  cmd->add_flag_function("--no-integral", [args](std::int64_t) { args->options.fit_integral = false; },
                "a PD loop: hold ki at 0 (else fitted)");
  cmd->add_flag_function("--no-viscous", [args](std::int64_t) { args->options.fit_viscous = false; },
                         "hold the viscous term at 0 (else fitted)");
  cmd->add_flag_function("--no-load", [args](std::int64_t) { args->options.fit_load = false; },
                "no friction load on the motor: hold coulomb at 0 (else fitted with its width)");
  cmd->add_option("--max-iterations", args->options.max_iterations, "Ceres iterations, all stages of the fit together")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--substeps", args->options.substeps, "RK4 steps per sample interval (at least) on the whole log")
      ->check(CLI::Range(1, 1000))->capture_default_str();
  cmd->add_option("-o,--output", args->output, "actuator JSON ('-' = stdout)")->required();
  cmd->add_flag("-q,--quiet", args->quiet, "no messages but errors");
  cmd->callback([args] { run_identify_actuator(*args); });
}

}  // namespace cablelash::cli
