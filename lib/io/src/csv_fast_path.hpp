#pragma once
// Internal to cablelash::io (CSV reader): the fast path for plain rows of plain decimal
// numbers, exact (Clinger's fast path, else std::from_chars), so results never depend on
// which path parsed a row.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace cablelash::csv_internal {

/// Clinger's fast path: [-]digits[.digits] with at most 19 digits whose digits, read as
/// an integer M, satisfy M <= 2^53, and at most 22 decimals, is M / 10^k with both M and
/// 10^k exact doubles, so the one correctly rounded division gives exactly the correctly
/// rounded value that from_chars gives, several times faster. Returns the end of the
/// number, or nullptr when the text is anything else (exponent, more digits, junk), which
/// then goes to from_chars. `Bounded`: check p < e; otherwise the caller guarantees a
/// character that is not part of a number before e (a '\n').
template <bool Bounded>
inline const char* parse_simple_decimal(const char* p, const char* e, double& out) noexcept {
  static constexpr double kPow10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                        1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  constexpr std::uint64_t kExact = std::uint64_t{1} << 53;
  auto more = [&]() noexcept { return !Bounded || p < e; };
  auto digit = [&]() noexcept { return static_cast<unsigned>(*p - '0') < 10u; };
  const bool neg = more() && *p == '-';
  if (neg) ++p;
  std::uint64_t mant = 0;
  const char* const int_begin = p;
  while (more() && digit()) {
    mant = mant * 10 + static_cast<unsigned>(*p - '0');
    ++p;
  }
  std::ptrdiff_t digits = p - int_begin, decimals = 0;
  if (more() && *p == '.') {
    ++p;
    const char* const frac_begin = p;
    while (more() && digit()) {
      mant = mant * 10 + static_cast<unsigned>(*p - '0');
      ++p;
    }
    decimals = p - frac_begin;
    digits += decimals;
  }
  // (more than 19 digits may have wrapped mant: rejected before it is looked at)
  if (digits == 0 || digits > 19 || decimals > 22 || mant > kExact) return nullptr;
  if (more() && (*p == 'e' || *p == 'E' || *p == '.')) return nullptr;
  double x = static_cast<double>(mant);
  if (decimals) x /= kPow10[decimals];
  out = neg ? -x : x;
  return p;
}

/// How the fast path lays out a plain row: per field, the chunk buffer it goes to.
struct FastPlan {
  char delim = ',';
  char comment = '#';
  std::size_t nfields = 0;
  std::vector<int> slot;        // per field: index into the chunk's buffers, -1 = skipped
  std::vector<std::size_t> col_slot;  // per chosen column: its buffer
  std::size_t nslots = 0;
};

/// One piece of a window, parsed by the fast path on its own.
struct ChunkOut {
  std::vector<std::vector<double>> values;  // per slot
  std::size_t rows = 0;
  bool ok = true;  // false: the piece needs the general parser
};

/// The fast path over [p, e), whole lines (e[-1] == '\n') without quotes: every line a
/// row of exactly nfields fields, chosen fields plain numbers with nothing around them,
/// LF or CRLF. Anything else (blank, comment, blanks around a field, bad cell, wrong
/// count, non-finite) returns false and the piece goes to the general parser, which then
/// accepts it or throws its own error.
bool parse_fast(const char* p, const char* const e, const FastPlan& plan, ChunkOut& out);

}  // namespace cablelash::csv_internal
