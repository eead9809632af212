#include "cablelash/report/sweep_input.hpp"

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/report/inputs.hpp"

namespace cablelash::report {

namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

GridAxis axis_of(const nlohmann::json& grid, const char* key, const std::string& where) {
  try {
    const auto& a = grid.at(key);
    return GridAxis{a.at("lo").get<double>(), a.at("hi").get<double>(), a.at("n").get<std::size_t>()};
  } catch (const nlohmann::json::exception& e) {
    throw DataError(where + ": settings.grid." + key + ": " + e.what());
  }
}

SweepRunValue value_of(const SweepRow& r) {
  SweepRunValue v;
  v.name = to_string(r.point.kind);
  if (r.point.kind == InverseKind::zhou) v.name += " k " + message_number(r.point.k) + " s/deg";
  v.zeta = r.point.zeta;
  v.omega = r.point.omega;
  if (r.point.forgetting_index >= 0) v.lambda = r.point.forgetting;
  v.status = r.status;
  v.max_error = r.ok() ? r.metrics.max_error_deg : kNaN;
  v.rms_error = r.ok() ? r.metrics.rms_error_deg : kNaN;
  v.saturation = r.ok() ? r.metrics.saturation_fraction : kNaN;
  return v;
}

SweepRunValue value_of(const nlohmann::json& j, const std::string& name) {
  SweepRunValue v;
  v.name = name;
  v.zeta = j.value("zeta", 0.0);
  v.omega = j.value("omega_rad_s", 0.0);
  v.lambda = j.value("lambda", 0.0);
  v.status = j.value("status", std::string("ok"));
  if (j.contains("metrics") && j["metrics"].is_object()) {
    // An output not in degrees has "max_error" (sweep.hpp label_metric_units).
    v.max_error = j["metrics"].value("max_error_deg", j["metrics"].value("max_error", kNaN));
    v.rms_error = j["metrics"].value("rms_error_deg", j["metrics"].value("rms_error", kNaN));
    v.saturation = j["metrics"].value("saturation_fraction", kNaN);
  }
  return v;
}

}  // namespace

SweepInput read_sweep_input(const std::string& path) {
  SweepInput in;
  std::error_code ec;
  if (fs::path(path).extension() == ".json") {
    in.summary_path = path;
    in.summary = read_json_input(path);
    const std::string table = in.summary->value("table", std::string());
    if (table.empty()) throw DataError(path + ": \"table\" missing: not a summary of `cablelash sweep`");
    in.table_path = fs::exists(table, ec) ? table : (fs::path(path).parent_path() / fs::path(table).filename()).string();
  } else {
    in.table_path = path;
    const fs::path beside = fs::path(path).replace_extension(".json");
    if (fs::exists(beside, ec)) {
      in.summary_path = beside.string();
      in.summary = read_json_input(in.summary_path);
    }
  }
  const SweepFile file = read_sweep_file(in.table_path, false);
  if (file.shard) throw DataError(in.table_path + ": a shard (" + file.shard->to_string() + "); merge the shards first");
  in.settings = file.settings;
  // The summary's provenance has the command line; the table's only the hashes (its shards
  // and their merge are one table).
  in.provenance = in.summary && in.summary->contains("provenance") ? in.summary->at("provenance") : file.provenance;
  if (in.summary && in.summary->value("settings_hash", file.hash) != file.hash)
    throw DataError(in.summary_path + ": its settings_hash is not the table's " + file.hash + " (" + in.table_path + ")");
  const nlohmann::json grid = in.settings.value("grid", nlohmann::json::object());
  const Spacing spacing = parse_spacing(grid.value("spacing", std::string("lin")));
  in.log_spacing = spacing == Spacing::log;
  in.zeta = axis_of(grid, "zeta", in.table_path).values(spacing);
  in.omega = axis_of(grid, "omega_rad_s", in.table_path).values(spacing);
  if (grid.contains("lambda")) {
    try {
      in.lambda = grid.at("lambda").get<std::vector<double>>();
    } catch (const nlohmann::json::exception& e) {
      throw DataError(in.table_path + ": settings.grid.lambda: " + e.what());
    }
  }
  const std::size_t cells = in.zeta.size() * in.omega.size();
  if (!in.lambda.empty()) in.cell_lambda.assign(cells, kNaN);
  in.max_error.assign(cells, kNaN);
  in.rms_error.assign(cells, kNaN);
  in.saturation.assign(cells, kNaN);
  in.status.assign(cells, "missing");
  if (in.settings.contains("plants"))
    for (const nlohmann::json& p : in.settings.at("plants")) in.plants.push_back(p.value("file", std::string("?")));
  const bool many = !in.plants.empty();
  // Many plants: a value is its worst plant's, a failure on any plant the value's status.
  auto worst_of = [](SweepRunValue& into, const SweepRunValue& v) {
    if (into.status != "ok") return;
    if (v.status != "ok") {
      into = v;
      return;
    }
    into.max_error = std::max(into.max_error, v.max_error);
    into.rms_error = std::max(into.rms_error, v.rms_error);
    into.saturation = std::max(into.saturation, v.saturation);
  };
  std::map<std::string, std::size_t> baseline_of;
  std::vector<char> cell_failed(cells, 0);
  const SweepRow* best = nullptr;
  for (const SweepRow& r : file.rows) {
    if (!r.ok()) ++in.failed;
    if (r.point.kind != InverseKind::smooth || r.point.zeta_index < 0 || r.point.omega_index < 0) {
      const SweepRunValue v = value_of(r);
      if (!many) {
        in.baselines.push_back(v);
        continue;
      }
      const auto [it, fresh] = baseline_of.emplace(v.name, in.baselines.size());
      if (fresh) in.baselines.push_back(v);
      else worst_of(in.baselines[it->second], v);
      continue;
    }
    const std::size_t cell = static_cast<std::size_t>(r.point.zeta_index) * in.omega.size() +
                             static_cast<std::size_t>(r.point.omega_index);
    if (cell >= cells) throw DataError(in.table_path + ": run " + std::to_string(r.point.run) + " lies outside the grid");
    if (many) {
      if (cell_failed[cell]) continue;
      if (!r.ok()) {
        cell_failed[cell] = 1;
        in.status[cell] = r.status;
        in.max_error[cell] = in.rms_error[cell] = in.saturation[cell] = kNaN;
        continue;
      }
      const bool first = std::isnan(in.max_error[cell]);
      in.status[cell] = "ok";
      in.max_error[cell] = first ? r.metrics.max_error_deg : std::max(in.max_error[cell], r.metrics.max_error_deg);
      in.rms_error[cell] = first ? r.metrics.rms_error_deg : std::max(in.rms_error[cell], r.metrics.rms_error_deg);
      in.saturation[cell] =
          first ? r.metrics.saturation_fraction : std::max(in.saturation[cell], r.metrics.saturation_fraction);
      continue;
    }
    if (!in.lambda.empty()) {
      // Several λ per cell: the cell shows the one with the smallest max error (a failed
      // run only where none ran ok).
      if (!r.ok()) {
        if (std::isnan(in.max_error[cell])) in.status[cell] = r.status;
        continue;
      }
      if (!std::isnan(in.max_error[cell]) && !(r.metrics.max_error_deg < in.max_error[cell])) continue;
      in.cell_lambda[cell] = r.point.forgetting;
    }
    in.status[cell] = r.status;
    if (!r.ok()) continue;
    in.max_error[cell] = r.metrics.max_error_deg;
    in.rms_error[cell] = r.metrics.rms_error_deg;
    in.saturation[cell] = r.metrics.saturation_fraction;
    if (!best || r.metrics.max_error_deg < best->metrics.max_error_deg) best = &r;
  }
  if (in.summary) {
    const auto objective = in.summary->value("objective", nlohmann::json::object());
    in.metric = objective.value("metric", in.metric);
    if (in.summary->contains("best") && (*in.summary)["best"].is_object())
      in.best = value_of((*in.summary)["best"], "smooth");
    if (in.summary->contains("refined") && (*in.summary)["refined"].is_object())
      in.refined = value_of((*in.summary)["refined"], "smooth (refined)");
  } else if (best) {
    in.best = value_of(*best);
  } else if (many) {
    // No summary: the cell whose worst plant's max error is least.
    std::size_t at = cells;
    for (std::size_t c = 0; c < cells; ++c)
      if (!std::isnan(in.max_error[c]) && (at == cells || in.max_error[c] < in.max_error[at])) at = c;
    if (at < cells) {
      SweepRunValue v;
      v.name = "smooth";
      v.zeta = in.zeta[at / in.omega.size()];
      v.omega = in.omega[at % in.omega.size()];
      v.max_error = in.max_error[at];
      v.rms_error = in.rms_error[at];
      v.saturation = in.saturation[at];
      in.best = v;
    }
  }
  if (in.best) {
    in.best->name = "smooth ζ " + message_number(in.best->zeta) + ", ω " + message_number(in.best->omega);
    if (in.best->lambda > 0.0) in.best->name += ", RLS λ " + message_number(in.best->lambda);
  }
  return in;
}

}  // namespace cablelash::report
