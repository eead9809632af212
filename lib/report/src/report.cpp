#include "cablelash/report/report.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <sstream>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/io/file_io.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/io/output_set.hpp"
#include "json_at.hpp"
#include "report_markdown.hpp"
#include "report_sections.hpp"
#include "report_sources.hpp"
#include "cablelash/report/html.hpp"
#include "cablelash/report/inputs.hpp"
#if CABLELASH_REPORT_SWEEP
#include "cablelash/report/sweep_input.hpp"
#endif
#if CABLELASH_REPORT_FIGURES
#include "cablelash/plot/render.hpp"
#include "cablelash/report/figures.hpp"
#endif

namespace cablelash::report {

namespace fs = std::filesystem;

bool report_has_figures() noexcept { return CABLELASH_REPORT_FIGURES != 0; }

void ReportRequest::validate() const {
  if (!params && !trace && !sweep && evaluations.empty() && !log)
    throw FieldError(Problem{"inputs", "", "give at least one"});
  if (output_dir.empty()) throw FieldError(Problem{"output_dir", "", "is required"});
  if (colour_scale != "auto" && colour_scale != "lin" && colour_scale != "log")
    throw FieldError(Problem{"colour_scale", colour_scale, "must be auto, lin or log"});
  if (dpi != 0.0 && !(dpi >= 20.0 && dpi <= 1200.0))
    throw FieldError(Problem{"dpi", message_number(dpi), "must be in [20, 1200]"});
  if ((width_px != 0 || height_px != 0) && !(width_px >= 100 && height_px >= 100 && width_px <= 20000 && height_px <= 20000))
    throw FieldError(Problem{"size", std::to_string(width_px) + "x" + std::to_string(height_px),
                             "must be WIDTHxHEIGHT, each in [100, 20000] px"});
  if (!(settle_s >= 0.0) || !std::isfinite(settle_s))
    throw UsageError("report: settle_s must be a finite number >= 0, got " + message_number(settle_s));
#if !CABLELASH_REPORT_SWEEP
  if (sweep) throw FieldError(Problem{"sweep", "", "needs a build with the eval module"});
#endif
}

namespace {

using namespace detail;

std::string image_data_uri(const std::vector<PendingFigure>& figs, const std::string& url) {
  for (const auto& f : figs)
    if (f.file == url)
      return "data:image/png;base64," + base64(std::string_view(reinterpret_cast<const char*>(f.png.data()), f.png.size()));
  return url;
}

}  // namespace

ReportResult run_report(const ReportRequest& r) {
  OutputSet out;
  ReportResult result = run_report(r, out);
  out.commit();
  remove_stale_figures(result);
  return result;
}

void remove_stale_figures(const ReportResult& result) noexcept {
  for (const std::string& path : result.stale_figures) {
    std::error_code ec;
    fs::remove(path, ec);
  }
}

namespace {

/// The figures the report.md already in `dir` links ("(fig-NAME.png)"), present beside it,
/// that `written` does not hold: an earlier report's, left unlinked by the new one.
std::vector<std::string> stale_figures_in(const std::string& dir, const std::vector<std::string>& written) {
  std::vector<std::string> stale;
  const fs::path md = fs::path(dir) / "report.md";
  std::error_code ec;
  if (!fs::is_regular_file(md, ec)) return stale;
  std::string text;
  try {
    text = read_file(md.string());
  } catch (const Error&) {
    return stale;
  }
  for (std::size_t at = text.find("(fig-"); at != std::string::npos; at = text.find("(fig-", at + 1)) {
    const std::size_t end = text.find(".png)", at);
    if (end == std::string::npos) break;
    const std::string name = text.substr(at + 1, end + 4 - at - 1);
    if (name.find_first_of("/\\()\n") != std::string::npos) continue;  // a plain name in the folder only
    const std::string path = (fs::path(dir) / name).string();
    if (std::find(written.begin(), written.end(), path) != written.end()) continue;
    if (std::find(stale.begin(), stale.end(), path) != stale.end()) continue;
    if (fs::is_regular_file(path, ec)) stale.push_back(path);
  }
  return stale;
}

}  // namespace

ReportResult run_report(const ReportRequest& r, OutputSet& out) {
  r.validate();
  // Every output declared and checked before any input is read.
  if (r.params) out.add_input(*r.params, "--params");
  if (r.log) out.add_input(*r.log, "--log");
  if (r.trace) out.add_input(*r.trace, "--trace");
  if (r.sweep) out.add_input(*r.sweep, "--sweep");
  for (const auto& e : r.evaluations) out.add_input(e, "--evaluation");
  out.folder(r.output_dir, "-o");
  ReportResult result;
  result.markdown_path = (fs::path(r.output_dir) / "report.md").string();
  result.html_path = (fs::path(r.output_dir) / "index.html").string();
  out.declare(result.markdown_path, "-o");
  out.declare(result.html_path, "-o");
  out.check();
  std::optional<ParamsInput> params;
  if (r.params) params = read_params_input(*r.params);
  std::optional<LogInput> log;
  if (r.log) {
    log = read_log_input(*r.log, params ? &*params : nullptr);
  } else if (params) {
    // A recorded path is relative to the file that records it, not to where report runs.
    const std::string named = str_at(params->doc, {"inputs", "file"});
    fs::path found = named;
    if (!named.empty() && found.is_relative()) found = fs::path(*r.params).parent_path() / found;
    std::error_code ec;
    if (!named.empty() && named != "-" && fs::is_regular_file(found, ec)) {
      out.add_input(found.string(), "the log of --params");
      out.check();
      log = read_log_input(found.string(), &*params);
      // Another log at that path would draw its loop against these parameters: refuse it.
      const std::string recorded = str_at(params->doc, {"inputs", "samples_hash"});
      if (!recorded.empty()) {
        const std::string now = samples_hash({log->v, log->u});
        if (now != recorded)
          throw InputError(quote_for_message(*r.params, 200) + ": inputs.file " + quote_for_message(named, 200) +
                           " (found at " + quote_for_message(found.string(), 200) +
                           ") is not the log these parameters were identified from (samples hash " + now +
                           ", recorded " + recorded + "); give that log with --log");
      }
    }
  }
  std::optional<TraceInput> trace;
  if (r.trace) trace = read_trace_input(*r.trace);
  std::vector<EvaluationInput> runs;
  for (const auto& e : r.evaluations) runs.push_back(read_evaluation_input(e));
  // An online RLS run's estimates (beside it), read with the other inputs.
  std::optional<EstimatesInput> estimates;
  for (const auto& run : runs)
    if (adaptive_mode_of(run) == "rls")
      if (const std::string p = estimates_path_of(run); !p.empty()) {
        estimates = read_estimates_input(p);
        break;
      }
#if CABLELASH_REPORT_SWEEP
  std::optional<SweepInput> sweep;
  if (r.sweep) sweep = read_sweep_input(*r.sweep);
#endif

  // Inputs made from different parameters or scenarios are not one result.
  std::vector<Source> sources;
  if (params) {
    // A parameter file is its values: hashed here, whether or not it recorded its hash.
    // Every kind the same way: a run made from another file (of any kind) is refused.
    Provenance p = provenance_from_json(params->doc);
    p.params_hash = params_hash(params->model);
    sources.push_back({params->path, p});
  }
  if (log && log->meta) sources.push_back({log->path, provenance_from_json(*log->meta)});
  for (const auto& run : runs)
    if (run.meta) sources.push_back({run.metrics_path.empty() ? run.path : run.metrics_path, provenance_from_json(*run.meta)});
#if CABLELASH_REPORT_SWEEP
  if (sweep) sources.push_back({sweep->table_path, provenance_from_json(nlohmann::json{{"provenance", sweep->provenance}})});
#endif
  const bool mixed = check_mixed(sources, r.allow_mixed);

  Markdown md;
  Figures figs(r.figures && report_has_figures(), r.dpi, r.width_px, r.height_px);
  md.h1("cablelash report");
  {
    const nlohmann::json* summary = nullptr;
    const nlohmann::json* settings = nullptr;
#if CABLELASH_REPORT_SWEEP
    if (sweep && sweep->summary) summary = &*sweep->summary;
    if (sweep) settings = &sweep->settings;
#endif
    answer_section(md, params, runs, summary, settings);
  }
  std::string inputs = "Made by cablelash " + std::string(kVersion) + " from:\n\n";
  auto item = [&](const std::string& what, const std::string& path) { inputs += "- " + what + ": " + code(path) + "\n"; };
  if (params) item("parameters", params->path);
  if (log) item("log", log->path);
  if (trace) item("RLS trace", trace->path);
  for (const auto& run : runs) item("run " + md_text(run.label), run.path);
#if CABLELASH_REPORT_SWEEP
  if (sweep) item("sweep", sweep->table_path);
#endif
  md.para(inputs);
  if (const auto& inv = invocation()) {
    md.para("This report was made by (in its folder):");
    md.raw(code_block(shell_command(*inv)));
    md.raw("\n");
  }
  if (!report_has_figures()) md.para("This build draws no figures (configured with CABLELASH_WITH_PLOTS=OFF).");

  if (params) params_section(md, figs, *params, log ? &*log : nullptr, runs);
  if (log && !params) {
    md.h2("Log");
    md.para(code(log->path) + ": " + std::to_string(log->t.size()) + " samples over " + num(log->t.back() - log->t.front()) + " s.");
#if CABLELASH_REPORT_FIGURES
    figs.add(md, "fig-loop.png", "Backlash loop: measured output against motor angle, moving samples coloured",
             [&] { return loop_figure(*log, nullptr); });
#endif
    if (log->meta)
      command_block(md, "The log", str_at(*log->meta, {"tool"}), str_at(*log->meta, {"version"}), *log->meta,
                    simulate_command(*log->meta));
  }
  if (trace) trace_section(md, figs, *trace, params ? &*params : nullptr);
  if (!runs.empty()) evaluation_section(md, figs, runs, r.settle_s, estimates, mixed, r.from_s);
#if CABLELASH_REPORT_SWEEP
  if (sweep) sweep_section(md, figs, *sweep, mixed, r.colour_scale);
#endif

  result.markdown = md.str();
  result.sections = md.sections;
  ImageUrlMap embed;
  if (r.embed) embed = [&](const std::string& url) -> std::optional<std::string> { return image_data_uri(figs.list, url); };
  const std::string html = markdown_to_html_page(result.markdown, "cablelash report", embed);

  for (const auto& f : figs.list) {
    const std::string path = (fs::path(r.output_dir) / f.file).string();
    out.add(path, std::string(reinterpret_cast<const char*>(f.png.data()), f.png.size()), "-o");
    result.figure_paths.push_back(path);
  }
  result.stale_figures = stale_figures_in(r.output_dir, result.figure_paths);
  out.set(result.markdown_path, result.markdown);
  out.set(result.html_path, html);
  return result;
}

}  // namespace cablelash::report
