// The colour map (viridis) and what is drawn with it: heatmap cells, their texts, the colour bar.
#include "cablelash/plot/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/plot/ticks.hpp"
#include "canvas.hpp"
#include "render_parts.hpp"

namespace cablelash::plot {

using namespace render_detail;

namespace render_detail {

/// The viridis colour for f in [0, 1], from OpenCV's own map.
const std::array<Colour, 256>& viridis() {
  static const std::array<Colour, 256> lut = [] {
    cv::Mat ramp(1, 256, CV_8UC1);
    for (int i = 0; i < 256; ++i) ramp.at<std::uint8_t>(0, i) = static_cast<std::uint8_t>(i);
    cv::Mat coloured;
    cv::applyColorMap(ramp, coloured, cv::COLORMAP_VIRIDIS);
    std::array<Colour, 256> out{};
    for (int i = 0; i < 256; ++i) {
      const auto p = coloured.at<cv::Vec3b>(0, i);
      out[static_cast<std::size_t>(i)] = {p[2], p[1], p[0]};
    }
    return out;
  }();
  return lut;
}

Colour colour_of(double f) {
  if (!std::isfinite(f)) return kMissing;
  const double c = std::clamp(f, 0.0, 1.0);
  return viridis()[static_cast<std::size_t>(std::lround(c * 255.0))];
}

}  // namespace render_detail

void Renderer::draw_heatmap(const Heatmap& h, const PanelLayout& L) {
  const auto ex = cell_edges(h.x, L.x.log), ey = cell_edges(h.y, L.y.log);
  const std::size_t nx = h.x.size();
  for (std::size_t j = 0; j < h.y.size(); ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const double x0 = L.px(ex[i]), x1 = L.px(ex[i + 1]);
      const double y0 = L.py(ey[j + 1]), y1 = L.py(ey[j]);
      canvas_.fill_rect({x0, y0, x1 - x0, y1 - y0}, colour_of(L.colour.fraction(h.values[j * nx + i])));
    }
}

/// Each cell's text at its centre: white on the dark end of viridis, ink on the light end.
void Renderer::draw_cell_texts(const Heatmap& h, PanelLayout& L) {
  const auto ex = cell_edges(h.x, L.x.log), ey = cell_edges(h.y, L.y.log);
  const std::size_t nx = h.x.size();
  for (std::size_t j = 0; j < h.y.size(); ++j)
    for (std::size_t i = 0; i < nx; ++i) {
      const std::string& text = h.cell_texts[j * nx + i];
      if (text.empty()) continue;
      const double f = L.colour.fraction(h.values[j * nx + i]);
      const Colour c = std::isfinite(f) && f < 0.55 ? kWhite : kInk;
      const Pt at{0.5 * (L.px(ex[i]) + L.px(ex[i + 1])), 0.5 * (L.py(ey[j]) + L.py(ey[j + 1]))};
      canvas_.text(text, at, {m_.tick, c, false, HAlign::centre, VAlign::middle, false});
      L.cell_texts.push_back(text);
    }
}

void Renderer::draw_colour_bar(const Heatmap& h, PanelLayout& L, const std::vector<Tick>& ticks, double gap, double width) {
  const PixelRect& R = L.plot;
  L.colour_bar = {std::floor(R.x + R.w + gap) + 0.5, R.y, std::round(width), R.h};
  const PixelRect& B = L.colour_bar;
  const int strips = std::max(2, static_cast<int>(B.h));
  for (int k = 0; k < strips; ++k) {
    const double f0 = static_cast<double>(k) / strips, f1 = static_cast<double>(k + 1) / strips;
    canvas_.fill_rect({B.x, B.y + B.h * (1 - f1), B.w, B.h * (f1 - f0) + 0.5}, colour_of(0.5 * (f0 + f1)));
  }
  canvas_.stroke_rect(B, kAxis, 1.0);
  for (const Tick& t : ticks) {
    const double y = B.y + (1 - L.colour.fraction(t.value)) * B.h;
    const double len = t.major ? m_.tick_len : m_.tick_len * 0.6;
    canvas_.polyline({{B.x + B.w, y}, {B.x + B.w + len, y}}, kAxis, 1.0);
    if (t.label.empty()) continue;
    const PixelRect box = canvas_.text(t.label, {B.x + B.w + m_.tick_len + m_.gap, y},
                                       {m_.tick, kInk, false, HAlign::left, VAlign::middle, false});
    L.tick_labels.push_back(box);
    L.tick_texts.push_back(t.label);
  }
  double cw = 0;
  for (const Tick& t : ticks) cw = std::max(cw, canvas_.text_width(t.label, m_.tick));
  if (!h.colour_label.empty())
    canvas_.text(h.colour_label, {B.x + B.w + m_.tick_len + m_.gap + cw + m_.gap * 1.5, B.y + B.h / 2},
                 {m_.label, kInk, false, HAlign::left, VAlign::middle, true});
}

}  // namespace cablelash::plot
