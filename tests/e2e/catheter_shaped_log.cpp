// Writes a log shaped like the measured catheter logs of the shared folder (their README):
// the header `Time,Tendon Disp.,Motor Curr.,Pos x,Pos y,Pos z,Angle x,Angle y,Angle z`
// (spaces and dots in the names), time jittered around 2 ms, `Tendon Disp.` [mm] in and
// `Angle x` [deg] out through a known backlash (tests/log_simulation.hpp: eq. (1) directly,
// not the code under test), so the end-to-end cases that only need a log of that shape run
// without the shared folder.
//   cablelash_catheter_shaped_log OUT.csv [SEED]   (another seed: another log of the same device)
// The truth: m = 2.5 deg/mm, c_r = 0.4 mm, c_l = -0.3 mm (identify must find it).
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "log_simulation.hpp"

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: %s OUT.csv [SEED]\n", argv[0]);
    return 2;
  }
  cablelash::testing::LogSpec spec;
  spec.m = 2.5;
  spec.c_r = 0.4;
  spec.c_l = -0.3;
  spec.duration_s = 30.0;
  spec.rate_hz = 500.0;  // about 2 ms, as the catheter's
  spec.jitter = 0.25;
  spec.motor_quantum = 0.001;   // [mm]
  spec.output_quantum = 0.005;  // [deg]
  spec.noise_deg = 0.01;
  if (argc == 3) spec.seed = std::strtoull(argv[2], nullptr, 10);
  const auto log = cablelash::testing::simulate_log(spec);
  const std::filesystem::path out(argv[1]);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  std::FILE* f = std::fopen(argv[1], "w");
  if (f == nullptr) {
    std::perror(argv[1]);
    return 73;
  }
  std::fprintf(f, "Time,Tendon Disp.,Motor Curr.,Pos x,Pos y,Pos z,Angle x,Angle y,Angle z\n");
  for (std::size_t k = 0; k < log.t.size(); ++k)
    std::fprintf(f, "%.9g,%.7g,%d,157.3784,15.8496,-13.1826,%.7g,5.752,16.216\n", log.t[k], log.v[k],
                 64 + static_cast<int>(k % 5), log.u[k]);
  return std::fclose(f) == 0 ? 0 : 73;
}
