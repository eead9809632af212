#pragma once
// The fast plant of a sweep: the actuator of a scenario (motor inertia and damping, the PID
// on the command, the torque limit) followed by an identified backlash B(m, c_r, c_l) on
// the motor angle. The cable is reduced to what the motor feels of it:
//
//   e = θc − θm,  İ = e,  τ = clamp(Kp e + Ki I + Kd (θ̇c − ωm), ±tau_max)
//   (J_m + J_load) ω̇m = τ − b_m ωm + τ_load
//   τ_load = −coulomb_torque · δ / (w/2),  δ = θm − s − (c_r + c_l)/2,  w = c_r − c_l
//   s = clamp(s, θm − c_r, θm − c_l)  (the backlash's play, u = m s)
//
// τ_load is a Jenkins element (a spring in series with a Coulomb slider, the slider being
// the backlash itself): while the output slides the motor pulls the cable's friction
// torque, and across the band that torque reverses through the cable's stiffness (at a
// reversal the stretched cable first helps the motor). With coulomb_torque = 0 the load
// is only the inertia.
//
// Integration, with the command as samples interpolated linearly (its rate the segment's
// slope), as the cable plant's. A sample interval is cut into equal sub-steps no longer
// than the actuator's time scale 1/|λ|max (its fastest pole over the modes below, at
// least 10 µs): one sub-step at 1 kHz for the bundled actuators (3 ms laprotek, 1.5 ms
// polymer), hundreds at a 1 Hz command; each sub-step sees the interpolated command.
// Between switches the system is linear in one of nine modes (PID | saturated up |
// saturated down) × (play stuck | sliding up | sliding down), so a sub-step is one exact
// step: the matrix exponential of the mode's generator over [θm, ωm, I, θc, θ̇c, s, 1]
// (cached per mode and step length). When the state at the end of the sub-step is not in
// the mode it started in (the torque limit or a band edge was crossed, the motor reversed
// while sliding), the sub-step is redone with fixed-step RK4 (`switch_steps` steps, the
// play clamped at every stage: a Lipschitz right-hand side). The pure RK4 integrator
// (`exponential = false`) is there to compare. Checked against CVODE on the same equations
// and, at 1 Hz … 1 kHz commands, against a fixed-step integration and the cable plant in
// tests/eval/test_backlash_plant.cpp.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "cablelash/core/backlash.hpp"
#include "cablelash/plant/cable_plant.hpp"

namespace cablelash {

/// The motor side of a scenario as the backlash plant sees it. SI units.
struct ActuatorParams {
  double J_m = 2e-5;         //!< [kg m^2] motor inertia, > 0
  double b_m = 1e-4;         //!< [N m s/rad] motor viscous damping, >= 0
  double tau_max = 0.4;      //!< [N m] torque limit, > 0
  double Kp = 30.0;          //!< [N m/rad] PID proportional gain, >= 0
  double Ki = 300.0;         //!< [N m/(rad s)] PID integral gain, >= 0
  double Kd = 0.05;          //!< [N m s/rad] PID derivative gain, >= 0
  double load_inertia = 0.0;   //!< [kg m^2] equivalent load inertia at the motor, >= 0
  double coulomb_torque = 0.0; //!< [N m] cable friction torque while sliding, >= 0

  /// Throws DataError "<prefix>J_m: must be > 0, got 0".
  void validate(const std::string& prefix = "actuator.") const;
};

/// The actuator fields of a cable plant (J_m, b_m, tau_max, PID), no load.
[[nodiscard]] ActuatorParams actuator_of(const CablePlantParams& plant);

/// What the cable puts on the motor, from the plant's parameters:
/// load inertia J_o (r_m/r_o)^2 + 2 ρ L r_m^2 (output pulley and both cables);
/// Coulomb torque 2 r_m T0 μ Φ: with the capstan law the pulling cable's tension at the
/// motor is T' e^{μΦ}, the slack one's T' e^{−μΦ}, and a pull-pull loop of fixed length
/// keeps the mean stretch, so T' = T0 μΦ / sinh(μΦ) and r_m (T_A − T_B) = 2 r_m T0 μΦ.
struct ActuatorLoad {
  double inertia = 0.0;         //!< [kg m^2]
  double coulomb_torque = 0.0;  //!< [N m]
};
[[nodiscard]] ActuatorLoad cable_load_estimate(const CablePlantParams& plant);

/// Samples of one backlash-plant run, at the command's sample times.
struct BacklashPlantRun {
  std::vector<double> motor_rad;      //!< [rad] θm
  std::vector<double> motor_rate;     //!< [rad/s] ωm
  std::vector<double> torque;         //!< [N m] τ after the limit
  std::vector<std::uint8_t> saturated;//!< 1 where the PID asked for more than tau_max
  std::vector<double> output_rad;     //!< [rad] u = B(θm), the backlash in radians
  std::size_t switched_intervals = 0; //!< [-] sub-steps redone with RK4 (exponential only)
};

/// How run_backlash_plant integrates.
struct BacklashPlantOptions {
  bool exponential = true;  //!< exact steps between switches (false: RK4 everywhere)
  int switch_steps = 32;    //!< [-] RK4 steps over a sub-step with a switch (or every sub-step), >= 1
};

/// The plant's outputs at one instant (radians, SI).
struct BacklashPlantSample {
  double motor_rad = 0.0;   //!< [rad] θm
  double motor_rate = 0.0;  //!< [rad/s] ωm
  double torque = 0.0;      //!< [N m] τ after the limit
  double output_rad = 0.0;  //!< [rad] u = m s
  bool saturated = false;   //!< the PID asks for more than tau_max
};

/// The backlash plant one interval at a time, for loops whose next command depends on
/// what the plant did (adaptive.hpp); run_backlash_plant is a loop over it.
class BacklashPlantStepper {
 public:
  /// At rest (as run_backlash_plant). Throws DataError for bad parameters.
  BacklashPlantStepper(const ActuatorParams& actuator, const BacklashParams& backlash_rad,
                       const BacklashPlantOptions& options = {});
  ~BacklashPlantStepper();
  BacklashPlantStepper(const BacklashPlantStepper&) = delete;
  BacklashPlantStepper& operator=(const BacklashPlantStepper&) = delete;

  /// The outputs now, with the command segment (value `command`, slope `rate` [rad/s]) applied.
  [[nodiscard]] BacklashPlantSample sample(double command, double rate) const;
  /// Integrates over `span` [s] > 0 under the command `command` + `rate` (t − now).
  void advance(double command, double rate, double span);
  /// A new backlash from now on (a drifting plant); the play is clamped into the new band.
  void set_backlash(const BacklashParams& backlash_rad);
  [[nodiscard]] std::size_t switched_intervals() const noexcept;
  [[nodiscard]] bool finite() const noexcept;  //!< the state is finite

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Runs the actuator from rest (θm = ωm = I = 0, output u = 0 clamped into the band, as the
/// cable plant starts) under the command `v_rad` at times `t` (strictly
/// increasing). `backlash_rad` has its offsets in radians of motor angle. Throws DataError
/// for bad input, SolverError if the state diverges.
[[nodiscard]] BacklashPlantRun run_backlash_plant(const ActuatorParams& actuator, const BacklashParams& backlash_rad,
                                                  const std::vector<double>& t, const std::vector<double>& v_rad,
                                                  const BacklashPlantOptions& options = {});

}  // namespace cablelash
