#include "cablelash/plot/figure.hpp"

#include <array>
#include <string>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash::plot {

Colour palette(std::size_t index) {
  // Okabe & Ito (2008), "Color Universal Design": distinguishable with every common
  // colour-vision deficiency.
  static constexpr std::array<Colour, 8> colours = {{
      {0, 0, 0},        // black
      {230, 159, 0},    // orange
      {86, 180, 233},   // sky blue
      {0, 158, 115},    // bluish green
      {213, 94, 0},     // vermillion
      {0, 114, 178},    // blue
      {204, 121, 167},  // reddish purple
      {240, 228, 66},   // yellow
  }};
  return colours[index % colours.size()];
}

void Figure::validate() const {
  if (width_px < 64 || height_px < 64 || width_px > 20000 || height_px > 20000)
    throw DataError("figure size must be 64..20000 px each way, got " + std::to_string(width_px) + "x" +
                    std::to_string(height_px));
  if (!(dpi >= 30.0 && dpi <= 1200.0)) throw DataError("figure dpi must be in [30, 1200], got " + message_number(dpi));
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const Panel& panel = panels[p];
    const std::string where = "panel " + std::to_string(p + 1) + (panel.title.empty() ? "" : " (" + panel.title + ")");
    for (const Series& s : panel.series)
      if (s.x.size() != s.y.size())
        throw DataError(where + ": series \"" + s.label + "\" has " + std::to_string(s.x.size()) + " x and " +
                        std::to_string(s.y.size()) + " y values");
    for (const Band& b : panel.bands)
      if (b.x.size() != b.lo.size() || b.x.size() != b.hi.size())
        throw DataError(where + ": band \"" + b.label + "\" has x, lo, hi of different lengths");
    for (const Bars& b : panel.bars)
      if (b.edges.size() != b.heights.size() + 1)
        throw DataError(where + ": bars \"" + b.label + "\" need one more edge than heights, got " +
                        std::to_string(b.edges.size()) + " edges and " + std::to_string(b.heights.size()) + " heights");
    for (const Markers& m : panel.markers)
      if (m.x.size() != m.y.size() || (!m.texts.empty() && m.texts.size() != m.x.size()))
        throw DataError(where + ": markers \"" + m.label + "\" have x, y (and texts) of different lengths");
    if (panel.heatmap) {
      const Heatmap& h = *panel.heatmap;
      if (h.x.empty() || h.y.empty() || h.values.size() != h.x.size() * h.y.size())
        throw DataError(where + ": heatmap needs nx * ny values, got " + std::to_string(h.values.size()) + " for " +
                        std::to_string(h.x.size()) + " x " + std::to_string(h.y.size()));
      for (std::size_t i = 1; i < h.x.size(); ++i)
        if (!(h.x[i] > h.x[i - 1])) throw DataError(where + ": heatmap x centres must increase");
      for (std::size_t i = 1; i < h.y.size(); ++i)
        if (!(h.y[i] > h.y[i - 1])) throw DataError(where + ": heatmap y centres must increase");
      if (!h.cell_texts.empty() && h.cell_texts.size() != h.values.size())
        throw DataError(where + ": heatmap needs a cell text per value, got " + std::to_string(h.cell_texts.size()) +
                        " for " + std::to_string(h.values.size()));
    }
    if (panel.place) {
      const auto& q = *panel.place;
      if (!(q[0] >= 0 && q[1] >= 0 && q[2] > 0 && q[3] > 0 && q[0] + q[2] <= 1.0 + 1e-9 && q[1] + q[3] <= 1.0 + 1e-9))
        throw DataError(where + ": place must lie inside [0, 1] x [0, 1] with positive size");
    }
  }
  if (columns < 1) throw DataError("figure columns must be >= 1, got " + std::to_string(columns));
}

}  // namespace cablelash::plot
