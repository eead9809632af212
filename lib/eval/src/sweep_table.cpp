// The sweep table's text: its columns, head (settings, provenance, units) and rows (sweep.hpp).
#include "cablelash/eval/sweep.hpp"

#include <cmath>
#include <cstdio>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/provenance.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/plant/scenario.hpp"
#include "sweep_parts.hpp"

namespace cablelash {

using namespace sweep_detail;

// ---------------------------------------------------------------- the table's text

namespace {

const std::vector<std::string> kSolverColumns = {
    "cvode_steps", "cvode_rhs_evals", "cvode_jac_evals", "cvode_lin_setups", "cvode_error_test_failures",
    "cvode_nonlinear_iterations", "cvode_nonlinear_conv_failures"};

// The adaptive sweep's columns: λ after the ζ/ω indices, the RLS counts and the final
// estimate after the metrics.
const std::vector<std::string> kLambdaColumns = {"lambda", "lambda_index"};
const std::vector<std::string> kAdaptiveCountColumns = {
    "rls_updates", "offered", "accepted", "held_warmup", "held_covariance", "held_invalid", "held_change",
    "covariance_resets"};

/// The estimate in use at the end: a backlash's m, c_r, c_l, or a PI's w_1..w_K, g, d
/// (the names of evaluate's estimates CSV, "final_" before them).
std::vector<std::string> final_estimate_columns(const TableLayout& layout) {
  if (layout.pi_terms == 0) return {"final_m", "final_c_r_deg", "final_c_l_deg"};
  std::vector<std::string> c;
  for (std::size_t i = 0; i < layout.pi_terms; ++i) c.push_back("final_w_" + std::to_string(i + 1));
  c.push_back("final_g");
  c.push_back("final_d");
  return c;
}

}  // namespace

namespace sweep_detail {

std::size_t adaptive_column_count(const TableLayout& layout) {
  return kAdaptiveCounts + (layout.pi_terms == 0 ? 3 : layout.pi_terms + 2);
}

std::vector<std::string> columns(const TableLayout& layout) {
  // A "_deg" name only where the quantity is in degrees (mm in, deg out: a catheter).
  const bool out_deg = layout.output_unit == "deg", in_deg = layout.input_unit == "deg";
  std::vector<std::string> c = {"run", "inverse", out_deg ? "zhou_k_s_per_deg" : "zhou_k", "zeta", "omega_rad_s",
                                "zeta_index", "omega_index"};
  if (layout.adaptive) c.insert(c.end(), kLambdaColumns.begin(), kLambdaColumns.end());
  if (layout.plants) c.push_back("plant");
  c.insert(c.end(), {"status", out_deg ? "max_error_deg" : "max_error", out_deg ? "rms_error_deg" : "rms_error",
                     in_deg ? "max_tracking_deg" : "max_tracking", in_deg ? "peak_rate_deg_s" : "peak_rate",
                     "peak_torque_Nm", "saturation_fraction", "window_samples"});
  if (layout.adaptive) {
    c.insert(c.end(), kAdaptiveCountColumns.begin(), kAdaptiveCountColumns.end());
    for (std::string& name : final_estimate_columns(layout)) c.push_back(std::move(name));
  }
  if (layout.plant == PlantKind::cable) c.insert(c.end(), kSolverColumns.begin(), kSolverColumns.end());
  c.push_back("message");
  return c;
}

std::string header_row(const TableLayout& layout) {
  std::string line;
  for (const std::string& c : columns(layout)) line += (line.empty() ? "" : ",") + c;
  return line + "\n";
}

}  // namespace sweep_detail

namespace {

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

}  // namespace

namespace sweep_detail {

/// Fields of one line: plain fields, or "quoted" ones with "" for a quote.
bool split_fields(std::string_view line, std::vector<std::string>& fields) {
  fields.clear();
  std::size_t i = 0;
  for (;;) {
    std::string f;
    if (i < line.size() && line[i] == '"') {
      ++i;
      for (;;) {
        if (i >= line.size()) return false;
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            f += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        f += line[i++];
      }
      if (i < line.size() && line[i] != ',') return false;
    } else {
      const std::size_t p = line.find(',', i);
      f = std::string(line.substr(i, p == std::string_view::npos ? std::string_view::npos : p - i));
      i = p == std::string_view::npos ? line.size() : p;
    }
    fields.push_back(std::move(f));
    if (i >= line.size()) return true;
    ++i;  // the comma
  }
}

}  // namespace sweep_detail

namespace {

std::string units_line(const TableLayout& layout) {
  const std::string& iu = layout.input_unit;
  const std::string& ou = layout.output_unit;
  std::string plants = layout.plants ? "; plant [-]: the index into the settings' plants (from 0)" : "";
  if (iu != "deg" || ou != "deg")
    return "# units: zhou_k" + std::string(ou == "deg" ? "_s_per_deg" : "") + " [s/" + ou +
           "], zeta [-], omega_rad_s [rad/s], max_error" + (ou == "deg" ? "_deg" : "") + ", rms_error" +
           (ou == "deg" ? "_deg" : "") + " [" + ou + "] (the output's unit), max_tracking" +
           (iu == "deg" ? "_deg" : "") + " [" + iu + "], peak_rate" + (iu == "deg" ? "_deg_s" : "") + " [" + iu +
           "/s] (the drive's, in the input's unit), peak_torque_Nm [N m], saturation_fraction [-] (of the window's "
           "samples)" + plants + "; metrics over t >= settle_s; an empty cell is not applicable (or the run failed: "
           "status)\n";
  if (layout.plants)
    return "# units: zhou_k_s_per_deg [s/deg], zeta [-], omega_rad_s [rad/s], *_deg [deg], peak_rate_deg_s "
           "[deg/s], peak_torque_Nm [N m], saturation_fraction [-] (of the window's samples)" + plants +
           "; metrics over t >= settle_s; an empty cell is not applicable (or the run failed: status)\n";
  return "# units: zhou_k_s_per_deg [s/deg], zeta [-], omega_rad_s [rad/s], *_deg [deg], peak_rate_deg_s "
         "[deg/s], peak_torque_Nm [N m], saturation_fraction [-] (of the window's samples); metrics over t >= "
         "settle_s; an empty cell is not applicable (or the run failed: status)\n";
}

std::string adaptive_units_line(const TableLayout& layout) {
  if (layout.pi_terms > 0) {
    const std::string& iu = layout.input_unit;
    const std::string& ou = layout.output_unit;
    return "# adaptive: lambda [-] forgetting factor per RLS update; rls_updates .. covariance_resets [-] counts "
           "(docs/adaptive.md); final_w_1 .. final_w_" + std::to_string(layout.pi_terms) + ", final_g [" + ou + "/" +
           iu + "], final_d [" + ou + "]: the inverse PI's weights (thresholds r_i as in the settings' pi), linear "
           "gain and offset in use at the end (as evaluate's estimates CSV: w_i, g, d); baselines: the fixed inverse "
           "of pi, RLS off\n";
  }
  return "# adaptive: lambda [-] forgetting factor per RLS update; rls_updates .. covariance_resets [-] counts "
         "(docs/adaptive.md); final_m [-], final_c_r_deg, final_c_l_deg [deg]: the inverse's estimate at the end; "
         "baselines: the fixed inverse of backlash_deg, RLS off\n";
}

}  // namespace

Provenance sweep_provenance(const nlohmann::json& settings) {
  Provenance p;
  try {
    ModelFile model;
    if (settings.contains("units")) {
      model.input_unit = settings.at("units").at("input").get<std::string>();
      model.output_unit = settings.at("units").at("output").get<std::string>();
    }
    if (settings.contains("pi")) {
      const nlohmann::json& pi = settings.at("pi");
      const PiParams classical{pi.at("thresholds").get<std::vector<double>>(),
                               pi.at("weights").get<std::vector<double>>(), pi.at("linear_gain").get<double>(),
                               pi.at("offset").get<double>()};
      if (pi.value("variant", "") == "rate")  // the rate PI hashes its rate's numbers too
        model.params = RatePiParams{classical, pi.at("rate_gain").get<double>(), pi.at("rate_scale").get<double>(),
                                    pi.at("rate_window_s").get<double>()};
      else
        model.params = classical;
    } else {
      const nlohmann::json& b = settings.contains("backlash") ? settings.at("backlash") : settings.at("backlash_deg");
      model.params = BacklashParams{b.at("m").get<double>(), b.at("c_r").get<double>(), b.at("c_l").get<double>()};
    }
    p.params_hash = params_hash(model);
    const Scenario scenario = scenario_from_json(settings.at("scenario"), "sweep settings: scenario");
    p.scenario_hash = scenario_hash(scenario);
    p.bundled_scenario = bundled_scenario_of(scenario);
  } catch (const std::exception& e) {
    throw DataError(std::string("sweep settings: ") + e.what());
  }
  return p;
}

std::string sweep_file_head(const nlohmann::json& settings, std::size_t runs, const std::optional<Shard>& shard) {
  std::string head = kSweepTableMarker;
  head += "# settings: " + settings.dump() + "\n";
  head += "# settings_hash: " + settings_hash(settings) + "\n";
  // Not part of the settings (a resumed or merged table keeps its hash): what it was made
  // from. The command line is in the summary only: shards and their merge are one table.
  head += "# provenance: " + provenance_to_json(sweep_provenance(settings), false).dump() + "\n";
  head += "# runs: " + std::to_string(runs) + "\n";
  if (shard && shard->count > 1) head += "# shard: " + shard->to_string() + "\n";
  const TableLayout layout = TableLayout::of(settings);
  head += units_line(layout);
  if (layout.adaptive) head += adaptive_units_line(layout);
  head += header_row(layout);
  return head;
}

TableLayout TableLayout::of(const nlohmann::json& settings) {
  TableLayout layout;
  try {
    layout.plant = parse_plant_kind(settings.at("plant").get<std::string>());
  } catch (const std::exception&) {
    throw DataError("settings: no valid \"plant\"");
  }
  layout.adaptive = settings.contains("adaptive");
  if (layout.adaptive && settings.contains("pi")) {
    try {
      layout.pi_thresholds = settings.at("pi").at("thresholds").get<std::vector<double>>();
    } catch (const std::exception&) {
      throw DataError("settings: \"pi\" needs \"thresholds\"");
    }
    layout.pi_terms = layout.pi_thresholds.size();
    if (layout.pi_terms == 0) throw DataError("settings: \"pi\" has no thresholds");
  }
  layout.plants = settings.contains("plants");
  if (settings.contains("units")) {
    try {
      layout.input_unit = settings.at("units").at("input").get<std::string>();
      layout.output_unit = settings.at("units").at("output").get<std::string>();
    } catch (const std::exception&) {
      throw DataError("settings: \"units\" needs \"input\" and \"output\"");
    }
  }
  return layout;
}

std::string format_sweep_row(const SweepRow& row, const TableLayout& layout) {
  const SweepPoint& p = row.point;
  std::string line = std::to_string(p.run) + "," + to_string(p.kind) + ",";
  line += (p.kind == InverseKind::zhou ? format_number(p.k) : "") + ",";
  line += (p.kind == InverseKind::smooth ? format_number(p.zeta) : "") + ",";
  line += (p.kind == InverseKind::smooth ? format_number(p.omega) : "") + ",";
  line += (p.zeta_index >= 0 ? std::to_string(p.zeta_index) : "") + ",";
  line += (p.omega_index >= 0 ? std::to_string(p.omega_index) : "") + ",";
  if (layout.adaptive) {
    line += (p.forgetting_index >= 0 ? format_number(p.forgetting) : "") + ",";
    line += (p.forgetting_index >= 0 ? std::to_string(p.forgetting_index) : "") + ",";
  }
  if (layout.plants) line += (p.plant_index >= 0 ? std::to_string(p.plant_index) : "") + ",";
  line += row.status + ",";
  const EvaluationMetrics& m = row.metrics;
  const PlantKind plant = layout.plant;
  if (row.ok()) {
    for (double x : {m.max_error_deg, m.rms_error_deg, m.max_tracking_deg, m.peak_rate_deg_s, m.peak_torque_Nm,
                     m.saturation_fraction})
      line += format_number(x) + ",";
    line += std::to_string(m.window_samples) + ",";
    if (layout.adaptive) {
      if (row.adaptive) {
        const AdaptiveStats& a = *row.adaptive;
        for (std::size_t x : {a.rls_updates, a.offered, a.accepted, a.held_warmup, a.held_covariance, a.held_invalid,
                              a.held_change, a.covariance_resets})
          line += std::to_string(x) + ",";
        if (layout.pi_terms > 0) {
          if (!a.final_pi || a.final_pi->weights.size() != layout.pi_terms)
            throw DataError("sweep row: run " + std::to_string(p.run) + ": no final PI estimate of " +
                            std::to_string(layout.pi_terms) + " weights");
          for (double x : a.final_pi->weights) line += format_number(x) + ",";
          line += format_number(a.final_pi->linear_gain) + "," + format_number(a.final_pi->offset) + ",";
        } else {
          for (double x : {a.final_estimate.m, a.final_estimate.c_r, a.final_estimate.c_l}) line += format_number(x) + ",";
        }
      } else {
        line += std::string(adaptive_column_count(layout), ',');
      }
    }
    if (plant == PlantKind::cable) {
      const CvodeStats s = m.solver.value_or(CvodeStats{});
      for (long x : {s.steps, s.rhs_evals, s.jac_evals, s.lin_setups, s.error_test_failures, s.nonlinear_iterations,
                     s.nonlinear_conv_failures})
        line += std::to_string(x) + ",";
    }
  } else {
    line += std::string(7 + (layout.adaptive ? adaptive_column_count(layout) : 0) +
                            (plant == PlantKind::cable ? kSolverColumns.size() : 0),
                        ',');
  }
  line += quoted(row.message) + "\n";
  return line;
}
std::string format_sweep_table(const nlohmann::json& settings, const std::vector<SweepRow>& rows) {
  const TableLayout layout = TableLayout::of(settings);
  std::string text;
  for (const SweepRow& r : rows) text += format_sweep_row(r, layout);
  return text;
}

}  // namespace cablelash
