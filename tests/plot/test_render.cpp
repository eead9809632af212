// Figures from known data, checked on the pixels: where a line of known slope lands
// against the frame the axes draw, tick labels and legend inside their boxes, NaN gaps,
// heatmap colours against viridis' published end colours.
#include "cablelash/plot/render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <png.h>

#include "cablelash/core/error.hpp"

using namespace cablelash::plot;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr Colour kBlue{0, 114, 178};

bool near(Colour a, Colour b, int tol) {
  return std::abs(a.r - b.r) <= tol && std::abs(a.g - b.g) <= tol && std::abs(a.b - b.b) <= tol;
}
bool dark(Colour c) { return c.r < 120 && c.g < 120 && c.b < 120; }

/// Pixels of `img` in `box` for which `pred` holds.
template <typename Pred>
int count_in(const Image& img, const PixelRect& box, Pred pred) {
  int n = 0;
  for (int y = static_cast<int>(std::floor(box.y)); y < static_cast<int>(std::ceil(box.y + box.h)); ++y)
    for (int x = static_cast<int>(std::floor(box.x)); x < static_cast<int>(std::ceil(box.x + box.w)); ++x)
      if (x >= 0 && y >= 0 && x < img.width && y < img.height && pred(img.at(x, y))) ++n;
  return n;
}

/// A one-panel figure with fixed axes and nothing but the given series.
Figure line_figure(std::vector<double> x, std::vector<double> y, double xlo, double xhi, double ylo, double yhi) {
  Figure f;
  f.width_px = 640;
  f.height_px = 480;
  Panel& p = f.panels.emplace_back();
  p.x.lo = xlo;
  p.x.hi = xhi;
  p.y.lo = ylo;
  p.y.hi = yhi;
  p.x.label = "x [s]";
  p.y.label = "y [deg]";
  p.grid = false;
  p.legend = LegendPlace::none;
  p.series.push_back({.x = std::move(x), .y = std::move(y), .label = "line", .colour = kBlue, .width_pt = 0.75});
  return f;
}

/// The frame the axes draw: the first and last rows/columns along the middle of the
/// image whose pixels are the frame's grey (found from the image alone).
struct Frame {
  int left = -1, right = -1, top = -1, bottom = -1;
};
Frame find_frame(const Image& img) {
  Frame fr;
  const Colour axis{70, 70, 70};
  const int my = img.height / 2, mx = img.width / 2;
  for (int x = 0; x < img.width; ++x)
    if (near(img.at(x, my), axis, 30) && near(img.at(x, my - 20), axis, 30)) {
      if (fr.left < 0) fr.left = x;
      fr.right = x;
    }
  for (int y = 0; y < img.height; ++y)
    if (near(img.at(mx, y), axis, 30) && near(img.at(mx - 20, y), axis, 30)) {
      if (fr.top < 0) fr.top = y;
      fr.bottom = y;
    }
  return fr;
}

/// PNG width and height from the IHDR chunk (bytes 16..23, big-endian).
std::pair<int, int> png_size(const std::vector<std::uint8_t>& png) {
  auto be = [&](std::size_t i) { return (png[i] << 24) | (png[i + 1] << 16) | (png[i + 2] << 8) | png[i + 3]; };
  return {be(16), be(20)};
}

}  // namespace

TEST(Render, ImageAndPngHaveTheRequestedSize) {
  Figure f = line_figure({0, 1}, {0, 1}, 0, 1, 0, 1);
  f.width_px = 731;
  f.height_px = 389;
  const Image img = render(f);
  EXPECT_EQ(img.width, 731);
  EXPECT_EQ(img.height, 389);
  EXPECT_EQ(img.rgb.size(), 731u * 389u * 3u);
  EXPECT_EQ(img.at(2, 2), (Colour{255, 255, 255}));  // white background
  const auto png = encode_png(img);
  ASSERT_GT(png.size(), 24u);
  EXPECT_EQ(png[1], 'P');
  EXPECT_EQ(png[2], 'N');
  EXPECT_EQ(png[3], 'G');
  EXPECT_EQ(png_size(png), std::make_pair(731, 389));
}

// The PNG bytes are the rendered pixels, read back by libpng's own decoder (not the
// encoder under test): every byte of a figure with axes, tick labels and a line.
TEST(Render, PngDecodesToTheRenderedPixels) {
  Figure f = line_figure({0, 1, 2, 3}, {0, 3, 1, 2}, 0, 3, 0, 3);
  f.width_px = 517;  // odd: no row padding hides a stride error
  f.height_px = 301;
  const Image img = render(f);
  const std::vector<std::uint8_t> bytes = encode_png(img);
  png_image decoded{};
  decoded.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_memory(&decoded, bytes.data(), bytes.size())) << decoded.message;
  EXPECT_EQ(decoded.width, 517u);
  EXPECT_EQ(decoded.height, 301u);
  decoded.format = PNG_FORMAT_RGB;
  std::vector<std::uint8_t> pixels(PNG_IMAGE_SIZE(decoded));
  ASSERT_TRUE(png_image_finish_read(&decoded, nullptr, pixels.data(), 0, nullptr)) << decoded.message;
  EXPECT_EQ(pixels, img.rgb);
  EXPECT_GT(std::count(img.rgb.begin(), img.rgb.end(), std::uint8_t{255}), 0);  // not all one colour
  EXPECT_LT(std::count(img.rgb.begin(), img.rgb.end(), std::uint8_t{255}), static_cast<long>(img.rgb.size()));
}

TEST(Render, PngOfAMalformedImageIsRefused) {
  Image bad;
  bad.width = 10;
  bad.height = 10;
  bad.rgb.assign(10 * 10 * 3 - 1, 0);
  EXPECT_THROW((void)encode_png(bad), cablelash::SolverError);
}

TEST(Render, ALineOfKnownSlopeLiesWhereTheAxesSay) {
  // y = 2 x + 1 on x in [0, 10], axes x [0, 10], y [0, 25]: the frame's edges are the
  // axis limits, so the line's pixel row in each column follows from the frame alone.
  std::vector<double> x, y;
  for (int i = 0; i <= 1000; ++i) {
    x.push_back(i * 0.01);
    y.push_back(2 * x.back() + 1);
  }
  const Image img = render(line_figure(x, y, 0, 10, 0, 25));
  const Frame fr = find_frame(img);
  ASSERT_GT(fr.left, 0);
  ASSERT_GT(fr.right, fr.left + 100);
  ASSERT_GT(fr.bottom, fr.top + 100);
  // The layout the renderer reports agrees with the frame found in the pixels.
  const PanelLayout& L = img.panels.at(0);
  EXPECT_NEAR(L.plot.x, fr.left + 0.5, 1.0);
  EXPECT_NEAR(L.plot.x + L.plot.w, fr.right + 0.5, 1.0);
  EXPECT_NEAR(L.plot.y, fr.top + 0.5, 1.0);
  EXPECT_NEAR(L.plot.y + L.plot.h, fr.bottom + 0.5, 1.0);
  int checked = 0;
  for (int col = fr.left + 10; col < fr.right - 10; col += 7) {
    // Data x at this pixel column's centre, from the frame: left edge x = 0, right x = 10.
    const double xv = 10.0 * (col + 0.5 - (fr.left + 0.5)) / (fr.right - fr.left);
    const double expected_row = (fr.bottom + 0.5) - (2 * xv + 1) / 25.0 * (fr.bottom - fr.top) - 0.5;
    // The ink-weighted centre of the line's blue in this column.
    double weight = 0, sum = 0;
    for (int row = fr.top + 1; row < fr.bottom; ++row) {
      const Colour c = img.at(col, row);
      const double w = (255.0 - c.r) / 255.0;  // blue has r = 0: full weight
      if (c.b > c.r + 40) {
        weight += w;
        sum += w * row;
      }
    }
    ASSERT_GT(weight, 0.3) << "no line in column " << col;
    EXPECT_NEAR(sum / weight, expected_row, 1.0) << "column " << col;
    ++checked;
  }
  EXPECT_GT(checked, 50);
}

TEST(Render, TickLabelsAndLegendAreDrawnInTheirBoxes) {
  Figure f = line_figure({0, 10}, {0, 25}, 0, 10, 0, 25);
  f.panels[0].legend = LegendPlace::upper_left;
  const Image img = render(f);
  const PanelLayout& L = img.panels[0];
  // x ticks 0, 2, ..., 10 (or 0, 2.5, ...) and y ticks: every label has ink in its box.
  ASSERT_GE(L.tick_labels.size(), 8u);
  ASSERT_EQ(L.tick_labels.size(), L.tick_texts.size());
  bool has_zero = false, has_ten = false;
  for (std::size_t i = 0; i < L.tick_labels.size(); ++i) {
    const PixelRect& box = L.tick_labels[i];
    EXPECT_GT(count_in(img, box, dark), 4) << "tick label '" << L.tick_texts[i] << "' has no ink";
    // Outside the plot area.
    EXPECT_FALSE(L.plot.contains(box.x + box.w / 2, box.y + box.h / 2));
    has_zero |= L.tick_texts[i] == "0";
    has_ten |= L.tick_texts[i] == "10";
  }
  EXPECT_TRUE(has_zero);
  EXPECT_TRUE(has_ten);
  // The legend: inside the plot, upper left, with the series' blue swatch and dark text.
  ASSERT_GT(L.legend.w, 0);
  EXPECT_TRUE(L.plot.contains(L.legend.x, L.legend.y));
  EXPECT_LT(L.legend.x, L.plot.x + L.plot.w / 2);
  EXPECT_GT(count_in(img, L.legend, [](Colour c) { return c.b > c.r + 40; }), 5);
  EXPECT_GT(count_in(img, L.legend, dark), 10);
  // Nothing drawn in an empty corner far from legend, ticks and the line.
  const PixelRect empty{L.plot.x + L.plot.w * 0.75, L.plot.y + L.plot.h * 0.7, L.plot.w * 0.2, L.plot.h * 0.25};
  EXPECT_EQ(count_in(img, empty, [](Colour c) { return !(c == Colour{255, 255, 255}); }), 0);
}

TEST(Render, NonFiniteValuesLeaveGaps) {
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) {
    x.push_back(i * 0.1);
    y.push_back((x.back() > 4.0 && x.back() < 6.0) ? kNaN : 1.0);
  }
  y[90] = std::numeric_limits<double>::infinity();
  const Image img = render(line_figure(x, y, 0, 10, 0, 2));
  const PanelLayout& L = img.panels[0];
  auto blue_in_column = [&](double xv) {
    const int col = static_cast<int>(std::floor(L.px(xv)));
    return count_in(img, {static_cast<double>(col), L.plot.y + 1, 1, L.plot.h - 2}, [](Colour c) { return c.b > c.r + 40; });
  };
  EXPECT_GT(blue_in_column(2.0), 0);
  EXPECT_GT(blue_in_column(7.0), 0);
  EXPECT_EQ(blue_in_column(4.5), 0);
  EXPECT_EQ(blue_in_column(5.0), 0);
  EXPECT_EQ(blue_in_column(5.5), 0);
  EXPECT_EQ(blue_in_column(9.0), 0);  // between 8.9 and 9.1 around the infinity
  // The y range from the data ignores NaN and infinity: constant 1 gets ±10 %.
  Figure auto_range_fig = line_figure(x, y, 0, 10, 0, 2);
  auto_range_fig.panels[0].y.lo.reset();
  auto_range_fig.panels[0].y.hi.reset();
  const Image img2 = render(auto_range_fig);
  EXPECT_NEAR(img2.panels[0].y.lo, 0.9, 1e-12);
  EXPECT_NEAR(img2.panels[0].y.hi, 1.1, 1e-12);
}

TEST(Render, HeatmapCellsHaveTheirViridisColour) {
  // 3 x 2 cells valued 0..5: the smallest is viridis(0) = #440154, the largest
  // viridis(1) = #fde725 (the published end colours of matplotlib's viridis); a NaN
  // cell is grey.
  Figure f;
  f.width_px = 700;
  f.height_px = 500;
  Panel& p = f.panels.emplace_back();
  p.heatmap = Heatmap{.x = {10, 20, 40}, .y = {0.5, 1.0}, .values = {0, 1, 2, 3, kNaN, 5},
                      .colour_label = "error [deg]", .log_colour = false, .lo = {}, .hi = {}, .cell_texts = {}};
  p.x.log = true;
  const Image img = render(f);
  const PanelLayout& L = img.panels[0];
  auto centre = [&](double xv, double yv) {
    return img.at(static_cast<int>(std::floor(L.px(xv))), static_cast<int>(std::floor(L.py(yv))));
  };
  EXPECT_TRUE(near(centre(10, 0.5), (Colour{68, 1, 84}), 3)) << int(centre(10, 0.5).r);
  EXPECT_TRUE(near(centre(40, 1.0), (Colour{253, 231, 37}), 3));
  EXPECT_TRUE(near(centre(20, 1.0), (Colour{205, 205, 205}), 1));
  // Cell edges on the log axis are the geometric means: 10 | sqrt(200) | sqrt(800).
  EXPECT_NEAR(L.x.lo, 10 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(L.x.hi, 40 * std::sqrt(2.0), 1e-9);
  ASSERT_GT(L.colour_bar.w, 0);
  EXPECT_DOUBLE_EQ(L.colour.lo, 0.0);
  EXPECT_DOUBLE_EQ(L.colour.hi, 5.0);
  // The colour bar runs from viridis(0) at the bottom to viridis(1) at the top.
  const int cx = static_cast<int>(L.colour_bar.x + L.colour_bar.w / 2);
  EXPECT_TRUE(near(img.at(cx, static_cast<int>(L.colour_bar.y + L.colour_bar.h - 3)), (Colour{68, 1, 84}), 12));
  EXPECT_TRUE(near(img.at(cx, static_cast<int>(L.colour_bar.y + 3)), (Colour{253, 231, 37}), 12));
}

TEST(Render, LogAxisPutsDecadesAtEqualDistances) {
  std::vector<double> x = {0, 1, 2, 3}, y = {1, 10, 100, 1000};
  Figure f = line_figure(x, y, 0, 3, 1, 1000);
  f.panels[0].y.log = true;
  const Image img = render(f);
  const PanelLayout& L = img.panels[0];
  EXPECT_NEAR(L.py(10) - L.py(1), L.py(100) - L.py(10), 1e-9);
  EXPECT_NEAR(L.py(1), L.plot.y + L.plot.h, 1e-9);
  EXPECT_NEAR(L.py(1000), L.plot.y, 1e-9);
  EXPECT_TRUE(std::isnan(L.py(-1)));
  std::vector<std::string> labels = L.tick_texts;
  for (const char* want : {"1", "10", "100", "1000"})
    EXPECT_NE(std::find(labels.begin(), labels.end(), want), labels.end()) << want;
}

TEST(Render, TenMillionPointsAreDecimatedWithAnExactEnvelope) {
  // A slow sine with a fast ±1 square on top: per pixel column the drawn ink must reach
  // the column's true min and max (the square's envelope), not an aliased sample.
  const std::size_t n = 10'000'000;
  std::vector<double> x(n), y(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = static_cast<double>(i) / static_cast<double>(n);
    y[i] = 5 * std::sin(2 * M_PI * x[i]) + ((i / 7) % 2 == 0 ? 1.0 : -1.0);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const Image img = render(line_figure(x, y, 0, 1, -7, 7));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("render_seconds", std::to_string(seconds));
  const PanelLayout& L = img.panels[0];
  for (double xv : {0.1, 0.25, 0.6, 0.9}) {
    const int col = static_cast<int>(std::floor(L.px(xv)));
    int top = -1, bottom = -1;
    for (int row = static_cast<int>(L.plot.y) + 1; row < static_cast<int>(L.plot.y + L.plot.h); ++row)
      if (img.at(col, row).b > img.at(col, row).r + 60) {
        if (top < 0) top = row;
        bottom = row;
      }
    // The column's data extremes, from the data: samples whose x falls in the column.
    double hi = -1e9, lo = 1e9;
    const double x0 = (col - L.plot.x) / L.plot.w, x1 = (col + 1 - L.plot.x) / L.plot.w;
    for (auto i = static_cast<std::size_t>(std::max(0.0, x0 * n)); i < n && x[i] < x1; ++i)
      if (x[i] >= x0) {
        hi = std::max(hi, y[i]);
        lo = std::min(lo, y[i]);
      }
    // Ink reaches the extreme rows (anti-aliasing adds at most a pixel beyond).
    EXPECT_NEAR(top, L.py(hi), 1.5) << "x " << xv;
    EXPECT_NEAR(bottom, L.py(lo), 1.5) << "x " << xv;
  }
}

TEST(Render, ConstantSeriesGetASensibleRange) {
  Figure f = line_figure({0, 1, 2}, {5, 5, 5}, 0, 2, 0, 1);
  f.panels[0].y.lo.reset();
  f.panels[0].y.hi.reset();
  const Image img = render(f);
  EXPECT_DOUBLE_EQ(img.panels[0].y.lo, 4.5);
  EXPECT_DOUBLE_EQ(img.panels[0].y.hi, 5.5);
  EXPECT_NEAR(img.panels[0].py(5), img.panels[0].plot.y + img.panels[0].plot.h / 2, 1e-9);
}

TEST(Render, WithoutTheFontItFallsBackToHersheyAndSaysSo) {
  Figure f = line_figure({0, 10}, {0, 25}, 0, 10, 0, 25);
  f.font_dir = "/nonexistent/fonts";
  f.title = "ζ = 1, ω = 50 rad/s, ±2σ";
  testing::internal::CaptureStderr();
  const Image img = render(f);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_FALSE(img.freetype);
  EXPECT_NE(err.find("/nonexistent/fonts/DejaVuSans.ttf not found"), std::string::npos) << err;
  EXPECT_NE(err.find("Hershey"), std::string::npos);
  for (std::size_t i = 0; i < img.panels[0].tick_labels.size(); ++i)
    EXPECT_GT(count_in(img, img.panels[0].tick_labels[i], dark), 3) << img.panels[0].tick_texts[i];
  const Image with_font = render(line_figure({0, 10}, {0, 25}, 0, 10, 0, 25));
  EXPECT_TRUE(with_font.freetype);
}

TEST(Render, DpiScalesTextAndMargins) {
  Figure f = line_figure({0, 10}, {0, 25}, 0, 10, 0, 25);
  const Image a = render(f);
  f.dpi = 200;
  f.width_px *= 2;
  f.height_px *= 2;
  const Image b = render(f);
  EXPECT_NEAR(b.panels[0].plot.x, 2 * a.panels[0].plot.x, 6.0);
  EXPECT_NEAR(b.panels[0].tick_labels[0].h, 2 * a.panels[0].tick_labels[0].h, 1.0);
}

TEST(Render, SvgHasTheSameContentAndEscapesText) {
  Figure f = line_figure({0, 5, 10}, {0, 12, 25}, 0, 10, 0, 25);
  f.title = "error <u_d> & \"u\"";
  const std::string svg = render_svg(f);
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_NE(svg.find("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"640\" height=\"480\""), std::string::npos);
  EXPECT_NE(svg.find("error &lt;u_d&gt; &amp; &quot;u&quot;"), std::string::npos);
  EXPECT_EQ(svg.find("<u_d>"), std::string::npos);
  EXPECT_NE(svg.find("stroke=\"#0072b2\""), std::string::npos);  // the series' colour
  EXPECT_NE(svg.find(">10<"), std::string::npos);                 // a tick label
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
}

namespace {
// The plot module writes nothing itself (its bytes go to an OutputSet in lib/io).
void put_file(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}
}  // namespace

TEST(Render, EncodeFigureGivesPngOrSvgByTheFileNamesEnding) {
  const auto dir = std::filesystem::temp_directory_path() / "cablelash_plot_test";
  std::filesystem::create_directories(dir);
  const Figure f = line_figure({0, 1}, {0, 1}, 0, 1, 0, 1);
  put_file(dir / "a.png", encode_figure(f, figure_format_for((dir / "a.png").string(), "-o")));
  put_file(dir / "a.svg", encode_figure(f, figure_format_for((dir / "A.SVG").string(), "-o")));
  std::ifstream png(dir / "a.png", std::ios::binary);
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(png)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 100u);
  EXPECT_EQ(png_size(bytes), std::make_pair(640, 480));
  EXPECT_GT(std::filesystem::file_size(dir / "a.svg"), 500u);
  std::ifstream svg(dir / "a.svg");
  const std::string text((std::istreambuf_iterator<char>(svg)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("<svg"), std::string::npos) << "an .SVG name is SVG, not PNG";
  EXPECT_THROW((void)figure_format_for("x.jpg", "-o"), cablelash::UsageError);
  EXPECT_THROW((void)figure_format_for("x", "-o"), cablelash::UsageError);
  std::filesystem::remove_all(dir);
}

TEST(Render, MalformedFiguresAreDataErrorsNamingTheSeries) {
  Figure f = line_figure({0, 1, 2}, {0, 1}, 0, 1, 0, 1);
  f.panels[0].series[0].label = "motor";
  try {
    (void)render(f);
    FAIL() << "no error";
  } catch (const cablelash::DataError& e) {
    EXPECT_NE(std::string(e.what()).find("series \"motor\" has 3 x and 2 y values"), std::string::npos) << e.what();
  }
  Figure tiny = line_figure({0, 1}, {0, 1}, 0, 1, 0, 1);
  tiny.width_px = 10;
  EXPECT_THROW((void)render(tiny), cablelash::DataError);
  Figure heat;
  heat.panels.emplace_back().heatmap = Heatmap{.x = {1, 2}, .y = {1}, .values = {1}, .colour_label = "",
                                               .log_colour = false, .lo = {}, .hi = {}, .cell_texts = {}};
  EXPECT_THROW((void)render(heat), cablelash::DataError);
}
