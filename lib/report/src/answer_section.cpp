// The report's answer section: the inverse to use, on which plant, and what is not known (report_sections.hpp).
#include <algorithm>
#include <cmath>
#include <set>

#include "cablelash/core/format.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "json_at.hpp"
#include "report_sections.hpp"
#include "report_sources.hpp"
#if CABLELASH_REPORT_FIGURES
#include "cablelash/report/figures.hpp"
#endif

namespace cablelash::report::detail {

/// The model a run's model plant ran, from its metrics: "backlash", "pi", "pi:rate"; or
/// "" (no metrics, or another plant). A PI file's "backlash" plant is its own PI.
std::string plant_model_of(const nlohmann::json& meta) {
  if (str_at(meta, {"plant"}) != "backlash") return "";
  if (const nlohmann::json* pm = node_at(meta, {"plant_model"}); pm && pm->is_object())
    return str_at(*pm, {"model"}) == "pi" && str_at(*pm, {"params", "variant"}) == "rate" ? "pi:rate"
                                                                                         : str_at(*pm, {"model"});
  if (str_at(meta, {"model"}) == "pi") return str_at(meta, {"pi", "variant"}) == "rate" ? "pi:rate" : "pi";
  return "backlash";
}

/// The plant as the report names it: a PI's model plant by its model, not "backlash".
std::string plant_label(const std::string& plant, const nlohmann::json* meta) {
  if (!meta || plant != "backlash") return plant;
  const std::string model = plant_model_of(*meta);
  if (node_at(*meta, {"plant_model"})) return "params:" + str_at(*meta, {"plant_model", "file"}) + " (" + model + ")";
  return model == "backlash" || model.empty() ? plant : model + " (the params' own model)";
}

/// What a sweep's model plant ran, from its settings (as plant_model_of for a run):
/// "backlash", "pi", "pi:rate", a plant file's model; "" for another plant or many plants.
std::string params_model_of(const nlohmann::json& p) {
  return str_at(p, {"model"}) == "pi" && str_at(p, {"variant"}) == "rate" ? std::string("pi:rate")
                                                                         : str_at(p, {"model"}, "backlash");
}

std::string sweep_plant_model(const nlohmann::json& settings) {
  if (str_at(settings, {"plant"}) != "backlash" || settings.contains("plants")) return "";
  const auto model_of = params_model_of;
  if (const nlohmann::json* pm = node_at(settings, {"plant_model", "params"}); pm && pm->is_object()) return model_of(*pm);
  if (const nlohmann::json* pi = node_at(settings, {"pi"}); pi && pi->is_object()) return model_of(*pi);
  return "backlash";
}

/// A sweep's plant as the report names it (plant_label for a run): a PI's model plant by
/// its model, a plant file by its name, many plants by theirs; "" for the settings' plant.
std::string sweep_plant_label(const nlohmann::json& settings) {
  if (const nlohmann::json* ps = node_at(settings, {"plants"}); ps && ps->is_array()) {
    std::string list;
    for (const auto& p : *ps)
      list += (list.empty() ? "" : ", ") + ("params:" + str_at(p, {"file"})) + " " +
              (node_at(p, {"params"}) ? params_model_of(p["params"]) : std::string("–"));
    return std::to_string(ps->size()) + " model plants (" + list + ")";
  }
  const std::string model = sweep_plant_model(settings);
  if (node_at(settings, {"plant_model"})) return "params:" + str_at(settings, {"plant_model", "file"}) + " (" + model + ")";
  return model == "backlash" || model.empty() ? "" : model + " (the params' own model)";
}

/// The answer first: which inverse to use, how well it tracks, against what, within which
/// limits, on which plant; the parameters it rests on; what this report does not know.
struct Answer {
  std::string inverse, settings, plant, from;     // from: "sweep (confirmed on cable)", "run FILE"
  std::string plant_model;                        // what the model plant ran (plant_model_of), "" if unknown
  std::string plant_shown;                        // the plant as shown (plant_label), "" for `plant`
  std::optional<double> zeta, omega, max_error, rms_error, saturation, peak_torque;
  std::optional<double> none_max, exact_max;      // the baselines' max error on the same plant
  std::string limits;                             // the sweep's objective constraints
  std::string unit = "deg";                       // the errors' unit (the output's)
};

void answer_section(Markdown& md, const std::optional<ParamsInput>& params, const std::vector<EvaluationInput>& runs,
                    const nlohmann::json* summary, const nlohmann::json* sweep_settings) {
  Answer a;
  // A row's metric in its own unit (a summary row or a confirmed run: {"metrics": ...}).
  const auto row_metric = [](const nlohmann::json& row, const char* name) -> std::optional<double> {
    const nlohmann::json* m = node_at(row, {"metrics"});
    return m ? metric_at(*m, name) : std::nullopt;
  };
  const auto row_unit = [](const nlohmann::json& row) {
    const nlohmann::json* m = node_at(row, {"metrics"});
    return m ? error_unit_at(*m) : std::string("deg");
  };
  const EvaluationInput* best_run = nullptr;
  for (const auto& r : runs) {
    if (!r.metrics || r.label == "none") continue;
    const double e = metric_at(*r.metrics, "max_error").value_or(INFINITY);
    if (!best_run || e < metric_at(*best_run->metrics, "max_error").value_or(INFINITY)) best_run = &r;
  }
  if (summary && summary->contains("recommended") && (*summary)["recommended"].contains("run") &&
      (*summary)["recommended"]["run"].is_object()) {
    const nlohmann::json& rec = (*summary)["recommended"];
    const nlohmann::json& run = rec["run"];
    a.inverse = "smooth";
    a.zeta = num_at(run, {"zeta"});
    a.omega = num_at(run, {"omega_rad_s"});
    a.plant = str_at(rec, {"plant"});
    a.from = str_at(rec, {"from"}) == "confirmed" ? "the sweep's best, confirmed on the " + a.plant + " plant"
                                                  : "the sweep's best on the " + a.plant + " plant (not confirmed on another plant)";
    a.max_error = row_metric(run, "max_error");
    a.unit = row_unit(run);
    a.rms_error = row_metric(run, "rms_error");
    a.saturation = num_at(run, {"metrics", "saturation_fraction"});
    a.peak_torque = num_at(run, {"metrics", "peak_torque_Nm"});
    const nlohmann::json* base = node_at(*summary, {"confirmation", "baselines"});
    if (str_at(rec, {"from"}) != "confirmed") base = node_at(*summary, {"baselines"});
    if (base && base->is_array())
      for (const auto& b : *base) {
        if (str_at(b, {"inverse"}) == "none") a.none_max = row_metric(b, "max_error");
        if (str_at(b, {"inverse"}) == "exact") a.exact_max = row_metric(b, "max_error");
      }
  } else if (summary && summary->contains("best") && (*summary)["best"].is_object()) {
    const nlohmann::json& run = (*summary)["best"];
    a.inverse = "smooth";
    a.zeta = num_at(run, {"zeta"});
    a.omega = num_at(run, {"omega_rad_s"});
    a.plant = sweep_settings ? str_at(*sweep_settings, {"plant"}) : "";
    a.from = "the sweep's best on the " + a.plant + " plant (not confirmed on another plant)";
    a.max_error = row_metric(run, "max_error");
    a.unit = row_unit(run);
    a.rms_error = row_metric(run, "rms_error");
    a.saturation = num_at(run, {"metrics", "saturation_fraction"});
    a.peak_torque = num_at(run, {"metrics", "peak_torque_Nm"});
    if (const nlohmann::json* base = node_at(*summary, {"baselines"}); base && base->is_array())
      for (const auto& b : *base) {
        if (str_at(b, {"inverse"}) == "none") a.none_max = row_metric(b, "max_error");
        if (str_at(b, {"inverse"}) == "exact") a.exact_max = row_metric(b, "max_error");
      }
  } else if (best_run) {
    a.inverse = best_run->label;
    a.settings = best_run->settings;
    a.zeta = best_run->zeta;
    a.omega = best_run->omega;
    a.plant = best_run->meta ? str_at(*best_run->meta, {"plant"}) : "";
    if (best_run->meta) {
      a.plant_model = plant_model_of(*best_run->meta);
      a.plant_shown = plant_label(a.plant, &*best_run->meta);
    }
    a.from = "the best of the runs given (" + best_run->path + ")";
    a.max_error = metric_at(*best_run->metrics, "max_error");
    a.unit = error_unit_at(*best_run->metrics);
    a.rms_error = metric_at(*best_run->metrics, "rms_error");
    a.saturation = num_at(*best_run->metrics, {"saturation_fraction"});
    a.peak_torque = num_at(*best_run->metrics, {"peak_torque_Nm"});
  }
  // A sweep's answer on its own plant: the plant named from its settings (a PI's model plant
  // is not "backlash"); where the model leaves ζ and ω no choice (every point is the exact
  // inverse), the exact inverse, not the grid's first point as if it had been chosen.
  if (summary && a.inverse == "smooth" && sweep_settings && a.plant == str_at(*sweep_settings, {"plant"})) {
    a.plant_model = sweep_plant_model(*sweep_settings);
    a.plant_shown = sweep_plant_label(*sweep_settings);
    const bool many = sweep_settings->contains("plants");
    const std::string shown = (a.plant_shown.empty() ? a.plant : a.plant_shown) + (many ? "" : " plant");
    if (const std::string was = "on the " + a.plant + " plant"; !a.plant_shown.empty())
      if (const std::size_t at = a.from.find(was); at != std::string::npos) a.from.replace(at, was.size(), "on the " + shown);
    const nlohmann::json* exact = nullptr;
    if (const nlohmann::json* base = node_at(*summary, {"baselines"}); base && base->is_array())
      for (const auto& b : *base)
        if (str_at(b, {"inverse"}) == "exact" && row_metric(b, "max_error")) exact = &b;
    if (const nlohmann::json* g = node_at(*summary, {"grid_without_effect", "message"}); g && g->is_string() && exact) {
      a.inverse = "exact";
      a.zeta = a.omega = std::nullopt;
      a.from = "the sweep's exact baseline on the " + shown + ": " + g->get<std::string>();
      a.max_error = row_metric(*exact, "max_error");
      a.unit = row_unit(*exact);
      a.rms_error = row_metric(*exact, "rms_error");
      a.saturation = num_at(*exact, {"metrics", "saturation_fraction"});
      a.peak_torque = num_at(*exact, {"metrics", "peak_torque_Nm"});
    }
  }
  // The runs given, on the recommendation's plant, are the baselines where they exist.
  for (const auto& r : runs) {
    if (!r.metrics || !r.meta || str_at(*r.meta, {"plant"}) != a.plant) continue;
    if (r.label == "none") a.none_max = metric_at(*r.metrics, "max_error");
    if (r.label == "exact") a.exact_max = metric_at(*r.metrics, "max_error");
  }
  if (summary) {
    std::string lim;
    auto limit = [&](const char* key, const std::string& what, double scale, const std::string& unit) {
      if (auto v = num_at(*summary, {"objective", "constraints", key}))
        lim += (lim.empty() ? "" : ", ") + what + " ≤ " + num(*v * scale) + unit;
    };
    if (auto v = num_at(*summary, {"objective", "constraints", "max_saturation_fraction"}); v && *v == 0.0)
      lim = "no sample at the torque limit";
    else
      limit("max_saturation_fraction", "samples at the torque limit", 100.0, " %");
    limit("max_rate_deg_s", "motor rate", 1.0, " deg/s");
    limit("max_torque_Nm", "motor torque", 1.0, " N m");
    a.limits = lim;
  }
  if (a.inverse.empty() && !params) return;
  md.h2("The answer");
  std::vector<std::vector<std::string>> rows;
  if (!a.inverse.empty()) {
    std::string inv = md_text(a.inverse);
    if (a.zeta && a.omega) inv += ", ζ " + num(*a.zeta) + ", ω " + num(*a.omega) + " rad/s";
    else if (!a.settings.empty()) inv += " (" + md_text(a.settings) + ")";
    rows.push_back({"recommended inverse", "**" + inv + "**"});
    std::string chosen = md_text(a.from);
    if (summary)
      if (const nlohmann::json* edge = node_at(*summary, {"best_on_edge", "message"}); edge && edge->is_string())
        chosen += "; **the sweep's best lies on an edge of its grid**: " + md_text(edge->get<std::string>());
    rows.push_back({"chosen as", chosen});
    rows.push_back({"max error", a.max_error ? num(*a.max_error) + " " + md_text(a.unit) : "–"});
    rows.push_back({"RMS error", a.rms_error ? num(*a.rms_error) + " " + md_text(a.unit) : "–"});
    auto ratio = [&](const std::optional<double>& base) -> std::string {
      if (!base || !a.max_error || !(*a.max_error > 0)) return "– (no such run on the " + md_text(a.plant_shown.empty() ? a.plant : a.plant_shown) + " plant)";
      return num(*base / *a.max_error) + "× smaller than its max error " + num(*base) + " " + md_text(a.unit);
    };
    rows.push_back({"against no compensation (none)", ratio(a.none_max)});
    // The exact inverse recommended is no improvement over itself ("1× smaller").
    rows.push_back({"against the exact inverse",
                    a.inverse == "exact" ? "– (the recommended inverse is the exact inverse)" : ratio(a.exact_max)});
    rows.push_back({"actuator limits respected",
                    (a.limits.empty() ? std::string("none imposed") : md_text(a.limits)) +
                        (a.saturation ? "; at the torque limit " + num(100.0 * *a.saturation) + " % of the samples" : "") +
                        (a.peak_torque ? ", peak torque " + num(*a.peak_torque) + " N m" : "")});
    rows.push_back({"plant", a.plant.empty() ? "–" : md_text(a.plant_shown.empty() ? a.plant : a.plant_shown)});
  }
  if (params && params->pi()) {
    rows.push_back({"identified model", std::string(params->model.rate_pi() ? "rate-dependent " : "") +
                                            "Prandtl–Ishlinskii, " + std::to_string(params->pi_params()->thresholds.size()) +
                                            " operators (" + code(params->path) + ")"});
  } else if (params) {
    const ParamsFile& p = params->params;
    auto se = [&](const char* k) {
      const auto v = num_at(params->doc, {"standard_errors", k});
      return v ? " ± " + num(*v) : std::string(" (no standard error)");
    };
    rows.push_back({"identified backlash",
                    "m " + num(p.params.m) + se("m") + " " + md_text(p.output_unit + "/" + p.input_unit) + ", c_r " +
                        num(p.params.c_r) + se("c_r") + " " + md_text(p.input_unit) + ", c_l " + num(p.params.c_l) +
                        se("c_l") + " " + md_text(p.input_unit) + " (" + code(params->path) + ")"});
  }
  md.table({"", ""}, rows);
  // What the numbers above do not rest on.
  std::vector<std::string> unknown;
  // The actuators the runs had, from their metrics: an identified one, an ideal servo
  // (--servo), or the scenario's motor model.
  bool identified_actuator = false, servo = false, scenario_motor = runs.empty();
  for (const auto& r : runs) {
    const bool identified = r.meta && r.meta->contains("actuator_model");
    const bool servoed = r.meta && r.meta->contains("servo");
    identified_actuator = identified_actuator || identified;
    servo = servo || (servoed && !identified);
    scenario_motor = scenario_motor || (!identified && !servoed);
  }
  if (sweep_settings && sweep_settings->contains("actuator_model")) identified_actuator = true;
  if (sweep_settings && sweep_settings->contains("servo") && !sweep_settings->contains("actuator_model")) {
    servo = true;  // the sweep's runs had a servo: not the scenario's motor
    if (runs.empty()) scenario_motor = false;
  }
  if (!identified_actuator && scenario_motor)
    unknown.push_back("The actuator is the scenario's motor model, not identified from your drive "
                      "(identify-actuator, then --actuator).");
  if (servo)
    unknown.push_back("The actuator is an ideal servo (--servo), not identified from your drive "
                      "(identify-actuator, then --actuator).");
  if (!a.inverse.empty() && a.plant == "backlash") {
    const std::string model = a.plant_model.empty() ? "backlash" : a.plant_model;
    if (a.plant_model.empty() && !a.plant_shown.empty())  // a sweep over many model plants
      unknown.push_back("The errors are on the " + md_text(a.plant_shown) +
                        " behind the actuator, not on the device: every error is a model's own.");
    else if (model == "backlash")
      unknown.push_back("The errors are on the backlash plant (the identified B behind the actuator), not on the cable "
                        "plant's physics (sweep --confirm K --confirm-plant cable, or evaluate --plant cable).");
    else
      unknown.push_back("The errors are on the model plant (the identified " + model +
                        " behind the actuator), not on the device: every error is the model's own.");
  }
  if (!a.inverse.empty())
    unknown.push_back("Every error is simulated; no closed-loop run on the real device is among the inputs.");
  if (params && !params->doc.contains("standard_errors"))
    unknown.push_back("The parameter file has no standard errors.");
  if (params && params->doc.contains("window"))
    unknown.push_back("The parameters are one window's of a log whose parameters may change along it (see the "
                      "window table).");
  if (!a.inverse.empty() && !a.none_max)
    unknown.push_back("No uncompensated (none) run on the same plant: the improvement over no compensation is not known.");
  if (!unknown.empty()) {
    std::string list = "**What this report does not know:**\n\n";
    for (const auto& u : unknown) list += "- " + u + "\n";
    md.para(list);
  }
}

}  // namespace cablelash::report::detail
