// `cablelash sweep`: the ζ/ω grid of the smooth inverse and the baselines, one row per run.
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <iostream>
#include <sstream>
#include <thread>

#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/eval/refine.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/eval/sweep_confirm.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/params_io.hpp"
#include "adaptive_options.hpp"
#include "closed_loop_options.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "sweep_options.hpp"

namespace cablelash::cli {

namespace {

struct SweepArgs {
  ClosedLoopArgs loop;
  std::string zeta = "0.5:2:4";
  std::string omega = "10:200:4";
  std::string spacing = "lin";
  std::string zhou_k = "1";
  bool zhou_given = false;
  bool no_none = false, no_exact = false;
  unsigned threads = 0;
  std::string shard;
  std::string output;
  bool resume = false;
  ObjectiveArgs objective;
  AdaptiveArgs adaptive;
  std::string forgetting = "0.9999";
  bool refine = false;
  int refine_evals = 40;
  std::size_t confirm = 0;
  std::string confirm_plant = "cable";
  bool quiet = false;
};

/// One run of a sweep per sample: the command, the plant's five series and the command
/// in rad (7 doubles = 56 B), with vectors' growth: 100 B.
constexpr double kSweepRunBytesPerSample = 100.0;
/// One row held: rows stream to the table in run order through a reorder window of 8 rows
/// a thread, so only that window is held, and with many plants (--plant params:A,B) the
/// summary holds every row (a SweepRow, its message): 1.2 kB a row (measured 0.93-0.94 kB
/// when every row was held; a failed row carries its message too).
constexpr double kSweepRowBytes = 1200.0;
constexpr double kSweepWindowRowsPerThread = 8.0;

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", s);
  return b;
}

std::vector<double> parse_list(const std::string& text) {
  std::vector<double> v;
  if (text.empty() || text == "none") return v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    double x = 0.0;
    if (!parse_finite(item, x) || !(x > 0.0))
      throw UsageError("--zhou-k: expected a comma-separated list of numbers > 0 (or none), got \"" + text + "\"");
    v.push_back(x);
  }
  return v;
}

void run_sweep_command(const SweepArgs& a) {
  require_offset_observer_alone(a.loop, a.adaptive.needed());
  require_cable_for_allow_mismatch(a.loop.allow_mismatch,
                                   a.loop.plant == "cable" || (a.confirm > 0 && a.confirm_plant == "cable"));
  // Every output declared and checked before any input is read (the journal joins them
  // in run_sweep, checked again before the first run).
  OutputSet out;
  add_closed_loop_inputs(out, a.loop);
  out.add_input(a.adaptive.initial_params, "--initial-params");
  out.declare(a.output, "-o");
  out.declare(a.objective.summary, "--summary");
  out.check();

  // Bounds before work: the runs in flight hold their samples, the table holds its rows.
  const double runs = 2.0 + static_cast<double>(parse_list(a.zhou_k).size()) +
                      static_cast<double>(GridAxis::parse(a.zeta, "--zeta").n) *
                          static_cast<double>(GridAxis::parse(a.omega, "--omega").n) *
                          (a.adaptive.mode == "rls" ? static_cast<double>(parse_forgetting_axis(
                                                          a.forgetting, "--forgetting", parse_spacing(a.spacing)).size())
                                                    : 1.0) *
                          static_cast<double>(std::max<std::size_t>(1, plant_files(a.loop.plant).size()));
  ClosedLoopFootprint footprint;
  footprint.bytes_per_sample = kSweepRunBytesPerSample;
  footprint.runs_at_once = a.threads > 0 ? a.threads : std::max(1u, std::thread::hardware_concurrency());
  // The rows held: the reorder window, and with many plants every row (the summary's).
  const bool many_plants = !plant_files(a.loop.plant).empty();
  const double held_rows = many_plants ? runs : kSweepWindowRowsPerThread * footprint.runs_at_once +
                                                    static_cast<double>(a.confirm);
  footprint.other_bytes = held_rows * kSweepRowBytes;
  footprint.other_what =
      many_plants ? message_number(runs) + " rows x " + message_number(kSweepRowBytes) +
                        " B (--zeta x --omega x plants: a point's objective needs its row on every plant)"
                  : message_number(held_rows) + " rows x " + message_number(kSweepRowBytes) +
                        " B (the reorder window" + std::string(a.confirm > 0 ? " and --confirm's best" : "") + ")";
  ClosedLoopInputs in = build_closed_loop(a.loop, footprint);
  if (!a.quiet)
    for (const std::string& note : in.notes) std::cerr << "cablelash sweep: note: " << note << "\n";
  SweepRequest request;
  SweepSettings& s = request.settings;
  s.setup = std::move(in.setup);
  s.desired_source = in.desired_source;
  s.spacing = parse_spacing(a.spacing);
  s.zeta = GridAxis::parse(a.zeta, "--zeta");
  s.omega = GridAxis::parse(a.omega, "--omega");
  s.zeta.validate("--zeta", s.spacing);  // the flag in the message; SweepSettings names the field
  s.omega.validate("--omega", s.spacing);
  s.zhou_k = parse_list(a.zhou_k);
  if (inverse_is_pi(s.setup)) {
    // zhou is a backlash inverse: a PI file's sweep has none, exact and the grid.
    if (a.zhou_given && !s.zhou_k.empty())
      throw UsageError("--zhou-k: zhou is a backlash inverse; --params " + a.loop.params_file +
                       " is a PI model: give --zhou-k none (or leave it out)");
    s.zhou_k.clear();
  }
  if (in.plant_models.empty() && !a.objective.over_plants.empty())
    throw UsageError("--objective-over-plants: chooses over a list of plants (--plant params:A.json,params:B.json); "
                     "this sweep runs on one plant");
  if (!in.plant_models.empty()) {
    // Every run on each plant (one plant too: the table says which in its plant column).
    s.plants = std::move(in.plant_models);
    s.setup.plant_model.reset();
    if (a.refine) throw UsageError("--refine: refines on one plant; not with --plant params:... (a list of plants)");
    if (a.confirm > 0) throw UsageError("--confirm: confirms on one plant; not with --plant params:...");
  }
  s.baseline_none = !a.no_none;
  s.baseline_exact = !a.no_exact;
  if (a.adaptive.needed()) {
    if (a.adaptive.mode != "rls")
      throw UsageError("--drift: in a sweep only with --adaptive rls (the baselines run the fixed inverse beside it)");
    if (a.refine) throw UsageError("--refine: refines the fixed inverse's (zeta, omega); not with --adaptive rls");
    AdaptiveSweep adaptive;
    adaptive.drift = resolve_drift(a.adaptive, s.setup.scenario, s.setup.plant);
    adaptive.options = resolve_adaptive(a.adaptive, s.setup.backlash, adaptive_pi(s.setup));
    adaptive.forgetting = parse_forgetting_axis(a.forgetting, "--forgetting", s.spacing);
    s.adaptive = adaptive;
  } else if (a.forgetting != "0.9999" || !a.adaptive.initial_params.empty() || !a.adaptive.initial_guess.empty() ||
             a.adaptive.options.update_rate_hz != AdaptiveOptions{}.update_rate_hz) {
    throw UsageError("--forgetting, --initial-params, --initial-guess, --update-rate: only with --adaptive rls");
  }
  const SweepObjective objective = a.objective.objective_value();
  if (!a.shard.empty()) {
    request.shard = Shard::parse(a.shard);
  } else if (auto slurm = Shard::from_slurm_environment([](const char* n) { return std::getenv(n); })) {
    request.shard = *slurm;
  }
  request.threads = a.threads;
  request.output = a.output;
  request.resume = a.resume;
  ProgressReporter progress("sweep" + (request.shard.count > 1 ? " " + request.shard.to_string() : std::string()),
                            a.quiet);
  std::size_t first = 0;
  bool started = false;
  request.progress = [&](std::size_t done, std::size_t total) {
    if (!started) {
      first = done;
      started = true;
    }
    progress.update(done, total, first);
  };
  if (a.refine && request.shard.count > 1)
    throw UsageError("--refine needs the whole grid: run it on the merged table's best, not on a shard");
  std::optional<ConfirmRequest> confirm;
  if (a.confirm > 0) {
    if (request.shard.count > 1) throw UsageError("--confirm needs the whole grid's ranking, not a shard's");
    confirm = ConfirmRequest{a.confirm, parse_plant_kind(a.confirm_plant)};
    confirm->validate(s);  // before the sweep's work, not after it
    if (confirm->plant == PlantKind::cable) {
      std::vector<std::string> notes;
      in.cable_check =
          require_cable_plant_match(in.params, s.setup.scenario, a.loop, "--confirm-plant cable", &notes, s.setup.u_d);
      if (!a.quiet)
        for (const std::string& note : notes) std::cerr << "cablelash sweep: note: " << note << "\n";
    }
  }

#ifdef __GLIBC__
  // Each run allocates its series anew (a few 100 kB vectors); glibc would map and unmap
  // them every time: 2 s of page faults in a 50 x 50 sweep of 60 s runs (5.7 s of work).
  // Kept on the heap, the memory is reused.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
#endif
  // The rows stream to the table; the summary comes from running reductions (its content
  // is computed whether or not it is written: the edge warning needs it).
  request.keep_rows = false;
  request.summary = objective;
  request.keep_best = a.confirm;
  SweepReport report = run_sweep(request, out);
  const std::size_t failed = report.failed;
  nlohmann::json doc = std::move(report.summary);
  if (!a.quiet && doc["best_on_edge"].is_object() && request.shard.count <= 1)
    std::cerr << "cablelash sweep: warning: " << doc["best_on_edge"]["message"].get<std::string>() << "\n";
  if (!a.quiet && doc.contains("grid_without_effect") && request.shard.count <= 1)
    std::cerr << "cablelash sweep: warning: " << doc["grid_without_effect"]["message"].get<std::string>() << "\n";
  if (!a.objective.summary.empty()) {
    doc["tool"] = "cablelash sweep";
    doc["version"] = kVersion;
    doc["table"] = a.output;
    doc["params_file"] = a.loop.params_file;
    if (!in.cable_check.is_null()) doc["cable_plant_check"] = in.cable_check;
    if (request.shard.count > 1) doc["shard"] = request.shard.to_string();
    if (a.refine) {
      if (doc["best"].is_null()) {
        doc["refined"] = nullptr;
      } else {
        RefineRequest rr;
        rr.zeta = doc["best"]["zeta"].get<double>();
        rr.omega = doc["best"]["omega_rad_s"].get<double>();
        rr.max_evaluations = a.refine_evals;
        const RefineReport refined = refine_smooth(s, objective, rr);
        doc["refined"] = to_json(refined);
      }
    }
    if (confirm) {
      const ConfirmReport c = confirm_sweep(s, report.kept_rows, objective, *confirm);
      doc["confirmation"] = to_json(c, objective);
      // The recommendation: the best confirmed run (the screening best when none is feasible there).
      if (c.best) {
        doc["recommended"] = {{"from", "confirmed"}, {"plant", to_string(c.plant)},
                              {"run", doc["confirmation"]["best"]}};
      } else {
        doc["recommended"] = {{"from", "screening (no confirmed run was feasible)"},
                              {"plant", to_string(s.setup.plant)}, {"run", doc["best"]}};
      }
      if (!a.quiet) {
        if (c.best) {
          const ConfirmedPoint& b = c.points[*c.best];
          std::cerr << "cablelash sweep: confirmed " << c.points.size() << " best points on the " << to_string(c.plant)
                    << " plant: best zeta " << message_number(b.screening.point.zeta) << ", omega "
                    << message_number(b.screening.point.omega) << " rad/s, max error "
                    << message_number(b.confirmed.metrics.max_error_deg) << " deg (rank " << b.screening_rank
                    << " on the " << to_string(c.screening_plant) << " plant, "
                    << message_number(b.screening.metrics.max_error_deg) << " deg there)\n";
        } else {
          std::cerr << "cablelash sweep: warning: none of the " << c.points.size() << " best points is feasible on the "
                    << to_string(c.plant) << " plant; the recommendation is the screening best\n";
        }
      }
    } else if (!doc["best"].is_null()) {
      doc["recommended"] = {{"from", "screening"}, {"plant", to_string(s.setup.plant)}, {"run", doc["best"]}};
    }
    char host[256] = "";
    ::gethostname(host, sizeof host - 1);
    doc["execution"] = {{"threads", report.threads}, {"host", host}, {"wall_time_s", report.wall_time_s},
                        {"runs_now", report.ran}, {"runs_resumed", report.resumed},
                        {"torn_lines_dropped", report.torn_dropped},
                        {"runs_per_s", report.wall_time_s > 0 ? static_cast<double>(report.ran) / report.wall_time_s : 0.0}};
    out.set(a.objective.summary, format_json(doc, a.objective.summary));
  }
  out.commit();  // the table and the summary together; the journal goes after them
  if (!a.quiet) {
    std::cerr << "cablelash sweep: " << report.runs << " runs (" << report.ran << " now, " << report.resumed
              << " resumed), " << failed << " failed, " << seconds(report.wall_time_s) << " s on "
              << report.threads << " threads";
    if (a.output != "-") std::cerr << " -> " << quote_for_message(a.output, 200);
    std::cerr << "\n";
  }
}

}  // namespace

void add_sweep_command(CLI::App& app) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* cmd = app.add_subcommand("sweep", "Sweep the smooth inverse's zeta and omega (and the baselines)");
  cmd->footer(
      "Examples:\n"
      "  cablelash sweep --params data/params/laprotek.json --scenario laprotek --trajectory 'sine:amp=10,freq=0.1' "
      "--zeta 0.3:2:20 --omega 5:500:30 --spacing log -o sweep.csv --summary sweep.json\n"
      "  cablelash sweep ... --shard 2/8 -o shard-2.csv   (then: cablelash merge shard-*.csv -o sweep.csv)\n"
      "  cablelash sweep ... --adaptive rls --forgetting 0.999,0.9999 --initial-guess 1,0,0   (lambda a third axis)\n"
      "In a Slurm array job --shard defaults to SLURM_ARRAY_TASK_ID/SLURM_ARRAY_TASK_COUNT. Table format: "
      "docs/sweep.md.");
  add_closed_loop_options(cmd, args->loop, "backlash", kSweepPlantHelp);
  cmd->add_option("--zeta", args->zeta, "damping ratio grid LO:HI:N [-]")->capture_default_str();
  cmd->add_option("--omega", args->omega, "natural frequency grid LO:HI:N [rad/s]")->capture_default_str();
  cmd->add_option("--spacing", args->spacing, "grid spacing of both axes: lin | log")
      ->check(CLI::IsMember({"lin", "log"}))->capture_default_str();
  cmd->add_option("--zhou-k", args->zhou_k, "zhou baselines: comma-separated gains k [s per output unit], or "
                                           "none (a PI params file: none)")
      ->capture_default_str();
  cmd->add_flag("--no-none", args->no_none, "leave out the uncompensated baseline");
  cmd->add_flag("--no-exact", args->no_exact, "leave out the exact-inverse baseline");
  cmd->add_option("--threads", args->threads, "worker threads (0: all cores); results do not depend on it")
      ->capture_default_str();
  cmd->add_option("--shard", args->shard, "run only shard I/N of the runs (run % N == I)");
  cmd->add_option("-o,--output", args->output, "table CSV ('-' = stdout); while running: <output>.partial")
      ->required();
  cmd->add_flag("--resume", args->resume, "continue a killed sweep from <output>.partial");
  add_objective_options(cmd, args->objective);
  add_adaptive_loop_options(cmd, args->adaptive);
  cmd->add_option("--forgetting", args->forgetting,
                  "rls: the lambda axis, a list L1,L2,... or LO:HI:N (--spacing log: memories 1/(1-lambda) in a "
                  "constant ratio), each in (0, 1]")
      ->capture_default_str();
  cmd->add_flag("--refine", args->refine, "refine the best grid point with NLopt COBYLA (into the summary)");
  cmd->add_option("--refine-evals", args->refine_evals, "closed-loop runs the refinement may use")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  cmd->add_option("--confirm", args->confirm,
                  "re-evaluate the K best feasible grid points (and none, exact) on --confirm-plant; the summary's "
                  "recommendation is the best confirmed run")
      ->check(CLI::Range(1, 10000));
  cmd->add_option("--confirm-plant", args->confirm_plant, "the plant --confirm runs on: cable | backlash")
      ->check(CLI::IsMember({"backlash", "cable"}))->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "no progress, no messages but errors");
  cmd->callback([args, cmd] {
    args->zhou_given = cmd->count("--zhou-k") > 0;
    if (args->refine && args->objective.summary.empty()) throw UsageError("--refine writes into --summary FILE: give it");
    if (args->confirm > 0 && args->objective.summary.empty())
      throw UsageError("--confirm writes into --summary FILE: give it");
    run_with_flags(kClosedLoopFlags, [&] { run_sweep_command(*args); });
  });
}

}  // namespace cablelash::cli
