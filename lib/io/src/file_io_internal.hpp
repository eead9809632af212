#pragma once
// Internal to cablelash::io: the temporary-file steps shared by write_file_atomically
// and OutputSet.
#include <string>
#include <string_view>

namespace cablelash::detail {

/// Writes `contents` to a new temporary file beside `path`, flushed to disk, and returns
/// its name. On failure removes it and throws OutputError naming `path`.
[[nodiscard]] std::string write_temporary_beside(const std::string& path, std::string_view contents);

/// A hard link (or, where links are not possible, a copy) of the existing file `path`
/// beside it, to restore it from; returns its name. Throws OutputError naming `path`.
[[nodiscard]] std::string backup_beside(const std::string& path);

}  // namespace cablelash::detail
