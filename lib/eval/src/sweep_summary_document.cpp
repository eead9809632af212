// The sweep summary's document: the objective, rows as JSON, the best point on an edge, summarize_sweep (sweep.hpp).
#include "cablelash/eval/sweep.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/pi_model.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/plant/simulate.hpp"
#include "sweep_summary_parts.hpp"

namespace cablelash {

// ---------------------------------------------------------------- summary

bool SweepObjective::feasible(const EvaluationMetrics& m) const noexcept {
  if (max_saturation_fraction && m.saturation_fraction > *max_saturation_fraction) return false;
  if (max_rate_deg_s && m.peak_rate_deg_s > *max_rate_deg_s) return false;
  if (max_torque_Nm && m.peak_torque_Nm > *max_torque_Nm) return false;
  return true;
}

void SweepObjective::validate() const {
  auto check = [](const char* name, const std::optional<double>& x) {
    if (x && !(std::isfinite(*x) && *x >= 0.0))
      throw FieldError(number_problem(name, *x, "must be a finite number >= 0"));
  };
  check("max_saturation_fraction", max_saturation_fraction);
  check("max_rate_deg_s", max_rate_deg_s);
  check("max_torque_Nm", max_torque_Nm);
}

nlohmann::json to_json(const EvaluationMetrics& m) {
  nlohmann::json j = {{"max_error_deg", m.max_error_deg},     {"rms_error_deg", m.rms_error_deg},
                      {"max_tracking_deg", m.max_tracking_deg}, {"peak_rate_deg_s", m.peak_rate_deg_s},
                      {"peak_torque_Nm", m.peak_torque_Nm},   {"saturation_fraction", m.saturation_fraction},
                      {"window_samples", m.window_samples}};
  if (m.solver) j["solver"] = to_json(*m.solver);
  return j;
}

nlohmann::json to_json(const ModelParams& params) {
  if (const auto* b = std::get_if<BacklashParams>(&params))
    return {{"model", "backlash"}, {"m", b->m}, {"c_r", b->c_r}, {"c_l", b->c_l}};
  if (const auto* r = std::get_if<RatePiParams>(&params)) {
    nlohmann::json j = to_json(ModelParams{r->pi});
    j.update({{"variant", "rate"}, {"rate_gain", r->rate_gain}, {"rate_scale", r->rate_scale},
              {"rate_window_s", r->rate_window_s}});
    return j;
  }
  const PiParams& p = std::get<PiParams>(params);
  return {{"model", "pi"}, {"thresholds", p.thresholds}, {"weights", p.weights}, {"linear_gain", p.linear_gain},
          {"offset", p.offset}};
}

nlohmann::json to_json(const SweepRow& row) {
  const SweepPoint& p = row.point;
  nlohmann::json j = {{"run", p.run}, {"inverse", to_string(p.kind)}, {"status", row.status}};
  if (p.kind == InverseKind::zhou) j["zhou_k_s_per_deg"] = p.k;
  if (p.kind == InverseKind::smooth) {
    j["zeta"] = p.zeta;
    j["omega_rad_s"] = p.omega;
    j["zeta_index"] = p.zeta_index;
    j["omega_index"] = p.omega_index;
  }
  if (p.forgetting_index >= 0) {
    j["lambda"] = p.forgetting;
    j["lambda_index"] = p.forgetting_index;
  }
  if (p.plant_index >= 0) j["plant"] = p.plant_index;
  if (row.ok()) j["metrics"] = to_json(row.metrics);
  if (row.adaptive) {
    const AdaptiveStats& a = *row.adaptive;
    j["adaptive"] = {{"rls_updates", a.rls_updates}, {"offered", a.offered}, {"accepted", a.accepted},
                     {"held", {{"warmup", a.held_warmup}, {"covariance", a.held_covariance},
                               {"invalid", a.held_invalid}, {"change", a.held_change}}},
                     {"covariance_resets", a.covariance_resets},
                     {"final_estimate_deg", {{"m", a.final_estimate.m}, {"c_r", a.final_estimate.c_r},
                                             {"c_l", a.final_estimate.c_l}}}};
    if (a.final_pi) {
      // The inverse is the PI: m, c_r, c_l were never estimated (as evaluate's stats say it).
      j["adaptive"].erase("final_estimate_deg");
      j["adaptive"]["final_pi"] = {{"thresholds", a.final_pi->thresholds}, {"weights", a.final_pi->weights},
                                   {"linear_gain", a.final_pi->linear_gain}, {"offset", a.final_pi->offset}};
    }
  }
  else j["message"] = row.message;
  return j;
}

nlohmann::json best_on_edge(const nlohmann::json& grid, const SweepPoint& best) {
  // An axis of one value is the user's choice, not an edge; otherwise the first or last
  // value of an axis means the optimum may lie beyond it.
  nlohmann::json edges = nlohmann::json::array();
  std::string where, widen;
  auto check = [&](const char* key, const char* flag, const char* symbol, const char* unit, long index, double value) {
    const nlohmann::json& a = grid.at(key);
    const long n = a.at("n").get<long>();
    if (n < 2 || (index != 0 && index != n - 1)) return;
    const bool low = index == 0;
    const std::string range = message_number(a.at("lo").get<double>()) + ":" + message_number(a.at("hi").get<double>()) +
                              ":" + std::to_string(n);
    edges.push_back({{"axis", key}, {"side", low ? "low" : "high"}, {"value", value}, {"flag", flag}, {"grid", range}});
    where += std::string(where.empty() ? "" : " and ") + (low ? "lower " : "upper ") + symbol + " edge";
    widen += std::string(widen.empty() ? "" : "; ") + "widen " + flag + " (now " + range + ") " +
             (low ? "below " : "above ") + message_number(value) + unit;
  };
  check("zeta", "--zeta", "ζ", "", best.zeta_index, best.zeta);
  check("omega_rad_s", "--omega", "ω", " rad/s", best.omega_index, best.omega);
  if (edges.empty()) return nullptr;
  return {{"edges", edges},
          {"message", "the best grid point (ζ " + message_number(best.zeta) + ", ω " + message_number(best.omega) +
                          " rad/s) lies on the grid's " + where + ": the optimum may lie beyond it; " + widen}};
}

void label_metric_units(nlohmann::json& m, const std::string& iu, const std::string& ou) {
  if (iu == "deg" && ou == "deg") return;
  const auto rename = [&](const char* from, const char* to, bool lies) {
    if (!lies || !m.contains(from)) return;
    m[to] = m[from];
    m.erase(from);
  };
  rename("max_error_deg", "max_error", ou != "deg");
  rename("rms_error_deg", "rms_error", ou != "deg");
  rename("max_tracking_deg", "max_tracking", iu != "deg");
  rename("peak_rate_deg_s", "peak_rate", iu != "deg");
  m["units"] = {{"error", ou}, {"tracking", iu}, {"rate", iu + "/s"}};
}

nlohmann::json summary_row_json(const SweepRow& r, const TableLayout& layout) {
  nlohmann::json j = to_json(r);
  if (j.contains("metrics")) label_metric_units(j["metrics"], layout.input_unit, layout.output_unit);
  if (layout.output_unit != "deg" && j.contains("zhou_k_s_per_deg")) {
    j["zhou_k_s_per_output_unit"] = j["zhou_k_s_per_deg"];
    j.erase("zhou_k_s_per_deg");
  }
  return j;
}

std::string summary_metric(const SweepObjective& objective, const TableLayout& layout) {
  return std::string(objective.rms ? "rms_error" : "max_error") + (layout.output_unit == "deg" ? "_deg" : "");
}

nlohmann::json grid_without_effect_of(const nlohmann::json& settings) {
  if (!settings.contains("pi") || settings.contains("adaptive")) return nullptr;
  double play = 1.0;
  try {
    const nlohmann::json& pi = settings.at("pi");
    const PiModel model(PiParams{pi.at("thresholds").get<std::vector<double>>(), pi.at("weights").get<std::vector<double>>(),
                                 pi.at("linear_gain").get<double>(), pi.at("offset").get<double>()});
    play = model.inverse_operator().play;  // the first play of the inverse: 0 where it has a linear term
  } catch (const std::exception&) {
    return nullptr;  // settings that are not a PI are the table reader's to refuse
  }
  if (play != 0.0) return nullptr;
  const bool rate = settings.at("pi").value("variant", "") == "rate";
  return {{"cause", "model"},
          {"message", std::string("ζ and ω change nothing for this model: its ") + (rate ? "rate-dependent " : "") +
                          "PI has a linear term (a linear gain g > 0 or a play of threshold 0 with weight > 0), so "
                          "its exact inverse has no jumps and the smooth inverse is the exact one at every grid point; "
                          "the sweep cannot choose ζ or ω, only compare the exact inverse (its baseline row) with none"}};
}

nlohmann::json summary_frame(const nlohmann::json& settings, const SweepObjective& objective) {
  const TableLayout layout = TableLayout::of(settings);
  const std::string& iu = layout.input_unit;
  const bool many = layout.plants;
  auto limit = [](const std::optional<double>& x) { return x ? nlohmann::json(*x) : nlohmann::json(nullptr); };
  nlohmann::json objective_json = {{"metric", summary_metric(objective, layout)},
                                   {"constraints", {{"max_saturation_fraction", limit(objective.max_saturation_fraction)},
                                                    {"max_rate_deg_s", limit(objective.max_rate_deg_s)},
                                                    {"max_torque_Nm", limit(objective.max_torque_Nm)}}}};
  if (many) objective_json["over_plants"] = objective.mean_over_plants ? "mean" : "worst";
  if (iu != "deg") {
    // The drive's rate limit is in the input's unit per second (mm/s for a tendon).
    nlohmann::json& c = objective_json["constraints"];
    c["max_rate"] = c["max_rate_deg_s"];
    c.erase("max_rate_deg_s");
    c["units"] = {{"max_rate", iu + "/s"}};
  }
  nlohmann::json doc = {
      {"schema_version", 1},
      {"settings_hash", settings_hash(settings)},
      {"settings", settings},
      {"provenance", provenance_to_json(sweep_provenance(settings))},
      {"objective", objective_json},
      {"best", nullptr},
      {"baselines", nlohmann::json::array()}};
  if (many) {
    doc["provenance"]["plant_params_hashes"] = nlohmann::json::array();
    for (const nlohmann::json& p : settings.at("plants")) doc["provenance"]["plant_params_hashes"].push_back(p.at("params_hash"));
  }
  if (nlohmann::json g = grid_without_effect_of(settings); !g.is_null()) doc["grid_without_effect"] = std::move(g);
  // The grid's values, for heatmaps (row zeta_index, column omega_index of the table).
  try {
    const nlohmann::json& g = settings.at("grid");
    const Spacing spacing = parse_spacing(g.at("spacing").get<std::string>());
    auto axis = [&](const char* key) {
      const nlohmann::json& a = g.at(key);
      return GridAxis{a.at("lo").get<double>(), a.at("hi").get<double>(), a.at("n").get<std::size_t>()}.values(spacing);
    };
    doc["grid"] = {{"zeta", axis("zeta")}, {"omega_rad_s", axis("omega_rad_s")}, {"spacing", to_string(spacing)}};
    if (g.contains("lambda")) doc["grid"]["lambda"] = g.at("lambda").get<std::vector<double>>();
  } catch (const std::exception& e) {
    throw DataError(std::string("sweep settings: grid: ") + e.what());
  }
  return doc;
}

nlohmann::json summarize_sweep(const nlohmann::json& settings, const std::vector<SweepRow>& rows,
                               const SweepObjective& objective) {
  objective.validate();
  const TableLayout layout = TableLayout::of(settings);
  const std::string& iu = layout.input_unit;
  const std::string& ou = layout.output_unit;
  const std::string metric = summary_metric(objective, layout);
  auto row_json = [&](const SweepRow& r) { return summary_row_json(r, layout); };
  // A candidate is a run, or with many plants a point over all of them (feasible on
  // each, its value the worst plant's or the mean).
  const bool many = layout.plants;
  const nlohmann::json plants = many ? settings.at("plants") : nlohmann::json::array();
  const std::size_t n_plants = many ? plants.size() : 1;
  std::vector<std::vector<const SweepRow*>> groups;
  std::map<std::tuple<int, double, long, long, long>, std::size_t> group_of;
  std::size_t ok = 0;
  std::map<std::string, std::size_t> failures;
  for (const SweepRow& r : rows) {
    if (r.ok()) ++ok;
    else ++failures[r.status];
    if (!many) {
      groups.push_back({&r});
      continue;
    }
    const SweepPoint& p = r.point;
    const auto key = std::make_tuple(static_cast<int>(p.kind), p.k, p.zeta_index, p.omega_index, p.forgetting_index);
    const auto [it, fresh] = group_of.emplace(key, groups.size());
    if (fresh) groups.emplace_back(n_plants, nullptr);
    if (p.plant_index < 0 || static_cast<std::size_t>(p.plant_index) >= n_plants)
      throw DataError("sweep rows: run " + std::to_string(p.run) + " has no plant of the settings' plants");
    groups[it->second][static_cast<std::size_t>(p.plant_index)] = &r;
  }
  struct Outcome {
    bool complete = true;  // every plant's run is there and ok
    bool feasible = true;
    double value = 0.0;
    const SweepRow* decisive = nullptr;  // the worst plant's run (the run itself with one plant)
  };
  auto outcome = [&](const std::vector<const SweepRow*>& g) {
    Outcome o;
    double sum = 0.0, worst = 0.0;
    for (const SweepRow* r : g) {
      if (r == nullptr || !r->ok()) {
        o.complete = o.feasible = false;
        continue;
      }
      if (!objective.feasible(r->metrics)) o.feasible = false;
      const double v = objective.value(r->metrics);
      sum += v;
      if (o.decisive == nullptr || v > worst) {
        worst = v;
        o.decisive = r;
      }
    }
    o.feasible = o.feasible && o.complete;
    o.value = objective.mean_over_plants ? sum / static_cast<double>(g.size()) : worst;
    return o;
  };
  auto over_plants = [&](const std::vector<const SweepRow*>& g, const Outcome& o) {
    nlohmann::json each = nlohmann::json::array();
    for (std::size_t i = 0; i < g.size(); ++i) {
      // The model as every command names it: a rate PI is "pi:rate", not "pi".
      const nlohmann::json& params = plants.at(i).at("params");
      const bool rate = params.value("variant", "") == "rate";
      nlohmann::json e = {{"plant", i}, {"file", plants.at(i).at("file")},
                          {"model", rate ? nlohmann::json("pi:rate") : params.at("model")}};
      if (g[i] == nullptr) {
        e["status"] = "missing";
      } else {
        e["status"] = g[i]->status;
        if (g[i]->ok()) {
          e["metrics"] = to_json(g[i]->metrics);
          label_metric_units(e["metrics"], iu, ou);
        } else {
          e["message"] = g[i]->message;
        }
      }
      each.push_back(std::move(e));
    }
    return nlohmann::json{{"objective", objective.mean_over_plants ? "mean" : "worst"},
                          {"metric", metric},
                          {"value", o.complete ? nlohmann::json(o.value) : nlohmann::json(nullptr)},
                          {"plants", each}};
  };
  const std::vector<const SweepRow*>* best = nullptr;
  Outcome best_outcome;
  std::size_t feasible = 0;
  for (const auto& g : groups) {
    const SweepRow* any = g.front() != nullptr ? g.front() : g.back();
    if (any == nullptr || any->point.kind != InverseKind::smooth) continue;
    const Outcome o = outcome(g);
    if (!o.feasible) continue;
    ++feasible;
    if (best == nullptr || o.value < best_outcome.value) {
      best = &g;
      best_outcome = o;
    }
  }
  nlohmann::json doc = summary_frame(settings, objective);
  doc["counts"] = {{"runs", rows.size()}, {"ok", ok}, {"failed", rows.size() - ok}, {"failures", failures},
                   {"feasible_grid_points", feasible}};
  if (best != nullptr) {
    doc["best"] = row_json(*best_outcome.decisive);
    if (many) doc["best"]["over_plants"] = over_plants(*best, best_outcome);
  }
  // A grid without effect has no edge to widen (every point is the exact inverse).
  doc["best_on_edge"] = best != nullptr && !doc.contains("grid_without_effect")
                            ? best_on_edge(settings.at("grid"), best_outcome.decisive->point)
                            : nlohmann::json(nullptr);
  if (settings.contains("adaptive")) {
    // The best of each λ's ζ × ω grid: how much the forgetting factor matters.
    std::map<long, const SweepRow*> per_lambda;
    for (const SweepRow& r : rows) {
      if (!r.ok() || r.point.forgetting_index < 0 || !objective.feasible(r.metrics)) continue;
      const SweepRow*& b = per_lambda[r.point.forgetting_index];
      if (b == nullptr || objective.value(r.metrics) < objective.value(b->metrics)) b = &r;
    }
    doc["best_per_lambda"] = nlohmann::json::array();
    for (const auto& [index, row] : per_lambda) doc["best_per_lambda"].push_back(row_json(*row));
  }
  for (const auto& g : groups) {
    const Outcome o = outcome(g);
    const SweepRow* shown = o.decisive;
    for (const SweepRow* r : g) shown = shown != nullptr ? shown : r;
    if (shown == nullptr || shown->point.kind == InverseKind::smooth) continue;
    nlohmann::json b = row_json(*shown);
    if (o.complete) {
      b["feasible"] = o.feasible;
      const double best_value = best != nullptr ? best_outcome.value : 0.0;
      // How many times the best grid point's error fits into the baseline's.
      b["ratio_to_best"] = best != nullptr && best_value > 0.0 ? nlohmann::json(o.value / best_value)
                                                               : nlohmann::json(nullptr);
    }
    if (many) b["over_plants"] = over_plants(g, o);
    doc["baselines"].push_back(std::move(b));
  }
  return doc;
}

}  // namespace cablelash
