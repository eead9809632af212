#include "cablelash/io/file_io.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <system_error>

#include <fcntl.h>
#include <unistd.h>

#include "cablelash/core/error.hpp"
#include "file_io_internal.hpp"

namespace cablelash {

std::string read_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw InputError(path + ": is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open: " + std::strerror(errno));
  std::string contents;
  in.seekg(0, std::ios::end);
  const auto size = in.tellg();
  if (size > 0) {
    contents.resize(static_cast<std::size_t>(size));
    in.seekg(0, std::ios::beg);
    in.read(contents.data(), static_cast<std::streamsize>(contents.size()));
  }
  if (!in && !in.eof()) throw InputError(path + ": read failed");
  return contents;
}

namespace {

std::string temporary_name_beside(const std::filesystem::path& target, const char* kind) {
  std::random_device rd;
  std::ostringstream name;
  name << "." << target.filename().string() << "." << kind << "-" << ::getpid() << "-" << std::hex << rd();
  return (target.parent_path() / name.str()).string();
}

}  // namespace

namespace detail {

std::string write_temporary_beside(const std::string& path, std::string_view contents) {
  const std::filesystem::path target(path);
  if (target.filename().empty()) throw OutputError(path + ": not a file name");
  const std::string tmp = temporary_name_beside(target, "tmp");
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw OutputError(path + ": cannot write: " + std::strerror(errno));
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      ::unlink(tmp.c_str());
      throw OutputError(path + ": write failed: " + why);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw OutputError(path + ": write failed: " + why);
  }
  return tmp;
}

std::string backup_beside(const std::string& path) {
  const std::string backup = temporary_name_beside(std::filesystem::path(path), "old");
  if (::link(path.c_str(), backup.c_str()) == 0) return backup;
  // No hard links here (some file systems): a copy restores the contents just as well.
  std::error_code ec;
  std::filesystem::copy_file(path, backup, ec);
  if (ec) throw OutputError(path + ": cannot keep a backup before replacing it: " + ec.message());
  return backup;
}

}  // namespace detail

void write_file_atomically(const std::string& path, std::string_view contents) {
  const std::string tmp = detail::write_temporary_beside(path, contents);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    ::unlink(tmp.c_str());
    throw OutputError(path + ": cannot rename into place: " + why);
  }
}

}  // namespace cablelash
