// Which inputs are MAT files: by name or by their first bytes (built with or without
// matio, so a build without it still says why it does not read one).
#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <memory>

#include "mat_reader.hpp"

namespace cablelash::mat_internal {

bool starts_like_mat(std::string_view first_bytes) {
  if (first_bytes.rfind("MATLAB 5.0 MAT-file", 0) == 0 || first_bytes.rfind("MATLAB 7.3 MAT-file", 0) == 0) return true;
  if (first_bytes.size() < 128) return false;
  // Bytes 124-125: the version (0x0100 v5, 0x0200 v7.3) in the writer's byte order, which
  // bytes 126-127 tell: "IM" little-endian, "MI" big-endian.
  const auto b = [&](std::size_t i) { return static_cast<unsigned char>(first_bytes[i]); };
  const std::string_view mark = first_bytes.substr(126, 2);
  const unsigned version = mark == "IM" ? b(124) | (b(125) << 8) : mark == "MI" ? (b(124) << 8) | b(125) : 0;
  return version == 0x0100 || version == 0x0200;
}

bool is_mat_path(const std::string& path) {
  if (path.size() >= 4) {
    std::string ext = path.substr(path.size() - 4);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".mat") return true;
  }
  // Only a regular file is looked into: a FIFO or stdin cannot be read twice.
  struct stat st {};
  if (path == "-" || ::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) return false;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!f) return false;  // the CSV reader names the cause
  char head[128] = {};
  const std::size_t got = std::fread(head, 1, sizeof head, f.get());
  return starts_like_mat(std::string_view(head, got));
}

}  // namespace cablelash::mat_internal
