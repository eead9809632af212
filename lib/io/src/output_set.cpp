#include "cablelash/io/output_set.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "cablelash/core/error.hpp"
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

std::string label(const std::string& path, const std::string& role) {
  return role.empty() ? path : role + " " + path;
}

/// A target being replaced: its temporary, and the backup of what was there.
struct Staged {
  std::string path, tmp, backup;  // backup "" if the target did not exist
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
  }
}

void write_stdout(const std::string& contents) {
  std::cout << contents;
  std::cout.flush();
  if (!std::cout) throw OutputError("stdout: write failed");
}

}  // namespace

void OutputSet::commit() {
  // Refuse collisions before touching anything.
  for (std::size_t i = 0; i < outputs_.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      const bool both_stdout = outputs_[i].path == "-" && outputs_[j].path == "-";
      const bool same_file = outputs_[i].path != "-" && outputs_[j].path != "-" &&
                             resolved(outputs_[i].path) == resolved(outputs_[j].path);
      if (both_stdout || same_file)
        throw UsageError(label(outputs_[j].path, outputs_[j].role) + " and " +
                         label(outputs_[i].path, outputs_[i].role) + " are the same file: give them different names");
    }

  std::vector<Staged> staged;
  const Output* to_stdout = nullptr;
  try {
    for (const Output& o : outputs_) {
      if (o.path == "-") {
        to_stdout = &o;
        continue;
      }
      Staged s;
      s.path = o.path;
      s.tmp = detail::write_temporary_beside(o.path, o.contents);
      staged.push_back(std::move(s));
    }
    for (Staged& s : staged) {
      std::error_code ec;
      if (fs::exists(fs::symlink_status(s.path, ec))) s.backup = detail::backup_beside(s.path);
      if (std::rename(s.tmp.c_str(), s.path.c_str()) != 0)
        throw OutputError(s.path + ": cannot rename into place: " + std::strerror(errno));
      s.renamed = true;
      s.tmp.clear();
    }
    if (to_stdout) write_stdout(to_stdout->contents);
  } catch (...) {
    roll_back(staged);
    throw;
  }
  for (const Staged& s : staged)
    if (!s.backup.empty()) ::unlink(s.backup.c_str());
}

}  // namespace cablelash
