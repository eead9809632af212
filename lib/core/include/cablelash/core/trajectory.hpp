#pragma once
// Desired-output (or motor-command) trajectories: sums of sines, trapezoidal pulses and
// linear chirps, written on the command line as a spec:
//
//   sine:amp=10,freq=0.1                                   the paper's Laprotek trajectory
//   sine:amp=45,freq=0.05+trapezoid:amp=135,start=80,end=190,ramp=5   the polymer one
//   chirp:amp=5,f0=0.05,f1=2,duration=60 + sine:amp=1,freq=3,phase=90,offset=2
//
// Terms are joined by '+'; each is `kind:key=value,...`. Keys (units):
//   sine:      amp, freq [Hz], phase [deg] = 0, offset = 0
//   trapezoid: amp, start [s], end [s], ramp [s] = 1  (rises over [start, start+ramp],
//              holds, falls over [end-ramp, end]; end - start >= 2 ramp)
//   chirp:     amp, f0 [Hz], f1 [Hz], duration [s] (linear sweep f0 -> f1 over duration,
//              then continues at f1), phase [deg] = 0
// Amplitudes and offsets are in the unit of the quantity (degrees on the command line).
#include <string>
#include <variant>
#include <vector>

namespace cablelash {

struct SineTerm {
  double amplitude = 0.0;     //!< [unit] peak value
  double frequency_hz = 0.0;  //!< [Hz]
  double phase_deg = 0.0;     //!< [deg] phase at t = 0
  double offset = 0.0;        //!< [unit] constant added
};

struct TrapezoidTerm {
  double amplitude = 0.0;  //!< [unit] plateau height
  double start_s = 0.0;    //!< [s] start of the rise
  double end_s = 0.0;      //!< [s] end of the fall
  double ramp_s = 1.0;     //!< [s] duration of the rise and of the fall, > 0
};

struct ChirpTerm {
  double amplitude = 0.0;  //!< [unit]
  double f0_hz = 0.0;      //!< [Hz] frequency at t = 0
  double f1_hz = 0.0;      //!< [Hz] frequency at t = duration and after
  double duration_s = 0.0; //!< [s] sweep duration, > 0
  double phase_deg = 0.0;  //!< [deg]
};

using TrajectoryTerm = std::variant<SineTerm, TrapezoidTerm, ChirpTerm>;

/// A sum of terms; continuous in time, with an analytic rate.
struct Trajectory {
  std::vector<TrajectoryTerm> terms;

  [[nodiscard]] double value(double t_s) const;  //!< [unit]
  [[nodiscard]] double rate(double t_s) const;   //!< [unit/s], d value / dt
  void validate() const;                         //!< throws FieldError "trajectory: term 2: ..."
};

/// Parses a spec (grammar above). Throws FieldError (field "trajectory") naming the term
/// and key at fault: "trajectory: term 1 (sine): unknown key 'fraq'; keys are: ...".
[[nodiscard]] Trajectory parse_trajectory(const std::string& spec);

/// The highest frequency in the trajectory [Hz]: of its sines and the ends of its chirps
/// (trapezoids count 0), to hold against the Nyquist frequency of its samples.
[[nodiscard]] double highest_frequency_hz(const Trajectory& trajectory);

/// A trajectory sampled on a time grid.
struct SampledTrajectory {
  std::vector<double> t;      //!< [s]
  std::vector<double> value;  //!< [unit]
};

/// Samples t_k = k / rate_hz for t_k <= duration_s (k = 0, 1, ...).
/// Throws FieldError (fields "rate", "duration") unless rate_hz > 0 and duration_s > 0 are finite.
[[nodiscard]] SampledTrajectory sample_trajectory(const Trajectory& trajectory, double rate_hz,
                                                  double duration_s);

}  // namespace cablelash
