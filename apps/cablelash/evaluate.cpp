// `cablelash evaluate`: one closed-loop run, its time series and its metrics.
#include <cstdio>
#include <filesystem>
#include <optional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "cablelash/core/format.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/plant/simulate.hpp"
#include "adaptive_options.hpp"
#include "closed_loop_options.hpp"
#include "commands.hpp"

namespace cablelash::cli {

namespace {

struct EvaluateArgs {
  ClosedLoopArgs loop;
  std::string inverse = "smooth";
  InverseOptions options;
  std::string output;
  std::string metrics;
  bool quiet = false;
  AdaptiveArgs adaptive;
};

void run_evaluate(const EvaluateArgs& a) {
  // Every output declared and checked before any input is read or any work done.
  const bool rls = a.adaptive.mode == "rls";
  const std::string metrics_path = a.metrics.empty() ? beside(a.output, ".metrics.json") : a.metrics;
  const std::string estimates_path =
      !rls ? "" : (a.adaptive.estimates.empty() ? beside(a.output, ".estimates.csv") : a.adaptive.estimates);
  if (plant_files(a.loop.plant).size() > 1)
    throw UsageError("--plant: evaluate runs one plant; a list of params: plants is for sweep");
  OutputSet out;
  add_closed_loop_inputs(out, a.loop);
  out.add_input(a.adaptive.initial_params, "--initial-params");
  out.declare(a.output, "-o");
  out.declare(metrics_path, a.metrics.empty() ? "the metrics (-o + .metrics.json)" : "--metrics");
  out.declare(estimates_path, a.adaptive.estimates.empty() ? "the estimates (-o + .estimates.csv)" : "--estimates");
  out.check();

  ClosedLoopInputs in = load_closed_loop_inputs(a.loop);
  // The per-cycle table is bounded by the run: a cycle of at least one sample interval.
  if (a.adaptive.cycle_s) {
    const std::vector<double>& t = in.setup.t;
    const double dt = (t.back() - t.front()) / static_cast<double>(t.size() - 1);  // [s] mean
    if (!(*a.adaptive.cycle_s >= dt))
      throw UsageError("--cycle: must be at least the sampling interval " + message_number(dt) +
                       " s (a row per cycle, at most one per sample), got " + message_number(*a.adaptive.cycle_s));
  }
  InverseOptions inv = a.options;
  inv.kind = parse_inverse_kind(a.inverse);
  inv.validate();
  if (inv.kind == InverseKind::zhou && inverse_is_pi(in.setup))
    throw UsageError("--inverse zhou: a backlash inverse; --params " + a.loop.params_file +
                     " is a PI model: give --inverse none, exact or smooth");
  std::optional<AdaptiveReport> adaptive;
  if (a.adaptive.needed()) {
    const BacklashDrift drift = resolve_drift(a.adaptive, in.setup.scenario, in.setup.plant);
    const AdaptiveOptions options = resolve_adaptive(a.adaptive, in.setup.backlash, in.setup.inverse_pi);
    adaptive = evaluate_adaptive(in.setup, inv, options, drift);
  }
  const EvaluationReport r = adaptive ? adaptive->run : evaluate(in.setup, inv);

  const std::string iu = in.params.input_unit, ou = in.params.output_unit;
  const std::string plant = plant_description(in.setup);
  const std::vector<CsvColumn> columns = {{"t", r.t},       {"u_d", r.u_d},     {"v", r.v},
                                          {"theta_m", r.motor}, {"u", r.u},     {"error", r.error},
                                          {"motor_rate", r.motor_rate}, {"torque", r.torque}};
  std::string settings = "inverse " + to_string(inv.kind);
  if (inv.kind == InverseKind::zhou) settings += ", k " + format_number(inv.k) + " s/" + ou;
  if (inv.kind == InverseKind::smooth)
    settings += ", zeta " + format_number(inv.zeta) + ", omega " + format_number(inv.omega) + " rad/s";
  // Every file of the result records the params and scenario it used.
  nlohmann::json provenance = provenance_to_json(
      {params_hash(in.params), scenario_hash(in.setup.scenario), bundled_scenario_of(in.setup.scenario)});
  if (in.setup.plant_model) provenance["plant_params_hash"] = in.setup.plant_model->hash;
  const std::vector<std::string> comments = {
      std::string("cablelash ") + kVersion + " evaluate, plant " + plant + ", scenario " +
          in.setup.scenario.name + ", actuator " + in.actuator + ", " + settings,
      "units: t [s], u_d [" + ou + "], v [" + iu + "], theta_m [" + iu + "] (the drive's position), u [" + ou +
          "], error [" + ou + "] (= u_d - u), motor_rate [" + iu + "/s], torque [N m]" +
          (in.setup.servo || in.setup.actuator_model ? " (0: not modelled)" : ""),
      provenance_comment(provenance)};

  nlohmann::json inverse = {{"kind", to_string(inv.kind)}};
  if (inv.kind == InverseKind::zhou) inverse["k_s_per_deg"] = inv.k;
  if (inv.kind == InverseKind::smooth) inverse.update({{"zeta", inv.zeta}, {"omega_rad_s", inv.omega}});
  nlohmann::json meta = {
      {"schema_version", 1},
      {"tool", "cablelash evaluate"},
      {"version", kVersion},
      {"plant", to_string(in.setup.plant)},
      {"scenario", scenario_to_json(in.setup.scenario)},
      {"params_file", a.loop.params_file},
      {"model", in.params.kind()},
      {"units", {{"input", iu}, {"output", ou}, {"command", iu}, {"error", ou}, {"rate", iu + "/s"}}},
      {"actuator", in.actuator},
      {"desired", in.desired_source},
      {"inverse", inverse},
      {"settle_s", in.setup.settle_s},
      {"series", a.output},
      {"metrics", to_json(r.metrics)},
      {"provenance", provenance}};
  // The inverse's model in the params' units.
  if (const BacklashParams* b = in.params.backlash())
    // One key whatever the units (it was "backlash_deg" for degrees): its units inside.
    meta["backlash"] = {{"m", b->m}, {"c_r", b->c_r}, {"c_l", b->c_l},
                        {"units", {{"m", ou + "/" + iu}, {"c_r", iu}, {"c_l", iu}}}};
  else
    meta["pi"] = to_json(inverse_model_params(in.setup));
  if (in.setup.plant_model) {
    const PlantModel& pm = *in.setup.plant_model;
    meta["plant_model"] = {{"file", pm.file}, {"model", model_kind(pm.params)}, {"params_hash", pm.hash}};
    meta["plant_model"]["params"] = to_json(pm.params);
  }
  if (adaptive) {
    const AdaptiveOptions o = resolve_adaptive(a.adaptive, in.setup.backlash, in.setup.inverse_pi);
    meta["adaptive"] = {{"mode", a.adaptive.mode},
                        {"initial_deg", {{"m", o.initial.m}, {"c_r", o.initial.c_r}, {"c_l", o.initial.c_l}}},
                        {"forgetting", o.forgetting},
                        {"update_rate_hz", o.update_rate_hz},
                        {"drift", a.adaptive.drift},
                        {"stats", to_json(adaptive->stats)}};
    if (o.initial_pi) {  // RLS estimated the PI's θ, not a backlash
      meta["adaptive"].erase("initial_deg");
      meta["adaptive"]["initial_pi"] = to_json(ModelParams{*o.initial_pi});
    }
    if (a.adaptive.drift != "none") meta["adaptive"]["drift_reference_s"] = a.adaptive.drift_reference_s;
  }
  // A "_deg" name must not label another unit: errors in the output's, tracking and rate in the input's.
  label_metric_units(meta["metrics"], iu, ou);
  if (!in.cable_check.is_null()) meta["cable_plant_check"] = in.cable_check;
  if (in.setup.servo) meta["servo"] = {{"spec", in.setup.servo->describe()}, {"unit", iu}};
  if (in.setup.actuator_model) {
    const ActuatorModel& m = *in.setup.actuator_model;
    meta["actuator_model"] = {{"file", a.loop.actuator_file},      {"model", kActuatorModelName},
                              {"kp_per_s2", m.kp},                 {"ki_per_s3", m.ki},
                              {"kd_per_s", m.kd},                  {"accel_limit_deg_s2", m.accel_limit},
                              {"viscous_per_s", m.viscous},        {"coulomb_deg_s2", m.coulomb},
                              {"load_width_deg", m.load_width},    {"dead_time_s", m.dead_time},
                              {"omega_n_rad_s", m.omega_n()},      {"zeta", m.zeta()}};
  }
  if (a.adaptive.cycle_s) {
    meta["metrics"]["cycle_s"] = *a.adaptive.cycle_s;
    meta["metrics"]["max_error_per_cycle_deg"] = max_error_per_cycle(r.t, r.error, *a.adaptive.cycle_s);
  }
  // The scenario motor's load and integrator: not used behind a servo or an identified actuator.
  if (in.setup.plant == PlantKind::backlash && !in.setup.servo && !in.setup.actuator_model)
    meta["backlash_plant"] = {{"load_inertia_kg_m2", in.setup.load.inertia},
                              {"coulomb_torque_Nm", in.setup.load.coulomb_torque},
                              {"integrator", in.setup.integrator.exponential ? "exponential" : "rk4"},
                              {"switch_steps", in.setup.integrator.switch_steps}};

  // The series, its estimates and its metrics are one result: one commit.
  if (!estimates_path.empty()) meta["estimates"] = estimates_path;
  out.set(a.output, format_csv(columns, comments));
  if (!estimates_path.empty()) out.set(estimates_path, format_estimates_csv(adaptive->estimates, {comments.front(), comments.back()},
                                                                          in.setup.inverse_pi ? in.setup.inverse_pi->thresholds : std::vector<double>{}));
  if (!metrics_path.empty()) out.set(metrics_path, format_json(meta, metrics_path));
  out.commit();
  if (!a.quiet) {
    for (const std::string& note : in.notes) std::cerr << "cablelash evaluate: note: " << note << "\n";
    const EvaluationMetrics& m = r.metrics;
    std::cerr << "cablelash evaluate: " << plant << " plant, " << in.actuator << ", " << settings
              << ": max error " << message_number(m.max_error_deg) << " " << ou << ", rms "
              << message_number(m.rms_error_deg) << " " << ou << ", saturated " << message_number(100.0 * m.saturation_fraction) << " % (t >= "
              << message_number(in.setup.settle_s) << " s)";
    if (a.output != "-") std::cerr << " -> " << quote_for_message(a.output, 200);
    std::cerr << "\n";
    if (rls) {
      const AdaptiveStats& st = adaptive->stats;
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
  add_closed_loop_options(cmd, args->loop, "backlash");
  cmd->add_option("--inverse", args->inverse, "none | exact | zhou | smooth")
      ->check(CLI::IsMember({"none", "exact", "zhou", "smooth"}))->capture_default_str();
  cmd->add_option("--k", args->options.k, "zhou: gain on the desired rate [s/deg]")->capture_default_str();
  cmd->add_option("--zeta", args->options.zeta, "smooth: filter damping ratio [-]")->capture_default_str();
  cmd->add_option("--omega", args->options.omega, "smooth: filter natural frequency [rad/s]")->capture_default_str();
  cmd->add_option("-o,--output", args->output, "time series CSV ('-' = stdout)")->required();
  cmd->add_option("--metrics", args->metrics, "metrics JSON (default: <output>.metrics.json; '-' = stdout)");
  cmd->add_flag("-q,--quiet", args->quiet, "no messages but errors");
  add_adaptive_options(cmd, args->adaptive);
  cmd->callback([args, cmd] {
    // The online estimator's options with no estimator: an error, as in sweep.
    if (args->adaptive.mode != "rls")
      for (const char* flag : {"--forgetting", "--estimates", "--initial-params", "--initial-guess", "--update-rate"})
        if (cmd->count(flag) > 0) throw UsageError(std::string(flag) + ": only with --adaptive rls");
    run_with_flags(kClosedLoopFlags, [&] { run_evaluate(*args); });
  });
}

}  // namespace cablelash::cli
