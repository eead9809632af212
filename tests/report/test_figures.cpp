// The sweep figure's caption says what the figure shows: the actuator-limit boundary only
// where saturated and unsaturated cells meet (the heatmap draws it there), and the λ axis
// of an adaptive sweep.
#include "cablelash/report/figures.hpp"

#include <string>

#include <gtest/gtest.h>

#include "cablelash/report/sweep_input.hpp"

namespace cablelash::report {
namespace {

SweepInput two_by_two(std::vector<double> saturation) {
  SweepInput s;
  s.zeta = {0.7, 1.4};
  s.omega = {30.0, 90.0};
  s.max_error = {0.2, 0.1, 0.3, 0.4};
  s.rms_error = {0.02, 0.01, 0.03, 0.04};
  s.status.assign(4, "ok");
  s.saturation = std::move(saturation);
  return s;
}

bool says(const plot::Figure& f, const std::string& what) { return f.caption.find(what) != std::string::npos; }

TEST(SweepFigure, NamesTheActuatorLimitBoundaryOnlyWhereThereIsOne) {
  EXPECT_FALSE(says(sweep_figure(two_by_two({0, 0, 0, 0})), "Dashed line"));
  EXPECT_FALSE(says(sweep_figure(two_by_two({0, 0, 0, 0})), "torque limit"));
  EXPECT_TRUE(says(sweep_figure(two_by_two({0, 0.2, 0, 0})), "Dashed line: the actuator-limit boundary"));
  const plot::Figure all = sweep_figure(two_by_two({0.1, 0.2, 0.3, 0.4}));
  EXPECT_FALSE(says(all, "Dashed line"));
  EXPECT_TRUE(says(all, "Every run hit the torque limit."));
}

TEST(SweepFigure, AnAdaptiveSweepSaysItsForgettingFactors) {
  SweepInput s = two_by_two({0, 0, 0, 0});
  s.lambda = {0.999, 0.9999};
  s.cell_lambda = {0.999, 0.9999, 0.999, 0.999};
  EXPECT_TRUE(says(sweep_figure(s), "over the 2 forgetting factors λ ∈ {0.999, 0.9999}"));
}

}  // namespace
}  // namespace cablelash::report
