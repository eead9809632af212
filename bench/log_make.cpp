// Writes a large simulated rig log t,v,u for the benchmarks: a multi-sine motor angle
// through a known backlash (m = 0.8, c_r = 1.5, c_l = -1), output noise 0.004 deg, output
// quantized to 0.025 deg and motor to 0.026 deg, sampled uniformly at 1 kHz, written with
// 3 (t) and 4 (v, u) decimals as loggers do.
//   cablelash_log_make FILE ROWS
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: cablelash_log_make FILE ROWS\n");
    return 2;
  }
  const long long rows = std::atoll(argv[2]);
  std::FILE* f = std::fopen(argv[1], "wb");
  if (!f) {
    std::perror(argv[1]);
    return 73;
  }
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> noise(0.0, 0.004);
  constexpr double kTwoPi = 6.283185307179586;
  const double m = 0.8, cr = 1.5, cl = -1.0;
  double x = 0.0;
  std::string buf = "t,v,u\n";
  char num[64];
  auto put = [&](double value, int decimals) {
    auto r = std::to_chars(num, num + sizeof num, value, std::chars_format::fixed, decimals);
    buf.append(num, r.ptr);
  };
  for (long long k = 0; k < rows; ++k) {
    const double t = static_cast<double>(k) * 1e-3;
    const double v = 10.0 * std::sin(kTwoPi * 0.1 * t) + 3.0 * std::sin(kTwoPi * 0.37 * t + 1.0) +
                     1.0 * std::sin(kTwoPi * 1.3 * t + 2.0);
    x = std::fmin(std::fmax(x, m * (v - cr)), m * (v - cl));
    put(t, 3);
    buf += ',';
    put(0.026 * std::round(v / 0.026), 4);
    buf += ',';
    put(0.025 * std::round((x + noise(rng)) / 0.025), 4);
    buf += '\n';
    if (buf.size() > (1u << 20)) {
      std::fwrite(buf.data(), 1, buf.size(), f);
      buf.clear();
    }
  }
  std::fwrite(buf.data(), 1, buf.size(), f);
  return std::fclose(f) == 0 ? 0 : 73;
}
