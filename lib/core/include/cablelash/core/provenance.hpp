#pragma once
// Where a file came from: the exact command line and working folder of the process that
// wrote it (set once by the program's main), and content hashes of the parameters and the
// scenario it used, so `report` can refuse inputs made from different ones and print
// commands that rerun as they ran.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace cablelash {

/// The process's command line and working folder.
struct Invocation {
  std::vector<std::string> argv;
  std::string cwd;
};

/// Records argv and the current folder (main calls it once, before any command runs);
/// CABLELASH_PROVENANCE_CWD, when set and not empty, is recorded as the folder instead
/// (scripts/make-data: "." for the repository's root, no machine's path in shipped data).
void set_invocation(int argc, const char* const* argv);
/// Records `inv` in place of the process's (a program running a command in-process, as
/// `demo` runs each step, records the step's own command line).
void set_invocation(Invocation inv);
/// Forgets the recorded command line: what is made next records none (the Python module's
/// calls on arrays, after a command it ran in-process).
void clear_invocation();
/// What set_invocation recorded; nullopt in a program that never called it (a library user).
[[nodiscard]] const std::optional<Invocation>& invocation();

/// 64-bit FNV-1a of `bytes`, 16 lower-case hex digits.
[[nodiscard]] std::string content_hash(std::string_view bytes);

/// One POSIX shell word that `sh` reads back as `word` exactly: bare when it holds only
/// safe characters, else single-quoted ('\'' for a quote inside).
[[nodiscard]] std::string shell_quote(std::string_view word);

/// `cd CWD && ARGV...`, each word shell-quoted: pasted into `sh`, it runs the command again
/// in the folder it ran in.
[[nodiscard]] std::string shell_command(const Invocation& inv);

}  // namespace cablelash
