// The adaptive loop behind every drive (the scenario's motor, a position servo, an
// identified actuator) and for every model (backlash, PI, rate PI): without adaptation it
// is evaluate()'s fixed inverse, with RLS started at the truth on exact encoders it stays
// there, the online PI removes a plant's 3 deg offset that the fixed inverse leaves, and
// evaluate and sweep accept and refuse the same combinations (one rule,
// require_adaptive_loop).
#include <algorithm>
#include <cmath>
#include <functional>
#include <iostream>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include <gtest/gtest.h>

#include "cablelash/core/compensator.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/core/second_order_filter.hpp"
#include "cablelash/core/trajectory.hpp"
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/eval/closed_loop.hpp"
#include "cablelash/eval/sweep.hpp"
#include "cablelash/io/params_io.hpp"

namespace cablelash {
namespace {

enum class Drive { motor, servo_ideal, servo_20hz, actuator };
enum class Model { backlash, pi, rate_pi };

const char* name(Drive d) {
  switch (d) {
    case Drive::motor: return "scenario motor";
    case Drive::servo_ideal: return "servo ideal";
    case Drive::servo_20hz: return "servo 20 Hz";
    case Drive::actuator: return "identified actuator";
  }
  return "?";
}
const char* name(Model m) { return m == Model::backlash ? "backlash" : (m == Model::pi ? "pi" : "pi:rate"); }

// A PI and a rate PI of the same shape (thresholds [deg], weights, gain, offset).
const PiParams kPi{{1.0, 3.0, 6.0}, {0.40, 0.30, 0.25}, 0.10, 0.5};
const RatePiParams kRatePi{kPi, 0.3, 20.0, 0.02};

ActuatorModel an_actuator() {  // omega_n 60 rad/s, zeta 0.8, a friction load, 2 ms dead time
  ActuatorModel m;
  m.kp = 3600.0;
  m.ki = 20000.0;
  m.kd = 96.0;
  m.accel_limit = 8000.0;
  m.viscous = 0.5;
  m.coulomb = 2000.0;
  m.load_width = 2.0;
  m.dead_time = 0.002;
  return m;
}

/// The laprotek scenario's loop at 1 kHz on a 10 deg, 0.1 Hz sine, with the drive and
/// model asked for (the model is the inverse's and the plant's).
EvaluationSetup setup_of(Drive drive, Model model, double duration, bool exact_encoders = false) {
  EvaluationSetup s;
  s.plant = PlantKind::backlash;
  s.scenario = load_scenario("laprotek");
  s.backlash = read_params_file(std::string(CABLELASH_SOURCE_DIR) + "/data/params/laprotek.json").params;
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.1"), 1000.0, duration);
  s.t = d.t;
  s.u_d = d.value;
  s.settle_s = 0.0;
  if (model == Model::pi) s.inverse_pi = kPi;
  if (model == Model::rate_pi) s.inverse_rate_pi = kRatePi;
  // The friction load acts across a backlash's band of the scenario's motor only.
  if (drive == Drive::motor && model == Model::backlash) s.load = cable_load_estimate(s.scenario.plant);
  if (drive == Drive::servo_ideal) s.servo = ServoParams::parse("ideal");
  if (drive == Drive::servo_20hz) s.servo = ServoParams::parse("bandwidth=20");
  if (drive == Drive::actuator) s.actuator_model = an_actuator();
  if (exact_encoders) {
    s.scenario.sensors.motor_resolution_deg = 0.0;
    s.scenario.sensors.output_resolution_deg = 0.0;
    s.scenario.sensors.noise_std_deg = 0.0;
  }
  return s;
}

InverseOptions inverse_of(InverseKind kind) {
  InverseOptions o;
  o.kind = kind;
  o.zeta = 1.0;
  o.omega = 50.0;
  return o;
}

double worst_difference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double w = 0.0;
  for (std::size_t k = 0; k < std::min(a.size(), b.size()); ++k) w = std::max(w, std::abs(a[k] - b[k]));
  return w;
}

constexpr Drive kDrives[] = {Drive::motor, Drive::servo_ideal, Drive::servo_20hz, Drive::actuator};
constexpr Model kModels[] = {Model::backlash, Model::pi, Model::rate_pi};

TEST(AdaptiveDrives, WithoutAdaptationTheLoopIsEvaluatesFixedInverseForEveryDriveAndModel) {
  for (Drive drive : kDrives) {
    for (Model model : kModels) {
      const EvaluationSetup s = setup_of(drive, model, 6.0);
      for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
        AdaptiveOptions fixed;
        fixed.rls = false;
        fixed.initial = s.backlash;
        const AdaptiveReport a = evaluate_adaptive(s, inverse_of(kind), fixed);
        const EvaluationReport e = evaluate(s, inverse_of(kind));
        const std::string what = std::string(name(drive)) + ", " + name(model) + ", " + to_string(kind);
        // The inverse is compute_inverse / compute_pi_inverse's Compensator: the same bits.
        ASSERT_EQ(a.run.v, e.v) << what;
        ASSERT_EQ(a.run.motor, e.motor) << what;
        // The PI plant on the scenario's motor divides by kDeg where evaluate multiplies by
        // its inverse (as before): rounding only.
        EXPECT_LE(worst_difference(a.run.u, e.u), 1e-12) << what;
        EXPECT_NEAR(a.run.metrics.rms_error_deg, e.metrics.rms_error_deg, 1e-12) << what;
      }
    }
  }
}

TEST(AdaptiveDrives, RlsStartedAtTheTruthOnExactEncodersIsTheFixedInverseToRounding) {
  // Forgetting 1, exact encoders, the plant the inverse's own PI: every residual is
  // rounding, so RLS's estimate stays at the truth and the run is the fixed inverse's.
  for (Drive drive : kDrives) {
    for (Model model : {Model::pi, Model::rate_pi}) {
      const EvaluationSetup s = setup_of(drive, model, 12.0, true);
      AdaptiveOptions rls;
      rls.forgetting = 1.0;
      AdaptiveOptions fixed = rls;
      fixed.rls = false;
      const AdaptiveReport a = evaluate_adaptive(s, inverse_of(InverseKind::smooth), rls);
      const AdaptiveReport f = evaluate_adaptive(s, inverse_of(InverseKind::smooth), fixed);
      const std::string what = std::string(name(drive)) + ", " + name(model);
      EXPECT_GT(a.stats.accepted, 10u) << what;
      EXPECT_LE(worst_difference(a.run.v, f.run.v), 1e-12) << what;
      EXPECT_LE(worst_difference(a.run.u, f.run.u), 1e-12) << what;
      ASSERT_TRUE(a.stats.final_pi) << what;
      for (std::size_t i = 0; i < kPi.weights.size(); ++i)
        EXPECT_NEAR(a.stats.final_pi->weights[i], kPi.weights[i], 1e-12) << what << " w_" << i + 1;
      EXPECT_NEAR(a.stats.final_pi->offset, kPi.offset, 1e-12) << what;
    }
  }
}

TEST(AdaptiveDrives, TheOnlinePiRemovesAThreeDegreeOffsetTheFixedInverseLeaves) {
  // The plant is the inverse's PI with its offset + 3 deg (a device whose rest angle
  // moved). The fixed inverse makes the model's output u_d, so the plant's is u_d + 3:
  // its error is -3 deg once the plays' start is wiped (behind the ideal servo exactly).
  // RLS on (w, g, d) finds d + 3; its error is then the unshifted plant's own (the servo's
  // lag behind 20 Hz). Measured (30 s, 0.1 Hz sine, laprotek encoders, t >= 20 s): the
  // fixed mean -3.000 deg everywhere; the online PI's -0.003 .. -0.016 deg (docs/adaptive.md).
  for (Drive drive : {Drive::servo_ideal, Drive::servo_20hz, Drive::motor, Drive::actuator}) {
    for (Model model : {Model::pi, Model::rate_pi}) {
      EvaluationSetup s = setup_of(drive, model, 30.0);
      ModelParams shifted = inverse_model_params(s);
      std::visit([](auto& p) {
        if constexpr (std::is_same_v<std::decay_t<decltype(p)>, PiParams>) p.offset += 3.0;
        else if constexpr (std::is_same_v<std::decay_t<decltype(p)>, RatePiParams>) p.pi.offset += 3.0;
      }, shifted);
      const EvaluationSetup own = s;
      s.plant_model = PlantModel{shifted, "shifted.json", "0"};
      AdaptiveOptions fixed;
      fixed.rls = false;
      const AdaptiveReport f = evaluate_adaptive(s, inverse_of(InverseKind::smooth), fixed);
      const AdaptiveReport a = evaluate_adaptive(s, inverse_of(InverseKind::smooth), AdaptiveOptions{});
      const AdaptiveReport o = evaluate_adaptive(own, inverse_of(InverseKind::smooth), fixed);
      auto mean_rms = [](const EvaluationReport& r, double from) {
        double sum = 0.0, sum2 = 0.0;
        std::size_t n = 0;
        for (std::size_t k = 0; k < r.t.size(); ++k) {
          if (r.t[k] < from) continue;
          sum += r.error[k];
          sum2 += r.error[k] * r.error[k];
          ++n;
        }
        return std::pair{sum / static_cast<double>(n), std::sqrt(sum2 / static_cast<double>(n))};
      };
      const auto [f_mean, f_rms] = mean_rms(f.run, 20.0);
      const auto [a_mean, a_rms] = mean_rms(a.run, 20.0);
      const auto [o_mean, o_rms] = mean_rms(o.run, 20.0);
      const std::string what = std::string(name(drive)) + ", " + name(model);
      std::cout << "[ offset 3 deg ] " << what << ", t >= 20 s: fixed mean " << f_mean << " rms " << f_rms
                << "; online PI mean " << a_mean << " rms " << a_rms << "; unshifted plant mean " << o_mean
                << " rms " << o_rms << "; final d " << a.stats.final_pi->offset << " deg\n";
      // The fixed inverse: the offset, whole (behind the ideal servo to rounding; the
      // others add their own lag, which the unshifted run shows).
      EXPECT_NEAR(f_mean - o_mean, -3.0, 0.02) << what;
      // The online PI: the offset's error gone. Bounds as measured (30 s, laprotek's 0.025
      // deg output encoder; its 0.18 deg motor encoder on the motor and the actuator, the
      // servo's position read exactly): |mean - the unshifted plant's| <= 0.017 deg, bound
      // 0.03; the rms above the unshifted plant's by <= 0.019 deg with a PI, bound 0.05, and
      // with a rate PI by <= 0.005 deg behind the servos, <= 0.146 deg on the quantized motor
      // angle (its weights estimated from it: RLS's error, not the offset's), bound 0.2; the
      // final d within 0.035 deg of d + 3, bound 0.05.
      EXPECT_LT(std::abs(a_mean - o_mean), 0.03) << what;
      EXPECT_LT(a_rms, o_rms + (model == Model::pi ? 0.05 : 0.2)) << what;
      EXPECT_LT(a_rms, 0.1 * f_rms) << what;
      EXPECT_NEAR(a.stats.final_pi->offset, kPi.offset + 3.0, 0.05) << what;
    }
  }
}

/// The outcome of a run through `f`: "ok", or the UsageError's message.
std::string outcome(const std::function<void()>& f) {
  try {
    f();
    return "ok";
  } catch (const UsageError& e) {
    return e.what();
  }
}

TEST(AdaptiveDrives, EvaluateAndSweepAcceptAndRefuseTheSameCombinations) {
  // Each row: a drive, a model (the inverse's and the plant's), the plant, the drift, an
  // initial PI (none, of the inverse's thresholds, of other thresholds), and whether the
  // issue's rule runs it. evaluate's outcome (evaluate_adaptive) and sweep's
  // (SweepSettings::validate, before the grid) must be the same, message included.
  enum class Initial { none, same, other };
  struct Row {
    Drive drive;
    Model model;
    PlantKind plant;
    bool drift;
    Initial initial;
    bool runs;
  };
  std::vector<Row> rows;
  for (Drive d : kDrives)
    for (Model m : kModels) {
      rows.push_back({d, m, PlantKind::backlash, false, Initial::none, true});
      rows.push_back({d, m, PlantKind::backlash, true, Initial::none, m == Model::backlash});  // only B drifts
      rows.push_back({d, m, PlantKind::backlash, false, Initial::same, m != Model::backlash});  // a PI's initial
      rows.push_back({d, m, PlantKind::backlash, false, Initial::other, false});
    }
  for (Model m : kModels) {
    rows.push_back({Drive::motor, m, PlantKind::cable, false, Initial::none, true});
    rows.push_back({Drive::motor, m, PlantKind::cable, true, Initial::none, false});  // the cable relaxes itself
  }
  const Scenario polymer = load_scenario("polymer");
  for (const Row& r : rows) {
    EvaluationSetup s = setup_of(r.drive, r.model, 0.5);
    s.plant = r.plant;
    if (r.plant == PlantKind::cable) s.scenario = load_scenario("laprotek", {"plant.N=6"});
    AdaptiveOptions o;
    o.initial = s.backlash;
    if (r.initial == Initial::same) o.initial_pi = kPi;
    if (r.initial == Initial::other) o.initial_pi = PiParams{{1.0, 2.0, 6.0}, {0.4, 0.3, 0.25}, 0.1, 0.5};
    BacklashDrift drift;
    if (r.drift) drift = BacklashDrift::relaxation_of(polymer.plant, 0.0);
    const std::string what = std::string(name(r.drive)) + ", " + name(r.model) + ", " + to_string(r.plant) +
                             (r.drift ? ", drift" : "") + (r.initial == Initial::same ? ", initial PI" : "") +
                             (r.initial == Initial::other ? ", initial PI of other thresholds" : "");
    const std::string evaluated = outcome([&] { (void)evaluate_adaptive(s, inverse_of(InverseKind::smooth), o, drift); });
    SweepSettings sw;
    sw.setup = s;
    sw.desired_source = {{"trajectory", "sine:amp=10,freq=0.1"}};
    sw.zeta = {1.0, 1.0, 1};
    sw.omega = {50.0, 50.0, 1};
    sw.zhou_k = {1.0};
    AdaptiveSweep a;
    a.options = o;
    a.drift = drift;
    sw.adaptive = a;
    const std::string swept = outcome([&] { sw.validate(); });
    EXPECT_EQ(evaluated, swept) << what;
    EXPECT_EQ(evaluated == "ok", r.runs) << what << ": " << evaluated;
  }
}

// ---------------------------------------------------------------- the online PI inverse

/// The online PI inverse as adaptive.cpp stepped it before it was the Compensator (a
/// hand-written reference, PiModel's inverse operator applied to the forward plays):
/// for a classical PI whose weights change between steps.
class ReferenceOnlinePi {
 public:
  ReferenceOnlinePi(const InverseOptions& o, const std::vector<double>& t, const std::vector<double>& u_d)
      : o_(o), t_(t), u_d_(u_d) {}
  double command(std::size_t k, const PiModel& model) {
    const PiParams& p = model.params();
    if (o_.kind == InverseKind::none) return (u_d_[k] - p.offset) / model.slope();
    const PiModel::InverseOperator& inv = model.inverse_operator();
    if (k == 0) {
      state_ = pi_inverse_start(model, u_d_[0]);
      before_ = model.output_of(state_);
    }
    const std::size_t m = inv.weights.size();
    z_.resize(m);
    zi_.resize(m);
    for (std::size_t j = 0; j < m; ++j)
      z_[j] = inv.operators[j] < p.thresholds.size() ? state_.memory[inv.operators[j]] : state_.v;
    double tail = 0.0;
    for (std::size_t j = m; j-- > 0;) {
      zi_[j] = inv.slopes[j] * z_[j] + tail;
      tail += (j == 0 ? inv.slopes[0] : inv.slopes[j] - inv.slopes[j - 1]) * z_[j];
    }
    const double target = u_d_[k] - p.offset;
    double y = 0.0;
    for (std::size_t j = 0; j < m; ++j)
      y += inv.weights[j] * std::clamp(zi_[j], target - inv.thresholds[j], target + inv.thresholds[j]);
    double v = y;
    if (inv.play > 0.0) {
      const double previous = k == 0 ? before_ : u_d_[k - 1];
      if (u_d_[k] > previous) v = y + inv.play;
      else if (u_d_[k] < previous) v = y - inv.play;
      else v = std::clamp(state_.v, y - inv.play, y + inv.play);
    }
    (void)model.step(state_, v);
    if (o_.kind != InverseKind::smooth || inv.play == 0.0) return v;
    const double u_s = v - state_.memory[inv.operators.front()];
    double filtered;
    if (!filter_) {
      filter_.emplace(o_.zeta, o_.omega, u_s);
      filtered = filter_->output();
    } else {
      filtered = filter_->advance(t_[k] - t_[k - 1], last_u_s_);
    }
    last_u_s_ = u_s;
    return v - u_s + filtered;
  }

 private:
  InverseOptions o_;
  const std::vector<double>& t_;
  const std::vector<double>& u_d_;
  HysteresisState state_;
  double before_ = 0.0;
  std::vector<double> z_, zi_;
  std::optional<SecondOrderFilter> filter_;
  double last_u_s_ = 0.0;
};

TEST(OnlinePiCompensator, SetPiStepsAsTheHandWrittenOnlinePiInverseThroughWeightChanges) {
  // Weights that change every 0.5 s: the first positive-weight play moves (w_1 = 0, then
  // back), the linear gain goes to 0 and back (the smooth part's play appears and goes).
  const SampledTrajectory d = sample_trajectory(parse_trajectory("sine:amp=10,freq=0.3"), 1000.0, 6.0);
  const std::vector<PiParams> phases = {
      {{1.0, 3.0, 6.0}, {0.40, 0.30, 0.25}, 0.0, 0.5}, {{1.0, 3.0, 6.0}, {0.0, 0.35, 0.25}, 0.0, 0.7},
      {{1.0, 3.0, 6.0}, {0.45, 0.30, 0.2}, 0.1, 0.4},  {{1.0, 3.0, 6.0}, {0.40, 0.0, 0.25}, 0.0, 0.5},
      {{1.0, 3.0, 6.0}, {0.0, 0.0, 0.8}, 0.0, -0.2},   {{1.0, 3.0, 6.0}, {0.40, 0.30, 0.25}, 0.05, 0.5}};
  for (InverseKind kind : {InverseKind::none, InverseKind::exact, InverseKind::smooth}) {
    const InverseOptions o = inverse_of(kind);
    ReferenceOnlinePi reference(o, d.t, d.value);
    Compensator c(phases[0], o, 0.0);
    c.reset(d.value.front());
    std::size_t phase = 0;
    std::optional<PiModel> model(phases[0]);
    double worst = 0.0;
    for (std::size_t k = 0; k < d.t.size(); ++k) {
      const std::size_t now = std::min(phases.size() - 1, static_cast<std::size_t>(d.t[k] / 0.5) % phases.size());
      if (now != phase) {
        phase = now;
        model.emplace(phases[phase]);
        c.set_pi(phases[phase]);
      }
      const double want = reference.command(k, *model);
      const double got = c.step(d.value[k], k == 0 ? d.t[1] - d.t[0] : d.t[k] - d.t[k - 1]);
      worst = std::max(worst, std::abs(got - want));
    }
    EXPECT_EQ(worst, 0.0) << to_string(kind);
  }
  // Other thresholds, or a backlash compensator: refused by name.
  Compensator c(phases[0], inverse_of(InverseKind::exact), 0.0);
  EXPECT_THROW(c.set_pi(PiParams{{1.0, 2.0, 6.0}, {0.4, 0.3, 0.25}, 0.0, 0.5}), FieldError);
  Compensator b(BacklashParams{1.0, 1.0, -1.0}, inverse_of(InverseKind::exact), 0.0);
  EXPECT_THROW(b.set_pi(phases[0]), FieldError);
}

}  // namespace
}  // namespace cablelash
