// One closed-loop run on either plant (see evaluation.hpp).
#include "cablelash/eval/evaluation.hpp"
#include "cablelash/core/cancel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cablelash/core/error.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/plant/cable_plant.hpp"
#include "cablelash/plant/simulate.hpp"

namespace cablelash {

ActuatorParams loaded_actuator(const EvaluationSetup& s) {
  ActuatorParams a = actuator_of(s.scenario.plant);
  a.load_inertia = s.load.inertia;
  a.coulomb_torque = s.load.coulomb_torque;
  return a;
}

namespace {
constexpr double kDeg = 180.0 / std::numbers::pi;  // [deg/rad]

std::vector<double> scaled(const std::vector<double>& x, double factor) {
  std::vector<double> y(x.size());
  std::transform(x.begin(), x.end(), y.begin(), [factor](double a) { return a * factor; });
  return y;
}

PlantSeries run_cable(const EvaluationSetup& s, const std::vector<double>& v_rad) {
  const MotorCommand command = MotorCommand::from_samples(s.t, v_rad);
  const CablePlant plant(s.scenario.plant, command.as_function());
  const std::vector<double> y0 = plant.initial_state();
  CvodeIntegrator integrator(plant, s.t.front(), y0, s.scenario.solver);
  const std::size_t n = s.t.size(), io = plant.output_angle_index();
  PlantSeries out;
  out.motor_rad.resize(n);
  out.rate.resize(n);
  out.torque.resize(n);
  out.output_rad.resize(n);
  out.saturated.resize(n);
  const double tau_max = s.scenario.plant.tau_max;
  for (std::size_t k = 0; k < n; ++k) {
    throw_if_cancelled_every(k, 64);  // between CVODE's samples
    if (k > 0) integrator.advance_to(s.t[k]);
    const std::span<const double> y = integrator.state();
    out.motor_rad[k] = y[CablePlant::kMotorAngle];
    out.rate[k] = y[CablePlant::kMotorRate];
    out.output_rad[k] = y[io];
    out.torque[k] = plant.outputs(s.t[k], y.data()).motor_torque;
    out.saturated[k] = std::abs(out.torque[k]) >= tau_max * (1.0 - 1e-12) ? 1 : 0;
  }
  out.stats = integrator.stats();
  return out;
}

}  // namespace

/// The model's output over the drive's position series [input unit] from rest. A
/// backlash starts at output 0 clamped into its band (apply_backlash's start, the cable
/// plant's rest): its first stroke wipes that. A PI starts at the desired output's first
/// value `u_d0`, as near as its plays allow (the state the PI inverse assumes): a play
/// wider than the strokes keeps its start for ever, so a start at 0 would be an offset
/// of the whole run.
/// A rate-dependent PI runs at the desired samples' mean period `dt` [s], from rest (its
/// rate window filled with the first position).
std::vector<double> model_output(const ModelParams& model, const std::vector<double>& position, double u_d0,
                                 double dt) {
  if (const auto* b = std::get_if<BacklashParams>(&model)) return apply_backlash(*b, position, 0.0);
  if (const auto* r = std::get_if<RatePiParams>(&model)) return RatePiModel(*r, dt).apply_from(position, u_d0);
  return PiModel(std::get<PiParams>(model)).apply_from(position, u_d0);
}

namespace {

PlantSeries run_identified_actuator(const EvaluationSetup& s, const std::vector<double>& v_rad) {
  const ActuatorSimulation a = simulate_actuator(*s.actuator_model, s.t, scaled(v_rad, kDeg));
  const std::vector<double> u = model_output(plant_model_params(s), a.motor, s.u_d.front(), sample_period_s(s));
  return {scaled(a.motor, 1.0 / kDeg), scaled(a.rate, 1.0 / kDeg), std::vector<double>(s.t.size(), 0.0),
          scaled(u, 1.0 / kDeg), a.saturated, std::nullopt};
}

PlantSeries run_servo(const EvaluationSetup& s, const std::vector<double>& v_rad) {
  const ServoRun r = simulate_servo(*s.servo, s.t, scaled(v_rad, kDeg));
  const std::vector<double> u = model_output(plant_model_params(s), r.position, s.u_d.front(), sample_period_s(s));
  return {scaled(r.position, 1.0 / kDeg), scaled(r.rate, 1.0 / kDeg), std::vector<double>(s.t.size(), 0.0),
          scaled(u, 1.0 / kDeg), r.saturated, std::nullopt};
}

PlantSeries run_backlash(const EvaluationSetup& s, const std::vector<double>& v_rad) {
  if (s.servo) return run_servo(s, v_rad);
  if (s.actuator_model) return run_identified_actuator(s, v_rad);
  const ModelParams model = plant_model_params(s);
  if (const auto* b = std::get_if<BacklashParams>(&model)) {
    // The band inside the integrator: the cable's friction load acts across it.
    const BacklashParams b_rad{b->m, b->c_r / kDeg, b->c_l / kDeg};
    BacklashPlantRun r = run_backlash_plant(loaded_actuator(s), b_rad, s.t, v_rad, s.integrator);
    return {std::move(r.motor_rad), std::move(r.motor_rate), std::move(r.torque), std::move(r.output_rad),
            std::move(r.saturated), std::nullopt};
  }
  // A PI: the motor under its inertia load alone (validate() refuses a friction load, which
  // acts across a backlash's band), then the model on its angle.
  BacklashPlantRun r = run_backlash_plant(loaded_actuator(s), BacklashParams{1.0, 0.0, 0.0}, s.t, v_rad, s.integrator);
  std::vector<double> u = scaled(model_output(model, scaled(r.motor_rad, kDeg), s.u_d.front(), sample_period_s(s)), 1.0 / kDeg);
  return {std::move(r.motor_rad), std::move(r.motor_rate), std::move(r.torque), std::move(u), std::move(r.saturated),
          std::nullopt};
}

}  // namespace

PlantKind parse_plant_kind(const std::string& name) {
  if (name == "backlash") return PlantKind::backlash;
  if (name == "cable") return PlantKind::cable;
  throw UsageError("plant: expected backlash or cable, got \"" + name + "\"");
}

std::string to_string(PlantKind kind) { return kind == PlantKind::backlash ? "backlash" : "cable"; }

std::string model_kind(const ModelParams& params) {
  return params.index() == 0 ? "backlash" : params.index() == 1 ? "pi" : "pi:rate";
}

bool inverse_is_pi(const EvaluationSetup& s) noexcept { return s.inverse_pi || s.inverse_rate_pi; }

double sample_period_s(const EvaluationSetup& s) {
  if (s.t.size() < 2) throw DataError("desired output: needs at least 2 samples");
  // A rate PI (inverse or plant) takes one period for its window: uniform samples only.
  if (s.inverse_rate_pi) (void)rate_period_over(*s.inverse_rate_pi, s.t, "desired output");
  const ModelParams plant = plant_model_params(s);
  if (const auto* r = std::get_if<RatePiParams>(&plant)) return rate_period_over(*r, s.t, "desired output");
  if (s.inverse_rate_pi) return rate_sample_period_s(s.t, "desired output");
  return (s.t.back() - s.t.front()) / static_cast<double>(s.t.size() - 1);
}

ModelParams plant_model_params(const EvaluationSetup& s) {
  if (s.plant_model) return s.plant_model->params;
  return inverse_model_params(s);
}

ModelParams inverse_model_params(const EvaluationSetup& s) {
  if (s.inverse_rate_pi) return *s.inverse_rate_pi;
  if (s.inverse_pi) return *s.inverse_pi;
  return s.backlash;
}

std::vector<double> inverse_command(const EvaluationSetup& s, const InverseOptions& inverse) {
  if (s.inverse_rate_pi)
    return std::move(compute_pi_inverse(RatePiModel(*s.inverse_rate_pi, sample_period_s(s)), s.t, s.u_d, inverse, s.rate_from).v);
  if (s.inverse_pi) return std::move(compute_pi_inverse(PiModel(*s.inverse_pi), s.t, s.u_d, inverse).v);
  return std::move(compute_inverse(s.backlash, s.t, s.u_d, inverse).v);
}

void EvaluationSetup::validate() const {
  scenario.validate();
  backlash.validate("backlash: ");
  if (inverse_pi) inverse_pi->validate("inverse pi: ");
  if (inverse_rate_pi) {
    if (inverse_pi) throw UsageError("inverse: a classical PI and a rate-dependent PI: give one");
    inverse_rate_pi->validate("inverse rate pi: ");
  }
  if (plant_model) {
    if (plant != PlantKind::backlash)
      throw UsageError("plant model: " + plant_model->file + " is a model plant; the cable plant is the scenario's");
    std::visit([&](const auto& p) { p.validate(plant_model->file + ": "); }, plant_model->params);
  }
  if (plant == PlantKind::backlash && !servo && !actuator_model && load.coulomb_torque > 0.0 &&
      !std::holds_alternative<BacklashParams>(plant_model_params(*this)))
    throw UsageError("coulomb_torque: the cable's friction load acts across a backlash's band, and the plant is a PI "
                     "model: give --load none (or --coulomb-torque 0), --servo or --actuator");
  if (t.size() != u_d.size()) throw DataError("desired output: t and u_d differ in length");
  if (t.size() < 2) throw DataError("desired output: needs at least 2 samples");
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (!std::isfinite(t[k]) || !std::isfinite(u_d[k]))
      throw DataError("desired output: sample " + std::to_string(k + 1) + " is not finite");
    if (k > 0 && !(t[k] > t[k - 1]))
      throw DataError("desired output: time must increase (sample " + std::to_string(k + 1) + ")");
  }
  if (!(std::isfinite(settle_s) && settle_s >= 0.0 && settle_s < t.back()))
    throw DataError("settle_s: must be in [0, " + message_number(t.back()) + ") s (the run's end), got " +
                    message_number(settle_s));
  if (!(std::isfinite(load.inertia) && load.inertia >= 0.0))
    throw DataError("load_inertia: must be >= 0, got " + message_number(load.inertia));
  if (!(std::isfinite(load.coulomb_torque) && load.coulomb_torque >= 0.0))
    throw DataError("coulomb_torque: must be >= 0, got " + message_number(load.coulomb_torque));
  if (actuator_model) {
    if (plant != PlantKind::backlash)
      throw UsageError("actuator: an identified actuator drives the backlash plant only (the cable plant has its motor)");
    actuator_model->validate("actuator: ");
  }
  if (servo) {
    if (plant != PlantKind::backlash)
      throw UsageError("servo: a position servo drives the backlash plant only (the cable plant has its motor)");
    if (actuator_model) throw UsageError("servo: and an identified actuator exclude each other: give one");
    servo->validate();
  }
  if (offset_observer) offset_observer->validate();
  if (integrator.switch_steps < 1)
    throw DataError("switch_steps: must be >= 1, got " + std::to_string(integrator.switch_steps));
}

namespace {

PlantSeries run_plant(const EvaluationSetup& setup, const std::vector<double>& v_rad) {
  return setup.plant == PlantKind::cable ? run_cable(setup, v_rad) : run_backlash(setup, v_rad);
}

}  // namespace

EvaluationMetrics metrics_of(const EvaluationSetup& setup, const std::vector<double>& v_rad, const PlantSeries& p) {
  EvaluationMetrics m;
  double sum2 = 0.0;
  std::size_t saturated = 0;
  for (std::size_t k = 0; k < setup.t.size(); ++k) {
    if (setup.t[k] < setup.settle_s) continue;
    const double e = std::abs(setup.u_d[k] - p.output_rad[k] * kDeg);
    m.max_error_deg = std::max(m.max_error_deg, e);
    sum2 += e * e;
    m.max_tracking_deg = std::max(m.max_tracking_deg, std::abs(v_rad[k] - p.motor_rad[k]) * kDeg);
    m.peak_rate_deg_s = std::max(m.peak_rate_deg_s, std::abs(p.rate[k]) * kDeg);
    m.peak_torque_Nm = std::max(m.peak_torque_Nm, std::abs(p.torque[k]));
    saturated += p.saturated[k];
    ++m.window_samples;
  }
  if (m.window_samples > 0) {
    m.rms_error_deg = std::sqrt(sum2 / static_cast<double>(m.window_samples));
    m.saturation_fraction = static_cast<double>(saturated) / static_cast<double>(m.window_samples);
  }
  m.solver = p.stats;
  for (const double x : {m.max_error_deg, m.rms_error_deg, m.max_tracking_deg, m.peak_rate_deg_s}) {
    if (!std::isfinite(x)) throw SolverError("closed loop: the run diverged (a metric is not finite)");
  }
  return m;
}

EvaluationReport report_of(const EvaluationSetup& setup, const std::vector<double>& v_deg, const std::vector<double>& v_rad,
                           const PlantSeries& p) {
  EvaluationReport r;
  r.metrics = metrics_of(setup, v_rad, p);
  r.t = setup.t;
  r.u_d = setup.u_d;
  r.v = v_deg;
  r.motor = scaled(p.motor_rad, kDeg);
  r.motor_rate = scaled(p.rate, kDeg);
  r.torque = p.torque;
  r.u = scaled(p.output_rad, kDeg);
  r.error.resize(r.t.size());
  for (std::size_t k = 0; k < r.t.size(); ++k) r.error[k] = r.u_d[k] - r.u[k];
  return r;
}

EvaluationReport evaluate_motor_command(const EvaluationSetup& setup, const std::vector<double>& v_deg) {
  setup.validate();
  if (v_deg.size() != setup.t.size()) throw DataError("motor command: not one value per desired sample");
  std::vector<double> v_rad = v_deg;
  for (double& x : v_rad) x /= kDeg;  // as evaluate_metrics does, to the last bit
  return report_of(setup, v_deg, v_rad, run_plant(setup, v_rad));
}

void require_filter_within_sampling(const EvaluationSetup& setup, const InverseOptions& inverse) {
  if (setup.t.size() < 2) return;
  const double rate = static_cast<double>(setup.t.size() - 1) / (setup.t.back() - setup.t.front());  // [Hz] mean
  if (auto p = smooth_pole_problem(inverse, rate, "the desired samples")) throw FieldError(*p);
}

EvaluationReport evaluate(const EvaluationSetup& setup, const InverseOptions& inverse) {
  setup.validate();
  require_filter_within_sampling(setup, inverse);
  if (setup.offset_observer) {
    ObservedCommand c = observed_command(setup, inverse);
    EvaluationReport r = evaluate_motor_command(setup, c.v_deg);
    r.offset_estimate = std::move(c.estimate);
    return r;
  }
  return evaluate_motor_command(setup, inverse_command(setup, inverse));
}

EvaluationMetrics evaluate_metrics(const EvaluationSetup& setup, const InverseOptions& inverse, bool validated) {
  if (!validated) setup.validate();
  require_filter_within_sampling(setup, inverse);
  std::vector<double> v = setup.offset_observer ? observed_command(setup, inverse).v_deg : inverse_command(setup, inverse);
  for (double& x : v) x /= kDeg;
  return metrics_of(setup, v, run_plant(setup, v));
}

}  // namespace cablelash
