#pragma once
// Text for figures: DejaVu Sans through OpenCV's FreeType module, or OpenCV's Hershey
// font when FreeType or the font file is missing (one note on stderr, and characters
// Hershey lacks spelled in ASCII: "ζ" -> "zeta", "°" -> "deg").
//
// A text box is `size_px` high (the em); ink of capitals and descenders lies inside it.
#include <memory>
#include <string>

#include <opencv2/core.hpp>

namespace cablelash::plot::detail {

class Fonts {
 public:
  /// Loads DejaVuSans.ttf and DejaVuSans-Bold.ttf from `dir` (cached per dir).
  static std::shared_ptr<const Fonts> load(const std::string& dir);

  [[nodiscard]] bool freetype() const noexcept { return freetype_; }
  /// Width of `text` at `size_px` [px].
  [[nodiscard]] double width(const std::string& text, double size_px, bool bold) const;
  /// Draws `text` with its box's top-left at (x, y) into `img` (BGR).
  void draw(cv::Mat& img, const std::string& text, double x, double y, double size_px, const cv::Scalar& bgr,
            bool bold) const;
  /// What Hershey can draw of `text` (ASCII only).
  [[nodiscard]] static std::string ascii(const std::string& text);

  struct Impl;
  std::shared_ptr<Impl> impl_;
  bool freetype_ = false;
};

}  // namespace cablelash::plot::detail
