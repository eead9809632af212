// The compensator in a controller's 1 kHz loop, against the bundled backlash plant (the
// actuator's PID, inertia and torque limit, then the identified backlash; lib/eval
// backlash_plant.hpp) standing in for the robot. docs/deploy.md walks through it.
//
//   realtime_loop [params.json] [--seconds 20]
//
// params.json: an identified backlash in degrees (default data/params/laprotek.json).
// Prints the tracking error of the loop with no compensation, the exact and the smooth
// inverse, and what a step costs (the median, with the clock's own ~20 ns). Exit 1 if smooth does not beat no compensation.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <numbers>
#include <string>
#include <vector>

#include "cablelash/core/compensator.hpp"
#include "cablelash/eval/backlash_plant.hpp"
#include "cablelash/io/load_compensator.hpp"
#include "cablelash/io/params_io.hpp"

namespace {

constexpr double kRate = 1000.0;       // [Hz] the controller's loop
constexpr double kDegToRad = std::numbers::pi / 180.0;

struct LoopResult {
  double rms_deg = 0.0;      // [deg] tracking error after the first 2 s
  double ns_per_step = 0.0;  // [ns] Compensator::step alone, the median (a shared machine preempts)
};

LoopResult run_loop(const std::string& params, cablelash::InverseKind kind, double seconds) {
  // ---- set-up (allocates, may throw: before the loop starts)
  cablelash::CompensatorSettings settings;
  settings.inverse.kind = kind;
  settings.inverse.zeta = 1.0;
  settings.inverse.omega = 50.0;       // [rad/s]
  settings.sample_period_s = 1.0 / kRate;
  cablelash::Compensator compensator = cablelash::load_compensator(params, settings);
  const cablelash::ModelFile file = cablelash::read_model_file(params);
  const cablelash::BacklashParams b = *file.backlash();
  // The plant: the bundled actuator with that backlash, offsets in radians of motor angle.
  cablelash::BacklashPlantStepper plant(cablelash::ActuatorParams{},
                                        cablelash::BacklashParams{b.m, b.c_r * kDegToRad, b.c_l * kDegToRad});
  auto desired = [](double t) { return 10.0 * std::sin(2.0 * std::numbers::pi * 0.1 * t); };  // [deg]
  compensator.reset(desired(0.0));

  // ---- the loop: what a controller's timer interrupt does every 1 ms
  const auto steps = static_cast<long>(seconds * kRate);
  double sum_sq = 0.0;
  long counted = 0;
  std::vector<double> step_ns(static_cast<std::size_t>(steps));  // before the loop: it allocates nothing
  for (long k = 0; k < steps; ++k) {
    const double t = static_cast<double>(k) / kRate;
    const double u_d = desired(t);                               // [deg] the trajectory's sample
    const auto start = std::chrono::steady_clock::now();
    const double v = compensator.step(u_d);                      // [deg] the motor command
    step_ns[static_cast<std::size_t>(k)] =
        std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count();
    plant.advance(v * kDegToRad, 0.0, 1.0 / kRate);              // the motor's servo holds v for 1 ms
    const double u = plant.sample(v * kDegToRad, 0.0).output_rad / kDegToRad;  // [deg] what the robot did
    if (t >= 2.0) {
      sum_sq += (u - desired(t + 1.0 / kRate)) * (u - desired(t + 1.0 / kRate));
      ++counted;
    }
  }
  std::nth_element(step_ns.begin(), step_ns.begin() + steps / 2, step_ns.end());
  return {std::sqrt(sum_sq / static_cast<double>(counted)), step_ns[static_cast<std::size_t>(steps / 2)]};
}

}  // namespace

int main(int argc, char** argv) {
  std::string params = CABLELASH_SOURCE_DIR "/data/params/laprotek.json";
  double seconds = 20.0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc)
      seconds = std::atof(argv[++i]);
    else
      params = argv[i];
  }
  try {
    std::printf("%-8s %14s %12s\n", "inverse", "rms error", "step");
    double none = 0.0, smooth = 0.0;
    for (auto kind : {cablelash::InverseKind::none, cablelash::InverseKind::exact, cablelash::InverseKind::smooth}) {
      const LoopResult r = run_loop(params, kind, seconds);
      std::printf("%-8s %10.4f deg %9.1f ns\n", cablelash::to_string(kind).c_str(), r.rms_deg, r.ns_per_step);
      if (kind == cablelash::InverseKind::none) none = r.rms_deg;
      if (kind == cablelash::InverseKind::smooth) smooth = r.rms_deg;
    }
    return smooth < none ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "realtime_loop: %s\n", e.what());
    return 65;
  }
}
