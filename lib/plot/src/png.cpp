// PNG encoding of a rendered Image with libpng. Not OpenCV's imencode: Debian's
// libopencv_imgcodecs pulls in GDAL, poppler, HDF5, database clients and more (about 120
// shared libraries), which every start of the executable paid for (issue 17, "Start-up").
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

#include "cablelash/core/error.hpp"
#include "cablelash/plot/render.hpp"

namespace cablelash::plot {
namespace {

/// Where libpng's error callback leaves its message before it long-jumps back.
struct PngSink {
  std::vector<std::uint8_t>* bytes;
  char error[256];
};

void append_bytes(png_structp png, png_bytep data, png_size_t length) {
  auto* sink = static_cast<PngSink*>(png_get_io_ptr(png));
  sink->bytes->insert(sink->bytes->end(), data, data + length);
}

void flush_nothing(png_structp) {}

void on_error(png_structp png, png_const_charp message) {
  auto* sink = static_cast<PngSink*>(png_get_error_ptr(png));
  std::snprintf(sink->error, sizeof sink->error, "%s", message);
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

/// Writes the image through libpng; false with sink.error on failure. Only trivially
/// destructible locals here: an error long-jumps back to the setjmp below.
bool write_png(png_structp png, png_infop info, const Image& image, PngSink& sink) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, &sink, append_bytes, flush_nothing);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Figures are flat colours and lines: the sub filter with fast zlib compresses them
  // about as well as the adaptive filters at a fraction of the time.
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_compression_level(png, 3);
  png_write_info(png, info);
  const auto* row = image.rgb.data();
  const std::size_t stride = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y, row += stride) png_write_row(png, const_cast<png_bytep>(row));
  png_write_end(png, info);
  return true;
}

}  // namespace

std::vector<std::uint8_t> encode_png(const Image& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw SolverError("PNG encoding: the image is " + std::to_string(image.width) + " x " +
                      std::to_string(image.height) + " px with " + std::to_string(image.rgb.size()) +
                      " bytes, not 3 per pixel");
  std::vector<std::uint8_t> bytes;
  PngSink sink{&bytes, {}};
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning);
  if (png == nullptr) throw SolverError("PNG encoding: libpng could not start (out of memory)");
  png_infop info = png_create_info_struct(png);
  const bool ok = info != nullptr && write_png(png, info, image, sink);
  png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
  if (!ok) throw SolverError(std::string("PNG encoding failed (libpng): ") + (sink.error[0] ? sink.error : "out of memory"));
  return bytes;
}

}  // namespace cablelash::plot
