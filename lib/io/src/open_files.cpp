#include "cablelash/io/open_files.hpp"

#include <sys/resource.h>

#include "cablelash/core/error.hpp"

namespace cablelash {

std::size_t require_open_files(std::size_t needed, const std::string& what) {
  rlimit r{};
  if (::getrlimit(RLIMIT_NOFILE, &r) != 0) return needed;  // unknown: let open() say
  const auto need = static_cast<rlim_t>(needed);
  if (r.rlim_cur != RLIM_INFINITY && r.rlim_cur < need) {
    if (r.rlim_max != RLIM_INFINITY && r.rlim_max < need)
      throw UsageError(what + " need " + std::to_string(needed) + " files open at once, and this process may open " +
                       std::to_string(r.rlim_max) + " (the hard limit, `ulimit -Hn`): raise the limit, or sweep " +
                       "with fewer shards (--shard I/N)");
    rlimit raised = r;
    raised.rlim_cur = need;  // what is asked for, not the whole hard limit
    if (::setrlimit(RLIMIT_NOFILE, &raised) == 0) r = raised;
  }
  return r.rlim_cur == RLIM_INFINITY ? needed : static_cast<std::size_t>(r.rlim_cur);
}

}  // namespace cablelash
