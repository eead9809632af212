// `cablelash report`: report.md and index.html (with figures) from the files the commands write.
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "cablelash/core/format.hpp"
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
  bool allow_mixed = false;
  std::optional<double> from_s;
  double dpi = 0.0;
  std::string size;
  std::string colour_scale = "auto";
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
  r.allow_mixed = a.allow_mixed;
  r.from_s = a.from_s;
  r.dpi = a.dpi;
  r.colour_scale = a.colour_scale;
  if (!a.size.empty()) {
    const auto x = a.size.find('x');
    try {
      if (x == std::string::npos) throw std::invalid_argument("no x");
      std::size_t used = 0;
      r.width_px = std::stoi(a.size.substr(0, x), &used);
      if (used != x) throw std::invalid_argument("width");
      r.height_px = std::stoi(a.size.substr(x + 1), &used);
      if (used != a.size.size() - x - 1) throw std::invalid_argument("height");
    } catch (const std::exception&) {
      throw UsageError("--size: expected WIDTHxHEIGHT in pixels (1050x800), got " + a.size);
    }
  }
  OutputSet set;
  const report::ReportResult out = report::run_report(r, set);
  set.commit();
  report::remove_stale_figures(out);
  if (!a.quiet) {
    std::cerr << "cablelash report: " << out.sections.size() << " sections, " << out.figure_paths.size()
              << " figures -> " << quote_for_message(out.markdown_path, 200) << "\n";
    std::cout << out.html_path << "\n";
  }
}

}  // namespace

void add_report_command(CLI::App& app) {
  auto args = std::make_shared<ReportArgs>();
  CLI::App* cmd = app.add_subcommand("report", kReportDescription);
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
  cmd->add_flag("--allow-mixed", args->allow_mixed,
                "report inputs made from different params or scenarios (refused otherwise, exit 65), each row "
                "labelled with its source");
  cmd->add_option("--settle", args->settle_s, "runs without metrics: count errors from this time [s]")
      ->check(non_negative())
      ->capture_default_str();
  cmd->add_option("--from", args->from_s,
                  "tracking and trajectory figures from this time [s] (default: each run's settle time; 0: the start-up)")
      ->check(non_negative());
  cmd->add_option("--dpi", args->dpi, "figures' resolution [dots per inch] (default 100): text and lines scale")
      ->check(positive());
  cmd->add_option("--color-scale,--colour-scale", args->colour_scale,
                  "sweep heatmaps: error colours lin | log | auto (log where the errors span more than two decades)")
      ->check(CLI::IsMember({"auto", "lin", "log"}))->capture_default_str();
  cmd->add_option("--size", args->size, "every figure's size WIDTHxHEIGHT [px] (default: each figure's own)");
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing but errors");
  cmd->callback([args] {
    run_with_flags({{"inputs", "inputs (--params, --trace, --sweep, --evaluation, --log)"}, {"sweep", "--sweep"}, {"output_dir", "-o"},
                    {"settle_s", "--settle"}, {"dpi", "--dpi"}, {"size", "--size"}},
                   [&] { run_report_command(*args); });
  });
}

}  // namespace cablelash::cli
