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

namespace cablelash::report {
namespace {

EvaluationInput run_of(const std::string& label, const nlohmann::json& meta, double error) {
  EvaluationInput r;
  r.path = label + ".csv";
  r.label = meta["inverse"]["kind"].get<std::string>();
  if (meta["inverse"].contains("zeta")) r.settings = "ζ 1, ω 50 rad/s";
  r.meta = meta;
  r.t = {0.0, 1.0, 2.0};
  r.error = {error, -error, error};
  return r;
}

TEST(AdaptiveFigure, LabelsEachRunAndDrawsTheRlsRunsEstimatesWithTheFixedInverseAsReference) {
  const nlohmann::json none = {{"inverse", {{"kind", "none"}}}, {"adaptive", {{"mode", "none"}}}};
  const nlohmann::json fixed = {{"inverse", {{"kind", "smooth"}, {"zeta", 1}, {"omega_rad_s", 50}}},
                                {"adaptive", {{"mode", "none"}, {"initial_deg", {{"m", 0.87}, {"c_r", 19.04}, {"c_l", -16.66}}}}}};
  const nlohmann::json rls = {{"inverse", {{"kind", "smooth"}, {"zeta", 1}, {"omega_rad_s", 50}}},
                              {"adaptive", {{"mode", "rls"}, {"forgetting", 0.9999}}}};
  EstimatesInput e;
  e.path = "/somewhere/rls.csv.estimates.csv";
  e.t = {0.5, 1.5};
  e.m = {1.0, 0.9};
  e.c_r = {0.0, 18.0};
  e.c_l = {0.0, -16.0};
  e.m_2sigma = {50.0, 0.002};
  e.c_r_2sigma = {900.0, 0.03};
  e.c_l_2sigma = {900.0, 0.05};
  e.accepted = {0, 1};
  const std::vector<EvaluationInput> runs = {run_of("none", none, 20), run_of("fixed", fixed, 5), run_of("rls", rls, 1)};
  const plot::Figure f = adaptive_figure(runs, e);
  ASSERT_EQ(f.panels.size(), 3u);
  ASSERT_EQ(f.panels[0].series.size(), 3u);
  EXPECT_EQ(f.panels[0].series[0].label, "none");
  EXPECT_EQ(f.panels[0].series[1].label, "fixed smooth (ζ 1, ω 50 rad/s)");
  EXPECT_EQ(f.panels[0].series[2].label, "online RLS, smooth (ζ 1, ω 50 rad/s), λ 0.9999");
  EXPECT_EQ(f.panels[0].series[2].y, (std::vector<double>{1, -1, 1}));
  EXPECT_EQ(f.panels[1].series[0].y, e.c_r);
  ASSERT_EQ(f.panels[1].lines.size(), 2u);
  EXPECT_DOUBLE_EQ(f.panels[1].lines[0].value, 19.04);
  EXPECT_DOUBLE_EQ(f.panels[2].lines.at(0).value, 0.87);
  // The caption names the file and the widest 2σ where RLS drove the inverse (not the held 900).
  EXPECT_NE(f.caption.find("rls.csv.estimates.csv"), std::string::npos) << f.caption;
  EXPECT_NE(f.caption.find("at most 0.05 deg for c_r, c_l and 0.002 for m"), std::string::npos) << f.caption;
  // Without estimates (none given, none beside the runs): an error saying how to get them.
  try {
    (void)adaptive_figure({runs[0], runs[1]});
    ADD_FAILURE() << "no error";
  } catch (const DataError& err) {
    EXPECT_NE(std::string(err.what()).find("--adaptive rls"), std::string::npos) << err.what();
  }
}

}  // namespace
}  // namespace cablelash::report
