#include "csv_source.hpp"

#include <sys/mman.h>
#include <sys/stat.h>
#include <fcntl.h>
#include <unistd.h>

namespace cablelash::csv_internal {

namespace {

struct Unmap {
  std::size_t size = 0;
  void operator()(void* p) const noexcept { ::munmap(p, size); }
};

}  // namespace

bool feed_mapped(const std::string& path, Parser& parser) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // the block reader says why
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || st.st_size <= 0) {
    ::close(fd);
    return false;
  }
  const auto size = static_cast<std::size_t>(st.st_size);
  void* const m = ::mmap(nullptr, size, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);  // the mapping stays valid
  if (m == MAP_FAILED) return false;
  const std::unique_ptr<void, Unmap> guard(m, Unmap{size});
  auto* const base = static_cast<char*>(m);
  ::madvise(base, size, MADV_SEQUENTIAL);
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  std::size_t released = 0;
  feed_windows(parser, base, size, [&](std::size_t upto) {
    const std::size_t to = upto / page * page;
    if (to > released) {
      ::madvise(base + released, to - released, MADV_DONTNEED);  // keeps RSS to a window
      released = to;
    }
  });
  return true;
}

}  // namespace cablelash::csv_internal
