#pragma once
// The output set of a command: every file it writes, declared before the work and written
// all or nothing after it. The only way cablelash writes a file (docs: output-set.md).
//
//   OutputSet out;
//   out.add_input(args.params, "--params");          // no output may be an input
//   out.declare(args.output, "-o");                  // every output, before any work
//   out.declare(args.summary, "--summary");
//   out.check();        // collisions, one stdout at most, folders writable: before the work
//   ... compute ...
//   out.set(args.output, table);                     // contents of what was declared
//   out.set(args.summary, json);
//   out.commit();       // all or nothing; OutputError naming the path on failure
//
// check() refuses (UsageError, exit 2) an output onto an input or onto another output (by
// device and inode, and by the resolved path for files not made yet), more than one output
// on stdout ("-" and /dev/stdout alike), and (OutputError, exit 73) an output whose folder
// does not exist or is not writable, or that is a folder. commit() checks again (outputs
// added after check() too), then: every file's contents to a temporary beside it; each
// target that existed hard-linked to a backup; all renamed into place; devices, FIFOs and
// stdout last. All backups are kept until the last rename: if anything fails, or a signal
// comes (install_output_cleanup_on_signals), every target is put back as it was, new files
// and folders are removed, and nothing that existed before changes.
//
// "-" is stdout; targets that are not regular files (devices such as /dev/null, FIFOs,
// sockets) and anything under /dev or /proc (/dev/stdout, /dev/fd/N) are opened and
// written directly, never renamed onto. A symbolic link keeps pointing where it did: its
// target is replaced. Several outputs onto one character device (/dev/null) are fine.
//
// Temporaries are named ".NAME.cablelash.tmp-PID-HEX" (backups ".cablelash.old-"); the
// next commit onto NAME removes those left by dead processes.
//
// Test hook: with CABLELASH_TEST_PAUSE_IN_COMMIT=SECONDS in the environment, commit()
// prints "cablelash: test: paused in commit" on stderr after the first file is renamed
// into place and sleeps, so a test can send a signal while the set is half written.
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace cablelash {

/// A path and what names it in messages: the flag ("-o", "--trace") or "the input".
struct NamedPath {
  std::string path;
  std::string name;
};

/// The append-only journal of a resumable run (a sweep's `<output>.partial`), owned by an
/// OutputSet (OutputSet::journal). It is whole lines, one write each, so a killed process
/// leaves whole lines or one torn last line. Its first line is the set's `marker`: a file
/// at its path that does not start so is not the set's own and is refused, never
/// truncated or removed. A successful commit removes the journal; a failed one keeps it
/// (to resume from).
class Journal {
 public:
  Journal(std::string path, std::string flag, std::string marker);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  /// The file exists and starts with the marker (or is empty): one this set may reuse.
  [[nodiscard]] bool exists() const;
  /// Starts the journal afresh: truncated, `head` (which starts with the marker) written.
  void start(const std::string& head);
  /// Continues the existing journal after its first `bytes` bytes (a torn last line cut off).
  void resume_at(std::size_t bytes);
  /// Appends whole lines in one write.
  void append(std::string_view text);
  /// The open journal (read and append), -1 before start() or resume_at(): what
  /// OutputSet::set_from_fd copies when the journal is the finished output.
  [[nodiscard]] int fd() const noexcept { return fd_; }

 private:
  friend class OutputSet;
  void refuse_if_foreign() const;  // OutputError if the file exists and is not a journal
  void remove() noexcept;
  std::string path_, flag_, marker_;
  int fd_ = -1;
};

class OutputSet {
 public:
  OutputSet();
  ~OutputSet();
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;

  /// An input of the command (`flag` names it: "--params", "the log"): no output may be
  /// it. "", "-" and inputs that are not regular files (FIFOs, devices) are skipped.
  void add_input(std::string path, std::string flag);

  /// Declares an output before the work; its contents come with set(). "" is skipped.
  /// `flag` names it in messages ("-o", "--summary", "the metrics (-o + .metrics.json)").
  void declare(std::string path, std::string flag);

  /// A folder the outputs declared in it go to (report, demo): created by commit() if
  /// missing, removed again if the commit fails and it was new.
  void folder(std::string dir, std::string flag);

  /// The journal at `path` (see Journal): checked like an output, removed on a successful
  /// commit. One per set.
  Journal& journal(std::string path, std::string flag, std::string marker);

  /// Before the work: UsageError (exit 2) naming both when an output is an input or two
  /// outputs are one file, or more than one goes to stdout; OutputError (exit 73) when an
  /// output's folder is missing or not writable, an output is a folder, or the journal's
  /// path holds a file that is not a journal.
  void check() const;

  /// The contents of a declared output (the path as declared).
  void set(const std::string& path, std::string contents);

  /// The contents of a declared output are what the open file `fd` holds from its start
  /// (read with pread at commit, in chunks: a table of any size without holding it). The
  /// caller keeps `fd` open until commit() returns; the journal's own fd may be it.
  /// `owned`: the set closes `fd` when it is destroyed.
  void set_from_fd(const std::string& path, int fd, bool owned = false);

  /// Declares an output and sets its contents in one step. `role` names it in messages.
  void add(std::string path, std::string contents, std::string role = "");

  /// Checks again, then writes everything all or nothing (see the top). Throws OutputError
  /// naming the path that failed; std::logic_error if a declared output has no contents.
  /// Call once.
  void commit();

  [[nodiscard]] std::size_t size() const noexcept { return outputs_.size(); }

 private:
  struct Output {
    std::string path, role, contents;
    bool has_contents = false;
    int source_fd = -1;  //!< the contents are this file's (set_from_fd), not `contents`
  };
  std::vector<NamedPath> inputs_;
  std::vector<Output> outputs_;
  std::vector<NamedPath> folders_;
  std::unique_ptr<Journal> journal_;
  std::vector<int> owned_fds_;  // set_from_fd(..., true)
};

/// The default name of a file that goes beside `output` (`output` + `suffix`: "run.csv" ->
/// "run.csv.metrics.json"), or "" where `output` cannot have one beside it: stdout, a
/// device, a FIFO, anything under /dev or /proc.
[[nodiscard]] std::string beside(const std::string& output, const std::string& suffix);

/// Before any work, for commands that write through a library call: OutputSet::check() of
/// these inputs and outputs.
void require_separate_files(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs);

/// The JSON text written to files (2-space indent, final newline) after checking that no
/// number in it is NaN or infinite (DataError naming `where` and the JSON pointer).
[[nodiscard]] std::string format_json(const nlohmann::json& doc, const std::string& where);

}  // namespace cablelash
