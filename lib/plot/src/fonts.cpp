#include "fonts.hpp"

#include <cmath>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <utility>
#include <vector>

#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

namespace cablelash::plot::detail {

struct Fonts::Impl {
  cv::Ptr<cv::freetype::FreeType2> regular, bold;
  std::mutex mutex;  // FreeType2 objects are not thread-safe
};

namespace {

// FreeType draws a text's ink from about 0.2 em below the origin it is given; the box
// convention here is the em square starting at the top of the ink of capitals.
constexpr double kFreetypeTop = 0.2;
// Hershey simplex: capital height 22 px at scale 1, drawn from its baseline.
constexpr double kHersheyCap = 22.0;

int px(double v) { return static_cast<int>(std::lround(v)); }

}  // namespace

std::shared_ptr<const Fonts> Fonts::load(const std::string& dir) {
  static std::mutex cache_mutex;
  static std::map<std::string, std::shared_ptr<const Fonts>> cache;
  const std::lock_guard lock(cache_mutex);
  if (auto it = cache.find(dir); it != cache.end()) return it->second;
  auto fonts = std::make_shared<Fonts>();
  fonts->impl_ = std::make_shared<Impl>();
  const std::filesystem::path regular = std::filesystem::path(dir) / "DejaVuSans.ttf";
  const std::filesystem::path bold = std::filesystem::path(dir) / "DejaVuSans-Bold.ttf";
  std::error_code ec;
  if (std::filesystem::is_regular_file(regular, ec)) {
    try {
      fonts->impl_->regular = cv::freetype::createFreeType2();
      fonts->impl_->regular->loadFontData(regular.string(), 0);
      fonts->impl_->bold = cv::freetype::createFreeType2();
      fonts->impl_->bold->loadFontData(std::filesystem::is_regular_file(bold, ec) ? bold.string() : regular.string(), 0);
      fonts->freetype_ = true;
    } catch (const cv::Exception& e) {
      std::cerr << "cablelash plot: note: FreeType cannot load " << regular.string() << " (" << e.what()
                << "); using OpenCV's Hershey font\n";
    }
  } else {
    std::cerr << "cablelash plot: note: " << regular.string()
              << " not found (Debian: fonts-dejavu-core); using OpenCV's Hershey font\n";
  }
  cache.emplace(dir, fonts);
  return fonts;
}

std::string Fonts::ascii(const std::string& text) {
  static const std::vector<std::pair<std::string, std::string>> table = {
      {"°", " deg"}, {"ζ", "zeta"}, {"ω", "omega"}, {"σ", "sigma"}, {"±", "+-"}, {"−", "-"},
      {"–", "-"},    {"—", "-"},    {"µ", "u"},     {"μ", "u"},     {"²", "^2"}, {"θ", "theta"},
      {"χ", "chi"},  {"·", "*"},    {"×", "x"},     {"≤", "<="},    {"≥", ">="}, {"→", "->"},
      {"Δ", "d"},    {"τ", "tau"},  {"λ", "lambda"}, {"⁻", "-"},    {"¹", "1"},  {"³", "3"}};
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      out += text[i++];
      continue;
    }
    bool found = false;
    for (const auto& [from, to] : table)
      if (text.compare(i, from.size(), from) == 0) {
        out += to;
        i += from.size();
        found = true;
        break;
      }
    if (found) continue;
    std::size_t len = c >= 0xF0 ? 4 : c >= 0xE0 ? 3 : c >= 0xC0 ? 2 : 1;
    out += '?';
    i += len;
  }
  return out;
}

double Fonts::width(const std::string& text, double size_px, bool bold) const {
  if (text.empty()) return 0.0;
  if (freetype_) {
    const std::lock_guard lock(impl_->mutex);
    int baseline = 0;
    const auto& f = bold ? impl_->bold : impl_->regular;
    return f->getTextSize(text, std::max(1, px(size_px)), -1, &baseline).width;
  }
  int baseline = 0;
  const double scale = 0.72 * size_px / kHersheyCap;
  return cv::getTextSize(ascii(text), cv::FONT_HERSHEY_SIMPLEX, scale, bold ? 2 : 1, &baseline).width;
}

void Fonts::draw(cv::Mat& img, const std::string& text, double x, double y, double size_px, const cv::Scalar& bgr,
                 bool bold) const {
  if (text.empty()) return;
  if (freetype_) {
    const std::lock_guard lock(impl_->mutex);
    const auto& f = bold ? impl_->bold : impl_->regular;
    f->putText(img, text, cv::Point(px(x), px(y - kFreetypeTop * size_px)), std::max(1, px(size_px)), bgr, -1,
               cv::LINE_AA, false);
    return;
  }
  const double scale = 0.72 * size_px / kHersheyCap;
  cv::putText(img, ascii(text), cv::Point(px(x), px(y + 0.78 * size_px)), cv::FONT_HERSHEY_SIMPLEX, scale, bgr,
              bold ? 2 : 1, cv::LINE_AA);
}

}  // namespace cablelash::plot::detail
