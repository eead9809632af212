#pragma once
// Refining the sweep's best grid point: a bounded derivative-free local search over
// (ζ, ln ω) inside the grid's box, with the actuator limits as inequality constraints
// (NLopt's COBYLA). A run that fails counts as infeasible.
#include <string>

#include <nlohmann/json.hpp>

#include "cablelash/eval/sweep.hpp"

namespace cablelash {

struct RefineRequest {
  double zeta = 1.0;        //!< [-] start (the grid's best)
  double omega = 50.0;      //!< [rad/s] start
  int max_evaluations = 40; //!< [-] closed-loop runs allowed, >= 1
  double xtol_rel = 1e-3;   //!< [-] stop when a step changes (ζ, ln ω) by less than this, relatively
};

struct RefineReport {
  double zeta = 0.0, omega = 0.0;  //!< the best feasible point found
  SweepRow row;                    //!< its run (point.run is meaningless here: 0)
  double start_value = 0.0;        //!< objective at the start [deg]
  int evaluations = 0;             //!< closed-loop runs made
  std::string result;              //!< NLopt's result ("XTOL_REACHED", "MAXEVAL_REACHED", ...)
  bool improved = false;           //!< found a feasible point better than the start
};

/// Runs COBYLA from the start point within [zeta.lo, zeta.hi] × [omega.lo, omega.hi].
[[nodiscard]] RefineReport refine_smooth(const SweepSettings& settings, const SweepObjective& objective,
                                         const RefineRequest& request);

[[nodiscard]] nlohmann::json to_json(const RefineReport& report);

}  // namespace cablelash
