// `cablelash report`: report.md and index.html (with figures) from the files the commands write.
#include <iostream>
#include <memory>
#include <string>

#include "cablelash/core/error.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/report/report.hpp"
#include "commands.hpp"
#include "cli_common.hpp"

namespace cablelash::cli {

namespace {

struct ReportArgs {
  std::string params, trace, sweep, log;
  std::vector<std::string> evaluations;
  std::string output;
  bool embed = false;
  bool no_figures = false;
  double settle_s = 10.0;
  bool quiet = false;
};

void run_report_command(const ReportArgs& a) {
  report::ReportRequest r;
  if (!a.params.empty()) r.params = a.params;
  if (!a.trace.empty()) r.trace = a.trace;
  if (!a.sweep.empty()) r.sweep = a.sweep;
  if (!a.log.empty()) r.log = a.log;
  r.evaluations = a.evaluations;
  r.output_dir = a.output;
  r.embed = a.embed;
  r.figures = !a.no_figures;
  r.settle_s = a.settle_s;
  OutputSet set;
  const report::ReportResult out = report::run_report(r, set);
  set.commit();
  if (!a.quiet) {
    std::cerr << "cablelash report: " << out.sections.size() << " sections, " << out.figure_paths.size()
              << " figures -> " << out.markdown_path << "\n";
    std::cout << out.html_path << "\n";
  }
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report", "Write DIR/report.md and DIR/index.html (figures beside them)");
  cmd->footer(
      "Each input adds its sections; give any of them.\n"
      "Example:\n  cablelash report --params params.json --log log.csv --trace trace.csv \\\n"
      "    --evaluation none.csv --evaluation exact.csv --evaluation smooth.csv --sweep sweep.csv -o report/");
  cmd->add_option("--params", args->params, "identify's params.json");
  cmd->add_option("--trace", args->trace, "identify --trace CSV (RLS estimates)");
  cmd->add_option("--sweep", args->sweep, "sweep table (sweep.csv) or summary (sweep.json)");
  cmd->add_option("--evaluation", args->evaluations,
                  "a closed-loop run: evaluate's CSV or metrics JSON, or a simulate --command log (repeatable)");
  cmd->add_option("--log", args->log, "the log identify read (default: the one params.json names, if it exists)");
  cmd->add_option("-o,--output", args->output, "report folder")->required();
  cmd->add_flag("--embed", args->embed, "index.html carries the figures as data URIs (one file)");
  cmd->add_flag("--no-figures", args->no_figures, "tables and text only");
  cmd->add_option("--settle", args->settle_s, "runs without metrics: count errors from this time [s]")
      ->check(non_negative())
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing but errors");
  cmd->callback([args] {
    run_with_flags({{"inputs", "inputs (--params, --trace, --sweep, --evaluation, --log)"}, {"sweep", "--sweep"}, {"output_dir", "-o"},
                    {"settle_s", "--settle"}},
                   [&] { run_report_command(*args); });
  });
}

}  // namespace cablelash::cli
