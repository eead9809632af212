// ns per step of `cablelash export`'s C (compiled here with cc -O2, timed inside the C with
// clock_gettime over the whole series) beside the batch inverse per sample
// (compute_inverse, compute_pi_inverse: compensate's arithmetic), best of 5 runs, on a
// 1 kHz sine of 10^6 samples (bench_export [SAMPLES]). The two loops compute the same bits.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include "cablelash/core/inverse.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/io/export_c.hpp"

using namespace cablelash;
namespace fs = std::filesystem;

namespace {

const char* kTimer = R"(#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include "gen.h"
int main(int argc, char **argv) {
  long n = atol(argv[1]), k, r;
  double *u = malloc(sizeof(double) * (size_t)n), best = 1e30, sum = 0.0;
  gen_state s;
  (void)argc;
  for (k = 0; k < n; ++k) u[k] = 10.0 * __builtin_sin(2.0 * 3.141592653589793 * 0.1 * (double)k / 1000.0);
  for (r = 0; r < 5; ++r) {
    struct timespec a, b;
    double ns;
    clock_gettime(CLOCK_MONOTONIC, &a);
    gen_reset(&s, u[0], 1);
    for (k = 0; k < n; ++k) sum += gen_step(&s, u[k]);
    clock_gettime(CLOCK_MONOTONIC, &b);
    ns = ((double)(b.tv_sec - a.tv_sec) * 1e9 + (double)(b.tv_nsec - a.tv_nsec)) / (double)n;
    if (ns < best) best = ns;
  }
  printf("%.2f %g\n", best, sum);
  free(u);
  return 0;
}
)";

double generated_ns(const GeneratedC& g, long n) {
  const fs::path dir = fs::temp_directory_path() / ("cablelash_bench_export_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "gen.c") << g.source;
  std::ofstream(dir / "gen.h") << g.header;
  std::ofstream(dir / "timer.c") << kTimer;
  const std::string d = dir.string();
  const std::string cmd = "cd '" + d + "' && cc -std=c99 -O2 -ffp-contract=off -o timer timer.c gen.c -lm && ./timer " +
                          std::to_string(n) + " > out.txt";
  double ns = -1.0;
  if (std::system(cmd.c_str()) == 0) {
    std::ifstream out(dir / "out.txt");
    out >> ns;
  }
  fs::remove_all(dir);
  return ns;
}

template <class F>
double batch_ns(F&& f, std::size_t n) {
  double best = 1e30;
  for (int r = 0; r < 5; ++r) {
    const auto a = std::chrono::steady_clock::now();
    f();
    const auto b = std::chrono::steady_clock::now();
    best = std::min(best, std::chrono::duration<double, std::nano>(b - a).count() / static_cast<double>(n));
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 1000000;
  std::vector<double> t(static_cast<std::size_t>(n)), u(t.size());
  for (std::size_t k = 0; k < t.size(); ++k) {
    t[k] = static_cast<double>(k) / 1000.0;
    u[k] = 10.0 * std::sin(2.0 * std::numbers::pi * 0.1 * t[k]);
  }
  const BacklashParams b{1.0, 1.9, -1.9};
  PiParams p;
  for (int i = 0; i < 10; ++i) {
    p.thresholds.push_back(0.2 + 0.35 * i);
    p.weights.push_back(0.3 / (1.0 + 0.5 * i));
  }
  p.offset = 0.7;
  ExportRequest e;
  e.params_file = "bench";
  e.rate_hz = 1000.0;
  e.prefix = "gen";
  e.output = "gen.c";
  std::printf("%-28s %12s %12s %8s\n", "inverse", "batch ns/sa", "C ns/step", "C/batch");
  for (InverseKind kind : {InverseKind::exact, InverseKind::smooth}) {
    e.inverse.kind = kind;
    const double batch = batch_ns([&] { (void)compute_inverse(b, t, u, e.inverse); }, t.size());
    const double c = generated_ns(generate_c(ModelFile{b, "deg", "deg"}, e), n);
    std::printf("%-28s %12.2f %12.2f %8.2f\n", ("backlash " + to_string(kind)).c_str(), batch, c, c / batch);
  }
  for (InverseKind kind : {InverseKind::exact, InverseKind::smooth}) {
    e.inverse.kind = kind;
    const PiModel model(p);
    const double batch = batch_ns([&] { (void)compute_pi_inverse(model, t, u, e.inverse); }, t.size());
    const double c = generated_ns(generate_c(ModelFile{p, "deg", "deg"}, e), n);
    std::printf("%-28s %12.2f %12.2f %8.2f\n", ("pi 10 plays " + to_string(kind)).c_str(), batch, c, c / batch);
  }
  return 0;
}
