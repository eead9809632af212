#pragma once
// Internal to cablelash::io (CSV reader): where the text comes from. A regular file is
// mapped and fed window by window, releasing the pages behind; anything else (a pipe, a
// device) is read block by block.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <system_error>
#include <vector>

#include "csv_parser.hpp"

namespace cablelash::csv_internal {

struct FileCloser {
  void operator()(std::FILE* f) const noexcept { std::fclose(f); }
};

/// Feeds the file to `step(data, size, eof) -> bytes used` block by block (for what
/// cannot be mapped: pipes, devices); stops early once `stop()` is true.
template <class Step, class Stop>
void feed_file(const std::string& path, Parser& parser, Step step, Stop stop) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(path.c_str(), "rb"));
  if (!f) throw InputError(path + ": cannot open: " + std::strerror(errno));
  const auto total = std::filesystem::file_size(path, ec);
  std::vector<char> buf(kBlockBytes);
  std::size_t have = 0;
  std::size_t consumed_total = 0;
  bool eof = false;
  while (!eof) {
    if (have == buf.size()) buf.resize(buf.size() * 2);  // one record longer than a block
    const std::size_t got = std::fread(buf.data() + have, 1, buf.size() - have, f.get());
    if (got == 0) {
      if (std::ferror(f.get())) throw InputError(path + ": read failed: " + std::strerror(errno));
      eof = true;
    }
    have += got;
    const std::size_t used = step(buf.data(), have, eof);
    consumed_total += used;
    if (!ec) parser.reserve_for(static_cast<std::size_t>(total), consumed_total);
    std::memmove(buf.data(), buf.data() + used, have - used);
    have -= used;
    if (stop()) return;
  }
}

/// Feeds [base, base+size) to parser.consume_parallel window by window: a small first
/// window (the header, and the row estimate the columns are reserved from), then
/// kWindowBytes at a time (doubled while one record is longer). After each window
/// `release(upto)`: the text before base + upto is no longer needed.
template <class Release>
void feed_windows(Parser& parser, const char* base, std::size_t size, Release release) {
  std::size_t pos = 0, window = 65536;
  for (;;) {
    const std::size_t len = std::min(window, size - pos);
    const bool eof = pos + len == size;
    const std::size_t used = parser.consume_parallel(base + pos, len, eof);
    pos += used;
    if (eof) return;
    parser.reserve_for(size, pos);
    window = used == 0 ? 2 * len : kWindowBytes;
    release(pos);
  }
}

/// Reads a regular, non-empty file through a read-only mapping, releasing the pages
/// behind the parser as it goes. False (nothing read) if the file cannot be mapped.
bool feed_mapped(const std::string& path, Parser& parser);

}  // namespace cablelash::csv_internal
