// Writes the MATLAB logs of the end-to-end cases (tests/e2e/mat_logs.cmake) with matio's
// own write API, and a CSV export of the same numbers in round-trip form (%.17g):
//   cablelash_mat_logs DIR
// DIR/log.csv            t, Stroke, tip_marker_distance
// DIR/log_v5.mat, log_v5z.mat (compressed, MATLAB's -v7), log_v73.mat (HDF5): the same
//                        variables (Stroke as a 1 x N row vector), plus markers (N x 3, the
//                        output in column 2) and note (char)
// DIR/odd.mat            refusals: label (char), cube (10x3x2), short (N-1 samples)
// DIR/truncated.mat      log_v5z.mat cut in half
// The log: a known backlash driven by a multi-sine stroke (tests/log_simulation.hpp, eq. (1)
// directly): m = 2.5 deg/mm, c_r = 0.4 mm, c_l = -0.3 mm.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "log_simulation.hpp"
#include "mat_writer.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  using namespace cablelash::testing;
  const std::string dir = argv[1];
  std::filesystem::create_directories(dir);
  LogSpec spec;
  spec.m = 2.5;
  spec.c_r = 0.4;
  spec.c_l = -0.3;
  spec.duration_s = 20.0;
  spec.rate_hz = 500.0;
  spec.jitter = 0.25;
  spec.motor_quantum = 0.001;   // [mm]
  spec.output_quantum = 0.0;    // full-precision doubles: every bit must survive
  spec.noise_deg = 0.01;
  const SimulatedLog log = simulate_log(spec);
  const std::size_t n = log.t.size();
  try {
    write_roundtrip_csv(dir + "/log.csv", {"t", "Stroke", "tip_marker_distance"}, {log.t, log.v, log.u});
    for (const MatFormat f : {MatFormat::v5, MatFormat::v5_compressed, MatFormat::v73}) {
      MatWriter w(dir + "/log_" + mat_format_name(f) + ".mat", f);
      w.column("t", log.t);
      w.doubles("Stroke", {1, n}, log.v);
      w.column("tip_marker_distance", log.u);
      std::vector<double> markers(3 * n);
      for (std::size_t i = 0; i < n; ++i) {
        markers[i] = 157.3784 + 1e-3 * static_cast<double>(i % 7);
        markers[n + i] = log.u[i];
        markers[2 * n + i] = -13.1826;
      }
      w.doubles("markers", {n, 3}, markers);
      w.text("note", "simulated catheter, m 2.5 deg/mm");
    }
    {
      MatWriter w(dir + "/odd.mat", MatFormat::v5);
      w.column("t", log.t);
      w.column("Stroke", log.v);
      w.text("label", "trial 7");
      w.doubles("cube", {10, 3, 2}, std::vector<double>(60, 1.0));
      w.column("short", std::vector<double>(log.u.begin(), log.u.end() - 1));
    }
    std::ifstream in(dir + "/log_v5z.mat", std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(dir + "/truncated.mat", std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size() / 2));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cablelash_mat_logs: %s\n", e.what());
    return 73;
  }
  return 0;
}
