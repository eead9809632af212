// `cablelash evaluate`: one closed-loop run, its time series and its metrics.
#include <iostream>
#include <memory>

#include "cablelash/core/format.hpp"
#include "cablelash/eval/evaluate_run.hpp"
#include "cablelash/io/output_set.hpp"
#include "adaptive_options.hpp"
#include "closed_loop_options.hpp"
#include "commands.hpp"

namespace cablelash::cli {

namespace {

struct EvaluateArgs {
  EvaluateRequest request;
  bool quiet = false;
};

void run_evaluate_command(const EvaluateArgs& args) {
  const EvaluateRequest& a = args.request;
  require_cable_for_allow_mismatch(a.loop.allow_mismatch, a.loop.plant == "cable");
  OutputSet out;
  declare_evaluate_outputs(out, a);
  const EvaluateReport report = run_evaluate(a);
  set_evaluate_outputs(out, a, report);
  out.commit();
  if (!args.quiet) {
    const ClosedLoopInputs& in = report.inputs;
    const std::string iu = in.params.input_unit, ou = in.params.output_unit;
    for (const std::string& note : in.notes) std::cerr << "cablelash evaluate: note: " << note << "\n";
    const EvaluationMetrics& m = report.run.metrics;
    std::cerr << "cablelash evaluate: " << report.plant << " plant, " << in.actuator << ", " << report.settings
              << ": max error " << message_number(m.max_error_deg) << " " << ou << ", rms "
              << message_number(m.rms_error_deg) << " " << ou << ", saturated " << message_number(100.0 * m.saturation_fraction) << " % (t >= "
              << message_number(in.setup.settle_s) << " s)";
    if (a.output != "-") std::cerr << " -> " << quote_for_message(a.output, 200);
    std::cerr << "\n";
    if (a.adaptive.mode == "rls") {
      const AdaptiveStats& st = report.adaptive->stats;
      std::cerr << "  rls: " << st.rls_updates << " updates, " << st.accepted << " of " << st.offered
                << " estimates accepted (held: " << st.held_warmup << " warm-up, " << st.held_covariance
                << " covariance, " << st.held_invalid << " invalid, " << st.held_change << " change); final ";
      if (st.final_pi) {
        std::cerr << "PI weights";
        for (double w : st.final_pi->weights) std::cerr << " " << message_number(w);
        std::cerr << " " << ou << "/" << iu << ", g " << message_number(st.final_pi->linear_gain) << " " << ou << "/"
                  << iu << ", d " << message_number(st.final_pi->offset) << " " << ou << "\n";
      } else {
        std::cerr << "m " << message_number(st.final_estimate.m) << ", c_r " << message_number(st.final_estimate.c_r)
                  << " " << iu << ", c_l " << message_number(st.final_estimate.c_l) << " " << iu << "\n";
      }
    }
  }
}

}  // namespace

void add_evaluate_command(CLI::App& app) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* cmd = app.add_subcommand("evaluate", "One closed-loop run: desired output -> inverse -> actuator -> plant");
  cmd->footer("Example:\n  cablelash evaluate --params data/params/laprotek.json --scenario laprotek "
              "--trajectory 'sine:amp=10,freq=0.1' --duration 30 --inverse smooth --zeta 1 --omega 50 "
              "--plant cable -o run.csv   (metrics in run.csv.metrics.json)");
  add_closed_loop_options(cmd, args->request.loop, "backlash");
  cmd->add_option("--inverse", args->request.inverse, "none | exact | zhou | smooth")
      ->check(CLI::IsMember({"none", "exact", "zhou", "smooth"}))->capture_default_str();
  cmd->add_option("--k", args->request.options.k, "zhou: gain on the desired rate [s/deg]")->capture_default_str();
  cmd->add_option("--zeta", args->request.options.zeta, "smooth: filter damping ratio [-]")->capture_default_str();
  cmd->add_option("--omega", args->request.options.omega, "smooth: filter natural frequency [rad/s]")->capture_default_str();
  cmd->add_option("-o,--output", args->request.output, "time series CSV ('-' = stdout)")->required();
  cmd->add_option("--metrics", args->request.metrics, "metrics JSON (default: <output>.metrics.json; '-' = stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "no messages but errors");
  add_adaptive_options(cmd, args->request.adaptive);
  cmd->callback([args, cmd] {
    // The online estimator's options with no estimator: an error, as in sweep.
    if (args->request.adaptive.mode != "rls")
      for (const char* flag : {"--forgetting", "--estimates", "--initial-params", "--initial-guess", "--update-rate"})
        if (cmd->count(flag) > 0) throw UsageError(std::string(flag) + ": only with --adaptive rls");
    run_with_flags(kClosedLoopFlags, [&] { run_evaluate_command(*args); });
  });
}

}  // namespace cablelash::cli
