#include "csv_fast_path.hpp"

#include <charconv>
#include <cmath>
#include <system_error>

namespace cablelash::csv_internal {

bool parse_fast(const char* p, const char* const e, const FastPlan& plan, ChunkOut& out) {
  out.rows = 0;
  out.ok = true;
  out.values.resize(plan.nslots);
  for (auto& v : out.values) v.clear();
  const char delim = plan.delim;
  const char comment = plan.comment;
  const int* const slot = plan.slot.data();
  const std::size_t last = plan.nfields - 1;
  std::vector<double>* const values = out.values.data();
  std::size_t rows = 0;
  while (p < e) {
    const char c0 = *p;
    if (c0 == '\n' || c0 == '\r' || c0 == ' ' || c0 == '\t' || c0 == comment) return out.ok = false;
    for (std::size_t f = 0;; ++f) {
      const int s = slot[f];
      if (s >= 0) {
        double x;
        const char* q = parse_simple_decimal<false>(p, e, x);
        if (!q) {
          const auto r = std::from_chars(p, e, x);
          if (r.ec != std::errc() || r.ptr == p || !std::isfinite(x)) return out.ok = false;
          q = r.ptr;
        }
        values[s].push_back(x);
        p = q;
      } else {
        while (*p != delim && *p != '\n') ++p;
      }
      if (f == last) break;
      if (*p != delim) return out.ok = false;
      ++p;
    }
    if (*p == '\r') ++p;
    if (*p != '\n') return out.ok = false;
    ++p;
    ++rows;
  }
  out.rows = rows;
  return true;
}

}  // namespace cablelash::csv_internal
