// A sweep's settings: their checks, their JSON (the table's and summary's "settings") and hash.
#include "cablelash/eval/sweep.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/core/version.hpp"
#include "cablelash/plant/scenario.hpp"
#include "sweep_parts.hpp"

namespace cablelash {

using namespace sweep_detail;

void AdaptiveSweep::validate() const {
  options.validate();
  drift.validate();
  if (forgetting.empty()) throw UsageError("forgetting: the lambda axis needs at least one value");
  if (forgetting.size() > 100000) throw UsageError("forgetting: at most 100000 values, got " + std::to_string(forgetting.size()));
  std::set<double> seen;
  for (double x : forgetting) {
    if (!(std::isfinite(x) && x > 0.0 && x <= 1.0))
      throw UsageError("forgetting: a forgetting factor must be in (0, 1], got " + message_number(x));
    if (!seen.insert(x).second) throw UsageError("forgetting: " + message_number(x) + " is given twice");
  }
}

void SweepSettings::validate() const {
  setup.validate();
  zeta.validate("zeta", spacing);
  omega.validate("omega", spacing);
  for (double k : zhou_k)
    if (!(std::isfinite(k) && k > 0.0)) throw UsageError("zhou k: must be a finite number > 0, got " + message_number(k));
  if (adaptive) {
    adaptive->validate();
    // What the adaptive loop runs: evaluate's rule (require_adaptive_loop), once, before the grid.
    require_adaptive_loop(setup, adaptive->options, adaptive->drift);
  }
  if (!plants.empty()) {
    if (adaptive) throw UsageError("plants: a sweep over many plants runs the fixed inverse; not with --adaptive rls");
    if (setup.plant_model) throw UsageError("plants: give the plant models as the list, not setup.plant_model too");
    for (const PlantModel& p : plants) {
      EvaluationSetup on = setup;
      on.plant_model = p;
      on.validate();
    }
  }
}

nlohmann::json settings_json(const SweepSettings& s) {
  const EvaluationSetup& e = s.setup;
  // The desired samples enter through a hash of their bytes: a file's path may differ
  // between machines, its numbers may not.
  std::uint64_t h = 14695981039346656037ull;  // the FNV-1a 64 offset basis
  auto mix = [&h](const std::vector<double>& v) {
    for (double x : v) {
      unsigned char bytes[sizeof(double)];
      std::memcpy(bytes, &x, sizeof x);
      for (unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
    }
  };
  mix(e.t);
  mix(e.u_d);
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  nlohmann::json doc = {
      {"tool", "cablelash sweep"},
      {"version", kVersion},
      {"plant", to_string(e.plant)},
      {"scenario", scenario_to_json(e.scenario)},
      {"desired", {{"source", s.desired_source}, {"samples", e.t.size()}, {"t_first_s", e.t.front()},
                   {"t_last_s", e.t.back()}, {"samples_hash", hex}}},
      {"settle_s", e.settle_s},
      {"grid", {{"zeta", {{"lo", s.zeta.lo}, {"hi", s.zeta.hi}, {"n", s.zeta.n}}},
                {"omega_rad_s", {{"lo", s.omega.lo}, {"hi", s.omega.hi}, {"n", s.omega.n}}},
                {"spacing", to_string(s.spacing)}}},
      {"baselines", {{"none", s.baseline_none}, {"exact", s.baseline_exact}, {"zhou_k_s_per_deg", s.zhou_k}}}};
  // The inverse's model in its units; a sweep in degrees of a backlash keeps its settings
  // (and hash) as before models and units were recorded.
  const bool degrees = e.input_unit == "deg" && e.output_unit == "deg";
  if (!degrees) {
    doc["units"] = {{"input", e.input_unit}, {"output", e.output_unit}};
    doc["baselines"].erase("zhou_k_s_per_deg");
    doc["baselines"]["zhou_k_s_per_output_unit"] = s.zhou_k;
  }
  if (inverse_is_pi(e)) {
    doc["model"] = "pi";
    doc["pi"] = to_json(inverse_model_params(e));
    if (e.inverse_rate_pi) doc["rate_from"] = to_string(e.rate_from);  // the exact and smooth runs' inverse
  } else {
    doc[degrees ? "backlash_deg" : "backlash"] = {{"m", e.backlash.m}, {"c_r", e.backlash.c_r}, {"c_l", e.backlash.c_l}};
  }
  auto plant_json = [](const PlantModel& p) {
    return nlohmann::json{{"file", std::filesystem::path(p.file).filename().string()},
                          {"params_hash", p.hash},
                          {"params", to_json(p.params)}};
  };
  if (e.plant_model) doc["plant_model"] = plant_json(*e.plant_model);
  if (!s.plants.empty()) {
    doc["plants"] = nlohmann::json::array();
    for (const PlantModel& p : s.plants) doc["plants"].push_back(plant_json(p));
  }
  if (e.plant == PlantKind::backlash) {
    // The scenario motor's load and its integrator, where the runs use them: a position
    // servo (--servo) or an identified actuator (--actuator) drives the plant instead, so
    // a sweep of either does not change (nor its hash) with --load or --integrator.
    if (!e.servo && !e.actuator_model)
      doc["backlash_plant"] = {{"load_inertia_kg_m2", e.load.inertia},
                               {"coulomb_torque_Nm", e.load.coulomb_torque},
                               {"integrator", e.integrator.exponential ? "exponential" : "rk4"},
                               {"switch_steps", e.integrator.switch_steps}};
  if (e.actuator_model) {
    const ActuatorModel& m = *e.actuator_model;
    doc["actuator_model"] = {{"model", kActuatorModelName}, {"kp", m.kp},           {"ki", m.ki},
                             {"kd", m.kd},                  {"accel_limit", m.accel_limit},
                             {"viscous", m.viscous},        {"coulomb", m.coulomb},
                             {"load_width", m.load_width},  {"dead_time", m.dead_time}};
  }
  // Only a servo run has it: other sweeps keep their settings (and hash).
  if (e.servo) doc["servo"] = e.servo->describe();
  }
  // Only an observer's sweep has it: others keep their settings (and hash); shards with
  // different observers differ in their hash and do not merge.
  if (e.offset_observer) doc["offset_observer"] = {{"tau_s", e.offset_observer->tau_s}};
  if (s.adaptive) {
    // Only what an adaptive sweep has: a sweep without it keeps its settings (and hash).
    const AdaptiveOptions& o = s.adaptive->options;
    const BacklashDrift& d = s.adaptive->drift;
    doc["grid"]["lambda"] = s.adaptive->forgetting;
    doc["adaptive"] = {
        {"mode", "rls"},
        {"initial_deg", {{"m", o.initial.m}, {"c_r", o.initial.c_r}, {"c_l", o.initial.c_l}}},
        {"initial_covariance", o.initial_covariance},
        {"update_rate_hz", o.update_rate_hz},
        {"window_s", o.window_s},
        {"threshold_deg_s", o.threshold},
        {"relative_threshold", o.relative_threshold},
        {"guard", {{"min_updates", o.min_updates}, {"max_offset_rate_deg_s", o.max_offset_rate_deg_s},
                   {"max_slope_rate_per_s", o.max_slope_rate_per_s}, {"max_condition", o.max_condition}}},
        {"drift", d.kind == BacklashDrift::Kind::none
                      ? nlohmann::json("none")
                      : nlohmann::json{{"kind", "relaxation"}, {"alpha", d.alpha}, {"tau_s", d.tau_s},
                                       {"reference_s", d.reference_s}, {"step_s", d.step_s}}},
        {"baselines", "fixed inverse of backlash_deg, RLS off"}};
    if (const std::optional<PiParams> pi = adaptive_pi(e)) {
      // RLS over the PI's (or the rate PI's) weights, gain and offset: its initial estimate is a PI (the
      // params' own unless --initial-params); a backlash sweep keeps its settings and hash.
      doc["adaptive"].erase("initial_deg");
      doc["adaptive"]["initial_pi"] = to_json(ModelParams{o.initial_pi.value_or(*pi)});
      doc["adaptive"]["baselines"] = "fixed inverse of pi, RLS off";
    }
  }
  return doc;
}

std::string settings_hash(const nlohmann::json& settings) { return content_hash(settings.dump()); }

namespace sweep_detail {

/// Settings written before a servo's or an identified actuator's sweep left out the
/// scenario motor's load and integrator, which its runs never used: the same sweep.
bool same_sweep_but_unused_load(const nlohmann::json& before, const nlohmann::json& now) {
  if (now.contains("backlash_plant") || !before.contains("backlash_plant")) return false;
  if (!now.contains("servo") && !now.contains("actuator_model")) return false;
  nlohmann::json b = before;
  b.erase("backlash_plant");
  return b == now;
}

}  // namespace sweep_detail

}  // namespace cablelash
