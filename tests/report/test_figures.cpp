// The sweep figure's caption says what the figure shows: the actuator-limit boundary only
// where saturated and unsaturated cells meet (the heatmap draws it there), and the λ axis
// of an adaptive sweep, whose best λ per cell is a map of its own.
#include "cablelash/report/figures.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/report/inputs.hpp"
#include "cablelash/report/sweep_input.hpp"
#include "pi_fixture.hpp"

#include <filesystem>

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

TEST(AdaptiveFigure, LabelsNameTheModelAndTheDriveARunRanBehindFromItsMetrics) {
  // evaluate's metrics: "servo" {spec} behind --servo, "actuator_model" behind --actuator,
  // "pi" (with "variant": "rate" for a rate PI) for a PI inverse. The scenario's motor with
  // a backlash or a classical PI keeps its label as before.
  const nlohmann::json smooth = {{"kind", "smooth"}, {"zeta", 1}, {"omega_rad_s", 50}};
  const nlohmann::json servo_pi = {{"inverse", smooth}, {"adaptive", {{"mode", "rls"}, {"forgetting", 0.9999}}},
                                   {"servo", {{"spec", "bandwidth=20,zeta=1"}, {"unit", "mm"}}},
                                   {"pi", {{"thresholds", {1, 3}}, {"weights", {0.5, 0.5}}}}};
  const nlohmann::json actuator = {{"inverse", smooth}, {"adaptive", {{"mode", "none"}, {"initial_deg", {{"m", 1}, {"c_r", 1}, {"c_l", -1}}}}},
                                   {"actuator_model", {{"file", "a.json"}}}};
  const nlohmann::json rate = {{"inverse", smooth}, {"adaptive", {{"mode", "rls"}, {"forgetting", 0.999}}},
                               {"pi", {{"variant", "rate"}, {"thresholds", {1, 3}}}}};
  const nlohmann::json motor_pi = {{"inverse", smooth}, {"adaptive", {{"mode", "rls"}, {"forgetting", 0.999}}},
                                   {"pi", {{"thresholds", {1, 3}}}}};
  EstimatesInput e;
  e.path = "rls.csv.estimates.csv";
  e.t = {0.5, 1.5};
  e.m = {1.0, 0.9};
  e.c_r = {0.0, 1.0};
  e.c_l = {0.0, -1.0};
  e.m_2sigma = e.c_r_2sigma = e.c_l_2sigma = {0.1, 0.1};
  e.accepted = {0, 1};
  const std::vector<EvaluationInput> runs = {run_of("a", servo_pi, 1), run_of("b", actuator, 2), run_of("c", rate, 3),
                                             run_of("d", motor_pi, 4)};
  const plot::Figure f = adaptive_figure(runs, e);
  ASSERT_EQ(f.panels.at(0).series.size(), 4u);
  EXPECT_EQ(f.panels[0].series[0].label,
            "online RLS, smooth (ζ 1, ω 50 rad/s), λ 0.9999, PI behind servo bandwidth=20,zeta=1");
  EXPECT_EQ(f.panels[0].series[1].label, "fixed smooth (ζ 1, ω 50 rad/s), backlash behind identified actuator");
  EXPECT_EQ(f.panels[0].series[2].label, "online RLS, smooth (ζ 1, ω 50 rad/s), λ 0.999, rate PI");
  EXPECT_EQ(f.panels[0].series[3].label, "online RLS, smooth (ζ 1, ω 50 rad/s), λ 0.999");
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

#include "cablelash/plot/render.hpp"

namespace cablelash::report {
namespace {

const std::string kRoot = CABLELASH_SOURCE_DIR;

/// A run of a sine with a start-up transient: error 30 deg before t = 5 s, 0.1 deg after.
EvaluationInput transient_run() {
  EvaluationInput r;
  r.path = "run.csv";
  r.label = "exact";
  for (int i = 0; i <= 2000; ++i) {
    const double t = 0.01 * i, ud = 10.0 + 5.0 * std::sin(t);
    const double e = t < 5.0 ? 30.0 : 0.1 * std::sin(3.0 * t);
    r.t.push_back(t);
    r.u_d.push_back(ud);
    r.u.push_back(ud - e);
    r.error.push_back(e);
    r.v.push_back(ud);
    r.motor.push_back(ud);
  }
  r.meta = nlohmann::json{{"settle_s", 5.0}};
  return r;
}

TEST(TrackingFigure, StartsAtTheSettleTimeUnlessFromSaysOtherwise) {
  const std::vector<EvaluationInput> runs = {transient_run()};
  const plot::Figure f = tracking_figure(runs);
  ASSERT_FALSE(f.panels.empty());
  ASSERT_FALSE(f.panels[0].series.empty());
  EXPECT_GE(f.panels[0].series[0].x.front(), 5.0);
  for (double y : f.panels[0].series[0].y) EXPECT_LE(std::abs(y), 0.1 + 1e-12);
  EXPECT_NE(f.caption.find("From t = 5"), std::string::npos) << f.caption;
  const plot::Figure all = tracking_figure(runs, 0.0);
  EXPECT_EQ(all.panels[0].series[0].x.front(), 0.0);
  const plot::Figure traj = trajectory_figure(runs.front());
  EXPECT_GE(traj.panels[0].series[0].x.front(), 5.0);
  EXPECT_EQ(trajectory_figure(runs.front(), 0.0).panels[0].series[0].x.front(), 0.0);
}

TEST(InversesFigure, IsDrawnOverTheDataRangeGiven) {
  const ParamsInput p = read_params_input(kRoot + "/data/params/laprotek.json");
  InverseShape shape;
  shape.centre = -4.0;  // a tendon between -7 and -1: the triangle stays there
  shape.amplitude = 3.0;
  shape.range_source = "the log's output range";
  const plot::Figure f = inverses_figure(p, shape);
  // The characteristic panel: command against the desired output u_d on x.
  const auto& ch = f.panels.front().series.front();
  double xlo = INFINITY, xhi = -INFINITY;
  for (double x : ch.x) xlo = std::min(xlo, x), xhi = std::max(xhi, x);
  EXPECT_NEAR(xlo, -7.0, 1e-9);
  EXPECT_NEAR(xhi, -1.0, 1e-9);
  EXPECT_NE(f.caption.find("-7 to -1 deg (the log's output range)"), std::string::npos) << f.caption;
  EXPECT_NE(f.caption.find("Zhou"), std::string::npos);
}

/// Every legend and tick label of a rendered figure lies inside the image.
void expect_inside(const plot::Figure& figure, const std::string& what) {
  const plot::Image img = plot::render(figure);
  const plot::PixelRect frame{0, 0, static_cast<double>(img.width), static_cast<double>(img.height)};
  auto inside = [&](const plot::PixelRect& r) {
    return r.x >= frame.x - 0.5 && r.y >= frame.y - 0.5 && r.x + r.w <= frame.w + 0.5 && r.y + r.h <= frame.h + 0.5;
  };
  for (std::size_t p = 0; p < img.panels.size(); ++p) {
    const plot::PanelLayout& l = img.panels[p];
    if (l.legend.w > 0) {
      EXPECT_TRUE(inside(l.legend)) << what << ": panel " << p << " legend at " << l.legend.x << "," << l.legend.y << " "
                                    << l.legend.w << "x" << l.legend.h << " in " << img.width << "x" << img.height;
    }
    for (std::size_t i = 0; i < l.tick_labels.size(); ++i)
      EXPECT_TRUE(inside(l.tick_labels[i])) << what << ": panel " << p << " tick label '" << l.tick_texts[i] << "'";
  }
}

// Issue 18, figures: at 300 dpi in 1050 x 800 px the text is four times its 100 dpi size
// in the same pixels; the loop figure's legend (its parameter line) ran past the frame's
// right edge. The legend wraps its labels after their commas and shrinks to its panel.
TEST(ReportFigures, LegendsAndLabelsStayInsideAt300DpiAnd1050x800) {
  const ParamsInput p = read_params_input(kRoot + "/data/params/laprotek.json");
  const LogInput log = read_log_input(kRoot + "/data/logs/laprotek.csv", &p);
  const std::vector<EvaluationInput> runs = {transient_run()};
  const std::vector<std::pair<std::string, plot::Figure>> figures = {
      {"loop", loop_figure(log, &p)},       {"residuals", residuals_figure(log, p)},
      {"inverses", inverses_figure(p)},     {"tracking", tracking_figure(runs)},
      {"trajectory", trajectory_figure(runs.front())}, {"motor", motor_figure(runs)}};
  for (auto [name, f] : figures) {
    f.width_px = 1050;
    f.height_px = 800;
    f.dpi = 300;
    expect_inside(f, name + " at 300 dpi, 1050x800");
    f.dpi = 100;
    expect_inside(f, name + " at 100 dpi, 1050x800");
  }
}

}  // namespace
}  // namespace cablelash::report

namespace cablelash::report {
namespace {

TEST(SweepFigure, ErrorsSpanningMoreThanTwoDecadesAreColouredOnALogScale) {
  SweepInput s = two_by_two({0, 0, 0, 0});
  EXPECT_FALSE(sweep_figure(s).panels[0].heatmap->log_colour);  // 0.1 .. 0.4: one decade
  s.max_error = {0.01, 0.5, 2.0, 3.0};                          // 300x: log by default
  const plot::Figure f = sweep_figure(s);
  EXPECT_TRUE(f.panels[0].heatmap->log_colour);
  EXPECT_NE(f.panels[0].heatmap->colour_label.find("log scale"), std::string::npos);
  EXPECT_FALSE(f.panels[1].heatmap->log_colour);                // RMS 0.01 .. 0.04
  EXPECT_FALSE(sweep_figure(s, "lin").panels[0].heatmap->log_colour);
  EXPECT_TRUE(sweep_figure(s, "log").panels[1].heatmap->log_colour);
  EXPECT_THROW((void)sweep_figure(s, "cubic"), UsageError);
}

}  // namespace
}  // namespace cablelash::report

namespace cablelash::report {
namespace {

// Every candidate identify recorded is simulated on the log: the PI the log was made from
// leaves nothing, the backlash its rms computed by the fixture's own recursion; the chosen
// model is drawn first. The weights figure has a stem and an error bar per operator.
TEST(ModelFigures, EachRecordedModelIsScoredOnTheLogAndThePiWeightsAreStems) {
  const auto dir = std::filesystem::temp_directory_path() / "cablelash_report_model_figures";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const test::PiFixture f = test::write_pi_fixture(dir);
  const ParamsInput p = read_params_input(f.params.string());
  ASSERT_TRUE(p.pi());
  const LogInput log = read_log_input(f.log.string(), &p);
  std::vector<std::pair<std::string, double>> rms;
  const plot::Figure loops = model_loops_figure(log, p, &rms);
  ASSERT_EQ(rms.size(), 2u);
  EXPECT_EQ(rms[0].first, "backlash (batch)");
  EXPECT_NEAR(rms[0].second, f.backlash_rms, 1e-9 * f.backlash_rms);
  EXPECT_EQ(rms[1].first, "pi (3 operators)");
  EXPECT_LT(rms[1].second, 1e-9);
  const auto& series = loops.panels.at(0).series;
  ASSERT_EQ(series.size(), 3u);  // measured, then the chosen PI, then the backlash
  EXPECT_EQ(series[0].label, "measured");
  EXPECT_NE(series[1].label.find("pi (3 operators)"), std::string::npos);
  EXPECT_NE(series[1].label.find("(chosen)"), std::string::npos);
  EXPECT_NE(series[2].label.find("backlash (batch)"), std::string::npos);

  const plot::Figure w = pi_weights_figure(p);
  const auto& ws = w.panels.at(0).series;
  ASSERT_EQ(ws.size(), 3u);  // stems, tops, error bars
  EXPECT_EQ(ws[0].x.size(), 3u * 3u);  // (r, r, NaN) per operator
  EXPECT_EQ(ws[1].y, f.weights);
  EXPECT_EQ(ws[2].y.size(), 3u * 3u);
  EXPECT_NEAR(ws[2].y[1] - ws[2].y[0], 2 * 0.01, 1e-12);  // w ± its standard error
  EXPECT_NE(w.caption.find("3.8"), std::string::npos);  // g + Σ w = 0.3 + 3.5
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace cablelash::report
