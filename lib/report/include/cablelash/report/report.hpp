#pragma once
// `cablelash report`: one Markdown document (report.md) and the same content as HTML
// (index.html, rendered by CommonMark: html.hpp), with figures as PNG files beside them.
// Each input adds its sections; a report of some inputs shows only those:
//
//   params      identified parameters with standard errors, fit, samples, solver;
//               the inverse characteristics (Fig. 2); with the log, the backlash loop
//               and the residuals
//   trace       RLS estimates over time and their final values
//   evaluation  the comparison table of the inverses; tracking error with a zoom,
//               motor command against motor angle, desired against measured output
//   sweep       best, refined and baseline settings; heatmaps over ζ and ω
//
// and, for every input, the tool version and the command that made it: the command line
// and folder the file recorded, shell-quoted (a file written before they were recorded:
// reconstructed from its metadata, and said so).
#include <optional>
#include <string>
#include <vector>

namespace cablelash {
class OutputSet;
}

namespace cablelash::report {

struct ReportRequest {
  std::optional<std::string> params;     //!< identify's params.json
  std::optional<std::string> trace;      //!< identify --trace CSV
  std::optional<std::string> sweep;      //!< sweep.csv or sweep.json
  std::vector<std::string> evaluations;  //!< evaluate's CSV (or its metrics JSON), simulate tracking logs
  std::optional<std::string> log;        //!< the log identify read (default: the one params.json names, if it exists)
  std::string output_dir;                //!< created if missing
  bool embed = false;                    //!< index.html carries the figures as data URIs
  bool figures = true;                   //!< draw figures (only when the plot module is built)
  double settle_s = 10.0;                //!< [s] metrics of runs without a metrics file count from here
  /// Inputs made from different parameters or scenarios (their recorded hashes differ)
  /// are refused (DataError naming two of them) unless this is set; then each run and
  /// the sweep are labelled with their source.
  bool allow_mixed = false;
  std::optional<double> from_s;          //!< [s] tracking and trajectory figures from here (default: the settle time)
  double dpi = 0.0;                      //!< [dots per inch] figures' resolution (0: each figure's own, 100)
  int width_px = 0, height_px = 0;       //!< [px] every figure's size (0: each figure's own; at --dpi: scaled)
  std::string colour_scale = "auto";     //!< the sweep heatmaps': auto (log beyond two decades) | lin | log

  void validate() const;                 //!< UsageError: no input, no output dir
};

struct ReportResult {
  std::string markdown_path, html_path;
  std::vector<std::string> figure_paths;
  std::vector<std::string> sections;     //!< the section titles written, in order
  std::string markdown;                  //!< what report.md holds
  /// Figures an earlier report in the folder wrote (its report.md links them) that this one
  /// does not: remove_stale_figures() takes them away after the commit.
  std::vector<std::string> stale_figures;
};

/// After a successful commit: removes `result.stale_figures` (an earlier report's figures,
/// which the new report.md no longer links). A file that cannot be removed is left.
void remove_stale_figures(const ReportResult& result) noexcept;

/// Declares the inputs, the folder and its files in `out` and checks them (before any
/// work), reads the inputs (a bad input is an error naming the file), draws the figures
/// and gives `out` their contents; the caller commits `out` (all or nothing).
[[nodiscard]] ReportResult run_report(const ReportRequest& request, OutputSet& out);

/// The same in an output set of its own, committed.
[[nodiscard]] ReportResult run_report(const ReportRequest& request);

/// Whether this build draws figures (the plot module is built).
[[nodiscard]] bool report_has_figures() noexcept;

}  // namespace cablelash::report
