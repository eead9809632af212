// The C++ peer of bench/python_compare.py's evaluate row: run_evaluate (the library call
// under `cablelash evaluate` and cablelash.evaluate) on the same request, in memory (no
// file), timed over REPEAT calls in one process. Prints one JSON line: the median and
// the fastest wall time of a call [s], the series' length and the run's max error [deg].
//   cablelash_evaluate_in_memory PARAMS.json DURATION_S REPEAT
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "cablelash/eval/evaluate_run.hpp"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: cablelash_evaluate_in_memory PARAMS.json DURATION_S REPEAT\n");
    return 2;
  }
  // bench/python_compare.py's EVALUATE: sine 10 deg 0.1 Hz, settle 10 s, smooth 1 / 50 rad/s.
  cablelash::EvaluateRequest r;
  r.loop.params_file = argv[1];
  r.loop.trajectory = "sine:amp=10,freq=0.1";
  r.loop.duration_s = std::stod(argv[2]);
  r.loop.settle_s = 10.0;
  r.inverse = "smooth";
  r.options.zeta = 1.0;
  r.options.omega = 50.0;
  const int repeat = std::stoi(argv[3]);
  std::vector<double> seconds;
  std::size_t samples = 0;
  double max_error = 0.0;
  // Each report is kept until the next call has returned, as `series, metrics =
  // cablelash.evaluate(...)` keeps its arrays in a loop (the heap then holds two runs; freed
  // at once, glibc would give the memory back and fault it in anew each call).
  cablelash::EvaluateReport report;
  for (int i = 0; i < repeat; ++i) {
    const auto start = std::chrono::steady_clock::now();
    cablelash::EvaluateReport next = cablelash::run_evaluate(r);
    report = std::move(next);  // the previous run freed here, as Python frees its arrays on rebinding
    seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    samples = report.run.t.size();
    max_error = report.run.metrics.max_error_deg;
  }
  std::sort(seconds.begin(), seconds.end());
  std::printf("{\"median_s\": %.9g, \"min_s\": %.9g, \"samples\": %zu, \"max_error_deg\": %.17g}\n",
              seconds[seconds.size() / 2], seconds.front(), samples, max_error);
  return 0;
}
