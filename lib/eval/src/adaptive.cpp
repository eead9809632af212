// The adaptive closed loop: online RLS feeding the inverse (see adaptive.hpp).
#include "cablelash/eval/adaptive.hpp"
#include "cablelash/core/cancel.hpp"

#include <algorithm>
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>

#include "cablelash/core/error.hpp"
#include "cablelash/core/problem.hpp"
#include "cablelash/core/format.hpp"
#include "cablelash/core/compensator.hpp"
#include "cablelash/core/pi_inverse.hpp"
#include "cablelash/core/second_order_filter.hpp"
#include "cablelash/eval/backlash_plant.hpp"
#include "cablelash/identify/rls.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/plant/cable_plant.hpp"
#include "cablelash/plant/cvode.hpp"

#include "adaptive_estimator.hpp"
#include "adaptive_online_inverse.hpp"
#include "adaptive_parts.hpp"
#include "adaptive_stepped_plants.hpp"

namespace cablelash {

using namespace adaptive_detail;

// ---------------------------------------------------------------- options

void AdaptiveOptions::validate() const {
  auto bad = [](const char* field, double x, const char* rule) {
    throw UsageError(std::string("adaptive: ") + field + ": " + rule + ", got " + message_number(x));
  };
  initial.validate("adaptive: initial estimate: ");
  if (!(std::isfinite(forgetting) && forgetting > 0.0 && forgetting <= 1.0)) bad("forgetting", forgetting, "must be in (0, 1]");
  if (!(std::isfinite(initial_covariance) && initial_covariance > 0.0))
    bad("initial_covariance", initial_covariance, "must be > 0");
  if (!(std::isfinite(update_rate_hz) && update_rate_hz > 0.0)) bad("update_rate_hz", update_rate_hz, "must be > 0");
  if (!(std::isfinite(window_s) && window_s >= 0.0)) bad("window_s", window_s, "must be >= 0 (0 = auto)");
  if (!(std::isfinite(threshold) && threshold >= 0.0)) bad("threshold", threshold, "must be >= 0 (0 = auto)");
  if (!(std::isfinite(relative_threshold) && relative_threshold >= 0.0 && relative_threshold < 1.0))
    bad("relative_threshold", relative_threshold, "must be in [0, 1)");
  if (!(std::isfinite(max_offset_rate_deg_s) && max_offset_rate_deg_s > 0.0))
    bad("max_offset_rate_deg_s", max_offset_rate_deg_s, "must be > 0");
  if (!(std::isfinite(max_slope_rate_per_s) && max_slope_rate_per_s > 0.0))
    bad("max_slope_rate_per_s", max_slope_rate_per_s, "must be > 0");
  if (!(std::isfinite(max_condition) && max_condition > 1.0)) bad("max_condition", max_condition, "must be > 1");
}

// ---------------------------------------------------------------- what the loop runs

std::optional<PiParams> adaptive_pi(const EvaluationSetup& s) {
  if (s.inverse_pi) return s.inverse_pi;
  if (s.inverse_rate_pi) return s.inverse_rate_pi->pi;
  return std::nullopt;
}

void require_adaptive_loop(const EvaluationSetup& setup, const AdaptiveOptions& options, const BacklashDrift& drift) {
  const std::optional<PiParams> pi = adaptive_pi(setup);
  if (!pi && options.initial_pi)
    throw UsageError("adaptive: an initial PI estimate needs a PI inverse (--params of a PI model)");
  if (pi && options.initial_pi && options.initial_pi->thresholds != pi->thresholds)
    throw UsageError("adaptive: the initial PI estimate's thresholds differ from the inverse's: RLS keeps them");
  if (drift.kind == BacklashDrift::Kind::none) return;
  if (setup.plant != PlantKind::backlash)
    throw UsageError("drift: only the backlash plant drifts by a model; the cable plant relaxes by its own physics");
  if (!std::holds_alternative<BacklashParams>(plant_model_params(setup)))
    throw UsageError("drift: only a backlash plant drifts by a model; the plant model is a PI");
}

// ---------------------------------------------------------------- the loop

AdaptiveReport evaluate_adaptive(const EvaluationSetup& setup, const InverseOptions& inverse,
                                 const AdaptiveOptions& adaptive, const BacklashDrift& drift) {
  // RLS estimates a backlash's (m, c_r, c_l), linear in them given the direction, or a
  // PI's θ = (w, g, d), linear given the plays' outputs (adaptive.hpp).
  if (setup.plant_model) {
    if (const auto* b = std::get_if<BacklashParams>(&setup.plant_model->params)) {
      EvaluationSetup on = setup;  // the plant's B, the inverse's from adaptive.initial as always
      on.backlash = *b;
      on.plant_model.reset();
      return evaluate_adaptive(on, inverse, adaptive, drift);
    }
  }
  require_adaptive_loop(setup, adaptive, drift);
  const std::optional<PiParams> inverse_pi = adaptive_pi(setup);
  const bool pi_inverse = inverse_pi.has_value();
  AdaptiveOptions options = adaptive;
  if (pi_inverse && !options.initial_pi) options.initial_pi = inverse_pi;
  if (options.initial_pi) options.initial_pi->validate("adaptive: initial PI estimate: ");
  setup.validate();
  inverse.validate();
  require_filter_within_sampling(setup, inverse);
  options.validate();
  drift.validate();
  const std::size_t n = setup.t.size();
  AdaptiveReport report;
  AdaptiveStats& stats = report.stats;
  std::optional<Estimator> estimator;
  if (options.rls) estimator.emplace(options, setup, stats);
  BacklashParams fixed = options.initial;
  auto estimate = [&]() -> const BacklashParams& { return estimator ? estimator->used() : fixed; };
  std::optional<PiModel> fixed_pi;
  if (options.initial_pi) fixed_pi.emplace(*options.initial_pi);
  auto estimate_pi = [&]() -> const PiModel& { return estimator ? estimator->used_pi() : *fixed_pi; };

  std::vector<double> v_deg(n), v_rad(n);
  // The drive (the cable plant's motor, a servo, an identified actuator, the scenario's
  // motor) and the model on its position (a backlash, a PI, a rate PI).
  std::unique_ptr<SteppedPlant> plant;
  const bool pi_plant = !std::holds_alternative<BacklashParams>(plant_model_params(setup));
  if (setup.plant == PlantKind::cable) plant = std::make_unique<SteppedCablePlant>(setup, v_rad);
  else if (setup.servo) plant = std::make_unique<SteppedServoPlant>(setup, v_rad, drift);
  else if (setup.actuator_model) plant = std::make_unique<SteppedActuatorModelPlant>(setup, v_rad, drift);
  else if (pi_plant) plant = std::make_unique<SteppedPiPlant>(setup);
  else plant = std::make_unique<SteppedBacklashPlant>(setup, drift);
  Encoders encoders(setup.scenario.sensors);
  OnlineInverse inv(inverse, setup.t, setup.u_d);
  std::optional<OnlinePiInverse> pi_inv;
  if (pi_inverse) pi_inv.emplace(setup, inverse, *options.initial_pi);
  std::size_t pi_accepted = 0;  // the accepted estimates the PI inverse has been given

  PlantSeries series;
  for (auto* v : {&series.motor_rad, &series.rate, &series.torque, &series.output_rad}) v->resize(n);
  series.saturated.resize(n);
  // The samples at which an estimate is offered (the update ticks): the estimate, and so
  // the commands, change only there.
  std::vector<std::uint8_t> tick(n, 0);
  if (estimator) {
    const double period = 1.0 / options.update_rate_hz;
    double next_tick = setup.t.front() + period;
    for (std::size_t k = 0; k < n; ++k)
      if (setup.t[k] >= next_tick) {
        tick[k] = 1;
        while (next_tick <= setup.t[k]) next_tick += period;
      }
  }
  // Sample k read by the encoders, fed to RLS, and the estimate offered at a tick.
  // Behind a servo the drive's position is the servo's own (in the params' input unit, a
  // linear drive's mm say), not the scenario's motor angle: its encoder step does not apply.
  const double motor_resolution = setup.servo ? 0.0 : setup.scenario.sensors.motor_resolution_deg;
  auto observe = [&](std::size_t k, double motor, double output) {
    const double motor_deg = encoders.read(motor, motor_resolution);
    const double output_deg = encoders.read(output, setup.scenario.sensors.output_resolution_deg);
    estimator->push(setup.t[k], motor_deg, output_deg);
    if (tick[k]) report.estimates.push_back(estimator->offer(setup.t[k]));
  };
  auto decide = [&](std::size_t k) {
    if (pi_inv) {
      const PiParams* changed = nullptr;  // set_pi only when the estimate changed (it rebuilds the tables)
      if (estimator && stats.accepted != pi_accepted) {
        pi_accepted = stats.accepted;
        changed = &estimator->used_pi().params();
      }
      v_deg[k] = pi_inv->command(k, changed);
    } else {
      v_deg[k] = inv.command(k, estimate());
    }
    v_rad[k] = v_deg[k] / kDeg;
  };
  decide(0);
  std::size_t a = 0;
  if (estimator) {
    double motor = 0.0, output = 0.0;
    plant->angles(0, motor, output);
    observe(0, motor, output);
  }
  while (a + 1 < n) {
    std::size_t b = a + 1;
    while (b + 1 < n && !tick[b]) ++b;
    for (std::size_t k = a + 1; k <= b; ++k) decide(k);
    throw_if_cancelled();  // between the estimator's blocks
    plant->advance(a, b, v_rad, series);
    if (estimator) {
      for (std::size_t k = a + 1; k < b; ++k) observe(k, series.motor_rad[k], series.output_rad[k]);
      double motor = 0.0, output = 0.0;
      plant->angles(b, motor, output);
      observe(b, motor, output);
    }
    a = b;
  }
  plant->record_last(n - 1, v_rad, series);
  if (estimator) stats.covariance_resets = estimator->forced_resets();
  stats.final_estimate = estimate();
  if (pi_inverse) stats.final_pi = estimate_pi().params();
  report.run = report_of(setup, v_deg, v_rad, series);
  return report;
}

std::vector<double> max_error_per_cycle(const std::vector<double>& t, const std::vector<double>& error,
                                        double period_s) {
  if (t.size() != error.size()) throw DataError("per-cycle error: time and error differ in length");
  if (!(std::isfinite(period_s) && period_s > 0.0))
    throw UsageError("cycle period: must be > 0, got " + message_number(period_s));
  std::vector<double> out;
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (t[k] < 0.0) continue;
    const auto c = static_cast<std::size_t>(std::floor(t[k] / period_s));
    if (out.size() <= c) out.resize(c + 1, 0.0);
    out[c] = std::max(out[c], std::abs(error[k]));
  }
  return out;
}

nlohmann::json to_json(const AdaptiveStats& s) {
  nlohmann::json j = {{"rls_updates", s.rls_updates},
          {"moving_up", s.moving_up},
          {"moving_down", s.moving_down},
          {"offered", s.offered},
          {"accepted", s.accepted},
          {"held", {{"warmup", s.held_warmup}, {"covariance", s.held_covariance}, {"invalid", s.held_invalid},
                    {"change", s.held_change}}},
          {"covariance_resets", s.covariance_resets},
          {"moving_threshold_deg_s", s.threshold},
          {"moving_window_s", s.window_s},
          {"detection_delay_s", s.delay_s},
          {"final_estimate_deg", {{"m", s.final_estimate.m}, {"c_r", s.final_estimate.c_r}, {"c_l", s.final_estimate.c_l}}}};
  if (s.final_pi) {
    j.erase("final_estimate_deg");  // the inverse is the PI: m, c_r, c_l were never estimated
    j["final_pi"] = {{"thresholds", s.final_pi->thresholds},
                     {"weights", s.final_pi->weights},
                     {"linear_gain", s.final_pi->linear_gain},
                     {"offset", s.final_pi->offset}};
  }
  return j;
}

}  // namespace cablelash
