#pragma once
// Each subcommand lives in its own file and adds itself to the top-level app here.
// A subcommand's callback does its work and throws cablelash::Error on failure; main()
// turns that into the message on stderr and the exit code.
#include <CLI/CLI.hpp>

#include "cli_common.hpp"

namespace cablelash::cli {

void add_compensate_command(CLI::App& app);
void add_simulate_command(CLI::App& app);
void add_identify_command(CLI::App& app);
void add_evaluate_command(CLI::App& app);
void add_sweep_command(CLI::App& app);
void add_merge_command(CLI::App& app);
void add_identify_actuator_command(CLI::App& app);
void add_validate_command(CLI::App& app);
void add_export_command(CLI::App& app);
/// What --help says of the commands cablelash-figures runs (listed by both programs).
inline constexpr const char* kReportDescription = "Write DIR/report.md and DIR/index.html (figures beside them)";
inline constexpr const char* kDemoDescription = "The main job: simulate laprotek, identify, sweep, evaluate, report";
inline constexpr const char* kPlotDescription =
    "Draw one figure (PNG, or SVG for -o *.svg) from the files the commands write";

#if CABLELASH_APP_REPORT
void add_report_command(CLI::App& app);
void add_demo_command(CLI::App& app);
#endif
#if CABLELASH_APP_PLOT
void add_plot_command(CLI::App& app);
#endif

/// Every subcommand this build links, in --help's order: the executables and the Python
/// module (which runs them in-process) register the same set.
inline void add_commands(CLI::App& app) {
  add_compensate_command(app);
  add_simulate_command(app);
  add_identify_command(app);
  add_evaluate_command(app);
  add_sweep_command(app);
  add_merge_command(app);
  add_identify_actuator_command(app);
  add_validate_command(app);
  add_export_command(app);
#if CABLELASH_APP_REPORT
  add_report_command(app);
  add_demo_command(app);
#endif
#if CABLELASH_APP_PLOT
  add_plot_command(app);
#endif
}

}  // namespace cablelash::cli
