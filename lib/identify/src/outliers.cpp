#include "cablelash/identify/outliers.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"

namespace cablelash {

namespace {

/// Two doubles, and two 64-bit counts or compare results (-1 true, 0 false), as one SSE2
/// register: GCC's and Clang's vector extension.
using Pair = double __attribute__((vector_size(16)));
using Lanes = std::int64_t __attribute__((vector_size(16)));

/// Runs longer than this many samples (or 0.1 % of the log) are a segment, not corrupt
/// rows: a pulse in a log may be genuine, a stretch of corrupt rows this long is not
/// told apart from one here.
constexpr std::size_t kMinRun = 32;

/// The rank of the q-quantile (0..1) among n values, as std::nth_element would be asked.
std::size_t rank_of(double q, std::size_t n) { return static_cast<std::size_t>(q * static_cast<double>(n - 1)); }

/// Doubles as unsigned keys in the same order (negative values flipped whole, positive
/// ones with the sign bit set); -0 sorts just before +0.
std::uint64_t order_key(double x) noexcept {
  const auto b = std::bit_cast<std::uint64_t>(x);
  return (b >> 63) != 0 ? ~b : (b | (std::uint64_t{1} << 63));
}
double from_order_key(std::uint64_t k) noexcept {
  return std::bit_cast<double>((k >> 63) != 0 ? (k & ~(std::uint64_t{1} << 63)) : ~k);
}

/// One order statistic wanted: the value of rank `rank` (0-based, as std::nth_element)
/// among the values of series `series`.
struct Wanted {
  Wanted(int series_index, std::size_t wanted_rank) : series(series_index), rank(wanted_rank) {}
  int series = 0;
  std::size_t rank = 0;
  double value = 0.0;
  // The search: the key's top `fixed` bits are `prefix`; `rank` is then within them.
  std::uint64_t prefix = 0;
  int fixed = 0;
  bool done = false, collect = false;
  std::vector<double> pool;
};

/// Exact order statistics of series computed on the fly (`sample(i, values)` writes the
/// series' values of sample i), by radix selection on the keys, 16 bits a pass: a few
/// streaming passes and 1.5 MB of counts instead of a copy of every series to reorder
/// (80 MB and its page faults for 10^7 rows). Once the wanted rank lies in at most 16384
/// values, those are collected and selected with std::nth_element. The result is the
/// value std::nth_element on a copy gives (but for the sign of a zero).
template <class Sample>
void select_exact(std::size_t n, std::span<Wanted> wanted, Sample&& sample) {
  constexpr int kBits = 16;
  constexpr std::size_t kBuckets = std::size_t{1} << kBits, kPool = 16384;
  std::vector<std::size_t> count(wanted.size() * kBuckets);
  auto matches = [](const Wanted& w, std::uint64_t key) { return w.fixed == 0 || (key >> (64 - w.fixed)) == w.prefix; };
  double values[2];
  for (int level = 0; level < 64 / kBits; ++level) {
    if (std::all_of(wanted.begin(), wanted.end(), [](const Wanted& w) { return w.done; })) return;
    std::fill(count.begin(), count.end(), 0);
    const int shift = 64 - kBits * (level + 1);
    for (std::size_t i = 0; i < n; ++i) {
      sample(i, values);
      for (std::size_t w = 0; w < wanted.size(); ++w) {
        if (wanted[w].done) continue;
        const std::uint64_t key = order_key(values[wanted[w].series]);
        if (matches(wanted[w], key)) ++count[w * kBuckets + ((key >> shift) & (kBuckets - 1))];
      }
    }
    bool collect = false;
    for (std::size_t w = 0; w < wanted.size(); ++w) {
      Wanted& x = wanted[w];
      if (x.done) continue;
      const std::size_t* c = count.data() + w * kBuckets;
      std::size_t b = 0;
      while (x.rank >= c[b]) x.rank -= c[b++];  // the rank is below the total: b stays in range
      x.prefix = (x.prefix << kBits) | b;
      x.fixed += kBits;
      if (x.fixed == 64) {
        x.value = from_order_key(x.prefix);
        x.done = true;
      } else if (c[b] <= kPool) {
        x.collect = collect = true;
        x.pool.reserve(c[b]);
      }
    }
    if (!collect) continue;
    for (std::size_t i = 0; i < n; ++i) {
      sample(i, values);
      for (Wanted& x : wanted)
        if (x.collect && matches(x, order_key(values[x.series]))) x.pool.push_back(values[x.series]);
    }
    for (Wanted& x : wanted) {
      if (!x.collect) continue;
      std::nth_element(x.pool.begin(), x.pool.begin() + static_cast<std::ptrdiff_t>(x.rank), x.pool.end());
      x.value = x.pool[x.rank];
      x.pool = {};
      x.collect = false;
      x.done = true;
    }
  }
}

/// The same order statistics in one streaming pass, mostly: each wanted rank is
/// bracketed by order statistics of a strided sample of 65536 values (a few standard
/// deviations of the sample's rank either side), and the pass counts the values below the
/// bracket, at each end, and collects the few inside it, where std::nth_element finds the
/// value. Exact, like select_exact, which finishes a rank the bracket missed (data that
/// fools the sample) or whose inside held too many values.
template <std::size_t W, class Sample, class Fill>
void select_bracketed(std::size_t n, std::array<Wanted, W>& wanted, Sample&& sample, Fill&& fill) {
  constexpr std::size_t kSample = 65536;
  const std::size_t stride = std::max<std::size_t>(1, n / kSample);
  const std::size_t m = (n + stride - 1) / stride;
  struct Bracket {
    double lo = 0.0, hi = 0.0;
    std::size_t below = 0, at_lo = 0, at_hi = 0, count_inside = 0;
    bool overflow = false;
    std::vector<double> inside;
  };
  std::vector<Bracket> br(wanted.size());
  double values[2];
  {
    std::vector<double> drawn[2];
    for (std::size_t j = 0; j < m; ++j) {
      sample(j * stride, values);
      drawn[0].push_back(values[0]);
      drawn[1].push_back(values[1]);
    }
    for (std::size_t w = 0; w < wanted.size(); ++w) {
      std::vector<double>& d = drawn[wanted[w].series];
      // Six standard deviations of the sample's rank of the wanted quantile p (binomial,
      // sqrt(m p (1 - p))) either side: the bracket is missed about once in 10^9 logs of
      // random data, and holds about 12 sqrt(p (1 - p) / m) of the values (1.4 % at p = 0.1).
      const double p = static_cast<double>(wanted[w].rank) / static_cast<double>(n - 1);
      const auto spread =
          static_cast<std::size_t>(6.0 * std::sqrt(static_cast<double>(m) * p * (1.0 - p))) + 16;
      const auto r = static_cast<std::size_t>(p * static_cast<double>(m - 1));
      const std::size_t a = r > spread ? r - spread : 0, b = std::min(m - 1, r + spread);
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(a), d.end());
      br[w].lo = d[a];
      std::nth_element(d.begin(), d.begin() + static_cast<std::ptrdiff_t>(b), d.end());
      br[w].hi = d[b];
    }
  }
  // The counting pass, in fixed blocks in parallel (each its own counts and values inside,
  // merged in block order: the same counts and values whatever the thread count). At most
  // cap values inside a bracket are kept (memory stays bounded where the sample was
  // fooled): a block collects only while the blocks done so far hold no more, and every
  // block counts, so "more than cap inside" (select_exact's case) is decided by the total,
  // whatever the order the blocks ran in.
  const std::size_t cap = n / 16 + 1024;
  constexpr std::size_t kBlock = std::size_t{1} << 16;
  const std::size_t blocks = (n + kBlock - 1) / kBlock;
  std::vector<Bracket> part(blocks * wanted.size());
  std::vector<std::atomic<std::size_t>> collected(wanted.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const tbb::blocked_range<std::size_t>& r) {
    for (std::size_t blk = r.begin(); blk < r.end(); ++blk) {
      const std::size_t i0 = blk * kBlock, i1 = std::min(n, i0 + kBlock);
      Bracket* const p = part.data() + blk * wanted.size();
      // The brackets in registers; most values lie below or above theirs (two compares,
      // no branch), the few at or inside one take the branch.
      double lo[W], hi[W];
      int series[W];
      bool keep[W];
      std::size_t below[W] = {};
      for (std::size_t w = 0; w < W; ++w) {
        lo[w] = br[w].lo;
        hi[w] = br[w].hi;
        series[w] = wanted[w].series;
        keep[w] = collected[w].load() <= cap;
      }
      // Sub-blocks of the series (`fill` points at them: series 0 in place, series 1
      // computed into `scratch` by a loop the compiler vectorizes), then each bracket's pass
      // over its series.
      constexpr std::size_t kSub = 1024;
      double scratch[kSub];
      for (std::size_t s0 = i0; s0 < i1; s0 += kSub) {
        const std::size_t len = std::min(kSub, i1 - s0);
        const std::array<const double*, 2> filled = fill(s0, s0 + len, scratch);
        for (std::size_t w = 0; w < W; ++w) {
          const double* const xs = filled[static_cast<std::size_t>(series[w])];
          const double l = lo[w], h = hi[w];
          Bracket& q = p[w];
          auto classify = [&](std::size_t from, std::size_t to) {
            for (std::size_t j = from; j < to; ++j) {
              const double x = xs[j];
              if (x < l || x > h) continue;
              if (x == l) {
                ++q.at_lo;
              } else if (x < h) {
                ++q.count_inside;
                if (keep[w]) q.inside.push_back(x);
              } else {
                ++q.at_hi;
              }
            }
          };
          // Groups of 16 counted without a branch, two values at a time (GCC's and Clang's
          // vector types: the compiler's own vectorizer sums the counts one lane after the
          // other, or not at all without SSE4.1), the few groups holding a value in the
          // bracket then classified one value at a time (a branch per value was
          // mispredicted for a tenth of them at p = 0.1).
          constexpr std::size_t kGroup = 16;
          std::uint64_t count = 0;
          std::size_t j = 0;
          for (; j + kGroup <= len; j += kGroup) {
            Lanes below_group{0, 0}, in_group{0, 0};
            for (std::size_t i = 0; i < kGroup; i += 2) {
              Pair x;
              std::memcpy(&x, xs + j + i, sizeof x);
              below_group -= x < l;  // a true compare is -1 in its lane
              in_group -= (x >= l) & (x <= h);
            }
            count += static_cast<std::uint64_t>(below_group[0] + below_group[1]);
            if ((in_group[0] | in_group[1]) != 0) [[unlikely]]
              classify(j, j + kGroup);
          }
          for (std::size_t i = j; i < len; ++i) count += xs[i] < l;
          classify(j, len);
          below[w] += count;
        }
      }
      for (std::size_t w = 0; w < W; ++w) p[w].below = below[w];
      for (std::size_t w = 0; w < wanted.size(); ++w)
        if (collected[w].fetch_add(p[w].count_inside) + p[w].count_inside > cap) p[w].inside = {};
    }
  });
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    Bracket& b = br[w];
    std::size_t inside = 0;
    for (std::size_t blk = 0; blk < blocks; ++blk) inside += part[blk * wanted.size() + w].count_inside;
    b.overflow = inside > cap;
    if (!b.overflow) b.inside.reserve(inside);
    for (std::size_t blk = 0; blk < blocks; ++blk) {
      Bracket& q = part[blk * wanted.size() + w];
      b.below += q.below;
      b.at_lo += q.at_lo;
      b.at_hi += q.at_hi;
      if (!b.overflow) b.inside.insert(b.inside.end(), q.inside.begin(), q.inside.end());
      q.inside = {};
    }
  }
  for (std::size_t w = 0; w < wanted.size(); ++w) {
    Bracket& b = br[w];
    Wanted& x = wanted[w];
    std::size_t k = x.rank;
    if (b.overflow || k < b.below) continue;  // select_exact below
    k -= b.below;
    if (k < b.at_lo) {
      x.value = b.lo;
    } else if ((k -= b.at_lo) < b.inside.size()) {
      std::nth_element(b.inside.begin(), b.inside.begin() + static_cast<std::ptrdiff_t>(k), b.inside.end());
      x.value = b.inside[k];
    } else if (k - b.inside.size() < b.at_hi) {
      x.value = b.hi;
    } else {
      continue;
    }
    x.done = true;
  }
  select_exact(n, wanted, sample);  // the ranks a bracket missed, if any
}

}  // namespace

GrossOutliers find_gross_outliers(std::span<const double> x) {
  GrossOutliers out;
  const std::size_t n = x.size();
  if (n < 3) return out;
  // Series 0 is x; series 1 its step: the distance to the nearer neighbour (inside a run
  // of equal corrupt values it is 0, so the runs do not inflate this scale).
  std::array<Wanted, 3> wanted{Wanted{1, rank_of(0.99, n)}, Wanted{0, rank_of(0.10, n)}, Wanted{0, rank_of(0.90, n)}};
  auto step_at = [&](std::size_t k) {
    const double prev = x[k == 0 ? 1 : k - 1], next = x[k + 1 == n ? k - 1 : k + 1];
    return std::min(std::abs(x[k] - prev), std::abs(x[k] - next));
  };
  select_bracketed(
      n, wanted,
      [&](std::size_t k, double* values) {
        values[0] = x[k];
        values[1] = step_at(k);
      },
      [&](std::size_t from, std::size_t to, double* steps) {
        // The same values, the first and last sample (one neighbour) apart.
        const std::size_t a = std::max<std::size_t>(from, 1), b = std::min(to, n - 1);
        for (std::size_t k = a; k < b; ++k)
          steps[k - from] = std::min(std::abs(x[k] - x[k - 1]), std::abs(x[k] - x[k + 1]));
        if (from == 0) steps[0] = step_at(0);
        if (to == n) steps[n - 1 - from] = step_at(n - 1);
        return std::array<const double*, 2>{x.data() + from, steps};
      });
  const double step = wanted[0].value, q10 = wanted[1].value, q90 = wanted[2].value;
  const double spread = 2.0 * (0.5 * q90 - 0.5 * q10);  // halves: no overflow
  out.limit = std::max(10.0 * spread, 1e3 * step);
  if (!(out.limit > 0.0) || !std::isfinite(out.limit)) return out;
  const std::size_t max_run = std::max<std::size_t>(kMinRun, n / 1000);
  const double lo = q10 - out.limit, hi = q90 + out.limit;
  auto far = [&](std::size_t k) { return x[k] < lo || x[k] > hi; };
  auto jumps = [&](std::size_t a, std::size_t b) { return std::abs(0.5 * x[a] - 0.5 * x[b]) > 0.5 * out.limit; };
  // The first sample far out, found in parallel (there is none in a clean log); the runs
  // are then walked from there.
  std::size_t k = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, n, std::size_t{1} << 16), n,
      [&](const tbb::blocked_range<std::size_t>& r, std::size_t first) {
        if (first < r.begin()) return first;
        for (std::size_t i = r.begin(); i < r.end(); ++i)
          if (far(i)) return std::min(first, i);
        return first;
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); });
  while (k < n) {
    if (!far(k)) {
      ++k;
      continue;
    }
    std::size_t e = k + 1;
    while (e < n && far(e)) ++e;
    // [k, e) lies far out; it is corrupt if it is entered and left by jumps (where it can
    // be: a run at the first or last row has one side only).
    const bool entered = k == 0 || jumps(k - 1, k);
    const bool left = e == n || jumps(e - 1, e);
    if (entered && left && e - k <= max_run)
      for (std::size_t j = k; j < e; ++j) out.rows.push_back(j);
    k = e;
  }
  return out;
}

void refuse_gross_outliers(const CsvTable& table, std::size_t selected) {
  refuse_gross_outliers(table, selected, find_gross_outliers(table.columns[selected]));
}

void refuse_gross_outliers(const CsvTable& table, std::size_t selected, const GrossOutliers& found) {
  const std::vector<double>& x = table.columns[selected];
  const std::vector<std::size_t>& rows = found.rows;
  if (rows.empty()) return;
  std::vector<std::string> lines;
  for (std::size_t k = 0; k < rows.size() && k < 20; ++k) lines.push_back(std::to_string(table.line_of(rows[k])));
  throw DataError(table.where(rows[0], selected) + ": " + message_number(x[rows[0]]) + " in column \"" +
                  quote_for_message(table.names[selected]) + "\" is a gross outlier (" + count_for_message(rows.size()) +
                  (rows.size() == 1 ? " sample" : " samples") + " more than " + message_number(found.limit) +
                  " outside the column's 10..90 % range, reached and left by jumps as large; " + table.line_word() + "s " +
                  list_for_message(lines) + (rows.size() > 20 ? " and " + count_for_message(rows.size() - 20) + " more" : "") +
                  "): fix or remove those rows");
}

}  // namespace cablelash
