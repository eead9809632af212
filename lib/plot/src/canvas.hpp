#pragma once
// The drawing surface the renderer talks to: a raster one on OpenCV and an SVG one, so
// PNG and SVG come out of one layout. Coordinates are pixels (x right, y down).
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "cablelash/plot/figure.hpp"
#include "cablelash/plot/render.hpp"
#include "fonts.hpp"

namespace cablelash::plot::detail {

struct Pt {
  double x = 0, y = 0;
};

enum class HAlign { left, centre, right };
enum class VAlign { top, middle, bottom };

struct TextStyle {
  double size_px = 12;
  Colour colour{0, 0, 0};
  bool bold = false;
  HAlign h = HAlign::left;
  VAlign v = VAlign::top;
  bool vertical = false;  //!< rotated 90° counter-clockwise (a y-axis label)
};

class Canvas {
 public:
  explicit Canvas(std::shared_ptr<const Fonts> fonts) : fonts_(std::move(fonts)) {}
  virtual ~Canvas() = default;
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  virtual void fill_rect(const PixelRect& r, Colour c, double opacity = 1.0) = 0;
  virtual void stroke_rect(const PixelRect& r, Colour c, double width_px) = 0;
  /// One connected solid line through the points.
  virtual void polyline(const std::vector<Pt>& pts, Colour c, double width_px) = 0;
  virtual void fill_polygon(const std::vector<Pt>& pts, Colour c, double opacity) = 0;
  /// A dashed line; `pattern` holds on/off lengths [px]. false: not native, the caller
  /// walks the dashes itself.
  virtual bool dashed_polyline(const std::vector<Pt>&, Colour, double, const std::vector<double>&) { return false; }
  virtual void marker(Pt p, MarkerShape shape, double size_px, Colour c, double width_px) = 0;
  /// Draws text aligned at `anchor`; returns its box.
  virtual PixelRect text(const std::string& s, Pt anchor, const TextStyle& style) = 0;
  /// Later primitives are clipped to `r` until unclip().
  virtual void clip(const PixelRect& r) = 0;
  virtual void unclip() = 0;

  [[nodiscard]] double text_width(const std::string& s, double size_px, bool bold = false) const {
    return fonts_->width(s, size_px, bold);
  }
  /// The box a text would take at `anchor`.
  [[nodiscard]] PixelRect text_box(const std::string& s, Pt anchor, const TextStyle& style) const;
  [[nodiscard]] const Fonts& fonts() const { return *fonts_; }

 protected:
  std::shared_ptr<const Fonts> fonts_;
};

class RasterCanvas final : public Canvas {
 public:
  RasterCanvas(int width, int height, std::shared_ptr<const Fonts> fonts);
  void fill_rect(const PixelRect& r, Colour c, double opacity) override;
  void stroke_rect(const PixelRect& r, Colour c, double width_px) override;
  void polyline(const std::vector<Pt>& pts, Colour c, double width_px) override;
  void fill_polygon(const std::vector<Pt>& pts, Colour c, double opacity) override;
  void marker(Pt p, MarkerShape shape, double size_px, Colour c, double width_px) override;
  PixelRect text(const std::string& s, Pt anchor, const TextStyle& style) override;
  void clip(const PixelRect& r) override;
  void unclip() override;
  [[nodiscard]] const cv::Mat& image() const { return img_; }

 private:
  cv::Mat target();  // the clipped view
  cv::Mat img_;
  cv::Rect clip_;
  bool clipped_ = false;
};

class SvgCanvas final : public Canvas {
 public:
  SvgCanvas(int width, int height, std::shared_ptr<const Fonts> fonts);
  void fill_rect(const PixelRect& r, Colour c, double opacity) override;
  void stroke_rect(const PixelRect& r, Colour c, double width_px) override;
  void polyline(const std::vector<Pt>& pts, Colour c, double width_px) override;
  void fill_polygon(const std::vector<Pt>& pts, Colour c, double opacity) override;
  bool dashed_polyline(const std::vector<Pt>& pts, Colour c, double width_px, const std::vector<double>& pattern) override;
  void marker(Pt p, MarkerShape shape, double size_px, Colour c, double width_px) override;
  PixelRect text(const std::string& s, Pt anchor, const TextStyle& style) override;
  void clip(const PixelRect& r) override;
  void unclip() override;
  [[nodiscard]] std::string document() const;

 private:
  int width_, height_;
  std::ostringstream body_;
  int clip_id_ = 0;
  bool clipped_ = false;
};

/// The outline of a marker shape centred at p (empty for dot and circle, drawn natively).
std::vector<std::vector<Pt>> marker_outline(Pt p, MarkerShape shape, double size_px);

}  // namespace cablelash::plot::detail
