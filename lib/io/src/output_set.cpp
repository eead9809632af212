#include "cablelash/io/output_set.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <optional>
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

void OutputSet::add(std::string path, std::string contents, std::string role) {
  outputs_.push_back({std::move(path), std::move(contents), std::move(role)});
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

Target classify(const std::string& path) {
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
    if (S_ISDIR(st.st_mode)) throw OutputError(path + ": is a directory, not a file");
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
  return !a.id && !b.id && a.key == b.key;
}

std::string label(const std::string& path, const std::string& role) {
  const std::string shown = path == "-" ? "- (stdout)" : quote_for_message(path, 200);
  return role.empty() ? shown : role + " " + shown;
}

/// A target being replaced: its temporary, and the backup of what was there.
struct Staged {
  std::string path, tmp, backup;  // backup "" if the target did not exist
  detail::PendingSlot slot = detail::kNoSlot;
  bool renamed = false;
};

/// Puts every renamed target back as it was; removes temporaries and backups.
void roll_back(std::vector<Staged>& staged) noexcept {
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
}

void write_stdout(const std::string& contents) {
  std::cout.flush();
  detail::write_all(STDOUT_FILENO, contents, "stdout");
}

/// A device, FIFO or /dev path: opened as it is (no temporary, no rename) and written.
void write_direct(const std::string& path, const std::string& contents) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_NOCTTY | O_CLOEXEC);
  if (fd < 0) throw OutputError(path + ": cannot write: " + std::strerror(errno));
  try {
    detail::write_all(fd, contents, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  if (::close(fd) != 0) throw OutputError(path + ": write failed: " + std::strerror(errno));
}

}  // namespace

void require_separate_files(const std::vector<NamedPath>& inputs, const std::vector<NamedPath>& all_outputs) {
  std::vector<NamedPath> outputs;  // those that are given
  for (const NamedPath& o : all_outputs)
    if (!o.path.empty()) outputs.push_back(o);
  std::vector<Target> out;
  out.reserve(outputs.size());
  for (const NamedPath& o : outputs) {
    try {
      out.push_back(classify(o.path));
    } catch (const OutputError&) {
      out.push_back(Target{});  // a folder: commit() says so; no collision to report here
      out.back().key = "\x01" + std::to_string(out.size());
    }
  }
  for (std::size_t i = 0; i < outputs.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (same_file(out[i], out[j]))
        throw UsageError(label(outputs[j].path, outputs[j].name) + " and " + label(outputs[i].path, outputs[i].name) +
                         " are the same file: give them different names");
  for (const NamedPath& in : inputs) {
    if (in.path.empty() || in.path == "-") continue;
    struct stat st {};
    if (::stat(in.path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;  // only files can be lost
    for (std::size_t i = 0; i < outputs.size(); ++i)
      if (out[i].id && out[i].id->first == st.st_dev && out[i].id->second == st.st_ino)
        throw UsageError(label(outputs[i].path, outputs[i].name) + " is the input " + label(in.path, in.name) +
                         ": writing it would destroy the input; give another output name");
  }
}

void OutputSet::commit() {
  // Refuse collisions and folders before touching anything.
  std::vector<Target> targets;
  targets.reserve(outputs_.size());
  for (const Output& o : outputs_) targets.push_back(classify(o.path));
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (same_file(targets[i], targets[j]))
        throw UsageError(label(outputs_[j].path, outputs_[j].role) + " and " +
                         label(outputs_[i].path, outputs_[i].role) + " are the same file: give them different names");

  std::vector<Staged> staged;
  staged.reserve(outputs_.size());
  try {
    for (std::size_t i = 0; i < outputs_.size(); ++i) {
      if (targets[i].way != Way::replace) continue;
      Staged s;
      s.path = targets[i].file;
      s.slot = detail::pending_claim(s.path);
      staged.push_back(s);
      detail::remove_stale_temporaries(s.path);
      staged.back().tmp = detail::write_temporary_beside(s.path, outputs_[i].contents, s.slot, targets[i].mode);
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
    }
    // What cannot be rolled back goes last: devices and FIFOs, then stdout.
    for (std::size_t i = 0; i < outputs_.size(); ++i)
      if (targets[i].way == Way::direct) write_direct(targets[i].file, outputs_[i].contents);
    for (std::size_t i = 0; i < outputs_.size(); ++i)
      if (targets[i].way == Way::to_stdout) write_stdout(outputs_[i].contents);
  } catch (...) {
    roll_back(staged);
    throw;
  }
  for (const Staged& s : staged) {
    detail::pending_committed(s.slot);
    if (!s.backup.empty()) ::unlink(s.backup.c_str());
    detail::pending_release(s.slot);
  }
}

}  // namespace cablelash
