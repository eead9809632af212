// `cablelash plot KIND FILES... -o fig.png`: one figure from the files the other commands write.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <cmath>

#include "cablelash/core/budget.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/report/leave_one_out_figure.hpp"
#include "cablelash/plot/render.hpp"
#include "cablelash/report/figures.hpp"
#include "cablelash/report/inputs.hpp"
#include "commands.hpp"
#include "validators.hpp"

namespace cablelash::cli {

namespace {

struct PlotArgs {
  std::string kind;
  std::vector<std::string> files;
  std::string output;
  std::string size;  // "WxH"
  double dpi = 0.0;
  std::string title;
  report::InverseShape shape;
  double max_memory_bytes = 0.0;  //!< [bytes] --max-memory
  std::string estimates;  // adaptive: the estimates CSV (default: beside the RLS run)
  std::string colour_scale = "auto";  // heatmap: auto | lin | log
  bool quiet = false;
};

bool is_json(const std::string& path) { return std::filesystem::path(path).extension() == ".json"; }

void need(const PlotArgs& a, std::size_t lo, std::size_t hi, const char* what) {
  if (a.files.size() < lo || a.files.size() > hi) throw UsageError("plot " + a.kind + " takes " + what);
}

/// The params file and the other file of a (params, data) pair, in either order.
std::pair<std::optional<std::string>, std::optional<std::string>> split_params(const std::vector<std::string>& files) {
  std::optional<std::string> params, data;
  for (const auto& f : files) (is_json(f) ? params : data) = f;
  return {params, data};
}

plot::Figure make_figure(const PlotArgs& a) {
  using namespace report;
  if (a.kind == "loop" || a.kind == "residuals") {
    need(a, a.kind == "loop" ? 1 : 2, 2, a.kind == "loop" ? "LOG.csv [PARAMS.json]" : "PARAMS.json LOG.csv");
    const auto [pp, lp] = split_params(a.files);
    if (!lp) throw UsageError("plot " + a.kind + ": give the log CSV");
    std::optional<ParamsInput> params;
    if (pp) params = read_params_input(*pp);
    const LogInput log = read_log_input(*lp, params ? &*params : nullptr);
    if (a.kind == "loop") return loop_figure(log, params ? &*params : nullptr);
    if (!params) throw UsageError("plot residuals: give the params JSON");
    return residuals_figure(log, *params);
  }
  if (a.kind == "rls") {
    need(a, 1, 2, "TRACE.csv [PARAMS.json]");
    const auto [pp, tp] = split_params(a.files);
    if (!tp) throw UsageError("plot rls: give the trace CSV");
    std::optional<ParamsInput> params;
    if (pp) params = read_params_input(*pp);
    return rls_figure(read_trace_input(*tp), params ? &*params : nullptr);
  }
  if (a.kind == "tracking" || a.kind == "motor" || a.kind == "trajectory") {
    if (a.kind == "trajectory") need(a, 1, 1, "one RUN (evaluate's CSV or metrics JSON, or a simulate tracking log)");
    else need(a, 1, 16, "RUN... (evaluate's CSVs or metrics JSONs, or simulate tracking logs)");
    std::vector<EvaluationInput> runs;
    for (const auto& f : a.files) runs.push_back(read_evaluation_input(f));
    if (a.kind == "tracking") return tracking_figure(runs);
    if (a.kind == "motor") return motor_figure(runs);
    return trajectory_figure(runs.front());
  }
  if (a.kind == "adaptive") {
    need(a, 1, 16, "RUN... (evaluate's CSVs or metrics JSONs; one of them --adaptive rls, or --estimates FILE)");
    std::vector<EvaluationInput> runs;
    for (const auto& f : a.files) runs.push_back(read_evaluation_input(f));
    std::optional<EstimatesInput> estimates;
    if (!a.estimates.empty()) estimates = read_estimates_input(a.estimates);
    bool found = estimates.has_value();
    for (const auto& r : runs) found = found || (adaptive_mode_of(r) == "rls" && !estimates_path_of(r).empty());
    if (!found)
      throw UsageError("plot adaptive: none of the runs has estimates beside it (RUN.csv.estimates.csv of "
                       "`cablelash evaluate --adaptive rls`); give such a run or --estimates FILE");
    return adaptive_figure(runs, estimates);
  }
  if (a.kind == "inverses") {
    need(a, 1, 1, "PARAMS.json");
    return inverses_figure(read_params_input(a.files[0]), a.shape);
  }
  if (a.kind == "leave-one-out") {
    need(a, 1, 1, "LOO.json (validate --leave-one-out's JSON)");
    return leave_one_out_figure(read_leave_one_out_input(a.files[0]));
  }
  if (a.kind == "cross") {
    need(a, 1, 1, "CROSS (validate --cross's JSON or its --table CSV)");
    return cross_figure(read_cross_input(a.files[0]), a.colour_scale);
  }
  if (a.kind == "heatmap") {
#if CABLELASH_REPORT_SWEEP
    need(a, 1, 1, "SWEEP (sweep.csv or sweep.json)");
    return sweep_figure(read_sweep_input(a.files[0]), a.colour_scale);
#else
    throw UsageError("plot heatmap: this build has no sweep module");
#endif
  }
  throw UsageError("plot: unknown kind '" + a.kind +
                   "'; kinds are: loop, residuals, rls, tracking, motor, trajectory, adaptive, inverses, heatmap, cross, "
                   "leave-one-out");
}

void run_plot(const PlotArgs& a) {
  if (a.kind == "inverses") {
    // One triangle cycle and a half at the shape's rate: t, u and each inverse's command,
    // offset, filtered offset and direction (about 12 doubles = 96 B, 128 B with growth).
    const double samples = std::ceil(1.5 * a.shape.period_s * a.shape.rate_hz) + 1.0;
    require_memory({samples * 128.0, message_number(samples) + " samples x 128 B", {"period_s"}}, a.max_memory_bytes);
  }
  OutputSet out;
  for (const std::string& file : a.files) out.add_input(file, "the input");
  out.add_input(a.estimates, "--estimates");
  out.declare(a.output, "-o");
  out.check();
  const std::string format = plot::figure_format_for(a.output, "-o");
  plot::Figure f = make_figure(a);
  if (!a.size.empty()) {
    const auto x = a.size.find('x');
    int w = 0, h = 0;
    try {
      if (x == std::string::npos) throw std::invalid_argument("no x");
      std::size_t used = 0;
      w = std::stoi(a.size.substr(0, x), &used);
      if (used != x) throw std::invalid_argument("width");
      h = std::stoi(a.size.substr(x + 1), &used);
      if (used != a.size.size() - x - 1) throw std::invalid_argument("height");
    } catch (const std::exception&) {
      throw UsageError("--size: expected WIDTHxHEIGHT in pixels (1200x800), got " + a.size);
    }
    f.width_px = w;
    f.height_px = h;
  }
  if (a.dpi > 0) {
    // Same physical size at another resolution: pixels scale with the dpi.
    if (a.size.empty()) {
      f.width_px = static_cast<int>(f.width_px * a.dpi / f.dpi);
      f.height_px = static_cast<int>(f.height_px * a.dpi / f.dpi);
    }
    f.dpi = a.dpi;
  }
  if (!a.title.empty()) f.title = a.title;
  try {
    f.validate();
  } catch (const DataError& e) {
    throw UsageError(e.what());
  }
  out.set(a.output, plot::encode_figure(f, format));
  out.commit();
  if (!a.quiet) std::cerr << "cablelash plot " << a.kind << ": " << f.width_px << "x" << f.height_px << " px -> " << quote_for_message(a.output, 200) << "\n";
}

}  // namespace

void add_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* cmd = app.add_subcommand("plot", kPlotDescription);
  cmd->footer(
      "Kinds and their files:\n"
      "  loop LOG.csv [PARAMS.json]       backlash loop, moving samples coloured, identified B (Fig. 5a)\n"
      "  residuals PARAMS.json LOG.csv    u - B(v) over time and as a histogram\n"
      "  rls TRACE.csv [PARAMS.json]      RLS estimates (+-2 sigma when the trace has sd_*) and trace P (Fig. 7d)\n"
      "  tracking RUN...                  tracking error of each run, zoomed at a direction change (Fig. 5b, c)\n"
      "  motor RUN...                     motor command and motor angle (exact and smooth)\n"
      "  trajectory RUN                   desired and measured output, error on the right axis\n"
      "  adaptive RUN... [--estimates F]  error of each run and the inverse's m, c_r, c_l (+-2 sigma) over time\n"
      "                                   (Fig. 7c, d); estimates: beside the `evaluate --adaptive rls` run\n"
      "  inverses PARAMS.json             exact, Zhou-Wen, smooth inverse on one triangle cycle (Fig. 2)\n"
      "  heatmap SWEEP                    max and RMS error over zeta, omega (sweep.csv / sweep.json)\n"
      "  cross CROSS                      validate --cross's rms matrix, fitted on x scored on (cross.json / .csv)\n"
      "  leave-one-out LOO.json           validate --leave-one-out's rms per log left out, its offset and shape\n"
      "RUN: `cablelash evaluate` output (CSV or its metrics JSON) or a `simulate --command` log.\n"
      "Example:\n  cablelash plot loop data/logs/laprotek.csv data/params/laprotek.json -o loop.png");
  cmd->add_option("kind", args->kind, "figure kind (see below)")->required();
  cmd->add_option("files", args->files, "input files")->required();
  cmd->add_option("-o,--output", args->output, "output image (.png or .svg)")->required();
  cmd->add_option("--size", args->size, "image size WIDTHxHEIGHT [px] (default: the figure's)");
  cmd->add_option("--dpi", args->dpi, "resolution [dots per inch]: scales text and lines (default 100)")
      ->check(in_range(30, 1200));
  cmd->add_option("--title", args->title, "figure title");
  cmd->add_option("--color-scale,--colour-scale", args->colour_scale,
                  "heatmap, cross: error colours lin | log | auto (log where the errors span more than two decades)")
      ->check(CLI::IsMember({"auto", "lin", "log"}))->capture_default_str();
  cmd->add_option("--estimates", args->estimates,
                  "adaptive: the estimates CSV (default: RUN.csv.estimates.csv of the --adaptive rls run)");
  cmd->add_option("--amplitude", args->shape.amplitude, "inverses: triangle peak [output unit] (default: 3 widths)")
      ->check(non_negative());
  cmd->add_option("--period", args->shape.period_s, "inverses: triangle period [s]")->check(positive())->capture_default_str();
  cmd->add_option("--k", args->shape.k, "inverses: zhou gain [s/unit] (default: 1 / triangle rate)")->check(non_negative());
  cmd->add_option("--zeta", args->shape.zeta, "inverses: smooth filter damping [-]")->check(positive())->capture_default_str();
  cmd->add_option("--omega", args->shape.omega, "inverses: smooth filter natural frequency [rad/s]")
      ->check(positive())
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "no message on stderr");
  add_max_memory_option(*cmd, args->max_memory_bytes);
  cmd->callback([args] {
    run_with_flags({{"period_s", "--period"}, {"max_memory_bytes", "--max-memory"}}, [&] { run_plot(*args); });
  });
}

}  // namespace cablelash::cli
