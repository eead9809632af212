// The report's section on a sweep (report_sections.hpp).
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

#if CABLELASH_REPORT_SWEEP
/// `cablelash sweep` as its table's settings record it.
std::string sweep_command(const SweepInput& s) {
  const nlohmann::json& st = s.settings;
  const std::string scenario = str_at(st, {"scenario", "name"});
  if (scenario.empty()) return "";
  std::string c = "cablelash sweep";
  if (s.summary) {
    const std::string params = str_at(*s.summary, {"params_file"});
    if (!params.empty()) c += " --params " + params;
  }
  c += " --scenario " + scenario;
  if (const std::string tr = str_at(st, {"desired", "source", "trajectory"}); !tr.empty()) {
    c += " --trajectory '" + tr + "'";
    if (const std::string d = str_at(st, {"desired", "source", "duration_s"}); !d.empty()) c += " --duration " + d;
  } else if (const std::string f = str_at(st, {"desired", "source", "file"}); !f.empty()) {
    c += " --desired " + f;
  }
  auto axis = [&](const char* key) {
    return str_at(st, {"grid", key, "lo"}) + ":" + str_at(st, {"grid", key, "hi"}) + ":" + str_at(st, {"grid", key, "n"});
  };
  c += " --zeta " + axis("zeta") + " --omega " + axis("omega_rad_s");
  if (!s.lambda.empty()) {
    c += " --adaptive rls --forgetting ";
    for (std::size_t i = 0; i < s.lambda.size(); ++i) c += (i ? "," : "") + message_number(s.lambda[i]);
    if (const std::string m = str_at(st, {"adaptive", "initial_deg", "m"}); !m.empty())
      c += " --initial-guess " + m + "," + str_at(st, {"adaptive", "initial_deg", "c_r"}) + "," +
           str_at(st, {"adaptive", "initial_deg", "c_l"});
    if (const std::string r = str_at(st, {"adaptive", "update_rate_hz"}); !r.empty() && r != "10") c += " --update-rate " + r;
  }
  if (str_at(st, {"grid", "spacing"}) == "log") c += " --spacing log";
  if (const std::string plant = str_at(st, {"plant"}); !plant.empty() && plant != "backlash") c += " --plant " + plant;
  if (st.contains("plants") && st.at("plants").is_array()) {
    std::string list;
    for (const auto& p : st.at("plants")) list += (list.empty() ? "params:" : ",params:") + str_at(p, {"file"});
    c += " --plant " + list;
  }
  c += " -o " + s.table_path;
  if (!s.summary_path.empty()) c += " --summary " + s.summary_path;
  if (s.refined) c += " --refine";
  return c;
}

void sweep_section(Markdown& md, Figures& figs, const SweepInput& s, bool mixed, const std::string& colour_scale) {
  md.h2(s.lambda.empty() ? "Sweep of the smooth inverse over ζ and ω"
                         : "Sweep of the smooth inverse with online RLS over ζ, ω and λ");
  md.para("From " + code(s.table_path) + (s.summary_path.empty() ? "" : " and " + code(s.summary_path)) + ": " +
          std::to_string(s.zeta.size()) + " ζ × " + std::to_string(s.omega.size()) + " ω (" +
          (s.log_spacing ? "log" : "linear") + " spacing)" +
          (s.lambda.empty() ? std::string()
                            : ", online RLS with " + std::to_string(s.lambda.size()) +
                                  " forgetting factors λ (each ζ/ω cell of the figure: its best λ)") +
          ", " + std::to_string(s.failed) + " failed runs; objective " + code(s.metric) +
          (s.plants.empty() ? std::string()
                            : "; every run on " + std::to_string(s.plants.size()) +
                                  " plants, each cell and baseline showing its worst plant") +
          ".");
  // The errors' unit: the settings' output unit (a sweep of a drive in mm), else deg.
  const std::string eu = "[" + md_text(str_at(s.settings, {"units", "output"}, "deg")) + "]";
  const auto metric = [](const nlohmann::json& row, const char* name) -> std::optional<double> {
    const nlohmann::json* m = node_at(row, {"metrics"});
    return m ? metric_at(*m, name) : std::nullopt;
  };
  std::vector<std::vector<std::string>> rows;
  auto add = [&](const std::string& what, const SweepRunValue& v) {
    rows.push_back({md_text(what), md_text(v.name), v.zeta > 0 ? num(v.zeta) : "", v.omega > 0 ? num(v.omega) : "",
                    num(v.max_error), num(v.rms_error), num(100.0 * v.saturation), md_text(v.status)});
  };
  if (s.best) add("best on the grid", *s.best);
  if (s.refined) add("refined", *s.refined);
  for (const auto& b : s.baselines) add("baseline", b);
  md.table({"", "run", "ζ [-]", "ω [rad/s]", "max error " + eu, "RMS error " + eu, "saturated [%]", "status"}, rows,
           {false, false, true, true, true, true, true, false});
  if (const nlohmann::json* over = s.summary ? node_at(*s.summary, {"best", "over_plants", "plants"}) : nullptr;
      over && over->is_array()) {
    // Each plant's error at the chosen point (the choice: the worst plant's or the mean).
    std::vector<std::vector<std::string>> t;
    for (const auto& p : *over)
      t.push_back({md_text(str_at(p, {"file"})), md_text(str_at(p, {"model"})),
                   opt_num(metric(p, "max_error")), opt_num(metric(p, "rms_error")),
                   md_text(str_at(p, {"status"}))});
    md.para("The best point on each plant (chosen by the " + md_text(str_at(*s.summary, {"best", "over_plants", "objective"})) +
            " over them):");
    md.table({"plant", "model", "max error " + eu, "RMS error " + eu, "status"}, t, {false, false, true, true, false});
  }
  if (s.summary) {
    if (const nlohmann::json* edge = node_at(*s.summary, {"best_on_edge", "message"}); edge && edge->is_string())
      md.para("**The best grid point lies on an edge of the grid:** " + md_text(edge->get<std::string>()) + ".");
    if (const nlohmann::json* g = node_at(*s.summary, {"grid_without_effect", "message"}); g && g->is_string())
      md.para("**The sweep cannot choose ζ or ω for this model:** " + md_text(g->get<std::string>()) + ".");
  }
  if (const nlohmann::json* c = s.summary ? node_at(*s.summary, {"confirmation"}) : nullptr; c && c->is_object()) {
    // Both rankings: the screening plant's and the confirming plant's.
    const std::string sp = str_at(*c, {"screening_plant"}), cp = str_at(*c, {"plant"});
    md.h3("Confirmed on the " + md_text(cp) + " plant");
    std::vector<std::vector<std::string>> t;
    for (const auto& p : (*c)["points"]) {
      const nlohmann::json* cr = node_at(p, {"confirmed_rank"});
      t.push_back({num(p.value("zeta", 0.0)), num(p.value("omega_rad_s", 0.0)), str_at(p, {"screening_rank"}),
                   opt_num(node_at(p, {"screening"}) ? metric(p["screening"], "max_error") : std::nullopt),
                   cr && cr->is_number() ? str_at(p, {"confirmed_rank"}) : "not feasible",
                   opt_num(node_at(p, {"confirmed"}) ? metric(p["confirmed"], "max_error") : std::nullopt),
                   opt_num(node_at(p, {"confirmed"}) ? metric(p["confirmed"], "rms_error") : std::nullopt),
                   opt_num(num_at(p, {"confirmed", "metrics", "saturation_fraction"}), 100.0)});
    }
    md.table({"ζ [-]", "ω [rad/s]", "rank on " + md_text(sp), "max error on " + md_text(sp) + " " + eu,
              "rank on " + md_text(cp), "max error on " + md_text(cp) + " " + eu, "RMS on " + md_text(cp) + " " + eu,
              "saturated on " + md_text(cp) + " [%]"},
             t, {true, true, true, true, true, true, true, true});
    std::vector<std::vector<std::string>> b;
    for (const auto& x : (*c)["baselines"])
      b.push_back({md_text(str_at(x, {"inverse"})), opt_num(metric(x, "max_error")),
                   opt_num(metric(x, "rms_error")), opt_num(num_at(x, {"ratio_to_best"}))});
    if (!b.empty())
      md.table({"baseline on " + md_text(cp), "max error " + eu, "RMS error " + eu, "ratio to the confirmed best"}, b,
               {false, true, true, true});
    md.para("The recommendation is the best confirmed run (rank 1 on " + md_text(cp) + "), whatever its rank on " +
            md_text(sp) + ".");
  }
  if (mixed) {
    nlohmann::json doc = {{"provenance", s.provenance}, {"scenario", s.settings.value("scenario", nlohmann::json::object())}};
    md.para("Source of this sweep (--allow-mixed): " + md_text(source_label(&doc)) + ".");
  }
  command_block(md, "The sweep", "cablelash sweep", str_at(s.settings, {"version"}),
                nlohmann::json{{"provenance", s.provenance}}, sweep_command(s));
#if CABLELASH_REPORT_FIGURES
  figs.add(md, "fig-sweep.png", "Maximum and RMS tracking error over ζ and ω", [&] { return sweep_figure(s, colour_scale); });
#else
  (void)figs;
  (void)colour_scale;
#endif
}
#endif

}  // namespace cablelash::report::detail
