#include "cablelash/core/budget.hpp"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <string_view>
#include <cmath>

#include <unistd.h>

#include "cablelash/core/format.hpp"

namespace cablelash {

double sample_count(double duration_s, double rate_hz) {
  return std::floor(duration_s * rate_hz * (1.0 + 1e-12)) + 1.0;
}

double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES);
  const long page = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return 0.0;
  return static_cast<double>(pages) * static_cast<double>(page);
}

double default_memory_limit_bytes() {
  const double physical = physical_memory_bytes();
  return physical > 0.0 ? 0.5 * physical : 8.0 * 1024 * 1024 * 1024;
}

std::string bytes_for_message(double bytes) {
  static const char* const units[] = {"B", "kB", "MB", "GB", "TB", "PB", "EB"};
  std::size_t u = 0;
  while (bytes >= 1000.0 && u + 1 < std::size(units)) {
    bytes /= 1000.0;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g %s", bytes, units[u]);
  return buf;
}

double parse_memory_size(const std::string& text) {
  auto bad = [&] {
    return FieldError(Problem{"max_memory_bytes", quote_for_message(text),
                              "must be a size in bytes > 0, e.g. 4G, 500M, 2GiB or 1e9"});
  };
  double x = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, x);
  if (r.ec != std::errc() || !std::isfinite(x) || !(x > 0.0)) throw bad();
  std::string suffix(r.ptr, e);
  for (char& c : suffix) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  double scale = 1.0;
  const bool binary = suffix.size() == 3 && suffix.substr(1) == "IB";
  if (!suffix.empty() && suffix != "B") {
    const char* const prefixes = "KMGTP";
    const std::size_t p = std::string_view(prefixes).find(suffix[0]);
    if (p == std::string_view::npos || !(suffix.size() == 1 || suffix == std::string(1, suffix[0]) + "B" || binary))
      throw bad();
    scale = std::pow(binary ? 1024.0 : 1000.0, static_cast<double>(p + 1));
    if (suffix.size() == 1) scale = std::pow(1024.0, static_cast<double>(p + 1));  // "4G" as in ulimit
  }
  return x * scale;
}

void require_memory(const MemoryEstimate& estimate, double limit_bytes) {
  const double limit = limit_bytes > 0.0 ? limit_bytes : default_memory_limit_bytes();
  if (estimate.bytes <= limit) return;
  Problem p;
  p.field = "max_memory_bytes";
  std::string who;
  for (std::size_t k = 0; k < estimate.fields.size(); ++k) {
    p.related.push_back(estimate.fields[k]);
    who += (k == 0 ? "" : k + 1 == estimate.fields.size() ? " and " : ", ") + ("{" + std::to_string(k + 1) + "}");
  }
  p.rule = (who.empty() ? std::string("this run needs") : who + " ask for") + " about " +
           bytes_for_message(estimate.bytes) + " of memory (" + estimate.what + "), more than the limit of " +
           bytes_for_message(limit) + (limit_bytes > 0.0 ? "" : " (half the physical memory)") +
           ": ask for less, or raise the limit if the machine has it";
  throw FieldError(p);
}

}  // namespace cablelash
