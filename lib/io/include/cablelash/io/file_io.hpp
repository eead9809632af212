#pragma once
// Whole-file reading and all-or-nothing writing.
#include <string>
#include <string_view>

namespace cablelash {

/// Reads a whole file into memory. Throws InputError naming the path if it cannot.
[[nodiscard]] std::string read_file(const std::string& path);

/// Writes `contents` to `path` whole or not at all: the bytes go to a temporary file in
/// the same folder, are flushed, and the temporary is renamed over `path` (atomic on
/// POSIX). On any failure the temporary is removed and OutputError names the path.
void write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace cablelash
