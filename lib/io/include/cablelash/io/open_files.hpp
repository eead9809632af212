#pragma once
// How many files this process may hold open at once (RLIMIT_NOFILE), for a command that
// reads many files side by side (merge: every shard of a sweep).
#include <cstddef>
#include <string>

namespace cablelash {

/// Makes sure this process may hold `needed` files open at once: where its soft limit is
/// lower, raises it to `needed` within the hard limit (the usual soft default, 1024, is below the
/// shards of a big Slurm array; the hard limit is often 4096 or far more). Throws
/// UsageError (exit 2) beginning with `what` where even the hard limit is lower, before
/// any file is opened. Returns the soft limit now in force.
std::size_t require_open_files(std::size_t needed, const std::string& what);

}  // namespace cablelash
