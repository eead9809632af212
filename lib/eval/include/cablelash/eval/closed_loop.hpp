#pragma once
// Closed-loop evaluation of a backlash inverse on the cable plant: a desired output u_d
// (a trajectory), the motor command v that an inverse makes of it, the plant simulated
// under that command (sampled, interpolated linearly), and the tracking error
// |output - u_d| after a settling time. Angles in degrees here (the paper's unit, and
// the unit of the identified backlash parameters); the plant works in radians inside.
#include <vector>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/inverse.hpp"
#include "cablelash/plant/scenario.hpp"
#include "cablelash/plant/simulate.hpp"
#include "cablelash/core/trajectory.hpp"

namespace cablelash {

struct ClosedLoopOptions {
  double duration_s = 20.0;       //!< [s] simulated time, > 0
  double command_rate_hz = 1000.0;  //!< [Hz] rate at which u_d is sampled and v computed, > 0
  double log_rate_hz = 200.0;     //!< [Hz] rate at which the output is compared, > 0
  double settle_s = 10.0;         //!< [s] errors count from this time on (after the first cycle), >= 0
  bool measured_output = false;   //!< compare the encoder's output instead of the true angle

  void validate() const;          //!< DataError naming the field
};

/// Tracking error of one closed-loop run.
struct TrackingError {
  double max_deg = 0.0;        //!< [deg] max |output - u_d| over t >= settle_s
  double rms_deg = 0.0;        //!< [deg] RMS of output - u_d over t >= settle_s
  double motor_max_deg = 0.0;  //!< [deg] max |motor - v| over t >= settle_s (actuator tracking)
  SimulationLog log;           //!< the run (truth included; log.command is v [rad])
  std::vector<double> desired; //!< [rad] u_d at log.t
};

/// Simulates `scenario` under the sampled motor command `v_deg` at times `t` (strictly
/// increasing, from 0) and compares its output with `u_d_deg` (a trajectory, degrees).
[[nodiscard]] TrackingError evaluate_command(const Scenario& scenario, const std::vector<double>& t,
                                             const std::vector<double>& v_deg, const Trajectory& u_d_deg,
                                             const ClosedLoopOptions& options = {});

/// The whole loop: samples u_d, computes the inverse with `params` (degrees), evaluates.
[[nodiscard]] TrackingError evaluate_inverse(const Scenario& scenario, const Trajectory& u_d_deg,
                                             const BacklashParams& params_deg, const InverseOptions& inverse,
                                             const ClosedLoopOptions& options = {});

/// The plant's own backlash [deg]: the scenario simulated with its motor following
/// `probe_deg` (the paper's identification experiment), then `identify_batch` on the
/// encoder log (motor angle in, output angle out).
[[nodiscard]] BacklashParams identify_plant_backlash(const Scenario& scenario, const Trajectory& probe_deg,
                                                     double duration_s, double rate_hz = 200.0);

}  // namespace cablelash
