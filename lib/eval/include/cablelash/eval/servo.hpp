#pragma once
// An ideal position servo as the closed loop's actuator when the drive is not the
// scenario's rotary motor (a linear tendon drive in mm, say): a second-order follower of
// the command c,
//   x'' = clamp(wn^2 (c - x) - 2 zeta wn x', -accel, accel),   |x'| <= rate,
// in the input's unit (mm, deg, ...), the command held between samples; or `ideal`: the
// position is the command. Spelled "ideal" or "bandwidth=HZ[,zeta=Z,rate=R,accel=A]"
// (wn = 2 pi HZ; no rate or accel: unlimited).
#include <cstdint>
#include <string>
#include <vector>

namespace cablelash {

struct ServoParams {
  bool ideal = false;         //!< the position is the command
  double bandwidth_hz = 0.0;  //!< [Hz] natural frequency wn / 2 pi, > 0 unless ideal
  double zeta = 1.0;          //!< [-] damping ratio, > 0
  double rate_limit = 0.0;    //!< [input unit/s] |x'| bound, 0 = none
  double accel_limit = 0.0;   //!< [input unit/s^2] |x''| bound, 0 = none

  /// Parses the spelling above; FieldError (field "servo") names the part that is wrong.
  [[nodiscard]] static ServoParams parse(const std::string& spec);
  [[nodiscard]] std::string describe() const;  //!< the spelling back
  void validate() const;                       //!< FieldError "servo" naming the bad value
};

/// The servo's motion at the command's sample times.
struct ServoRun {
  std::vector<double> position;         //!< [input unit]
  std::vector<double> rate;             //!< [input unit/s]
  std::vector<std::uint8_t> saturated;  //!< 1 where the rate or acceleration limit held it back
};

/// The most RK4 steps one servo run may take (about 2 s of work): checked before it starts.
inline constexpr double kMaxServoSteps = 1e8;

/// [s] the RK4 step the servo takes at most: 1/(40 p), p its fastest pole.
[[nodiscard]] double servo_step_s(const ServoParams& servo);
/// Before any work: FieldError "servo" naming the steps, the span and the largest interval
/// when sum_k ceil(dt_k / servo_step_s) over `t` exceeds kMaxServoSteps.
void require_servo_work(const ServoParams& servo, const std::vector<double>& t);

/// The second-order servo one interval at a time (simulate_servo is a loop over it, so a
/// stepped run is its run to the bit): from rest at `command0`, each advance(dt, c) holds
/// the command c over dt [s] in RK4 steps of at most servo_step_s. Not for the ideal servo
/// (FieldError "servo": its position is the command).
class ServoStepper {
 public:
  ServoStepper(const ServoParams& servo, double command0);
  void advance(double dt_s, double command) noexcept;
  [[nodiscard]] double position() const noexcept { return x_; }      //!< [input unit]
  [[nodiscard]] double rate() const noexcept { return xd_; }         //!< [input unit/s]
  [[nodiscard]] bool saturated() const noexcept { return limited_; }  //!< a limit held the last interval back

 private:
  ServoParams s_;
  double wn_, rate_, accel_, h_max_;  // [rad/s], [input unit/s], [input unit/s^2], [s]
  double x_ = 0.0, xd_ = 0.0;
  bool limited_ = false;
};

/// The servo over `command` at times `t` (strictly increasing), from rest at command[0];
/// each interval in RK4 steps of at most 1/(40 p), p the fastest pole (wn, or
/// wn (zeta + sqrt(zeta^2 - 1)) overdamped). FieldError "servo" when the steps over all
/// intervals would exceed kMaxServoSteps.
[[nodiscard]] ServoRun simulate_servo(const ServoParams& servo, const std::vector<double>& t,
                                      const std::vector<double>& command);

}  // namespace cablelash
