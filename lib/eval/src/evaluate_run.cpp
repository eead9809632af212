// `evaluate`'s run: the loop of the request and the metrics document the command writes.
#include "cablelash/eval/evaluate_run.hpp"

#include <utility>

#include "cablelash/core/format.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/identify/actuator.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/io/params_io.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/plant/simulate.hpp"

namespace cablelash {

EvaluateFiles evaluate_files(const EvaluateRequest& r) {
  EvaluateFiles f;
  f.series = r.output;
  f.metrics = !r.metrics.empty() ? r.metrics : r.output.empty() ? "" : beside(r.output, ".metrics.json");
  if (r.adaptive.mode == "rls")
    f.estimates = !r.adaptive.estimates.empty() ? r.adaptive.estimates
                  : r.output.empty()            ? ""
                                                : beside(r.output, ".estimates.csv");
  return f;
}

void declare_evaluate_outputs(OutputSet& out, const EvaluateRequest& r) {
  // Every output declared and checked before any input is read or any work done.
  const EvaluateFiles f = evaluate_files(r);
  if (plant_files(r.loop.plant).size() > 1)
    throw UsageError("--plant: evaluate runs one plant; a list of params: plants is for sweep");
  add_closed_loop_inputs(out, r.loop);
  out.add_input(r.adaptive.initial_params, "--initial-params");
  out.declare(f.series, "-o");
  out.declare(f.metrics, r.metrics.empty() ? "the metrics (-o + .metrics.json)" : "--metrics");
  out.declare(f.estimates, r.adaptive.estimates.empty() ? "the estimates (-o + .estimates.csv)" : "--estimates");
  out.check();
}

std::vector<std::string> evaluate_column_names() {
  return {"t", "u_d", "v", "theta_m", "u", "error", "motor_rate", "torque"};
}

EvaluateReport run_evaluate(const EvaluateRequest& a) {
  if (plant_files(a.loop.plant).size() > 1)
    throw UsageError("--plant: evaluate runs one plant; a list of params: plants is for sweep");
  throw_if(a.loop.check());
  require_offset_observer_alone(a.loop, a.adaptive.needed());
  EvaluateReport report;
  report.inputs = build_closed_loop(a.loop);
  ClosedLoopInputs& in = report.inputs;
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
  report.inverse = inv;
  if (a.adaptive.needed()) {
    const BacklashDrift drift = resolve_drift(a.adaptive, in.setup.scenario, in.setup.plant);
    const AdaptiveOptions options = resolve_adaptive(a.adaptive, in.setup.backlash, adaptive_pi(in.setup));
    report.adaptive = evaluate_adaptive(in.setup, inv, options, drift);
    report.run = std::move(report.adaptive->run);
    report.adaptive->run = {};
  } else {
    report.run = evaluate(in.setup, inv);
  }
  const EvaluationReport& r = report.run;

  const std::string iu = in.params.input_unit, ou = in.params.output_unit;
  report.plant = plant_description(in.setup);
  std::string& settings = report.settings;
  settings = "inverse " + to_string(inv.kind);
  if (in.setup.inverse_rate_pi && inv.kind != InverseKind::none)
    settings += ", rate from the " + to_string(in.setup.rate_from);
  if (inv.kind == InverseKind::zhou) settings += ", k " + format_number(inv.k) + " s/" + ou;
  if (inv.kind == InverseKind::smooth)
    settings += ", zeta " + format_number(inv.zeta) + ", omega " + format_number(inv.omega) + " rad/s";
  if (in.setup.offset_observer) settings += ", offset observer " + in.setup.offset_observer->describe() + " s";
  // Every file of the result records the params and scenario it used.
  nlohmann::json provenance = provenance_to_json(
      {params_hash(in.params), scenario_hash(in.setup.scenario), bundled_scenario_of(in.setup.scenario)});
  if (in.setup.plant_model) provenance["plant_params_hash"] = in.setup.plant_model->hash;
  report.comments = {
      std::string("cablelash ") + kVersion + " evaluate, plant " + report.plant + ", scenario " +
          in.setup.scenario.name + ", actuator " + in.actuator + ", " + settings,
      "units: t [s], u_d [" + ou + "], v [" + iu + "], theta_m [" + iu + "] (the drive's position), u [" + ou +
          "], error [" + ou + "] (= u_d - u), motor_rate [" + iu + "/s], torque [N m]" +
          (in.setup.servo || in.setup.actuator_model ? " (0: not modelled)" : ""),
      provenance_comment(provenance)};

  nlohmann::json inverse = {{"kind", to_string(inv.kind)}};
  if (inv.kind == InverseKind::zhou) inverse["k_s_per_deg"] = inv.k;
  if (inv.kind == InverseKind::smooth) inverse.update({{"zeta", inv.zeta}, {"omega_rad_s", inv.omega}});
  if (in.setup.inverse_rate_pi) inverse["rate_from"] = to_string(in.setup.rate_from);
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
  if (in.setup.offset_observer) {  // only with --offset-observer: other runs keep their bytes
    const OffsetObserver& o = *in.setup.offset_observer;
    meta["offset_observer"] = {{"tau_s", o.tau_s}, {"update_interval_s", o.update_interval_s()},
                               {"final_estimate", r.offset_estimate.empty() ? 0.0 : r.offset_estimate.back()},
                               {"unit", ou}};
  }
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
  if (report.adaptive) {
    const AdaptiveOptions o = resolve_adaptive(a.adaptive, in.setup.backlash, adaptive_pi(in.setup));
    meta["adaptive"] = {{"mode", a.adaptive.mode},
                        {"initial_deg", {{"m", o.initial.m}, {"c_r", o.initial.c_r}, {"c_l", o.initial.c_l}}},
                        {"forgetting", o.forgetting},
                        {"update_rate_hz", o.update_rate_hz},
                        {"drift", a.adaptive.drift},
                        {"stats", to_json(report.adaptive->stats)}};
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
  const EvaluateFiles files = evaluate_files(a);
  if (!files.estimates.empty()) meta["estimates"] = files.estimates;
  report.metrics = std::move(meta);
  // The run holds the desired samples now; the setup's copy is not needed after it.
  in.setup.t = {};
  in.setup.u_d = {};
  return report;
}

void set_evaluate_outputs(OutputSet& out, const EvaluateRequest& r, const EvaluateReport& report) {
  // The series, its estimates and its metrics are one result: one commit.
  const EvaluateFiles f = evaluate_files(r);
  const EvaluationReport& run = report.run;
  const std::vector<std::string> names = evaluate_column_names();
  const std::vector<CsvColumn> columns = {{names[0], run.t},     {names[1], run.u_d},   {names[2], run.v},
                                          {names[3], run.motor}, {names[4], run.u},     {names[5], run.error},
                                          {names[6], run.motor_rate}, {names[7], run.torque}};
  if (!f.series.empty()) out.set(f.series, format_csv(columns, report.comments));
  if (!f.estimates.empty())
    out.set(f.estimates,
            format_estimates_csv(report.adaptive->estimates, {report.comments.front(), report.comments.back()},
                                 adaptive_pi(report.inputs.setup).value_or(PiParams{}).thresholds));
  if (!f.metrics.empty()) out.set(f.metrics, format_json(report.metrics, f.metrics));
}

}  // namespace cablelash
