// `cablelash export`: flags to an ExportRequest (io/export_c.hpp); the inverse's flags are
// compensate's own (inverse_options.hpp).
#include <iostream>
#include <memory>
#include <string>

#include "cablelash/core/format.hpp"
#include "cablelash/io/export_c.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "inverse_options.hpp"

namespace cablelash::cli {

namespace {

struct ExportArgs {
  ExportRequest request;
  std::string inverse = "smooth";
  bool single = false;
  bool quiet = false;
};

const FlagNames kExportFlags{{"params_file", "--params"}, {"rate", "--rate"},      {"inverse", "--inverse"},
                             {"k", "--k"},                 {"zeta", "--zeta"},      {"omega", "--omega"},
                             {"dead_band", "--dead-band"}, {"prefix", "--prefix"}, {"output", "-o"},
                             {"precision", "--float"},     {"rate_from", "--rate-from"}};

void run(ExportArgs& a) {
  ExportRequest request = a.request;
  request.inverse.kind = parse_inverse_kind(a.inverse);
  request.precision = a.single ? ExportPrecision::float32 : ExportPrecision::float64;
  const GeneratedC g = run_export(request);
  if (!a.quiet)
    std::cerr << "cablelash export: " << g.settings << " -> " << quote_for_message(request.output, 200) << ", "
              << quote_for_message(export_header_path(request.output), 200) << "\n";
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  ExportRequest& r = args->request;
  CLI::App* cmd = app.add_subcommand("export", "The compensator as dependency-free C99 for a controller (FILE.c, FILE.h)");
  cmd->footer(
      "Examples:\n"
      "  cablelash export --params params.json --inverse smooth --zeta 1 --omega 50 --rate 1000 -o compensator.c\n"
      "  cablelash export --params pi.json --inverse exact --rate 500 --prefix arm_comp -o arm_comp.c\n"
      "The double build equals `compensate` at the same rate bit for bit; see docs/export.md.");
  cmd->add_option("--params", r.params_file, "parameter JSON (from identify): backlash, PI or rate-dependent PI")->required();
  add_inverse_options(*cmd, args->inverse, r.inverse);
  add_rate_from_option(*cmd, r.rate_from);
  cmd->add_option("--rate", r.rate_hz, "the controller's fixed sample rate [Hz]")->check(positive())->required();
  cmd->add_flag("--float", args->single, "single precision (a backlash only; within docs/export.md's bound)");
  cmd->add_option("--prefix", r.prefix, "prefix of the C identifiers (PREFIX_state, PREFIX_step, ...)")
      ->capture_default_str();
  cmd->add_option("-o,--output", r.output, "the C source FILE.c (its header FILE.h is written beside it)")->required();
  add_quiet_flag(*cmd, args->quiet);
  cmd->callback([args] { run_with_flags(kExportFlags, [&] { run(*args); }); });
}

}  // namespace cablelash::cli
