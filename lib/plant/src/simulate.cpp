// Simulating a scenario (see simulate.hpp).
#include "cablelash/plant/simulate.hpp"
#include "cablelash/core/cancel.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <sstream>

#include <sundials/sundials_config.h>

#include "cablelash/io/csv_input.hpp"
#include "cablelash/io/csv_reader.hpp"
#include "cablelash/io/csv_writer.hpp"
#include "cablelash/core/budget.hpp"
#include "cablelash/core/error.hpp"
#include "cablelash/io/output_set.hpp"
#include "cablelash/io/provenance_json.hpp"
#include "cablelash/core/series.hpp"
#include "cablelash/core/units.hpp"
#include "cablelash/core/version.hpp"

namespace cablelash {

namespace {

/// The encoder model: noise, then the nearest step of the resolution.
double measure(double angle_rad, double resolution_deg, double noise_deg, std::mt19937_64& rng) {
  double deg = angle_rad / kRadPerDeg;
  if (noise_deg > 0.0) {
    std::normal_distribution<double> noise(0.0, noise_deg);
    deg += noise(rng);
  }
  if (resolution_deg > 0.0) deg = resolution_deg * std::round(deg / resolution_deg);
  return deg * kRadPerDeg;
}

}  // namespace

MotorCommand MotorCommand::from_trajectory(const Trajectory& trajectory_deg) {
  trajectory_deg.validate();
  MotorCommand c;
  c.trajectory_ = trajectory_deg;
  return c;
}

MotorCommand MotorCommand::from_samples(std::vector<double> t, std::vector<double> value_rad) {
  require_series("command", t, {{"command", value_rad}});
  MotorCommand c;
  c.t_ = std::move(t);
  c.v_ = std::move(value_rad);
  return c;
}

double MotorCommand::value(double t) const {
  if (trajectory_) return trajectory_->value(t) * kRadPerDeg;
  if (t <= t_.front()) return v_.front();
  if (t >= t_.back()) return v_.back();
  const auto k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
  const double w = (t - t_[k - 1]) / (t_[k] - t_[k - 1]);
  return v_[k - 1] + w * (v_[k] - v_[k - 1]);
}

double MotorCommand::rate(double t) const {
  if (trajectory_) return trajectory_->rate(t) * kRadPerDeg;
  if (t < t_.front() || t >= t_.back()) return 0.0;
  const auto k = static_cast<std::size_t>(std::upper_bound(t_.begin(), t_.end(), t) - t_.begin());
  return (v_[k] - v_[k - 1]) / (t_[k] - t_[k - 1]);
}

MotorCommandFn MotorCommand::as_function() const {
  auto self = std::make_shared<const MotorCommand>(*this);
  return {[self](double t) { return self->value(t); }, [self](double t) { return self->rate(t); }};
}

std::optional<double> MotorCommand::end_time() const {
  if (trajectory_) return std::nullopt;
  return t_.back();
}

SimulationLog simulate(const Scenario& scenario, const MotorCommand& command,
                       const SimulationOptions& options) {
  scenario.validate();
  throw_if(options.check());
  const CablePlant plant(scenario.plant, command.as_function());
  std::vector<double> y0 = plant.initial_state();
  CvodeIntegrator integrator(plant, 0.0, y0, scenario.solver);

  // Sample times t_k = k / rate (not accumulated, so they do not drift).
  // Counted in floating point first: 1e12 s at 1e9 Hz is no size_t.
  const double count = sample_count(options.duration_s, options.rate_hz);
  if (!(count <= 9007199254740992.0))  // 2^53: beyond, k / rate no longer gives distinct times
    throw FieldError(number_problem("duration_s", options.duration_s,
                                    "times rate_hz gives " + message_number(count) + " samples, more than 2^53"));
  const auto samples = static_cast<std::size_t>(count);
  SimulationLog log;
  log.states = plant.size();
  log.bandwidth = plant.bandwidth();
  auto reserve = [samples](std::vector<double>& v) { v.reserve(samples); };
  for (auto* v : {&log.t, &log.command, &log.motor, &log.output}) reserve(*v);
  std::mt19937_64 rng(scenario.sensors.seed);
  const SensorSettings& s = scenario.sensors;
  const std::size_t io = plant.output_angle_index();

  const auto start = std::chrono::steady_clock::now();
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) / options.rate_hz;
    throw_if_cancelled_every(k, 64);  // between the solver's samples (a cable run: ~1 ms each)
    if (k > 0) integrator.advance_to(t);
    const std::span<const double> y = integrator.state();
    log.t.push_back(t);
    log.command.push_back(command.value(t));
    log.motor.push_back(measure(y[CablePlant::kMotorAngle], s.motor_resolution_deg, s.noise_std_deg, rng));
    log.output.push_back(measure(y[io], s.output_resolution_deg, s.noise_std_deg, rng));
    if (options.truth) {
      const PlantOutputs out = plant.outputs(t, y.data());
      log.motor_true.push_back(y[CablePlant::kMotorAngle]);
      log.motor_rate.push_back(y[CablePlant::kMotorRate]);
      log.output_true.push_back(y[io]);
      log.output_rate.push_back(y[io + 1]);
      log.tension_A_motor.push_back(out.tension_A_motor);
      log.tension_A_output.push_back(out.tension_A_output);
      log.tension_B_motor.push_back(out.tension_B_motor);
      log.tension_B_output.push_back(out.tension_B_output);
      log.motor_torque.push_back(out.motor_torque);
    }
  }
  log.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  log.stats = integrator.stats();
  return log;
}

nlohmann::json to_json(const CvodeStats& s) {
  return {{"steps", s.steps},
          {"rhs_evals", s.rhs_evals},
          {"jac_evals", s.jac_evals},
          {"lin_setups", s.lin_setups},
          {"error_test_failures", s.error_test_failures},
          {"nonlinear_iterations", s.nonlinear_iterations},
          {"nonlinear_conv_failures", s.nonlinear_conv_failures},
          {"last_order", s.last_order},
          {"last_step_s", s.last_step}};
}

CheckResult SimulationOptions::check() const {
  if (!(std::isfinite(duration_s) && duration_s > 0.0)) return number_problem("duration_s", duration_s, "must be > 0");
  if (!(std::isfinite(rate_hz) && rate_hz > 0.0)) return number_problem("rate_hz", rate_hz, "must be > 0");
  return std::nullopt;
}

CheckResult SimulateRequest::check() const {
  if (!command_file.empty() && !trajectory.empty())
    return Problem{"command_file", "\"" + command_file + "\"", "must be empty when a trajectory is given"};
  if (duration_s && !(std::isfinite(*duration_s) && *duration_s > 0.0))
    return number_problem("duration_s", *duration_s, "must be > 0");
  if (rate_hz && !(std::isfinite(*rate_hz) && *rate_hz > 0.0)) return number_problem("rate_hz", *rate_hz, "must be > 0");
  return std::nullopt;
}

SimulateReport simulate_in_memory(const SimulateRequest& request) {
  Scenario scenario = load_scenario(request.scenario, request.overrides);
  throw_if(request.check());
  const double unit = request.radians ? 1.0 : kRadPerDeg;  // file angle unit -> rad
  const std::string unit_name = request.radians ? "rad" : "deg";

  nlohmann::json command_info;
  std::optional<MotorCommand> command;
  double duration = scenario.duration_s;
  if (!request.command_file.empty()) {
    const CsvTable table = CsvInput(request.command_file).read(
                                    {ColumnSelector::parse(request.time_column),
                                     ColumnSelector::parse(request.command_column)});
    require_rows(table, 2, "a command needs two samples");
    require_increasing(table, 0);
    std::vector<double> value = table.columns[1];
    for (double& v : value) v *= unit;
    command = MotorCommand::from_samples(table.columns[0], std::move(value));
    duration = *command->end_time();
    command_info = {{"kind", "file"}, {"path", request.command_file},
                    {"time_column", table.names[0]}, {"command_column", table.names[1]},
                    {"unit", unit_name}};
  } else {
    std::string spec = request.trajectory.empty() ? scenario.command : request.trajectory;
    Trajectory trajectory = parse_trajectory(spec);
    if (request.radians && !request.trajectory.empty()) {
      // A spec given in radians: scale the amplitudes and offsets to degrees.
      for (TrajectoryTerm& term : trajectory.terms) {
        std::visit([](auto& x) {
          x.amplitude /= kRadPerDeg;
          if constexpr (requires { x.offset; }) x.offset /= kRadPerDeg;
        }, term);
      }
    }
    command = MotorCommand::from_trajectory(trajectory);
    command_info = {{"kind", "trajectory"}, {"spec", spec},
                    {"unit", request.trajectory.empty() || !request.radians ? "deg" : "rad"}};
  }
  if (request.duration_s) duration = *request.duration_s;
  if (!(std::isfinite(duration) && duration > 0.0))  // only a command file's end can be
    throw DataError(request.command_file + ": the command ends at t = " + message_number(duration) +
                    " s: a simulation needs a duration > 0");
  const double rate = request.rate_hz.value_or(scenario.log_rate_hz);
  // Bounded before any work: the memory of the log (and its text), and a command the log
  // can show (a sine above the Nyquist frequency would alias and cost CVODE steps in vain).
  const double samples = sample_count(duration, rate);
  const double log_columns = request.truth ? 13.0 : 4.0;
  const double bytes_per_sample = log_columns * (8.0 + 8.0 + 25.0);  // log + degrees copy + text
  require_memory({samples * bytes_per_sample,
                  message_number(samples) + " samples x " + message_number(bytes_per_sample) + " B",
                  {"duration_s", "rate_hz"}},
                 request.max_memory_bytes);
  if (request.command_file.empty()) {
    const std::string spec = request.trajectory.empty() ? scenario.command : request.trajectory;
    if (const double f = highest_frequency_hz(parse_trajectory(spec)); f > 0.5 * rate)
      throw FieldError(Problem{"trajectory", quote_for_message(spec),
                               "has a frequency of " + message_number(f) + " Hz, above the Nyquist frequency " +
                                   message_number(0.5 * rate) + " Hz of the log ({1} " + message_number(rate) +
                                   " Hz): raise the rate or lower the frequency",
                               {"rate_hz"}});
  }

  SimulateReport report;
  report.log = simulate(scenario, *command, {duration, rate, request.truth});
  const SimulationLog& log = report.log;

  auto angles = [&](const std::vector<double>& rad) {
    std::vector<double> out(rad.size());
    for (std::size_t k = 0; k < rad.size(); ++k) out[k] = rad[k] / unit;
    return out;
  };
  std::vector<CsvColumn>& columns = report.columns;
  columns = {{"t", log.t},
                                    {"command", angles(log.command)},
                                    {"motor", angles(log.motor)},
                                    {"output", angles(log.output)}};
  nlohmann::json units = {{"t", "s"}, {"command", unit_name}, {"motor", unit_name}, {"output", unit_name}};
  if (request.truth) {
    const std::string rate_unit = unit_name + "/s";
    columns.push_back({"motor_true", angles(log.motor_true)});
    columns.push_back({"motor_rate", angles(log.motor_rate)});
    columns.push_back({"output_true", angles(log.output_true)});
    columns.push_back({"output_rate", angles(log.output_rate)});
    columns.push_back({"tension_A_motor", log.tension_A_motor});
    columns.push_back({"tension_A_output", log.tension_A_output});
    columns.push_back({"tension_B_motor", log.tension_B_motor});
    columns.push_back({"tension_B_output", log.tension_B_output});
    columns.push_back({"motor_torque", log.motor_torque});
    units.update({{"motor_true", unit_name}, {"motor_rate", rate_unit}, {"output_true", unit_name},
                  {"output_rate", rate_unit}, {"tension_A_motor", "N"}, {"tension_A_output", "N"},
                  {"tension_B_motor", "N"}, {"tension_B_output", "N"}, {"motor_torque", "N m"}});
  }
  std::string unit_line = "units:";
  for (const CsvColumn& c : columns) unit_line += " " + c.name + " [" + units[c.name].get<std::string>() + "]";
  report.comments = {
      "cablelash " + std::string(kVersion) + " simulate, scenario " +
          (scenario.name.empty() ? request.scenario : scenario.name),
      unit_line};

  report.metadata = {
      {"schema_version", 1},
      {"tool", "cablelash simulate"},
      {"version", kVersion},
      {"scenario_source", request.scenario},
      {"overrides", request.overrides},
      {"scenario", scenario_to_json(scenario)},
      {"command", command_info},
      {"duration_s", duration},
      {"log", {{"path", request.output}, {"rate_hz", rate}, {"samples", log.t.size()},
               {"truth", request.truth}, {"units", units}}},
      {"seed", scenario.sensors.seed},
      {"solver",
       {{"method", "CVODE BDF, Newton, band direct solver, analytic Jacobian"},
        {"sundials", SUNDIALS_VERSION},
        {"states", log.states},
        {"bandwidth", {{"upper", log.bandwidth.upper}, {"lower", log.bandwidth.lower}}},
        {"settings", scenario_to_json(scenario)["solver"]},
        {"statistics", to_json(log.stats)}}},
      {"wall_time_s", log.wall_time_s},
      {"provenance", provenance_to_json({"", scenario_hash(scenario), bundled_scenario_of(scenario)})}};

  report.metadata_path = request.metadata;
  if (report.metadata_path.empty() && !request.output.empty()) report.metadata_path = beside(request.output, ".meta.json");
  return report;
}

void write_simulation(const SimulateRequest& request, const SimulateReport& report) {
  // The log and its metadata are one result.
  OutputSet out;
  out.add(request.output, format_csv(report.columns, report.comments), "log");
  if (!report.metadata_path.empty())
    out.add(report.metadata_path, format_json(report.metadata, report.metadata_path), "metadata");
  out.commit();
}

SimulateReport run_simulate(const SimulateRequest& request) {
  SimulateReport report = simulate_in_memory(request);
  write_simulation(request, report);
  return report;
}

}  // namespace cablelash
