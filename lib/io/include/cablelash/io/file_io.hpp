#pragma once
// Whole-file reading and all-or-nothing writing.
#include <string>
#include <string_view>

namespace cablelash {

/// Reads a whole file into memory with one open and reads to its end, so FIFOs, pipes,
/// `<(...)` and /dev/stdin work like files; "-" is stdin. Throws InputError naming the
/// path if it cannot.
[[nodiscard]] std::string read_file(const std::string& path);

/// Writes `contents` to `path` whole or not at all: an OutputSet of one file (see
/// output_set.hpp: temporary + rename, devices and FIFOs written directly, symbolic links
/// resolved). On any failure OutputError names the path.
void write_file_atomically(const std::string& path, std::string_view contents);

/// Installs handlers for SIGINT, SIGTERM, SIGHUP and SIGPIPE that remove the temporaries
/// of outputs being written, put back files an unfinished output set had replaced, and
/// exit with 128 + the signal (130 for SIGINT, 143 for SIGTERM). For programs (main).
void install_output_cleanup_on_signals();

}  // namespace cablelash
