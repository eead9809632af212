// The report's section on evaluate's runs (report_sections.hpp).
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

std::string paper_max_error(const EvaluationInput& run) {
  // The paper's Laprotek experiment, Section III.A (Fig. 5): about 2°, 1° and 0.2°
  // (smooth at ζ 1, ω 50 rad/s), only for a run on the bundled scenario as bundled.
  if (!run.meta || provenance_from_json(*run.meta).bundled_scenario != "laprotek") return "";
  // The paper's experiment is the backlash behind the scenario's motor, in degrees: not a
  // PI's model plant, an ideal servo (--servo) or an identified actuator (issue 28).
  const nlohmann::json& m = *run.meta;
  const std::string model = plant_model_of(m);
  if ((!model.empty() && model != "backlash") || m.contains("servo") || m.contains("actuator_model") ||
      str_at(m, {"units", "output"}, "deg") != "deg")
    return "";
  if (run.label == "none") return "≈ 2";
  if (run.label == "exact") return "≈ 1";
  if (is_papers_smooth(run)) return "≈ 0.2";
  return "";
}

struct RunRow {
  const EvaluationInput* run;
  double max_error, rms_error, max_tracking;
  std::optional<double> peak_torque, saturation;
};

void evaluation_section(Markdown& md, Figures& figs, const std::vector<EvaluationInput>& runs, double settle_s,
                        const std::optional<EstimatesInput>& estimates, bool mixed, std::optional<double> from_s) {
  md.h2("Inverses compared");
  std::vector<RunRow> rows;
  bool computed = false;
  for (const auto& r : runs) {
    RunRow row{&r, 0, 0, 0, std::nullopt, std::nullopt};
    if (r.metrics) {
      // A metric's key names its unit: "_deg" only in degrees ("max_tracking" in mm).
      auto metric = [&](const char* deg, const char* other) {
        return num_at(*r.metrics, {deg}).value_or(num_at(*r.metrics, {other}).value_or(NAN));
      };
      row.max_error = metric("max_error_deg", "max_error");
      row.rms_error = metric("rms_error_deg", "rms_error");
      row.max_tracking = metric("max_tracking_deg", "max_tracking");
      row.peak_torque = num_at(*r.metrics, {"peak_torque_Nm"});
      row.saturation = num_at(*r.metrics, {"saturation_fraction"});
    } else {
      const RunMetrics m = metrics_of(r, settle_s);
      row.max_error = m.max_error;
      row.rms_error = m.rms_error;
      row.max_tracking = m.max_tracking;
      computed = true;
    }
    rows.push_back(row);
  }
  // The paper's numbers only beside runs on its bundled Laprotek scenario, unmodified.
  bool papers = false;
  for (const auto& row : rows) papers = papers || !paper_max_error(*row.run).empty();
  // The columns' units: the runs' own (evaluate's metrics record them); a run in other
  // units than the first one's carries its unit in its cells.
  auto unit_of = [](const EvaluationInput& r, const char* key) {
    const std::string u = r.meta ? str_at(*r.meta, {"units", key}) : "";
    return u.empty() ? std::string("deg") : u;
  };
  const std::string out_unit = rows.empty() ? "deg" : unit_of(*rows.front().run, "output");
  const std::string in_unit = rows.empty() ? "deg" : unit_of(*rows.front().run, "input");
  std::vector<std::vector<std::string>> table;
  for (const auto& row : rows) {
    const std::string ou = unit_of(*row.run, "output"), iu = unit_of(*row.run, "input");
    const std::string out_suffix = ou == out_unit ? "" : " " + md_text(ou), in_suffix = iu == in_unit ? "" : " " + md_text(iu);
    std::vector<std::string> cells = {md_text(row.run->label), md_text(row.run->settings), num(row.max_error) + out_suffix,
                                      num(row.rms_error) + out_suffix, num(row.max_tracking) + in_suffix,
                                      opt_num(row.peak_torque), opt_num(row.saturation, 100.0)};
    if (papers) cells.push_back(paper_max_error(*row.run));
    if (mixed) cells.push_back(md_text(source_label(row.run->meta ? &*row.run->meta : nullptr)));
    table.push_back(cells);
  }
  std::vector<std::string> columns = {"inverse", "settings", "max error [" + md_text(out_unit) + "]",
                                      "RMS error [" + md_text(out_unit) + "]", "max \\|v − θm\\| [" + md_text(in_unit) + "]",
                                      "peak torque [N m]", "saturated [%]"};
  std::vector<bool> right = {false, false, true, true, true, true, true};
  if (papers) {
    columns.push_back("paper max error [deg]");
    right.push_back(true);
  }
  if (mixed) {
    columns.push_back("source (--allow-mixed)");
    right.push_back(false);
  }
  md.table(columns, table, right);
  if (computed)
    md.para("Runs without a metrics file: metrics from their series for t ≥ " + num(settle_s) + " s.");
  md.para(std::string("Error = u_d − u (desired minus measured output).") +
          (papers ? " The paper's column is Section III.A (Fig. 5), shown for runs on the bundled Laprotek scenario "
                    "as bundled."
                  : ""));
  if (mixed)
    md.para("**These runs were made from different parameters or scenarios** (the report was asked to show them "
            "together with --allow-mixed): compare rows only within one source.");
  // Solver statistics, every key any run recorded.
  std::set<std::string> keys;
  auto stats_of = [](const EvaluationInput& r) -> const nlohmann::json* {
    if (r.metrics && r.metrics->contains("solver") && (*r.metrics)["solver"].is_object()) return &(*r.metrics)["solver"];
    if (r.meta && r.meta->contains("solver") && (*r.meta)["solver"].contains("statistics"))
      return &(*r.meta)["solver"]["statistics"];
    return nullptr;
  };
  for (const auto& r : runs)
    if (const auto* s = stats_of(r))
      for (const auto& [k, v] : s->items())
        if (v.is_number()) keys.insert(k);
  if (!keys.empty()) {
    md.h3("Solver statistics (CVODE)");
    std::vector<std::string> head = {"inverse"};
    for (const auto& k : keys) head.push_back(md_text(k));
    std::vector<std::vector<std::string>> t;
    for (const auto& r : runs) {
      std::vector<std::string> row = {md_text(r.label)};
      const auto* s = stats_of(r);
      for (const auto& k : keys) row.push_back(s && s->contains(k) ? num((*s)[k].get<double>()) : "–");
      t.push_back(row);
    }
    std::vector<bool> numeric(head.size(), true);
    numeric[0] = false;
    md.table(head, t, numeric);
  }
#if CABLELASH_REPORT_FIGURES
  figs.add(md, "fig-tracking.png", "Tracking error of each inverse over time, zoomed at a direction change",
           [&] { return tracking_figure(runs, from_s); });
  figs.add(md, "fig-motor.png", "Motor command and motor angle around the direction change",
           [&] { return motor_figure(runs); });
  const auto best = std::min_element(rows.begin(), rows.end(),
                                     [](const RunRow& a, const RunRow& b) { return a.max_error < b.max_error; });
  figs.add(md, "fig-trajectory.png", "Desired and measured output of the best run, error on the right axis",
           [&] { return trajectory_figure(*best->run, from_s); });
  if (estimates)
    figs.add(md, "fig-adaptive.png", "Tracking error of each run and the online RLS estimates of the inverse over time",
             [&] { return adaptive_figure(runs, estimates); });
#else
  (void)figs;
  (void)estimates;
  (void)from_s;
#endif
  for (const auto& r : runs) {
    if (!r.meta) continue;
    std::string cmd = evaluate_command(*r.meta);
    if (cmd.empty()) cmd = simulate_command(*r.meta);
    command_block(md, "The run " + code(r.path), str_at(*r.meta, {"tool"}), str_at(*r.meta, {"version"}), *r.meta, cmd);
  }
}

}  // namespace cablelash::report::detail
