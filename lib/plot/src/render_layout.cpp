// The panel layout: the title, the caption, the panels on a grid or placed, and each panel's axes and data.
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

/// Word-wraps `text` to `width` px.
std::vector<std::string> wrap(const Canvas& canvas, const std::string& text, double size, double width) {
  std::vector<std::string> lines;
  std::string line, word;
  auto push_word = [&] {
    if (word.empty()) return;
    const std::string candidate = line.empty() ? word : line + " " + word;
    if (!line.empty() && canvas.text_width(candidate, size) > width) {
      lines.push_back(line);
      line = word;
    } else {
      line = candidate;
    }
    word.clear();
  };
  for (char ch : text) {
    if (ch == ' ') push_word();
    else word += ch;
  }
  push_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace render_detail

std::vector<PanelLayout> Renderer::draw() {
  const double W = fig_.width_px, H = fig_.height_px;
  double top = 0.0, bottom = H;
  if (!fig_.title.empty()) {
    canvas_.text(fig_.title, {W / 2, m_.pad * 0.8}, {m_.title, kInk, true, HAlign::centre, VAlign::top, false});
    top = m_.pad * 0.8 + m_.title * 1.35;
  }
  if (!fig_.caption.empty()) {
    const auto lines = wrap(canvas_, fig_.caption, m_.caption, W - 2 * m_.pad);
    const double line_h = m_.caption * 1.35;
    bottom = H - m_.pad * 0.6 - line_h * static_cast<double>(lines.size());
    for (std::size_t i = 0; i < lines.size(); ++i)
      canvas_.text(lines[i], {m_.pad, bottom + line_h * static_cast<double>(i) + m_.caption * 0.2},
                   {m_.caption, Colour{60, 60, 60}, false, HAlign::left, VAlign::top, false});
  }
  const PixelRect body{0, top, W, bottom - top};
  std::vector<PanelLayout> layouts;
  std::size_t grid_count = 0;
  for (const Panel& p : fig_.panels)
    if (!p.place) ++grid_count;
  const std::size_t cols = std::min<std::size_t>(static_cast<std::size_t>(fig_.columns), std::max<std::size_t>(grid_count, 1));
  const std::size_t rows = (grid_count + cols - 1) / std::max<std::size_t>(cols, 1);
  std::size_t grid_index = 0;
  for (const Panel& p : fig_.panels) {
    PixelRect area;
    if (p.place) {
      const auto& q = *p.place;
      area = {body.x + q[0] * body.w, body.y + q[1] * body.h, q[2] * body.w, q[3] * body.h};
    } else {
      const std::size_t r = grid_index / cols, c = grid_index % cols;
      ++grid_index;
      area = {body.x + body.w * static_cast<double>(c) / static_cast<double>(cols),
              body.y + body.h * static_cast<double>(r) / static_cast<double>(rows),
              body.w / static_cast<double>(cols), body.h / static_cast<double>(rows)};
    }
    layouts.push_back(draw_panel(p, area));
  }
  return layouts;
}

PanelLayout Renderer::draw_panel(const Panel& p, const PixelRect& area) {
  PanelLayout L;
  // --- ranges
  Extent ex, ey, ey2;
  ex.log = p.x.log;
  ey.log = p.y.log;
  ey2.log = p.y2.log;
  bool has_bars = false;
  for (const Series& s : p.series) {
    (s.secondary_y ? ey2 : ey).add_all(s.y);
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.y[i])) ex.add(s.x[i]);
    if (s.secondary_y) L.has_y2 = true;
  }
  for (const Band& b : p.bands) {
    ex.add_all(b.x);
    (b.secondary_y ? ey2 : ey).add_all(b.lo);
    (b.secondary_y ? ey2 : ey).add_all(b.hi);
    if (b.secondary_y) L.has_y2 = true;
  }
  for (const Bars& b : p.bars) {
    ex.add_all(b.edges);
    ey.add_all(b.heights);
    ey.add(0.0);
    has_bars = true;
  }
  for (const Markers& mk : p.markers) {
    ex.add_all(mk.x);
    ey.add_all(mk.y);
  }
  Axis xa = p.x, ya = p.y;
  if (p.heatmap) {
    for (double e : cell_edges(p.heatmap->x, p.x.log)) ex.add(e);
    for (double e : cell_edges(p.heatmap->y, p.y.log)) ey.add(e);
    xa.padding = 0.0;
    ya.padding = 0.0;
  }
  if (has_bars) ya.padding = std::max(ya.padding, 0.04);
  L.x = resolve_axis(xa, ex, false);
  L.y = resolve_axis(ya, ey, has_bars);
  if (L.has_y2) L.y2 = resolve_axis(p.y2, ey2, false);
  if (p.heatmap) {
    Extent ec;
    ec.log = p.heatmap->log_colour;
    ec.add_all(p.heatmap->values);
    Axis ca;
    ca.log = p.heatmap->log_colour;
    ca.padding = 0.0;
    ca.lo = p.heatmap->lo;
    ca.hi = p.heatmap->hi;
    L.colour = resolve_axis(ca, ec, false);
  }

  // --- margins (tick labels are measured for the actual ticks)
  const double est_h = area.h * 0.7, est_w = area.w * 0.75;
  const auto yt = !p.y.categories.empty() ? category_ticks(p.y)
                                          : ticks_for(L.y, std::max(2, static_cast<int>(est_h / (28 * m_.pt))));
  std::vector<Tick> y2t, ct;
  double yw = 0, y2w = 0, cw = 0;
  for (const Tick& t : yt) yw = std::max(yw, canvas_.text_width(t.label, m_.tick));
  if (L.has_y2) {
    y2t = ticks_for(L.y2, std::max(2, static_cast<int>(est_h / (28 * m_.pt))));
    for (const Tick& t : y2t) y2w = std::max(y2w, canvas_.text_width(t.label, m_.tick));
  }
  if (p.heatmap) {
    ct = ticks_for(L.colour, std::max(2, static_cast<int>(est_h / (28 * m_.pt))));
    for (const Tick& t : ct) cw = std::max(cw, canvas_.text_width(t.label, m_.tick));
  }
  const double left = m_.pad + (p.y.label.empty() ? 0 : m_.label * 1.35) + yw + m_.tick_len + m_.gap;
  const double bottom = m_.tick_len + m_.gap + m_.tick * 1.25 + (p.x.label.empty() ? 0 : m_.label * 1.4) + m_.pad * 0.6;
  const double top = p.title.empty() ? m_.pad : m_.panel_title * 1.7;
  const double legend_below = p.legend == LegendPlace::below && !legend_entries(p).empty() ? m_.legend * 2.2 : 0.0;
  double right = m_.pad * 1.5;
  if (L.has_y2) right = m_.pad + (p.y2.label.empty() ? 0 : m_.label * 1.35) + y2w + m_.tick_len + m_.gap;
  const double bar_w = 12 * m_.pt, bar_gap = 10 * m_.pt;
  if (p.heatmap)
    right = bar_gap + bar_w + m_.tick_len + m_.gap + cw + m_.gap +
            (p.heatmap->colour_label.empty() ? 0 : m_.label * 1.35) + m_.pad;
  L.plot.x = std::floor(area.x + left) + 0.5;
  L.plot.y = std::floor(area.y + top) + 0.5;
  L.plot.w = std::max(10.0, std::round(area.w - left - right));
  L.plot.h = std::max(10.0, std::round(area.h - top - bottom - legend_below));
  (void)est_w;

  if (p.inset) {
    canvas_.fill_rect({area.x, area.y, area.w, area.h}, kWhite);
    canvas_.stroke_rect({area.x + 0.5, area.y + 0.5, area.w - 1, area.h - 1}, Colour{150, 150, 150}, 1.0);
  }

  // x ticks: fewer until their labels do not touch.
  std::vector<Tick> xt = category_ticks(p.x);
  for (int target = std::max(2, static_cast<int>(L.plot.w / (60 * m_.pt))); target >= 1; --target) {
    xt = ticks_for(L.x, target);
    double prev_end = -1e9;
    bool fits = true;
    for (const Tick& t : xt) {
      if (t.label.empty()) continue;
      const double w = canvas_.text_width(t.label, m_.tick);
      const double c = L.px(t.value);
      if (c - w / 2 < prev_end + 2 * m_.gap) fits = false;
      prev_end = c + w / 2;
    }
    if (fits || L.x.log) break;
  }
  if (!p.x.categories.empty()) xt = category_ticks(p.x);

  const PixelRect& R = L.plot;
  // --- contents, clipped to the plot area
  canvas_.clip(R);
  if (p.heatmap) draw_heatmap(*p.heatmap, L);
  if (p.heatmap && !p.heatmap->cell_texts.empty()) draw_cell_texts(*p.heatmap, L);
  if (p.grid && !p.heatmap) {
    for (const Tick& t : xt)
      if (t.major) canvas_.polyline({{L.px(t.value), R.y}, {L.px(t.value), R.y + R.h}}, kGrid, 1.0);
    for (const Tick& t : yt)
      if (t.major) canvas_.polyline({{R.x, L.py(t.value)}, {R.x + R.w, L.py(t.value)}}, kGrid, 1.0);
  }
  for (const Band& b : p.bands) draw_band(b, L);
  for (const Bars& b : p.bars)
    for (std::size_t i = 0; i < b.heights.size(); ++i) {
      const double x0 = L.px(b.edges[i]), x1 = L.px(b.edges[i + 1]);
      const double y0 = L.py(std::max(L.y.lo, 0.0)), y1 = L.py(b.heights[i]);
      if (!std::isfinite(x0 + x1 + y0 + y1) || b.heights[i] == 0.0) continue;
      const PixelRect bar{x0, std::min(y0, y1), x1 - x0, std::fabs(y1 - y0)};
      canvas_.fill_rect(bar, b.colour);
      canvas_.stroke_rect(bar, kWhite, 1.0);
    }
  for (const RefLine& r : p.lines) {
    const std::vector<Pt> path = r.vertical ? std::vector<Pt>{{L.px(r.value), R.y}, {L.px(r.value), R.y + R.h}}
                                            : std::vector<Pt>{{R.x, L.py(r.value)}, {R.x + R.w, L.py(r.value)}};
    if (std::isfinite(path[0].x + path[0].y + path[1].x + path[1].y))
      stroke(canvas_, path, r.colour, r.width_pt * m_.pt, r.style, r.width_pt * m_.pt);
  }
  std::vector<Pt> sample;  // where data is drawn, for the legend's placement
  for (const Series& s : p.series) {
    const double w = s.width_pt * m_.pt;
    for (const auto& run : pixel_paths(s.x, s.y, L, s.secondary_y)) {
      stroke(canvas_, run, s.colour, w, s.style, std::max(w, m_.pt));
      if (s.marker != MarkerShape::none)
        for (const Pt& q : run) canvas_.marker(q, s.marker, s.marker_pt * m_.pt, s.colour, std::max(1.0, m_.pt));
      const std::size_t step = std::max<std::size_t>(1, run.size() / 400);
      for (std::size_t k = 0; k < run.size(); k += step) sample.push_back(run[k]);
    }
  }
  for (const Region& g : p.regions) {
    const double x0 = L.px(g.x0), x1 = L.px(g.x1), y0 = L.py(g.y0), y1 = L.py(g.y1);
    stroke(canvas_, {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}, {x0, y0}}, g.colour, m_.pt, LineStyle::dashed, m_.pt);
  }
  for (const Markers& mk : p.markers)
    for (std::size_t i = 0; i < mk.x.size(); ++i) {
      const Pt q{L.px(mk.x[i]), L.py(mk.y[i])};
      if (!std::isfinite(q.x + q.y)) continue;
      const double size = mk.size_pt * m_.pt;
      canvas_.marker(q, MarkerShape::dot, size + 3 * m_.pt, kWhite, 1.0);  // halo on busy backgrounds
      canvas_.marker(q, mk.shape, size, mk.colour, 1.6 * m_.pt);
      sample.push_back(q);
    }
  canvas_.unclip();
  // Marker annotations may leave the plot area a little.
  for (const Markers& mk : p.markers)
    if (!mk.texts.empty())
      for (std::size_t i = 0; i < mk.x.size(); ++i) {
        const Pt q{L.px(mk.x[i]), L.py(mk.y[i])};
        if (!std::isfinite(q.x + q.y) || mk.texts[i].empty()) continue;
        const double off = mk.size_pt * m_.pt * 0.8;
        const bool flip = q.x + canvas_.text_width(mk.texts[i], m_.tick) + off > R.x + R.w;
        canvas_.text(mk.texts[i], {flip ? q.x - off : q.x + off, q.y - off},
                     {m_.tick, mk.colour == kWhite ? kInk : kInk, true, flip ? HAlign::right : HAlign::left,
                      VAlign::bottom, false});
      }

  // --- frame, ticks, labels
  canvas_.stroke_rect(R, kAxis, 1.0);
  auto tick_text = [&](const std::string& s, Pt at, HAlign h, VAlign v) {
    const PixelRect box = canvas_.text(s, at, {m_.tick, kInk, false, h, v, false});
    L.tick_labels.push_back(box);
    L.tick_texts.push_back(s);
  };
  for (const Tick& t : xt) {
    const double x = L.px(t.value);
    const double len = t.major ? m_.tick_len : m_.tick_len * 0.6;
    canvas_.polyline({{x, R.y + R.h}, {x, R.y + R.h + len}}, kAxis, 1.0);
    if (!t.label.empty()) tick_text(t.label, {x, R.y + R.h + m_.tick_len + m_.gap}, HAlign::centre, VAlign::top);
  }
  for (const Tick& t : yt) {
    const double y = L.py(t.value);
    const double len = t.major ? m_.tick_len : m_.tick_len * 0.6;
    canvas_.polyline({{R.x - len, y}, {R.x, y}}, kAxis, 1.0);
    if (!t.label.empty()) tick_text(t.label, {R.x - m_.tick_len - m_.gap, y}, HAlign::right, VAlign::middle);
  }
  for (const Tick& t : y2t) {
    const double y = L.py(t.value, true);
    const double len = t.major ? m_.tick_len : m_.tick_len * 0.6;
    canvas_.polyline({{R.x + R.w, y}, {R.x + R.w + len, y}}, kAxis, 1.0);
    if (!t.label.empty()) tick_text(t.label, {R.x + R.w + m_.tick_len + m_.gap, y}, HAlign::left, VAlign::middle);
  }
  if (!p.x.label.empty())
    canvas_.text(p.x.label, {R.x + R.w / 2, R.y + R.h + m_.tick_len + m_.gap + m_.tick * 1.25 + m_.gap},
                 {m_.label, kInk, false, HAlign::centre, VAlign::top, false});
  if (!p.y.label.empty())
    canvas_.text(p.y.label, {area.x + m_.pad, R.y + R.h / 2}, {m_.label, kInk, false, HAlign::left, VAlign::middle, true});
  if (L.has_y2 && !p.y2.label.empty())
    canvas_.text(p.y2.label, {R.x + R.w + m_.tick_len + m_.gap + y2w + m_.gap * 1.5, R.y + R.h / 2},
                 {m_.label, kInk, false, HAlign::left, VAlign::middle, true});
  if (!p.title.empty())
    canvas_.text(p.title, {R.x + R.w / 2, area.y + m_.panel_title * 0.35},
                 {m_.panel_title, kInk, true, HAlign::centre, VAlign::top, false});
  if (p.heatmap) draw_colour_bar(*p.heatmap, L, ct, bar_gap, bar_w);
  draw_legend(p, L, sample);
  return L;
}

}  // namespace cablelash::plot
