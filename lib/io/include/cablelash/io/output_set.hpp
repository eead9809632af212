#pragma once
// The output set of a command: one or several files that are one result, written all or
// nothing. Every file's contents go to a temporary beside it first; only when all are
// written are they renamed into place. Each target that existed is hard-linked to a backup
// first, so if a later rename (or stdout) fails the earlier targets are put back as they
// were: nothing that existed before changes, and no new file is left behind.
//
//   OutputSet out;
//   out.add("log.csv", format_csv(columns, comments));
//   out.add("log.csv.meta.json", format_json(meta, "log.csv.meta.json"));
//   out.commit();   // OutputError naming the path on failure
//
// "-" is stdout; targets that are not regular files (devices such as /dev/null, FIFOs,
// sockets) and anything under /dev or /proc (/dev/stdout, /dev/fd/N) are opened and
// written directly, never renamed onto; these go after the files are in place, and a
// failure there rolls the files back too. A symbolic link keeps pointing where it did:
// its target is replaced. Two outputs onto the same file (the same device and inode, or
// the same path after resolving ".." and links) are refused before anything is written;
// several outputs onto one character device (/dev/null) are fine.
//
// Temporaries are named ".NAME.cablelash.tmp-PID-HEX" (backups ".cablelash.old-"); a
// signal handled by install_output_cleanup_on_signals() removes them and puts replaced
// files back, and the next commit onto NAME removes those left by dead processes.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cablelash {

/// A path and what names it in messages: the flag ("-o", "--trace") or "the input".
struct NamedPath {
  std::string path;
  std::string name;
};

/// Before any work: UsageError naming both when an output is an existing input file
/// (same device and inode) or two outputs are one file. Inputs that are not regular
/// files (stdin, FIFOs) and "" are skipped.
void require_separate_files(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

class OutputSet {
 public:
  /// Adds a file (or "-" for stdout) and its whole contents. `role` names it in the
  /// message when two outputs collide ("metadata").
  void add(std::string path, std::string contents, std::string role = "");

  /// Writes everything all or nothing (see the top). Throws OutputError naming the path
  /// that failed, UsageError if two outputs resolve to the same file. Call once.
  void commit();

  [[nodiscard]] std::size_t size() const noexcept { return outputs_.size(); }

 private:
  struct Output {
    std::string path, contents, role;
  };
  std::vector<Output> outputs_;
};

/// The JSON text written to files (2-space indent, final newline) after checking that no
/// number in it is NaN or infinite (DataError naming `where` and the JSON pointer).
[[nodiscard]] std::string format_json(const nlohmann::json& doc, const std::string& where);

}  // namespace cablelash
