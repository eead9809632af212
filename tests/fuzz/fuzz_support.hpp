#pragma once
// Shared by the libFuzzer targets: the property every target checks is that bad input
// ends as a cablelash::Error (a message and an exit code), never as another exception,
// a crash, a sanitizer report or a hang. Other exceptions escape and libFuzzer reports
// them; `expect` aborts on a broken invariant.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>

namespace cablelash::fuzz {

inline void expect(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "fuzz invariant broken: %s\n", what);
    std::abort();
  }
}

/// A file holding `bytes`, for readers that take a path (one per process, rewritten).
inline std::string scratch_file(std::string_view bytes, const char* suffix) {
  static const std::string dir = [] {
    const char* tmp = std::getenv("TMPDIR");
    return std::string(tmp ? tmp : "/tmp");
  }();
  const std::string path = dir + "/cablelash-fuzz-" + std::to_string(getpid()) + suffix;
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return path;
}

}  // namespace cablelash::fuzz
