#pragma once
// Sizes and rates checked before any work: a sample count is computed in floating point
// and bounded before it becomes an integer (1e12 s at 1e9 Hz is 1e21 samples, not a
// size_t), and the memory a run will need is estimated against a limit (by default a
// fraction of the machine's physical memory) so that it is refused up front with the
// estimate instead of ending in std::bad_alloc after filling RAM.
#include <cstddef>
#include <string>
#include <vector>

#include "cablelash/core/problem.hpp"

namespace cablelash {

/// Samples t_k = k / rate_hz with t_k <= duration_s, as a double (no overflow, no cast):
/// floor(duration_s * rate_hz) + 1 (with a relative 1e-12 so 0.3 s at 10 Hz gives 4).
[[nodiscard]] double sample_count(double duration_s, double rate_hz);

/// The machine's physical memory [bytes] (0 if unknown).
[[nodiscard]] double physical_memory_bytes();

/// The default memory limit [bytes]: half of physical memory (8 GiB if unknown).
[[nodiscard]] double default_memory_limit_bytes();

/// "40 GB", "512 MB", "3.2 kB" (decimal units, 3 significant digits).
[[nodiscard]] std::string bytes_for_message(double bytes);

/// Parses a size as users write it: "4G", "500M", "1.5GB", "2GiB", "1e9" [bytes].
/// Throws FieldError(field "max_memory_bytes") for anything else or a size <= 0.
[[nodiscard]] double parse_memory_size(const std::string& text);

/// The memory a request will need and what it is made of, for the refusal message.
struct MemoryEstimate {
  double bytes = 0.0;          //!< [bytes]
  std::string what;            //!< "4e+08 samples x 240 B" (how it was counted)
  std::vector<std::string> fields;  //!< the request fields that set it ("duration_s", "rate_hz")
};

/// FieldError on "max_memory_bytes" when `estimate.bytes` exceeds `limit_bytes` (0 = the
/// default): "max_memory_bytes: duration_s and rate_hz need about 40 GB (9e+08 samples x
/// 48 B), more than the limit 12 GB: ...". The fields become flags in apps/.
void require_memory(const MemoryEstimate& estimate, double limit_bytes);

}  // namespace cablelash
