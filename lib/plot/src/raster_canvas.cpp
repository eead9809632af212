#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "canvas.hpp"

namespace cablelash::plot::detail {

namespace {

constexpr int kShift = 4;  // sub-pixel bits for OpenCV's drawing functions
constexpr double kOne = 1 << kShift;

cv::Scalar bgr(Colour c) { return {static_cast<double>(c.b), static_cast<double>(c.g), static_cast<double>(c.r)}; }
// Pixel centres are at integer + 0.5 in the layout; OpenCV's at integers.
cv::Point fixed(Pt p, const cv::Point2d& offset) {
  return {static_cast<int>(std::lround((p.x - 0.5 - offset.x) * kOne)),
          static_cast<int>(std::lround((p.y - 0.5 - offset.y) * kOne))};
}
int thickness(double width_px) { return std::max(1, static_cast<int>(std::lround(width_px))); }

}  // namespace

PixelRect Canvas::text_box(const std::string& s, Pt anchor, const TextStyle& style) const {
  const double w = text_width(s, style.size_px, style.bold);
  const double h = style.size_px;
  double along = style.vertical ? h : w;   // extent in x
  double across = style.vertical ? w : h;  // extent in y
  PixelRect r{anchor.x, anchor.y, along, across};
  if (style.h == HAlign::centre) r.x -= along / 2;
  if (style.h == HAlign::right) r.x -= along;
  if (style.v == VAlign::middle) r.y -= across / 2;
  if (style.v == VAlign::bottom) r.y -= across;
  return r;
}

std::vector<std::vector<Pt>> marker_outline(Pt p, MarkerShape shape, double s) {
  const double r = s / 2;
  switch (shape) {
    case MarkerShape::square:
      return {{{p.x - r, p.y - r}, {p.x + r, p.y - r}, {p.x + r, p.y + r}, {p.x - r, p.y + r}, {p.x - r, p.y - r}}};
    case MarkerShape::diamond:
      return {{{p.x, p.y - r * 1.3}, {p.x + r, p.y}, {p.x, p.y + r * 1.3}, {p.x - r, p.y}, {p.x, p.y - r * 1.3}}};
    case MarkerShape::triangle:
      return {{{p.x, p.y - r * 1.15}, {p.x + r, p.y + r * 0.75}, {p.x - r, p.y + r * 0.75}, {p.x, p.y - r * 1.15}}};
    case MarkerShape::cross:
      return {{{p.x - r, p.y - r}, {p.x + r, p.y + r}}, {{p.x - r, p.y + r}, {p.x + r, p.y - r}}};
    case MarkerShape::star: {
      std::vector<Pt> star;
      for (int k = 0; k <= 10; ++k) {
        const double a = -M_PI / 2 + k * M_PI / 5;
        const double rr = (k % 2 == 0) ? r * 1.3 : r * 0.55;
        star.push_back({p.x + rr * std::cos(a), p.y + rr * std::sin(a)});
      }
      return {star};
    }
    default:
      return {};
  }
}

RasterCanvas::RasterCanvas(int width, int height, std::shared_ptr<const Fonts> fonts)
    : Canvas(std::move(fonts)), img_(height, width, CV_8UC3, cv::Scalar(255, 255, 255)) {}

cv::Mat RasterCanvas::target() { return clipped_ ? img_(clip_) : img_; }

void RasterCanvas::clip(const PixelRect& r) {
  const int x0 = std::clamp(static_cast<int>(std::floor(r.x)), 0, img_.cols);
  const int y0 = std::clamp(static_cast<int>(std::floor(r.y)), 0, img_.rows);
  const int x1 = std::clamp(static_cast<int>(std::ceil(r.x + r.w)), 0, img_.cols);
  const int y1 = std::clamp(static_cast<int>(std::ceil(r.y + r.h)), 0, img_.rows);
  clip_ = cv::Rect(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0)) & cv::Rect(0, 0, img_.cols, img_.rows);
  clipped_ = true;
}

void RasterCanvas::unclip() { clipped_ = false; }

void RasterCanvas::fill_rect(const PixelRect& r, Colour c, double opacity) {
  cv::Mat t = target();
  const cv::Point2d off = clipped_ ? cv::Point2d(clip_.x, clip_.y) : cv::Point2d(0, 0);
  const int x0 = static_cast<int>(std::lround(r.x - off.x)), y0 = static_cast<int>(std::lround(r.y - off.y));
  const int x1 = static_cast<int>(std::lround(r.x + r.w - off.x)), y1 = static_cast<int>(std::lround(r.y + r.h - off.y));
  const cv::Rect box = cv::Rect(x0, y0, x1 - x0, y1 - y0) & cv::Rect(0, 0, t.cols, t.rows);
  if (box.width <= 0 || box.height <= 0) return;
  if (opacity >= 1.0) {
    t(box).setTo(bgr(c));
  } else {
    cv::Mat roi = t(box);
    cv::Mat solid(roi.size(), roi.type(), bgr(c));
    cv::addWeighted(solid, opacity, roi, 1.0 - opacity, 0.0, roi);
  }
}

void RasterCanvas::stroke_rect(const PixelRect& r, Colour c, double width_px) {
  polyline({{r.x, r.y}, {r.x + r.w, r.y}, {r.x + r.w, r.y + r.h}, {r.x, r.y + r.h}, {r.x, r.y}}, c, width_px);
}

void RasterCanvas::polyline(const std::vector<Pt>& pts, Colour c, double width_px) {
  if (pts.size() < 2) return;
  cv::Mat t = target();
  const cv::Point2d off = clipped_ ? cv::Point2d(clip_.x, clip_.y) : cv::Point2d(0, 0);
  std::vector<cv::Point> poly;
  poly.reserve(pts.size());
  for (const Pt& p : pts) poly.push_back(fixed(p, off));
  cv::polylines(t, poly, false, bgr(c), thickness(width_px), cv::LINE_AA, kShift);
}

void RasterCanvas::fill_polygon(const std::vector<Pt>& pts, Colour c, double opacity) {
  if (pts.size() < 3) return;
  cv::Mat t = target();
  const cv::Point2d off = clipped_ ? cv::Point2d(clip_.x, clip_.y) : cv::Point2d(0, 0);
  std::vector<cv::Point> poly;
  for (const Pt& p : pts) poly.push_back(fixed(p, off));
  if (opacity >= 1.0) {
    cv::fillPoly(t, std::vector<std::vector<cv::Point>>{poly}, bgr(c), cv::LINE_AA, kShift);
    return;
  }
  // Blend only inside the polygon's bounding box.
  cv::Rect box = cv::boundingRect(poly);
  box = cv::Rect(box.x >> kShift, box.y >> kShift, (box.width >> kShift) + 2, (box.height >> kShift) + 2) &
        cv::Rect(0, 0, t.cols, t.rows);
  if (box.width <= 0 || box.height <= 0) return;
  cv::Mat roi = t(box);
  cv::Mat layer = roi.clone();
  for (auto& p : poly) p -= cv::Point(box.x << kShift, box.y << kShift);
  cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{poly}, bgr(c), cv::LINE_AA, kShift);
  cv::addWeighted(layer, opacity, roi, 1.0 - opacity, 0.0, roi);
}

void RasterCanvas::marker(Pt p, MarkerShape shape, double size_px, Colour c, double width_px) {
  cv::Mat t = target();
  const cv::Point2d off = clipped_ ? cv::Point2d(clip_.x, clip_.y) : cv::Point2d(0, 0);
  const int radius = static_cast<int>(std::lround(size_px / 2 * kOne));
  if (shape == MarkerShape::dot) {
    cv::circle(t, fixed(p, off), radius, bgr(c), cv::FILLED, cv::LINE_AA, kShift);
    return;
  }
  if (shape == MarkerShape::circle) {
    cv::circle(t, fixed(p, off), radius, bgr(c), thickness(width_px), cv::LINE_AA, kShift);
    return;
  }
  for (const auto& outline : marker_outline(p, shape, size_px)) polyline(outline, c, width_px);
}

PixelRect RasterCanvas::text(const std::string& s, Pt anchor, const TextStyle& style) {
  const PixelRect box = text_box(s, anchor, style);
  if (s.empty()) return box;
  cv::Mat t = target();
  const cv::Point2d off = clipped_ ? cv::Point2d(clip_.x, clip_.y) : cv::Point2d(0, 0);
  if (!style.vertical) {
    fonts_->draw(t, s, box.x - off.x, box.y - off.y, style.size_px, bgr(style.colour), style.bold);
    return box;
  }
  // Drawn horizontally on white, turned, and laid over with min (dark text on light).
  const int w = static_cast<int>(std::ceil(box.h)) + 2, h = static_cast<int>(std::ceil(box.w)) + 2;
  cv::Mat flat(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  fonts_->draw(flat, s, 1, 1, style.size_px, bgr(style.colour), style.bold);
  cv::Mat turned;
  cv::rotate(flat, turned, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect dst = cv::Rect(static_cast<int>(std::lround(box.x - off.x)) - 1,
                                static_cast<int>(std::lround(box.y - off.y)) - 1, turned.cols, turned.rows);
  const cv::Rect fit = dst & cv::Rect(0, 0, t.cols, t.rows);
  if (fit.width <= 0 || fit.height <= 0) return box;
  cv::Mat src = turned(cv::Rect(fit.x - dst.x, fit.y - dst.y, fit.width, fit.height));
  cv::Mat roi = t(fit);
  cv::min(roi, src, roi);
  return box;
}

}  // namespace cablelash::plot::detail
