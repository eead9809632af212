#include "cablelash/io/output_set.hpp"

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <system_error>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/io/params_io.hpp"
#include "file_io_internal.hpp"

namespace cablelash {

namespace fs = std::filesystem;

std::string format_json(const nlohmann::json& doc, const std::string& where) {
  require_finite_numbers(doc, where);
  return doc.dump(2) + "\n";
}

namespace {

/// The file a path names once ".." and symbolic links are resolved (the path itself
/// need not exist, its folder may not either; a link may point to a file not yet there).
std::string resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::absolute(path, ec);
  for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  const fs::path canonical = fs::weakly_canonical(p, ec);
  return ec ? p.lexically_normal().string() : canonical.string();
}

/// Paths under /dev and /proc are never renamed onto: /dev/stdout, /dev/null, /dev/fd/N.
bool in_device_folder(const std::string& path) {
  std::error_code ec;
  const std::string abs = fs::absolute(path, ec).lexically_normal().string();
  return abs.rfind("/dev/", 0) == 0 || abs.rfind("/proc/", 0) == 0;
}

/// Names of the standard output besides "-".
bool names_stdout(const std::string& path) {
  if (path == "-") return true;
  std::error_code ec;
  const std::string abs = fs::absolute(path, ec).lexically_normal().string();
  return abs == "/dev/stdout" || abs == "/dev/fd/1" || abs == "/proc/self/fd/1";
}

/// How an output reaches its target.
enum class Way {
  to_stdout,  ///< "-"
  direct,     ///< a device, FIFO, socket or anything under /dev, /proc: opened and written
  replace,    ///< a regular file (or none yet): temporary beside it, renamed onto it
};

/// One output as the set will write it.
struct Target {
  Way way = Way::replace;
  std::string file;                   //!< what is written or replaced (symbolic links resolved)
  std::string key;                    //!< the resolved path, to compare files that do not exist yet
  std::optional<std::pair<dev_t, ino_t>> id;  //!< the existing file's identity
  bool char_device = false;           //!< /dev/null and the like: may take several outputs
  unsigned mode = 0644;               //!< permissions of the replacement (those of the old file)
};

std::string label(const std::string& path, const std::string& role) {
  const std::string shown = path == "-" ? "- (stdout)" : quote_for_message(path, 200);
  return role.empty() ? shown : role + " " + shown;
}

Target classify(const std::string& path, const std::string& role) {
  Target t;
  if (path == "-") {
    t.way = Way::to_stdout;
    struct stat st {};
    if (::fstat(STDOUT_FILENO, &st) == 0) {
      t.id = std::pair{st.st_dev, st.st_ino};
      t.char_device = S_ISCHR(st.st_mode);
    }
    return t;
  }
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists) {
    t.id = std::pair{st.st_dev, st.st_ino};
    if (S_ISDIR(st.st_mode)) throw OutputError(label(path, role) + ": is a directory, not a file");
    t.char_device = S_ISCHR(st.st_mode);
  }
  if (in_device_folder(path) || (exists && !S_ISREG(st.st_mode))) {
    t.way = Way::direct;
    t.file = path;
    return t;
  }
  t.way = Way::replace;
  t.key = resolved(path);
  struct stat lst {};
  const bool is_link = ::lstat(path.c_str(), &lst) == 0 && S_ISLNK(lst.st_mode);
  t.file = is_link ? t.key : path;  // a symbolic link's target is replaced, the link stays
  if (exists) t.mode = static_cast<unsigned>(st.st_mode & 07777);
  return t;
}

bool same_file(const Target& a, const Target& b) {
  if (a.id && b.id) return *a.id == *b.id && !(a.char_device && b.char_device);
  if (a.way == Way::to_stdout || b.way == Way::to_stdout) return a.way == b.way;
  if (a.id || b.id) return false;
  if (a.way == Way::direct || b.way == Way::direct) return a.way == b.way && a.file == b.file;
  return a.key == b.key;
}

/// The folder a file goes to ("." for a bare name).
fs::path folder_of(const std::string& file) {
  const fs::path parent = fs::path(file).parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

/// Is `dir` one of `made` (folders the set creates) or inside one?
bool inside_any(const fs::path& dir, const std::vector<NamedPath>& made) {
  const std::string d = resolved(dir.string());
  for (const NamedPath& f : made) {
    const std::string m = resolved(f.path);
    if (d == m || (d.size() > m.size() && d.compare(0, m.size(), m) == 0 && d[m.size()] == '/')) return true;
  }
  return false;
}

/// OutputError unless files can be made in `dir`; a folder the set creates counts as
/// writable where its nearest existing ancestor is.
void require_writable_folder(const fs::path& dir, const std::string& what, const std::vector<NamedPath>& made) {
  std::error_code ec;
  fs::path d = dir;
  if (!fs::exists(d, ec)) {
    if (!inside_any(d, made))
      throw OutputError(what + ": folder " + quote_for_message(d.string(), 200) + " does not exist");
    while (!d.empty() && !fs::exists(d, ec)) d = d.parent_path();
    if (d.empty()) d = ".";
  }
  if (!fs::is_directory(d, ec))
    throw OutputError(what + ": " + quote_for_message(d.string(), 200) + " is not a folder");
  if (::access(d.c_str(), W_OK | X_OK) != 0)
    throw OutputError(what + ": folder " + quote_for_message(d.string(), 200) + " is not writable: " +
                      std::strerror(errno));
}

/// A target being replaced: its temporary, and the backup of what was there.
struct Staged {
  std::string path, tmp, backup;  // backup "" if the target did not exist
  detail::PendingSlot slot = detail::kNoSlot;
  bool renamed = false;
};

/// A folder the commit made, removed again on failure.
struct MadeFolder {
  std::string path;
  detail::PendingSlot slot = detail::kNoSlot;
};

/// Puts every renamed target back as it was; removes temporaries and backups, then the
/// folders this commit made.
void roll_back(std::vector<Staged>& staged, std::vector<MadeFolder>& made) noexcept {
  for (auto it = staged.rbegin(); it != staged.rend(); ++it) {
    if (it->renamed) {
      if (!it->backup.empty()) {
        if (std::rename(it->backup.c_str(), it->path.c_str()) == 0) it->backup.clear();
      } else {
        ::unlink(it->path.c_str());
      }
    } else if (!it->tmp.empty()) {
      ::unlink(it->tmp.c_str());
    }
    if (!it->backup.empty()) ::unlink(it->backup.c_str());
    detail::pending_release(it->slot);
  }
  for (auto it = made.rbegin(); it != made.rend(); ++it) {
    ::rmdir(it->path.c_str());
    detail::pending_release(it->slot);
  }
}

/// An output's contents to `fd`: its string, or the file it was set from.
template <class Output>
void write_contents(int fd, const Output& o, const std::string& name) {
  if (o.source_fd >= 0) detail::copy_all(o.source_fd, fd, name);
  else detail::write_all(fd, o.contents, name);
}

template <class Output>
void write_stdout(const Output& o) {
  std::cout.flush();
  write_contents(STDOUT_FILENO, o, "stdout");
}

/// A device, FIFO or /dev path: opened as it is (no temporary, no rename) and written.
template <class Output>
void write_direct(const std::string& path, const Output& o) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw OutputError(path + ": cannot write: " + std::strerror(errno));
  try {
    write_contents(fd, o, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw OutputError(path + ": write failed: " + std::strerror(errno));
}

/// The test hook (see the header): seconds to pause after the first rename, 0 for none.
unsigned test_pause_seconds() {
  const char* v = std::getenv("CABLELASH_TEST_PAUSE_IN_COMMIT");
  if (v == nullptr) return 0;
  const long s = std::strtol(v, nullptr, 10);
  return s > 0 && s < 3600 ? static_cast<unsigned>(s) : 0;
}

}  // namespace

// ---------------------------------------------------------------- journal

Journal::Journal(std::string path, std::string flag, std::string marker)
    : path_(std::move(path)), flag_(std::move(flag)), marker_(std::move(marker)) {}

Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

bool Journal::exists() const {
  struct stat st {};
  return ::stat(path_.c_str(), &st) == 0;
}

void Journal::refuse_if_foreign() const {
  struct stat st {};
  if (::lstat(path_.c_str(), &st) != 0) return;
  const std::string what = label(path_, flag_);
  if (!S_ISREG(st.st_mode))
    throw OutputError(what + ": exists and is not a regular file; move it away or give another -o");
  if (st.st_size == 0) return;  // an empty journal: a run killed before its first line
  std::string head;
  const int fd = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    head.resize(marker_.size());
    const ssize_t n = ::read(fd, head.data(), head.size());
    head.resize(n > 0 ? static_cast<std::size_t>(n) : 0);
    ::close(fd);
  }
  if (head != marker_)
    throw OutputError(what + ": exists and is not a journal of this command (its first line is not \"" +
                      marker_.substr(0, marker_.find('\n')) + "\"); it is left as it is: move it away or give another -o");
}

void Journal::start(const std::string& head) {
  refuse_if_foreign();
  if (fd_ >= 0) ::close(fd_);
  // Read too: a finished journal is the table (OutputSet::set_from_fd).
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd_ < 0) throw OutputError(path_ + ": cannot write: " + std::strerror(errno));
  append(head);
}

void Journal::resume_at(std::size_t bytes) {
  refuse_if_foreign();
  if (::truncate(path_.c_str(), static_cast<off_t>(bytes)) != 0)
    throw OutputError(path_ + ": cannot drop the torn last line: " + std::strerror(errno));
  if (fd_ >= 0) ::close(fd_);
  fd_ = ::open(path_.c_str(), O_RDWR | O_APPEND | O_CLOEXEC);
  if (fd_ < 0) throw OutputError(path_ + ": cannot write: " + std::strerror(errno));
}

void Journal::append(std::string_view text) {
  if (fd_ < 0) throw std::logic_error("Journal::append before start() or resume_at()");
  detail::write_all(fd_, text, path_);
}

void Journal::remove() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

// ---------------------------------------------------------------- the set

OutputSet::OutputSet() = default;
OutputSet::~OutputSet() {
  for (int fd : owned_fds_) ::close(fd);
}

void OutputSet::add_input(std::string path, std::string flag) {
  if (path.empty() || path == "-") return;
  inputs_.push_back({std::move(path), std::move(flag)});
}

void OutputSet::declare(std::string path, std::string flag) {
  if (path.empty()) return;
  outputs_.push_back({std::move(path), std::move(flag), "", false});
}

void OutputSet::folder(std::string dir, std::string flag) {
  if (dir.empty()) return;
  // "rep/" is the folder "rep": its files ("rep/report.md") are inside it, which the
  // comparison of resolved paths sees only without the trailing slash.
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  folders_.push_back({std::move(dir), std::move(flag)});
}

Journal& OutputSet::journal(std::string path, std::string flag, std::string marker) {
  if (journal_) throw std::logic_error("OutputSet: one journal per set");
  journal_ = std::make_unique<Journal>(std::move(path), std::move(flag), std::move(marker));
  return *journal_;
}

void OutputSet::set(const std::string& path, std::string contents) {
  for (Output& o : outputs_)
    if (o.path == path && !o.has_contents) {
      o.contents = std::move(contents);
      o.has_contents = true;
      return;
    }
  throw std::logic_error("OutputSet::set: " + path + " was not declared");
}

void OutputSet::set_from_fd(const std::string& path, int fd, bool owned) {
  if (fd < 0) throw std::logic_error("OutputSet::set_from_fd: " + path + ": no open file");
  if (owned) owned_fds_.push_back(fd);
  for (Output& o : outputs_)
    if (o.path == path && !o.has_contents) {
      o.source_fd = fd;
      o.has_contents = true;
      return;
    }
  throw std::logic_error("OutputSet::set_from_fd: " + path + " was not declared");
}

void OutputSet::add(std::string path, std::string contents, std::string role) {
  outputs_.push_back({std::move(path), std::move(role), std::move(contents), true});
}

void OutputSet::check() const {
  // Folders: each one the set makes must be (or go into) a writable folder.
  for (const NamedPath& f : folders_) {
    std::error_code ec;
    if (fs::exists(f.path, ec) && !fs::is_directory(f.path, ec))
      throw OutputError(label(f.path, f.name) + ": exists and is not a folder");
    fs::path d = f.path;
    while (!d.empty() && !fs::exists(d, ec)) d = d.parent_path();
    require_writable_folder(d.empty() ? fs::path(".") : d, label(f.path, f.name), {});
  }
  // Everything that will be written: the outputs, then the journal.
  std::vector<NamedPath> named;
  for (const Output& o : outputs_) named.push_back({o.path, o.role});
  if (journal_) named.push_back({journal_->path_, journal_->flag_});

  std::vector<Target> targets;
  targets.reserve(named.size());
  for (const NamedPath& n : named) targets.push_back(classify(n.path, n.name));

  // One stdout: two results interleaved there are neither.
  const NamedPath* on_stdout = nullptr;
  for (const NamedPath& n : named) {
    if (!names_stdout(n.path)) continue;
    if (on_stdout != nullptr)
      throw UsageError(label(on_stdout->path, on_stdout->name) + " and " + label(n.path, n.name) +
                       " both go to stdout: give one of them a file");
    on_stdout = &n;
  }
  for (std::size_t i = 0; i < named.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (same_file(targets[i], targets[j]))
        throw UsageError(label(named[j].path, named[j].name) + " and " + label(named[i].path, named[i].name) +
                         " are the same file: give them different names");
  for (const NamedPath& in : inputs_) {
    struct stat st {};
    if (::stat(in.path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;  // only files can be lost
    const std::string in_key = resolved(in.path);
    for (std::size_t i = 0; i < named.size(); ++i) {
      const bool same = targets[i].id ? (targets[i].id->first == st.st_dev && targets[i].id->second == st.st_ino)
                                      : (targets[i].way == Way::replace && targets[i].key == in_key);
      if (same)
        // An input named "the input" (a log) is not "the input the input X".
        throw UsageError(label(named[i].path, named[i].name) + " is " +
                         (in.name == "the input" ? "" : "the input ") + label(in.path, in.name) +
                         ": writing it would destroy the input; give another output name");
    }
  }
  for (std::size_t i = 0; i < named.size(); ++i) {
    const Target& t = targets[i];
    if (t.way == Way::replace) {
      require_writable_folder(folder_of(t.file), label(named[i].path, named[i].name), folders_);
    } else if (t.way == Way::direct && ::access(t.file.c_str(), W_OK) != 0) {
      throw OutputError(label(named[i].path, named[i].name) + ": cannot write: " + std::strerror(errno));
    }
  }
  if (journal_) journal_->refuse_if_foreign();
}

void OutputSet::commit() {
  check();
  std::vector<Target> targets;
  targets.reserve(outputs_.size());
  for (const Output& o : outputs_) {
    if (!o.has_contents) throw std::logic_error("OutputSet::commit: " + o.path + " was declared but not set");
    targets.push_back(classify(o.path, o.role));
  }

  std::vector<Staged> staged;
  std::vector<MadeFolder> made;
  staged.reserve(outputs_.size());
  const unsigned pause = test_pause_seconds();
  try {
    for (const NamedPath& f : folders_) {
      // Each missing level, outermost first, so a failure removes exactly what was made.
      std::vector<fs::path> missing;
      std::error_code ec;
      for (fs::path d = f.path; !d.empty() && !fs::exists(d, ec); d = d.parent_path()) missing.push_back(d);
      for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
        MadeFolder m{it->string(), detail::pending_claim(it->string())};
        if (::mkdir(m.path.c_str(), 0777) != 0) {
          detail::pending_release(m.slot);
          throw OutputError(label(f.path, f.name) + ": cannot create the folder " + quote_for_message(m.path, 200) +
                            ": " + std::strerror(errno));
        }
        detail::pending_folder(m.slot);
        made.push_back(m);
      }
    }
    for (std::size_t i = 0; i < outputs_.size(); ++i) {
      if (targets[i].way != Way::replace) continue;
      Staged s;
      s.path = targets[i].file;
      s.slot = detail::pending_claim(s.path);
      staged.push_back(s);
      detail::remove_stale_temporaries(s.path);
      staged.back().tmp = outputs_[i].source_fd >= 0
                              ? detail::write_temporary_beside(s.path, outputs_[i].source_fd, s.slot, targets[i].mode)
                              : detail::write_temporary_beside(s.path, outputs_[i].contents, s.slot, targets[i].mode);
    }
    for (Staged& s : staged) {
      std::error_code ec;
      if (fs::exists(fs::symlink_status(s.path, ec))) {
        s.backup = detail::backup_beside(s.path);
        detail::pending_backup(s.slot, s.backup);
      }
      if (std::rename(s.tmp.c_str(), s.path.c_str()) != 0)
        throw OutputError(s.path + ": cannot rename into place: " + std::strerror(errno));
      s.renamed = true;
      detail::pending_renamed(s.slot);
      s.tmp.clear();
      if (pause > 0 && &s == &staged.front()) {
        std::fputs("cablelash: test: paused in commit\n", stderr);
        std::fflush(stderr);
        for (unsigned left = pause; left > 0;) left = ::sleep(left);
      }
    }
    // What cannot be rolled back goes last: devices and FIFOs, then stdout.
    for (std::size_t i = 0; i < outputs_.size(); ++i)
      if (targets[i].way == Way::direct) write_direct(targets[i].file, outputs_[i]);
    for (std::size_t i = 0; i < outputs_.size(); ++i)
      if (targets[i].way == Way::to_stdout) write_stdout(outputs_[i]);
  } catch (...) {
    roll_back(staged, made);
    throw;
  }
  for (const Staged& s : staged) {
    detail::pending_committed(s.slot);
    if (!s.backup.empty()) ::unlink(s.backup.c_str());
    detail::pending_release(s.slot);
  }
  for (const MadeFolder& m : made) detail::pending_release(m.slot);
  if (journal_) journal_->remove();
}

std::string beside(const std::string& output, const std::string& suffix) {
  if (output.empty() || output == "-" || in_device_folder(output)) return "";
  struct stat st {};
  if (::stat(output.c_str(), &st) == 0 && !S_ISREG(st.st_mode)) return "";
  return output + suffix;
}

void require_separate_files(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& outputs) {
  OutputSet set;
  for (const NamedPath& in : inputs) set.add_input(in.path, in.name);
  for (const NamedPath& o : outputs) set.declare(o.path, o.name);
  set.check();
}

}  // namespace cablelash
