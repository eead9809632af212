// The sweep figure's caption says what the figure shows: the actuator-limit boundary only
// where saturated and unsaturated cells meet (the heatmap draws it there), and the λ axis
// of an adaptive sweep, whose best λ per cell is a map of its own.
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
  const plot::Figure f = sweep_figure(s);
  EXPECT_TRUE(says(f, "over the 2 forgetting factors λ ∈ {0.999, 0.9999}"));
  // A third map: each cell's best λ, the values as the table gave them.
  ASSERT_EQ(f.panels.size(), 3u);
  ASSERT_TRUE(f.panels[2].heatmap);
  EXPECT_EQ(f.panels[2].heatmap->values, s.cell_lambda);
  EXPECT_EQ(sweep_figure(two_by_two({0, 0, 0, 0})).panels.size(), 2u);
}

}  // namespace
}  // namespace cablelash::report
