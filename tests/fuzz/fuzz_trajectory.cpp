// Trajectory specs ("sine:amp=10,freq=0.1+trapezoid:...") on arbitrary text; what parses
// is sampled briefly, and every sample must be a finite number.
#include <cmath>
#include <cstdint>
#include <string>

#include "cablelash/core/error.hpp"
#include "cablelash/core/trajectory.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string spec(reinterpret_cast<const char*>(data), size);
  try {
    const cablelash::Trajectory trajectory = cablelash::parse_trajectory(spec);
    const auto s = cablelash::sample_trajectory(trajectory, 20.0, 2.0);
    for (double x : s.value) cablelash::fuzz::expect(std::isfinite(x), "a parsed trajectory gave a non-finite sample");
  } catch (const cablelash::Error&) {
  }
  return 0;
}
