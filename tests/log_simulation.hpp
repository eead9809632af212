#pragma once
// Simulated rig logs for the identification tests: a known backlash driven by a
// multi-sine motor angle, sampled unevenly, with the output quantized like an encoder.
// Everything is built from eq. (1) directly (not from the code under test), with a fixed
// seed, so the true parameters are known exactly.
#include <cmath>
#include <functional>
#include <random>
#include <vector>

namespace cablelash::testing {

struct SimulatedLog {
  std::vector<double> t;  //!< [s]
  std::vector<double> v;  //!< [deg] motor, quantized
  std::vector<double> u;  //!< [deg] output, noisy then quantized
};

struct LogSpec {
  double m = 0.8;               //!< true slope
  double c_r = 1.5;             //!< [deg] true right offset
  double c_l = -1.0;            //!< [deg] true left offset
  double duration_s = 60.0;     //!< [s]
  double rate_hz = 500.0;       //!< [Hz] mean sampling rate
  double jitter = 0.3;          //!< [-] sample intervals uniform in (1 +- jitter) / rate
  double output_quantum = 0.025;  //!< [deg] output encoder resolution (0 = none)
  double motor_quantum = 0.026;   //!< [deg] motor encoder resolution (0 = none)
  double noise_deg = 0.004;     //!< [deg] white noise on the output before quantization
  unsigned long long seed = 42;
  /// Parameters over time (for time-varying tests); empty = constant m, c_r, c_l.
  std::function<void(double t, double& m, double& c_r, double& c_l)> varying;
};

inline double quantize(double x, double q) { return q > 0.0 ? q * std::round(x / q) : x; }

/// The multi-sine motor angle [deg]: slow large swings with faster small ones on top.
inline double multisine(double t) {
  constexpr double kTwoPi = 6.283185307179586;
  return 10.0 * std::sin(kTwoPi * 0.1 * t) + 3.0 * std::sin(kTwoPi * 0.37 * t + 1.0) +
         1.0 * std::sin(kTwoPi * 1.3 * t + 2.0);
}

inline SimulatedLog simulate_log(const LogSpec& s) {
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> jit(1.0 - s.jitter, 1.0 + s.jitter);
  std::normal_distribution<double> noise(0.0, s.noise_deg);
  SimulatedLog log;
  double x = 0.0;  // the true output, eq. (1) as a clamp onto the band
  bool first = true;
  for (double t = 0.0; t <= s.duration_s; t += jit(rng) / s.rate_hz) {
    double m = s.m, cr = s.c_r, cl = s.c_l;
    if (s.varying) s.varying(t, m, cr, cl);
    const double v = multisine(t);
    const double lower = m * (v - cr), upper = m * (v - cl);
    if (first) x = 0.5 * (lower + upper);
    first = false;
    x = std::min(std::max(x, lower), upper);
    log.t.push_back(t);
    log.v.push_back(quantize(v, s.motor_quantum));
    log.u.push_back(quantize(x + noise(rng), s.output_quantum));
  }
  return log;
}

}  // namespace cablelash::testing
