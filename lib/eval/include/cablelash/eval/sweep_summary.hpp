#pragma once
// The summary of a sweep from running reductions: rows are added one by one in run order
// as the sweep writes them, and only what the summary shows is kept (the best feasible
// grid point, each λ's best, the baselines, the counts), so a grid's size costs no memory.
// summary() is the document summarize_sweep makes from the held rows, key for key.
//
// Many plants (settings "plants"): a grid point's objective needs its row on every plant,
// and the plant is the outermost axis, so those rows are held (one SweepRow each) and
// summarized at the end as summarize_sweep does.
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/eval/sweep.hpp"

namespace cablelash {

class SweepSummarizer {
 public:
  /// `keep_best` > 0 also keeps the K best feasible grid rows (ties to the lower run) for
  /// `sweep --confirm K` (kept_rows()).
  SweepSummarizer(nlohmann::json settings, SweepObjective objective, std::size_t keep_best = 0);

  /// The next row of the table (rows in run order: ties go to the lower run).
  void add(const SweepRow& row);

  [[nodiscard]] std::size_t rows() const noexcept { return runs_; }
  [[nodiscard]] std::size_t failed() const noexcept { return runs_ - ok_; }
  /// The document (as summarize_sweep of all rows added).
  [[nodiscard]] nlohmann::json summary() const;
  /// The K best feasible grid rows and the baselines, in run order: confirm_sweep's input
  /// (it ranks and takes the K best, and the none/exact baselines, of what it is given).
  [[nodiscard]] std::vector<SweepRow> kept_rows() const;

 private:
  nlohmann::json settings_;
  SweepObjective objective_;
  TableLayout layout_;
  std::size_t keep_best_ = 0;
  bool many_ = false;
  std::vector<SweepRow> held_;  // many plants only
  std::size_t runs_ = 0, ok_ = 0, feasible_ = 0;
  std::map<std::string, std::size_t> failures_;
  std::optional<SweepRow> best_;
  double best_value_ = 0.0;
  std::map<long, SweepRow> best_per_lambda_;
  std::vector<SweepRow> baselines_;  // in run order
  std::map<std::pair<double, std::size_t>, SweepRow> ranked_;  // (objective, run): the keep_best best
  // Whether every ok smooth grid point ran the same metrics, bit for bit (the first one's):
  // then ζ and ω changed nothing (a PI with a linear term has no first play to smooth).
  std::optional<EvaluationMetrics> first_smooth_;
  bool smooth_all_same_ = true;
};

}  // namespace cablelash
