// The C++ peer of bench/python_compare.py: identify_series (the library call under
// `identify` and cablelash.identify) on t, v, u already in memory, read from a raw
// float64 file of 3 x n doubles (numpy's tofile of [t, v, u]). Prints one JSON line: the
// call's wall time [s], the process's peak RSS (VmHWM) [KiB] and m, c_r, c_l.
// With FILE.csv (columns t, v, u) the series are read by read_csv, as cablelash.read_log
// reads them, in place of the raw file.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <fstream>

#include "cablelash/core/series.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/identify/identify_log.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: cablelash_identify_in_memory FILE.f64 ROWS\n");
    return 2;
  }
  const std::size_t n = std::stoul(argv[2]);
  cablelash::LoggedSeries log;
  const std::string path = argv[1];
  if (path.size() > 4 && path.substr(path.size() - 4) == ".csv") {
    cablelash::CsvTable table = cablelash::read_csv(path, {cablelash::ColumnSelector::parse("t"),
                                                           cablelash::ColumnSelector::parse("v"),
                                                           cablelash::ColumnSelector::parse("u")});
    if (table.rows() != n) return 65;
    log.t = std::move(table.columns[0]);
    log.v = std::move(table.columns[1]);
    log.u = std::move(table.columns[2]);
  } else {
    std::FILE* f = std::fopen(path.c_str(), "rb");
    if (f == nullptr) return 66;
    for (std::vector<double>* c : {&log.t, &log.v, &log.u}) {
      c->resize(n);
      if (std::fread(c->data(), sizeof(double), n, f) != n) return 65;
    }
    std::fclose(f);
  }
  log.rows = n;
  log.source.samples_hash = cablelash::samples_hash({log.v, log.u});
  log.source.time_column = "t";
  log.source.input_column = "v";
  log.source.output_column = "u";
  const cablelash::IdentifyRequest request;
  const auto start = std::chrono::steady_clock::now();
  const cablelash::IdentifyReport report = cablelash::identify_series(request, log);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // VmHWM, not getrusage's ru_maxrss: that keeps the peak of the forked parent across exec.
  long peak_kib = 0;
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) peak_kib = std::stol(line.substr(6));
  std::printf("{\"seconds\": %.6f, \"peak_rss_kib\": %ld, \"m\": %.17g, \"c_r\": %.17g, \"c_l\": %.17g}\n", seconds,
              peak_kib, report.document["m"].get<double>(), report.document["c_r"].get<double>(),
              report.document["c_l"].get<double>());
  return 0;
}
