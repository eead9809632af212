// The laprotek actuator calibration (docs/plant.md, "Calibration"): for actuator settings
// given as scenario overrides, identify the plant's backlash from a 12 deg, 0.1 Hz motor
// sine, then report the maximum tracking error of the 10 deg, 0.1 Hz desired output with
// no inverse, the exact inverse and the smooth inverse (zeta = 1, omega = 50 rad/s).
//   plant_calibrate [--duration S] [key=value ...]
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "cablelash/eval/closed_loop.hpp"

using namespace cablelash;

int main(int argc, char** argv) {
  double duration = 20.0;
  std::vector<std::string> overrides;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--duration") == 0 && i + 1 < argc) {
      duration = std::stod(argv[++i]);
    } else {
      overrides.emplace_back(argv[i]);
    }
  }
  const Scenario s = load_scenario("laprotek", overrides);
  const BacklashParams p = identify_plant_backlash(s, parse_trajectory("sine:amp=12,freq=0.1"), 20.0);
  const Trajectory desired = parse_trajectory("sine:amp=10,freq=0.1");
  ClosedLoopOptions o;
  o.duration_s = duration;
  o.settle_s = 10.0;
  std::printf("m %.3f c_r %+.3f c_l %+.3f |", p.m, p.c_r, p.c_l);
  for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
    InverseOptions inv;
    inv.kind = kind;
    const TrackingError e = evaluate_inverse(s, desired, p, inv, o);
    std::printf(" %s max %.3f rms %.3f motor %.3f |", to_string(kind).c_str(), e.max_deg, e.rms_deg, e.motor_max_deg);
  }
  for (const std::string& x : overrides) std::printf(" %s", x.c_str());
  std::printf("\n");
  return 0;
}
