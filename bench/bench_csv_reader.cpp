// Reading speed of read_csv against a plain C reader (fread + strtod per field), both on
// the same file in the same run. The file: BENCH_LOG (default /tmp/cablelash_bench_log.csv,
// made by cablelash_log_make; bench/identify_compare.py makes it and adds pandas).
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string.h>  // memrchr (GNU)
#include <filesystem>
#include <string>
#include <vector>

#include "cablelash/io/csv_reader.hpp"

namespace {

std::string log_path() {
  const char* p = std::getenv("BENCH_LOG");
  return p ? p : "/tmp/cablelash_bench_log.csv";
}

void BM_read_csv(benchmark::State& state) {
  const std::string path = log_path();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("no " + path + ": run cablelash_log_make").c_str());
    return;
  }
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  std::size_t rows = 0;
  for (auto _ : state) {
    auto t = cablelash::read_csv(path, {cablelash::ColumnSelector::by_name("t"), cablelash::ColumnSelector::by_name("v"),
                                        cablelash::ColumnSelector::by_name("u")});
    rows = t.rows();
    benchmark::DoNotOptimize(t.columns[2].back());
  }
  state.SetBytesProcessed(bytes * state.iterations());
  state.counters["rows"] = static_cast<double>(rows);
}

/// The C peer: the file in 4 MiB blocks, strtod on every field, values into three
/// vectors (no error checks beyond strtod's end pointer, no quotes: the easy case).
void BM_strtod(benchmark::State& state) {
  const std::string path = log_path();
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("no log");
    return;
  }
  const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
  for (auto _ : state) {
    std::vector<double> cols[3];
    std::FILE* f = std::fopen(path.c_str(), "rb");
    std::vector<char> buf((1u << 22) + 1);
    std::size_t have = 0;
    bool header = true;
    for (;;) {
      const std::size_t got = std::fread(buf.data() + have, 1, buf.size() - 1 - have, f);
      have += got;
      buf[have] = '\0';
      char* p = buf.data();
      char* last_nl = static_cast<char*>(::memrchr(buf.data(), '\n', have));
      if (!last_nl) break;
      while (p < last_nl) {
        if (header) {
          p = static_cast<char*>(std::memchr(p, '\n', static_cast<std::size_t>(last_nl - p))) + 1;
          header = false;
          continue;
        }
        for (int c = 0; c < 3; ++c) {
          char* end = nullptr;
          cols[c].push_back(std::strtod(p, &end));
          p = end + 1;  // over ',' or '\n'
        }
      }
      const std::size_t used = static_cast<std::size_t>(last_nl + 1 - buf.data());
      std::memmove(buf.data(), buf.data() + used, have - used);
      have -= used;
      if (got == 0) break;
    }
    std::fclose(f);
    benchmark::DoNotOptimize(cols[2].data());
  }
  state.SetBytesProcessed(bytes * state.iterations());
}

}  // namespace

BENCHMARK(BM_read_csv)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();  // wall time: it is parallel
BENCHMARK(BM_strtod)->Unit(benchmark::kMillisecond)->MinTime(2.0)->UseRealTime();
BENCHMARK_MAIN();
