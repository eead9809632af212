// A figure rendered and encoded: raster (RGB, PNG) or SVG, the format from a file name.
#include "cablelash/plot/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <cctype>
#include <filesystem>

#include <opencv2/imgproc.hpp>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/plot/ticks.hpp"
#include "canvas.hpp"
#include "render_parts.hpp"

namespace cablelash::plot {

using namespace render_detail;

Colour Image::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3;
  return {rgb[i], rgb[i + 1], rgb[i + 2]};
}
Image render(const Figure& figure) {
  figure.validate();
  auto fonts = detail::Fonts::load(figure.font_dir);
  detail::RasterCanvas canvas(figure.width_px, figure.height_px, fonts);
  Image out;
  out.panels = Renderer(figure, canvas).draw();
  out.width = figure.width_px;
  out.height = figure.height_px;
  out.freetype = fonts->freetype();
  cv::Mat rgb;
  cv::cvtColor(canvas.image(), rgb, cv::COLOR_BGR2RGB);
  out.rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  return out;
}

std::string render_svg(const Figure& figure) {
  figure.validate();
  auto fonts = detail::Fonts::load(figure.font_dir);
  detail::SvgCanvas canvas(figure.width_px, figure.height_px, fonts);
  Renderer(figure, canvas).draw();
  return canvas.document();
}

std::string figure_format_for(const std::string& path, const std::string& flag) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (ext == ".png" || ext == ".svg") return ext.substr(1);
  if (path == "-" || path.rfind("/dev/", 0) == 0)
    throw UsageError(flag + " " + quote_for_message(path, 200) +
                     ": the format comes from the file name's ending (.png or .svg); give a file name");
  throw UsageError(flag + " " + quote_for_message(path, 200) + ": cablelash draws PNG (.png) and SVG (.svg), not " +
                   (ext.empty() ? std::string("a file without an ending") : quote_for_message(ext, 20)));
}

std::string encode_figure(const Figure& figure, const std::string& format) {
  if (format == "svg") return render_svg(figure);
  const auto png = encode_png(render(figure));
  return std::string(reinterpret_cast<const char*>(png.data()), png.size());
}

}  // namespace cablelash::plot
