// `cablelash export`: flags to an ExportRequest (io/export_c.hpp) through its option table
// (io/export_options.hpp; the inverse's rows are compensate's).
#include <iostream>
#include <memory>
#include <string>

#include "cablelash/core/format.hpp"
#include "cablelash/io/export_c.hpp"
#include "cablelash/io/export_options.hpp"
#include "cli_common.hpp"
#include "commands.hpp"
#include "option_cli.hpp"

namespace cablelash::cli {

namespace {

struct ExportArgs {
  ExportRequest request;
  bool quiet = false;
};

void run(const ExportArgs& a) {
  const GeneratedC g = run_export(a.request);
  if (!a.quiet)
    std::cerr << "cablelash export: " << g.settings << " -> " << quote_for_message(a.request.output, 200) << ", "
              << quote_for_message(export_header_path(a.request.output), 200) << "\n";
}

}  // namespace

void add_export_command(CLI::App& app) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* cmd = app.add_subcommand("export", "The compensator as dependency-free C99 for a controller (FILE.c, FILE.h)");
  cmd->footer(
      "Examples:\n"
      "  cablelash export --params params.json --inverse smooth --zeta 1 --omega 50 --rate 1000 -o compensator.c\n"
      "  cablelash export --params pi.json --inverse exact --rate 500 --prefix arm_comp -o arm_comp.c\n"
      "The double build equals `compensate` at the same rate bit for bit; see docs/export.md.");
  add_table_options(*cmd, export_options(), args->request, {{"--quiet", &args->quiet}});
  cmd->callback([args] {
    static const FlagNames flags = table_flag_names(export_options());
    run_with_flags(flags, [&] { run(*args); });
  });
}

}  // namespace cablelash::cli
