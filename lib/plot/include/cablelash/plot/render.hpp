#pragma once
// Drawing a Figure: pixels through OpenCV's primitives (anti-aliased, text through
// FreeType with DejaVu Sans, Hershey when that is missing), PNG encoded in memory, or an
// SVG document written by this layer. The rendered image keeps its layout (where each
// panel's plot area is and which data range it shows, where the legend and the tick
// labels are) so callers and tests can map data to pixels.
//
// Speed: a series of many points is decimated per pixel column (first, min, max, last of
// each column) when its x increases, or by dropping points that fall on the pixel of
// the previous one otherwise; the drawn envelope is the same, the cost O(n) + O(width).
#include <cstdint>
#include <string>
#include <vector>

#include "cablelash/plot/figure.hpp"

namespace cablelash::plot {

/// A rectangle in pixels: left, top, width, height.
struct PixelRect {
  double x = 0, y = 0, w = 0, h = 0;
  [[nodiscard]] bool contains(double px, double py) const noexcept {
    return px >= x && px <= x + w && py >= y && py <= y + h;
  }
};

/// An axis as drawn: the range shown and whether it is logarithmic.
struct AxisScale {
  double lo = 0.0, hi = 1.0;
  bool log = false;
  /// Fraction 0..1 of the way from lo to hi (in log10 on a log axis); NaN if not drawable.
  [[nodiscard]] double fraction(double v) const noexcept;
};

/// Where one panel went.
struct PanelLayout {
  PixelRect plot;                        //!< the plot area inside the axes frame
  AxisScale x, y, y2;
  bool has_y2 = false;
  std::vector<PixelRect> tick_labels;    //!< every tick label drawn (x, y, y2, colour bar)
  std::vector<std::string> tick_texts;   //!< their texts, same order
  PixelRect legend;                      //!< w = 0 when there is none
  PixelRect colour_bar;                  //!< w = 0 when there is none
  AxisScale colour;                      //!< the colour bar's value range
  std::vector<std::string> cell_texts;   //!< the heatmap's cell texts drawn, row by row

  /// Pixel position (x right, y down; pixel centres at integer + 0.5) of data (x, y).
  [[nodiscard]] double px(double x_value) const noexcept;
  [[nodiscard]] double py(double y_value, bool secondary = false) const noexcept;
};

/// A rendered raster image: rows of 8-bit RGB.
struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;         //!< width * height * 3
  std::vector<PanelLayout> panels;       //!< one per Figure::panels, same order
  bool freetype = true;                  //!< false: Hershey fallback was used

  [[nodiscard]] Colour at(int x, int y) const;
};

/// Draws the figure. Throws DataError (Figure::validate) for malformed figures.
[[nodiscard]] Image render(const Figure& figure);

/// PNG bytes of an image (libpng; 8-bit RGB). Throws SolverError if libpng fails.
[[nodiscard]] std::vector<std::uint8_t> encode_png(const Image& image);

/// The figure as a standalone SVG document (same layout as the raster).
[[nodiscard]] std::string render_svg(const Figure& figure);

/// The image format a file name asks for: "png" for *.png, "svg" for *.svg (either case).
/// UsageError naming `flag` for any other ending (a *.jpg written as PNG would lie).
[[nodiscard]] std::string figure_format_for(const std::string& path, const std::string& flag);

/// The figure's file contents in `format` ("png" or "svg"), for an OutputSet.
[[nodiscard]] std::string encode_figure(const Figure& figure, const std::string& format);

}  // namespace cablelash::plot
