// Legends: their entries, swatches, labels wrapped after commas, placed inside or below a panel.
#include "cablelash/plot/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/plot/ticks.hpp"
#include "canvas.hpp"
#include "render_parts.hpp"

namespace cablelash::plot {

using namespace render_detail;

namespace render_detail {

std::vector<LegendEntry> legend_entries(const Panel& p) {
  std::vector<LegendEntry> out;
  for (const Series& s : p.series)
    if (!s.label.empty()) out.push_back({LegendEntry::line, s.label, s.colour, s.style, s.width_pt, s.marker, 1.0});
  for (const Band& b : p.bands)
    if (!b.label.empty()) out.push_back({LegendEntry::patch, b.label, b.colour, LineStyle::solid, 0, MarkerShape::none, b.opacity});
  for (const Bars& b : p.bars)
    if (!b.label.empty()) out.push_back({LegendEntry::patch, b.label, b.colour, LineStyle::solid, 0, MarkerShape::none, 1.0});
  for (const Markers& m : p.markers)
    if (!m.label.empty()) out.push_back({LegendEntry::marker, m.label, m.colour, LineStyle::none, 1.5, m.shape, 1.0});
  for (const RefLine& r : p.lines)
    if (!r.label.empty()) out.push_back({LegendEntry::line, r.label, r.colour, r.style, r.width_pt, MarkerShape::none, 1.0});
  return out;
}

}  // namespace render_detail

/// `scale` shrinks the swatch with a legend scaled to fit its panel.
void Renderer::draw_legend_swatch(const LegendEntry& e, double x0, double x1, double mid, double scale) {
  const double pt = m_.pt * scale, size = m_.legend * scale;
  if (e.kind == LegendEntry::line) {
    const double wpx = e.width_pt * pt;
    stroke(canvas_, {{x0, mid}, {x1, mid}}, e.colour, wpx, e.style, std::max(wpx, pt));
    if (e.shape != MarkerShape::none) canvas_.marker({(x0 + x1) / 2, mid}, e.shape, 5 * pt, e.colour, pt);
  } else if (e.kind == LegendEntry::patch) {
    canvas_.fill_rect({x0, mid - size * 0.35, x1 - x0, size * 0.7}, e.colour, std::min(1.0, e.opacity * 2));
  } else {
    canvas_.marker({(x0 + x1) / 2, mid}, e.shape, 7 * pt, e.colour, 1.6 * pt);
  }
}

/// A legend label cut into lines after its commas so that each line fits `width` px at
/// `size` px ("identified B: m = 1.000 deg/deg," / "c_r = 1.916 deg, c_l = ..."); a part
/// longer than `width` keeps a line of its own.
std::vector<std::string> Renderer::wrap_label(const std::string& label, double size, double width) const {
  std::vector<std::string> lines;
  std::string line;
  for (std::size_t start = 0; start < label.size();) {
    const std::size_t comma = label.find(", ", start);
    const std::string part = label.substr(start, comma == std::string::npos ? std::string::npos : comma + 1 - start);
    start = comma == std::string::npos ? label.size() : comma + 2;
    const std::string joined = line.empty() ? part : line + " " + part;
    if (!line.empty() && canvas_.text_width(joined, size) > width) {
      lines.push_back(line);
      line = part;
    } else {
      line = joined;
    }
  }
  if (!line.empty() || lines.empty()) lines.push_back(line);
  return lines;
}

void Renderer::draw_legend(const Panel& p, PanelLayout& L, const std::vector<Pt>& sample) {
  const auto entries = legend_entries(p);
  if (entries.empty() || p.legend == LegendPlace::none) return;
  const PixelRect& R = L.plot;
  const double margin = 6 * m_.pt;
  if (p.legend == LegendPlace::below) {
    // One row under the x-axis label, centred on the plot; scaled down to the plot's
    // width where its labels are wider (a high dpi in few pixels).
    auto row_width = [&](double scale) {
      double w = 0;
      for (const auto& e : entries)
        w += (22 * m_.pt + 5 * m_.pt + 3 * 5 * m_.pt) * scale + canvas_.text_width(e.label, m_.legend * scale);
      return w;
    };
    double scale = 1.0;
    for (int i = 0; i < 4 && row_width(scale) > R.w; ++i) scale *= R.w / row_width(scale) * 0.999;
    const double size = m_.legend * scale, swatch = 22 * m_.pt * scale, inner = 5 * m_.pt * scale;
    const double row_w = row_width(scale);
    const double y = R.y + R.h + m_.tick_len + m_.gap + m_.tick * 1.25 + (p.x.label.empty() ? 0 : m_.label * 1.4) + m_.gap;
    double x = R.x + std::max(0.0, (R.w - row_w) / 2);
    L.legend = {x, y, row_w, size * 1.4};
    for (const auto& e : entries) {
      draw_legend_swatch(e, x, x + swatch, y + size * 0.7, scale);
      canvas_.text(e.label, {x + swatch + inner, y + size * 0.7}, {size, kInk, false, HAlign::left, VAlign::middle, false});
      x += swatch + inner + canvas_.text_width(e.label, size) + 3 * inner;
    }
    return;
  }
  // A box in a corner of the plot: labels wrapped after their commas to the plot's
  // width, then the whole box scaled down where it is still wider or taller than the
  // plot, so that it stays inside the frame at any dpi and size.
  const double avail_w = std::max(1.0, R.w - 2 * margin), avail_h = std::max(1.0, R.h - 2 * margin);
  std::vector<std::vector<std::string>> lines;
  lines.reserve(entries.size());
  for (const auto& e : entries) lines.push_back(wrap_label(e.label, m_.legend, avail_w - 3 * 5 * m_.pt - 22 * m_.pt));
  auto box_size = [&](double scale) {
    const double size = m_.legend * scale, inner = 5 * m_.pt * scale;
    double text_w = 0, h = inner * 2;
    for (std::size_t k = 0; k < lines.size(); ++k) {
      for (const std::string& l : lines[k]) text_w = std::max(text_w, canvas_.text_width(l, size));
      h += size + size * 1.2 * static_cast<double>(lines[k].size() - 1) + (k + 1 < lines.size() ? size * 0.45 : 0.0);
    }
    return std::pair<double, double>{inner * 3 + 22 * m_.pt * scale + text_w, h};
  };
  double scale = 1.0;
  for (int i = 0; i < 4; ++i) {
    const auto [bw, bh] = box_size(scale);
    if (bw <= avail_w && bh <= avail_h) break;
    scale *= std::min(avail_w / bw, avail_h / bh) * 0.999;
  }
  const auto [w, h] = box_size(scale);
  const double size = m_.legend * scale, swatch = 22 * m_.pt * scale, inner = 5 * m_.pt * scale;
  const std::array<PixelRect, 4> corners = {{{R.x + R.w - w - margin, R.y + margin, w, h},
                                             {R.x + margin, R.y + margin, w, h},
                                             {R.x + R.w - w - margin, R.y + R.h - h - margin, w, h},
                                             {R.x + margin, R.y + R.h - h - margin, w, h}}};
  std::size_t choice = 0;
  switch (p.legend) {
    case LegendPlace::upper_left: choice = 1; break;
    case LegendPlace::lower_right: choice = 2; break;
    case LegendPlace::lower_left: choice = 3; break;
    case LegendPlace::automatic: {
      std::size_t best = std::numeric_limits<std::size_t>::max();
      for (std::size_t c = 0; c < corners.size(); ++c) {
        std::size_t hits = 0;
        for (const Pt& q : sample) hits += corners[c].contains(q.x, q.y) ? 1 : 0;
        if (hits < best) {
          best = hits;
          choice = c;
        }
      }
      break;
    }
    default: break;
  }
  const PixelRect box = corners[choice];
  L.legend = box;
  canvas_.fill_rect(box, kWhite, 0.9);
  canvas_.stroke_rect({std::floor(box.x) + 0.5, std::floor(box.y) + 0.5, std::round(box.w), std::round(box.h)},
                      Colour{190, 190, 190}, 1.0);
  double top = box.y + inner;
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const double mid = top + size * 0.5;
    const double x0 = box.x + inner, x1 = x0 + swatch;
    draw_legend_swatch(entries[k], x0, x1, mid, scale);
    for (std::size_t i = 0; i < lines[k].size(); ++i)
      canvas_.text(lines[k][i], {x1 + inner, mid + size * 1.2 * static_cast<double>(i)},
                   {size, kInk, false, HAlign::left, VAlign::middle, false});
    top += size + size * 1.2 * static_cast<double>(lines[k].size() - 1) + size * 0.45;
  }
}

}  // namespace cablelash::plot
