#pragma once
// The adaptive loop's stepped plants (internal to lib/eval): each plant a block of samples
// at a time (the scenario's motor + backlash, the motor + PI or rate PI, an identified
// actuator or a position servo + any of the three, the cable plant on CVODE).
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "cablelash/core/backlash.hpp"
#include "cablelash/core/cancel.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/eval/backlash_plant.hpp"
#include "cablelash/plant/cable_plant.hpp"
#include "cablelash/plant/cvode.hpp"
#include "cablelash/eval/servo.hpp"
#include "adaptive_parts.hpp"
#include "adaptive_stepped_model.hpp"

namespace cablelash::adaptive_detail {

class SteppedPlant {
 public:
  virtual ~SteppedPlant() = default;
  /// True motor and output angles at sample `k`, the last one the plant has reached [rad].
  virtual void angles(std::size_t k, double& motor_rad, double& output_rad) = 0;
  /// The plant is at sample a (samples before a recorded) and v_rad[0..b] is decided:
  /// records samples a..b−1 (sample j under the segment v_j → v_{j+1}) and reaches b.
  virtual void advance(std::size_t a, std::size_t b, const std::vector<double>& v_rad, PlantSeries& out) = 0;
  /// Records the last sample k (the command held from there) and the solver's statistics.
  virtual void record_last(std::size_t k, const std::vector<double>& v_rad, PlantSeries& out) = 0;
};

class SteppedBacklashPlant final : public SteppedPlant {
 public:
  SteppedBacklashPlant(const EvaluationSetup& s, const BacklashDrift& drift)
      : s_(s), drift_(drift), plant_(loaded_actuator(s), radians(drift.at(s.backlash, s.t.front())), s.integrator),
        next_drift_(s.t.front() + drift.step_s) {}

  void angles(std::size_t, double& motor_rad, double& output_rad) override {
    const BacklashPlantSample x = plant_.sample(0.0, 0.0);
    motor_rad = x.motor_rad;
    output_rad = x.output_rad;
  }

  void advance(std::size_t a, std::size_t b, const std::vector<double>& v, PlantSeries& out) override {
    for (std::size_t k = a; k < b; ++k) {
      throw_if_cancelled_every(k);
      const double span = s_.t[k + 1] - s_.t[k];
      const double rate = (v[k + 1] - v[k]) / span;
      record(k, plant_.sample(v[k], rate), out);
      plant_.advance(v[k], rate, span);
      if (drift_.kind != BacklashDrift::Kind::none && s_.t[k + 1] >= next_drift_) {
        plant_.set_backlash(radians(drift_.at(s_.backlash, s_.t[k + 1])));
        while (next_drift_ <= s_.t[k + 1]) next_drift_ += drift_.step_s;
      }
      if (!plant_.finite())
        throw SolverError("backlash plant: the state diverged (not finite at t = " + message_number(s_.t[k + 1]) + " s)");
    }
  }

  void record_last(std::size_t k, const std::vector<double>& v, PlantSeries& out) override {
    record(k, plant_.sample(v[k], 0.0), out);
  }

 private:
  static BacklashParams radians(const BacklashParams& b) { return {b.m, b.c_r / kDeg, b.c_l / kDeg}; }
  static void record(std::size_t k, const BacklashPlantSample& x, PlantSeries& out) {
    out.motor_rad[k] = x.motor_rad;
    out.rate[k] = x.motor_rate;
    out.torque[k] = x.torque;
    out.output_rad[k] = x.output_rad;
    out.saturated[k] = x.saturated ? 1 : 0;
  }

  const EvaluationSetup& s_;
  BacklashDrift drift_;
  BacklashPlantStepper plant_;
  double next_drift_;
};

/// An identified actuator (actuator.hpp) followed by B (or a PI, a rate PI), as evaluate's backlash plant with
/// --actuator. The model steps from where the last block left it (ActuatorStepper: causal,
/// the same arithmetic as simulate_actuator), so the loop's run is evaluate's of its own
/// command to the bit; with one block (no RLS) it is evaluate's run exactly.
class SteppedActuatorModelPlant final : public SteppedPlant {
 public:
  SteppedActuatorModelPlant(const EvaluationSetup& s, const std::vector<double>& v_rad, const BacklashDrift& drift)
      : s_(s), v_(v_rad), hysteresis_(s, drift), model_(*s.actuator_model, s.t) {}

  void angles(std::size_t k, double& motor_rad, double& output_rad) override {
    reach(k, v_);
    motor_rad = motor_deg(k) * kRad;
    output_rad = u_[k] * kRad;
  }

  void advance(std::size_t a, std::size_t b, const std::vector<double>& v, PlantSeries& out) override {
    reach(b, v);
    for (std::size_t k = a; k < b; ++k) record(k, out);
  }

  void record_last(std::size_t k, const std::vector<double>& v, PlantSeries& out) override {
    reach(k, v);
    record(k, out);
  }

 private:
  /// Samples 0..b under the commands decided (v_rad[0..b]).
  void reach(std::size_t b, const std::vector<double>& v_rad) {
    for (std::size_t k = c_.size(); k <= b; ++k) c_.push_back(v_rad[k] * kDeg);  // as evaluate's (v_rad → deg)
    model_.advance_to(b, c_);
    // B (or the PI) sample by sample from where the last block left it (model_output's steps).
    for (std::size_t k = u_.size(); k <= b; ++k) u_.push_back(hysteresis_.step(k, motor_deg(k)));
  }
  /// [deg] at sample k (one passed or the current one).
  double motor_deg(std::size_t k) const {
    return k < model_.sample() ? model_.passed().motor[k] : model_.motor_deg();
  }
  void record(std::size_t k, PlantSeries& out) const {
    const bool passed = k < model_.sample();
    const ActuatorSimulation& p = model_.passed();
    out.motor_rad[k] = motor_deg(k) * kRad;
    out.rate[k] = (passed ? p.rate[k] : model_.rate_deg_s()) * kRad;
    out.torque[k] = 0.0;  // not modelled (evaluation.hpp)
    out.output_rad[k] = u_[k] * kRad;
    out.saturated[k] = passed ? p.saturated[k] : (model_.saturated(c_) ? 1 : 0);  // the last: the command held
    if (!std::isfinite(out.motor_rad[k]) || !std::isfinite(out.output_rad[k]))
      throw SolverError("identified actuator: the state diverged (not finite at t = " + message_number(s_.t[k]) + " s)");
  }

  static constexpr double kRad = 1.0 / kDeg;  // [rad/deg] as evaluate's conversion, to the bit

  const EvaluationSetup& s_;
  const std::vector<double>& v_;
  SteppedModel hysteresis_;
  ActuatorStepper model_;
  std::vector<double> c_, u_;  // [deg] the commands decided, B's (the PI's) output
};

/// The model plant with a PI or a rate PI: the scenario's motor under its inertia load (a
/// B of no play, as evaluate's PI plant), then the PI on its angle [deg], from the state
/// whose output is the desired output's first (evaluate's model_output).
class SteppedPiPlant final : public SteppedPlant {
 public:
  explicit SteppedPiPlant(const EvaluationSetup& s)
      : motor_setup_(motor_only(s)), motor_(motor_setup_, {}), model_(s, {}) {}

  void angles(std::size_t k, double& motor_rad, double& output_rad) override {
    motor_.angles(k, motor_rad, output_rad);
    output_rad = output_at(k, motor_rad);
  }
  void advance(std::size_t a, std::size_t b, const std::vector<double>& v, PlantSeries& out) override {
    motor_.advance(a, b, v, out);
    for (std::size_t k = a; k < b; ++k) out.output_rad[k] = output_at(k, out.motor_rad[k]);
  }
  void record_last(std::size_t k, const std::vector<double>& v, PlantSeries& out) override {
    motor_.record_last(k, v, out);
    out.output_rad[k] = output_at(k, out.motor_rad[k]);
  }

 private:
  static EvaluationSetup motor_only(const EvaluationSetup& s) {
    EvaluationSetup m = s;
    m.backlash = BacklashParams{1.0, 0.0, 0.0};
    return m;
  }
  /// The PI's output at sample k [rad], each sample stepped once, in order.
  double output_at(std::size_t k, double motor_rad) {
    if (k < u_rad_.size()) return u_rad_[k];
    u_rad_.push_back(model_.step(k, motor_rad * kDeg) / kDeg);
    return u_rad_.back();
  }

  EvaluationSetup motor_setup_;
  SteppedBacklashPlant motor_;
  SteppedModel model_;
  std::vector<double> u_rad_;
};

/// The cable plant on CVODE. The command is the decided samples interpolated linearly
/// (evaluate's MotorCommand::from_samples, the same arithmetic); CVODE may not step past
/// the last decided sample, so it stops there (CVodeSetStopTime) and carries on from it
/// without a restart (its step size, order, Jacobian and factorization are kept).
class SteppedCablePlant final : public SteppedPlant {
 public:
  SteppedCablePlant(const EvaluationSetup& s, const std::vector<double>& v_rad)
      : s_(s), v_(v_rad), plant_(s.scenario.plant, command()),
        integrator_(plant_, s.t.front(), plant_.initial_state(), s.scenario.solver) {}

  void angles(std::size_t, double& motor_rad, double& output_rad) override {
    const std::span<const double> y = integrator_.state();
    motor_rad = y[CablePlant::kMotorAngle];
    output_rad = y[plant_.output_angle_index()];
  }

  void advance(std::size_t a, std::size_t b, const std::vector<double>&, PlantSeries& out) override {
    // One block (no RLS): evaluate's integration, bit for bit.
    const bool whole = a == 0 && b + 1 == s_.t.size();
    for (std::size_t k = a; k < b; ++k) {
      throw_if_cancelled_every(k, 64);
      record(k, out);
      if (k == a) {
        limit_ = b;
        // The next command is not known beyond t_b: CVODE stops there (a block between
        // two offers, 100 samples at 1 kHz and 10 Hz), and interpolates at the samples
        // before it, as evaluate's. (Stopping at every sample instead cost 15-40 % more.)
        if (!whole) integrator_.set_stop_time(s_.t[b]);
      }
      integrator_.advance_to(s_.t[k + 1]);
    }
  }

  void record_last(std::size_t k, const std::vector<double>&, PlantSeries& out) override {
    record(k, out);
    out.stats = integrator_.stats();
  }

 private:
  void record(std::size_t k, PlantSeries& out) const {
    const std::span<const double> y = integrator_.state();
    out.motor_rad[k] = y[CablePlant::kMotorAngle];
    out.rate[k] = y[CablePlant::kMotorRate];
    out.output_rad[k] = y[plant_.output_angle_index()];
    out.torque[k] = plant_.outputs(s_.t[k], y.data()).motor_torque;
    out.saturated[k] = std::abs(out.torque[k]) >= s_.scenario.plant.tau_max * (1.0 - 1e-12) ? 1 : 0;
  }
  /// MotorCommand::value / rate over the samples 0..limit_ (held beyond the last of the
  /// run; at a stop t_{limit_} before it the rate is the segment's that ends there, the
  /// one CVODE is integrating).
  double value(double t) const {
    const std::vector<double>& ts = s_.t;
    if (t <= ts.front()) return v_.front();
    if (t >= ts[limit_]) return v_[limit_];
    const std::size_t k = upper(t);
    const double w = (t - ts[k - 1]) / (ts[k] - ts[k - 1]);
    return v_[k - 1] + w * (v_[k] - v_[k - 1]);
  }
  double rate(double t) const {
    const std::vector<double>& ts = s_.t;
    if (t < ts.front()) return 0.0;
    if (t >= ts[limit_]) {
      if (limit_ + 1 == ts.size() || limit_ == 0) return 0.0;
      return (v_[limit_] - v_[limit_ - 1]) / (ts[limit_] - ts[limit_ - 1]);
    }
    const std::size_t k = upper(t);
    return (v_[k] - v_[k - 1]) / (ts[k] - ts[k - 1]);
  }
  std::size_t upper(double t) const {
    const auto end = s_.t.begin() + static_cast<std::ptrdiff_t>(limit_ + 1);
    return static_cast<std::size_t>(std::upper_bound(s_.t.begin(), end, t) - s_.t.begin());
  }
  MotorCommandFn command() {
    return {[this](double t) { return value(t); }, [this](double t) { return rate(t); }};
  }

  const EvaluationSetup& s_;
  const std::vector<double>& v_;
  std::size_t limit_ = 0;
  CablePlant plant_;
  CvodeIntegrator integrator_;
};

/// A position servo (servo.hpp, in the params' input unit) followed by the model plant's
/// hysteresis, as evaluate's backlash plant with --servo: the servo steps from where the
/// last block left it (ServoStepper, simulate_servo's arithmetic; the ideal one is the
/// command), the command v_{k-1} held over [t_{k-1}, t_k]. Torque not modelled (0).
class SteppedServoPlant final : public SteppedPlant {
 public:
  SteppedServoPlant(const EvaluationSetup& s, const std::vector<double>& v_rad, const BacklashDrift& drift)
      : s_(s), v_(v_rad), model_(s, drift) {
    s.servo->validate();
    require_servo_work(*s.servo, s.t);
    const std::size_t n = s.t.size();
    for (auto* x : {&c_, &x_, &rate_, &u_}) x->reserve(n);
    saturated_.reserve(n);
  }

  void angles(std::size_t k, double& motor_rad, double& output_rad) override {
    reach(k, v_);
    motor_rad = x_[k] * kRad;
    output_rad = u_[k] * kRad;
  }
  void advance(std::size_t a, std::size_t b, const std::vector<double>& v, PlantSeries& out) override {
    reach(b, v);
    for (std::size_t k = a; k < b; ++k) record(k, out);
  }
  void record_last(std::size_t k, const std::vector<double>& v, PlantSeries& out) override {
    reach(k, v);
    record(k, out);
  }

 private:
  /// Samples 0..b under the commands decided (v_rad[0..b]).
  void reach(std::size_t b, const std::vector<double>& v_rad) {
    for (std::size_t k = x_.size(); k <= b; ++k) {
      c_.push_back(v_rad[k] * kDeg);  // as evaluate's (v_rad → the input unit)
      double x = c_[k], rate = 0.0;
      bool limited = false;
      if (k > 0) {
        const double dt = s_.t[k] - s_.t[k - 1];
        if (s_.servo->ideal) {
          rate = (c_[k] - c_[k - 1]) / dt;
        } else {
          servo_->advance(dt, c_[k - 1]);
          x = servo_->position();
          rate = servo_->rate();
          limited = servo_->saturated();
        }
      } else if (!s_.servo->ideal) {
        servo_.emplace(*s_.servo, c_[0]);  // from rest at the first command
      }
      x_.push_back(x);
      rate_.push_back(rate);
      saturated_.push_back(limited ? 1 : 0);
      u_.push_back(model_.step(k, x));
      if (!std::isfinite(x) || !std::isfinite(u_.back()))
        throw SolverError("servo: the state diverged (not finite at t = " + message_number(s_.t[k]) + " s)");
    }
  }
  void record(std::size_t k, PlantSeries& out) const {
    out.motor_rad[k] = x_[k] * kRad;
    out.rate[k] = rate_[k] * kRad;
    out.torque[k] = 0.0;  // not modelled (evaluation.hpp)
    out.output_rad[k] = u_[k] * kRad;
    out.saturated[k] = saturated_[k];
  }

  static constexpr double kRad = 1.0 / kDeg;  // [rad/deg] as evaluate's conversion, to the bit

  const EvaluationSetup& s_;
  const std::vector<double>& v_;
  SteppedModel model_;
  std::optional<ServoStepper> servo_;
  std::vector<double> c_, x_, rate_, u_;  // [input unit] commands, position, [/s] rate, [output unit] output
  std::vector<std::uint8_t> saturated_;
};

}  // namespace cablelash::adaptive_detail
