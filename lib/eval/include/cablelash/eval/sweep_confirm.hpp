#pragma once
// `sweep --confirm K`: the screening plant (the fast backlash plant) ranks the grid; its K
// best feasible points, and the none and exact baselines, run again on the confirming
// plant (the cable plant's CVODE model), and the recommendation is the best of those
// confirmed runs. Below about 0.1 deg the two plants rank (ζ, ω) differently.
#include <cstddef>
#include <optional>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/eval/sweep.hpp"

namespace cablelash {

struct ConfirmRequest {
  std::size_t k = 0;                   //!< [-] how many of the best screening points, > 0
  PlantKind plant = PlantKind::cable;  //!< the confirming plant
  void validate(const SweepSettings& settings) const;  //!< UsageError naming --confirm / --confirm-plant
};

struct ConfirmedPoint {
  SweepRow screening;                  //!< the row of the sweep
  SweepRow confirmed;                  //!< the same point on the confirming plant
  std::size_t screening_rank = 0;      //!< [-] 1 = the sweep's best
  std::optional<std::size_t> confirmed_rank;  //!< [-] among the feasible confirmed runs; none when not feasible
};

struct ConfirmReport {
  PlantKind screening_plant = PlantKind::backlash;
  PlantKind plant = PlantKind::cable;
  std::vector<ConfirmedPoint> points;  //!< in screening order
  std::vector<ConfirmedPoint> baselines;  //!< none, exact (as the sweep has them), ranks unused
  std::optional<std::size_t> best;     //!< index into points of the confirmed best
};

/// Runs the confirmation (sequentially, in screening order: the result does not depend
/// on threads).
[[nodiscard]] ConfirmReport confirm_sweep(const SweepSettings& settings, const std::vector<SweepRow>& rows,
                                          const SweepObjective& objective, const ConfirmRequest& request);

/// The summary's "confirmation": plants, each point with both rankings and both metrics,
/// the baselines on the confirming plant with their ratios to the confirmed best.
[[nodiscard]] nlohmann::json to_json(const ConfirmReport& report, const SweepObjective& objective);

}  // namespace cablelash
