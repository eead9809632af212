#pragma once
// Internal to cablelash::report: the Markdown the report is written in (text escaped into
// code spans or backslash-escaped), its tables and images, and the figures drawn before
// anything is written.
#include <cstdint>
#include <functional>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cablelash/core/format.hpp"
#if CABLELASH_REPORT_FIGURES
#include "cablelash/plot/render.hpp"
#endif

namespace cablelash::report::detail {

// ---- Markdown pieces. Text from files goes into code spans or is backslash-escaped
// (Markdown escaping, not HTML: cmark escapes for HTML).

std::string md_text(const std::string& s);
std::string code(const std::string& s);
std::string code_block(const std::string& s, const std::string& lang = "sh");

inline std::string num(double v) { return message_number(v); }

inline std::string opt_num(const std::optional<double>& v, double scale = 1.0) { return v ? num(*v * scale) : "–"; }

class Markdown {
 public:
  void h1(const std::string& s) { out_ << "# " << s << "\n\n"; }
  void h2(const std::string& s) {
    out_ << "## " << s << "\n\n";
    sections.push_back(s);
  }
  void h3(const std::string& s) { out_ << "### " << s << "\n\n"; }
  void para(const std::string& s) { out_ << s << "\n\n"; }
  void raw(const std::string& s) { out_ << s; }
  /// A table; `numeric` marks right-aligned columns.
  void table(const std::vector<std::string>& head, const std::vector<std::vector<std::string>>& rows,
             const std::vector<bool>& numeric = {}) {
    out_ << "|";
    for (const auto& h : head) out_ << " " << h << " |";
    out_ << "\n|";
    for (std::size_t i = 0; i < head.size(); ++i) out_ << (i < numeric.size() && numeric[i] ? "---:|" : "---|");
    out_ << "\n";
    for (const auto& r : rows) {
      out_ << "|";
      for (const auto& c : r) out_ << " " << (c.empty() ? " " : c) << " |";
      out_ << "\n";
    }
    out_ << "\n";
  }
  void image(const std::string& alt, const std::string& file) { out_ << "![" << md_text(alt) << "](" << file << ")\n\n"; }
  [[nodiscard]] std::string str() const { return out_.str(); }
  std::vector<std::string> sections;

 private:
  std::ostringstream out_;
};

struct PendingFigure {
  std::string file;     // name inside the output dir
  std::string alt;
  std::vector<std::uint8_t> png;
};

/// Draws a figure now (so a failure happens before anything is written).
class Figures {
 public:
  Figures(bool on, double dpi, int width_px, int height_px) : on_(on), dpi_(dpi), width_(width_px), height_(height_px) {}
#if CABLELASH_REPORT_FIGURES
  void add(Markdown& md, const std::string& file, const std::string& alt, const std::function<plot::Figure()>& make) {
    if (!on_) return;
    plot::Figure f = make();
    if (width_ > 0 && height_ > 0) {
      f.width_px = width_;
      f.height_px = height_;
    }
    if (dpi_ > 0) {
      // The same physical size at another resolution, unless the size is given.
      if (width_ <= 0) {
        f.width_px = static_cast<int>(f.width_px * dpi_ / f.dpi);
        f.height_px = static_cast<int>(f.height_px * dpi_ / f.dpi);
      }
      f.dpi = dpi_;
    }
    list.push_back({file, alt, plot::encode_png(plot::render(f))});
    md.image(alt, file);
  }
#endif
  std::vector<PendingFigure> list;

 private:
  bool on_;
  double dpi_;
  int width_, height_;
};

/// The command that made a file: as it recorded it (argv and folder), else reconstructed.
void command_block(Markdown& md, const std::string& what, const std::string& tool, const std::string& version,
                   const nlohmann::json& doc, const std::string& reconstructed);

}  // namespace cablelash::report::detail
