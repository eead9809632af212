// The figure builders: what they put in a Figure, from data whose answer is known.
#include "cablelash/plot/figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "cablelash/core/error.hpp"
#include "cablelash/plot/render.hpp"

using namespace cablelash;
using namespace cablelash::plot;

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}

TEST(Figures, HistogramCountsEveryFiniteValueOnce) {
  const Histogram h = histogram({0.0, 0.1, 0.2, 0.9, 1.0, kNaN, 0.55}, 4);
  ASSERT_EQ(h.edges.size(), 5u);
  EXPECT_DOUBLE_EQ(h.edges.front(), 0.0);
  EXPECT_DOUBLE_EQ(h.edges.back(), 1.0);
  // Bins [0, .25) [.25, .5) [.5, .75) [.75, 1]: 3, 0, 1, 2.
  EXPECT_EQ(h.counts, (std::vector<double>{3, 0, 1, 2}));
  const Histogram automatic = histogram(std::vector<double>(1000, 2.0));
  double total = 0;
  for (double c : automatic.counts) total += c;
  EXPECT_EQ(total, 1000.0);
  EXPECT_GE(automatic.counts.size(), 10u);
}

TEST(Figures, TheLoopSplitsMovingSamplesAndDrawsTheBandEdgesOfB) {
  // B with m = 2, c_r = 1, c_l = -1 over a triangle input: the band edges are
  // u = 2 (v - 1) and u = 2 (v + 1).
  LoopData d;
  const BacklashParams b{2.0, 1.0, -1.0};
  for (int i = 0; i < 400; ++i) d.v.push_back(i < 200 ? i * 0.05 : (400 - i) * 0.05);
  d.u = apply_backlash(b, d.v);
  for (std::size_t i = 0; i < d.v.size(); ++i) d.motion.push_back(i == 0 ? 0 : (d.u[i] > d.u[i - 1] ? 1 : (d.u[i] < d.u[i - 1] ? -1 : 0)));
  d.params = b;
  const Figure f = backlash_loop_figure(d);
  ASSERT_EQ(f.panels.size(), 1u);
  const Panel& p = f.panels[0];
  ASSERT_EQ(p.series.size(), 5u);  // all, up, down, right edge, left edge
  EXPECT_EQ(p.series[1].label, "moving up");
  EXPECT_EQ(p.series[2].label, "moving down");
  std::size_t up = 0, down = 0;
  for (auto m : d.motion) (m > 0 ? up : (m < 0 ? down : up)) += m != 0 ? 1 : 0;
  EXPECT_EQ(p.series[1].x.size(), up);
  EXPECT_EQ(p.series[2].x.size(), down);
  for (std::size_t k : {3u, 4u}) {
    const Series& e = p.series[k];
    const double offset = k == 3 ? b.c_r : b.c_l;
    for (std::size_t i = 0; i < e.x.size(); ++i) EXPECT_NEAR(e.y[i], b.m * (e.x[i] - offset), 1e-12);
  }
  EXPECT_NE(p.series[3].label.find("c_r = 1"), std::string::npos);
  d.motion.pop_back();
  EXPECT_THROW((void)backlash_loop_figure(d), DataError);
}

TEST(Figures, TrackingErrorHasAZoomPanelFramedOnTheDirectionChange) {
  TrackingData d;
  std::vector<double> t, e;
  for (int i = 0; i <= 1000; ++i) {
    t.push_back(i * 0.01);
    e.push_back(std::fabs(t.back() - 5.0) < 0.2 ? 1.0 : 0.1 * std::sin(t.back()));
  }
  d.errors.push_back({"exact", t, e});
  d.errors.push_back({"smooth", t, std::vector<double>(t.size(), 0.05)});
  d.errors.push_back({"none", t, std::vector<double>(t.size(), 9.0)});  // off the zoom's scale
  d.zoom_centre = 5.0;
  d.zoom_half_width = 0.5;
  const Figure f = tracking_error_figure(d);
  ASSERT_EQ(f.panels.size(), 2u);
  const Panel& zoom = f.panels[1];
  EXPECT_DOUBLE_EQ(*zoom.x.lo, 4.5);
  EXPECT_DOUBLE_EQ(*zoom.x.hi, 5.5);
  // y fits the data inside the window: 1.0 at most, sin(4.5..5.5) * 0.1 at least.
  EXPECT_GT(*zoom.y.hi, 1.0);
  EXPECT_LT(*zoom.y.hi, 1.2);
  EXPECT_LT(*zoom.y.lo, 0.1 * std::sin(4.8));
  ASSERT_EQ(f.panels[0].regions.size(), 1u);
  EXPECT_DOUBLE_EQ(f.panels[0].regions[0].x0, 4.5);
  // Inverses keep their styles: exact vermillion dashed, smooth blue dash-dot.
  EXPECT_EQ(f.panels[0].series[0].colour, palette(4));
  EXPECT_EQ(f.panels[0].series[0].style, LineStyle::dashed);
  EXPECT_EQ(f.panels[0].series[1].style, LineStyle::dash_dot);
  const Image img = render(f);
  EXPECT_EQ(img.panels.size(), 2u);
}

TEST(Figures, SweepHeatmapsMarkTheActuatorLimitBetweenCells) {
  // 2 ζ × 3 ω, log spacing, the top-right cells saturated: the boundary is the edge
  // between ω = 20 and 40 (at sqrt(800)) for the top row, and the edge between the rows
  // (at sqrt(0.5 * 1)) under ω = 40.
  SweepGridData d;
  d.zeta = {0.5, 1.0};
  d.omega = {10, 20, 40};
  d.max_error = {3, 2, 1, 2, 1, 0.5};
  d.rms_error = {1, 1, 1, 1, 1, 1};
  d.saturated = {0, 0, 0, 0, 0, 1};
  d.log_zeta = d.log_omega = true;
  d.best = SweepPointMark{1.0, 40};
  d.caption = "none 2 deg";
  const Figure f = sweep_heatmap_figure(d);
  ASSERT_EQ(f.panels.size(), 2u);
  EXPECT_EQ(f.caption, "none 2 deg");
  const Panel& p = f.panels[0];
  ASSERT_TRUE(p.heatmap.has_value());
  EXPECT_TRUE(p.x.log);
  ASSERT_EQ(p.series.size(), 2u);  // white under black dashes
  EXPECT_EQ(p.series[1].label, "actuator limit (torque)");
  ASSERT_EQ(p.series[1].x.size(), p.series[0].x.size());
  for (std::size_t i = 0; i < p.series[0].x.size(); ++i)  // the same path (NaN breaks included)
    EXPECT_TRUE(p.series[1].x[i] == p.series[0].x[i] || (std::isnan(p.series[1].x[i]) && std::isnan(p.series[0].x[i])));
  const Series& b = p.series[0];
  ASSERT_EQ(b.x.size(), 6u);  // two segments, each (a, b, NaN)
  // Row ζ = 0.5 first: the horizontal edge under the saturated cell, from sqrt(20·40) to
  // the outer edge 40·sqrt(2); then the vertical edge in row ζ = 1 at sqrt(20·40).
  EXPECT_NEAR(b.x[0], std::sqrt(800.0), 1e-9);
  EXPECT_NEAR(b.x[1], 40 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(b.y[0], std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(b.y[1], std::sqrt(0.5), 1e-9);
  EXPECT_TRUE(std::isnan(b.x[2]));
  EXPECT_NEAR(b.x[3], std::sqrt(800.0), 1e-9);
  EXPECT_NEAR(b.x[4], std::sqrt(800.0), 1e-9);
  EXPECT_NEAR(b.y[3], std::sqrt(0.5), 1e-9);
  EXPECT_NEAR(b.y[4], std::sqrt(2.0), 1e-9);
  ASSERT_EQ(p.markers.size(), 1u);
  EXPECT_DOUBLE_EQ(p.markers[0].x[0], 40);
  d.rms_error.pop_back();
  EXPECT_THROW((void)sweep_heatmap_figure(d), DataError);
}

TEST(Figures, TrajectoryPutsTheErrorOnTheRightAxis) {
  TrajectoryData d{{0, 1, 2}, {0, 1, 0}, {0, 0.9, 0.1}, "deg", "t"};
  const Figure f = trajectory_figure(d);
  const Series& e = f.panels[0].series[2];
  EXPECT_TRUE(e.secondary_y);
  EXPECT_NEAR(e.y[1], 0.1, 1e-12);
  EXPECT_NEAR(e.y[2], -0.1, 1e-12);
  const Image img = render(f);
  EXPECT_TRUE(img.panels[0].has_y2);
}

TEST(Figures, RlsBandsAreTwoSigmaWide) {
  RlsTraceData d;
  d.t = {0, 1, 2};
  d.m = {1, 1, 1};
  d.c_r = {2, 2, 2};
  d.c_l = {-2, -2, -2};
  d.covariance_trace = {10, 1, 0.1};
  d.sd_m = {0.1, 0.1, 0.1};
  d.sd_c_r = {0.2, 0.2, 0.2};
  d.sd_c_l = {0.3, 0.3, 0.3};
  const Figure f = rls_trace_figure(d);
  ASSERT_EQ(f.panels.size(), 3u);
  ASSERT_EQ(f.panels[0].bands.size(), 1u);
  EXPECT_DOUBLE_EQ(f.panels[0].bands[0].lo[0], 0.8);
  EXPECT_DOUBLE_EQ(f.panels[0].bands[0].hi[0], 1.2);
  EXPECT_DOUBLE_EQ(f.panels[1].bands[1].lo[2], -2.6);
  EXPECT_TRUE(f.panels[2].y.log);
  d.sd_m.clear();
  EXPECT_TRUE(rls_trace_figure(d).panels[0].bands.empty());
}

namespace {
/// Two runs over 0..10 s and estimates every second; the first two estimates held (warm-up).
AdaptiveRunData adaptive_data() {
  AdaptiveRunData d;
  NamedSeries none{"none", {}, {}}, rls{"online RLS, smooth", {}, {}};
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.1 * i;
    none.x.push_back(t);
    none.y.push_back(20.0 * std::sin(t));
    rls.x.push_back(t);
    rls.y.push_back(t < 2 ? 20.0 * std::sin(t) : 0.5 * std::sin(t));
  }
  d.errors = {none, rls};
  AdaptiveEstimates e;
  for (int i = 0; i <= 10; ++i) {
    e.t.push_back(i);
    e.m.push_back(i < 2 ? 1.0 : 0.9);
    e.c_r.push_back(i < 2 ? 0.0 : 18.0 - 0.5 * i);
    e.c_l.push_back(i < 2 ? 0.0 : -16.0 + 0.4 * i);
    // The RLS's 2σ while it has seen little is huge; it does not set the axes.
    e.m_2sigma.push_back(i < 2 ? 100.0 : 0.01);
    e.c_r_2sigma.push_back(i < 2 ? 5e4 : 0.5);
    e.c_l_2sigma.push_back(i < 2 ? 5e4 : 0.25);
    e.accepted.push_back(i < 2 ? 0 : 1);
  }
  d.estimates = e;
  d.reference = BacklashParams{0.87, 19.0, -16.5};
  return d;
}
}  // namespace

TEST(Figures, TheAdaptiveFigureDrawsEachRunsErrorAndTheEstimatesOnOneTimeAxis) {
  const AdaptiveRunData d = adaptive_data();
  const Figure f = adaptive_figure(d);
  ASSERT_EQ(f.panels.size(), 3u);
  const Panel &pe = f.panels[0], &pc = f.panels[1], &pm = f.panels[2];
  ASSERT_EQ(pe.series.size(), 2u);
  EXPECT_EQ(pe.series[0].label, "none");
  EXPECT_EQ(pe.series[1].label, "online RLS, smooth");
  EXPECT_EQ(pe.series[1].y, d.errors[1].y);
  EXPECT_NE(pe.series[0].colour, pe.series[1].colour);
  EXPECT_NE(pe.y.label.find("[deg]"), std::string::npos);
  // The estimate panels share the error panel's time axis: 0..10 s.
  for (const Panel* p : {&pe, &pc, &pm}) {
    ASSERT_TRUE(p->x.lo && p->x.hi);
    EXPECT_DOUBLE_EQ(*p->x.lo, 0.0);
    EXPECT_DOUBLE_EQ(*p->x.hi, 10.0);
  }
  ASSERT_EQ(pc.series.size(), 2u);
  EXPECT_EQ(pc.series[0].y, d.estimates->c_r);
  EXPECT_EQ(pc.series[1].y, d.estimates->c_l);
  EXPECT_EQ(pm.series.at(0).y, d.estimates->m);
  // Bands: c_r ± 2σ where RLS drove the inverse, gaps where the estimate was held.
  ASSERT_EQ(pc.bands.size(), 2u);
  EXPECT_TRUE(std::isnan(pc.bands[0].lo[1]) && std::isnan(pc.bands[0].hi[1]));
  EXPECT_DOUBLE_EQ(pc.bands[0].lo[4], 16.0 - 0.5);
  EXPECT_DOUBLE_EQ(pc.bands[1].hi[4], -14.4 + 0.25);
  EXPECT_DOUBLE_EQ(pm.bands.at(0).lo[10], 0.9 - 0.01);
  // The offsets' axis spans the estimates and the reference (−16.5 .. 19), not the held 2σ.
  ASSERT_TRUE(pc.y.lo && pc.y.hi);
  EXPECT_LT(*pc.y.lo, -16.5);
  EXPECT_GT(*pc.y.hi, 19.0);
  EXPECT_LT(*pc.y.hi, 25.0);
  ASSERT_TRUE(pm.y.lo && pm.y.hi);
  EXPECT_LT(*pm.y.lo, 0.87);
  EXPECT_GT(*pm.y.hi, 1.0);
  EXPECT_LT(*pm.y.hi, 1.1);
  // The fixed inverse's B as dotted lines.
  ASSERT_EQ(pc.lines.size(), 2u);
  EXPECT_DOUBLE_EQ(pc.lines[0].value, 19.0);
  EXPECT_DOUBLE_EQ(pc.lines[1].value, -16.5);
  EXPECT_DOUBLE_EQ(pm.lines.at(0).value, 0.87);
  EXPECT_NE(pc.lines[0].label.find("c_r 19"), std::string::npos) << pc.lines[0].label;
  EXPECT_NO_THROW(f.validate());
}

TEST(Figures, TheAdaptiveFigureWithoutEstimatesIsTheErrorPanel) {
  AdaptiveRunData d = adaptive_data();
  d.estimates.reset();
  const Figure f = adaptive_figure(d);
  ASSERT_EQ(f.panels.size(), 1u);
  EXPECT_EQ(f.panels[0].series.size(), 2u);
  AdaptiveRunData no_bands = adaptive_data();
  no_bands.estimates->m_2sigma.clear();
  no_bands.estimates->c_r_2sigma.clear();
  no_bands.estimates->c_l_2sigma.clear();
  EXPECT_TRUE(adaptive_figure(no_bands).panels[1].bands.empty());
}

TEST(Figures, TheAdaptiveFigureOfAPiDrawsEachWeightByItsThresholdThenGAndD) {
  // A PI inverse's estimates (evaluate --adaptive rls of a PI params file): r = 1, 3, 6 deg.
  AdaptiveRunData d = adaptive_data();
  AdaptiveEstimates e;
  e.thresholds = {1.0, 3.0, 6.0};
  e.w.assign(3, {});
  e.w_2sigma.assign(3, {});
  for (int i = 0; i <= 10; ++i) {
    e.t.push_back(i);
    for (std::size_t k = 0; k < 3; ++k) {
      e.w[k].push_back(0.1 * static_cast<double>(k + 1) + 0.01 * i);
      e.w_2sigma[k].push_back(0.02);
    }
    e.g.push_back(0.25 - 0.01 * i);
    e.d.push_back(0.05 * i);
    e.g_2sigma.push_back(i < 2 ? 10.0 : 0.01);
    e.d_2sigma.push_back(i < 2 ? 10.0 : 0.02);
    e.accepted.push_back(i < 2 ? 0 : 1);
  }
  d.estimates = e;
  d.reference.reset();
  const Figure f = adaptive_figure(d);
  ASSERT_EQ(f.panels.size(), 4u);
  const Panel &pw = f.panels[1], &pg = f.panels[2], &pd = f.panels[3];
  ASSERT_EQ(pw.series.size(), 3u);
  EXPECT_EQ(pw.series[0].label, "w_1 (r_1 1 deg)");
  EXPECT_EQ(pw.series[2].label, "w_3 (r_3 6 deg)");
  EXPECT_EQ(pw.series[1].y, e.w[1]);
  EXPECT_NE(pw.series[0].colour, pw.series[1].colour);
  EXPECT_EQ(pw.y.label, "weight [deg/deg]");
  EXPECT_EQ(pg.series.at(0).y, e.g);
  EXPECT_EQ(pg.y.label, "g [deg/deg]");
  EXPECT_EQ(pd.series.at(0).y, e.d);
  EXPECT_NE(pd.y.label.find("[deg]"), std::string::npos) << pd.y.label;
  // Bands on g and d where RLS drove the inverse; the axes from the estimates, not the 2σ.
  ASSERT_EQ(pg.bands.size(), 1u);
  EXPECT_TRUE(std::isnan(pg.bands[0].lo[1]));
  EXPECT_DOUBLE_EQ(pg.bands[0].hi[5], 0.20 + 0.01);
  ASSERT_TRUE(pd.y.hi);
  EXPECT_LT(*pd.y.hi, 1.0);
  for (const Panel* p : {&pw, &pg, &pd}) {
    ASSERT_TRUE(p->x.lo && p->x.hi);
    EXPECT_DOUBLE_EQ(*p->x.hi, 10.0);
  }
  EXPECT_NO_THROW(f.validate());
  // Weights for other thresholds, a short series: named.
  AdaptiveRunData bad = d;
  bad.estimates->thresholds.pop_back();
  EXPECT_THROW((void)adaptive_figure(bad), DataError);
  bad = d;
  bad.estimates->w[2].pop_back();
  try {
    (void)adaptive_figure(bad);
    ADD_FAILURE() << "a short w_3 was drawn";
  } catch (const DataError& err) {
    EXPECT_NE(std::string(err.what()).find("w_3 has 10 values for 11 times"), std::string::npos) << err.what();
  }
}

TEST(Figures, TheAdaptiveFigureRefusesMismatchedLengthsNamingWhat) {
  auto message = [](const AdaptiveRunData& d) {
    try {
      (void)adaptive_figure(d);
    } catch (const DataError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  AdaptiveRunData d = adaptive_data();
  d.errors[1].y.pop_back();
  EXPECT_NE(message(d).find("run \"online RLS, smooth\" has 101 times and 100 errors"), std::string::npos) << message(d);
  d = adaptive_data();
  d.estimates->c_l.pop_back();
  EXPECT_NE(message(d).find("t, m, c_r, c_l have 11, 11, 11, 10 values"), std::string::npos) << message(d);
  d = adaptive_data();
  d.estimates->c_r_2sigma.pop_back();
  EXPECT_NE(message(d).find("c_r_2sigma"), std::string::npos) << message(d);
  d = adaptive_data();
  d.estimates->accepted.pop_back();
  EXPECT_NE(message(d).find("10 accepted flags for 11 times"), std::string::npos) << message(d);
  d = adaptive_data();
  d.errors.clear();
  EXPECT_NE(message(d).find("no runs"), std::string::npos) << message(d);
}

// validate --cross's matrix: 2 fits (rows) × 3 scored logs (columns), the first row on
// top, each value in its cell, the diagonal framed where the names agree, viridis from the
// smallest (dark) to the largest (yellow) value.
TEST(Figures, TheCrossMatrixPutsTheFirstFitOnTopWithEachRmsInItsCell) {
  CrossMatrixData d;
  d.fitted_on = {"a", "b"};
  d.scored_on = {"a", "b", "c"};
  d.rms = {1.0, 2.5, 3.0,    // fitted on a
           2.0, 1.25, 4.0};  // fitted on b
  d.unit = "deg";
  d.colour_scale = "lin";
  const Figure f = cross_validation_figure(d);
  ASSERT_EQ(f.panels.size(), 1u);
  const Panel& p = f.panels[0];
  ASSERT_TRUE(p.heatmap.has_value());
  EXPECT_EQ(p.x.categories, (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(p.y.categories, (std::vector<std::string>{"b", "a"}));  // from the bottom: a on top
  // Heatmap rows from the bottom: b's row, then a's.
  EXPECT_EQ(p.heatmap->values, (std::vector<double>{2.0, 1.25, 4.0, 1.0, 2.5, 3.0}));
  EXPECT_EQ(p.heatmap->cell_texts, (std::vector<std::string>{"2.00", "1.25", "4.00", "1.00", "2.50", "3.00"}));
  EXPECT_NE(p.heatmap->colour_label.find("[deg]"), std::string::npos);
  ASSERT_EQ(p.series.size(), 1u);
  EXPECT_EQ(p.series[0].x.size(), 2u * 6u);  // two framed diagonal cells: (a, a) and (b, b)

  const Image img = render(f);
  EXPECT_EQ(img.width, f.width_px);
  EXPECT_EQ(img.height, f.height_px);
  const PanelLayout& L = img.panels.at(0);
  for (const char* name : {"a", "b", "c"})
    EXPECT_NE(std::find(L.tick_texts.begin(), L.tick_texts.end(), name), L.tick_texts.end()) << name;
  EXPECT_EQ(L.cell_texts.size(), 6u);
  // A cell's colour a quarter of a cell off its centre (clear of its text and frame).
  auto cell = [&](double x, double y) {
    const double dx = 0.25 * (L.px(1.0) - L.px(0.0));
    return img.at(static_cast<int>(L.px(x) + dx), static_cast<int>(L.py(y) + 0.3 * dx));
  };
  const Colour lowest = cell(0, 1), highest = cell(2, 0);  // (a, a) = 1.0 and (b, c) = 4.0
  EXPECT_LT(lowest.g, 40);    // viridis starts dark purple (68, 1, 84)
  EXPECT_GT(highest.g, 200);  // and ends yellow (253, 231, 37)
  EXPECT_GT(highest.r, 200);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 3; ++x) {
      const Colour c = cell(x, y);
      EXPECT_FALSE(c.r == 255 && c.g == 255 && c.b == 255) << "cell " << x << "," << y << " not drawn";
    }
  d.rms.pop_back();
  EXPECT_THROW((void)cross_validation_figure(d), DataError);
}
