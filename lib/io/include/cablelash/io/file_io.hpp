#pragma once
// Whole-file reading; writing is OutputSet's (output_set.hpp).
#include <string>
#include <string_view>

namespace cablelash {

/// Reads a whole file into memory with one open and reads to its end, so FIFOs, pipes,
/// `<(...)` and /dev/stdin work like files; "-" is stdin. Throws InputError naming the
/// path if it cannot.
[[nodiscard]] std::string read_file(const std::string& path);

/// Installs handlers for SIGINT, SIGTERM, SIGHUP and SIGPIPE that remove the temporaries
/// of outputs being written, put back files an unfinished output set had replaced, and
/// exit with 128 + the signal (130 for SIGINT, 143 for SIGTERM). For programs (main).
void install_output_cleanup_on_signals();

}  // namespace cablelash
