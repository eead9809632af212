#pragma once
// Internal to cablelash::eval: the pieces of a sweep's summary that summarize_sweep (rows
// held) and SweepSummarizer (rows streamed) share, so the two documents are one format.
#include <string>

#include <nlohmann/json.hpp>

#include "cablelash/eval/sweep.hpp"

namespace cablelash {

/// A row as the summary shows it: to_json(row), metrics keys in the table's units.
[[nodiscard]] nlohmann::json summary_row_json(const SweepRow& row, const TableLayout& layout);
/// The objective's key ("max_error_deg", "rms_error" for a mm output, ...).
[[nodiscard]] std::string summary_metric(const SweepObjective& objective, const TableLayout& layout);
/// What the sweep cannot choose for the settings' model, before any row: a fixed PI
/// inverse with a linear term (g > 0 or a play of threshold 0 with weight > 0) has an exact
/// inverse without jumps, so its smooth inverse is the exact one at every ζ and ω
/// ({"cause": "model", "message": ...}); null otherwise (a backlash, a PI without a linear
/// term: ζ and ω smooth its jumps; an adaptive sweep: its estimates may change that).
[[nodiscard]] nlohmann::json grid_without_effect_of(const nlohmann::json& settings);
/// Everything but what the rows decide: schema, settings and hash, provenance, objective,
/// grid, grid_without_effect_of where there is one; "best" null, "baselines" empty (the
/// caller adds counts, best, best_on_edge, ...).
[[nodiscard]] nlohmann::json summary_frame(const nlohmann::json& settings, const SweepObjective& objective);

}  // namespace cablelash
