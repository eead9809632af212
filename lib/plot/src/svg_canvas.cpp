#include <array>
#include <charconv>
#include <cmath>

#include "canvas.hpp"

namespace cablelash::plot::detail {

namespace {

std::string num(double v) {
  std::array<char, 32> buf{};
  const double rounded = std::round(v * 100.0) / 100.0;
  const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), rounded == 0.0 ? 0.0 : rounded);
  return std::string(buf.data(), r.ptr);
}

std::string colour(Colour c) {
  static constexpr char hex[] = "0123456789abcdef";
  std::string s = "#";
  for (std::uint8_t v : {c.r, c.g, c.b}) {
    s += hex[v >> 4];
    s += hex[v & 15];
  }
  return s;
}

// Text inside the SVG document: the five XML special characters.
std::string xml_text(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += ch;
    }
  }
  return out;
}

std::string points(const std::vector<Pt>& pts) {
  std::string s;
  for (const Pt& p : pts) {
    if (!s.empty()) s += ' ';
    s += num(p.x) + "," + num(p.y);
  }
  return s;
}

}  // namespace

SvgCanvas::SvgCanvas(int width, int height, std::shared_ptr<const Fonts> fonts)
    : Canvas(std::move(fonts)), width_(width), height_(height) {}

void SvgCanvas::fill_rect(const PixelRect& r, Colour c, double opacity) {
  body_ << "<rect x=\"" << num(r.x) << "\" y=\"" << num(r.y) << "\" width=\"" << num(r.w) << "\" height=\""
        << num(r.h) << "\" fill=\"" << colour(c) << "\"";
  if (opacity < 1.0) body_ << " fill-opacity=\"" << num(opacity) << "\"";
  body_ << "/>\n";
}

void SvgCanvas::stroke_rect(const PixelRect& r, Colour c, double width_px) {
  body_ << "<rect x=\"" << num(r.x) << "\" y=\"" << num(r.y) << "\" width=\"" << num(r.w) << "\" height=\""
        << num(r.h) << "\" fill=\"none\" stroke=\"" << colour(c) << "\" stroke-width=\"" << num(width_px)
        << "\"/>\n";
}

void SvgCanvas::polyline(const std::vector<Pt>& pts, Colour c, double width_px) {
  if (pts.size() < 2) return;
  body_ << "<polyline points=\"" << points(pts) << "\" fill=\"none\" stroke=\"" << colour(c)
        << "\" stroke-width=\"" << num(width_px) << "\" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n";
}

bool SvgCanvas::dashed_polyline(const std::vector<Pt>& pts, Colour c, double width_px, const std::vector<double>& pattern) {
  if (pts.size() < 2) return true;
  std::string dashes;
  for (double d : pattern) dashes += (dashes.empty() ? "" : ",") + num(d);
  body_ << "<polyline points=\"" << points(pts) << "\" fill=\"none\" stroke=\"" << colour(c) << "\" stroke-width=\""
        << num(width_px) << "\" stroke-dasharray=\"" << dashes << "\"/>\n";
  return true;
}

void SvgCanvas::fill_polygon(const std::vector<Pt>& pts, Colour c, double opacity) {
  if (pts.size() < 3) return;
  body_ << "<polygon points=\"" << points(pts) << "\" fill=\"" << colour(c) << "\" fill-opacity=\"" << num(opacity)
        << "\" stroke=\"none\"/>\n";
}

void SvgCanvas::marker(Pt p, MarkerShape shape, double size_px, Colour c, double width_px) {
  if (shape == MarkerShape::dot || shape == MarkerShape::circle) {
    body_ << "<circle cx=\"" << num(p.x) << "\" cy=\"" << num(p.y) << "\" r=\"" << num(size_px / 2) << "\" ";
    if (shape == MarkerShape::dot)
      body_ << "fill=\"" << colour(c) << "\"/>\n";
    else
      body_ << "fill=\"none\" stroke=\"" << colour(c) << "\" stroke-width=\"" << num(width_px) << "\"/>\n";
    return;
  }
  for (const auto& outline : marker_outline(p, shape, size_px)) polyline(outline, c, width_px);
}

PixelRect SvgCanvas::text(const std::string& s, Pt anchor, const TextStyle& style) {
  const PixelRect box = text_box(s, anchor, style);
  if (s.empty()) return box;
  // Baseline at 0.78 em below the box top (DejaVu's capitals fill the upper 0.73 em).
  const double base = 0.78 * style.size_px;
  body_ << "<text font-family=\"DejaVu Sans, Verdana, sans-serif\" font-size=\"" << num(style.size_px)
        << "\" fill=\"" << colour(style.colour) << "\"";
  if (style.bold) body_ << " font-weight=\"bold\"";
  if (style.vertical)
    body_ << " transform=\"translate(" << num(box.x + base) << "," << num(box.y + box.h) << ") rotate(-90)\"";
  else
    body_ << " x=\"" << num(box.x) << "\" y=\"" << num(box.y + base) << "\"";
  body_ << ">" << xml_text(s) << "</text>\n";
  return box;
}

void SvgCanvas::clip(const PixelRect& r) {
  if (clipped_) unclip();
  ++clip_id_;
  body_ << "<clipPath id=\"c" << clip_id_ << "\"><rect x=\"" << num(r.x) << "\" y=\"" << num(r.y) << "\" width=\""
        << num(r.w) << "\" height=\"" << num(r.h) << "\"/></clipPath>\n<g clip-path=\"url(#c" << clip_id_
        << ")\">\n";
  clipped_ = true;
}

void SvgCanvas::unclip() {
  if (!clipped_) return;
  body_ << "</g>\n";
  clipped_ = false;
}

std::string SvgCanvas::document() const {
  std::ostringstream doc;
  doc << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\"" << height_
      << "\" viewBox=\"0 0 " << width_ << " " << height_ << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"#ffffff\"/>\n"
      << body_.str() << (clipped_ ? "</g>\n" : "") << "</svg>\n";
  return doc.str();
}

}  // namespace cablelash::plot::detail
