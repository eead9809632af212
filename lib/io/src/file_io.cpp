#include "cablelash/io/file_io.hpp"

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <sstream>
#include <system_error>

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cablelash/core/error.hpp"
#include "cablelash/io/output_set.hpp"
#include "file_io_internal.hpp"

namespace cablelash {

std::string read_file(const std::string& path) {
  // One open, read to the end: works for FIFOs, pipes and /dev/stdin as for files.
  const bool is_stdin = path == "-";
  const std::string name = is_stdin ? "stdin" : path;
  int fd = 0;
  if (!is_stdin) {
    fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw InputError(name + ": cannot open: " + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISDIR(st.st_mode)) {
    if (!is_stdin) ::close(fd);
    throw InputError(name + ": is a directory, not a file");
  }
  std::string contents;
  if (S_ISREG(st.st_mode) && st.st_size > 0) contents.reserve(static_cast<std::size_t>(st.st_size));
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      if (!is_stdin) ::close(fd);
      throw InputError(name + ": read failed: " + why);
    }
    if (n == 0) break;
    contents.append(buf, static_cast<std::size_t>(n));
  }
  if (!is_stdin) ::close(fd);
  return contents;
}

namespace detail {

namespace {

constexpr const char* kTmpTag = ".cablelash.tmp-";
constexpr const char* kOldTag = ".cablelash.old-";
constexpr std::size_t kMaxStem = 180;  // [bytes] of the target's name kept in a temporary's name

/// ".NAME" as the temporaries of `target` start (NAME cut so the whole stays below NAME_MAX).
std::string temporary_stem(const std::filesystem::path& target) {
  std::string name = target.filename().string();
  if (name.size() > kMaxStem) name.resize(kMaxStem);
  return "." + name;
}

std::string temporary_name_beside(const std::filesystem::path& target, const char* tag) {
  std::random_device rd;
  std::ostringstream name;
  name << temporary_stem(target) << tag << ::getpid() << "-" << std::hex << rd();
  return (target.parent_path() / name.str()).string();
}

// ---------------------------------------------------------------- cleanup list

enum PendingState : int { kFree = 0, kClaimed, kTemporary, kBackedUp, kRenamed, kCommitted, kFolder };

constexpr std::size_t kSlots = 64;
constexpr std::size_t kPathBytes = 4096;

struct Pending {
  std::atomic<int> state{kFree};
  char target[kPathBytes];
  char tmp[kPathBytes];
  char backup[kPathBytes];
};
Pending g_pending[kSlots];

void copy_path(char* dst, const std::string& src) noexcept {
  const std::size_t n = src.size() < kPathBytes - 1 ? src.size() : kPathBytes - 1;
  std::memcpy(dst, src.data(), n);
  dst[n] = '\0';
}

/// The signal handler: undo what is pending (newest first), then exit 128 + signal.
/// Only async-signal-safe calls (unlink, rename, _exit).
extern "C" void clean_up_and_exit(int sig) {
  for (std::size_t i = kSlots; i-- > 0;) {
    Pending& p = g_pending[i];
    switch (p.state.load()) {
      case kTemporary:
        ::unlink(p.tmp);
        break;
      case kBackedUp:
        ::unlink(p.tmp);
        ::unlink(p.backup);
        break;
      case kRenamed:
        if (p.backup[0] != '\0') {
          if (::rename(p.backup, p.target) != 0) ::unlink(p.backup);
        } else {
          ::unlink(p.target);
        }
        break;
      case kCommitted:
        if (p.backup[0] != '\0') ::unlink(p.backup);
        break;
      case kFolder:
        ::rmdir(p.target);
        break;
      default:
        break;
    }
  }
  ::_exit(128 + sig);
}

}  // namespace

PendingSlot pending_claim(const std::string& path) noexcept {
  for (std::size_t i = 0; i < kSlots; ++i) {
    int expected = kFree;
    if (g_pending[i].state.compare_exchange_strong(expected, kClaimed)) {
      copy_path(g_pending[i].target, path);
      g_pending[i].tmp[0] = g_pending[i].backup[0] = '\0';
      return static_cast<PendingSlot>(i);
    }
  }
  return kNoSlot;
}

void pending_temporary(PendingSlot slot, const std::string& tmp) noexcept {
  if (slot == kNoSlot) return;
  copy_path(g_pending[slot].tmp, tmp);
  g_pending[slot].state.store(kTemporary);
}

void pending_backup(PendingSlot slot, const std::string& backup) noexcept {
  if (slot == kNoSlot) return;
  copy_path(g_pending[slot].backup, backup);
  g_pending[slot].state.store(kBackedUp);
}

void pending_renamed(PendingSlot slot) noexcept {
  if (slot != kNoSlot) g_pending[slot].state.store(kRenamed);
}

void pending_folder(PendingSlot slot) noexcept {
  if (slot != kNoSlot) g_pending[slot].state.store(kFolder);
}

void pending_committed(PendingSlot slot) noexcept {
  if (slot != kNoSlot) g_pending[slot].state.store(kCommitted);
}

void pending_release(PendingSlot slot) noexcept {
  if (slot != kNoSlot) g_pending[slot].state.store(kFree);
}

void remove_stale_temporaries(const std::string& path) noexcept {
  try {
    const std::filesystem::path target(path);
    const std::filesystem::path folder = target.parent_path().empty() ? "." : target.parent_path();
    const std::string stem = temporary_stem(target);
    DIR* dir = ::opendir(folder.c_str());
    if (dir == nullptr) return;
    while (const dirent* e = ::readdir(dir)) {
      const std::string_view name(e->d_name);
      if (name.substr(0, stem.size()) != stem) continue;
      const std::string_view rest = name.substr(stem.size());
      const std::size_t tag = std::strlen(kTmpTag);
      if (rest.size() <= tag || (rest.substr(0, tag) != kTmpTag && rest.substr(0, tag) != kOldTag)) continue;
      long pid = 0;
      std::size_t i = tag;
      for (; i < rest.size() && rest[i] >= '0' && rest[i] <= '9'; ++i) pid = pid * 10 + (rest[i] - '0');
      if (i == tag || i >= rest.size() || rest[i] != '-' || pid <= 0 || pid == ::getpid()) continue;
      if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
      ::unlinkat(::dirfd(dir), e->d_name, 0);
    }
    ::closedir(dir);
  } catch (...) {
  }
}

void write_all(int fd, std::string_view contents, const std::string& name) {
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(name + ": write failed: " + std::strerror(errno));
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

void copy_all(int source_fd, int fd, const std::string& name) {
  std::vector<char> buffer(std::size_t{1} << 20);  // 1 MiB: a table of any size, never held whole
  off_t at = 0;
  for (;;) {
    const ssize_t n = ::pread(source_fd, buffer.data(), buffer.size(), at);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw OutputError(name + ": cannot read what it is made from: " + std::strerror(errno));
    }
    if (n == 0) return;
    write_all(fd, std::string_view(buffer.data(), static_cast<std::size_t>(n)), name);
    at += n;
  }
}

namespace {

/// A new temporary beside `path`, filled by `fill(fd)`, flushed; see write_temporary_beside.
template <class Fill>
std::string temporary_beside(const std::string& path, PendingSlot slot, unsigned mode, const Fill& fill) {
  const std::filesystem::path target(path);
  if (target.filename().empty()) throw OutputError(path + ": not a file name");
  const std::string tmp = temporary_name_beside(target, kTmpTag);
  pending_temporary(slot, tmp);  // listed before it exists: a signal in between unlinks nothing
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) throw OutputError(path + ": cannot write: " + std::strerror(errno));
  auto fail = [&](const char* what) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    ::unlink(tmp.c_str());
    throw OutputError(path + ": " + what + ": " + why);
  };
  if (::fchmod(fd, static_cast<mode_t>(mode)) != 0) fail("cannot set permissions");
  try {
    fill(fd);
  } catch (const OutputError&) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  if (::fsync(fd) != 0) fail("write failed");
  if (::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw OutputError(path + ": write failed: " + why);
  }
  return tmp;
}

}  // namespace

std::string write_temporary_beside(const std::string& path, std::string_view contents, PendingSlot slot,
                                   unsigned mode) {
  return temporary_beside(path, slot, mode, [&](int fd) { write_all(fd, contents, path); });
}

std::string write_temporary_beside(const std::string& path, int source_fd, PendingSlot slot, unsigned mode) {
  return temporary_beside(path, slot, mode, [&](int fd) { copy_all(source_fd, fd, path); });
}

std::string backup_beside(const std::string& path) {
  const std::string backup = temporary_name_beside(std::filesystem::path(path), kOldTag);
  if (::link(path.c_str(), backup.c_str()) == 0) return backup;
  // No hard links here (some file systems): a copy restores the contents just as well.
  std::error_code ec;
  std::filesystem::copy_file(path, backup, ec);
  if (ec) throw OutputError(path + ": cannot keep a backup before replacing it: " + ec.message());
  return backup;
}

}  // namespace detail

void install_output_cleanup_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = detail::clean_up_and_exit;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaddset(&sa.sa_mask, sig);
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) ::sigaction(sig, &sa, nullptr);
}

void write_file_atomically(const std::string& path, std::string_view contents) {
  OutputSet out;
  out.add(path, std::string(contents));
  out.commit();
}

}  // namespace cablelash
