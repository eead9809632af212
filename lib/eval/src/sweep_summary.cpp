// The streamed summary of a sweep (sweep_summary.hpp).
#include "cablelash/eval/sweep_summary.hpp"

#include <algorithm>

#include "sweep_summary_parts.hpp"

namespace cablelash {

SweepSummarizer::SweepSummarizer(nlohmann::json settings, SweepObjective objective, std::size_t keep_best)
    : settings_(std::move(settings)), objective_(objective), layout_(TableLayout::of(settings_)),
      keep_best_(keep_best), many_(layout_.plants) {
  objective_.validate();
}

void SweepSummarizer::add(const SweepRow& r) {
  ++runs_;
  if (r.ok()) ++ok_;
  else ++failures_[r.status];
  if (many_) {
    held_.push_back(r);
    return;
  }
  if (r.point.kind != InverseKind::smooth) {
    baselines_.push_back(r);
    return;
  }
  if (r.ok()) {
    const auto same = [](const EvaluationMetrics& a, const EvaluationMetrics& b) {
      return a.max_error_deg == b.max_error_deg && a.rms_error_deg == b.rms_error_deg &&
             a.max_tracking_deg == b.max_tracking_deg && a.peak_rate_deg_s == b.peak_rate_deg_s;
    };
    if (!first_smooth_) first_smooth_ = r.metrics;
    else if (!same(*first_smooth_, r.metrics)) smooth_all_same_ = false;
  }
  if (!r.ok() || !objective_.feasible(r.metrics)) return;
  ++feasible_;
  const double v = objective_.value(r.metrics);
  // Strictly smaller: with the rows in run order a tie stays with the lower run.
  if (!best_ || v < best_value_) {
    best_ = r;
    best_value_ = v;
  }
  if (r.point.forgetting_index >= 0) {
    auto it = best_per_lambda_.find(r.point.forgetting_index);
    if (it == best_per_lambda_.end()) best_per_lambda_.emplace(r.point.forgetting_index, r);
    else if (v < objective_.value(it->second.metrics)) it->second = r;
  }
  if (keep_best_ > 0) {
    ranked_.emplace(std::make_pair(v, r.point.run), r);
    if (ranked_.size() > keep_best_) ranked_.erase(std::prev(ranked_.end()));
  }
}

namespace {
/// More than one grid point: a grid of one point is the user's choice, not a search.
bool runs_with_smooth_grid(const nlohmann::json& settings) {
  const nlohmann::json& g = settings.at("grid");
  long points = 1;
  for (const char* axis : {"zeta", "omega_rad_s"})
    if (g.contains(axis) && g.at(axis).contains("n")) points *= g.at(axis).at("n").get<long>();
  return points > 1;
}
}  // namespace

nlohmann::json SweepSummarizer::summary() const {
  if (many_) return summarize_sweep(settings_, held_, objective_);
  nlohmann::json doc = summary_frame(settings_, objective_);
  doc["counts"] = {{"runs", runs_}, {"ok", ok_}, {"failed", runs_ - ok_}, {"failures", failures_},
                   {"feasible_grid_points", feasible_}};
  if (best_) doc["best"] = summary_row_json(*best_, layout_);
  doc["best_on_edge"] = best_ ? best_on_edge(settings_.at("grid"), best_->point) : nlohmann::json(nullptr);
  // A grid whose points all ran the same is not a choice: no edge to widen (a PI sweep's
  // every point was the exact inverse, and the summary advised widening ζ and ω).
  if (doc.contains("grid_without_effect")) {
    doc["best_on_edge"] = nullptr;  // the model says so (summary_frame): no edge to widen
  } else if (first_smooth_ && smooth_all_same_ && runs_with_smooth_grid(settings_)) {
    doc["best_on_edge"] = nullptr;
    doc["grid_without_effect"] = {
        {"cause", "metrics"},
        {"message", "every grid point ran the same metrics, bit for bit: ζ and ω change nothing for this model "
                    "(its inverse has no play to smooth, e.g. a PI with a linear term), so the sweep cannot choose "
                    "them; use the exact inverse"}};
  }
  if (settings_.contains("adaptive")) {
    doc["best_per_lambda"] = nlohmann::json::array();
    for (const auto& [index, row] : best_per_lambda_) doc["best_per_lambda"].push_back(summary_row_json(row, layout_));
  }
  for (const SweepRow& r : baselines_) {
    nlohmann::json b = summary_row_json(r, layout_);
    if (r.ok()) {
      b["feasible"] = objective_.feasible(r.metrics);
      // How many times the best grid point's error fits into the baseline's.
      b["ratio_to_best"] = best_ && best_value_ > 0.0 ? nlohmann::json(objective_.value(r.metrics) / best_value_)
                                                      : nlohmann::json(nullptr);
    }
    doc["baselines"].push_back(std::move(b));
  }
  return doc;
}

std::vector<SweepRow> SweepSummarizer::kept_rows() const {
  if (many_) return held_;
  std::vector<SweepRow> rows = baselines_;
  for (const auto& [key, row] : ranked_) rows.push_back(row);
  std::sort(rows.begin(), rows.end(), [](const SweepRow& a, const SweepRow& b) { return a.point.run < b.point.run; });
  return rows;
}

}  // namespace cablelash
